// accumulate(): ghost contributions are summed into the interior cells they
// mirror, nothing is lost or counted twice, and ghosts are cleared.
#include "core/base/Comm.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "tests/support/TestGrids.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <vector>

using namespace cubefsi;
using test::LatticeCase;

namespace {

// Small integers, so every sum is exact whatever the order.
Real ghostDeposit(int cube, int i, int j, int k, int comp) {
    return 1.0 +
           static_cast<Real>((cube * 7 + (i + 3) * 5 + (j + 3) * 3 + (k + 3) * 11 + comp) % 13);
}

struct Expected {
    std::map<std::array<int, 4>, Real> byCell; // (gx, gy, gz, comp) -> sum
    Real total = 0.0;
};

// Computed identically on every rank from the whole grid.
Expected expectedSums(const CubeGrid& grid, const CubeLayout& L, int ncomp, int width) {
    Expected e;
    const Int3 total = grid.globalCells();
    for (int cube = 0; cube < grid.numCubes(); ++cube) {
        const Int3 o = grid.cellOrigin(cube);
        for (int c = 0; c < ncomp; ++c) {
            for (int k = -L.gz(); k < L.nz() + L.gz(); ++k) {
                for (int j = -L.ghost; j < L.n + L.ghost; ++j) {
                    for (int i = -L.ghost; i < L.n + L.ghost; ++i) {
                        const int idx[3] = {i, j, k};
                        bool interior = true;
                        bool inside = true;
                        int depth = 0;
                        std::array<int, 4> key{0, 0, 0, c};
                        for (std::size_t a = 0; a < 3; ++a) {
                            const int na = a < 2 || L.dim == 3 ? L.n : 1;
                            if (idx[a] < 0 || idx[a] >= na) {
                                interior = false;
                                depth = std::max(depth, idx[a] < 0 ? -idx[a] : idx[a] - na + 1);
                            }
                            int v = o[a] + idx[a];
                            if (v < 0 || v >= total[a]) {
                                if (!grid.periodic(static_cast<int>(a))) {
                                    inside = false;
                                }
                                v = (v % total[a] + total[a]) % total[a];
                            }
                            key[a] = v;
                        }
                        if (interior || !inside || depth > width) {
                            continue;
                        }
                        const Real d = ghostDeposit(cube, i, j, k, c);
                        e.byCell[key] += d;
                        e.total += d;
                    }
                }
            }
        }
    }
    return e;
}

} // namespace

TEST_CASE("accumulate sums ghost deposits into the mirrored interior cells", "[cube][mpi]") {
    const Comm comm;
    const std::vector<LatticeCase> cases = {
        {3, {1, 1, 1}, 4, {true, true, true}},    {3, {3, 2, 1}, 4, {true, false, true}},
        {3, {4, 4, 4}, 4, {true, true, true}},    {3, {5, 3, 2}, 4, {false, true, false}},
        {2, {1, 1, 1}, 4, {true, true, false}},   {2, {5, 3, 1}, 4, {true, false, false}},
        {2, {4, 4, 1}, 8, {false, false, false}},
    };
    for (const LatticeCase& lc : cases) {
        const CubeGrid grid = lc.grid();
        if (grid.numCubes() < comm.size()) {
            continue;
        }
        const Partition part = Partition::build(grid, comm);
        for (int width = 1; width <= 2; ++width) {
            INFO(lc.name() << " width " << width);
            const CubeLayout L{lc.dim, lc.n, 2};
            const int ncomp = 2;
            Field f("deposit", L, part.numMyCubes(), ncomp);
            // Interiors zero, every ghost cell carries its deposit (also the
            // ones beyond walls, which accumulate must leave alone).
            for (int cube : part.myCubes()) {
                for (int c = 0; c < ncomp; ++c) {
                    const FieldView v = f.view(part.localIndex(cube), c);
                    for (int k = -L.gz(); k < L.nz() + L.gz(); ++k) {
                        for (int j = -L.ghost; j < L.n + L.ghost; ++j) {
                            for (int i = -L.ghost; i < L.n + L.ghost; ++i) {
                                const bool interior =
                                    i >= 0 && i < L.n && j >= 0 && j < L.n && k >= 0 && k < L.nz();
                                v(i, j, k) = interior ? 0.0 : ghostDeposit(cube, i, j, k, c);
                            }
                        }
                    }
                }
            }
            HaloExchanger halo(grid, part, comm, L, width);
            halo.accumulate(f);

            const Expected e = expectedSums(grid, L, ncomp, width);
            long long wrong = 0;
            Real interiorTotal = 0.0;
            long long staleGhosts = 0;
            for (int cube : part.myCubes()) {
                const Int3 o = grid.cellOrigin(cube);
                for (int c = 0; c < ncomp; ++c) {
                    const ConstFieldView v = f.cview(part.localIndex(cube), c);
                    for (int k = 0; k < L.nz(); ++k) {
                        for (int j = 0; j < L.n; ++j) {
                            for (int i = 0; i < L.n; ++i) {
                                const auto it = e.byCell.find({o[0] + i, o[1] + j, o[2] + k, c});
                                const Real want = it == e.byCell.end() ? 0.0 : it->second;
                                wrong += v(i, j, k) != want ? 1 : 0;
                                interiorTotal += v(i, j, k);
                            }
                        }
                    }
                    // Ghosts with a neighbour within `width` are cleared.
                    for (int j = -width; j < 0; ++j) {
                        const bool hasNeighbour = grid.neighbour(cube, Offset{{0, -1, 0}}) >= 0;
                        if (hasNeighbour && v(L.n / 2, j, 0) != 0.0) {
                            ++staleGhosts;
                        }
                    }
                }
            }
            CHECK(comm.sum(wrong) == 0);
            CHECK(comm.sum(staleGhosts) == 0);
            CHECK(comm.sum(interiorTotal) == Approx(e.total).epsilon(1e-15));
        }
    }
}

TEST_CASE("accumulate is bitwise independent of the partition", "[cube][mpi]") {
    // Non-integer deposits: round-off would show if the order of addition
    // depended on which cubes are local.
    const Comm comm;
    const CubeGrid grid(2, Int3{4, 3, 1}, 4, Vec3::Zero(), 1.0, {true, true, false});
    const CubeLayout L{2, 4, 2};
    auto run = [&](const Partition& part) {
        Field f("deposit", L, part.numMyCubes(), 1);
        for (int cube : part.myCubes()) {
            const FieldView v = f.view(part.localIndex(cube));
            for (int j = -2; j < 6; ++j) {
                for (int i = -2; i < 6; ++i) {
                    v(i, j) = 0.1 * (cube + 1) + 1.0 / (3 + i + 7 * j + 50);
                }
            }
        }
        HaloExchanger halo(grid, part, comm, L, 2);
        halo.accumulate(f);
        // Global interior values in cube order, gathered on every rank.
        std::vector<Real> global(static_cast<std::size_t>(grid.numCubes() * 16), 0.0);
        for (int cube : part.myCubes()) {
            const ConstFieldView v = f.cview(part.localIndex(cube));
            for (int j = 0; j < 4; ++j) {
                for (int i = 0; i < 4; ++i) {
                    global[static_cast<std::size_t>(cube * 16 + i + 4 * j)] = v(i, j);
                }
            }
        }
        std::vector<Real> out(global.size());
        MPI_Allreduce(global.data(), out.data(), static_cast<int>(global.size()), MPI_DOUBLE,
                      MPI_SUM, comm.raw());
        return out;
    };
    const Partition metis = Partition::build(grid, comm);
    std::vector<int> roundRobin(static_cast<std::size_t>(grid.numCubes()));
    for (int c = 0; c < grid.numCubes(); ++c) {
        roundRobin[static_cast<std::size_t>(c)] = c % comm.size();
    }
    const Partition other(grid, roundRobin, comm.size(), comm.rank());
    const std::vector<Real> a = run(metis);
    const std::vector<Real> b = run(other);
    CHECK(a == b);
}
