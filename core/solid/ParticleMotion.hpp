// ParticleMotion: the marker particles' own motion, three stages of the step
// (docs/method.md):
//
//   sampleVelocity()  v^n_p = U_f^n at x^n (solid_model.particle_velocity:
//                     the projected face velocities, their solid-weighted
//                     variant, or the cell velocity), before the fluid step
//                     overwrites U_f^n
//   move(dt)          x^{n+1} = x^n + dt (3/2 v^n - 1/2 v^{n-1}) (AB2 as the
//                     paper's eq. 10, variable-dt weights, Euler first), kept
//                     inside walls; v^{n-1} becomes v^n
//   migrate()         to the cubes (and ranks) that now hold them
//
// It owns the sampled velocities and the migration plan. All calls but
// move() are collective.
#pragma once

#include "core/base/Comm.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "particles/Migration.hpp"
#include "particles/Transfer.hpp"

namespace cubefsi {

class ParticleMotion {
public:
    // halo: the state's halo plan (U_f's ghosts); transfer: the solid's.
    ParticleMotion(ParticleVelocity kind, SimulationState& state, const Comm& comm,
                   HaloExchanger& halo, BoundaryFill& boundary, const ParticleTransfer& transfer);

    void sampleVelocity();
    void move(double dt);
    void migrate();

    // Moves made by this object (a count that tells when the particles moved).
    long long moves() const { return m_moves; }

private:
    ParticleVelocity m_kind;
    SimulationState& m_state;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    const ParticleTransfer& m_transfer;
    MigrationPlan m_migration;
    ParticleValues m_velocity; // v^n of the last sample
    long long m_moves = 0;
};

} // namespace cubefsi
