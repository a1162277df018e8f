#include "core/poisson/PoissonTransfer.hpp"

#include "core/base/Error.hpp"
#include "cube/Field.hpp"

#include <string>

namespace cubefsi {

namespace {

void checkPair(const Field& fine, const Field& coarse, const char* what) {
    const CubeLayout& f = fine.layout();
    const CubeLayout& c = coarse.layout();
    if (f.dim != c.dim || f.n != 2 * c.n || fine.numCubes() != coarse.numCubes() || c.ghost < 1) {
        throw InternalError(std::string(what) + ": fields '" + fine.name() + "' and '" +
                            coarse.name() + "' are not a fine/coarse pair");
    }
}

template <int D> void restrictCube(const ConstFieldView& f, const FieldView& c, int nc) {
    const int nz = D == 3 ? nc : 1;
    for (int k = 0; k < nz; ++k) {
        for (int j = 0; j < nc; ++j) {
            for (int i = 0; i < nc; ++i) {
                const int fi = 2 * i;
                const int fj = 2 * j;
                if constexpr (D == 3) {
                    const int fk = 2 * k;
                    c(i, j, k) =
                        0.125 * (f(fi, fj, fk) + f(fi + 1, fj, fk) + f(fi, fj + 1, fk) +
                                 f(fi + 1, fj + 1, fk) + f(fi, fj, fk + 1) + f(fi + 1, fj, fk + 1) +
                                 f(fi, fj + 1, fk + 1) + f(fi + 1, fj + 1, fk + 1));
                } else {
                    c(i, j, 0) = 0.25 * (f(fi, fj, 0) + f(fi + 1, fj, 0) + f(fi, fj + 1, 0) +
                                         f(fi + 1, fj + 1, 0));
                }
            }
        }
    }
}

// Fine index f (first ghost layer included) -> its coarse parent and the
// side the child leans towards: f = 2I is the low child (-1), 2I + 1 the high
// one (+1). Valid for f = -1 and 2 nc too (parents -1 and nc, ghosts).
struct Parent {
    int index;
    int side;
};
inline Parent parentOf(int f) {
    return Parent{f >> 1, 2 * (f & 1) - 1};
}

// Every fine cell from -1 to 2 nc per axis: the interior and the first ghost
// layer, which the neighbour cube's interior computes by the same expression
// from the same coarse values.
void prolongCube2(const ConstFieldView& c, const FieldView& f, int nc) {
    for (int fj = -1; fj <= 2 * nc; ++fj) {
        const auto [j, sy] = parentOf(fj);
        for (int fi = -1; fi <= 2 * nc; ++fi) {
            const auto [i, sx] = parentOf(fi);
            const Real centre = 9.0 / 16.0 * c(i, j);
            f(fi, fj) += centre + 3.0 / 16.0 * (c(i + sx, j) + c(i, j + sy)) +
                         1.0 / 16.0 * c(i + sx, j + sy);
        }
    }
}

void prolongCube3(const ConstFieldView& c, const FieldView& f, int nc) {
    constexpr Real w0 = 27.0 / 64.0;
    constexpr Real w1 = 9.0 / 64.0;
    constexpr Real w2 = 3.0 / 64.0;
    constexpr Real w3 = 1.0 / 64.0;
    for (int fk = -1; fk <= 2 * nc; ++fk) {
        const auto [k, sz] = parentOf(fk);
        for (int fj = -1; fj <= 2 * nc; ++fj) {
            const auto [j, sy] = parentOf(fj);
            for (int fi = -1; fi <= 2 * nc; ++fi) {
                const auto [i, sx] = parentOf(fi);
                const Real centre = w0 * c(i, j, k);
                const Real faces = c(i + sx, j, k) + c(i, j + sy, k) + c(i, j, k + sz);
                const Real edges =
                    c(i + sx, j + sy, k) + c(i + sx, j, k + sz) + c(i, j + sy, k + sz);
                const Real corner = c(i + sx, j + sy, k + sz);
                f(fi, fj, fk) += centre + w1 * faces + w2 * edges + w3 * corner;
            }
        }
    }
}

template <int D> void restrictTransposedCube(const ConstFieldView& f, const FieldView& c, int nc) {
    // 1D weights of coarse cell I on fine cells 2I-1 .. 2I+2, divided by 2.
    constexpr Real w[4] = {0.125, 0.375, 0.375, 0.125};
    const int nz = D == 3 ? nc : 1;
    for (int k = 0; k < nz; ++k) {
        for (int j = 0; j < nc; ++j) {
            for (int i = 0; i < nc; ++i) {
                Real s = 0.0;
                for (int c3 = 0; c3 < (D == 3 ? 4 : 1); ++c3) {
                    const Real wz = D == 3 ? w[c3] : 1.0;
                    const int fk = D == 3 ? 2 * k - 1 + c3 : 0;
                    for (int c2 = 0; c2 < 4; ++c2) {
                        const int fj = 2 * j - 1 + c2;
                        for (int c1 = 0; c1 < 4; ++c1) {
                            s += wz * w[c2] * w[c1] * f(2 * i - 1 + c1, fj, fk);
                        }
                    }
                }
                c(i, j, k) = s;
            }
        }
    }
}

} // namespace

void restrictTransposed(const Field& fine, Field& coarse) {
    checkPair(fine, coarse, "restrictTransposed");
    const int nc = coarse.layout().n;
    for (int lc = 0; lc < coarse.numCubes(); ++lc) {
        if (coarse.layout().dim == 3) {
            restrictTransposedCube<3>(fine.view(lc), coarse.view(lc), nc);
        } else {
            restrictTransposedCube<2>(fine.view(lc), coarse.view(lc), nc);
        }
    }
}

void restrictAverage(const Field& fine, Field& coarse) {
    checkPair(fine, coarse, "restrictAverage");
    const int nc = coarse.layout().n;
    for (int lc = 0; lc < coarse.numCubes(); ++lc) {
        if (coarse.layout().dim == 3) {
            restrictCube<3>(fine.view(lc), coarse.view(lc), nc);
        } else {
            restrictCube<2>(fine.view(lc), coarse.view(lc), nc);
        }
    }
}

void prolongAdd(const Field& coarse, Field& fine) {
    checkPair(fine, coarse, "prolongAdd");
    const int nc = coarse.layout().n;
    for (int lc = 0; lc < coarse.numCubes(); ++lc) {
        if (coarse.layout().dim == 3) {
            prolongCube3(coarse.view(lc), fine.view(lc), nc);
        } else {
            prolongCube2(coarse.view(lc), fine.view(lc), nc);
        }
    }
}

} // namespace cubefsi
