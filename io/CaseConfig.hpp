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

#include "cube/FaceType.hpp"

namespace cubefsi {

// Boundary faces, in this order everywhere: x_lo, x_hi, y_lo, y_hi, z_lo, z_hi
// (FaceType and kNumFaces live in cube/FaceType.hpp, shared with BoundaryFill).
const char* faceName(int face);        // "x_lo", ...
const char* faceTypeName(FaceType t);  // "wall", ...

struct FaceConfig {
    FaceType type = FaceType::Wall;
    std::array<double, 3> velocity{0.0, 0.0, 0.0}; // wall (tangential) / inflow velocity
    bool operator==(const FaceConfig&) const = default;
};

struct DomainConfig {
    int dimension = 3;                          // 2 or 3
    std::array<double, 3> lo{0.0, 0.0, 0.0};    // in 2D the z entry is ignored (may be omitted)
    std::array<double, 3> hi{1.0, 1.0, 1.0};
    bool operator==(const DomainConfig&) const = default;
};

struct MeshConfig {
    std::array<int, 3> cubes{1, 1, 1}; // cubes per direction (z = 1 in 2D)
    int cellsPerCube = 16;             // N: a power of two in [4, 64]
    bool operator==(const MeshConfig&) const = default;
};

struct FluidConfig {
    double density = 1.0;                         // > 0
    double viscosity = 0.0;                       // dynamic, >= 0, required
    std::array<double, 3> gravity{0.0, 0.0, 0.0}; // body force per unit mass
    bool operator==(const FluidConfig&) const = default;
};

struct BoundaryConfig {
    std::array<FaceConfig, kNumFaces> faces{}; // default: no-slip walls
    bool periodic(int axis) const { return faces[2 * axis].type == FaceType::Periodic; }
    bool operator==(const BoundaryConfig&) const = default;
};

enum class ShapeKind { Circle, Sphere, Rectangle, Box, Slab, Union, Difference };
struct ShapeConfig {
    ShapeKind kind = ShapeKind::Circle;
    std::array<double, 3> center{0.0, 0.0, 0.0}; // circle / sphere
    double radius = 0.0;                          // circle / sphere, > 0
    std::array<double, 3> lo{0.0, 0.0, 0.0};      // rectangle / box
    std::array<double, 3> hi{0.0, 0.0, 0.0};
    int axis = 1;                                 // slab: normal axis (0 x, 1 y, 2 z)
    double from = 0.0, to = 0.0;                  // slab: extent along axis (from < to)
    std::vector<ShapeConfig> parts;               // union / difference (first minus the rest)
    bool operator==(const ShapeConfig&) const = default;
};

struct MaterialConfig {
    double density = 1.0;      // > 0
    double shearModulus = 0.0; // G > 0
    double viscosity = 0.0;    // >= 0
    bool operator==(const MaterialConfig&) const = default;
};

struct SolidConfig {
    std::string name;                             // default "solid<index>"
    ShapeConfig shape;
    MaterialConfig material;
    std::array<int, 3> particlesPerCell{2, 2, 2}; // per direction; a scalar sets all
    std::array<double, 3> velocity{0.0, 0.0, 0.0};
    bool operator==(const SolidConfig&) const = default;
};

enum class TimeStepMode { Fixed, Cfl };
struct TimeConfig {
    double end = 0.0;            // t_end > 0, required
    TimeStepMode mode = TimeStepMode::Fixed;
    double dt = 0.0;             // fixed mode (key dt)
    double cfl = 0.5;            // cfl mode (key cfl), in (0, 1]
    double maxDt = 0.0;          // cfl mode upper bound, 0 = none
    long long maxSteps = 0;      // 0 = no limit
    double walltimeLimit = 0.0;  // seconds, 0 = none
    bool operator==(const TimeConfig&) const = default;
};

enum class PoissonSolverKind { RbSor, Multigrid, MgCg };
struct PoissonConfig {
    PoissonSolverKind solver = PoissonSolverKind::Multigrid;
    double tolerance = 1e-8;   // relative residual, in (0, 1)
    int maxIterations = 200;   // > 0
    double sorOmega = 0.0;     // 0 = automatic; else in (0, 2)
    bool operator==(const PoissonConfig&) const = default;
};

struct OutputConfig {
    std::string directory = "output"; // non-empty
    long long everySteps = 0;         // 0 = off
    double everyTime = 0.0;           // 0 = off
    std::vector<std::string> fields{"velocity", "pressure"};
    bool overwrite = false;
    bool operator==(const OutputConfig&) const = default;
};

struct CheckpointConfig {
    long long everySteps = 0;
    double everyTime = 0.0;
    double everyMinutes = 0.0;
    int keep = 2; // >= 1
    bool operator==(const CheckpointConfig&) const = default;
};

struct MonitorsConfig {
    long long everySteps = 1;  // >= 1
    long long progressEvery = 10; // progress line every k steps, >= 1
    bool operator==(const MonitorsConfig&) const = default;
};

struct CaseConfig {
    std::string name = "case";
    DomainConfig domain;
    MeshConfig mesh;
    FluidConfig fluid;
    BoundaryConfig boundary;
    std::vector<SolidConfig> solids;
    TimeConfig time;
    PoissonConfig poisson;
    OutputConfig output;
    CheckpointConfig checkpoint;
    MonitorsConfig monitors;
    bool operator==(const CaseConfig&) const = default;

    // Cell size, identical in every direction (validated).
    double dx() const;
    int numCubes() const;
};

// One command-line override: "fluid.viscosity=0.01", "mesh.cubes=[4,4,1]",
// "solids.0.material.shear_modulus=0.2". The value is parsed as YAML.
struct Override {
    std::string path;
    std::string value;
};
Override parseOverride(const std::string& keyEqualsValue); // InputError on malformed text

// Parse and validate. `source` names the text in messages (usually the file name).
CaseConfig parseCase(const std::string& yamlText, const std::string& source,
                     const std::vector<Override>& overrides = {});
// Reads the file, then parseCase. InputError if the file cannot be read.
CaseConfig loadCase(const std::string& path, const std::vector<Override>& overrides = {});

// Checks that need the run's context: more ranks than cubes is an error.
void validateForRanks(const CaseConfig& config, int numRanks);

// Full YAML of the resolved config (every key, defaults included).
std::string toYaml(const CaseConfig& config);

} // namespace cubefsi
