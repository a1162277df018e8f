// ReferenceMapKinematics (solid_model.deformation: reference_map, the
// default): the particles carry the reference map X. Two stages after the
// migration, X to the cells and F^-1 = dX/dx there (DeformationGradient:
// differences of the particles' mean maps, exact for affine maps, extended
// two cells), then F back at the particles (masked: valid and extended cells
// only), B = F F^T and sigma_p = G (B - I).
#pragma once

#include "core/solid/DeformationGradient.hpp"
#include "core/solid/Kinematics.hpp"

namespace cubefsi {

class ReferenceMapKinematics final : public Kinematics {
public:
    ReferenceMapKinematics(const SolidModelConfig& model, int bodies, SimulationState& state,
                           const Comm& comm, SolidWorkspace& work, BoundaryFill& boundary);

    std::vector<KinematicsStage> stages() override;
    void particleStress(const std::vector<Material>& materials) override;
    long long unsupportedParticles() const override { return m_unsupported; }
    const DeformationGradient* cellDeformation() const override { return &m_deformation; }
    void referenceMapAtCells(Field& out) const override { m_deformation.referenceMapAtCells(out); }

private:
    SimulationState& m_state;
    Comm m_comm;
    SolidWorkspace& m_work;
    DeformationGradient m_deformation;
    long long m_unsupported = 0;
};

} // namespace cubefsi
