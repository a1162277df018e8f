#include "core/solid/VelocityGradientKinematics.hpp"

#include "core/base/Ab2.hpp"

#include <Eigen/Dense>

namespace cubefsi {

VelocityGradientKinematics::VelocityGradientKinematics(SimulationState& state, SolidWorkspace& work,
                                                       BoundaryFill& boundary)
    : m_state(state), m_model(state, work.layout, work.halo, boundary, work.transfer) {}

std::vector<KinematicsStage> VelocityGradientKinematics::stages() {
    return {
        // A cube's own faces 0..n are valid after the correction.
        {KinematicsPlace::AfterParticleVelocity, "velocity_gradient", "L^n = grad u at x^n",
         [this](double) { m_model.sampleGradient(); }},
        // With the AB2 weights of the particles' move of this step (the
        // particles are those L was sampled at).
        {KinematicsPlace::BeforeParticleMove, "cauchy_green", "B^{n+1} by AB2",
         [this](double dt) { m_model.advance(dt, ab2Weights(dt, m_state.particleDtPrev)); }},
    };
}

void VelocityGradientKinematics::particleStress(const std::vector<Material>& materials) {
    ParticleContainer& particles = m_state.particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        const std::span<const int> body = set.bodies();
        for (std::size_t p = 0; p < set.size(); ++p) {
            Eigen::Matrix3d B;
            for (int r = 0; r < 3; ++r) {
                for (int c = r; c < 3; ++c) {
                    B(r, c) = B(c, r) = set.leftCauchyGreen(stressIndex(r, c))[p];
                }
            }
            // F with F F^T = B: the lower Cholesky factor (B is symmetric
            // positive definite while the motion is); zero otherwise, so
            // det F = 0 in the diagnostics flags the particle.
            const Eigen::LLT<Eigen::Matrix3d> factor(B);
            const Eigen::Matrix3d F = factor.info() == Eigen::Success
                                          ? Eigen::Matrix3d(factor.matrixL())
                                          : Eigen::Matrix3d::Zero();
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    set.defGrad(ParticleSet::defGradIndex(r, c))[p] = F(r, c);
                }
            }
            storeNeoHookeanStress(set, p, materials[static_cast<std::size_t>(body[p])].shearModulus,
                                  B);
        }
    }
}

} // namespace cubefsi
