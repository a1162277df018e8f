// The schema that docs/case-reference.md is generated from: the case reader in
// recording mode covers every key a real case resolves to, and the renderer
// refuses a key without a meaning and a meaning of no key.
#include "core/base/Error.hpp"
#include "io/CaseConfig.hpp"
#include "io/CaseReader.hpp"
#include "io/CaseReference.hpp"

#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

using namespace cubefsi;

namespace {

// The schema path of a key of toYaml's output: solids.3.x -> solids[].x,
// boundary.x_lo.type -> boundary.<face>.type, a shape inside `of` -> the shape.
void collectPaths(const YAML::Node& node, const std::string& path, std::set<std::string>& out) {
    if (!node.IsMap()) {
        return;
    }
    for (const auto& entry : node) {
        const std::string key = entry.first.as<std::string>();
        std::string child = path.empty() ? key : path + "." + key;
        if (path == "boundary") {
            child = "boundary.<face>";
        }
        const YAML::Node& value = entry.second;
        const bool listOfMaps = value.IsSequence() && value.size() > 0 && value[0].IsMap();
        if (value.IsSequence() && value.size() == 0) {
            continue; // an empty list (no solids): nothing to say which kind
        }
        if (listOfMaps) {
            // Entries of `of` are shapes, with the keys of the shape around them.
            const std::string item = key == "of" ? path : child + "[]";
            out.insert(key == "of" ? child : item);
            for (const YAML::Node& e : value) {
                collectPaths(e, item, out);
            }
        } else {
            out.insert(child);
            collectPaths(value, child, out);
        }
    }
}

std::string failureOf(const std::vector<SchemaKey>& keys,
                      const std::vector<std::pair<std::string, std::string>>& meanings) {
    try {
        renderCaseReference(keys, meanings);
    } catch (const InternalError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("the recorded schema holds every key of every case in cases/", "[io][case]") {
    std::set<std::string> schema;
    for (const SchemaKey& k : caseSchema()) {
        schema.insert(k.path);
    }
    const std::filesystem::path dir = std::filesystem::path(CUBEFSI_SOURCE_DIR) / "cases";
    int cases = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".yaml") {
            continue;
        }
        std::set<std::string> paths;
        collectPaths(YAML::Load(toYaml(loadCase(entry.path().string()))), "", paths);
        for (const std::string& p : paths) {
            INFO(entry.path().filename().string() << ": " << p);
            CHECK(schema.count(p) == 1);
        }
        ++cases;
    }
    CHECK(cases >= 5);
    // No case has a composite shape: the keys inside `of` are those of a shape.
    const std::string composite =
        "domain: {dimension: 2, lo: [0, 0], hi: [1, 1]}\n"
        "mesh: {cubes: [2, 2], cells_per_cube: 8}\n"
        "fluid: {viscosity: 0.01}\n"
        "solids:\n"
        "  - shape: {type: union, of: [{type: circle, center: [0.5, 0.5], radius: 0.1},\n"
        "            {type: rectangle, lo: [0.4, 0.45], hi: [0.6, 0.55]}]}\n"
        "    material: {shear_modulus: 1}\n"
        "time: {end: 1, dt: 0.001}\n";
    std::set<std::string> paths;
    collectPaths(YAML::Load(toYaml(parseCase(composite, "composite.yaml"))), "", paths);
    CHECK(paths.count("solids[].shape.of") == 1);
    CHECK(paths.count("solids[].shape.radius") == 1);
    for (const std::string& p : paths) {
        INFO("composite.yaml: " << p);
        CHECK(schema.count(p) == 1);
    }
}

TEST_CASE("the schema records type, default, range, names and required", "[io][case]") {
    const std::vector<SchemaKey> keys = caseSchema();
    auto find = [&](const std::string& path) {
        const auto it = std::find_if(keys.begin(), keys.end(),
                                     [&](const SchemaKey& k) { return k.path == path; });
        REQUIRE(it != keys.end());
        return *it;
    };
    const SchemaKey viscosity = find("fluid.viscosity");
    CHECK(viscosity.required);
    CHECK(viscosity.type == "number");
    CHECK(viscosity.allowed == ">= 0");
    const SchemaKey solver = find("poisson.solver");
    CHECK_FALSE(solver.required);
    CHECK(solver.defaultValue == "multigrid");
    CHECK(solver.allowed == "rbsor, multigrid, mgcg");
    CHECK(find("mesh.cubes").defaultValue == "[1, 1, 1]");
    CHECK(find("time.dt").defaultValue.empty()); // 0 is outside > 0: "not given"
    CHECK(find("solids[].shape.lo").onlyWhen == "type is rectangle, box");
    CHECK(find("solids[].shape.type").onlyWhen.empty());
    CHECK(keys.front().path == "name"); // the order the reader asks in
}

TEST_CASE("the reference refuses a key without a meaning and a meaning of no key", "[io][case]") {
    const std::vector<SchemaKey> keys{{"fluid", "map", "", "", true, ""},
                                      {"fluid.viscosity", "number", "", ">= 0", true, ""}};
    CHECK(failureOf(keys, {{"fluid", "The fluid."}, {"fluid.viscosity", "mu."}}).empty());
    CHECK(failureOf(keys, {{"fluid", "The fluid."}}).find("no meaning for fluid.viscosity") !=
          std::string::npos);
    CHECK(failureOf(keys, {{"fluid", "The fluid."}, {"fluid.viscosity", ""}})
              .find("no meaning for fluid.viscosity") != std::string::npos);
    CHECK(failureOf(keys, {{"fluid", "F."}, {"fluid.viscosity", "mu."}, {"fluid.viscosty", "typo"}})
              .find("meanings of no key: fluid.viscosty") != std::string::npos);
    // The real table fits the real schema.
    CHECK_NOTHROW(caseReferenceMarkdown());
}
