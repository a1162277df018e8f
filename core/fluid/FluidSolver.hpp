// FluidSolver: one fractional step of the incompressible mixture equations on
// the collocated cube mesh (docs/method.md).
//
// Pressure and body forces act through face accelerations
//   a_f = g + (f_f - (grad p)_f) / rho_f  (compact gradient, rho_f and f_f = mean of the two cells;
//                                          f the solids' contact force density, state.bodyForce)
// and the cell acceleration a_c = mean of the cell's two faces per axis, so
// that a hydrostatic p balances g exactly (balanced-force form), and so does
// the pressure of the fluid around a body whose contact force has the shape
// of its excess weight and carries it (docs/method.md, "Contact"); a face that
// prescribes the normal velocity (wall, slip, inflow) passes its inner face's
// value to the wall cell.
//
//   predictor   u* = u^n + dt/rho^n (b0 R^n - b1 R^{n-1}) + dt a_c(p^n),
//               AB2 (Euler first; variable-step weights b0 = 1 + dt/(2 dt'),
//               b1 = dt/(2 dt')), R = -rho u.grad u (conservative face-flux
//               discretisation) + div(2 mu D) (stress on faces) + div(sigma_s)
//   (crank_nicolson) R without the compact viscous part D u (ViscousSolver),
//               which is taken half at t^n and half at t^{n+1}:
//               (rho/dt) u* - D u*/2 = (rho/dt) u^n + b0 R^n - b1 R^{n-1}
//                                      + D u^n / 2 + rho a_c(p^n)
//   Rhie-Chow   U*_f = avg(u* - dt a_c(p^n)) + dt a_f(p^n)   (u_b . n on walls)
//               div(1/rho_f grad dp) = div U*_f / dt,   p^{n+1} = p^n + dp
//   correction  U_f = U*_f - dt/rho_f (grad dp)_f   (compact: discretely solenoidal)
//               u   = u* + dt (a_c(p^{n+1}) - a_c(p^n))
//
// With constant density a_c is the central pressure gradient, and in the
// interior this is the paper's scheme (Poisson for p^{n+1}, U_f = average of
// the pressure-free predictor minus dt grad_f p^{n+1} / rho_f). Solving for
// the increment dp only changes what the wall ghosts of u* mean: they carry
// u_b(t^{n+1}) for a velocity that already includes grad p^n, which removes
// the O(dt) slip error the pressure-free form leaves at Dirichlet walls
// (Kim & Moin's boundary correction, in increment form).
//
// All calls are collective. On entry to predict() the ghosts of u, p, rho, mu
// are valid (exchanged + boundary-filled); after correct() u and p have valid
// ghosts and U_f holds every face of every owned cell.
#pragma once

#include "core/base/Timer.hpp"
#include "core/base/Types.hpp"
#include "core/fluid/ViscousSolver.hpp"
#include "core/poisson/PoissonSolver.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"

namespace cubefsi {

struct FluidStepStats {
    PoissonStats poisson;
    ViscousStats viscous; // crank_nicolson only
    // (max |div U_f| is not computed every step: a sweep and a collective
    // that only monitors need; maxFaceDivergence() on demand.)
};

class FluidSolver {
public:
    // viscous: the implicit viscous solve (crank_nicolson), or null for the
    // explicit step; it must outlive the FluidSolver.
    FluidSolver(SimulationState& state, const Comm& comm, HaloExchanger& halo,
                BoundaryFill& boundary, PoissonSolver& poisson, const Vec3& gravity,
                ViscousSolver* viscous = nullptr);

    // One step from t^n to t^n + dt is three calls, the stages of the method
    // in this order. The boundary must already hold the wall velocities of
    // t^n + dt (time-dependent walls). When a stage fails (NumericalError) u
    // is left as the predicted velocity u* (and, after the predictor, U_f as
    // U*_f): the failure state shows how far the step got.
    //   predict: u* (and the implicit viscous solve), U*_f by Rhie-Chow and
    //   the Poisson right-hand side div U*_f / dt;
    ViscousStats predict(double dt);
    //   solvePressure: the pressure increment dp;
    PoissonStats solvePressure();
    //   correct: U_f, p^{n+1} = p^n + dp and u with the new pressure.
    void correct(double dt);
    // The momentum right-hand side R of the current state (no history update),
    // the whole viscous stress included.
    void momentumRhs(Field& out) const;
    // With `compact`: R without the compact viscous part, which goes to
    // *compact (the split of the crank_nicolson step).
    void momentumRhs(Field& out, Field* compact) const;

    // Projects the current u (e.g. an initial condition) onto divergence-free
    // face velocities: U_f = face average of u minus a pressure gradient, and u
    // corrected with it. Leaves the AB2 history alone.
    FluidStepStats projectVelocity();

    // Sets p to the pressure that balances the body force (gravity) as far as
    // the mixture allows: div(g - grad p / rho_f) = 0 on the faces that carry
    // a flux. A fresh start calls it after projectVelocity(): at rest in
    // hydrostatic balance the first step then starts balanced, which the
    // crank_nicolson predictor needs (its viscous solve would act on g dt
    // otherwise). No-op without gravity.
    FluidStepStats balanceBodyForce();

    // The Poisson coefficients 1/rho_f are rebuilt only when told: call after
    // the mixture density changed.
    // (and the viscous solve's, from rho and mu, on its next step).
    void densityChanged() {
        m_poisson.setDensity(m_state.density);
        m_mixtureChanged = true;
    }

    // max over cells of |div U_f| (collective).
    double maxFaceDivergence() const;

    // Wall seconds this rank spent in the implicit viscous solves
    // (crank_nicolson; part of the predictor).
    double viscousSeconds() const { return m_viscousTimer.seconds(); }

private:
    Timer m_viscousTimer;
    void predictCells(double dt, ViscousStats& viscous);
    void showPredicted();
    void faceVelocitiesFrom(const Field& cellVelocity, double dt);
    void divergenceRhs(double dt);
    // out = scale * (sum over axes of the face field's high minus low face) per cell.
    void faceDivergence(const Field& faces, Real scale, Field& out) const;
    void correct(double dt, const Vec3& gravity);
    // a_f of pressure p on faces -1..n+1 along each axis (boundary rule applied).
    void faceAccelerations(const Field& p, const Vec3& gravity, Field& out) const;

    SimulationState& m_state;
    Comm m_comm;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    PoissonSolver& m_poisson;
    ViscousSolver* m_viscous;
    Vec3 m_gravity;
    Field m_rhs;       // R^n
    Field m_predicted; // u*
    Field m_poissonRhs;
    Field m_faceAccel;    // a_f(p^n)
    Field m_faceAccelNew; // a_f(p^{n+1})
    Field m_viscousWork;  // crank_nicolson: D u^n, then the Helmholtz rhs (no cubes otherwise)
    bool m_mixtureChanged = true; // rho or mu changed since the viscous operator was set
};

} // namespace cubefsi
