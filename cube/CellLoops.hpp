// Loops over the cells and faces of one cube, and the interior field algebra
// built on them (axpy, linear combinations, reproducible dot products).
//
// Visiting order is part of the contract: k outermost, then j, i innermost
// (contiguous in memory), so a reduction written with these loops adds its
// terms in the same order as the k/j/i nest it replaces, and results are
// bitwise the same. In 2D there is one k layer (k = 0). The loop bodies are
// forced inline so that a lambda body compiles to the plain nest.
#pragma once

#include "core/base/Comm.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"

#include <cstddef>
#include <vector>

#define CUBEFSI_ALWAYS_INLINE [[gnu::always_inline]] inline

namespace cubefsi {

// fn(i, j, k) for lo <= (i, j, k) < hi (view indices, so ghosts are allowed).
template <class Fn>
CUBEFSI_ALWAYS_INLINE void forEachCellInBox(const int lo[3], const int hi[3], Fn&& fn) {
    const int i0 = lo[0], i1 = hi[0];
    const int j0 = lo[1], j1 = hi[1];
    const int k0 = lo[2], k1 = hi[2];
    for (int k = k0; k < k1; ++k) {
        for (int j = j0; j < j1; ++j) {
            for (int i = i0; i < i1; ++i) {
                fn(i, j, k);
            }
        }
    }
}

// fn(i, j, k) for the interior cells of one cube: [0, n)^2 x [0, nz()).
template <class Fn> CUBEFSI_ALWAYS_INLINE void forEachCell(const CubeLayout& L, Fn&& fn) {
    const int lo[3] = {0, 0, 0};
    const int hi[3] = {L.n, L.n, L.nz()};
    forEachCellInBox(lo, hi, fn);
}

// fn(lc, i, j, k) for the interior cells of local cubes 0 .. numCubes - 1,
// cube by cube. For bodies that index a field per cell; a hot kernel takes
// its views once per cube and calls forEachCell instead.
template <class Fn>
CUBEFSI_ALWAYS_INLINE void forEachCubeCell(int numCubes, const CubeLayout& L, Fn&& fn) {
    for (int lc = 0; lc < numCubes; ++lc) {
        forEachCell(L, [&](int i, int j, int k) { fn(lc, i, j, k); });
    }
}

// One of this rank's cubes, as forEachOwnedCube hands it over.
struct OwnedCube {
    int local; // index of the cube's block in this rank's fields (Field::view)
    int id;    // global cube id (CubeGrid)
    Vec3 lo;   // low corner of the cube; cell (i, j, k) is centred at lo + h (i + 1/2, j + 1/2, k +
               // 1/2)
    unsigned
        boundaryFaces; // bit f set: face f (x_lo .. z_hi) lies on a non-periodic domain boundary
    bool isBoundaryFace(int face) const { return (boundaryFaces >> face) & 1U; }
};

// fn(const OwnedCube&) for this rank's cubes in local order (0 .. numMyCubes - 1).
template <class Fn>
CUBEFSI_ALWAYS_INLINE void forEachOwnedCube(const CubeGrid& grid, const Partition& partition,
                                            Fn&& fn) {
    const std::vector<int>& ids = partition.myCubes();
    for (std::size_t local = 0; local < ids.size(); ++local) {
        const int id = ids[local];
        unsigned faces = 0;
        for (int f = 0; f < kNumFaces; ++f) {
            faces |= grid.isBoundaryFace(id, f) ? 1U << f : 0U;
        }
        const OwnedCube cube{static_cast<int>(local), id, grid.cubeLo(id), faces};
        fn(cube);
    }
}

// fn(i, j, k) for the faces normal to `axis` owned by one cube: the face
// (i, j, k) lies between cells (i, j, k) - e_axis and (i, j, k), so there are
// n + 1 faces along `axis` (both boundary faces of the cube included) and n
// (nz() in z) across it.
template <class Fn> CUBEFSI_ALWAYS_INLINE void forEachFace(const CubeLayout& L, int axis, Fn&& fn) {
    const Axis e(axis);
    const int lo[3] = {0, 0, 0};
    const int hi[3] = {L.n + e.di, L.n + e.dj, L.nz() + e.dk};
    forEachCellInBox(lo, hi, fn);
}

// Interior algebra on one cube's views of layout L (the views may belong to
// fields with different ghost widths; only the interior is touched).

// y += a * x.
CUBEFSI_ALWAYS_INLINE void axpy(const CubeLayout& L, const FieldView& y, Real a,
                                const ConstFieldView& x) {
    forEachCell(L, [&](int i, int j, int k) { y(i, j, k) += a * x(i, j, k); });
}

// y = a * y + x (a = 0 copies x, except that a non-finite y stays non-finite).
CUBEFSI_ALWAYS_INLINE void scaleAdd(const CubeLayout& L, const FieldView& y, Real a,
                                    const ConstFieldView& x) {
    forEachCell(L, [&](int i, int j, int k) { y(i, j, k) = a * y(i, j, k) + x(i, j, k); });
}

// y += x.
CUBEFSI_ALWAYS_INLINE void add(const CubeLayout& L, const FieldView& y, const ConstFieldView& x) {
    forEachCell(L, [&](int i, int j, int k) { y(i, j, k) += x(i, j, k); });
}

// y -= c.
CUBEFSI_ALWAYS_INLINE void subtract(const CubeLayout& L, const FieldView& y, Real c) {
    forEachCell(L, [&](int i, int j, int k) { y(i, j, k) -= c; });
}

// Whole-field forms over a rank's cubes, on component 0. The two
// fields must have the same dim, n and number of cubes; ghosts may differ.
void axpy(Field& y, Real a, const Field& x);
void scaleAdd(Field& y, Real a, const Field& x);
void subtract(Field& y, Real c);

// Per-cube partial sums: out[lc] = sum over the interior of cell(i, j, k),
// in forEachCell order, where cell = makeCell(lc) (views are taken once per
// cube, not per cell).
template <class MakeCell>
std::vector<double> perCubeSums(const CubeLayout& L, int numCubes, MakeCell&& makeCell) {
    std::vector<double> out(static_cast<std::size_t>(numCubes), 0.0);
    for (int lc = 0; lc < numCubes; ++lc) {
        const auto cell = makeCell(lc);
        double s = 0.0;
        forEachCell(L, [&](int i, int j, int k) { s += cell(i, j, k); });
        out[static_cast<std::size_t>(lc)] = s;
    }
    return out;
}

// Per-cube partials of sum a * b over the interior (component 0).
std::vector<double> perCubeDots(const Field& a, const Field& b);

// Global dot product of a and b over every rank's cubes: the per-cube
// partials summed by Comm::sumReproducible, so the bits do not depend on the
// number of ranks or on the partition. Collective.
double dot(const Comm& comm, const Field& a, const Field& b);

} // namespace cubefsi
