// Seeding on any rank count: each shape's global particle count, id sum and
// id hash equal a serial brute-force enumeration of the sub-lattice done here
// in the test (so the id set is the same for every partition); a disc's count
// is within the boundary-layer bound of area / (h^2/4); a slab's count is
// exact; the volume sum is count x particle volume; every particle has X = x,
// vPrev = the body velocity, z = 0 in 2D, and sits in its own cube; seeding on
// two different partitions gives bitwise the same particles.
#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"
#include "cube/Partition.hpp"
#include "particles/Seeding.hpp"
#include "tests/support/ParticleTestUtil.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>

using namespace cubefsi;

namespace {

struct IdSummary {
    long long count = 0;
    long long idSum = 0;      // exact: ids stay far below 2^63 / count
    std::uint64_t idHash = 0; // order-independent: sum of mixed ids (wraps)
    bool operator==(const IdSummary&) const = default;
};

// What seedBody must produce, enumerated serially over the whole sub-lattice.
IdSummary bruteForce(const CubeGrid& grid, const Shape& shape, int body,
                     const std::array<int, 3>& ppc) {
    const int dim = grid.dimension();
    const Int3 cells = grid.globalCells();
    const long long gx = static_cast<long long>(cells[0]) * ppc[0];
    const long long gy = static_cast<long long>(cells[1]) * ppc[1];
    const long long gz = dim == 3 ? static_cast<long long>(cells[2]) * ppc[2] : 1;
    IdSummary s;
    for (long long k = 0; k < gz; ++k) {
        for (long long j = 0; j < gy; ++j) {
            for (long long i = 0; i < gx; ++i) {
                // The documented point formula, lo + (m + 0.5) (h / ppc).
                const Vec3 x(grid.lo()[0] + (i + 0.5) * (grid.dx() / ppc[0]),
                             grid.lo()[1] + (j + 0.5) * (grid.dx() / ppc[1]),
                             dim == 3 ? grid.lo()[2] + (k + 0.5) * (grid.dx() / ppc[2]) : 0.0);
                if (shape.contains(x)) {
                    const GlobalId id = seedingId(body, i + gx * (j + gy * k));
                    ++s.count;
                    s.idSum += id;
                    s.idHash += test::mix(static_cast<std::uint64_t>(id));
                }
            }
        }
    }
    return s;
}

IdSummary seededSummary(const ParticleContainer& particles, int body, const Comm& comm) {
    IdSummary local;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            if (s.bodies()[p] == body) {
                ++local.count;
                local.idSum += s.ids()[p];
                local.idHash += test::mix(static_cast<std::uint64_t>(s.ids()[p]));
            }
        }
    }
    IdSummary global;
    global.count = comm.sum(local.count);
    global.idSum = comm.sum(local.idSum);
    unsigned long long h = 0;
    unsigned long long mine = local.idHash;
    MPI_Allreduce(&mine, &h, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm.raw());
    global.idHash = h;
    return global;
}

// Local count of particles of `body` breaking a seeding invariant.
long long seedingViolations(const ParticleContainer& particles, const Shape& shape, int body,
                            Real volume, const Vec3& velocity) {
    long long bad = 0;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            if (s.bodies()[p] != body) {
                continue;
            }
            const Particle q = s.particle(p);
            if (q.X != q.x || q.vPrev != velocity || std::abs(q.volume - volume) > 1e-14 * volume ||
                !shape.contains(q.x) || bodyOfSeedingId(q.id) != body) {
                ++bad;
            }
        }
    }
    return bad;
}

Real sumVolume(const ParticleContainer& particles, const Comm& comm) {
    Real v = 0.0;
    for (int l = 0; l < particles.numSets(); ++l) {
        for (Real w : particles.set(l).volume()) {
            v += w;
        }
    }
    return comm.sum(v);
}

// The unit square in 4x4 cubes of 8 cells: h = 1/32, sub-lattice points dyadic.
CubeGrid unitSquare() {
    return CubeGrid(2, Int3{4, 4, 1}, 8, Vec3::Zero(), 1.0 / 32.0, {false, false, false});
}

} // namespace

TEST_CASE("Seeding a disc at ppc 2") {
    const Comm comm;
    const CubeGrid grid = unitSquare();
    const Partition part = Partition::build(grid, comm);
    ParticleContainer particles(part);
    const Real radius = 0.3;
    const Shape disc = Shape::circle(0.5, 0.5, radius);
    const Vec3 velocity(1.0, -2.0, 0.0);
    const std::array<int, 3> ppc{2, 2, 1};
    const long long local = seedBody(particles, grid, part, disc, 0, ppc, velocity);
    CHECK(static_cast<long long>(particles.localCount()) == local);

    const IdSummary seeded = seededSummary(particles, 0, comm);
    REQUIRE(seeded == bruteForce(grid, disc, 0, ppc));

    // Points per unit area 1/s^2 with s = h/2; only points within s/sqrt(2) of
    // the circle can be miscounted, so |N - A/s^2| <= 2 pi r sqrt(2), r = R/s.
    const Real s = grid.dx() / 2.0;
    const Real expected = std::numbers::pi * radius * radius / (s * s);
    const Real bound = 2.0 * std::numbers::pi * (radius / s) * std::sqrt(2.0);
    CHECK(std::abs(static_cast<Real>(seeded.count) - expected) <= bound);

    const Real volume = grid.dx() * grid.dx() / 4.0;
    CHECK(comm.sum(seedingViolations(particles, disc, 0, volume, velocity)) == 0);
    CHECK(comm.sum(test::countViolations(particles, grid, false)) == 0);
    CHECK(sumVolume(particles, comm) ==
          Approx(static_cast<Real>(seeded.count) * volume).epsilon(1e-12));
}

TEST_CASE("Seeding a union minus a hole, a second body with ppc 3x2") {
    const Comm comm;
    const CubeGrid grid = unitSquare();
    const Partition part = Partition::build(grid, comm);
    ParticleContainer particles(part);
    const Shape disc = Shape::circle(0.5, 0.5, 0.2);
    const Shape body1 = Shape::difference(
        {Shape::unite({Shape::rectangle(0.1, 0.1, 0.45, 0.6), Shape::circle(0.6, 0.6, 0.2)}),
         Shape::circle(0.3, 0.3, 0.08)});
    const Vec3 v1(0.0, 0.5, 0.0);
    seedBody(particles, grid, part, disc, 0, {2, 2, 1}, Vec3::Zero());
    seedBody(particles, grid, part, body1, 1, {3, 2, 1}, v1);

    REQUIRE(seededSummary(particles, 0, comm) == bruteForce(grid, disc, 0, {2, 2, 1}));
    const IdSummary seeded1 = seededSummary(particles, 1, comm);
    REQUIRE(seeded1 == bruteForce(grid, body1, 1, {3, 2, 1}));
    CHECK(seeded1.count > 0);

    const Real volume1 = grid.dx() * grid.dx() / 6.0;
    CHECK(comm.sum(seedingViolations(particles, body1, 1, volume1, v1)) == 0);
    // Nothing in the hole; the bodies overlap in space but not in ids.
    long long inHole = 0;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            if (s.bodies()[p] == 1 && (s.position(p) - Vec3(0.3, 0.3, 0.0)).norm() < 0.08) {
                ++inHole;
            }
        }
    }
    CHECK(comm.sum(inHole) == 0);
    // Sorted sets with strictly increasing ids across both bodies.
    CHECK(comm.sum(test::countViolations(particles, grid, false)) == 0);
}

TEST_CASE("Seeding a slab") {
    const Comm comm;
    const CubeGrid grid = unitSquare();
    const Partition part = Partition::build(grid, comm);
    ParticleContainer particles(part);
    const Shape slab = Shape::slab(1, 0.25, 0.5);
    seedBody(particles, grid, part, slab, 2, {2, 2, 1}, Vec3::Zero());
    // Rows (j + 0.5)/64 in [0.25, 0.5]: j = 16..31, 64 points each.
    const IdSummary seeded = seededSummary(particles, 2, comm);
    CHECK(seeded.count == 16 * 64);
    CHECK(seeded == bruteForce(grid, slab, 2, {2, 2, 1}));
    CHECK(sumVolume(particles, comm) == Approx(1024.0 / (64.0 * 64.0)).epsilon(1e-12));
}

TEST_CASE("Seeding a sphere in 3D, periodic and offset lattice") {
    const Comm comm;
    const CubeGrid grid(3, Int3{2, 2, 3}, 4, Vec3(-0.5, 0.25, 1.0), 1.0 / 8.0, {true, false, true});
    const Partition part = Partition::build(grid, comm);
    ParticleContainer particles(part);
    const Vec3 center(0.0, 0.75, 1.6);
    const Real radius = 0.35;
    const Shape ball = Shape::sphere(center, radius);
    const std::array<int, 3> ppc{2, 3, 2};
    const Vec3 velocity(0.1, 0.2, 0.3);
    seedBody(particles, grid, part, ball, 4, ppc, velocity);
    const IdSummary seeded = seededSummary(particles, 4, comm);
    REQUIRE(seeded == bruteForce(grid, ball, 4, ppc));
    // Boundary layer: points within half a sub-lattice diagonal of the sphere.
    const Real h = grid.dx();
    const Real cellVolume = h * h * h / 12.0;
    const Real diag = 0.5 * std::sqrt(h * h / 4.0 + h * h / 9.0 + h * h / 4.0);
    const Real shell = 4.0 * std::numbers::pi * radius * radius * 2.0 * diag;
    const Real expected = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius / cellVolume;
    CHECK(std::abs(static_cast<Real>(seeded.count) - expected) <= shell / cellVolume);
    CHECK(comm.sum(seedingViolations(particles, ball, 4, cellVolume, velocity)) == 0);
    CHECK(comm.sum(test::countViolations(particles, grid, false)) == 0);
    CHECK(sumVolume(particles, comm) == Approx(seeded.count * cellVolume).epsilon(1e-12));
}

TEST_CASE("Seeding does not depend on the partition") {
    const Comm comm;
    const CubeGrid grid(3, Int3{3, 2, 2}, 4, Vec3::Zero(), 0.1, {false, false, false});
    const Shape shape = Shape::difference({Shape::box(Vec3(0.1, 0.1, 0.1), Vec3(1.0, 0.7, 0.5)),
                                           Shape::sphere(Vec3(0.6, 0.4, 0.3), 0.2)});
    const Partition metis = Partition::build(grid, comm);
    const Partition robin = test::roundRobin(grid, comm);
    ParticleContainer a(metis);
    ParticleContainer b(robin);
    seedBody(a, grid, metis, shape, 0, {2, 2, 2}, Vec3::Zero());
    seedBody(b, grid, robin, shape, 0, {2, 2, 2}, Vec3::Zero());
    const test::GlobalState sa = test::gatherState(a, comm);
    const test::GlobalState sb = test::gatherState(b, comm);
    CHECK(sa.ids.size() > 100);
    CHECK(sa.ids == sb.ids);
    CHECK(sa.x == sb.x);
    CHECK(std::adjacent_find(sa.ids.begin(), sa.ids.end()) == sa.ids.end());
}

TEST_CASE("Seeding argument checks") {
    const Comm comm;
    const CubeGrid grid = unitSquare();
    const Partition part = Partition::build(grid, comm);
    ParticleContainer particles(part);
    const Shape disc = Shape::circle(0.5, 0.5, 0.2);
    CHECK_THROWS_AS(seedBody(particles, grid, part, disc, 0, {0, 2, 1}, Vec3::Zero()), InputError);
    CHECK_THROWS_AS(seedBody(particles, grid, part, disc, -1, {2, 2, 1}, Vec3::Zero()), InputError);
    const Partition other = test::allOnRoot(grid, comm);
    if (comm.size() > 1) {
        CHECK_THROWS_AS(seedBody(particles, grid, other, disc, 0, {2, 2, 1}, Vec3::Zero()),
                        InternalError);
    }
    // z is ignored in 2D: one point per column.
    seedBody(particles, grid, part, disc, 0, {2, 2, 7}, Vec3::Zero());
    CHECK(seededSummary(particles, 0, comm) == bruteForce(grid, disc, 0, {2, 2, 1}));
}
