// Small grids for tests: a lattice with unit cells (dx = 1) at the origin.
#pragma once

#include "cube/CubeGrid.hpp"

#include <array>
#include <sstream>
#include <string>

namespace cubefsi::test {

struct LatticeCase {
    int dim;
    Int3 cubes;
    int n;
    std::array<bool, 3> periodic;

    CubeGrid grid() const { return CubeGrid(dim, cubes, n, Vec3::Zero(), 1.0, periodic); }
    std::string name() const {
        std::ostringstream s;
        s << dim << "D " << cubes[0] << "x" << cubes[1];
        if (dim == 3) {
            s << "x" << cubes[2];
        }
        s << " N=" << n << " periodic=";
        for (int a = 0; a < dim; ++a) {
            s << (periodic[static_cast<std::size_t>(a)] ? 1 : 0);
        }
        return s.str();
    }
};

} // namespace cubefsi::test
