#include "core/poisson/PoissonLevel.hpp"

#include "core/base/Error.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CellLoops.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"

#include <algorithm>
#include <string>

namespace cubefsi {

namespace {

// Sum over the 2*D faces of cell (i, j, k) of coupling * neighbour value.
template <int D, class X>
inline Real neighbourSum(const X& x, const ConstFieldView& cx, const ConstFieldView& cy,
                         const ConstFieldView& cz, int i, int j, int k) {
    Real s = cx(i, j, k) * x(i - 1, j, k) + cx(i + 1, j, k) * x(i + 1, j, k) +
             cy(i, j, k) * x(i, j - 1, k) + cy(i, j + 1, k) * x(i, j + 1, k);
    if constexpr (D == 3) {
        s += cz(i, j, k) * x(i, j, k - 1) + cz(i, j, k + 1) * x(i, j, k + 1);
    }
    return s;
}

template <int D>
void relaxCube(const FieldView& x, const ConstFieldView& b, const ConstFieldView& cx,
               const ConstFieldView& cy, const ConstFieldView& cz, const ConstFieldView& invd,
               int n, int first, Real h2, Real omega) {
    const int nz = D == 3 ? n : 1;
    for (int k = 0; k < nz; ++k) {
        for (int j = 0; j < n; ++j) {
            // Row pointers: the stride-2 loop then indexes plain arrays
            // (same arithmetic, in the same order, as neighbourSum).
            Real* __restrict xr = &x(0, j, k);
            const Real* __restrict xs = &x(0, j - 1, k);
            const Real* __restrict xn = &x(0, j + 1, k);
            const Real* __restrict xb = D == 3 ? &x(0, j, k - 1) : xr;
            const Real* __restrict xt = D == 3 ? &x(0, j, k + 1) : xr;
            const Real* __restrict cxr = &cx(0, j, k);
            const Real* __restrict cyr = &cy(0, j, k);
            const Real* __restrict cyn = &cy(0, j + 1, k);
            const Real* __restrict czr = D == 3 ? &cz(0, j, k) : cxr;
            const Real* __restrict czt = D == 3 ? &cz(0, j, k + 1) : cxr;
            const Real* __restrict br = &b(0, j, k);
            const Real* __restrict dr = &invd(0, j, k);
            for (int i = (first + j + k) & 1; i < n; i += 2) {
                Real s =
                    cxr[i] * xr[i - 1] + cxr[i + 1] * xr[i + 1] + cyr[i] * xs[i] + cyn[i] * xn[i];
                if constexpr (D == 3) {
                    s += czr[i] * xb[i] + czt[i] * xt[i];
                }
                const Real gs = (s - h2 * br[i]) * dr[i];
                xr[i] += omega * (gs - xr[i]);
            }
        }
    }
}

// Calls out(i, j, k, (A x)_ijk) for every interior cell, in k, j, i order.
template <int D, class Out>
void applyCube(const CubeLayout& L, const ConstFieldView& x, const ConstFieldView& cx,
               const ConstFieldView& cy, const ConstFieldView& cz, const ConstFieldView& diag,
               Real invH2, Out&& out) {
    forEachCell(L, [&](int i, int j, int k) {
        out(i, j, k,
            (neighbourSum<D>(x, cx, cy, cz, i, j, k) - diag(i, j, k) * x(i, j, k)) * invH2);
    });
}

// Sum of the couplings of cell (i, j, k)'s 2*D faces.
inline Real couplingSum(int d, const ConstFieldView& cx, const ConstFieldView& cy,
                        const ConstFieldView& cz, int i, int j, int k) {
    Real s = cx(i, j, k) + cx(i + 1, j, k) + cy(i, j, k) + cy(i, j + 1, k);
    if (d == 3) {
        s += cz(i, j, k) + cz(i, j, k + 1);
    }
    return s;
}

} // namespace

PoissonLevel::PoissonLevel(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                           const BoundaryFill& fill, int n, int fieldGhost, Real h,
                           ScalarBoundary kind)
    : m_grid(grid), m_partition(partition), m_comm(comm), m_fill(fill),
      m_kind(kind), m_layout{grid.dimension(), n, fieldGhost}, m_h(h),
      m_numCubes(partition.numMyCubes()),
      m_coupling("poisson_coupling", CubeLayout{grid.dimension(), n, 1}, partition.numMyCubes(),
                 grid.dimension()),
      m_diagonal("poisson_diagonal", CubeLayout{grid.dimension(), n, 1}, partition.numMyCubes()),
      m_invDiagonal("poisson_inv_diagonal", CubeLayout{grid.dimension(), n, 1},
                    partition.numMyCubes()),
      m_cellTerm("poisson_cell_term", CubeLayout{grid.dimension(), n, 1}, 0),
      m_halo(grid, partition, comm, m_layout, 1) {
    forEachOwnedCube(grid, partition, [&](const OwnedCube& cube) {
        const Int3 c = grid.lattice(cube.id);
        m_parity.push_back(((c[0] + c[1] + c[2]) * n) & 1);
    });
}

void PoissonLevel::checkLayout(const Field& f, const char* what) const {
    if (!(f.layout() == m_layout) || f.numCubes() != m_numCubes) {
        throw InternalError(std::string("PoissonLevel: ") + what + " field '" + f.name() +
                            "' does not have the level's layout");
    }
}

void PoissonLevel::setRawFromDensity(const Field& density) {
    const CubeLayout& dl = density.layout();
    if (dl.dim != dim() || dl.n != n() || dl.ghost < 1 || density.numCubes() != m_numCubes) {
        throw InternalError("PoissonLevel: density field '" + density.name() +
                            "' does not match the level");
    }
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const ConstFieldView rho = density.view(cube.local);
        for (int a = 0; a < dim(); ++a) {
            const FieldView c = m_coupling.view(cube.local, a);
            const Axis e(a);
            forEachFace(m_layout, a, [&](int i, int j, int k) {
                // b_f = 1 / rho_f with rho_f the arithmetic mean of the two cells.
                c(i, j, k) = 2.0 / (rho(i, j, k) + rho(i - e.di, j - e.dj, k - e.dk));
            });
        }
    });
}

Field& PoissonLevel::rawCellTerm() {
    if (!hasCellTerm()) {
        m_cellTerm = Field("poisson_cell_term", CubeLayout{dim(), n(), 1}, m_numCubes);
    }
    return m_cellTerm;
}

void PoissonLevel::setRawFromFiner(const PoissonLevel& finer) {
    if (finer.n() != 2 * n() || finer.dim() != dim()) {
        throw InternalError("PoissonLevel::setRawFromFiner: the finer level must have 2n cells");
    }
    const int d = dim();
    if (finer.hasCellTerm()) {
        Field& alpha = rawCellTerm();
        const Real childWeight = d == 3 ? 0.125 : 0.25;
        forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
            const FieldView ac = alpha.view(cube.local);
            const ConstFieldView af = finer.m_cellTerm.view(cube.local);
            forEachCell(m_layout, [&](int i, int j, int k) {
                Real s = 0.0;
                for (int c = 0; c < (1 << d); ++c) {
                    s += af(2 * i + (c & 1), 2 * j + ((c >> 1) & 1), d == 3 ? 2 * k + (c >> 2) : 0);
                }
                ac(i, j, k) = s * childWeight;
            });
        });
    }
    const Real weight = d == 3 ? 0.25 : 0.5;
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        for (int a = 0; a < d; ++a) {
            const FieldView cc = m_coupling.view(cube.local, a);
            const ConstFieldView cf = finer.m_coupling.view(cube.local, a);
            int tangential[2] = {0, 0};
            int nt = 0;
            for (int t = 0; t < d; ++t) {
                if (t != a) {
                    tangential[nt++] = t;
                }
            }
            forEachFace(m_layout, a, [&](int i, int j, int k) {
                // The coarse face covers the 2^(d-1) fine faces on the same plane.
                Real s = 0.0;
                for (int m = 0; m < (1 << nt); ++m) {
                    int f[3] = {2 * i, 2 * j, d == 3 ? 2 * k : 0};
                    for (int t = 0; t < nt; ++t) {
                        f[tangential[t]] += (m >> t) & 1;
                    }
                    s += cf(f[0], f[1], f[2]);
                }
                cc(i, j, k) = s * weight;
            });
        }
    });
}

void PoissonLevel::finalise() {
    const int n = m_layout.n;
    const int d = dim();
    const int nz = m_layout.nz();
    m_diagonal.fill(0.0);
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const FieldView diag = m_diagonal.view(cube.local);
        for (int face = 0; face < 2 * d; ++face) {
            if (!cube.isBoundaryFace(face)) {
                continue;
            }
            const int a = faceAxis(face);
            const bool dirichlet = scalarFaceIsDirichlet(m_kind, m_fill.face(face).type, a);
            const FieldView c = m_coupling.view(cube.local, a);
            int lo[3] = {0, 0, 0};
            int hi[3] = {n, n, nz};
            lo[a] = faceSide(face) == 0 ? 0 : n - 1; // the boundary cells
            hi[a] = lo[a] + 1;
            const int faceOffset = faceSide(face) == 0 ? 0 : 1; // their face on the boundary
            forEachCellInBox(lo, hi, [&](int i, int j, int k) {
                int f[3] = {i, j, k};
                f[a] += faceOffset;
                Real& beta = c(f[0], f[1], f[2]);
                // Odd mirror: b (x_ghost - x_c) = -2 b x_c. Even mirror: no flux.
                if (dirichlet) {
                    diag(i, j, k) += 2.0 * beta;
                }
                beta = 0.0;
            });
        }
        const ConstFieldView cx = m_coupling.view(cube.local, 0);
        const ConstFieldView cy = m_coupling.view(cube.local, 1);
        const ConstFieldView cz = m_coupling.view(cube.local, d == 3 ? 2 : 1);
        const FieldView inv = m_invDiagonal.view(cube.local);
        const bool helmholtz = hasCellTerm();
        const ConstFieldView alpha = helmholtz ? m_cellTerm.cview(cube.local) : ConstFieldView{};
        const Real h2 = m_h * m_h;
        forEachCell(m_layout, [&](int i, int j, int k) {
            diag(i, j, k) += couplingSum(d, cx, cy, cz, i, j, k);
            if (helmholtz) {
                diag(i, j, k) += alpha(i, j, k) * h2;
            }
            // A cell with no coupling at all only occurs on a one-cell
            // all-Neumann lattice, which is never relaxed.
            inv(i, j, k) = diag(i, j, k) > 0.0 ? 1.0 / diag(i, j, k) : 0.0;
        });
    });
}

double PoissonLevel::maxJacobiContraction() const {
    const int d = dim();
    double worst = 0.0;
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const ConstFieldView cx = m_coupling.view(cube.local, 0);
        const ConstFieldView cy = m_coupling.view(cube.local, 1);
        const ConstFieldView cz = m_coupling.view(cube.local, d == 3 ? 2 : 1);
        const ConstFieldView diag = m_diagonal.view(cube.local);
        forEachCell(m_layout, [&](int i, int j, int k) {
            if (diag(i, j, k) > 0.0) {
                worst = std::max(worst, couplingSum(d, cx, cy, cz, i, j, k) / diag(i, j, k));
            }
        });
    });
    return worst;
}

void PoissonLevel::relax(Field& x, const Field& b, int colour, Real omega) const {
    checkLayout(x, "relax x");
    checkLayout(b, "relax b");
    const Real h2 = m_h * m_h;
    const int d = dim();
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        const int lc = cube.local;
        const int first = colour + m_parity[static_cast<std::size_t>(lc)];
        const ConstFieldView cx = m_coupling.view(lc, 0);
        const ConstFieldView cy = m_coupling.view(lc, 1);
        if (d == 3) {
            relaxCube<3>(x.view(lc), b.view(lc), cx, cy, m_coupling.view(lc, 2),
                         m_invDiagonal.view(lc), n(), first, h2, omega);
        } else {
            relaxCube<2>(x.view(lc), b.view(lc), cx, cy, cy, m_invDiagonal.view(lc), n(), first, h2,
                         omega);
        }
    });
}

namespace {

// Runs applyCube<D> on every local cube with a per-cube output functor maker.
template <class MakeOut>
void forEachApplied(const CubeGrid& grid, const Partition& partition, const CubeLayout& L,
                    Real invH2, const Field& x, const Field& coupling, const Field& diagonal,
                    MakeOut&& makeOut) {
    forEachOwnedCube(grid, partition, [&](const OwnedCube& cube) {
        const int lc = cube.local;
        const ConstFieldView cx = coupling.view(lc, 0);
        const ConstFieldView cy = coupling.view(lc, 1);
        auto out = makeOut(lc);
        if (L.dim == 3) {
            applyCube<3>(L, x.view(lc), cx, cy, coupling.view(lc, 2), diagonal.view(lc), invH2,
                         out);
        } else {
            applyCube<2>(L, x.view(lc), cx, cy, cy, diagonal.view(lc), invH2, out);
        }
    });
}

} // namespace

void PoissonLevel::residual(const Field& x, const Field& b, Field& r) const {
    checkLayout(x, "residual x");
    if (!(b.layout() == r.layout()) || b.layout().n != n()) {
        throw InternalError("PoissonLevel::residual: b and r must share a layout with n cells");
    }
    forEachApplied(
        m_grid, m_partition, m_layout, 1.0 / (m_h * m_h), x, m_coupling, m_diagonal, [&](int lc) {
            const ConstFieldView bv = b.view(lc);
            const FieldView rv = r.view(lc);
            return [bv, rv](int i, int j, int k, Real ax) { rv(i, j, k) = bv(i, j, k) - ax; };
        });
}

void PoissonLevel::apply(const Field& x, Field& q) const {
    checkLayout(x, "apply x");
    if (q.layout().n != n() || q.layout().dim != dim()) {
        throw InternalError("PoissonLevel::apply: q must have n cells");
    }
    forEachApplied(m_grid, m_partition, m_layout, 1.0 / (m_h * m_h), x, m_coupling, m_diagonal,
                   [&](int lc) {
                       const FieldView qv = q.view(lc);
                       return [qv](int i, int j, int k, Real ax) { qv(i, j, k) = ax; };
                   });
}

std::vector<double> PoissonLevel::residualSquares(const Field& x, const Field& b,
                                                  Real shift) const {
    checkLayout(x, "residualSquares x");
    if (b.layout().n != n() || b.layout().dim != dim()) {
        throw InternalError("PoissonLevel::residualSquares: b must have n cells");
    }
    std::vector<double> out(static_cast<std::size_t>(m_numCubes), 0.0);
    forEachApplied(m_grid, m_partition, m_layout, 1.0 / (m_h * m_h), x, m_coupling, m_diagonal,
                   [&](int lc) {
                       const ConstFieldView bv = b.view(lc);
                       double* acc = &out[static_cast<std::size_t>(lc)];
                       return [bv, acc, shift](int i, int j, int k, Real ax) {
                           const Real r = bv(i, j, k) - shift - ax;
                           *acc += r * r;
                       };
                   });
    return out;
}

std::vector<double> PoissonLevel::squares(const Field& f, Real shift) const {
    return perCubeSums(f.layout(), m_numCubes, [&](int lc) {
        const ConstFieldView v = f.view(lc);
        return [v, shift](int i, int j, int k) {
            const Real d = v(i, j, k) - shift;
            return d * d;
        };
    });
}

std::vector<double> PoissonLevel::sums(const Field& f) const {
    return perCubeSums(f.layout(), m_numCubes, [&](int lc) {
        const ConstFieldView v = f.view(lc);
        return [v](int i, int j, int k) { return v(i, j, k); };
    });
}

std::vector<double> PoissonLevel::dots(const Field& a, const Field& b) const {
    return perCubeDots(a, b);
}

double PoissonLevel::globalSum(const std::vector<double>& perCubeSums) const {
    return m_comm.sumReproducible(perCubeSums);
}

void PoissonLevel::exchange(Field& x) {
    m_halo.exchange(x);
    fillBoundary(x);
}

void PoissonLevel::fillBoundary(Field& x) const {
    m_fill.fillScalar(x, m_kind, 1);
}

} // namespace cubefsi
