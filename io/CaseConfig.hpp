// CaseConfig: a case file (YAML) parsed once into typed structs with defaults,
// validated, and emitted back to YAML (the emitted text parses to an equal
// config). YAML keys are the snake_case forms of the struct members.
//
// Errors are InputError (exit status 2) whose message names the key path, the
// line:column in the file, what was found and what is allowed, e.g.
//   case.yaml:12:5: fluid.viscosty: unknown key (did you mean 'viscosity'?)
// Parsing is local and deterministic, so every rank reaches the same verdict;
// the caller prints on rank 0 only.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/state/CaseParameters.hpp"
#include "cube/FaceType.hpp"

namespace cubefsi {

struct SchemaKey; // io/CaseReader.hpp

// Boundary faces, in this order everywhere: x_lo, x_hi, y_lo, y_hi, z_lo, z_hi
// (FaceType and kNumFaces live in cube/FaceType.hpp, shared with BoundaryFill).
// The YAML spelling of the axes (a slab's axis, and messages).
inline constexpr EnumName<int> kAxisNames[] = {{0, "x"}, {1, "y"}, {2, "z"}};
inline const char* axisName(int axis) {
    return enumName(kAxisNames, axis);
}
const char* faceName(int face);       // "x_lo", ...
const char* faceTypeName(FaceType t); // "wall", ...

// One command-line override: "fluid.viscosity=0.01", "mesh.cubes=[4,4,1]",
// "solids.0.material.shear_modulus=0.2". The value is parsed as YAML.
struct Override {
    std::string path;
    std::string value;
};
Override parseOverride(const std::string& keyEqualsValue); // InputError on malformed text

// Parse and validate, including the checks that look at several sections at
// once (io/CaseChecks: solid geometry, time step against its limits).
// `source` names the text in messages (usually the file name).
CaseConfig parseCase(const std::string& yamlText, const std::string& source,
                     const std::vector<Override>& overrides = {});
// Reads the file, then parseCase. InputError if the file cannot be read.
CaseConfig loadCase(const std::string& path, const std::vector<Override>& overrides = {});

// Checks that need the run's context: more ranks than cubes is an error.
void validateForRanks(const CaseConfig& config, int numRanks);

// What in a valid case is suspicious but can work (a body closer than 2
// cells to a wall or to another body), one line each; the run goes on.
std::vector<std::string> caseWarnings(const CaseConfig& config);

// Every key the case reader asks for, in the order it asks (the schema, for
// docs/case-reference.md): the reader run in recording mode on no input.
// A list (solids) is one entry "solids[]", the boundary faces one
// "boundary.<face>", a shape's keys carry the types that take them.
std::vector<SchemaKey> caseSchema();

// Full YAML of the resolved config (every key, defaults included).
std::string toYaml(const CaseConfig& config);

// The dotted key paths whose values differ between two configs
// ("fluid.viscosity", "solids.0.material.shear_modulus"), in file order.
std::vector<std::string> differingKeys(const CaseConfig& a, const CaseConfig& b);

} // namespace cubefsi
