// TimeStepControl: the time step of the next step and the health check after
// a step. All functions are collective.
//
// Limits (h = cell size, d = dimension), each multiplied by time.cfl:
//   advection   h / max_c sum_a |u_a|
//   viscosity   rho h^2 / (4 (d+1) mu)   -- AB2 is stable for real
//     eigenvalues in [-1/dt, 0]; the full 2 mu D with compact normal and
//     averaged tangential differences has its most negative eigenvalue on
//     the checkerboard mode: -(2*4 + 4(d-1)) mu/(rho h^2) = -4(d+1) mu/(rho h^2)
//     (the normal-normal term counts twice, the cross terms vanish there).
//     2D: h^2/(12 nu), which matches the prototype's measurement (unstable at
//     8 nu dt/h^2 = 0.82, i.e. dt = h^2/(9.8 nu)); 3D: h^2/(16 nu).
//   viscosity, crank_nicolson: rho h^2 / ((d-1) mu) -- only the transposed
//     gradient's tangential derivatives are explicit (AB2), and the compact
//     part is Crank-Nicolson. With constant mu their symbol is the
//     off-diagonal matrix -mu/(rho h^2) s_m s_a (s_a = sin(k_a h), the
//     averaged central differences), most negative eigenvalue -(d-1) mu /
//     (rho h^2) at k h = pi/2 on every axis. The Fourier amplification matrix
//     of CN(compact) + AB2(cross) over all modes is stable up to exactly
//     dt mu / (rho h^2) = 1/(d-1) (docs/method.md): 12 times the explicit
//     bound in 2D, 8 times in 3D.
//   elasticity  h / sqrt(G / rho_s)  (once solids exist)
#pragma once

#include "core/CaseParameters.hpp"
#include "core/SimulationState.hpp"
#include "core/base/Comm.hpp"

namespace cubefsi {

struct TimeStepLimits {
    double advective = 0.0; // 0 = no limit (fluid at rest)
    double viscous = 0.0;   // 0 = inviscid
    double elastic = 0.0;   // 0 = no solid
};

// waveSpeed: the fastest elastic wave sqrt(G / rho_s) of the solids (0: none).
TimeStepLimits timeStepLimits(const SimulationState& state, const Comm& comm, double waveSpeed = 0.0,
                              ViscousIntegration viscous = ViscousIntegration::Explicit);

// The step to take from state.time: fixed dt or the CFL rule (with the
// viscous bound of config.fluid's integration), never past t_end.
double nextTimeStep(const SimulationState& state, const CaseConfig& config, const Comm& comm,
                    double waveSpeed = 0.0);

// Throws NumericalError naming step, time, cube and cell when u or p holds a
// non-finite value or the advective CFL number dt sum|u_a|/h exceeds 1.
void checkHealth(const SimulationState& state, double dt, const Comm& comm);

} // namespace cubefsi
