// StressRoughness: how noisy the particles' stress is near a body's boundary
// and inside it, the measure by which the two deformation models are compared
// (docs/method.md, "Stress quality").
//
// The smooth stress a particle is compared with is the local mean of its
// neighbours: the stress deposited to the cells with the tent weights and
// normalised by the weights (sum w V sigma / sum w V, the cells' weighted
// mean, without the volume-fraction scaling of the stress transfer), then
// interpolated back to the particle with the tent weights over the cells that
// hold particles. It is a smoothing over about two cells; for a smooth stress
// it differs from sigma_p by O(h^2) inside and O(h grad sigma) at the edge.
// Roughness = RMS over particles of |sigma_p - mean_p| (Frobenius norm),
// separately over the particles near the boundary and the rest.
//
// A particle is near the boundary when its reference position X lies within
// 2h of the outside of its body's shape (ReferenceBoundary): a property of
// the reference configuration, so the two groups are the same particles all
// run long and in both models. The means mix bodies
// that share cells (contact); sums are exact, so the result does not depend
// on the partition.
#pragma once

#include "core/base/Comm.hpp"
#include "core/solid/ReferenceBoundary.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "particles/Transfer.hpp"

#include <vector>

namespace cubefsi {

struct StressQuality {
    double interfaceRoughness = 0.0; // RMS |sigma_p - mean_p| within 2h of the boundary
    double interiorRoughness = 0.0;  // the same over the other particles
    long long interfaceParticles = 0, interiorParticles = 0;
};

class StressRoughness {
public:
    // layout and halo: the solid model's one-ghost work layout and its halo.
    StressRoughness(const std::vector<SolidConfig>& solids, const SimulationState& state,
                    const CubeLayout& layout, HaloExchanger& halo, BoundaryFill& boundary,
                    ParticleTransfer& transfer);

    // From the particles' current sigma (collective).
    StressQuality measure(const Comm& comm);

private:
    const SimulationState& m_state;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    ParticleTransfer& m_transfer;
    int m_dim;
    ReferenceBoundary m_boundaryParticles; // within 2h of the reference boundary
    std::vector<int> m_components;         // the stress components compared (StressComponent)
    Field m_weight, m_mean, m_mask;
    ParticleValues m_smooth;
};

} // namespace cubefsi
