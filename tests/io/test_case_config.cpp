// Case-file parsing: bad inputs give located, specific messages; every valid
// file survives parseCase(toYaml(c)) unchanged; --set overrides apply.
#include "core/base/Error.hpp"
#include "io/CaseConfig.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

// Line numbers in the bad-input table below refer to this text:
//  1 name: t
//  2 domain:
//  3   dimension: 2
//  4   lo: [0, 0]
//  5   hi: [1, 1]
//  6 mesh:
//  7   cubes: [2, 2]
//  8   cells_per_cube: 8
//  9 fluid:
// 10   viscosity: 0.01
// 11 time:
// 12   end: 1
// 13   dt: 0.01
const std::string kBase2d = "name: t\n"
                            "domain:\n"
                            "  dimension: 2\n"
                            "  lo: [0, 0]\n"
                            "  hi: [1, 1]\n"
                            "mesh:\n"
                            "  cubes: [2, 2]\n"
                            "  cells_per_cube: 8\n"
                            "fluid:\n"
                            "  viscosity: 0.01\n"
                            "time:\n"
                            "  end: 1\n"
                            "  dt: 0.01\n";

// A 3D base: unit cube, 2x2x2 cubes of 8^3 cells.
const std::string kBase3d = "name: t3\n"
                            "domain:\n"
                            "  dimension: 3\n"
                            "mesh:\n"
                            "  cubes: [2, 2, 2]\n"
                            "  cells_per_cube: 8\n"
                            "fluid:\n"
                            "  viscosity: 0.01\n"
                            "time:\n"
                            "  end: 1\n"
                            "  dt: 0.01\n";

// Replaces the first occurrence of `from` (which must exist) in `text`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    std::size_t pos = text.find(from);
    REQUIRE(pos != std::string::npos);
    text.replace(pos, from.size(), to);
    return text;
}

struct BadCase {
    const char* label;
    std::string yaml;
    std::vector<std::string> sets;      // passed through parseOverride
    std::vector<std::string> fragments; // all must appear in the message
    int ranks = 0;                      // > 0: parse, then validateForRanks
};

std::vector<BadCase> badCases() {
    const std::string& b = kBase2d;
    const std::string solid2d = b +
                                "solids:\n"                                                    // 14
                                "  - shape: {type: circle, center: [0.5, 0.5], radius: 0.2}\n" // 15
                                "    material: {shear_modulus: 1}\n";                          // 16
    return {
        {"unknown key with suggestion (misspelt required key)",
         replaced(b, "  viscosity: 0.01", "  viscosty: 0.01"),
         {},
         {"t.yaml:10:3: fluid.viscosty: unknown key (did you mean 'viscosity'?)"}},
        {"unknown optional key with suggestion",
         replaced(b, "  viscosity: 0.01", "  viscosity: 0.01\n  densty: 1"),
         {},
         {"t.yaml:11:3: fluid.densty: unknown key (did you mean 'density'?)"}},
        {"unknown key without suggestion lists the allowed keys",
         replaced(b, "  viscosity: 0.01", "  viscosity: 0.01\n  colour: red"),
         {},
         {"t.yaml:11:3: fluid.colour: unknown key; allowed keys: density, viscosity, gravity"}},
        {"unknown top-level section",
         b + "poison:\n  solver: mgcg\n",
         {},
         {"t.yaml:14:1: poison: unknown key (did you mean 'poisson'?)"}},
        {"case-insensitive suggestion",
         replaced(b, "  end: 1", "  END: 1"),
         {},
         {"t.yaml:12:3: time.END: unknown key (did you mean 'end'?)"}},
        {"string where a number is expected",
         replaced(b, "viscosity: 0.01", "viscosity: abc"),
         {},
         {"t.yaml:10:14: fluid.viscosity: got 'abc'; expected a number >= 0"}},
        {"quoted number is a string",
         replaced(b, "viscosity: 0.01", "viscosity: \"0.01\""),
         {},
         {"t.yaml:10:14: fluid.viscosity:", "expected a number"}},
        {"empty value",
         replaced(b, "viscosity: 0.01", "viscosity:"),
         {},
         {"t.yaml:10:3: fluid.viscosity: got nothing; expected a number >= 0"}},
        {"out of range",
         replaced(b, "viscosity: 0.01", "viscosity: -1"),
         {},
         {"t.yaml:10:14: fluid.viscosity: -1 is out of range; must be >= 0"}},
        {"missing required key (at the parent map)",
         replaced(b, "  viscosity: 0.01", "  density: 2"),
         {},
         {"t.yaml:10:3: fluid.viscosity: required key is missing; expected a number >= 0"}},
        {"missing required section",
         b.substr(0, b.find("time:")),
         {},
         {"t.yaml:1:1: time: required key is missing"}},
        {"empty text", "", {}, {"t.yaml:1:1: domain: required key is missing"}},
        {"top level is not a map", "- a\n- b\n", {}, {"t.yaml:1:1:", "expected a map of sections"}},
        {"dt and cfl both",
         replaced(b, "  dt: 0.01", "  dt: 0.01\n  cfl: 0.5"),
         {},
         {"t.yaml:12:3: time: both dt and cfl are given; give exactly one"}},
        {"neither dt nor cfl",
         replaced(b, "  dt: 0.01", "  max_steps: 10"),
         {},
         {"t.yaml:12:3: time: neither dt nor cfl is given; give exactly one"}},
        {"cfl out of range",
         replaced(b, "  dt: 0.01", "  cfl: 1.5"),
         {},
         {"t.yaml:13:8: time.cfl: 1.5 is out of range; must be in (0, 1]"}},
        {"max_dt with a fixed dt",
         replaced(b, "  dt: 0.01", "  dt: 0.01\n  max_dt: 0.1"),
         {},
         {"t.yaml:14:11: time.max_dt: max_dt is only allowed with cfl"}},
        {"periodic on one side",
         b + "boundary:\n  x_lo: {type: periodic}\n",
         {},
         {"t.yaml:15:9: boundary.x_lo: type periodic on x_lo but not on x_hi"}},
        {"velocity on a slip face",
         b + "boundary:\n  x_lo: {type: slip, velocity: [0, 1]}\n",
         {},
         {"t.yaml:15:32: boundary.x_lo.velocity: a velocity is not allowed for type slip"}},
        {"wall velocity through the wall",
         b + "boundary:\n  y_hi: {type: wall, velocity: [1, 1]}\n",
         {},
         {"boundary.y_hi.velocity: the y component of a wall velocity on y_hi must be 0"}},
        {"z face in 2D",
         b + "boundary:\n  z_lo: {type: wall}\n",
         {},
         {"t.yaml:15:9: boundary.z_lo: z faces are not allowed when dimension is 2"}},
        {"bad face type",
         b + "boundary:\n  x_lo: {type: wal}\n",
         {},
         {"t.yaml:15:16: boundary.x_lo.type: unknown value 'wal' (did you mean 'wall'?); allowed: "
          "wall, slip, "
          "periodic, inflow, outflow"}},
        {"unequal dx",
         replaced(b, "hi: [1, 1]", "hi: [2, 1]"),
         {},
         {"t.yaml:7:10: mesh.cubes: cells are not cubic (dx = 0.125, dy = 0.0625)"}},
        {"unequal dx in 3D names three spacings",
         replaced(kBase3d, "cubes: [2, 2, 2]", "cubes: [2, 2, 4]"),
         {},
         {"mesh.cubes: cells are not cubic (dx = 0.0625, dy = 0.0625, dz = 0.03125)"}},
        {"N not a power of two",
         replaced(b, "cells_per_cube: 8", "cells_per_cube: 12"),
         {},
         {"t.yaml:8:19: mesh.cells_per_cube: 12 is not a power of two; must be 4, 8, 16, 32 or "
          "64"}},
        {"N out of range",
         replaced(b, "cells_per_cube: 8", "cells_per_cube: 128"),
         {},
         {"t.yaml:8:19: mesh.cells_per_cube: 128 is out of range; must be a power of two in [4, "
          "64]"}},
        {"int given as 1.5",
         replaced(b, "cells_per_cube: 8", "cells_per_cube: 1.5"),
         {},
         {"t.yaml:8:19: mesh.cells_per_cube: got '1.5'; expected an integer"}},
        {"dimension 4",
         replaced(b, "dimension: 2", "dimension: 4"),
         {},
         {"t.yaml:3:14: domain.dimension: 4 is not allowed; must be 2 or 3"}},
        {"domain hi not above lo",
         replaced(b, "hi: [1, 1]", "hi: [1, 0]"),
         {},
         {"t.yaml:5:7: domain.hi: hi.y = 0 is not above lo.y = 0; need hi > lo"}},
        {"list of wrong length",
         replaced(b, "lo: [0, 0]", "lo: [0]"),
         {},
         {"t.yaml:4:7: domain.lo: got a list of 1 entry; expected a list of 2 numbers"}},
        {"list too long in 3D",
         replaced(kBase3d, "cubes: [2, 2, 2]", "cubes: [2, 2, 2, 2]"),
         {},
         {"t.yaml:5:10: mesh.cubes: got a list of 4 entries; expected a list of 3 integers >= 1 "
          "(dimension is 3)"}},
        {"scalar where a list is expected",
         replaced(b, "  viscosity: 0.01", "  viscosity: 0.01\n  gravity: 9.81"),
         {},
         {"t.yaml:11:12: fluid.gravity: got '9.81'; expected a list of 2 numbers"}},
        {"bad list entry",
         replaced(b, "cubes: [2, 2]", "cubes: [2, x]"),
         {},
         {"t.yaml:7:14: mesh.cubes.1: got 'x'; expected an integer >= 1"}},
        {"z cubes in 2D",
         replaced(b, "cubes: [2, 2]", "cubes: [2, 2, 2]"),
         {},
         {"t.yaml:7:17: mesh.cubes.2: z entry is 2; it must be 1 when dimension is 2"}},
        {"circle in 3D",
         kBase3d + "solids:\n  - shape: {type: circle, center: [0.5, 0.5, 0.5], radius: 0.2}\n"
                   "    material: {shear_modulus: 1}\n",
         {},
         {"t.yaml:13:19: solids.0.shape.type: circle needs dimension 2 but dimension is 3; use "
          "sphere in 3D"}},
        {"sphere in 2D",
         replaced(solid2d, "type: circle", "type: sphere"),
         {},
         {"t.yaml:15:19: solids.0.shape.type: sphere needs dimension 3"}},
        {"missing shear modulus",
         replaced(solid2d, "{shear_modulus: 1}", "{density: 2}"),
         {},
         {"solids.0.material.shear_modulus: required key is missing; expected a number > 0"}},
        {"key of another shape type",
         replaced(solid2d, "radius: 0.2", "radius: 0.2, lo: [0, 0]"),
         {},
         {"solids.0.shape.lo: unknown key; allowed keys: type, center, radius"}},
        {"union of one shape",
         replaced(solid2d, "{type: circle, center: [0.5, 0.5], radius: 0.2}",
                  "{type: union, of: [{type: circle}]}"),
         {},
         {"t.yaml:15:30: solids.0.shape.of: got a list of 1 entry; expected a list of at least 2 "
          "shapes"}},
        {"nested shape error names the full path",
         replaced(solid2d, "{type: circle, center: [0.5, 0.5], radius: 0.2}",
                  "{type: difference, of: [{type: rectangle, lo: [0, 0], hi: [1, 1]}, "
                  "{type: circle, center: [0, 0], radius: 0}]}"),
         {},
         {"solids.0.shape.of.1.radius: 0 is out of range; must be > 0"}},
        {"slab along z in 2D",
         replaced(solid2d, "{type: circle, center: [0.5, 0.5], radius: 0.2}",
                  "{type: slab, axis: z, from: 0, to: 1}"),
         {},
         {"solids.0.shape.axis: z is not allowed when dimension is 2"}},
        {"particles per cell out of range",
         solid2d + "    particles_per_cell: 9\n",
         {},
         {"t.yaml:17:25: solids.0.particles_per_cell: 9 is out of range; must be in [1, 8]"}},
        {"duplicate solid names",
         solid2d +
             "    name: a\n  - name: a\n    shape: {type: circle, center: [0, 0], radius: 1}\n"
             "    material: {shear_modulus: 1}\n",
         {},
         {"solids.1.name: duplicate solid name 'a' (also solids.0)"}},
        {"solids is a map",
         b + "solids: {a: 1}\n",
         {},
         {"t.yaml:14:9: solids: got a map; expected a list of solids"}},
        {"bad enum",
         b + "poisson:\n  solver: sor\n",
         {},
         {"t.yaml:15:11: poisson.solver: unknown value 'sor'; allowed: rbsor, multigrid, mgcg"}},
        {"bad stress transfer",
         b + "solid_model:\n  stress_transfer: nodes\n",
         {},
         {"t.yaml:15:20: solid_model.stress_transfer: unknown value 'nodes'; allowed: cells, "
          "faces"}},
        {"bad contact walls",
         b + "contact:\n  walls: faces\n",
         {},
         {"t.yaml:15:10: contact.walls: unknown value 'faces'; allowed: particles, cells"}},
        {"bad edge differences",
         b + "solid_model:\n  edge_differences: central\n",
         {},
         {"t.yaml:15:21: solid_model.edge_differences: unknown value 'central'; allowed: "
          "one_sided, extend"}},
        {"tolerance range",
         b + "poisson:\n  tolerance: 1\n",
         {},
         {"poisson.tolerance: 1 is out of range; must be in (0, 1)"}},
        {"sor omega range",
         b + "poisson:\n  sor_omega: 2\n",
         {},
         {"poisson.sor_omega: 2 is out of range; must be in [0, 2)"}},
        {"multigrid sweeps range",
         b + "poisson:\n  multigrid_sweeps: 0\n",
         {},
         {"poisson.multigrid_sweeps: 0 is out of range; must be >= 1"}},
        {"multigrid omega range",
         b + "poisson:\n  multigrid_omega: 2\n",
         {},
         {"poisson.multigrid_omega: 2 is out of range; must be in (0, 2)"}},
        {"unknown output field",
         b + "output:\n  fields: [velocity, presure]\n",
         {},
         {"t.yaml:15:22: output.fields.1: unknown field 'presure' (did you mean 'pressure'?)"}},
        {"bool given as yes",
         b + "output:\n  overwrite: yes\n",
         {},
         {"t.yaml:15:14: output.overwrite: got 'yes'; expected true or false"}},
        {"checkpoint keep 0",
         b + "checkpoint:\n  keep: 0\n",
         {},
         {"t.yaml:15:9: checkpoint.keep: 0 is out of range; must be >= 1"}},
        {"monitors every_steps 0",
         b + "monitors:\n  every_steps: 0\n",
         {},
         {"monitors.every_steps: 0 is out of range; must be >= 1"}},
        {"rebalance_every negative",
         b + "partition:\n  rebalance_every: -1\n",
         {},
         {"t.yaml:15:20: partition.rebalance_every: -1 is out of range; must be >= 0"}},
        {"rebalance_every not an integer",
         b + "partition:\n  rebalance_every: 2.5\n",
         {},
         {"t.yaml:15:20: partition.rebalance_every: got '2.5'; expected an integer >= 0"}},
        {"rebalance_threshold 0",
         b + "partition:\n  rebalance_threshold: 0\n",
         {},
         {"t.yaml:15:24: partition.rebalance_threshold: 0 is out of range; must be > 0"}},
        {"rebalance_threshold negative",
         b + "partition:\n  rebalance_threshold: -0.1\n",
         {},
         {"t.yaml:15:24: partition.rebalance_threshold: -0.1 is out of range; must be > 0"}},
        {"rebalance_threshold of the wrong type",
         b + "partition:\n  rebalance_threshold: [0.1]\n",
         {},
         {"t.yaml:15:24: partition.rebalance_threshold: got a list", "expected a number > 0"}},
        {"unknown partition key",
         b + "partition:\n  rebalance: 10\n",
         {},
         {"t.yaml:15:3: partition.rebalance: unknown key (did you mean 'rebalance_every'?)"}},
        {"unknown partition key far from any",
         b + "partition:\n  cuts: 10\n",
         {},
         {"t.yaml:15:3: partition.cuts: unknown key; allowed keys: rebalance_every, "
          "rebalance_threshold"}},
        {"--set rebalance_every of the wrong type",
         b,
         {"partition.rebalance_every=often"},
         {"t.yaml: --set partition.rebalance_every: got 'often'; expected an integer >= 0"}},
        {"duplicate key",
         replaced(b, "  dt: 0.01", "  dt: 0.01\n  dt: 0.02"),
         {},
         {"t.yaml:14:3: time.dt: duplicate key (first given at line 13)"}},
        {"bad YAML syntax",
         replaced(b, "lo: [0, 0]", "lo: [0, 0"),
         {},
         {"t.yaml:5:", "YAML syntax error"}},
        {"bad --set syntax (no '=')",
         b,
         {"fluid.viscosity"},
         {"--set 'fluid.viscosity': missing '='"}},
        {"bad --set syntax (empty path)",
         b,
         {"=1"},
         {"--set '=1'", "key path before '=' is empty"}},
        {"bad --set syntax (empty path element)",
         b,
         {"fluid..viscosity=1"},
         {"--set", "empty name in key path"}},
        {"bad --set value",
         b,
         {"mesh.cubes=[1,"},
         {"--set 'mesh.cubes=[1,': the value is not valid YAML"}},
        {"--set of an unknown key",
         b,
         {"fluid.viscosty=0.5"},
         {"t.yaml: --set fluid.viscosty: unknown key (did you mean 'viscosity'?)"}},
        {"--set of an unknown section",
         b,
         {"fluids.viscosity=0.5"},
         {"t.yaml: --set fluids: unknown key (did you mean 'fluid'?)"}},
        {"--set value of the wrong type",
         b,
         {"fluid.viscosity=abc"},
         {"t.yaml: --set fluid.viscosity: got 'abc'; expected a number >= 0"}},
        {"--set list of the wrong length",
         b,
         {"mesh.cubes=[2, 2, 2, 2]"},
         {"t.yaml: --set mesh.cubes: got a list of 4 entries; expected a list of 2 integers"}},
        {"--set index out of range",
         solid2d,
         {"solids.3.name=x"},
         {"t.yaml: --set solids.3: index 3 is out of range; solids has 1 entry (index 0)"}},
        {"--set index into an absent list",
         b,
         {"solids.0.name=x"},
         {"t.yaml: --set solids.0: index 0 is out of range; solids has no entries"}},
        {"--set key inside a value",
         b,
         {"fluid.viscosity.x=1"},
         {"t.yaml: --set fluid.viscosity.x: fluid.viscosity is a single value, not a map"}},
        {"--set inside a new map reports --set",
         b,
         {"solids=[{shape: {type: circle, center: [0, 0]}}]"},
         {"t.yaml: --set solids.0.shape.radius: required key is missing"}},
        {"validateForRanks: too many ranks",
         b,
         {},
         {"5 ranks but only 4 cubes; use at most 4 ranks or more cubes (mesh.cubes)"},
         5},
    };
}

std::string messageOf(const BadCase& c) {
    try {
        std::vector<Override> overrides;
        for (const std::string& s : c.sets) {
            overrides.push_back(parseOverride(s));
        }
        CaseConfig config = parseCase(c.yaml, "t.yaml", overrides);
        if (c.ranks > 0) {
            validateForRanks(config, c.ranks);
        }
    } catch (const InputError& e) {
        return e.what();
    }
    return "<no InputError thrown>";
}

CaseConfig roundTrip(const CaseConfig& c) {
    return parseCase(toYaml(c), "roundtrip");
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

} // namespace

TEST_CASE("bad case files give located, specific errors", "[io][case]") {
    const std::vector<BadCase> cases = badCases();
    CHECK(cases.size() >= 20);
    for (const BadCase& c : cases) {
        const std::string message = messageOf(c);
        INFO("case: " << c.label << "\nmessage: " << message);
        CHECK(message != "<no InputError thrown>");
        for (const std::string& f : c.fragments) {
            CHECK_THAT(message, Catch::Matchers::Contains(f));
        }
    }
}

TEST_CASE("bad-input table bases are valid", "[io][case]") {
    CaseConfig c2 = parseCase(kBase2d, "t.yaml");
    CHECK(c2.domain.dimension == 2);
    CHECK(c2.numCubes() == 4);
    CaseConfig c3 = parseCase(kBase3d, "t.yaml");
    CHECK(c3.numCubes() == 8);
    CHECK_NOTHROW(validateForRanks(c2, 4));
    CHECK_NOTHROW(validateForRanks(c3, 1));
}

TEST_CASE("an unreadable case file is an InputError", "[io][case]") {
    CHECK_THROWS_WITH(loadCase("/nonexistent/case.yaml"),
                      Catch::Matchers::Contains("cannot read case file '/nonexistent/case.yaml'"));
    CHECK_THROWS_AS(loadCase("/nonexistent/case.yaml"), InputError);
}

TEST_CASE("every case file in cases/ parses and round-trips", "[io][case]") {
    const std::filesystem::path dir = std::filesystem::path(CUBEFSI_SOURCE_DIR) / "cases";
    REQUIRE(std::filesystem::is_directory(dir));
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() == ".yaml") {
            files.push_back(entry.path());
        }
    }
    std::sort(files.begin(), files.end());
    REQUIRE(files.size() >= 4);
    for (const auto& file : files) {
        INFO("file: " << file.string());
        CaseConfig c = loadCase(file.string());
        std::string yaml = toYaml(c);
        INFO("emitted:\n" << yaml);
        CHECK(parseCase(yaml, "roundtrip") == c);
        // Emitting is deterministic, so the emitted text is a fixed point.
        CHECK(toYaml(parseCase(yaml, "roundtrip")) == yaml);
    }
}

TEST_CASE("example cases hold the documented values", "[io][case]") {
    const std::string dir = std::string(CUBEFSI_SOURCE_DIR) + "/cases/";

    CaseConfig cav = loadCase(dir + "cavity2d_re100.yaml");
    CHECK(cav.name == "cavity2d_re100");
    CHECK(cav.domain.dimension == 2);
    CHECK(cav.domain.lo == std::array<double, 3>{0, 0, 0});
    CHECK(cav.domain.hi == std::array<double, 3>{1, 1, 1}); // z pinned to [0, 1] in 2D
    CHECK(cav.mesh.cubes == std::array<int, 3>{4, 4, 1});
    CHECK(cav.mesh.cellsPerCube == 16);
    CHECK(cav.dx() == Approx(1.0 / 64));
    CHECK(cav.numCubes() == 16);
    CHECK(cav.fluid.density == 1.0);
    CHECK(cav.fluid.viscosity == 0.01);
    CHECK(cav.boundary.faces[3].type == FaceType::Wall);
    CHECK(cav.boundary.faces[3].velocity == std::array<double, 3>{1, 0, 0});
    CHECK(cav.boundary.faces[0] == FaceConfig{});
    CHECK(cav.time.end == 30.0);
    CHECK(cav.time.mode == TimeStepMode::Cfl);
    CHECK(cav.time.cfl == 0.5);
    CHECK(cav.poisson.solver == PoissonSolverKind::Multigrid);
    CHECK(cav.solids.empty());
    // Defaults of sections the file leaves out.
    CHECK(cav.checkpoint == CheckpointConfig{});
    CHECK(cav.monitors == MonitorsConfig{});
    CHECK(cav.partition == PartitionConfig{});
    CHECK(cav.poisson.tolerance == 1e-8);
    CHECK(cav.poisson.maxIterations == 200);

    CaseConfig cav3 = loadCase(dir + "cavity3d_re1000.yaml");
    CHECK(cav3.domain.dimension == 3);
    CHECK(cav3.mesh.cubes == std::array<int, 3>{4, 4, 4});
    CHECK(cav3.mesh.cellsPerCube == 8);
    CHECK(cav3.dx() == Approx(1.0 / 32));
    CHECK(cav3.fluid.viscosity == 0.001);
    CHECK(cav3.boundary.faces[5].velocity == std::array<double, 3>{1, 0, 0});
    CHECK(cav3.time.end == 20.0);

    CaseConfig tg = loadCase(dir + "taylor_green2d.yaml");
    CHECK(tg.domain.hi[0] == 6.283185307179586);
    for (int a = 0; a < 2; ++a) {
        CHECK(tg.boundary.periodic(a));
    }
    CHECK_FALSE(tg.boundary.periodic(2));
    CHECK(tg.time.mode == TimeStepMode::Fixed);
    CHECK(tg.time.dt == 0.002);
    CHECK(tg.time.end == 0.2);
    CHECK(tg.fluid.viscosity == 0.05);

    CaseConfig disc = loadCase(dir + "soft_disc_cavity.yaml");
    REQUIRE(disc.solids.size() == 1);
    const SolidConfig& s = disc.solids[0];
    CHECK(s.name == "disc");
    CHECK(s.shape.kind == ShapeKind::Circle);
    CHECK(s.shape.center == std::array<double, 3>{0.6, 0.5, 0});
    CHECK(s.shape.radius == 0.2);
    CHECK(s.material == MaterialConfig{1.0, 0.1, 0.01});
    CHECK(s.particlesPerCell == std::array<int, 3>{2, 2, 1});
    CHECK(disc.time.end == 8.0);
    CHECK(disc.boundary == cav.boundary);
}

TEST_CASE("inline configs round-trip, including solids and cfl mode", "[io][case]") {
    const std::string text3d = R"(
name: "null"
domain: {dimension: 3, lo: [-1, -1, -0.5], hi: [1, 1, 0.5]}
mesh: {cubes: [4, 4, 2], cells_per_cube: 32}
fluid: {density: 1000, viscosity: 1.0e-3, gravity: [0, 0, -9.81]}
boundary:
  x_lo: {type: inflow, velocity: [0.1, 0, 0]}
  x_hi: {type: outflow}
  y_lo: {type: periodic}
  y_hi: {type: periodic}
  z_lo: {type: slip}
  z_hi: {type: wall, velocity: [0.3, 0.7, 0]}
solids:
  - shape: {type: sphere, center: [0.75, 0, 0], radius: 0.2}
    material: {shear_modulus: 3.5}
  - name: blob
    shape:
      type: difference
      of:
        - type: union
          of:
            - {type: box, lo: [-0.5, -0.5, -0.2], hi: [0.5, 0.5, 0.2]}
            - {type: box, lo: [-0.1, -0.1, -0.3], hi: [0.1, 0.1, 0.3]}
        - {type: sphere, center: [0.1, 0.2, 0.3], radius: 0.1}
    material: {density: 2.5, shear_modulus: 0.1, viscosity: 0.3}
    particles_per_cell: [1, 2, 3]
    velocity: [0.1, 0.2, 0.3]
time: {end: 5, cfl: 0.9, max_dt: 0.01, max_steps: 1000000000000, walltime_limit: 3600}
poisson: {solver: mgcg, tolerance: 1e-10, max_iterations: 50, sor_omega: 1.7, multigrid_sweeps: 4, multigrid_omega: 1.2}
output: {directory: "out dir: 1", every_steps: 10, every_time: 0.25, fields: [], overwrite: true}
checkpoint: {every_steps: 100, every_time: 1.5, every_minutes: 30, keep: 3}
monitors: {every_steps: 5, progress_every: 20}
partition: {rebalance_every: 50, rebalance_threshold: 0.25}
solid_model: {particle_velocity: cell, artificial_viscosity: 0.3, volume_fraction_kernel: tent, stress_transfer: cells}
)";
    CaseConfig c = parseCase(text3d, "inline3d");
    CHECK(c.solidModel.particleVelocity == ParticleVelocity::Cell);
    CHECK(c.solidModel.edgeDifferences == EdgeDifferences::OneSided);
    CHECK(!c.contact.enabled);
    {
        // The settings S5 needs with the reference map, and their round trip.
        std::string s5 = text3d;
        s5.replace(s5.find("particle_velocity: cell"), 23,
                   "particle_velocity: solid_face, edge_differences: extend");
        s5 += "contact: {range: 1.5, walls: cells}\n";
        const CaseConfig e = parseCase(s5, "inline3d-s5");
        CHECK(e.solidModel.particleVelocity == ParticleVelocity::SolidFace);
        CHECK(e.solidModel.edgeDifferences == EdgeDifferences::Extend);
        CHECK(e.contact.enabled);
        CHECK(e.contact.walls == WallContact::Cells);
        CHECK(roundTrip(e) == e);
    }
    CHECK(c.partition.rebalanceEvery == 50);
    CHECK(c.partition.rebalanceThreshold == 0.25);
    CHECK(c.solidModel.artificialViscosity == 0.3);
    CHECK(c.solidModel.volumeFractionKernel == VolumeFractionKernel::Tent);
    CHECK(c.solidModel.stressTransfer == StressTransfer::Cells);
    CHECK(c.name == "null");
    CHECK(c.solids.size() == 2);
    CHECK(c.solids[0].name == "solid0");
    CHECK(c.solids[0].particlesPerCell == std::array<int, 3>{2, 2, 2});
    CHECK(c.solids[0].material == MaterialConfig{1.0, 3.5, 0.0});
    CHECK(c.solids[1].shape.kind == ShapeKind::Difference);
    REQUIRE(c.solids[1].shape.parts.size() == 2);
    CHECK(c.solids[1].shape.parts[0].kind == ShapeKind::Union);
    REQUIRE(c.solids[1].shape.parts[0].parts.size() == 2);
    CHECK(c.solids[1].shape.parts[0].parts[1].kind == ShapeKind::Box);
    CHECK(c.solids[1].shape.parts[0].parts[1].lo[2] == -0.3);
    CHECK(c.solids[1].particlesPerCell == std::array<int, 3>{1, 2, 3});
    CHECK(c.time.mode == TimeStepMode::Cfl);
    CHECK(c.time.cfl == 0.9);
    CHECK(c.time.maxDt == 0.01);
    CHECK(c.time.maxSteps == 1000000000000LL);
    CHECK(c.poisson.solver == PoissonSolverKind::MgCg);
    CHECK(c.output.fields.empty());
    CHECK(c.output.directory == "out dir: 1");
    CHECK(c.boundary.faces[0].type == FaceType::Inflow);
    CHECK(c.boundary.periodic(1));
    CHECK(c.dx() == Approx(2.0 / 128));
    CHECK(roundTrip(c) == c);

    const std::string text2d = R"(
domain: {dimension: 2, lo: [0, 0, 5], hi: [2, 1, 7]}
mesh: {cubes: [4, 2, 1], cells_per_cube: 4}
fluid: {viscosity: 0, gravity: [0, -1]}
boundary: {x_lo: {type: periodic}, x_hi: {type: periodic}, y_hi: {type: wall, velocity: [2, 0]}}
solids:
  - shape:
      type: union
      of:
        - {type: rectangle, lo: [0.1, 0.1], hi: [0.4, 0.3]}
        - {type: circle, center: [1, 0.5], radius: 0.1}
        - {type: slab, axis: y, from: 0.8, to: 0.9}
    material: {shear_modulus: 1e3}
    particles_per_cell: 3
time: {end: 1, dt: 1e-3}
)";
    CaseConfig d = parseCase(text2d, "inline2d");
    CHECK(d.name == "case");
    // The z extent given in 2D is ignored.
    CHECK(d.domain.lo == std::array<double, 3>{0, 0, 0});
    CHECK(d.domain.hi == std::array<double, 3>{2, 1, 1});
    CHECK(d.mesh.cubes == std::array<int, 3>{4, 2, 1});
    CHECK(d.fluid.gravity == std::array<double, 3>{0, -1, 0});
    CHECK(d.solids[0].particlesPerCell == std::array<int, 3>{3, 3, 1});
    CHECK(d.solids[0].shape.parts.size() == 3);
    CHECK(d.time.mode == TimeStepMode::Fixed);
    CHECK(d.time.dt == 1e-3);
    CHECK(d.time.cfl == 0.5); // untouched default in fixed mode
    CHECK(d.output == OutputConfig{});
    CHECK(d.solidModel.stressTransfer == StressTransfer::Cells);
    CHECK(roundTrip(d) == d);

    const std::string yaml2d = toYaml(d);
    INFO(yaml2d);
    CHECK_FALSE(contains(yaml2d, "z_lo"));
    CHECK_FALSE(contains(yaml2d, "cfl"));
    CHECK(contains(yaml2d, "dt: 0.001"));
    CHECK(contains(yaml2d, "cubes: [4, 2]"));
    const std::string yaml3d = toYaml(c);
    CHECK(contains(yaml3d, "z_hi"));
    CHECK(contains(yaml3d, "cfl: 0.9"));
    CHECK(contains(yaml3d, "max_dt: 0.01"));
    CHECK_FALSE(contains(yaml3d, "\n  dt:"));
}

TEST_CASE("doubles round-trip exactly and awkward strings stay strings", "[io][case]") {
    CaseConfig c = parseCase(kBase2d, "t.yaml");
    c.fluid.viscosity = 0.1 + 0.2; // not the shortest decimal of anything "nice"
    c.time.dt = 1.0 / 3.0;
    c.time.end = 1e300;
    c.time.maxSteps = 10; // a run may not take more than 1e12 steps
    c.domain.hi = {3.0 * 0.1 * 20, 3.0 * 0.1 * 20, 1.0};
    c.solids.push_back(SolidConfig{});
    c.solids[0].name = "~";
    c.solids[0].shape.kind = ShapeKind::Circle;
    c.solids[0].shape.center = {3.0, 3.0, 0.0}; // inside the domain
    c.solids[0].shape.radius = 1e-7;
    c.solids[0].material.shearModulus = 0.5; // dt = 1/3 within the elastic limit h / sqrt(G / rho)
    c.solids[0].particlesPerCell = {1, 8, 1};
    for (const char* name : {"true", "123", "a: b", "- x", "#x", "", " padded ", "multi\nline"}) {
        c.name = name;
        c.output.directory = std::string("dir/") + name;
        INFO("name: '" << name << "'\n" << toYaml(c));
        CHECK(roundTrip(c) == c);
    }
}

TEST_CASE("--set overrides replace and add values", "[io][case]") {
    const std::string dir = std::string(CUBEFSI_SOURCE_DIR) + "/cases/";

    CaseConfig c = parseCase(kBase2d, "t.yaml", {parseOverride("fluid.viscosity=0.5")});
    CHECK(c.fluid.viscosity == 0.5);

    c = parseCase(kBase2d, "t.yaml",
                  {parseOverride("mesh.cubes=[4,4]"), parseOverride("mesh.cells_per_cube=4")});
    CHECK(c.mesh.cubes == std::array<int, 3>{4, 4, 1});
    CHECK(c.mesh.cellsPerCube == 4);

    CaseConfig disc = loadCase(dir + "soft_disc_cavity.yaml",
                               {parseOverride("solids.0.material.shear_modulus=0.2")});
    CHECK(disc.solids[0].material.shearModulus == 0.2);
    CHECK(disc.solids[0].material.viscosity == 0.01);

    // Creating sections and keys that the file leaves out.
    c = parseCase(kBase2d, "t.yaml",
                  {parseOverride("poisson.solver=rbsor"), parseOverride("boundary.y_hi.type=wall"),
                   parseOverride("boundary.y_hi.velocity=[1, 0]"), parseOverride("name = renamed"),
                   parseOverride("time.dt=0.05"), parseOverride("solids=[]")});
    CHECK(c.poisson.solver == PoissonSolverKind::RbSor);
    CHECK(c.boundary.faces[3].velocity == std::array<double, 3>{1, 0, 0});
    CHECK(c.name == "renamed"); // the path is trimmed; the value is YAML
    CHECK(c.time.dt == 0.05);

    // Later overrides win; a value may contain '='.
    c = parseCase(kBase2d, "t.yaml",
                  {parseOverride("fluid.viscosity=1"), parseOverride("fluid.viscosity=2"),
                   parseOverride("output.directory=a=b")});
    CHECK(c.fluid.viscosity == 2.0);
    CHECK(c.output.directory == "a=b");

    // Switching the time-step mode needs the old key removed: a null value does that.
    CHECK_THROWS_WITH(parseCase(kBase2d, "t.yaml", {parseOverride("time.cfl=0.3")}),
                      Catch::Matchers::Contains("both dt and cfl"));
    c = parseCase(kBase2d, "t.yaml",
                  {parseOverride("time.dt=null"), parseOverride("time.cfl=0.3")});
    CHECK(c.time.mode == TimeStepMode::Cfl);
    CHECK(c.time.cfl == 0.3);
    c = parseCase(kBase2d, "t.yaml",
                  {parseOverride("name="), parseOverride("output.every_time=~")});
    CHECK(c.name == "case");

    // A whole list entry can be replaced; an empty section in the file can be filled.
    const std::string withSolid = kBase2d +
                                  "boundary:\n"
                                  "solids:\n"
                                  "  - shape: {type: circle, center: [0.5, 0.5], radius: 0.2}\n"
                                  "    material: {shear_modulus: 1}\n";
    c = parseCase(
        withSolid, "t.yaml",
        {parseOverride("solids.0={name: box, shape: {type: rectangle, lo: [0, 0], hi: [0.5, 0.5]}, "
                       "material: {shear_modulus: 2}}"),
         parseOverride("boundary.x_lo.type=slip")});
    REQUIRE(c.solids.size() == 1);
    CHECK(c.solids[0].name == "box");
    CHECK(c.solids[0].shape.kind == ShapeKind::Rectangle);
    CHECK(c.solids[0].material.shearModulus == 2.0);
    CHECK(c.boundary.faces[0].type == FaceType::Slip);
    // Errors inside a replaced entry name the --set, not a line of the file.
    CHECK_THROWS_WITH(
        parseCase(withSolid, "t.yaml", {parseOverride("solids.0.shape.radius=-1")}),
        Catch::Matchers::StartsWith("t.yaml: --set solids.0.shape.radius: -1 is out of range"));

    Override o = parseOverride("solids.0.shape.radius=0.25");
    CHECK(o.path == "solids.0.shape.radius");
    CHECK(o.value == "0.25");
}
