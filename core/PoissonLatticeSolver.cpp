#include "core/PoissonLatticeSolver.hpp"

#include "core/base/CommCounters.hpp"

#include "core/PoissonLevel.hpp"
#include "core/base/Error.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <mpi.h>

namespace cubefsi {

struct PoissonLatticeSolver::Factor {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
};

PoissonLatticeSolver::PoissonLatticeSolver(const CubeGrid& grid, const Partition& partition,
                                           const Comm& comm, const BoundaryFill& fill,
                                           bool singular)
    : m_grid(grid), m_partition(partition), m_comm(comm), m_fill(fill), m_singular(singular),
      m_factor(std::make_unique<Factor>()) {
    if (partition.numParts() != comm.size()) {
        throw InternalError("PoissonLatticeSolver: the partition does not match the communicator");
    }
    // Allgatherv delivers rank 0's cubes first, each rank's in increasing id.
    std::vector<std::vector<int>> byRank(static_cast<std::size_t>(comm.size()));
    for (int c = 0; c < grid.numCubes(); ++c) {
        byRank[static_cast<std::size_t>(partition.owner(c))].push_back(c);
    }
    for (const auto& cubes : byRank) {
        m_cubesOfRank.push_back(static_cast<int>(cubes.size()));
        m_cubeOfSlot.insert(m_cubeOfSlot.end(), cubes.begin(), cubes.end());
    }
}

PoissonLatticeSolver::~PoissonLatticeSolver() = default;

std::vector<double> PoissonLatticeSolver::gather(const std::vector<double>& mine,
                                                 int valuesPerCube) const {
    const std::size_t numRanks = m_cubesOfRank.size();
    std::vector<int> counts(numRanks);
    std::vector<int> displs(numRanks);
    int offset = 0;
    for (std::size_t r = 0; r < numRanks; ++r) {
        counts[r] = m_cubesOfRank[r] * valuesPerCube;
        displs[r] = offset;
        offset += counts[r];
    }
    std::vector<double> slots(static_cast<std::size_t>(offset));
    countCollective(8.0 * static_cast<double>(slots.size()));
    MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, slots.data(),
                   counts.data(), displs.data(), MPI_DOUBLE, m_comm.raw());
    std::vector<double> global(slots.size());
    const auto v = static_cast<std::size_t>(valuesPerCube);
    for (std::size_t s = 0; s < m_cubeOfSlot.size(); ++s) {
        const auto cube = static_cast<std::size_t>(m_cubeOfSlot[s]);
        for (std::size_t m = 0; m < v; ++m) {
            global[cube * v + m] = slots[s * v + m];
        }
    }
    return global;
}

void PoissonLatticeSolver::factorise(const PoissonLevel& level) {
    if (level.n() != 1) {
        throw InternalError("PoissonLatticeSolver: the level must have one cell per cube");
    }
    const int dim = m_grid.dimension();
    m_h2 = level.h() * level.h();
    // Per cube: the diagonal and the couplings of the dim low faces.
    const int perCube = 1 + dim;
    std::vector<double> mine;
    mine.reserve(static_cast<std::size_t>(m_partition.numMyCubes() * perCube));
    for (int lc = 0; lc < m_partition.numMyCubes(); ++lc) {
        mine.push_back(level.diagonal().view(lc)(0, 0, 0));
        for (int a = 0; a < dim; ++a) {
            mine.push_back(level.coupling().view(lc, a)(0, 0, 0));
        }
    }
    const std::vector<double> all = gather(mine, perCube);

    const int numCubes = m_grid.numCubes();
    std::vector<Eigen::Triplet<double>> entries;
    auto add = [&](int row, int col, double value) {
        // The pinned cube keeps only its unit diagonal (symmetric pinning).
        if (m_singular && (row == 0 || col == 0)) {
            return;
        }
        entries.emplace_back(row, col, value);
    };
    for (int c = 0; c < numCubes; ++c) {
        const std::size_t base = static_cast<std::size_t>(c * perCube);
        add(c, c, all[base]);
        for (int a = 0; a < dim; ++a) {
            Offset low{{0, 0, 0}};
            low.d[a] = -1;
            const int nb = m_grid.neighbour(c, low);
            if (nb < 0) {
                continue; // domain boundary, already folded into the diagonal
            }
            const double beta = all[base + 1 + static_cast<std::size_t>(a)];
            add(c, nb, -beta);
            add(nb, c, -beta);
        }
    }
    if (m_singular) {
        entries.emplace_back(0, 0, 1.0);
    }
    Eigen::SparseMatrix<double> K(numCubes, numCubes);
    K.setFromTriplets(entries.begin(), entries.end());
    m_factor->ldlt.compute(K);
    if (m_factor->ldlt.info() != Eigen::Success) {
        throw NumericalError(
            "Poisson multigrid: the coarsest (cube lattice) operator could not be factorised");
    }
}

void PoissonLatticeSolver::solve(const Field& b, Field& x) const {
    std::vector<double> mine(static_cast<std::size_t>(m_partition.numMyCubes()));
    for (int lc = 0; lc < m_partition.numMyCubes(); ++lc) {
        mine[static_cast<std::size_t>(lc)] = b.view(lc)(0, 0, 0);
    }
    const std::vector<double> all = gather(mine, 1);
    const int numCubes = m_grid.numCubes();
    Eigen::VectorXd rhs(numCubes);
    double mean = 0.0;
    if (m_singular) {
        for (double v : all) {
            mean += v;
        }
        mean /= numCubes;
    }
    // (sum_f b_f x_nb - D x_c) / h^2 = b  <=>  K x = -h^2 b
    for (int c = 0; c < numCubes; ++c) {
        rhs[c] = -m_h2 * (all[static_cast<std::size_t>(c)] - mean);
    }
    if (m_singular) {
        rhs[0] = 0.0;
    }
    Eigen::VectorXd sol = m_factor->ldlt.solve(rhs);
    if (m_singular) {
        // A plain loop, not Eigen's vectorised reduction: same order everywhere.
        double solMean = 0.0;
        for (int c = 0; c < numCubes; ++c) {
            solMean += sol[c];
        }
        solMean /= numCubes;
        for (int c = 0; c < numCubes; ++c) {
            sol[c] -= solMean;
        }
    }
    for (int lc = 0; lc < m_partition.numMyCubes(); ++lc) {
        const int cube = m_partition.myCubes()[static_cast<std::size_t>(lc)];
        const FieldView v = x.view(lc);
        v(0, 0, 0) = sol[cube];
        // With one cell per cube, the ghost in direction o is cell o.d itself.
        for (const Offset& o : m_grid.offsets()) {
            const int nb = m_grid.neighbour(cube, o);
            if (nb >= 0) {
                v(o.d[0], o.d[1], o.d[2]) = sol[nb];
            }
        }
    }
    m_fill.fillScalar(x, ScalarBoundary::Pressure, 1);
}

} // namespace cubefsi
