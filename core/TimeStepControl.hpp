// TimeStepControl: the time step of the next step and the health check after
// a step. All functions are collective.
//
// Limits (h = cell size, d = dimension), each multiplied by time.cfl:
//   advection   h / max_c sum_a |u_a|, the walls' and inflows' velocities
//     counted among the u (an impulsively started lid moves the fluid
//     beside it within a step, before any cell velocity shows it)
//   viscosity   rho h^2 / (4 (d+1) mu)   -- AB2 is stable for real
//     eigenvalues in [-1/dt, 0]; the full 2 mu D with compact normal and
//     averaged tangential differences has its most negative eigenvalue on
//     the checkerboard mode: -(2*4 + 4(d-1)) mu/(rho h^2) = -4(d+1) mu/(rho h^2)
//     (the normal-normal term counts twice, the cross terms vanish there).
//     2D: h^2/(12 nu), which matches the prototype's measurement (unstable at
//     8 nu dt/h^2 = 0.82, i.e. dt = h^2/(9.8 nu)); 3D: h^2/(16 nu).
//   viscosity, crank_nicolson: rho h^2 / ((d-1) max_f |mu_L - mu_R|) --
//     only the transposed gradient's tangential derivatives E are explicit
//     (AB2), the compact part is Crank-Nicolson. With constant mu, E is
//     dissipative only on compressive modes (E = mu grad div - the implicit
//     part's extra normal term), which the projection removes, and on
//     solenoidal modes it is anti-dissipative by at most half the implicit
//     part: unconditionally stable (tests/core/test_viscous_limit checks
//     it far beyond rho h^2 / ((d-1) mu)). What remains explicit is
//     grad(mu) . d_m u, whose symbol scales with the viscosity jump across
//     a face over h^2; the bound takes the constant-mu analysis of E with
//     the largest jump of any face for mu (docs/method.md).
//   elasticity  h / sqrt(G / rho_s)  (once solids exist)
#pragma once

#include "core/base/Comm.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"

namespace cubefsi {

struct TimeStepLimits {
    double advective = 0.0; // 0 = no limit (fluid at rest)
    double viscous = 0.0;   // 0 = inviscid
    double elastic = 0.0;   // 0 = no solid
};

// waveSpeed: the fastest elastic wave sqrt(G / rho_s) of the solids (0: none).
// boundarySpeed: a floor of max sum_a |u_a| (see boundarySpeed()).
TimeStepLimits timeStepLimits(const SimulationState& state, const Comm& comm,
                              double waveSpeed = 0.0,
                              ViscousIntegration viscous = ViscousIntegration::Explicit,
                              double boundarySpeed = 0.0);

// max over wall and inflow faces of sum_a |u_b,a| (the amplitude of an
// oscillating wall; a face following the exact solution counts as at rest).
double boundarySpeed(const CaseConfig& config);

// The limits timeStepLimits finds at step 0 of a fresh run, from the
// parameters alone, and what sets them, so that a case can be checked before
// anything is built (io/CaseConfig). speed: the walls' and inflows' speeds
// (boundarySpeed) and the initial velocity at the cell centres (at most 129
// per axis, spread evenly over them: a lower bound of its maximum, so the
// advective limit is never below the run's). nu: the largest mu / rho of
// the fluid and of the solids (mu_s with its artificial damping); a mixture
// cell lies between the two. waveSpeed: the fastest sqrt(G / rho_s). With
// crank_nicolson the viscous limit follows the mixture's viscosity jumps
// from cell to cell, known only once the volume fraction is: viscous = 0.
struct InitialTimeStepLimits {
    TimeStepLimits limits;
    double speed = 0.0;
    int speedFace = -1; // the wall or inflow face of `speed`; -1: the initial velocity
    double nu = 0.0;
    int nuSolid = -1; // the solid of `nu`; -1: the fluid
    double waveSpeed = 0.0;
    int waveSolid = -1; // the solid of `waveSpeed`
};
InitialTimeStepLimits initialTimeStepLimits(const CaseConfig& config);

// The step to take from state.time: fixed dt or the CFL rule (with the
// viscous bound of config.fluid's integration), never past t_end.
double nextTimeStep(const SimulationState& state, const CaseConfig& config, const Comm& comm,
                    double waveSpeed = 0.0);

// Throws NumericalError naming step, time, cube and cell when u or p holds a
// non-finite value or the advective CFL number dt sum|u_a|/h exceeds 1.
void checkHealth(const SimulationState& state, double dt, const Comm& comm);

} // namespace cubefsi
