// Halo equals neighbour: every ghost cell with a neighbour cube holds the value
// of the global cell it mirrors (faces, edges, corners, periodic wrap), for
// several lattices in 2D and 3D, on any number of ranks.
#include "core/base/Comm.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "tests/support/TestGrids.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

using namespace cubefsi;
using test::LatticeCase;

namespace {

constexpr Real kSentinel = -12345.0;

Real cellValue(const Int3& g, int comp, int fieldIndex) {
    return g[0] + 1000.0 * g[1] + 1.0e6 * g[2] + 0.25 * comp + 0.125 * fieldIndex;
}

// The global cell that ghost/interior cell (i,j,k) of `cube` mirrors, or false
// when it lies beyond a non-periodic face.
bool mirroredCell(const CubeGrid& grid, int cube, int i, int j, int k, Int3& out) {
    const Int3 origin = grid.cellOrigin(cube);
    const Int3 total = grid.globalCells();
    const int idx[3] = {i, j, k};
    for (std::size_t a = 0; a < 3; ++a) {
        int v = origin[a] + idx[a];
        if (v < 0 || v >= total[a]) {
            if (!grid.periodic(static_cast<int>(a))) {
                return false;
            }
            v = (v % total[a] + total[a]) % total[a];
        }
        out[a] = v;
    }
    return true;
}

// Counts ghost cells (within `width`) that do not hold the expected value.
long long checkGhosts(const CubeGrid& grid, const Partition& part,
                      const std::vector<Field*>& fields, int width) {
    long long bad = 0;
    for (int cube : part.myCubes()) {
        const int local = part.localIndex(cube);
        for (std::size_t f = 0; f < fields.size(); ++f) {
            const CubeLayout& L = fields[f]->layout();
            for (int c = 0; c < fields[f]->numComponents(); ++c) {
                const ConstFieldView v = static_cast<const Field*>(fields[f])->view(local, c);
                for (int k = -L.gz(); k < L.nz() + L.gz(); ++k) {
                    for (int j = -L.ghost; j < L.n + L.ghost; ++j) {
                        for (int i = -L.ghost; i < L.n + L.ghost; ++i) {
                            const bool inX = i >= 0 && i < L.n;
                            const bool inY = j >= 0 && j < L.n;
                            const bool inZ = k >= 0 && k < L.nz();
                            const int depth =
                                std::max({i < 0 ? -i : i - L.n + 1, j < 0 ? -j : j - L.n + 1,
                                          L.dim == 3 ? (k < 0 ? -k : k - L.n + 1) : 0});
                            if (inX && inY && inZ) {
                                continue;
                            }
                            Int3 g{};
                            Real expected = kSentinel;
                            if (depth <= width && mirroredCell(grid, cube, i, j, k, g)) {
                                expected = cellValue(g, c, static_cast<int>(f));
                            }
                            if (v(i, j, k) != expected) {
                                ++bad;
                            }
                        }
                    }
                }
            }
        }
    }
    return bad;
}

void fillInteriors(const CubeGrid& grid, const Partition& part, const std::vector<Field*>& fields) {
    for (std::size_t f = 0; f < fields.size(); ++f) {
        fields[f]->fill(kSentinel);
        const CubeLayout& L = fields[f]->layout();
        for (int cube : part.myCubes()) {
            const Int3 o = grid.cellOrigin(cube);
            for (int c = 0; c < fields[f]->numComponents(); ++c) {
                const FieldView v = fields[f]->view(part.localIndex(cube), c);
                for (int k = 0; k < L.nz(); ++k) {
                    for (int j = 0; j < L.n; ++j) {
                        for (int i = 0; i < L.n; ++i) {
                            v(i, j, k) = cellValue(Int3{o[0] + i, o[1] + j, o[2] + k}, c,
                                                   static_cast<int>(f));
                        }
                    }
                }
            }
        }
    }
}

const std::vector<LatticeCase>& lattices() {
    static const std::vector<LatticeCase> all = {
        {3, {1, 1, 1}, 4, {true, true, true}},     {3, {3, 2, 1}, 4, {true, false, true}},
        {3, {4, 4, 4}, 4, {true, true, true}},     {3, {5, 3, 2}, 4, {false, true, false}},
        {3, {2, 2, 2}, 4, {false, false, false}},  {3, {2, 1, 3}, 8, {true, true, true}},
        {2, {1, 1, 1}, 4, {true, true, false}},    {2, {3, 2, 1}, 8, {true, false, false}},
        {2, {4, 4, 1}, 4, {true, true, false}},    {2, {5, 3, 1}, 4, {false, true, false}},
        {2, {2, 2, 1}, 16, {false, false, false}},
    };
    return all;
}

} // namespace

TEST_CASE("Halo exchange: every ghost equals the global cell it mirrors", "[cube][mpi]") {
    const Comm comm;
    int tested = 0;
    for (const LatticeCase& lc : lattices()) {
        const CubeGrid grid = lc.grid();
        if (grid.numCubes() < comm.size()) {
            continue; // more ranks than cubes is an input error, tested elsewhere
        }
        const Partition part = Partition::build(grid, comm);
        for (int width = 1; width <= 2; ++width) {
            for (bool split : {false, true}) {
                INFO(lc.name() << " width " << width << (split ? " start/finish" : " exchange"));
                const CubeLayout layout{lc.dim, lc.n, 2};
                Field scalar("s", layout, part.numMyCubes(), 1);
                Field vector("v", layout, part.numMyCubes(), lc.dim);
                Field tensor("t", layout, part.numMyCubes(), 6);
                const std::vector<Field*> fields{&scalar, &vector, &tensor};
                fillInteriors(grid, part, fields);
                HaloExchanger halo(grid, part, comm, layout, width);
                if (split) {
                    halo.start(fields);
                    halo.finish();
                } else {
                    halo.exchange(fields);
                }
                const long long bad = comm.sum(checkGhosts(grid, part, fields, width));
                CHECK(bad == 0);
                // A second exchange on the same plan gives the same result.
                halo.exchange(fields);
                CHECK(comm.sum(checkGhosts(grid, part, fields, width)) == 0);
                ++tested;
            }
        }
    }
    CHECK(tested >= 4 * 4);
}

TEST_CASE("Halo exchange: one message per neighbour rank", "[cube][mpi]") {
    const Comm comm;
    const CubeGrid grid(3, Int3{4, 4, 4}, 4, Vec3::Zero(), 1.0, {true, true, true});
    const Partition part = Partition::build(grid, comm);
    const CubeLayout layout{3, 4, 2};
    HaloExchanger halo(grid, part, comm, layout, 2);
    const PartitionStats stats = part.stats(grid);
    CHECK(halo.numPeers() ==
          static_cast<int>(stats.neighbourRanks[static_cast<std::size_t>(comm.rank())].size()));
}
