#include "core/poisson/MgCg.hpp"

#include "cube/CellLoops.hpp"
#include "cube/Partition.hpp"

#include <cmath>

namespace cubefsi {

namespace {

// CG needs a symmetric preconditioner: restriction proportional to P^T.
MultigridOptions symmetric(MultigridOptions options) {
    options.restriction = MultigridOptions::Restriction::Transposed;
    return options;
}

} // namespace

MgCg::MgCg(const PoissonConfig& config, const CubeGrid& grid, const Partition& partition,
           const Comm& comm, HaloExchanger& halo, const BoundaryFill& fill)
    : PoissonSolverBase(config, grid, partition, comm, halo, fill),
      m_mg(m_fine, comm, fill, m_singular, symmetric(MultigridOptions::fromConfig(config))),
      m_r("mgcg_r", m_fine.layout(), partition.numMyCubes()),
      m_z("mgcg_z", m_fine.layout(), partition.numMyCubes()),
      m_d("mgcg_d", m_fine.layout(), partition.numMyCubes()),
      m_q("mgcg_q", m_fine.layout(), partition.numMyCubes()) {}

void MgCg::setDensity(const Field& density) {
    m_mg.setDensity(density);
    markDensitySet();
}

double MgCg::precondition(int iterations) {
    m_z.fill(0.0);
    m_mg.vcycle(m_z, m_r);
    const double rz = m_fine.globalSum(m_fine.dots(m_r, m_z));
    if (!std::isfinite(rz)) {
        throwNonFinite(m_z, "preconditioned residual", iterations);
    }
    return rz;
}

PoissonStats MgCg::iterate(Field& p) {
    PoissonStats stats;
    m_fine.residual(p, m_b, m_r);
    stats.relativeResidual = residualRatio(m_r, 0);
    if (reached(stats.relativeResidual)) {
        stats.converged = true;
        return stats;
    }
    double rz = precondition(0);
    scaleAdd(m_d, 0.0, m_z);
    while (stats.iterations < m_config.maxIterations) {
        ++stats.iterations;
        m_fine.exchange(m_d);
        m_fine.apply(m_d, m_q);
        const double dq = m_fine.globalSum(m_fine.dots(m_d, m_q));
        // A and the V-cycle are both negative definite, so rz / dq > 0.
        const double alpha = rz / dq;
        axpy(p, alpha, m_d);
        axpy(m_r, -alpha, m_q);
        stats.relativeResidual = residualRatio(m_r, stats.iterations);
        if (reached(stats.relativeResidual)) {
            m_fine.exchange(p);
            stats.relativeResidual = currentResidual(p, stats.iterations);
            if (reached(stats.relativeResidual)) {
                stats.converged = true;
                return stats;
            }
            // The recursive residual drifted from the true one: restart.
            m_fine.residual(p, m_b, m_r);
            rz = precondition(stats.iterations);
            scaleAdd(m_d, 0.0, m_z);
            continue;
        }
        const double rzNew = precondition(stats.iterations);
        const double beta = rzNew / rz;
        rz = rzNew;
        scaleAdd(m_d, beta, m_z);
    }
    return stats;
}

} // namespace cubefsi
