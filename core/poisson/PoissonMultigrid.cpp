#include "core/poisson/PoissonMultigrid.hpp"

namespace cubefsi {

PoissonMultigrid::PoissonMultigrid(const PoissonConfig& config, const CubeGrid& grid,
                                   const Partition& partition, const Comm& comm,
                                   HaloExchanger& halo, const BoundaryFill& fill)
    : PoissonSolverBase(config, grid, partition, comm, halo, fill),
      m_mg(m_fine, comm, fill, m_singular, MultigridOptions::fromConfig(config)) {}

void PoissonMultigrid::setDensity(const Field& density) {
    m_mg.setDensity(density);
    markDensitySet();
}

PoissonStats PoissonMultigrid::iterate(Field& p) {
    PoissonStats stats;
    stats.relativeResidual = currentResidual(p, 0);
    while (!reached(stats.relativeResidual) && stats.iterations < m_config.maxIterations) {
        m_mg.vcycle(p, m_b);
        ++stats.iterations;
        stats.relativeResidual = currentResidual(p, stats.iterations);
    }
    stats.converged = reached(stats.relativeResidual);
    return stats;
}

} // namespace cubefsi
