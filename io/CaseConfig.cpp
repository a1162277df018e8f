#include "io/CaseConfig.hpp"

#include "core/state/BodyPacking.hpp"

#include "core/base/Error.hpp"
#include "io/CaseChecks.hpp"
#include "io/CaseOverrides.hpp"
#include "io/CaseReader.hpp"
#include "io/CaseSolids.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cubefsi {

namespace {

const std::vector<std::string>& outputFieldNames() {
    static const std::vector<std::string> names{"velocity",      "pressure",        "density",
                                                "viscosity",     "volume_fraction", "divergence",
                                                "reference_map", "deformation",     "particles"};
    return names;
}

// ---- sections ---------------------------------------------------------------

void readDomain(NodeReader& r, DomainConfig& d) {
    const bool hasDimension = r.get("dimension", d.dimension);
    r.recordAllowed("dimension", "2, 3");
    if (hasDimension && d.dimension != 2 && d.dimension != 3) {
        r.fail("dimension", std::to_string(d.dimension) + " is not allowed; must be 2 or 3");
    }
    // In 2D the z extent is meaningless; it is pinned to [0, 1] so that the
    // emitted 2-component lists read back to the same config.
    r.getVector("lo", d.lo, d.dimension, 0.0, Range::any(), true);
    r.getVector("hi", d.hi, d.dimension, 1.0, Range::any(), true);
    r.finish();
    for (int a = 0; a < d.dimension; ++a) {
        if (!(d.hi[a] > d.lo[a])) {
            std::string key = r.has("hi") ? "hi" : "lo";
            r.fail(key, std::string("hi.") + axisName(a) + " = " + formatNumber(d.hi[a]) +
                            " is not above lo." + axisName(a) + " = " + formatNumber(d.lo[a]) +
                            "; need hi > lo on every axis");
        }
    }
}

void readMesh(NodeReader& r, CaseConfig& c) {
    const int dim = c.domain.dimension;
    r.getVector("cubes", c.mesh.cubes, dim, 1, Range::atLeast(1));
    int n = c.mesh.cellsPerCube;
    const bool hasCellsPerCube = r.get("cells_per_cube", n);
    r.recordAllowed("cells_per_cube", "4, 8, 16, 32, 64");
    if (hasCellsPerCube) {
        if (n < 4 || n > 64) {
            r.fail("cells_per_cube",
                   std::to_string(n) + " is out of range; must be a power of two in [4, 64]");
        }
        if ((n & (n - 1)) != 0) {
            r.fail("cells_per_cube",
                   std::to_string(n) + " is not a power of two; must be 4, 8, 16, 32 or 64");
        }
        c.mesh.cellsPerCube = n;
    }
    r.finish();

    const std::string cubesKey = r.has("cubes") ? "cubes" : "cells_per_cube";
    long long total = 1;
    for (int a = 0; a < dim; ++a) {
        total *= c.mesh.cubes[a];
        if (total > INT_MAX) {
            r.fail(cubesKey, "too many cubes; the product of cubes must be at most " +
                                 std::to_string(INT_MAX));
        }
    }

    // The discretisation assumes cubic cells: one dx for every direction.
    std::array<double, 3> h{};
    double hmax = 0.0;
    for (int a = 0; a < dim; ++a) {
        h[a] = (c.domain.hi[a] - c.domain.lo[a]) /
               (static_cast<double>(c.mesh.cubes[a]) * c.mesh.cellsPerCube);
        hmax = std::max(hmax, std::abs(h[a]));
    }
    bool equal = true;
    for (int a = 1; a < dim; ++a) {
        if (std::abs(h[a] - h[0]) > 1e-10 * hmax) {
            equal = false;
        }
    }
    if (!equal) {
        std::string spacings;
        for (int a = 0; a < dim; ++a) {
            spacings +=
                std::string(a == 0 ? "" : ", ") + "d" + axisName(a) + " = " + formatNumber(h[a]);
        }
        r.fail(cubesKey, "cells are not cubic (" + spacings +
                             "); (domain.hi - domain.lo) / (cubes * cells_per_cube) must be equal "
                             "on every axis");
    }
}

void readFluid(NodeReader& r, FluidConfig& f, int dim) {
    r.get("density", f.density, Range::greaterThan(0.0));
    r.require("viscosity", f.viscosity, Range::atLeast(0.0));
    r.getVector("gravity", f.gravity, dim, 0.0);
    r.getEnum("viscous_time_integration", f.viscousIntegration, kViscousIntegrationNames);
    r.get("viscous_tolerance", f.viscousTolerance, Range::open(0.0, 1.0));
    r.finish();
}

void readFace(NodeReader& r, FaceConfig& f, int face, int dim) {
    r.requireEnum("type", f.type, kFaceTypeNames);
    bool hasVelocity = r.getVector("velocity", f.velocity, dim, 0.0);
    std::string profile = "constant";
    const bool hasProfile = r.get("profile", profile);
    r.recordAllowed("profile", "constant, exact");
    const bool hasOscillation = r.get("oscillation", f.oscillation, Range::greaterThan(0.0));
    r.finish();
    if (r.recording()) {
        return;
    }
    if (hasOscillation && f.type != FaceType::Wall && f.type != FaceType::Inflow) {
        r.fail("oscillation", std::string("an oscillation is not allowed for type ") +
                                  faceTypeName(f.type) + "; only wall and inflow faces take one");
    }
    if (hasOscillation && hasProfile && profile == "exact") {
        r.fail("oscillation", "oscillation and profile: exact exclude each other");
    }
    if (hasProfile) {
        if (profile != "constant" && profile != "exact") {
            r.fail("profile", "'" + profile + "' is not a profile; allowed: constant, exact");
        }
        if (f.type != FaceType::Wall && f.type != FaceType::Inflow) {
            r.fail("profile", std::string("a profile is not allowed for type ") +
                                  faceTypeName(f.type) + "; only wall and inflow faces take one");
        }
        f.exactProfile = profile == "exact";
    }
    if (hasVelocity && f.type != FaceType::Wall && f.type != FaceType::Inflow) {
        r.fail("velocity", std::string("a velocity is not allowed for type ") +
                               faceTypeName(f.type) +
                               "; only wall and inflow faces take a velocity");
    }
    const int axis = face / 2;
    if (f.type == FaceType::Wall && f.velocity[axis] != 0.0) {
        // A wall moves only within its own plane; flow through it is an inflow.
        r.fail("velocity", std::string("the ") + axisName(axis) +
                               " component of a wall velocity on " + faceName(face) +
                               " must be 0 (walls move tangentially); use type inflow for flow "
                               "through the face");
    }
}

void readBoundary(NodeReader& r, BoundaryConfig& b, int dim) {
    if (r.recording()) {
        // The faces take the same keys: one placeholder stands for all six.
        NodeReader face = r.recordPlaceholder(
            "<face>", "map", "x_lo, x_hi, y_lo, y_hi, z_lo, z_hi (z faces when dimension is 3)");
        readFace(face, b.faces[0], 0, dim);
        return;
    }
    for (int f = 0; f < kNumFaces; ++f) {
        std::optional<NodeReader> face = r.section(faceName(f));
        if (!face) {
            continue;
        }
        if (dim == 2 && f >= 4) {
            r.fail(faceName(f), "z faces are not allowed when dimension is 2; allowed faces: x_lo, "
                                "x_hi, y_lo, y_hi");
        }
        readFace(*face, b.faces[f], f, dim);
    }
    r.finish();
    for (int a = 0; a < dim; ++a) {
        bool lo = b.faces[2 * a].type == FaceType::Periodic;
        bool hi = b.faces[2 * a + 1].type == FaceType::Periodic;
        if (lo != hi) {
            int set = lo ? 2 * a : 2 * a + 1;
            int other = lo ? 2 * a + 1 : 2 * a;
            r.fail(faceName(set), std::string("type periodic on ") + faceName(set) +
                                      " but not on " + faceName(other) +
                                      "; periodic must be set on both faces of the " + axisName(a) +
                                      " axis");
        }
    }
}

void readSolidModel(NodeReader& r, SolidModelConfig& m) {
    r.getEnum("particle_velocity", m.particleVelocity, kParticleVelocityNames);
    r.get("artificial_viscosity", m.artificialViscosity, Range::atLeast(0.0));
    r.getEnum("volume_fraction_kernel", m.volumeFractionKernel, kVolumeFractionKernelNames);
    r.getEnum("stress_transfer", m.stressTransfer, kStressTransferNames);
    r.getEnum("deformation", m.deformation, kDeformationModelNames);
    r.getEnum("edge_differences", m.edgeDifferences, kEdgeDifferencesNames);
    r.finish();
}

// The section's presence turns contact on.
void readContact(NodeReader& r, ContactConfig& c) {
    c.enabled = true;
    r.get("range", c.range, Range::greaterThan(0.0));
    r.get("stiffness", c.stiffness, Range::greaterThan(0.0));
    r.getEnum("walls", c.walls, kWallContactNames);
    r.finish();
}

void readTime(NodeReader& r, TimeConfig& t) {
    r.require("end", t.end, Range::greaterThan(0.0));
    bool hasDt = r.get("dt", t.dt, Range::greaterThan(0.0));
    bool hasCfl = r.get("cfl", t.cfl, Range::openClosed(0.0, 1.0));
    r.recordDefault("cfl", ""); // one of dt and cfl must be given
    bool hasMaxDt = r.get("max_dt", t.maxDt, Range::atLeast(0.0));
    r.get("max_steps", t.maxSteps, Range::atLeast(0));
    r.get("walltime_limit", t.walltimeLimit, Range::atLeast(0.0));
    r.finish();
    if (r.recording()) {
        return;
    }
    const std::string allowed = "give exactly one: dt for a fixed step or cfl for an adaptive step";
    if (hasDt && hasCfl) {
        r.failHere("both dt and cfl are given; " + allowed);
    }
    if (!hasDt && !hasCfl) {
        r.failHere("neither dt nor cfl is given; " + allowed);
    }
    t.mode = hasDt ? TimeStepMode::Fixed : TimeStepMode::Cfl;
    if (hasMaxDt && hasDt) {
        r.fail("max_dt", "max_dt is only allowed with cfl; with a fixed dt remove it");
    }
}

void readInitial(NodeReader& r, InitialConfig& c) {
    r.getEnum("velocity", c.velocity, kInitialVelocityNames);
    r.get("amplitude", c.amplitude);
    r.get("wavenumber", c.wavenumber, Range::greaterThan(0.0));
    r.finish();
}

void readPoisson(NodeReader& r, PoissonConfig& p) {
    r.getEnum("solver", p.solver, kPoissonSolverKindNames);
    r.get("tolerance", p.tolerance, Range::open(0.0, 1.0));
    r.get("max_iterations", p.maxIterations, Range::greaterThan(0));
    // 0 selects the optimal omega automatically; SOR diverges for omega >= 2.
    r.get("sor_omega", p.sorOmega, Range{0.0, 2.0, false, true});
    r.get("multigrid_sweeps", p.multigridSweeps, Range::atLeast(1));
    r.get("multigrid_omega", p.multigridOmega, Range::open(0.0, 2.0));
    r.finish();
}

// The files a run writes inside output.directory add at most this much to
// its path ("/checkpoints/checkpoint_<9 digits>.h5.tmp" and the like).
constexpr std::size_t kOutputFileNameRoom = 64;

// Why the system would refuse paths inside `dir` (too long as a whole, or a
// name in it too long), or "".
std::string pathLimitProblem(const std::string& dir) {
    const std::size_t maxLength = PATH_MAX - 1 - kOutputFileNameRoom;
    if (dir.size() > maxLength) {
        return "is " + std::to_string(dir.size()) + " characters long; at most " +
               std::to_string(maxLength) +
               " are allowed (the system limits a path to PATH_MAX = " + std::to_string(PATH_MAX) +
               " bytes, and the files written inside it add up to " +
               std::to_string(kOutputFileNameRoom) + ")";
    }
    for (std::size_t start = 0; start < dir.size();) {
        std::size_t end = dir.find('/', start);
        if (end == std::string::npos) {
            end = dir.size();
        }
        if (end - start > NAME_MAX) {
            return "has a name of " + std::to_string(end - start) + " characters ('" +
                   dir.substr(start, 16) +
                   "...'); the system allows at most NAME_MAX = " + std::to_string(NAME_MAX) +
                   " per name";
        }
        start = end + 1;
    }
    return "";
}

void readOutput(NodeReader& r, OutputConfig& o) {
    if (r.get("directory", o.directory)) {
        if (o.directory.empty()) {
            r.fail("directory", "is empty; expected a directory name");
        }
        const std::string tooLong = pathLimitProblem(o.directory);
        if (!tooLong.empty()) {
            r.fail("directory", tooLong);
        }
    }
    r.get("every_steps", o.everySteps, Range::atLeast(0));
    r.get("every_time", o.everyTime, Range::atLeast(0.0));
    const bool hasFields = r.get("fields", o.fields);
    r.recordAllowed("fields", joinNames(outputFieldNames()));
    if (hasFields) {
        const YAML::Node list = r.value("fields");
        const std::vector<std::string>& allowed = outputFieldNames();
        for (std::size_t i = 0; i < o.fields.size(); ++i) {
            const std::string& f = o.fields[i];
            const std::string path = r.pathOf("fields") + "." + std::to_string(i);
            if (std::find(allowed.begin(), allowed.end(), f) == allowed.end()) {
                std::string hint = suggest(f, allowed);
                r.source().fail(list[i], path,
                                "unknown field '" + f + "'" +
                                    (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                                    "; allowed: " + joinNames(allowed));
            }
            if (std::find(o.fields.begin(), o.fields.begin() + static_cast<long>(i), f) !=
                o.fields.begin() + static_cast<long>(i)) {
                r.source().fail(list[i], path,
                                "field '" + f + "' is listed twice; list each field once");
            }
        }
    }
    r.get("overwrite", o.overwrite);
    r.finish();
}

void readCheckpoint(NodeReader& r, CheckpointConfig& c) {
    r.get("every_steps", c.everySteps, Range::atLeast(0));
    r.get("every_time", c.everyTime, Range::atLeast(0.0));
    r.get("every_minutes", c.everyMinutes, Range::atLeast(0.0));
    r.get("keep", c.keep, Range::atLeast(1));
    r.finish();
}

void readMonitors(NodeReader& r, MonitorsConfig& m) {
    r.get("every_steps", m.everySteps, Range::atLeast(1));
    r.get("progress_every", m.progressEvery, Range::atLeast(1));
    r.get("stress_roughness", m.stressRoughness);
    r.finish();
}

void readPartition(NodeReader& r, PartitionConfig& p) {
    r.get("rebalance_every", p.rebalanceEvery, Range::atLeast(0));
    r.get("rebalance_threshold", p.rebalanceThreshold, Range::greaterThan(0.0));
    r.finish();
}

void readCase(NodeReader& r, CaseConfig& c) {
    r.get("name", c.name);
    // The dimension decides the length of every vector, so domain comes first.
    NodeReader domain = r.requireSection("domain");
    readDomain(domain, c.domain);
    const int dim = c.domain.dimension;
    NodeReader mesh = r.requireSection("mesh");
    readMesh(mesh, c);
    NodeReader fluid = r.requireSection("fluid");
    readFluid(fluid, c.fluid, dim);
    if (std::optional<NodeReader> boundary = r.section("boundary")) {
        readBoundary(*boundary, c.boundary, dim);
    }
    readSolids(r, c);
    if (std::optional<NodeReader> s = r.section("solid_model")) {
        readSolidModel(*s, c.solidModel);
    }
    if (std::optional<NodeReader> s = r.section("contact")) {
        readContact(*s, c.contact);
    }
    if (std::optional<NodeReader> s = r.section("initial")) {
        readInitial(*s, c.initial);
    }
    NodeReader time = r.requireSection("time");
    readTime(time, c.time);
    if (std::optional<NodeReader> s = r.section("poisson")) {
        readPoisson(*s, c.poisson);
    }
    if (std::optional<NodeReader> s = r.section("output")) {
        readOutput(*s, c.output);
    }
    if (std::optional<NodeReader> s = r.section("checkpoint")) {
        readCheckpoint(*s, c.checkpoint);
    }
    if (std::optional<NodeReader> s = r.section("monitors")) {
        readMonitors(*s, c.monitors);
    }
    if (std::optional<NodeReader> s = r.section("partition")) {
        readPartition(*s, c.partition);
    }
    r.finish();
    if (r.recording()) {
        return;
    }
    checkSolidGeometry(r, c);
    checkTimeStep(r, c);
}

} // namespace

// ---- public API -------------------------------------------------------------

const char* faceName(int face) {
    static const char* const names[kNumFaces] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
    return face >= 0 && face < kNumFaces ? names[face] : "?";
}

const char* faceTypeName(FaceType t) {
    return enumName(kFaceTypeNames, t);
}

CaseConfig parseCase(const std::string& yamlText, const std::string& source,
                     const std::vector<Override>& overrides) {
    const YamlSource src(source);
    if (const std::optional<YamlTextProblem> p = findYamlTextProblem(yamlText)) {
        src.fail(p->mark, "", p->message);
    }
    std::vector<YAML::Node> docs;
    try {
        docs = YAML::LoadAll(yamlText);
    } catch (const YAML::ParserException& e) {
        src.fail(e.mark, "", "YAML syntax error: " + e.msg + "; fix the syntax at this position");
    } catch (const YAML::Exception& e) {
        src.fail(e.mark, "", "cannot parse YAML: " + e.msg);
    }
    if (docs.size() > 1) {
        src.fail(docs[1].Mark(), "",
                 "found " + std::to_string(docs.size()) +
                     " YAML documents; a case file holds exactly one");
    }
    YAML::Node root;
    if (docs.empty() || docs[0].IsNull()) {
        root.reset(YAML::Node(YAML::NodeType::Map));
    } else {
        root.reset(docs[0]);
    }
    // The top level is located at 1:1 even when the text is empty.
    const YAML::Mark top;
    if (!root.IsMap()) {
        src.fail(root.Mark().is_null() ? top : root.Mark(), "",
                 "got " + describeNode(root) +
                     " at the top level; expected a map of sections (domain, mesh, ...)");
    }
    for (const Override& o : overrides) {
        applyOverride(src, root, o);
    }
    CaseConfig config;
    try {
        NodeReader reader(src, root, "", top);
        readCase(reader, config);
    } catch (const YAML::Exception& e) {
        // Not expected: every access is checked first. Still an input problem.
        src.fail(e.mark, "", "cannot read YAML: " + e.msg);
    }
    return config;
}

std::vector<SchemaKey> caseSchema() {
    const YamlSource src("schema");
    SchemaRecorder recorder;
    NodeReader reader(recorder, src, "");
    CaseConfig config;
    readCase(reader, config);
    return recorder.keys();
}

CaseConfig loadCase(const std::string& path, const std::vector<Override>& overrides) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw InputError("cannot read case file '" + path + "': it is a directory");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw InputError("cannot read case file '" + path + "'");
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) {
        throw InputError("cannot read case file '" + path + "'");
    }
    return parseCase(text.str(), path, overrides);
}

void validateForRanks(const CaseConfig& config, int numRanks) {
    if (numRanks < 1) {
        throw InternalError("validateForRanks: numRanks = " + std::to_string(numRanks));
    }
    const int cubes = config.numCubes();
    if (numRanks > cubes) {
        // Every rank owns at least one cube; an idle rank would break the decomposition.
        throw InputError(std::to_string(numRanks) + " ranks but only " + std::to_string(cubes) +
                         " cubes; use at most " + std::to_string(cubes) +
                         " ranks or more cubes (mesh.cubes)");
    }
}

std::vector<std::string> caseWarnings(const CaseConfig& config) {
    return solidGeometryWarnings(config);
}

} // namespace cubefsi
