#include "core/solid/ReferenceMapKinematics.hpp"

#include <Eigen/Dense>

namespace cubefsi {

ReferenceMapKinematics::ReferenceMapKinematics(const SolidModelConfig& model, int bodies,
                                               SimulationState& state, const Comm& comm,
                                               SolidWorkspace& work, BoundaryFill& boundary)
    : m_state(state), m_comm(comm), m_work(work),
      m_deformation(bodies, model.edgeDifferences, state, work.layout, work.halo, boundary,
                    work.transfer) {}

std::vector<KinematicsStage> ReferenceMapKinematics::stages() {
    return {
        {KinematicsPlace::AfterMigration, "reference_map_to_cells", "X to cells",
         [this](double) { m_deformation.referenceMapToCells(m_work.groups); }},
        // The work scratch holds the folded sums w V between the two passes.
        {KinematicsPlace::AfterMigration, "deformation_gradient", "F^-1 = dX/dx, F",
         [this](double) { m_deformation.differentiate(m_work.cellScratch); }},
    };
}

void ReferenceMapKinematics::particleStress(const std::vector<Material>& materials) {
    ParticleContainer& particles = m_state.particles;
    const int d = m_state.dimension();
    // F straight into the particles' work arrays (row-major d x d components).
    const long long unsupported = m_work.transfer.interpolateCellsMasked(
        m_deformation.values(), m_deformation.mask(), particles, [&](int l, int c) {
            return particles.set(l).defGrad(ParticleSet::defGradIndex(c / d, c % d));
        });
    m_unsupported = m_comm.sum(unsupported);
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        const std::span<const int> body = set.bodies();
        for (std::size_t p = 0; p < set.size(); ++p) {
            Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
            bool known = false;
            for (int r = 0; r < d; ++r) {
                for (int c = 0; c < d; ++c) {
                    F(r, c) = set.defGrad(ParticleSet::defGradIndex(r, c))[p];
                    known = known || F(r, c) != 0.0;
                }
            }
            if (!known) {
                F = Eigen::Matrix3d::Identity(); // no valid cell near: unstressed
            }
            const Eigen::Matrix3d B = F * F.transpose();
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    set.defGrad(ParticleSet::defGradIndex(r, c))[p] = F(r, c);
                }
                for (int c = r; c < 3; ++c) {
                    set.leftCauchyGreen(stressIndex(r, c))[p] = B(r, c);
                }
            }
            storeNeoHookeanStress(set, p, materials[static_cast<std::size_t>(body[p])].shearModulus,
                                  B);
        }
    }
}

} // namespace cubefsi
