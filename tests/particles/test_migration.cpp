// Migration on any rank count. Random walks: particles seeded in 2D and 3D
// lattices with periodic and wall directions (a periodic direction one cube
// wide included) each take 100 random steps of up to 0.45 cube widths per
// direction (a hash of id and step, reflected at walls), migrating after each
// step; the global count, the id set, the payload (X, body, volume, vPrev, B and its rate as
// functions of the id), the cube of every particle and the id order of every
// set must hold throughout, also after migrateGlobal() to a round-robin
// partition and to "everything on rank 0" and while walking there. The same
// walk on three partitions ends in bitwise the same positions. Jumps over a
// cube, leaving through a wall and NaN positions throw NumericalError on every
// rank; insertGlobal() places loose particles from any rank.
#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"
#include "cube/Partition.hpp"
#include "particles/Migration.hpp"
#include "particles/Seeding.hpp"
#include "tests/support/ParticleTestUtil.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace cubefsi;
using Catch::Matchers::Contains;

namespace {

struct WalkCase {
    std::string name;
    CubeGrid grid;
};

std::vector<WalkCase> walkCases() {
    return {
        {"2D 4x3 periodic x",
         CubeGrid(2, Int3{4, 3, 1}, 4, Vec3(-1.5, 2.0, 0.0), 0.25, {true, false, false})},
        {"3D 3x2x2 periodic xyz",
         CubeGrid(3, Int3{3, 2, 2}, 4, Vec3::Zero(), 1.0, {true, true, true})},
        {"2D 5x1 periodic xy",
         CubeGrid(2, Int3{5, 1, 1}, 8, Vec3(0.0, -1.0, 0.0), 0.25, {true, true, false})},
        {"3D 2x2x3 periodic y",
         CubeGrid(3, Int3{2, 2, 3}, 2, Vec3(1.0, 0.0, -2.0), 0.5, {false, true, false})},
    };
}

// Two bodies: a ball around 40 % of the box and a slab along the low x side,
// so some cubes start full, some empty; then the test payload.
void seedForWalk(ParticleContainer& particles, const CubeGrid& grid, const Partition& part) {
    test::seedBallAndSlab(particles, grid, part, 0.4);
    test::writePayload(particles);
}

// One random step per particle, a function of (id, step) only; walls reflect.
void randomStep(ParticleContainer& particles, const CubeGrid& grid, int step) {
    const Real amplitude = 0.45 * grid.dx() * grid.cellsPerCube();
    const Vec3 lo = grid.lo();
    const Vec3 hi = grid.hi();
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            const GlobalId id = s.ids()[p];
            for (int a = 0; a < grid.dimension(); ++a) {
                Real x = s.x(a)[p] + amplitude * test::symmetricRandom(id, step, a);
                if (!grid.periodic(a)) {
                    if (x < lo[a]) {
                        x = lo[a] + (lo[a] - x);
                    } else if (x > hi[a]) {
                        x = hi[a] - (x - hi[a]);
                    }
                }
                s.x(a)[p] = x;
            }
        }
    }
}

struct Reference {
    long long count = 0;
    std::vector<GlobalId> ids;
};

// The container invariants, globally: count, id set, cubes, order, payload.
void requireIntact(const ParticleContainer& particles, const CubeGrid& grid, const Comm& comm,
                   const Reference& ref, bool checkIds) {
    long long local[2] = {static_cast<long long>(particles.localCount()),
                          test::countViolations(particles, grid, true)};
    long long global[2] = {0, 0};
    MPI_Allreduce(local, global, 2, MPI_LONG_LONG, MPI_SUM, comm.raw());
    REQUIRE(global[0] == ref.count);
    REQUIRE(global[1] == 0);
    if (checkIds) {
        REQUIRE(test::gatherState(particles, comm).ids == ref.ids);
    }
}

struct WalkTotals {
    long long moved = 0; // particles that changed cube
    long long sent = 0;  // of which went to another rank
};

// Walks `steps` steps on `part`, checking the invariants after every step.
WalkTotals walk(ParticleContainer& particles, const CubeGrid& grid, const Partition& part,
                const Comm& comm, int firstStep, int steps, const Reference& ref) {
    MigrationPlan plan(grid, part, comm);
    WalkTotals totals;
    for (int s = 0; s < steps; ++s) {
        randomStep(particles, grid, firstStep + s);
        const MigrationStats stats = migrate(particles, plan);
        totals.moved += stats.leftGlobal;
        totals.sent += comm.sum(stats.sent);
        REQUIRE(comm.sum(stats.sent - stats.received) == 0);
        REQUIRE(comm.sum(stats.sent + stats.movedLocally) == stats.leftGlobal);
        requireIntact(particles, grid, comm, ref, s % 10 == 9 || s == steps - 1);
    }
    return totals;
}

Reference reference(const ParticleContainer& particles, const Comm& comm) {
    Reference ref;
    ref.count = particles.globalCount(comm);
    ref.ids = test::gatherState(particles, comm).ids;
    return ref;
}

// The id of particle 0 of `cube` (it must hold one), known on every rank.
GlobalId firstIdIn(const ParticleContainer& particles, const Partition& part, int cube,
                   const Comm& comm) {
    long long id = -1;
    if (part.isMine(cube)) {
        REQUIRE(particles.set(part.localIndex(cube)).size() > 0);
        id = particles.set(part.localIndex(cube)).ids()[0];
    }
    return comm.max(id);
}

void moveParticle(ParticleContainer& particles, const Partition& part, int cube, int axis,
                  Real to) {
    if (part.isMine(cube)) {
        particles.set(part.localIndex(cube)).x(axis)[0] = to;
    }
}

} // namespace

TEST_CASE("Random walks keep every particle, payload and invariant") {
    const Comm comm;
    for (const WalkCase& c : walkCases()) {
        INFO(c.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = c.grid;
        const Partition metis = Partition::build(grid, comm);
        ParticleContainer particles(metis);
        seedForWalk(particles, grid, metis);
        const Reference ref = reference(particles, comm);
        REQUIRE(ref.count > 100);
        requireIntact(particles, grid, comm, ref, true);

        const WalkTotals totals = walk(particles, grid, metis, comm, 0, 100, ref);
        // The walk really crossed cubes, many times, and ranks.
        CHECK(totals.moved > ref.count);
        CHECK((comm.size() == 1 || totals.sent > 0));

        const Partition robin = test::roundRobin(grid, comm);
        const MigrationStats toRobin = migrateGlobal(particles, grid, metis, robin, comm);
        REQUIRE(particles.matches(robin));
        CHECK(comm.sum(toRobin.sent) == comm.sum(toRobin.received));
        CHECK(comm.sum(toRobin.sent + toRobin.movedLocally) == ref.count);
        requireIntact(particles, grid, comm, ref, true);
        walk(particles, grid, robin, comm, 100, 20, ref);

        // Ranks without any cube take part in every collective and hold nothing.
        const Partition root = test::allOnRoot(grid, comm);
        migrateGlobal(particles, grid, robin, root, comm);
        requireIntact(particles, grid, comm, ref, true);
        if (comm.rank() != 0) {
            CHECK(particles.numSets() == 0);
        }
        walk(particles, grid, root, comm, 120, 10, ref);
        migrateGlobal(particles, grid, root, metis, comm);
        requireIntact(particles, grid, comm, ref, true);
    }
}

TEST_CASE("The same walk on any partition gives bitwise the same positions") {
    const Comm comm;
    for (const WalkCase& c : walkCases()) {
        INFO(c.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = c.grid;
        const std::vector<Partition> partitions = {Partition::build(grid, comm),
                                                   test::roundRobin(grid, comm),
                                                   test::allOnRoot(grid, comm)};
        std::vector<test::GlobalState> finals;
        for (const Partition& part : partitions) {
            ParticleContainer particles(part);
            seedForWalk(particles, grid, part);
            const Reference ref = reference(particles, comm);
            walk(particles, grid, part, comm, 0, 50, ref);
            finals.push_back(test::gatherState(particles, comm));
        }
        REQUIRE(finals[0].ids.size() > 100);
        for (std::size_t n = 1; n < finals.size(); ++n) {
            CHECK(finals[n].ids == finals[0].ids);
            CHECK(finals[n].x == finals[0].x);
        }
    }
}

TEST_CASE("A particle jumping two cubes is a NumericalError on every rank") {
    const Comm comm;
    const CubeGrid grid = walkCases()[0].grid; // 4x3, periodic in x
    const Partition part = Partition::build(grid, comm);
    ParticleContainer particles(part);
    seedBody(particles, grid, part, Shape::slab(0, -10.0, 10.0), 0, {1, 1, 1}, Vec3::Zero());
    MigrationPlan plan(grid, part, comm);

    // Nobody moved: migrate returns after its one reduction.
    const MigrationStats idle = migrate(particles, plan);
    CHECK(idle.leftGlobal == 0);
    CHECK(idle.sent == 0);

    const int cube = grid.id(Int3{1, 1, 0});
    const GlobalId id = firstIdIn(particles, part, cube, comm);
    const Real width = grid.dx() * grid.cellsPerCube();
    const Real x0 = grid.cubeLo(cube)[0] + 0.1 * width;
    moveParticle(particles, part, cube, 0, x0 + 2.0 * width);
    REQUIRE_THROWS_AS(migrate(particles, plan), NumericalError);
    CHECK_THROWS_WITH(migrate(particles, plan), Contains("CFL violation") &&
                                                    Contains("particle " + std::to_string(id)) &&
                                                    Contains("cube " + std::to_string(cube)));
    moveParticle(particles, part, cube, 0, x0);
    CHECK_NOTHROW(migrate(particles, plan));

    // One cube back through the periodic face is a neighbour move: the
    // position wraps, the reference map does not.
    const int first = grid.id(Int3{0, 1, 0});
    const int last = grid.id(Int3{3, 1, 0});
    const GlobalId edgeId = firstIdIn(particles, part, first, comm);
    moveParticle(particles, part, first, 0, grid.lo()[0] - 0.2 * width);
    const MigrationStats wrapped = migrate(particles, plan);
    CHECK(wrapped.leftGlobal == 1);
    long long found = 0;
    if (part.isMine(last)) {
        const ParticleSet& s = particles.set(part.localIndex(last));
        for (std::size_t p = 0; p < s.size(); ++p) {
            if (s.ids()[p] == edgeId) {
                ++found;
                CHECK(s.x(0)[p] == Approx(grid.hi()[0] - 0.2 * width));
                CHECK(s.refMap(0)[p] < grid.lo()[0] + width);
                // The translation is recorded: x - wrapShift is the unwrapped
                // position, and X + wrapShift is continuous with the wrapped x.
                const Real length = grid.hi()[0] - grid.lo()[0];
                CHECK(s.wrapShift(0)[p] == Approx(length));
                CHECK(s.x(0)[p] - s.wrapShift(0)[p] == Approx(grid.lo()[0] - 0.2 * width));
                CHECK(s.wrapShift(1)[p] == 0.0);
            }
        }
    }
    CHECK(comm.sum(found) == 1);
}

TEST_CASE("Leaving through a wall or a NaN position is a NumericalError on every rank") {
    const Comm comm;
    const CubeGrid grid = walkCases()[0].grid; // walls in y
    const Partition part = Partition::build(grid, comm);
    ParticleContainer particles(part);
    seedBody(particles, grid, part, Shape::slab(0, -10.0, 10.0), 0, {1, 1, 1}, Vec3::Zero());
    MigrationPlan plan(grid, part, comm);
    const int top = grid.id(Int3{2, 2, 0});
    const GlobalId id = firstIdIn(particles, part, top, comm);
    const Real y0 = part.isMine(top) ? particles.set(part.localIndex(top)).x(1)[0] : 0.0;

    // Exactly on the high wall is inside (the last cube).
    moveParticle(particles, part, top, 1, grid.hi()[1]);
    CHECK_NOTHROW(migrate(particles, plan));
    if (part.isMine(top)) {
        CHECK(particles.set(part.localIndex(top)).ids()[0] == id);
    }

    moveParticle(particles, part, top, 1, grid.hi()[1] + 1e-3);
    CHECK_THROWS_WITH(migrate(particles, plan),
                      Contains("outside the domain") && Contains("particle " + std::to_string(id)));
    // migrateGlobal has no one-cube limit but the same domain check.
    CHECK_THROWS_AS(migrateGlobal(particles, grid, part, test::roundRobin(grid, comm), comm),
                    NumericalError);

    moveParticle(particles, part, top, 1, std::numeric_limits<Real>::quiet_NaN());
    CHECK_THROWS_WITH(migrate(particles, plan), Contains("non-finite"));
    moveParticle(particles, part, top, 1, y0);
    CHECK_NOTHROW(migrate(particles, plan));
}

TEST_CASE("insertGlobal places particles held on any rank") {
    const Comm comm;
    const CubeGrid grid = walkCases()[1].grid; // 3D, periodic everywhere
    const Partition part = Partition::build(grid, comm);
    ParticleContainer particles(part);
    ParticleSet loose;
    const int perRank = 200;
    const Vec3 extent = grid.hi() - grid.lo();
    for (int k = 0; k < perRank; ++k) {
        Particle p;
        p.id = static_cast<GlobalId>(comm.rank()) * perRank + k;
        for (int a = 0; a < 3; ++a) {
            // Up to one domain length outside: the periodic wrap brings it in.
            p.x[a] = grid.lo()[a] + extent[a] * 1.5 * test::symmetricRandom(p.id, 7, a);
        }
        loose.push(p);
    }
    test::writePayloadTo(loose);
    const MigrationStats stats = insertGlobal(particles, loose, grid, part, comm);
    CHECK(loose.empty());
    CHECK(comm.sum(stats.sent) == comm.sum(stats.received));
    Reference ref;
    ref.count = static_cast<long long>(perRank) * comm.size();
    for (GlobalId id = 0; id < ref.count; ++id) {
        ref.ids.push_back(id);
    }
    requireIntact(particles, grid, comm, ref, true);
}
