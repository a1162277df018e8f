// Moving a SimulationState between partitions (rebalancing): every cube's
// cell fields (every field of cellFields(), every component, ghost layers
// included) and its particle set (every member the state keeps, in order)
// arrive bitwise unchanged at the cube's new owner, through a chain of
// explicit partitions (METIS, round robin, everything on one rank, reversed
// blocks, back), in 2D and 3D, with empty sets and ranks without cubes; the
// scalars stay; CubeRedistribution counts the cubes that changed owner.
#include "core/base/Comm.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/CellLoops.hpp"
#include "cube/CubeRedistribution.hpp"
#include "cube/Partition.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <vector>

using namespace cubefsi;

namespace {

std::uint64_t mix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// A value that is a function of its labels only, so any owner can check it.
Real label(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    const std::uint64_t h = mix(mix(mix(a) ^ b) ^ c);
    return static_cast<Real>(h >> 11) * 0x1.0p-53 - 0.5;
}

std::size_t particlesOf(int cube) {
    return static_cast<std::size_t>((cube * 7) % 5);
} // 0 for some cubes

Particle particleOf(const CubeGrid& grid, int cube, std::size_t n) {
    Particle p;
    p.id = static_cast<GlobalId>(cube) * 1000 + n;
    p.body = static_cast<int>(n % 3);
    const Vec3 lo = grid.cubeLo(cube);
    for (int a = 0; a < 3; ++a) {
        const auto k = static_cast<std::uint64_t>(a);
        p.x[a] = a < grid.dimension() ? lo[a] + 0.25 + 0.5 * label(p.id, 1, k) : 0.0;
        p.X[a] = label(p.id, 2, k);
        p.vPrev[a] = label(p.id, 3, k);
        p.wrapShift[a] = label(p.id, 4, k);
    }
    p.volume = label(p.id, 5, 0);
    return p;
}

void fill(SimulationState& s) {
    const std::vector<Field*> fields = s.cellFields();
    for (std::size_t f = 0; f < fields.size(); ++f) {
        Field& field = *fields[f];
        const std::size_t words =
            static_cast<std::size_t>(field.numComponents()) * field.layout().blockSize();
        forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& owned) {
            const auto cube = static_cast<std::uint64_t>(owned.id);
            Real* block = field.block(owned.local);
            for (std::size_t k = 0; k < words; ++k) {
                block[k] = label(f, cube, k);
            }
        });
    }
    for (int l = 0; l < s.particles.numSets(); ++l) {
        const int cube = s.particles.cube(l);
        for (std::size_t n = 0; n < particlesOf(cube); ++n) {
            s.particles.set(l).push(particleOf(s.grid(), cube, n));
        }
    }
}

// Local mismatches of fields, particles and the container's cube list.
long long mismatches(const SimulationState& s) {
    long long bad = 0;
    const std::vector<const Field*> fields = s.cellFields();
    for (std::size_t f = 0; f < fields.size(); ++f) {
        const Field& field = *fields[f];
        const std::size_t words =
            static_cast<std::size_t>(field.numComponents()) * field.layout().blockSize();
        if (field.numCubes() != s.partition().numMyCubes() ||
            field.data().size() != words * static_cast<std::size_t>(s.partition().numMyCubes())) {
            return bad + 1;
        }
        forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& owned) {
            const auto cube = static_cast<std::uint64_t>(owned.id);
            const Real* block = field.block(owned.local);
            for (std::size_t k = 0; k < words; ++k) {
                const Real expected = label(f, cube, k);
                bad += std::memcmp(&block[k], &expected, sizeof(Real)) != 0 ? 1 : 0;
            }
        });
    }
    if (!s.particles.matches(s.partition())) {
        return bad + 1;
    }
    for (int l = 0; l < s.particles.numSets(); ++l) {
        const int cube = s.particles.cube(l);
        const ParticleSet& set = s.particles.set(l);
        if (set.size() != particlesOf(cube)) {
            ++bad;
            continue;
        }
        for (std::size_t n = 0; n < set.size(); ++n) {
            const Particle got = set.particle(n);
            const Particle want = particleOf(s.grid(), cube, n);
            bad += got.id != want.id || got.body != want.body ? 1 : 0;
            bad += std::memcmp(got.x.data(), want.x.data(), sizeof(Vec3)) != 0 ? 1 : 0;
            bad += std::memcmp(got.X.data(), want.X.data(), sizeof(Vec3)) != 0 ? 1 : 0;
            bad += std::memcmp(got.vPrev.data(), want.vPrev.data(), sizeof(Vec3)) != 0 ? 1 : 0;
            bad +=
                std::memcmp(got.wrapShift.data(), want.wrapShift.data(), sizeof(Vec3)) != 0 ? 1 : 0;
            bad += std::memcmp(&got.volume, &want.volume, sizeof(Real)) != 0 ? 1 : 0;
        }
    }
    return bad;
}

std::vector<int> ownersBy(const CubeGrid& grid, int ranks, int kind) {
    const int n = grid.numCubes();
    std::vector<int> owners(static_cast<std::size_t>(n));
    for (int c = 0; c < n; ++c) {
        switch (kind) {
        case 0:
            owners[static_cast<std::size_t>(c)] = (3 * c + 1) % ranks;
            break; // round robin
        case 1:
            owners[static_cast<std::size_t>(c)] = ranks - 1;
            break; // one rank holds all
        default:
            owners[static_cast<std::size_t>(c)] = ranks - 1 - (c * ranks) / n;
            break; // reversed blocks
        }
    }
    return owners;
}

} // namespace

TEST_CASE("repartition moves every cube's fields and particles unchanged", "[repartition][mpi]") {
    const Comm comm;
    const int ranks = comm.size();
    const auto grid =
        GENERATE(CubeGrid(2, Int3{5, 3, 1}, 4, Vec3(0.0, 0.0, 0.0), 0.25, {true, false, false}),
                 CubeGrid(3, Int3{3, 2, 2}, 4, Vec3(-1.0, 0.0, 2.0), 0.5, {false, false, false}));
    INFO("dimension " << grid.dimension() << ", " << ranks << " ranks");
    SimulationState s(grid, Partition::build(grid, comm));
    fill(s);
    s.step = 17;
    s.time = 0.125;
    s.dtPrev = 0.01;
    s.hasRhsHistory = true;
    s.particleDtPrev = 0.02;
    REQUIRE(comm.sum(mismatches(s)) == 0);

    std::vector<std::vector<int>> chain = {ownersBy(grid, ranks, 0), ownersBy(grid, ranks, 1),
                                           ownersBy(grid, ranks, 2), s.partition().owners()};
    for (std::size_t n = 0; n < chain.size(); ++n) {
        INFO("partition " << n << " of the chain");
        const std::vector<int> before = s.partition().owners();
        int changed = 0;
        for (std::size_t c = 0; c < before.size(); ++c) {
            changed += before[c] != chain[n][c] ? 1 : 0;
        }
        CHECK(CubeRedistribution(s.partition(), Partition(grid, chain[n], ranks, comm.rank()), comm)
                  .movedCubes() == changed);
        const int moved = s.repartition(Partition(grid, chain[n], ranks, comm.rank()), comm);
        CHECK(moved == changed);
        CHECK(s.partition().owners() == chain[n]);
        CHECK(comm.sum(mismatches(s)) == 0);
    }
    CHECK(s.step == 17);
    CHECK(s.time == 0.125);
    CHECK(s.dtPrev == 0.01);
    CHECK(s.hasRhsHistory);
    CHECK(s.particleDtPrev == 0.02);
}

TEST_CASE("CubeRedistribution refuses a field of another layout", "[repartition][mpi]") {
    const Comm comm;
    const CubeGrid grid(2, Int3{4, 2, 1}, 4, Vec3::Zero(), 0.25, {false, false, false});
    const Partition from = Partition::build(grid, comm);
    const Partition to(grid, ownersBy(grid, comm.size(), 0), comm.size(), comm.rank());
    const CubeRedistribution plan(from, to, comm);
    const Field source("a", CubeLayout{2, 4, 2}, from.numMyCubes(), 2);
    Field target("a", CubeLayout{2, 4, 2}, to.numMyCubes(), 1);
    CHECK_THROWS(plan.move(source, target)); // local check, before any message
}

TEST_CASE("matchLabels renumbers parts to keep cubes where they are", "[repartition]") {
    const std::vector<int> current = {0, 0, 1, 1, 2, 2, 3, 3};
    // The same parts under other labels come back as `current`.
    CHECK(Partition::matchLabels({2, 2, 3, 3, 0, 0, 1, 1}, current, 4) == current);
    // A changed partition keeps the larger share of each part in place.
    CHECK(Partition::matchLabels({3, 3, 3, 1, 1, 0, 0, 2}, current, 4) ==
          std::vector<int>{0, 0, 0, 1, 1, 2, 2, 3});
    // A part without any overlap takes a free label.
    CHECK(Partition::matchLabels({1, 1, 1, 1, 1, 1, 1, 0}, {0, 0, 0, 0, 0, 0, 0, 0}, 2) ==
          std::vector<int>{0, 0, 0, 0, 0, 0, 0, 1});
}
