#include "core/solid/Contact.hpp"

#include "core/base/ExactSum.hpp"
#include "cube/CellLoops.hpp"

#include <algorithm>
#include <cmath>

namespace cubefsi {

Contact::Contact(const std::vector<SolidConfig>& solids, const ContactConfig& contact,
                 const BoundaryConfig& boundary, const SimulationState& state, const Comm& comm,
                 SolidWorkspace& work, BoundaryFill& fill)
    : m_state(state), m_comm(comm), m_work(work), m_fill(fill),
      m_numBodies(static_cast<int>(solids.size())), m_forcesOn(contact.enabled),
      m_cellWalls(contact.enabled && contact.walls == WallContact::Cells),
      m_bodies(solids, contact, boundary, state), m_cellWall(solids, contact, boundary, state),
      m_fraction("contact_fraction", work.layout, state.partition().numMyCubes(), 1),
      m_groupFraction("contact_group_fraction", work.layout,
                      m_cellWalls && solids.size() > 1 ? state.partition().numMyCubes() : 0, 1),
      m_forcePerVolume(solids.size(), Vec3::Zero()) {}

void Contact::update(long long moves) {
    depositFraction(kAllBodies, m_fraction);
    m_work.halo.exchange({&m_fraction});
    m_fill.fillScalar(m_fraction, ScalarBoundary::ZeroGradient);
    m_work.transfer.interpolateCells(m_fraction, m_state.particles, m_particleFraction);
    m_bodies.evaluate(m_comm, m_particleFraction);
    if (m_cellWalls) {
        m_bodies.addWallForces(cellWallForces());
    }
    if (m_forcesOn) {
        forcesPerVolume();
    }
    m_updatedAt = moves;
}

void Contact::depositFraction(BodySelection select, Field& phi) {
    m_work.depositVolume(m_state.particles, select, phi);
    const Real invCell = 1.0 / std::pow(m_state.grid().dx(), m_state.dimension());
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const FieldView v = phi.view(cube.local);
        forEachCell(m_state.layout(), [&](int i, int j, int k) { v(i, j, k) *= invCell; });
    });
}

std::vector<Vec3> Contact::cellWallForces() {
    const auto bodies = static_cast<std::size_t>(m_numBodies);
    std::vector<ExactSum> sums(3 * bodies);
    if (bodies == 1) {
        m_cellWall.add(m_fraction, m_fraction, nullptr, 0, sums);
    } else {
        // Each body's share, a group's deposit at a time (BodyGroups),
        // skipping groups that cannot reach the wall rows.
        const BodyGroups& groups = m_work.groups;
        for (int g = 0; g < groups.numGroups(); ++g) {
            const std::span<const int> members = groups.members(g);
            if (std::none_of(members.begin(), members.end(), [&](int b) {
                    return m_cellWall.reachesRows(groups.boxLo(b), groups.boxHi(b));
                })) {
                continue;
            }
            depositFraction(BodySelection(groups.groupOfBody(), g), m_groupFraction);
            m_cellWall.add(m_fraction, m_groupFraction, &groups, g, sums);
        }
    }
    const std::vector<double> total = m_comm.sumExactly(sums);
    std::vector<Vec3> forces(bodies, Vec3::Zero());
    for (std::size_t b = 0; b < bodies; ++b) {
        forces[b] = Vec3(total[3 * b], total[3 * b + 1], total[3 * b + 2]);
    }
    return forces;
}

void Contact::forcesPerVolume() {
    const ParticleContainer& particles = m_state.particles;
    // Each body's volume, summed exactly: the same on every partition. The
    // deposit of phi_b conserves it, so (F_b / V_b) phi_b carries F_b in all.
    const auto bodies = static_cast<std::size_t>(m_numBodies);
    std::vector<ExactSum> sums(bodies);
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            sums[static_cast<std::size_t>(set.bodies()[p])].add(set.volume()[p]);
        }
    }
    const std::vector<double> volume = m_comm.sumExactly(sums);
    m_forcePerVolume.assign(bodies, Vec3::Zero());
    for (std::size_t b = 0; b < bodies; ++b) {
        if (volume[b] > 0.0) {
            m_forcePerVolume[b] = m_bodies.forces()[b] / volume[b];
        }
    }
}

} // namespace cubefsi
