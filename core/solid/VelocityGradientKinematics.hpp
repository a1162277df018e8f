// VelocityGradientKinematics (solid_model.deformation: velocity_gradient):
// the particles carry B (VelocityGradientModel). Two stages: L^n = grad u at
// the particles with the fluid's u^n, and B^{n+1} by AB2 before the particles
// move. particleStress() takes sigma_p = G (B - I) from the particle's B; its
// F work array then holds the Cholesky factor of B, a deformation gradient
// with that B (the model does not know the rotation), so det F = sqrt(det B)
// as in the reference-map model.
#pragma once

#include "core/solid/Kinematics.hpp"
#include "core/solid/VelocityGradientModel.hpp"

namespace cubefsi {

class VelocityGradientKinematics final : public Kinematics {
public:
    VelocityGradientKinematics(SimulationState& state, SolidWorkspace& work,
                               BoundaryFill& boundary);

    std::vector<KinematicsStage> stages() override;
    void particleStress(const std::vector<Material>& materials) override;
    long long unsupportedParticles() const override { return 0; } // every particle has its own B
    const DeformationGradient* cellDeformation() const override { return nullptr; }
    void referenceMapAtCells(Field& out) const override { out.fill(0.0); }

private:
    SimulationState& m_state;
    VelocityGradientModel m_model;
};

} // namespace cubefsi
