#include "core/solid/StressRoughness.hpp"

#include "core/base/ExactSum.hpp"
#include "cube/CellLoops.hpp"

#include <cmath>

namespace cubefsi {

StressRoughness::StressRoughness(const std::vector<SolidConfig>& solids,
                                 const SimulationState& state, const CubeLayout& layout,
                                 HaloExchanger& halo, BoundaryFill& boundary,
                                 ParticleTransfer& transfer)
    : m_state(state), m_halo(halo), m_boundary(boundary), m_transfer(transfer),
      m_dim(state.dimension()),
      m_boundaryParticles(solids, state.dimension(), 2.0 * state.grid().dx()),
      m_weight("roughness_weight", layout, state.partition().numMyCubes(), 1),
      m_mean("roughness_mean", layout, state.partition().numMyCubes(),
             state.dimension() * (state.dimension() + 1) / 2),
      m_mask("roughness_mask", layout, state.partition().numMyCubes(), 1) {
    for (int a = 0; a < m_dim; ++a) {
        for (int b = a; b < m_dim; ++b) {
            m_components.push_back(stressIndex(a, b));
        }
    }
}

StressQuality StressRoughness::measure(const Comm& comm) {
    const ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_weight.layout();
    ParticleColumns columns(particles);
    for (const int c : m_components) {
        columns.addStress(c);
    }
    m_transfer.depositToCells(particles, columns, m_weight, m_mean);
    m_transfer.completeDeposit(m_halo, DepositFields{&m_weight, &m_mean, kCellCentred});
    const int numComponents = static_cast<int>(m_components.size());
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView w = m_weight.cview(cube.local);
        const FieldView mask = m_mask.view(cube.local);
        forEachCell(L, [&](int i, int j, int k) { mask(i, j, k) = w(i, j, k) > 0.0 ? 1.0 : 0.0; });
        for (int c = 0; c < numComponents; ++c) {
            const FieldView q = m_mean.view(cube.local, c);
            forEachCell(L, [&](int i, int j, int k) {
                q(i, j, k) = w(i, j, k) > 0.0 ? q(i, j, k) / w(i, j, k) : 0.0;
            });
        }
    });
    m_halo.exchange({&m_mean, &m_mask});
    m_boundary.fillScalar(m_mean, ScalarBoundary::ZeroGradient, 1);
    m_boundary.fillScalar(m_mask, ScalarBoundary::ZeroGradient, 1);
    m_transfer.interpolateCellsMasked(m_mean, m_mask, particles, m_smooth);

    // Squared differences, exactly summed per group: 0 interface, 1 interior.
    std::vector<ExactSum> sums(2);
    long long counts[2] = {0, 0};
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            double squared = 0.0;
            for (int c = 0; c < numComponents; ++c) {
                const int component = m_components[static_cast<std::size_t>(c)];
                const double difference = set.sigma(component)[p] - m_smooth.values(l, c)[p];
                squared +=
                    (component < 3 ? 1.0 : 2.0) * difference * difference; // off-diagonals twice
            }
            const int group = m_boundaryParticles.near(set, p) ? 0 : 1;
            sums[static_cast<std::size_t>(group)].add(squared);
            ++counts[group];
        }
    }
    const std::vector<double> totals = comm.sumExactly(sums);
    StressQuality out;
    out.interfaceParticles = comm.sum(counts[0]);
    out.interiorParticles = comm.sum(counts[1]);
    const auto rms = [](double sum, long long n) {
        return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
    };
    out.interfaceRoughness = rms(totals[0], out.interfaceParticles);
    out.interiorRoughness = rms(totals[1], out.interiorParticles);
    return out;
}

} // namespace cubefsi
