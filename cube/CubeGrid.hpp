// CubeGrid: the global lattice of equal cubes, identical on every rank.
// Cube ids are lexicographic, x fastest: id = cx + Cx*(cy + Cy*cz). Each cube
// has N cells per side and the same cell size dx in every direction. In 2D the
// lattice has Cz = 1, and neighbour offsets have dz = 0 (8 neighbours, not 26).
// Pure geometry: no ownership (see Partition), no data (see Field). Local.
#pragma once

#include "core/base/Types.hpp"
#include "cube/FaceType.hpp"

#include <array>
#include <vector>

namespace cubefsi {

// A neighbour direction: each of dx, dy, dz in {-1, 0, 1}, not all zero.
struct Offset {
    int d[3];
    bool operator==(const Offset& o) const {
        return d[0] == o.d[0] && d[1] == o.d[1] && d[2] == o.d[2];
    }
    Offset operator-() const { return Offset{{-d[0], -d[1], -d[2]}}; }
};

class CubeGrid {
public:
    CubeGrid(int dimension, Int3 cubes, int cellsPerCube, Vec3 lo, Real dx,
             std::array<bool, 3> periodic);

    int dimension() const { return m_dim; }
    const Int3& cubes() const { return m_cubes; }
    int numCubes() const { return m_cubes[0] * m_cubes[1] * m_cubes[2]; }
    int cellsPerCube() const { return m_n; }
    long long cellsPerCubeTotal() const; // N^d
    long long numCells() const { return cellsPerCubeTotal() * numCubes(); }
    Real dx() const { return m_dx; }
    const Vec3& lo() const { return m_lo; }
    Vec3 hi() const;
    bool periodic(int axis) const { return m_periodic[static_cast<std::size_t>(axis)]; }
    // Global cell count per direction (1 in z for 2D).
    Int3 globalCells() const;

    int id(const Int3& lattice) const {
        return lattice[0] + m_cubes[0] * (lattice[1] + m_cubes[1] * lattice[2]);
    }
    Int3 lattice(int id) const;
    // Lower corner of a cube and of its first interior cell's face.
    Vec3 cubeLo(int id) const;
    // Global index of a cube's first interior cell.
    Int3 cellOrigin(int id) const;

    // The neighbours of a cube, in the order of offsets(): -1 where the offset
    // leaves the domain through a non-periodic face. A cube can be its own
    // neighbour, or the same cube can appear twice (small periodic lattices).
    int neighbour(int id, const Offset& o) const;
    // The 26 (3D) or 8 (2D) offsets, in a fixed order.
    const std::vector<Offset>& offsets() const { return m_offsets; }
    int offsetIndex(const Offset& o) const;

    // True when face f (x_lo .. z_hi) of this cube lies on a non-periodic
    // domain boundary. In 2D the z faces are never boundaries. A table lookup:
    // boundary fills and face kernels ask per cube and face on every level.
    bool isBoundaryFace(int id, int face) const {
        return (m_boundaryFaces[static_cast<std::size_t>(id)] >> face) & 1;
    }

    // Cube containing point x (clamped to the domain for points on its
    // boundary); -1 when x is outside a non-periodic direction.
    int cubeContaining(const Vec3& x) const;

private:
    int m_dim;
    Int3 m_cubes;
    int m_n;
    Vec3 m_lo;
    Real m_dx;
    std::array<bool, 3> m_periodic;
    std::vector<Offset> m_offsets;
    std::vector<unsigned char> m_boundaryFaces; // per cube: bit f set when face f is a boundary
};

} // namespace cubefsi
