#include "core/fluid/ViscousSolver.hpp"

#include "core/base/Error.hpp"
#include "core/state/CellLocation.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CellLoops.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cubefsi {

struct ViscousSolver::Component {
    Component(const CubeGrid& grid, const Partition& partition, const Comm& comm,
              const BoundaryFill& fill, const MultigridOptions& options, int m)
        : level(grid, partition, comm, fill, grid.cellsPerCube(), 1, grid.dx(),
                velocityComponentBoundary(m)),
          multigrid(level, comm, fill, false, options) {}
    PoissonLevel level;
    Multigrid multigrid;
};

ViscousSolver::ViscousSolver(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                             const BoundaryFill& fill, const PoissonConfig& poisson,
                             double tolerance, double theta)
    : m_grid(grid), m_partition(partition), m_comm(comm), m_tolerance(tolerance),
      m_maxIterations(poisson.maxIterations), m_theta(theta),
      m_delta("viscous_correction", CubeLayout{grid.dimension(), grid.cellsPerCube(), 1},
              partition.numMyCubes()),
      m_defect("viscous_defect", CubeLayout{grid.dimension(), grid.cellsPerCube(), 1},
               partition.numMyCubes()) {
    if (!(theta > 0.0 && theta <= 1.0) || !(tolerance > 0.0)) {
        throw InternalError("ViscousSolver: theta must be in (0, 1] and the tolerance positive");
    }
    const MultigridOptions options = MultigridOptions::fromConfig(poisson);
    for (int m = 0; m < grid.dimension(); ++m) {
        m_components.push_back(
            std::make_unique<Component>(grid, partition, comm, fill, options, m));
    }
}

ViscousSolver::~ViscousSolver() = default;

bool ViscousSolver::stiff() const {
    return std::any_of(m_contraction.begin(), m_contraction.end(),
                       [](double c) { return c > kSmootherOnlyContraction; });
}

void ViscousSolver::setCoefficients(const Field& density, const Field& viscosity, double dt,
                                    bool mixtureChanged) {
    if (!mixtureChanged && dt == m_dt && m_density == &density && m_viscosity == &viscosity) {
        return;
    }
    m_density = &density;
    m_viscosity = &viscosity;
    m_dt = dt;
    m_contraction.assign(static_cast<std::size_t>(m_grid.dimension()), 0.0);
    const int dim = m_grid.dimension();
    const CubeLayout& L = m_delta.layout();
    for (int m = 0; m < dim; ++m) {
        PoissonLevel& level = m_components[static_cast<std::size_t>(m)]->level;
        Field& coupling = level.rawCoupling();
        Field& alpha = level.rawCellTerm();
        forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
            const ConstFieldView mu = viscosity.view(cube.local);
            const ConstFieldView rho = density.view(cube.local);
            for (int a = 0; a < dim; ++a) {
                const Axis e(a);
                const Real weight = (a == m ? 2.0 : 1.0) * 0.5 * m_theta;
                const FieldView c = coupling.view(cube.local, a);
                // Boundary faces included (finalise folds them).
                forEachFace(L, a, [&](int i, int j, int k) {
                    c(i, j, k) = weight * (mu(i, j, k) + mu(i - e.di, j - e.dj, k - e.dk));
                });
            }
            const FieldView al = alpha.view(cube.local);
            forEachCell(L, [&](int i, int j, int k) { al(i, j, k) = rho(i, j, k) / dt; });
        });
        m_components[static_cast<std::size_t>(m)]->multigrid.setOperatorFromRawFinest();
        m_contraction[static_cast<std::size_t>(m)] = m_comm.max(level.maxJacobiContraction());
    }
}

std::vector<double> ViscousSolver::defect(int m, const Field& u, const Field& rhs) {
    const int dim = m_grid.dimension();
    const Real invH2 = 1.0 / (m_grid.dx() * m_grid.dx());
    const Real invDt = 1.0 / m_dt;
    const Real theta = m_theta;
    std::vector<double> rhsSquares(static_cast<std::size_t>(m_partition.numMyCubes()), 0.0);
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const ConstFieldView um = u.view(cube.local, m);
        const ConstFieldView b = rhs.view(cube.local, m);
        const ConstFieldView mu = m_viscosity->view(cube.local);
        const ConstFieldView rho = m_density->view(cube.local);
        const FieldView out = m_defect.view(cube.local);
        double squares = 0.0;
        forEachCell(m_defect.layout(), [&](int i, int j, int k) {
            // theta D_m u at the cell, from the ghosts as they are
            // (the boundary values of the new time).
            Real diffusion = 0.0;
            for (int a = 0; a < dim; ++a) {
                const Axis e(a);
                const Real c = a == m ? 1.0 : 0.5;
                const int li = i - e.di, lj = j - e.dj, lk = k - e.dk;
                const int ri = i + e.di, rj = j + e.dj, rk = k + e.dk;
                diffusion += c * ((mu(i, j, k) + mu(ri, rj, rk)) * (um(ri, rj, rk) - um(i, j, k)) -
                                  (mu(li, lj, lk) + mu(i, j, k)) * (um(i, j, k) - um(li, lj, lk)));
            }
            const Real hu = rho(i, j, k) * invDt * um(i, j, k) - theta * diffusion * invH2;
            out(i, j, k) = hu - b(i, j, k); // -(rhs - H u)
            squares += b(i, j, k) * b(i, j, k);
        });
        rhsSquares[static_cast<std::size_t>(cube.local)] = squares;
    });
    return rhsSquares;
}

ViscousStats ViscousSolver::solve(Field& u, const Field& rhs) {
    if (!m_density || !m_viscosity) {
        throw InternalError("ViscousSolver::solve called before setCoefficients");
    }
    ViscousStats stats;
    const int dim = m_grid.dimension();
    for (int m = 0; m < dim; ++m) {
        Component& c = *m_components[static_cast<std::size_t>(m)];
        const double rhsNorm = std::sqrt(c.level.globalSum(defect(m, u, rhs)));
        const double limit = m_tolerance * rhsNorm;
        m_delta.fill(0.0);
        double residual = std::sqrt(c.level.globalSum(c.level.squares(m_defect, 0.0)));
        int cycles = 0;
        const bool sweepsOnly =
            m_contraction[static_cast<std::size_t>(m)] <= kSmootherOnlyContraction;
        while (residual > limit && cycles < m_maxIterations) {
            if (sweepsOnly) {
                // Gauss-Seidel order (no over-relaxation: the contraction is
                // already small), both colours, ghosts refreshed after each.
                c.level.relax(m_delta, m_defect, 0, 1.0);
                c.level.exchange(m_delta);
                c.level.relax(m_delta, m_defect, 1, 1.0);
                c.level.exchange(m_delta);
            } else {
                c.multigrid.vcycle(m_delta, m_defect);
            }
            ++cycles;
            residual =
                std::sqrt(c.level.globalSum(c.level.residualSquares(m_delta, m_defect, 0.0)));
            if (!std::isfinite(residual)) {
                break;
            }
        }
        if (!(residual <= limit)) {
            std::ostringstream s;
            s << "viscous solver: velocity component "
              << "xyz"[m] << " " << (std::isfinite(residual) ? "not converged" : "NaN/Inf")
              << " after " << cycles << (sweepsOnly ? " red-black sweeps" : " V-cycles")
              << " (relative residual " << residual / std::max(rhsNorm, 1e-300) << ", tolerance "
              << m_tolerance << ")";
            if (!std::isfinite(residual)) {
                // A right-hand side beyond double range, or a correction that blew up.
                const bool badRhs = !std::isfinite(rhsNorm);
                s << "; in the " << (badRhs ? "right-hand side" : "correction") << ", "
                  << (badRhs ? describeWorstValue(m_grid, m_partition, m_comm, rhs, m)
                             : describeWorstValue(m_grid, m_partition, m_comm, m_delta));
            }
            throw NumericalError(s.str());
        }
        stats.iterations += cycles;
        stats.relativeResidual =
            std::max(stats.relativeResidual, rhsNorm > 0.0 ? residual / rhsNorm : 0.0);
        if (cycles == 0) {
            continue;
        }
        forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
            add(m_delta.layout(), u.view(cube.local, m), m_delta.cview(cube.local));
        });
    }
    return stats;
}

} // namespace cubefsi
