#include "core/state/CellLocation.hpp"

#include "cube/CellLoops.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cubefsi {

CellLocation agreeOnFirstCell(const Partition& partition, const Comm& comm, int cube,
                              const Int3& cell) {
    const int lowest = comm.min(cube);
    CellLocation where;
    if (lowest == INT_MAX) {
        return where;
    }
    where.cube = lowest;
    where.owner = partition.owner(lowest);
    where.cell = cell;
    comm.broadcast(where.cell, where.owner);
    if (comm.rank() == where.owner) {
        where.localCube = partition.localIndex(lowest);
    }
    return where;
}

CellLocation findNonFinite(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                           const Field& f, int component) {
    return findFirstCell(grid, partition, comm, [&](int lc, int i, int j, int k) {
        return !std::isfinite(f.view(lc, component)(i, j, k));
    });
}

std::string describeWorstValue(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                               const Field& f, int component) {
    auto value = [&](int lc, int i, int j, int k) { return f.view(lc, component)(i, j, k); };
    CellLocation where = findNonFinite(grid, partition, comm, f, component);
    const bool finite = !where.found();
    double largest = 0.0;
    if (finite) {
        forEachCubeCell(partition.numMyCubes(), f.layout(), [&](int lc, int i, int j, int k) {
            largest = std::max(largest, std::abs(value(lc, i, j, k)));
        });
        largest = comm.max(largest);
        where = findFirstCell(grid, partition, comm, [&](int lc, int i, int j, int k) {
            return std::abs(value(lc, i, j, k)) == largest;
        });
    } else if (comm.rank() == where.owner) {
        largest = value(where.localCube, where.cell[0], where.cell[1], where.cell[2]);
    }
    if (!where.found()) {
        return "no cell to name"; // no cubes at all
    }
    comm.broadcast(largest, where.owner);
    std::ostringstream s;
    if (finite) {
        s << "largest |value| " << largest;
    } else {
        s << "first non-finite value (" << largest << ")";
    }
    s << " at " << describeCell(grid, where);
    return s.str();
}

std::string describeCell(const CubeGrid& grid, const CellLocation& where) {
    const int d = grid.dimension();
    const Int3 origin = grid.cellOrigin(where.cube);
    const Vec3 lo = grid.cubeLo(where.cube);
    std::ostringstream s;
    s.precision(6);
    auto list = [&](auto value) {
        s << "(";
        for (int a = 0; a < d; ++a) {
            s << (a > 0 ? ", " : "") << value(a);
        }
        s << ")";
    };
    const auto a3 = [](int a) { return static_cast<std::size_t>(a); };
    s << "cube " << where.cube << ", cell ";
    list([&](int a) { return where.cell[a3(a)]; });
    s << " of the cube = global cell ";
    list([&](int a) { return origin[a3(a)] + where.cell[a3(a)]; });
    s << ", x = ";
    list([&](int a) { return lo[a] + grid.dx() * (where.cell[a3(a)] + 0.5); });
    return s.str();
}

} // namespace cubefsi
