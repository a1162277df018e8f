// CellLocation: where in the mesh something went wrong. findFirstCell() is the
// first cell, over every rank, at which a local test holds; "first" in the
// global order (the lowest global cube id, then k, j, i within the cube), so
// the answer is the same on every rank and for every rank count and
// partition. The failure messages (non-finite values, CFL violations, a
// solver breaking down) name the place with describeCell().
#pragma once

#include "core/base/Comm.hpp"
#include "core/base/Types.hpp"
#include "cube/CellLoops.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"

#include <climits>
#include <string>

namespace cubefsi {

struct CellLocation {
    int cube = -1;      // global cube id; -1: the test held nowhere
    Int3 cell{0, 0, 0}; // (i, j, k) within the cube
    int owner = -1;     // the rank that holds the cube
    int localCube = -1; // its local index there; -1 on the other ranks
    bool found() const { return cube >= 0; }
};

// Collective. Every rank passes its own lowest candidate (cube INT_MAX: none).
CellLocation agreeOnFirstCell(const Partition& partition, const Comm& comm, int cube,
                              const Int3& cell);

// Collective. test(localCube, i, j, k) is evaluated on the interior cells of
// this rank's cubes, in global order, until it first holds.
template <class Test>
CellLocation findFirstCell(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                           Test&& test) {
    const int n = grid.cellsPerCube();
    const int nz = grid.dimension() == 3 ? n : 1;
    int bestCube = INT_MAX;
    Int3 bestCell{0, 0, 0};
    auto scan = [&](int lc) {
        for (int k = 0; k < nz; ++k) {
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    if (test(lc, i, j, k)) {
                        bestCell = {i, j, k};
                        return true;
                    }
                }
            }
        }
        return false;
    };
    forEachOwnedCube(grid, partition, [&](const OwnedCube& cube) {
        if (cube.id < bestCube && scan(cube.local)) {
            bestCube = cube.id;
        }
    });
    return agreeOnFirstCell(partition, comm, bestCube, bestCell);
}

// Collective. The first interior cell where component `component` of f (a
// field in the partition's local cube order) is NaN or infinite.
CellLocation findNonFinite(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                           const Field& f, int component = 0);

// Collective. What went wrong with component `component` of f, and where:
// "first non-finite value (nan) at <cell>", or when every value is finite
// (a norm overflowed) "largest |value| 2.1e+306 at <cell>".
std::string describeWorstValue(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                               const Field& f, int component = 0);

// "cube 3, cell (1, 2) of the cube = global cell (9, 2), x = (0.59, 0.16)":
// the cube, the cell in it and in the whole mesh, and the cell centre.
std::string describeCell(const CubeGrid& grid, const CellLocation& where);

} // namespace cubefsi
