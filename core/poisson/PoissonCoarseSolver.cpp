#include "core/poisson/PoissonCoarseSolver.hpp"

#include "core/base/Error.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CellLoops.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <string>

namespace cubefsi {

struct PoissonCoarseSolver::Factor {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    int analysedUnknowns = -1;
};

PoissonCoarseSolver::PoissonCoarseSolver(const CubeGrid& grid, const Partition& partition,
                                         const Comm& comm, const BoundaryFill& fill,
                                         ScalarBoundary kind, bool singular)
    : m_grid(grid), m_partition(partition), m_fill(fill), m_kind(kind), m_singular(singular),
      m_gather(grid, partition, comm), m_factor(std::make_unique<Factor>()) {}

PoissonCoarseSolver::~PoissonCoarseSolver() = default;

namespace {

// Local index of cell (i, j, k) of a cube with n cells per side.
inline int cellIndex(int i, int j, int k, int n) {
    return i + n * (j + n * k);
}

} // namespace

void PoissonCoarseSolver::factorise(const PoissonLevel& level) {
    const int dim = m_grid.dimension();
    const int n = level.n();
    const int nz = dim == 3 ? n : 1;
    m_n = n;
    m_cells = n * n * nz;
    m_h2 = level.h() * level.h();
    // Per cell: the diagonal and the couplings of its dim low faces.
    const int perCell = 1 + dim;
    std::vector<double> mine;
    mine.reserve(static_cast<std::size_t>(m_partition.numMyCubes() * m_cells * perCell));
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const ConstFieldView diagonal = level.diagonal().view(cube.local);
        ConstFieldView coupling[3];
        for (int a = 0; a < dim; ++a) {
            coupling[a] = level.coupling().view(cube.local, a);
        }
        forEachCell(level.layout(), [&](int i, int j, int k) {
            mine.push_back(diagonal(i, j, k));
            for (int a = 0; a < dim; ++a) {
                mine.push_back(coupling[a](i, j, k));
            }
        });
    });
    std::vector<double> all;
    m_gather.gather(mine, m_cells * perCell, all);

    const int numCubes = m_grid.numCubes();
    const int unknowns = numCubes * m_cells;
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<std::size_t>(unknowns * (1 + 2 * dim)));
    auto add = [&](int row, int col, double value) {
        // The pinned unknown keeps only its unit diagonal (symmetric pinning).
        if (m_singular && (row == 0 || col == 0)) {
            return;
        }
        entries.emplace_back(row, col, value);
    };
    for (int c = 0; c < numCubes; ++c) {
        int lowNeighbour[3] = {-1, -1, -1}; // along each axis; -1 at a domain boundary
        for (int a = 0; a < dim; ++a) {
            Offset low{{0, 0, 0}};
            low.d[a] = -1;
            lowNeighbour[a] = m_grid.neighbour(c, low);
        }
        forEachCell(level.layout(), [&](int i, int j, int k) {
            const int local = cellIndex(i, j, k, n);
            const int row = c * m_cells + local;
            const std::size_t base = static_cast<std::size_t>(row) * perCell;
            add(row, row, all[base]);
            const int ijk[3] = {i, j, k};
            for (int a = 0; a < dim; ++a) {
                // The low neighbour: inside the cube, or the last cell
                // of the neighbouring cube (none at a domain boundary,
                // already folded into the diagonal).
                int col = -1;
                if (ijk[a] > 0) {
                    col = row - (a == 0 ? 1 : a == 1 ? n : n * n);
                } else {
                    const int nb = lowNeighbour[a];
                    if (nb >= 0) {
                        int q[3] = {i, j, k};
                        q[a] = n - 1;
                        col = nb * m_cells + cellIndex(q[0], q[1], q[2], n);
                    }
                }
                if (col >= 0) {
                    const double beta = all[base + 1 + static_cast<std::size_t>(a)];
                    add(row, col, -beta);
                    add(col, row, -beta);
                }
            }
        });
    }
    if (m_singular) {
        entries.emplace_back(0, 0, 1.0);
    }
    Eigen::SparseMatrix<double> K(unknowns, unknowns);
    K.setFromTriplets(entries.begin(), entries.end());
    // The sparsity (and so the fill-reducing ordering) depends on the level
    // and the lattice only: analysed once, refactorised for every density.
    if (m_factor->analysedUnknowns != unknowns) {
        m_factor->ldlt.analyzePattern(K);
        m_factor->analysedUnknowns = unknowns;
    }
    m_factor->ldlt.factorize(K);
    if (m_factor->ldlt.info() != Eigen::Success) {
        throw NumericalError("Poisson multigrid: the coarsest-level operator (" +
                             std::to_string(unknowns) + " cells) could not be factorised");
    }
}

void PoissonCoarseSolver::solve(const Field& b, Field& x) const {
    const int dim = m_grid.dimension();
    const int n = m_n;
    std::vector<double> mine;
    mine.reserve(static_cast<std::size_t>(m_partition.numMyCubes() * m_cells));
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const ConstFieldView v = b.view(cube.local);
        forEachCell(b.layout(), [&](int i, int j, int k) { mine.push_back(v(i, j, k)); });
    });
    std::vector<double> all;
    m_gather.gather(mine, m_cells, all);
    const int unknowns = static_cast<int>(all.size());
    Eigen::VectorXd rhs(unknowns);
    double mean = 0.0;
    if (m_singular) {
        for (double v : all) {
            mean += v;
        }
        mean /= unknowns;
    }
    // (sum_f b_f x_nb - D x_c) / h^2 = b  <=>  K x = -h^2 b
    for (int c = 0; c < unknowns; ++c) {
        rhs[c] = -m_h2 * (all[static_cast<std::size_t>(c)] - mean);
    }
    if (m_singular) {
        rhs[0] = 0.0;
    }
    Eigen::VectorXd sol = m_factor->ldlt.solve(rhs);
    if (m_singular) {
        // A plain loop, not Eigen's vectorised reduction: same order everywhere.
        double solMean = 0.0;
        for (int c = 0; c < unknowns; ++c) {
            solMean += sol[c];
        }
        solMean /= unknowns;
        for (int c = 0; c < unknowns; ++c) {
            sol[c] -= solMean;
        }
    }
    // Interior and first ghost layer from the global solution: a ghost cell
    // outside the cube along the offset o is a cell of the neighbour there.
    const int glo = -1;
    const int ghi = n + 1;
    const int klo = dim == 3 ? glo : 0;
    const int khi = dim == 3 ? ghi : 1;
    auto side = [n](int i) { return i < 0 ? -1 : (i >= n ? 1 : 0); };
    auto wrap = [n](int i) { return i < 0 ? i + n : (i >= n ? i - n : i); };
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const FieldView v = x.view(cube.local);
        // The cube itself and its 3^d - 1 neighbours, indexed by offset + 1 per axis.
        int around[3][3][3];
        for (int dk = -1; dk <= 1; ++dk) {
            for (int dj = -1; dj <= 1; ++dj) {
                for (int di = -1; di <= 1; ++di) {
                    const bool self = di == 0 && dj == 0 && dk == 0;
                    around[dk + 1][dj + 1][di + 1] =
                        self || (dim == 2 && dk != 0)
                            ? cube.id
                            : m_grid.neighbour(cube.id, Offset{{di, dj, dk}});
                }
            }
        }
        for (int k = klo; k < khi; ++k) {
            for (int j = glo; j < ghi; ++j) {
                for (int i = glo; i < ghi; ++i) {
                    const int nb = around[(dim == 3 ? side(k) : 0) + 1][side(j) + 1][side(i) + 1];
                    if (nb >= 0) {
                        v(i, j, k) = sol[nb * m_cells +
                                         cellIndex(wrap(i), wrap(j), dim == 3 ? wrap(k) : 0, n)];
                    }
                }
            }
        }
    });
    m_fill.fillScalar(x, m_kind, 1);
}

} // namespace cubefsi
