// solids[].pack: a body repeated as N equal discs or spheres on a lattice or
// a random packing in a region. The bodies are named <name>0.., fit the
// region, keep the requested gap, the count follows volume_fraction, the
// random packing is reproducible from its seed (and another seed gives
// another one), and what cannot be met is an input error naming the key.
#include "core/base/Error.hpp"
#include "core/state/BodyPacking.hpp"
#include "io/CaseConfig.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace cubefsi;

namespace {

// A 2D unit box of 64^2 cells (h = 1/64) with one packed disc entry.
std::string caseText(const std::string& pack,
                     const std::string& shape = "{type: circle, center: [0, 0], radius: 0.05}") {
    return "name: packing\n"
           "domain: {dimension: 2, lo: [0, 0], hi: [1, 1]}\n"
           "mesh: {cubes: [4, 4], cells_per_cube: 16}\n"
           "fluid: {density: 1, viscosity: 0.01}\n"
           "solids:\n"
           "  - name: cell\n"
           "    shape: " +
           shape +
           "\n"
           "    material: {shear_modulus: 1}\n"
           "    pack: " +
           pack +
           "\n"
           "time: {end: 1, cfl: 0.5}\n";
}

// Smallest centre distance between two bodies and to the region's faces.
std::pair<double, double> closest(const CaseConfig& c, double lo, double hi) {
    double pair = 1e9, face = 1e9;
    for (std::size_t i = 0; i < c.solids.size(); ++i) {
        const auto& x = c.solids[i].shape.center;
        for (int a = 0; a < 2; ++a) {
            face = std::min(
                {face, x[static_cast<std::size_t>(a)] - lo, hi - x[static_cast<std::size_t>(a)]});
        }
        for (std::size_t j = i + 1; j < c.solids.size(); ++j) {
            const auto& y = c.solids[j].shape.center;
            pair = std::min(pair, std::hypot(x[0] - y[0], x[1] - y[1]));
        }
    }
    return {pair, face};
}

} // namespace

TEST_CASE("A lattice packing places count bodies in the region with the gap") {
    const CaseConfig c = parseCase(
        caseText("{arrangement: lattice, count: 10, region: {lo: [0.1, 0.2], hi: [0.9, 0.8]}}"),
        "test");
    REQUIRE(c.solids.size() == 10);
    CHECK(c.solids[0].name == "cell0");
    CHECK(c.solids[9].name == "cell9");
    const double h = 1.0 / 64.0;
    for (const SolidConfig& s : c.solids) {
        CHECK(s.shape.radius == 0.05);
        CHECK(s.shape.center[0] >= 0.1 + 0.05 + h - 1e-12);
        CHECK(s.shape.center[0] <= 0.9 - 0.05 - h + 1e-12);
        CHECK(s.shape.center[1] >= 0.2 + 0.05 + h - 1e-12);
        CHECK(s.shape.center[1] <= 0.8 - 0.05 - h + 1e-12);
    }
    CHECK(closest(c, 0.0, 1.0).first >= 2 * 0.05 + 2 * h - 1e-12); // default gap: 2 cells
}

TEST_CASE("A random packing is reproducible from its seed and keeps the gap") {
    const std::string pack = "{arrangement: random, volume_fraction: 0.2, min_gap: 1, seed: ";
    const CaseConfig a = parseCase(caseText(pack + "7}"), "test");
    const CaseConfig b = parseCase(caseText(pack + "7}"), "test");
    const CaseConfig other = parseCase(caseText(pack + "8}"), "test");
    // 0.2 of the unit box in discs of radius 0.05: 25 bodies.
    REQUIRE(a.solids.size() == 25);
    REQUIRE(other.solids.size() == 25);
    bool same = true, differs = false;
    for (std::size_t n = 0; n < a.solids.size(); ++n) {
        same = same && a.solids[n].shape.center == b.solids[n].shape.center;
        differs = differs || a.solids[n].shape.center != other.solids[n].shape.center;
    }
    CHECK(same);
    CHECK(differs);
    const auto [pair, face] = closest(a, 0.0, 1.0);
    CHECK(pair >= 0.1 + 1.0 / 64 - 1e-12);
    CHECK(face >= 0.05 + 0.5 / 64 - 1e-12);
}

TEST_CASE("What a packing cannot meet is an input error naming the key") {
    const auto message = [](const std::string& text) {
        try {
            parseCase(text, "test.yaml");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string tooMany = message(caseText("{arrangement: lattice, count: 500}"));
    CHECK_THAT(tooMany, Catch::Contains("solids.0.pack") && Catch::Contains("do not fit"));
    const std::string jammed = message(caseText("{arrangement: random, volume_fraction: 0.7}"));
    CHECK_THAT(jammed, Catch::Contains("solids.0.pack") && Catch::Contains("too high"));
    const std::string both = message(caseText("{count: 3, volume_fraction: 0.1}"));
    CHECK_THAT(both, Catch::Contains("exactly one of count and volume_fraction"));
    const std::string box =
        message(caseText("{count: 3}", "{type: rectangle, lo: [0, 0], hi: [0.1, 0.1]}"));
    CHECK_THAT(box, Catch::Contains("circles (2D) or spheres (3D) only"));
}

TEST_CASE("packCentres fills a 3D box on a lattice") {
    PackRequest q;
    q.dimension = 3;
    q.count = 27;
    q.radius = 0.1;
    q.minGap = 0.05;
    q.hi = Vec3(1, 1, 1);
    const std::vector<Vec3> centres = packCentres(q);
    REQUIRE(centres.size() == 27);
    double closestPair = 1e9;
    for (std::size_t i = 0; i < centres.size(); ++i) {
        for (std::size_t j = i + 1; j < centres.size(); ++j) {
            closestPair = std::min(closestPair, (centres[i] - centres[j]).norm());
        }
    }
    CHECK(closestPair >= 0.25 - 1e-12);
}
