#include "core/poisson/RedBlackSor.hpp"

#include "cube/CubeGrid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cubefsi {

namespace {

Real automaticOmega(const CubeGrid& grid) {
    Real extent = 0.0;
    for (int a = 0; a < grid.dimension(); ++a) {
        extent = std::max(extent, grid.dx() * grid.cellsPerCube() *
                                      grid.cubes()[static_cast<std::size_t>(a)]);
    }
    return 2.0 / (1.0 + std::sin(std::numbers::pi * grid.dx() / extent));
}

} // namespace

RedBlackSor::RedBlackSor(const PoissonConfig& config, const CubeGrid& grid,
                         const Partition& partition, const Comm& comm, HaloExchanger& halo,
                         const BoundaryFill& fill)
    : PoissonSolverBase(config, grid, partition, comm, halo, fill),
      m_omega(config.sorOmega > 0.0 ? config.sorOmega : automaticOmega(grid)) {}

void RedBlackSor::setDensity(const Field& density) {
    m_fine.setRawFromDensity(density);
    m_fine.finalise();
    markDensitySet();
}

PoissonStats RedBlackSor::iterate(Field& p) {
    PoissonStats stats;
    stats.relativeResidual = currentResidual(p, 0);
    if (reached(stats.relativeResidual)) {
        stats.converged = true;
        return stats;
    }
    for (int it = 1; it <= m_config.maxIterations; ++it) {
        m_fine.relax(p, m_b, 0, m_omega);
        m_fine.exchange(p);
        m_fine.relax(p, m_b, 1, m_omega);
        m_fine.exchange(p);
        if (it % kCheckEvery == 0 || it == m_config.maxIterations) {
            stats.iterations = it;
            stats.relativeResidual = currentResidual(p, it);
            if (reached(stats.relativeResidual)) {
                stats.converged = true;
                return stats;
            }
        }
    }
    return stats;
}

} // namespace cubefsi
