#include "core/poisson/PoissonSolverBase.hpp"

#include "core/base/Error.hpp"
#include "core/state/CellLocation.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CellLoops.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace cubefsi {

namespace {

bool anyOutflow(const CubeGrid& grid, const BoundaryFill& fill) {
    for (int face = 0; face < 2 * grid.dimension(); ++face) {
        if (fill.face(face).type == FaceType::Outflow && !grid.periodic(faceAxis(face))) {
            return true;
        }
    }
    return false;
}

} // namespace

PoissonSolverBase::PoissonSolverBase(const PoissonConfig& config, const CubeGrid& grid,
                                     const Partition& partition, const Comm& comm,
                                     HaloExchanger& halo, const BoundaryFill& fill)
    : m_config(config), m_grid(grid), m_partition(partition), m_fill(fill),
      m_singular(!anyOutflow(grid, fill)),
      m_fine(grid, partition, comm, fill, grid.cellsPerCube(), halo.layout().ghost, grid.dx()),
      m_b("poisson_rhs", halo.layout(), partition.numMyCubes()), m_comm(comm), m_halo(halo) {
    const CubeLayout& L = halo.layout();
    if (L.dim != grid.dimension() || L.n != grid.cellsPerCube() || L.ghost < 1) {
        throw InternalError("PoissonSolver: the halo exchanger does not have the state layout");
    }
}

double PoissonSolverBase::loadRhs(const Field& rhs) {
    if (!(rhs.layout() == m_b.layout()) || rhs.numCubes() != m_b.numCubes()) {
        throw InternalError("PoissonSolver: rhs field '" + rhs.name() +
                            "' does not have the state layout");
    }
    m_b.data() = rhs.data();
    if (!m_singular) {
        return std::sqrt(m_fine.globalSum(m_fine.squares(m_b, 0.0)));
    }
    // Compatibility: with no Dirichlet face, A's range is the zero-mean
    // functions (all cells have the same volume).
    const double before = std::sqrt(m_fine.globalSum(m_fine.squares(m_b, 0.0)));
    const double mean = m_fine.globalSum(m_fine.sums(m_b)) / static_cast<double>(m_grid.numCells());
    subtract(m_b, mean);
    const double after = std::sqrt(m_fine.globalSum(m_fine.squares(m_b, 0.0)));
    // A constant rhs projects to rounding noise, which no solver can reduce by
    // the tolerance: that is the zero right-hand side.
    return after <= 64.0 * std::numeric_limits<double>::epsilon() * before ? 0.0 : after;
}

void PoissonSolverBase::throwNonFinite(const Field& f, const char* fieldName, int iterations,
                                       const std::string& detail) const {
    std::ostringstream s;
    s << "pressure solver " << name() << ": NaN/Inf in the " << fieldName;
    if (iterations > 0) {
        s << " after " << iterations << " iterations";
    }
    s << detail << "; " << describeWorstValue(m_grid, m_partition, m_comm, f);
    throw NumericalError(s.str());
}

void PoissonSolverBase::checkFinite(double relative, int iterations, const Field& f,
                                    const char* fieldName) const {
    if (!std::isfinite(relative)) {
        std::ostringstream s;
        s << " (relative residual " << relative << ")";
        throwNonFinite(f, fieldName, iterations, s.str());
    }
}

double PoissonSolverBase::currentResidual(const Field& p, int iterations) const {
    const double rel = std::sqrt(m_fine.globalSum(m_fine.residualSquares(p, m_b, 0.0))) / m_bNorm;
    checkFinite(rel, iterations, p, "solution");
    return rel;
}

double PoissonSolverBase::residualRatio(const Field& r, int iterations) const {
    const double rel = std::sqrt(m_fine.globalSum(m_fine.squares(r, 0.0))) / m_bNorm;
    checkFinite(rel, iterations, r, "residual");
    return rel;
}

PoissonStats PoissonSolverBase::solve(Field& p, const Field& rhs) {
    if (!m_hasDensity) {
        throw InternalError("PoissonSolver::solve called before setDensity");
    }
    if (!(p.layout() == m_b.layout()) || p.numCubes() != m_b.numCubes()) {
        throw InternalError("PoissonSolver: p field '" + p.name() +
                            "' does not have the state layout");
    }
    m_bNorm = loadRhs(rhs);
    if (!std::isfinite(m_bNorm)) {
        // The given rhs, not m_b: a mean projection spreads one NaN everywhere.
        throwNonFinite(rhs, "right-hand side", 0);
    }
    if (m_bNorm == 0.0) {
        p.fill(0.0); // the solution; its ghosts (all zero) are valid too
        return PoissonStats{0, 0.0, true};
    }
    m_fine.exchange(p);
    const PoissonStats stats = iterate(p);
    if (!stats.converged) {
        std::ostringstream s;
        s << "pressure solver " << name() << ": not converged after " << stats.iterations
          << " iterations (relative residual " << stats.relativeResidual << ", tolerance "
          << m_config.tolerance << ")";
        throw NumericalError(s.str());
    }
    if (m_singular) {
        // Only differences of p are defined: return the zero-mean solution.
        const double mean =
            m_fine.globalSum(m_fine.sums(p)) / static_cast<double>(m_grid.numCells());
        subtract(p, mean);
    }
    m_halo.exchange(p);
    m_fill.fillScalar(p, ScalarBoundary::Pressure);
    return stats;
}

void PoissonSolverBase::residual(const Field& p, const Field& rhs, Field& r) const {
    m_fine.residual(p, rhs, r);
}

double PoissonSolverBase::relativeResidual(const Field& p, const Field& rhs) const {
    const double shift =
        m_singular ? m_fine.globalSum(m_fine.sums(rhs)) / static_cast<double>(m_grid.numCells())
                   : 0.0;
    const double den = m_fine.globalSum(m_fine.squares(rhs, shift));
    if (den == 0.0) {
        return 0.0;
    }
    return std::sqrt(m_fine.globalSum(m_fine.residualSquares(p, rhs, shift)) / den);
}

} // namespace cubefsi
