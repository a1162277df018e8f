#include "core/poisson/Multigrid.hpp"

#include "core/base/Error.hpp"
#include "core/poisson/PoissonTransfer.hpp"
#include "core/poisson/ReplicatedCoarseSolver.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace cubefsi {

namespace {

long long levelCells(int side, int dim, int numCubes) {
    return static_cast<long long>(numCubes) * side * side * (dim == 3 ? side : 1);
}

// Number of coarse levels below the finest: down to the first level with at
// most maxCells cells in all, or one cell per cube. A replicated coarsest
// level is never the finest (its solve starts from zero, the V-cycle's
// finest level from the caller's x) unless the finest is one cell per cube.
int coarseLevels(int n, int dim, int numCubes, const MultigridOptions& options) {
    if (n < 1 || (n & (n - 1)) != 0) {
        throw InputError("poisson: multigrid needs cells_per_cube to be a power of two (got " +
                         std::to_string(n) + ")");
    }
    const bool direct = options.coarsest == MultigridOptions::Coarsest::Direct;
    const long long maxCells =
        direct ? options.maxDirectCells
               : std::max<long long>(options.maxDirectCells,
                                     std::min<long long>(options.replicateBelowCells,
                                                         levelCells(n, dim, numCubes) /
                                                             options.replicateBelowFraction));
    int levels = 0;
    if (direct && levelCells(n, dim, numCubes) <= maxCells) {
        return 0;
    }
    while ((n >> levels) > 1) {
        ++levels;
        if (levelCells(n >> levels, dim, numCubes) <= maxCells) {
            break;
        }
    }
    return levels;
}

} // namespace

Multigrid::Multigrid(PoissonLevel& fine, const Comm& comm, const BoundaryFill& fill, bool singular,
                     const MultigridOptions& options)
    : m_fine(fine), m_options(options) {
    const int coarse = coarseLevels(fine.n(), fine.dim(), fine.grid().numCubes(), options);
    const int dim = fine.dim();
    const int cubes = fine.numCubes();
    m_r.emplace_back("mg_r0", fine.layout(), cubes);
    Real h = fine.h();
    for (int l = 1; l <= coarse; ++l) {
        const int n = fine.n() >> l;
        h *= 2.0;
        m_coarse.push_back(std::make_unique<PoissonLevel>(fine.grid(), fine.partition(), comm, fill,
                                                          n, 1, h, fine.kind()));
        const CubeLayout L{dim, n, 1};
        m_x.emplace_back("mg_x" + std::to_string(l), L, cubes);
        m_b.emplace_back("mg_b" + std::to_string(l), L, cubes);
        if (l < coarse) {
            m_r.emplace_back("mg_r" + std::to_string(l), L, cubes);
        }
    }
    const PoissonLevel& last = level(coarsest());
    if (options.coarsest == MultigridOptions::Coarsest::Direct) {
        m_direct = std::make_unique<PoissonCoarseSolver>(fine.grid(), fine.partition(), comm, fill,
                                                         fine.kind(), singular);
    } else {
        MultigridOptions copy = options;
        if (coarse == 0) {
            // The finest level itself is gathered: its solve must be exact.
            copy.maxDirectCells = std::numeric_limits<int>::max();
        }
        m_replicated = std::make_unique<ReplicatedCoarseSolver>(fine.grid(), fine.partition(), comm,
                                                                fill, fine.kind(), singular,
                                                                last.layout(), last.h(), copy);
    }
}

Multigrid::~Multigrid() = default;

int Multigrid::numLevels() const {
    return m_replicated ? numDistributedLevels() - 1 + m_replicated->numLevels()
                        : numDistributedLevels();
}

void Multigrid::setDensity(const Field& density) {
    m_fine.setRawFromDensity(density);
    setOperatorFromRawFinest();
}

void Multigrid::setOperatorFromRawFinest() {
    // Raw coefficients on every level first: coarse boundary faces average
    // the raw fine ones, before finalise() folds them into the diagonals.
    for (int l = 1; l < numDistributedLevels(); ++l) {
        level(l).setRawFromFiner(level(l - 1));
    }
    if (m_replicated) {
        m_replicated->setOperator(level(coarsest()));
    }
    for (int l = 0; l < numDistributedLevels(); ++l) {
        level(l).finalise();
    }
    if (m_direct) {
        m_direct->factorise(level(coarsest()));
    }
}

void Multigrid::smooth(PoissonLevel& lev, Field& x, const Field& b, int sweeps, int firstColour) {
    for (int s = 0; s < sweeps; ++s) {
        lev.relax(x, b, firstColour, m_options.omega);
        lev.exchange(x);
        lev.relax(x, b, 1 - firstColour, m_options.omega);
        lev.exchange(x);
    }
}

void Multigrid::cycle(int l, Field& x, const Field& b) {
    if (l == coarsest()) {
        if (m_replicated) {
            m_replicated->solve(b, x);
        } else {
            m_direct->solve(b, x);
        }
        return;
    }
    PoissonLevel& lev = level(l);
    smooth(lev, x, b, m_options.preSmoothing, 0);
    Field& r = m_r[static_cast<std::size_t>(l)];
    lev.residual(x, b, r);
    Field& xc = m_x[static_cast<std::size_t>(l)];
    Field& bc = m_b[static_cast<std::size_t>(l)];
    if (m_options.restriction == MultigridOptions::Restriction::Transposed) {
        // The 4^d-point stencil reads the residual's first ghost layer.
        lev.exchange(r);
        restrictTransposed(r, bc);
    } else {
        restrictAverage(r, bc);
    }
    xc.fill(0.0);
    cycle(l + 1, xc, bc);
    // The coarse correction's ghosts are valid on return (exchanged or, on
    // the coarsest level, written from the global solution; then filled).
    // x's ghosts were valid before (the last exchange of the pre-smoothing,
    // or the caller's), and prolongAdd writes the neighbours' corrections
    // into them: only the ghosts beyond domain faces need filling. That
    // saves one of the 13 halo exchanges per level of a V-cycle.
    prolongAdd(xc, x);
    lev.fillBoundary(x);
    smooth(lev, x, b, m_options.postSmoothing, 1);
}

void Multigrid::vcycle(Field& x, const Field& b) {
    cycle(0, x, b);
}

} // namespace cubefsi
