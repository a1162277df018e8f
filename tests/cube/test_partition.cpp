#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"
#include "cube/Partition.hpp"
#include "tests/support/TestGrids.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace cubefsi;
using test::LatticeCase;

namespace {
const std::vector<LatticeCase>& lattices() {
    static const std::vector<LatticeCase> all = {
        {2, {4, 4, 1}, 16, {false, false, false}}, {2, {8, 8, 1}, 8, {true, true, false}},
        {2, {6, 4, 1}, 8, {true, false, false}},   {2, {16, 2, 1}, 8, {false, false, false}},
        {3, {4, 4, 4}, 8, {false, false, false}},  {3, {6, 4, 2}, 8, {true, true, true}},
        {3, {4, 3, 3}, 8, {false, true, false}},   {3, {8, 4, 4}, 8, {false, false, false}},
    };
    return all;
}

// The best imbalance integer cube counts allow: ceil(C/P) / (C/P) - 1.
double granularity(int cubes, int parts) {
    const double mean = static_cast<double>(cubes) / parts;
    return std::ceil(mean) / mean - 1.0;
}
} // namespace

TEST_CASE("Partition: every cube owned exactly once, identical on every rank", "[cube][mpi]") {
    const Comm comm;
    for (const LatticeCase& lc : lattices()) {
        const CubeGrid grid = lc.grid();
        INFO(lc.name());
        const Partition part = Partition::build(grid, comm);
        long long mine = part.numMyCubes();
        CHECK(comm.sum(mine) == grid.numCubes());
        for (int c : part.myCubes()) {
            CHECK(part.owner(c) == comm.rank());
        }
        // The owner map on every rank equals rank 0's.
        std::vector<int> root = part.owners();
        MPI_Bcast(root.data(), grid.numCubes(), MPI_INT, 0, comm.raw());
        CHECK(comm.allTrue(root == part.owners()));
        // Local indices run 0..n-1 in id order.
        for (int n = 0; n < part.numMyCubes(); ++n) {
            CHECK(part.localIndex(part.myCubes()[static_cast<std::size_t>(n)]) == n);
        }
    }
}

TEST_CASE("Partition: balanced, deterministic, sensible edge cut", "[cube]") {
    for (const LatticeCase& lc : lattices()) {
        const CubeGrid grid = lc.grid();
        for (int parts = 1; parts <= 8; ++parts) {
            INFO(lc.name() << " parts " << parts);
            const std::vector<int> owners = Partition::computeOwners(grid, parts);
            CHECK(owners == Partition::computeOwners(grid, parts)); // run to run
            const Partition part(grid, owners, parts, 0);
            const PartitionStats s = part.stats(grid);
            for (int count : s.cubesPerRank) {
                CHECK(count >= 1);
            }
            if (grid.numCubes() >= 4 * parts) {
                CHECK(s.imbalance <= std::max(0.05, granularity(grid.numCubes(), parts)) + 1e-12);
            }
            // Every cut face cell is sent by both of its ranks.
            long long halo = 0;
            for (long long h : s.haloFaceCellsPerRank) {
                halo += h;
            }
            CHECK(halo == 2 * s.edgeCut);
            if (parts == 1) {
                CHECK(s.edgeCut == 0);
                CHECK(s.imbalance == 0.0);
            }
        }
    }
    // Two halves of a 4x4 square: a straight cut of 4 cube faces is optimal.
    const CubeGrid square(2, Int3{4, 4, 1}, 16, Vec3::Zero(), 1.0, {false, false, false});
    const Partition halves(square, Partition::computeOwners(square, 2), 2, 0);
    CHECK(halves.stats(square).edgeCut == 4 * 16);
    CHECK(halves.stats(square).haloFaceCellsPerRank == std::vector<long long>{4 * 16, 4 * 16});
}

TEST_CASE("Partition: extra per-cube weight moves cubes between parts", "[cube]") {
    const CubeGrid grid(2, Int3{8, 1, 1}, 8, Vec3::Zero(), 1.0, {false, false, false});
    std::vector<long long> extra(8, 0);
    extra[0] = extra[1] = 64 * 2; // two heavy cubes (3x a plain one): balance is 2 vs 6 cubes
    const Partition part(grid, Partition::computeOwners(grid, 2, extra), 2, 0);
    const PartitionStats s = part.stats(grid, extra);
    CHECK(s.imbalance <= 0.05);
    CHECK(std::min(s.cubesPerRank[0], s.cubesPerRank[1]) == 2);
}

TEST_CASE("Partition: a second constraint (particles) is balanced separately from the cells",
          "[cube]") {
    // Particles only in a disc in the right half of a 16 x 16 lattice: a
    // cells-only partition may give them all to one part; with the second
    // constraint every part gets its share of both (cells within cube
    // granularity + 1 %, particles within METIS's 5 % + one cube of them).
    const CubeGrid grid(2, Int3{16, 16, 1}, 8, Vec3::Zero(), 1.0, {false, false, false});
    std::vector<long long> particles(static_cast<std::size_t>(grid.numCubes()), 0);
    long long total = 0;
    for (int c = 0; c < grid.numCubes(); ++c) {
        const Int3 l = grid.lattice(c);
        const double x = (l[0] + 0.5) / 16.0 - 0.7;
        const double y = (l[1] + 0.5) / 16.0 - 0.5;
        if (x * x + y * y < 0.2 * 0.2) {
            particles[static_cast<std::size_t>(c)] = 256;
            total += 256;
        }
    }
    for (const int parts : {2, 3, 4, 7}) {
        INFO(parts << " parts");
        const std::vector<int> owners = Partition::computeOwners(grid, parts, {}, particles);
        CHECK(owners == Partition::computeOwners(grid, parts, {}, particles)); // deterministic
        const Partition part(grid, owners, parts, 0);
        const PartitionStats s = part.stats(grid);
        CHECK(s.imbalance <= granularity(grid.numCubes(), parts) + 0.01);
        std::vector<long long> load(static_cast<std::size_t>(parts), 0);
        for (int c = 0; c < grid.numCubes(); ++c) {
            load[static_cast<std::size_t>(owners[static_cast<std::size_t>(c)])] +=
                particles[static_cast<std::size_t>(c)];
        }
        const double mean = static_cast<double>(total) / parts;
        for (const long long l : load) {
            CHECK(std::abs(static_cast<double>(l) - mean) <= 0.05 * mean + 256.0);
        }
    }
    // All-zero second weights are no constraint: the cells-only owners.
    CHECK(Partition::computeOwners(grid, 3, {}, std::vector<long long>(particles.size(), 0)) ==
          Partition::computeOwners(grid, 3));
}

TEST_CASE("Partition: more parts than cubes is an input error", "[cube]") {
    const CubeGrid grid(2, Int3{2, 1, 1}, 8, Vec3::Zero(), 1.0, {false, false, false});
    CHECK_THROWS_AS(Partition::computeOwners(grid, 3), InputError);
    CHECK_THROWS_WITH(Partition::computeOwners(grid, 3), Catch::Contains("only 2 cubes"));
}
