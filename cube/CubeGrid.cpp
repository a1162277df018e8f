#include "cube/CubeGrid.hpp"

#include "core/base/Error.hpp"

#include <cmath>
#include <string>

namespace cubefsi {

CubeGrid::CubeGrid(int dimension, Int3 cubes, int cellsPerCube, Vec3 lo, Real dx,
                   std::array<bool, 3> periodic)
    : m_dim(dimension), m_cubes(cubes), m_n(cellsPerCube), m_lo(lo), m_dx(dx),
      m_periodic(periodic) {
    if (m_dim != 2 && m_dim != 3) {
        throw InternalError("CubeGrid: dimension must be 2 or 3");
    }
    if (m_dim == 2) {
        m_cubes[2] = 1;
        m_periodic[2] = false;
    }
    for (int a = 0; a < 3; ++a) {
        if (m_cubes[static_cast<std::size_t>(a)] < 1) {
            throw InternalError("CubeGrid: cube counts must be positive");
        }
    }
    if (m_n < 1 || dx <= 0.0) {
        throw InternalError("CubeGrid: cells per cube and dx must be positive");
    }
    const int zr = m_dim == 3 ? 1 : 0;
    for (int dz = -zr; dz <= zr; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx_ = -1; dx_ <= 1; ++dx_) {
                if (dx_ != 0 || dy != 0 || dz != 0) {
                    m_offsets.push_back(Offset{{dx_, dy, dz}});
                }
            }
        }
    }
    m_boundaryFaces.assign(static_cast<std::size_t>(numCubes()), 0);
    for (int id = 0; id < numCubes(); ++id) {
        const Int3 c = lattice(id);
        for (int face = 0; face < 2 * m_dim; ++face) {
            const auto axis = static_cast<std::size_t>(faceAxis(face));
            const bool boundary =
                !m_periodic[axis] &&
                (faceSide(face) == 0 ? c[axis] == 0 : c[axis] == m_cubes[axis] - 1);
            if (boundary) {
                m_boundaryFaces[static_cast<std::size_t>(id)] |=
                    static_cast<unsigned char>(1u << face);
            }
        }
    }
}

long long CubeGrid::cellsPerCubeTotal() const {
    long long c = static_cast<long long>(m_n) * m_n;
    return m_dim == 3 ? c * m_n : c;
}

Vec3 CubeGrid::hi() const {
    Vec3 h = m_lo;
    for (int a = 0; a < m_dim; ++a) {
        h[a] += m_dx * m_n * m_cubes[static_cast<std::size_t>(a)];
    }
    return h;
}

Int3 CubeGrid::globalCells() const {
    return Int3{m_cubes[0] * m_n, m_cubes[1] * m_n, m_dim == 3 ? m_cubes[2] * m_n : 1};
}

Int3 CubeGrid::lattice(int id) const {
    return Int3{id % m_cubes[0], (id / m_cubes[0]) % m_cubes[1], id / (m_cubes[0] * m_cubes[1])};
}

Vec3 CubeGrid::cubeLo(int id) const {
    const Int3 c = lattice(id);
    Vec3 x = m_lo;
    for (int a = 0; a < m_dim; ++a) {
        x[a] += m_dx * m_n * c[static_cast<std::size_t>(a)];
    }
    return x;
}

Int3 CubeGrid::cellOrigin(int id) const {
    const Int3 c = lattice(id);
    return Int3{c[0] * m_n, c[1] * m_n, m_dim == 3 ? c[2] * m_n : 0};
}

int CubeGrid::neighbour(int id, const Offset& o) const {
    Int3 c = lattice(id);
    for (std::size_t a = 0; a < 3; ++a) {
        int v = c[a] + o.d[a];
        if (v < 0 || v >= m_cubes[a]) {
            if (!m_periodic[a]) {
                return -1;
            }
            v = (v + m_cubes[a]) % m_cubes[a];
        }
        c[a] = v;
    }
    return this->id(c);
}

int CubeGrid::offsetIndex(const Offset& o) const {
    for (std::size_t n = 0; n < m_offsets.size(); ++n) {
        if (m_offsets[n] == o) {
            return static_cast<int>(n);
        }
    }
    throw InternalError("CubeGrid::offsetIndex: not a neighbour offset");
}

int CubeGrid::cubeContaining(const Vec3& x) const {
    Int3 c{0, 0, 0};
    for (int a = 0; a < m_dim; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        const Real width = m_dx * m_n;
        long long v = static_cast<long long>(std::floor((x[a] - m_lo[a]) / width));
        if (v < 0 || v >= m_cubes[ua]) {
            if (m_periodic[ua]) {
                v = ((v % m_cubes[ua]) + m_cubes[ua]) % m_cubes[ua];
            } else if (v == m_cubes[ua] && x[a] <= m_lo[a] + width * m_cubes[ua]) {
                v = m_cubes[ua] - 1; // a point on the high wall belongs to the last cube
            } else {
                return -1;
            }
        }
        c[ua] = static_cast<int>(v);
    }
    return id(c);
}

} // namespace cubefsi
