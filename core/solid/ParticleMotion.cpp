#include "core/solid/ParticleMotion.hpp"

#include "core/base/Ab2.hpp"

#include <algorithm>

namespace cubefsi {

ParticleMotion::ParticleMotion(ParticleVelocity kind, SimulationState& state, const Comm& comm,
                               HaloExchanger& halo, BoundaryFill& boundary,
                               const ParticleTransfer& transfer)
    : m_kind(kind), m_state(state), m_halo(halo), m_boundary(boundary), m_transfer(transfer),
      m_migration(state.grid(), state.partition(), comm) {}

void ParticleMotion::sampleVelocity() {
    ParticleContainer& particles = m_state.particles;
    if (m_kind == ParticleVelocity::Face || m_kind == ParticleVelocity::SolidFace) {
        m_halo.exchange(m_state.faceVelocity);
        m_boundary.fillFaceVector(m_state.faceVelocity);
        if (m_kind == ParticleVelocity::SolidFace) { // phi's ghosts are valid (SolidToMesh)
            m_transfer.interpolateFaceVelocitySolidWeighted(
                m_state.faceVelocity, m_state.volumeFraction, particles, m_velocity);
        } else {
            m_transfer.interpolateFaceVelocity(m_state.faceVelocity, particles, m_velocity);
        }
    } else {
        m_transfer.interpolateCells(m_state.velocity, particles, m_velocity);
    }
}

void ParticleMotion::move(double dt) {
    ParticleContainer& particles = m_state.particles;
    const Ab2Weights ab2 = ab2Weights(dt, m_state.particleDtPrev);
    const Real b0 = ab2.current;
    const Real b1 = ab2.previous;
    const CubeGrid& grid = m_state.grid();
    const Vec3 lo = grid.lo();
    const Vec3 hi = grid.hi();
    const Real margin = 1e-9 * grid.dx();
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        for (int a = 0; a < m_state.dimension(); ++a) {
            const std::span<Real> x = set.x(a);
            const std::span<Real> vPrev = set.vPrev(a);
            const std::span<const Real> v = m_velocity.values(l, a);
            const bool wall = !grid.periodic(a);
            for (std::size_t p = 0; p < x.size(); ++p) {
                x[p] += dt * (b0 * v[p] - b1 * vPrev[p]);
                // AB2 can overshoot a wall; a particle stays inside the domain.
                if (wall) {
                    x[p] = std::clamp(x[p], lo[a] + margin, hi[a] - margin);
                }
                vPrev[p] = v[p];
            }
        }
    }
    m_state.particleDtPrev = dt;
    ++m_moves;
}

void ParticleMotion::migrate() {
    cubefsi::migrate(m_state.particles, m_migration);
}

} // namespace cubefsi
