// ParticleSet and ParticleContainer, serially: push/particle round trip, work
// array defaults, compact and sortById move every array together (work arrays
// and B included), pack/unpack is bit-exact (also for -0.0, NaN payloads and
// subnormals), and the container mirrors the partition's cube order.
#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"
#include "cube/Partition.hpp"
#include "particles/ParticleContainer.hpp"
#include "particles/ParticleSet.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

using namespace cubefsi;

namespace {

Particle makeParticle(GlobalId id) {
    Particle p;
    p.id = id;
    p.body = static_cast<int>(id % 3);
    const Real v = static_cast<Real>(id);
    p.x = Vec3(v, v + 0.25, v + 0.5);
    p.X = Vec3(-v, -v - 0.25, -v - 0.5);
    p.volume = 0.125 * v;
    p.vPrev = Vec3(2.0 * v, 3.0 * v, 4.0 * v);
    p.wrapShift = Vec3(-v, 0.0, 5.0 * v);
    for (std::size_t c = 0; c < 6; ++c) {
        p.leftCauchyGreen[c] = 1.0 + 0.01 * v + static_cast<Real>(c);
        p.cauchyGreenRatePrev[c] = -0.5 * v - static_cast<Real>(c);
    }
    return p;
}

// Work arrays tagged with the id, to follow them through permutations.
void tagWork(ParticleSet& s) {
    for (std::size_t p = 0; p < s.size(); ++p) {
        const Real v = static_cast<Real>(s.ids()[p]);
        for (int c = 0; c < ParticleSet::kDefGradComponents; ++c) {
            s.defGrad(c)[p] = 100.0 * v + c;
        }
        for (int c = 0; c < ParticleSet::kStressComponents; ++c) {
            s.sigma(c)[p] = -100.0 * v - c;
        }
    }
}

bool consistent(const ParticleSet& s) {
    for (std::size_t p = 0; p < s.size(); ++p) {
        const GlobalId id = s.ids()[p];
        const Particle q = s.particle(p);
        const Particle e = makeParticle(id);
        if (q.body != e.body || q.x != e.x || q.X != e.X || q.volume != e.volume ||
            q.vPrev != e.vPrev || q.wrapShift != e.wrapShift ||
            q.leftCauchyGreen != e.leftCauchyGreen ||
            q.cauchyGreenRatePrev != e.cauchyGreenRatePrev) {
            return false;
        }
        const Real v = static_cast<Real>(id);
        for (int c = 0; c < ParticleSet::kDefGradComponents; ++c) {
            if (s.defGrad(c)[p] != 100.0 * v + c) {
                return false;
            }
        }
        for (int c = 0; c < ParticleSet::kStressComponents; ++c) {
            if (s.sigma(c)[p] != -100.0 * v - c) {
                return false;
            }
        }
    }
    return true;
}

std::uint64_t bits(Real v) {
    return std::bit_cast<std::uint64_t>(v);
}

} // namespace

TEST_CASE("ParticleSet push, particle() and work-array defaults") {
    ParticleSet s;
    REQUIRE(s.empty());
    s.push(makeParticle(7));
    s.push(makeParticle(3));
    REQUIRE(s.size() == 2);
    const Particle q = s.particle(1);
    CHECK(q.id == 3);
    CHECK(q.x == makeParticle(3).x);
    CHECK(s.position(0) == makeParticle(7).x);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            CHECK(s.defGrad(ParticleSet::defGradIndex(i, j))[1] == (i == j ? 1.0 : 0.0));
        }
    }
    for (int c = 0; c < ParticleSet::kStressComponents; ++c) {
        CHECK(s.sigma(c)[0] == 0.0);
    }
    s.setPosition(0, Vec3(1.0, 2.0, 3.0));
    CHECK(s.x(1)[0] == 2.0);
    ParticleSet t;
    t.append(s, 1);
    CHECK(t.size() == 1);
    CHECK(t.particle(0).X == makeParticle(3).X);
    CHECK(t.particle(0).leftCauchyGreen == makeParticle(3).leftCauchyGreen);
    CHECK(t.particle(0).cauchyGreenRatePrev == makeParticle(3).cauchyGreenRatePrev);
    CHECK(Particle{}.leftCauchyGreen == std::array<Real, 6>{1.0, 1.0, 1.0, 0.0, 0.0, 0.0}); // B = I
    s.clear();
    CHECK(s.empty());
    CHECK(s.defGrad(0).empty());
}

TEST_CASE("ParticleSet sortById and compact move every array together") {
    ParticleSet s;
    const std::vector<GlobalId> ids = {42, 5, 17, 99, 1, 63, 8, 30};
    for (GlobalId id : ids) {
        s.push(makeParticle(id));
    }
    tagWork(s);
    REQUIRE_FALSE(s.isSortedById());
    s.sortById();
    REQUIRE(s.isSortedById());
    REQUIRE(consistent(s));
    CHECK(s.ids()[0] == 1);
    CHECK(s.ids()[7] == 99);

    std::vector<std::uint8_t> keep(s.size(), 1);
    keep[0] = 0; // id 1
    keep[3] = 0; // id 17
    keep[7] = 0; // id 99
    s.compact(keep);
    REQUIRE(s.size() == 5);
    REQUIRE(consistent(s));
    CHECK(std::vector<GlobalId>(s.ids().begin(), s.ids().end()) ==
          std::vector<GlobalId>{5, 8, 30, 42, 63});
    CHECK_THROWS_AS(s.compact(std::vector<std::uint8_t>(2, 1)), InternalError);

    s.push(makeParticle(8));
    CHECK_FALSE(s.isSortedById()); // duplicate id
}

TEST_CASE("ParticleSet pack/unpack is bit-exact") {
    ParticleSet s;
    for (GlobalId id : {GlobalId{3}, GlobalId{1} << 40, std::numeric_limits<GlobalId>::max()}) {
        s.push(makeParticle(id));
    }
    s.vPrev(0)[0] = -0.0;
    s.vPrev(1)[0] = std::bit_cast<Real>(std::uint64_t{0x7FF4000000000123ull}); // signalling NaN
    s.x(2)[1] = std::numeric_limits<Real>::denorm_min();
    s.bodies()[2] = -5;

    std::vector<std::int64_t> buffer(3 * ParticleSet::kPackedWords);
    s.pack(0, 3, buffer.data());
    ParticleSet t;
    t.push(makeParticle(0));
    t.unpack(buffer.data(), 3);
    REQUIRE(t.size() == 4);
    for (std::size_t p = 0; p < 3; ++p) {
        CHECK(t.ids()[p + 1] == s.ids()[p]);
        CHECK(t.bodies()[p + 1] == s.bodies()[p]);
        CHECK(bits(t.volume()[p + 1]) == bits(s.volume()[p]));
        for (int a = 0; a < 3; ++a) {
            CHECK(bits(t.x(a)[p + 1]) == bits(s.x(a)[p]));
            CHECK(bits(t.refMap(a)[p + 1]) == bits(s.refMap(a)[p]));
            CHECK(bits(t.vPrev(a)[p + 1]) == bits(s.vPrev(a)[p]));
        }
        for (int c = 0; c < ParticleSet::kCauchyGreenComponents; ++c) {
            CHECK(bits(t.leftCauchyGreen(c)[p + 1]) == bits(s.leftCauchyGreen(c)[p]));
            CHECK(bits(t.cauchyGreenRatePrev(c)[p + 1]) == bits(s.cauchyGreenRatePrev(c)[p]));
        }
        CHECK(t.defGrad(0)[p + 1] == 1.0);
    }
    // Single-particle form, same layout.
    std::vector<std::int64_t> one(ParticleSet::kPackedWords);
    s.pack(1, one.data());
    CHECK(std::equal(one.begin(), one.end(), buffer.begin() + ParticleSet::kPackedWords));
}

TEST_CASE("ParticleContainer follows the partition's cube order") {
    const Comm comm;
    const CubeGrid grid(2, Int3{3, 2, 1}, 4, Vec3::Zero(), 1.0, {false, false, false});
    const Partition part(grid, {1, 0, 0, 1, 0, 1}, 2, 1);
    ParticleContainer c(part);
    REQUIRE(c.numSets() == 3);
    CHECK(c.cubes() == std::vector<int>{0, 3, 5});
    CHECK(c.matches(part));
    c.set(part.localIndex(3)).push(makeParticle(2));
    c.set(part.localIndex(5)).push(makeParticle(1));
    c.set(part.localIndex(5)).push(makeParticle(0));
    CHECK(c.localCount() == 3);
    c.sortById();
    CHECK(c.set(2).ids()[0] == 0);
    const Partition other(grid, {0, 0, 0, 1, 1, 1}, 2, 1);
    CHECK_FALSE(c.matches(other));
    c.reset(other);
    CHECK(c.localCount() == 0);
    CHECK(c.cubes() == std::vector<int>{3, 4, 5});
}
