#include "core/poisson/ReplicatedCoarseSolver.hpp"

#include "core/base/Error.hpp"
#include "cube/CellLoops.hpp"

#include <array>
#include <mpi.h>

namespace cubefsi {

namespace {

// The copy's cells per cube side: the largest power of two dividing the
// level's global cell count along every axis.
int copyCellsPerSide(const CubeGrid& grid, int n) {
    int m = 1;
    for (;;) {
        const int next = 2 * m;
        for (int a = 0; a < grid.dimension(); ++a) {
            if ((grid.cubes()[a] * n) % next != 0) {
                return m;
            }
        }
        m = next;
    }
}

CubeGrid makeCopyGrid(const CubeGrid& grid, int n, Real h) {
    const int m = copyCellsPerSide(grid, n);
    Int3 cubes{1, 1, 1};
    std::array<bool, 3> periodic{false, false, false};
    for (int a = 0; a < grid.dimension(); ++a) {
        cubes[a] = grid.cubes()[a] * n / m;
        periodic[static_cast<std::size_t>(a)] = grid.periodic(a);
    }
    return CubeGrid(grid.dimension(), cubes, m, grid.lo(), h, periodic);
}

std::array<FaceBoundary, kNumFaces> facesOf(const BoundaryFill& fill) {
    std::array<FaceBoundary, kNumFaces> faces;
    for (int f = 0; f < kNumFaces; ++f) {
        faces[static_cast<std::size_t>(f)] = fill.face(f);
    }
    return faces;
}

MultigridOptions directCopy(MultigridOptions options) {
    options.coarsest = MultigridOptions::Coarsest::Direct;
    return options;
}

// Offset of cell (i, j, k) (ghosts included) in a field's data, from the
// start of its block.
std::size_t cellOffset(const CubeLayout& L, std::size_t blockStart, int i, int j, int k) {
    const long long local = static_cast<long long>(L.originOffset()) + i +
                            static_cast<long long>(L.sy()) * j + static_cast<long long>(L.sz()) * k;
    return blockStart + static_cast<std::size_t>(local);
}

// Offset of cell (i, j, k) of local cube lc (component comp) in a field's data.
std::size_t flatIndex(const Field& f, int lc, int comp, int i, int j, int k) {
    return cellOffset(f.layout(), static_cast<std::size_t>(f.block(lc, comp) - f.data().data()), i,
                      j, k);
}

} // namespace

ReplicatedCoarseSolver::ReplicatedCoarseSolver(const CubeGrid& grid, const Partition& partition,
                                               const Comm& comm, const BoundaryFill& fill,
                                               ScalarBoundary kind, bool singular,
                                               const CubeLayout& layout, Real h,
                                               const MultigridOptions& options)
    : m_grid(grid), m_partition(partition), m_fill(fill), m_kind(kind), m_layout(layout),
      m_coarseCycles(1), m_gather(grid, partition, comm), m_self(MPI_COMM_SELF),
      m_copyGrid(makeCopyGrid(grid, layout.n, h)),
      m_copyPartition(m_copyGrid,
                      std::vector<int>(static_cast<std::size_t>(m_copyGrid.numCubes()), 0), 1, 0),
      m_copyFill(m_copyGrid, m_copyPartition, facesOf(fill)),
      m_copyFine(m_copyGrid, m_copyPartition, m_self, m_copyFill, m_copyGrid.cellsPerCube(), 1, h,
                 kind),
      m_copy(std::make_unique<Multigrid>(m_copyFine, m_self, m_copyFill, singular,
                                         directCopy(options))),
      m_copyB("mg_copy_b", m_copyFine.layout(), m_copyGrid.numCubes()),
      m_copyX("mg_copy_x", m_copyFine.layout(), m_copyGrid.numCubes()) {
    if (layout.dim != grid.dimension() || layout.ghost < 1 || options.coarseCycles < 1) {
        throw InternalError("ReplicatedCoarseSolver: bad level layout or cycle count");
    }
    // A copy solved directly needs one cycle; a large copy (the lattice of a
    // large mesh) gets one, since its work grows with the mesh.
    if (m_copy->numLevels() > 1 && m_copyGrid.numCells() <= options.replicateBelowCells) {
        m_coarseCycles = options.coarseCycles;
    }
    buildIndexMaps();
}

ReplicatedCoarseSolver::~ReplicatedCoarseSolver() = default;

int ReplicatedCoarseSolver::numLevels() const {
    return m_copy->numLevels();
}

void ReplicatedCoarseSolver::buildIndexMaps() {
    const int dim = m_grid.dimension();
    const int n = m_layout.n;
    const int nz = m_layout.nz();
    const int m = m_copyGrid.cellsPerCube();
    Int3 cells{1, 1, 1}; // of this level, along each axis
    for (int a = 0; a < dim; ++a) {
        cells[a] = m_grid.cubes()[a] * n;
    }

    // A global cell (inside the domain) -> its index in a copy field.
    auto copyIndex = [&](const Field& f, const int g[3], int comp) {
        Int3 cube{0, 0, 0};
        int local[3] = {0, 0, 0};
        for (int a = 0; a < dim; ++a) {
            cube[a] = g[a] / m;
            local[a] = g[a] % m;
        }
        return flatIndex(f, m_copyGrid.id(cube), comp, local[0], local[1], local[2]);
    };

    m_cellToCopy.clear();
    for (int c = 0; c < m_grid.numCubes(); ++c) {
        const Int3 L = m_grid.lattice(c);
        for (int k = 0; k < nz; ++k) {
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    const int g[3] = {L[0] * n + i, L[1] * n + j, L[2] * n + k};
                    m_cellToCopy.push_back(copyIndex(m_copyB, g, 0));
                }
            }
        }
    }

    // Faces: the gathered values of a cube are, per axis a, its faces 0..n
    // along a (n along the others), i fastest. A copy face on the domain's
    // high boundary is the last cube's face n; every other face is the low
    // face of the cell it belongs to.
    const long long facesPerAxis = static_cast<long long>(n + 1) * n * (dim == 3 ? n : 1);
    const long long perCube = dim * facesPerAxis;
    const Field& coupling = m_copyFine.rawCoupling();
    m_faceDst.clear();
    m_faceSrc.clear();
    for (int C = 0; C < m_copyGrid.numCubes(); ++C) {
        const Int3 CL = m_copyGrid.lattice(C);
        for (int a = 0; a < dim; ++a) {
            int hi[3] = {m, m, dim == 3 ? m : 1};
            hi[a] += 1;
            int nhi[3] = {n, n, nz};
            nhi[a] += 1;
            for (int k = 0; k < hi[2]; ++k) {
                for (int j = 0; j < hi[1]; ++j) {
                    for (int i = 0; i < hi[0]; ++i) {
                        const int f[3] = {CL[0] * m + i, CL[1] * m + j, CL[2] * m + k};
                        Int3 cube{0, 0, 0};
                        int local[3] = {0, 0, 0};
                        for (int b = 0; b < dim; ++b) {
                            const bool highBoundary = b == a && f[b] == cells[b];
                            cube[b] = highBoundary ? m_grid.cubes()[b] - 1 : f[b] / n;
                            local[b] = highBoundary ? n : f[b] % n;
                        }
                        m_faceDst.push_back(flatIndex(coupling, C, a, i, j, k));
                        m_faceSrc.push_back(static_cast<std::size_t>(
                            m_grid.id(cube) * perCube + a * facesPerAxis + local[0] +
                            static_cast<long long>(nhi[0]) *
                                (local[1] + static_cast<long long>(nhi[1]) * local[2])));
                    }
                }
            }
        }
    }

    // Scatter: interior and first ghost layer of every local cube; a ghost
    // beyond a periodic face wraps, beyond any other domain face is left to
    // the boundary fill.
    m_scatterDst.clear();
    m_scatterSrc.clear();
    const int klo = dim == 3 ? -1 : 0;
    const int khi = dim == 3 ? n + 1 : 1;
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const Int3 L = m_grid.lattice(cube.id);
        for (int k = klo; k < khi; ++k) {
            for (int j = -1; j <= n; ++j) {
                for (int i = -1; i <= n; ++i) {
                    int g[3] = {L[0] * n + i, L[1] * n + j, L[2] * n + k};
                    bool inside = true;
                    for (int a = 0; a < dim; ++a) {
                        if (g[a] < 0 || g[a] >= cells[a]) {
                            if (!m_grid.periodic(a)) {
                                inside = false;
                            }
                            g[a] = (g[a] + cells[a]) % cells[a];
                        }
                    }
                    if (!inside) {
                        continue;
                    }
                    // x (one component, m_layout) is checked against the layout in solve().
                    m_scatterDst.push_back(cellOffset(
                        m_layout, static_cast<std::size_t>(cube.local) * m_layout.blockSize(), i, j,
                        k));
                    m_scatterSrc.push_back(copyIndex(m_copyX, g, 0));
                }
            }
        }
    });
}

void ReplicatedCoarseSolver::setOperator(const PoissonLevel& level) {
    const int dim = m_grid.dimension();
    const int n = m_layout.n;
    if (level.n() != n || level.dim() != dim) {
        throw InternalError("ReplicatedCoarseSolver::setOperator: the level does not match");
    }
    m_mine.clear();
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        for (int a = 0; a < dim; ++a) {
            const ConstFieldView c = level.coupling().view(cube.local, a);
            forEachFace(m_layout, a, [&](int i, int j, int k) { m_mine.push_back(c(i, j, k)); });
        }
    });
    const int perCube = dim * (n + 1) * n * (dim == 3 ? n : 1);
    m_gather.gather(m_mine, perCube, m_all);
    std::vector<Real>& coupling = m_copyFine.rawCoupling().data();
    for (std::size_t s = 0; s < m_faceDst.size(); ++s) {
        coupling[m_faceDst[s]] = m_all[m_faceSrc[s]];
    }
    if (level.hasCellTerm()) {
        // A Helmholtz level: its cell term goes the way of a right-hand side.
        gatherCells(level.cellTerm(), m_copyFine.rawCellTerm());
    }
    m_copy->setOperatorFromRawFinest();
}

void ReplicatedCoarseSolver::gatherCells(const Field& f, Field& copy) {
    const int n = m_layout.n;
    m_mine.clear();
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const ConstFieldView v = f.view(cube.local);
        forEachCell(m_layout, [&](int i, int j, int k) { m_mine.push_back(v(i, j, k)); });
    });
    m_gather.gather(m_mine, n * n * m_layout.nz(), m_all);
    std::vector<Real>& out = copy.data();
    for (std::size_t s = 0; s < m_cellToCopy.size(); ++s) {
        out[m_cellToCopy[s]] = m_all[s];
    }
}

void ReplicatedCoarseSolver::solve(const Field& b, Field& x) {
    if (!(x.layout() == m_layout) || !(b.layout() == m_layout) ||
        x.numCubes() != m_partition.numMyCubes() || x.numComponents() != 1) {
        throw InternalError("ReplicatedCoarseSolver::solve: fields do not have the level's layout");
    }
    gatherCells(b, m_copyB);
    m_copyX.fill(0.0);
    for (int c = 0; c < m_coarseCycles; ++c) {
        m_copy->vcycle(m_copyX, m_copyB);
    }
    std::vector<Real>& xd = x.data();
    const std::vector<Real>& copyX = m_copyX.data();
    for (std::size_t s = 0; s < m_scatterDst.size(); ++s) {
        xd[m_scatterDst[s]] = copyX[m_scatterSrc[s]];
    }
    m_fill.fillScalar(x, m_kind, 1);
}

} // namespace cubefsi
