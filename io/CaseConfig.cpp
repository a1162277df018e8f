#include "io/CaseConfig.hpp"

#include "core/state/BodyPacking.hpp"

#include "core/base/Error.hpp"
#include "io/CaseChecks.hpp"
#include "io/CaseReader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cubefsi {

namespace {

const char* const kAxisNames[3] = {"x", "y", "z"};
constexpr EnumName<int> kAxisChoices[] = {{0, "x"}, {1, "y"}, {2, "z"}}; // a slab's axis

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
            r.fail(key, std::string("hi.") + kAxisNames[a] + " = " + formatNumber(d.hi[a]) +
                            " is not above lo." + kAxisNames[a] + " = " + formatNumber(d.lo[a]) +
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
                std::string(a == 0 ? "" : ", ") + "d" + kAxisNames[a] + " = " + formatNumber(h[a]);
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
        r.fail("velocity", std::string("the ") + kAxisNames[axis] +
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
                                      "; periodic must be set on both faces of the " +
                                      kAxisNames[a] + " axis");
        }
    }
}

void checkBoxCorners(NodeReader& r, const ShapeConfig& s, int dim) {
    for (int a = 0; a < dim; ++a) {
        if (!(s.hi[a] > s.lo[a])) {
            r.fail("hi", std::string("hi.") + kAxisNames[a] + " = " + formatNumber(s.hi[a]) +
                             " is not above lo." + kAxisNames[a] + " = " + formatNumber(s.lo[a]) +
                             "; need hi > lo on every axis");
        }
    }
}

void readShapeOfKind(NodeReader& r, ShapeConfig& s, int dim);

void readShape(NodeReader& r, ShapeConfig& s, int dim) {
    r.requireEnum("type", s.kind, kShapeKindNames);
    if (r.recording()) {
        // The keys of every type, each marked with the types that take it.
        for (const EnumName<ShapeKind>& choice : kShapeKindNames) {
            r.recordOnlyWhen("type", choice.name);
            ShapeConfig variant;
            variant.kind = choice.value;
            readShapeOfKind(r, variant, dim);
        }
        return;
    }
    readShapeOfKind(r, s, dim);
}

// The keys that s.kind takes (its type is read).
void readShapeOfKind(NodeReader& r, ShapeConfig& s, int dim) {
    auto needDimension = [&](int want, const char* alternative) {
        if (dim != want && !r.recording()) {
            r.fail("type", std::string(enumName(kShapeKindNames, s.kind)) + " needs dimension " +
                               std::to_string(want) + " but dimension is " + std::to_string(dim) +
                               "; use " + alternative);
        }
    };
    switch (s.kind) {
    case ShapeKind::Circle:
    case ShapeKind::Sphere:
        if (s.kind == ShapeKind::Circle) {
            needDimension(2, "sphere in 3D");
        } else {
            needDimension(3, "circle in 2D");
        }
        r.requireVector("center", s.center, dim, 0.0);
        r.require("radius", s.radius, Range::greaterThan(0.0));
        r.finish();
        break;
    case ShapeKind::Rectangle:
    case ShapeKind::Box:
        if (s.kind == ShapeKind::Rectangle) {
            needDimension(2, "box in 3D");
        } else {
            needDimension(3, "rectangle in 2D");
        }
        r.requireVector("lo", s.lo, dim, 0.0);
        r.requireVector("hi", s.hi, dim, 0.0);
        r.finish();
        if (!r.recording()) {
            checkBoxCorners(r, s, dim);
        }
        break;
    case ShapeKind::Slab:
        r.requireEnum("axis", s.axis, kAxisChoices);
        if (dim == 2 && s.axis == 2) {
            r.fail("axis", "z is not allowed when dimension is 2; allowed: x, y");
        }
        r.require("from", s.from);
        r.require("to", s.to);
        r.finish();
        if (!r.recording() && !(s.to > s.from)) {
            r.fail("to", "to = " + formatNumber(s.to) +
                             " is not above from = " + formatNumber(s.from) + "; need from < to");
        }
        break;
    case ShapeKind::Union:
    case ShapeKind::Difference: {
        const std::string expected = "expected a list of at least 2 shapes";
        const YAML::Node of = r.requireValue("of", expected);
        if (r.recording()) {
            // Each entry is a shape: the keys above, not repeated below "of".
            break;
        }
        if (!of.IsSequence() || of.size() < 2) {
            r.fail("of", "got " + describeNode(of) + "; " + expected);
        }
        r.finish();
        std::size_t i = 0;
        for (const YAML::Node& part : of) {
            NodeReader pr(r.source(), part, r.pathOf("of") + "." + std::to_string(i), part.Mark());
            s.parts.emplace_back();
            readShape(pr, s.parts.back(), dim);
            ++i;
        }
        break;
    }
    }
}

void readMaterial(NodeReader& r, MaterialConfig& m) {
    r.get("density", m.density, Range::greaterThan(0.0));
    r.require("shear_modulus", m.shearModulus, Range::greaterThan(0.0));
    r.get("viscosity", m.viscosity, Range::atLeast(0.0));
    r.finish();
}

// solids[].pack: the body is repeated `count` times (or as many as give
// `volume_fraction` of the region), its centre replaced by packCentres().
std::optional<PackRequest> readPack(NodeReader& solid, const SolidConfig& s, const CaseConfig& c) {
    std::optional<NodeReader> pack = solid.section("pack");
    if (!pack) {
        return std::nullopt;
    }
    const int dim = c.domain.dimension;
    PackRequest q;
    q.dimension = dim;
    pack->getEnum("arrangement", q.arrangement, kPackArrangementNames);
    std::array<double, 3> lo = c.domain.lo, hi = c.domain.hi;
    if (std::optional<NodeReader> region = pack->section("region")) {
        region->requireVector("lo", lo, dim, 0.0);
        region->requireVector("hi", hi, dim, 0.0);
        region->finish();
    }
    const bool byCount = pack->get("count", q.count, Range::closed(1, 100000));
    double fraction = 0.0;
    const bool byFraction = pack->get("volume_fraction", fraction, Range::openClosed(0.0, 0.9));
    double gapCells = 2.0; // the smallest gap the case checks call resolved
    pack->get("min_gap", gapCells, Range::atLeast(0.0));
    long long seed = 1;
    pack->get("seed", seed, Range::atLeast(0));
    if (pack->recording()) {
        pack->finish();
        return std::nullopt;
    }
    if (s.shape.kind != ShapeKind::Circle && s.shape.kind != ShapeKind::Sphere) {
        solid.fail("pack", "packs circles (2D) or spheres (3D) only; the shape is a " +
                               std::string(enumName(kShapeKindNames, s.shape.kind)));
    }
    if (byCount == byFraction) {
        pack->fail(byCount ? "volume_fraction" : "count",
                   "give exactly one of count and volume_fraction");
    }
    for (int a = 0; a < dim; ++a) {
        q.lo[a] = lo[static_cast<std::size_t>(a)];
        q.hi[a] = hi[static_cast<std::size_t>(a)];
        if (!(q.lo[a] < q.hi[a])) {
            pack->fail("region", "lo must be below hi in every direction");
        }
    }
    q.radius = s.shape.radius;
    q.minGap = gapCells * c.dx();
    q.seed = static_cast<std::uint64_t>(seed);
    if (byFraction) {
        double region = 1.0;
        for (int a = 0; a < dim; ++a) {
            region *= q.hi[a] - q.lo[a];
        }
        const double body =
            dim == 2 ? M_PI * q.radius * q.radius : 4.0 / 3.0 * M_PI * std::pow(q.radius, 3);
        q.count = std::max(1, static_cast<int>(std::lround(fraction * region / body)));
    }
    pack->finish();
    return q;
}

void readSolid(NodeReader& r, SolidConfig& s, int dim) {
    r.get("name", s.name);
    NodeReader shape = r.requireSection("shape");
    readShape(shape, s.shape, dim);
    NodeReader material = r.requireSection("material");
    readMaterial(material, s.material);

    const Range ppcRange = Range::closed(1, 8);
    const YAML::Node ppc = r.value("particles_per_cell");
    if (ppc.IsDefined() && ppc.IsScalar()) {
        // A single number means the same count in every direction.
        int n = static_cast<int>(
            readInteger(r.source(), ppc, r.pathOf("particles_per_cell"), ppcRange));
        s.particlesPerCell = {n, n, dim == 2 ? 1 : n};
    } else {
        r.getVector("particles_per_cell", s.particlesPerCell, dim, 1, ppcRange);
    }
    r.getVector("velocity", s.velocity, dim, 0.0);
}

SolidConfig defaultSolid(int index, int dim) {
    SolidConfig s;
    s.particlesPerCell = {2, 2, dim == 2 ? 1 : 2};
    s.name = "solid" + std::to_string(index);
    return s;
}

void readSolids(NodeReader& root, CaseConfig& c) {
    if (root.recording()) {
        // One placeholder entry stands for every solid.
        NodeReader r = root.recordPlaceholder("solids[]", "list of maps", "");
        SolidConfig s = defaultSolid(0, c.domain.dimension);
        s.name = "solid<index>";
        readSolid(r, s, c.domain.dimension);
        readPack(r, s, c);
        r.finish();
        return;
    }
    const YAML::Node list = root.value("solids");
    if (!list.IsDefined() || list.IsNull()) {
        return;
    }
    if (!list.IsSequence()) {
        root.fail("solids", "got " + describeNode(list) +
                                "; expected a list of solids (each a map with shape, "
                                "material, ...)");
    }
    std::size_t i = 0;
    for (const YAML::Node& item : list) {
        NodeReader r(root.source(), item, "solids." + std::to_string(i), item.Mark());
        SolidConfig s = defaultSolid(static_cast<int>(i), c.domain.dimension);
        readSolid(r, s, c.domain.dimension);
        std::vector<SolidConfig> bodies;
        if (const std::optional<PackRequest> pack = readPack(r, s, c)) {
            std::vector<Vec3> centres;
            try {
                centres = packCentres(*pack);
            } catch (const InputError& e) {
                r.fail("pack", e.what());
            }
            for (std::size_t n = 0; n < centres.size(); ++n) {
                SolidConfig body = s;
                body.name = s.name + std::to_string(n);
                for (int a = 0; a < c.domain.dimension; ++a) {
                    body.shape.center[static_cast<std::size_t>(a)] = centres[n][a];
                }
                bodies.push_back(std::move(body));
            }
        } else {
            bodies.push_back(std::move(s));
        }
        r.finish();
        for (SolidConfig& body : bodies) {
            for (std::size_t j = 0; j < c.solids.size(); ++j) {
                if (c.solids[j].name == body.name) {
                    // Names label output and monitors, so two solids must not share one.
                    std::string key = r.has("name") ? "name" : "shape";
                    r.fail(key, "duplicate solid name '" + body.name + "' (also solids." +
                                    std::to_string(j) + "); give every solid a unique name");
                }
            }
            c.solids.push_back(std::move(body));
        }
        ++i;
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

// ---- overrides --------------------------------------------------------------

std::string trim(const std::string& s) {
    std::size_t b = s.find_first_not_of(" \t");
    if (b == std::string::npos) {
        return {};
    }
    std::size_t e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> splitPath(const std::string& path, const std::string& original) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        std::size_t dot = path.find('.', start);
        std::string part =
            path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (part.empty()) {
            throw InputError("--set '" + original + "': empty name in key path '" + path +
                             "'; expected key.path=value, e.g. --set fluid.viscosity=0.01");
        }
        parts.push_back(part);
        if (dot == std::string::npos) {
            return parts;
        }
        start = dot + 1;
    }
}

bool isIndex(const std::string& s) {
    return !s.empty() && s.size() < 10 &&
           std::all_of(s.begin(), s.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; });
}

YAML::Node parseOverrideValue(const Override& o) {
    if (const std::optional<YamlTextProblem> p = findYamlTextProblem(o.value)) {
        throw InputError("--set '" + o.path + "=" + o.value + "': line " +
                         std::to_string(p->mark.line + 1) + " of the value: " + p->message);
    }
    try {
        return YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
        throw InputError("--set '" + o.path + "=" + o.value + "': the value is not valid YAML (" +
                         e.msg +
                         "); write numbers, true/false, quoted strings or lists like [1, 2]");
    }
}

void applyOverride(const YamlSource& src, YAML::Node& root, const Override& o) {
    const std::vector<std::string> parts = splitPath(o.path, o.path + "=" + o.value);
    // Marks are dropped so that messages about this value name the --set.
    const YAML::Node value = copyWithoutMarks(parseOverrideValue(o));

    YAML::Node cur;
    cur.reset(root);
    std::string walked;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const std::string& part = parts[i];
        const std::string here = walked.empty() ? part : walked + "." + part;
        const bool last = i + 1 == parts.size();
        YAML::Node next;
        if (cur.IsSequence()) {
            if (!isIndex(part)) {
                src.fail(YAML::Mark::null_mark(), here,
                         "'" + part + "' is not an index; " + walked + " is a list, use 0, 1, ...");
            }
            std::size_t index = std::stoul(part);
            if (index >= cur.size()) {
                const std::size_t n = cur.size();
                const std::string valid = n == 0   ? "no entries"
                                          : n == 1 ? "1 entry (index 0)"
                                                   : std::to_string(n) + " entries (indices 0 to " +
                                                         std::to_string(n - 1) + ")";
                src.fail(YAML::Mark::null_mark(), here,
                         "index " + part + " is out of range; " + walked + " has " + valid);
            }
            if (last) {
                cur[index] = value;
                return;
            }
            next.reset(cur[index]);
        } else if (cur.IsMap() || cur.IsNull() || !cur.IsDefined()) {
            if (last) {
                if (value.IsNull()) {
                    // A null value removes the key, so that e.g. dt can be swapped for cfl.
                    cur.remove(part);
                } else {
                    cur[part] = value;
                }
                return;
            }
            next.reset(cur[part]);
            if (!next.IsDefined() || next.IsNull()) {
                if (isIndex(parts[i + 1])) {
                    // An index into a list that is not there: nothing to override.
                    src.fail(YAML::Mark::null_mark(), here + "." + parts[i + 1],
                             "index " + parts[i + 1] + " is out of range; " + here +
                                 " has no entries");
                }
                cur[part] = YAML::Node(YAML::NodeType::Map);
                next.reset(cur[part]);
            }
        } else {
            src.fail(YAML::Mark::null_mark(), here,
                     walked + " is a single value, not a map; cannot set '" + part + "' inside it");
        }
        cur.reset(next);
        walked = here;
    }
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

Override parseOverride(const std::string& keyEqualsValue) {
    const std::size_t eq = keyEqualsValue.find('=');
    if (eq == std::string::npos) {
        throw InputError(
            "--set '" + keyEqualsValue +
            "': missing '='; expected key.path=value, e.g. --set fluid.viscosity=0.01");
    }
    Override o;
    o.path = trim(keyEqualsValue.substr(0, eq));
    o.value = keyEqualsValue.substr(eq + 1);
    if (o.path.empty()) {
        throw InputError("--set '" + keyEqualsValue +
                         "': the key path before '=' is empty; expected key.path=value, e.g. --set "
                         "fluid.viscosity=0.01");
    }
    splitPath(o.path, keyEqualsValue);
    parseOverrideValue(o);
    return o;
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

// ---- emitting ---------------------------------------------------------------

namespace {

void emitNumber(YAML::Emitter& e, double v) {
    // Shortest exact text: reads back to the same double, and stays readable.
    e << formatNumber(v);
}

template <class T> void emitVector(YAML::Emitter& e, const std::array<T, 3>& v, int dim) {
    e << YAML::Flow << YAML::BeginSeq;
    for (int a = 0; a < dim; ++a) {
        if constexpr (std::is_same_v<T, double>) {
            emitNumber(e, v[a]);
        } else {
            e << v[a];
        }
    }
    e << YAML::EndSeq;
}

void emitShape(YAML::Emitter& e, const ShapeConfig& s, int dim) {
    e << YAML::BeginMap;
    e << YAML::Key << "type" << YAML::Value << enumName(kShapeKindNames, s.kind);
    switch (s.kind) {
    case ShapeKind::Circle:
    case ShapeKind::Sphere:
        e << YAML::Key << "center" << YAML::Value;
        emitVector(e, s.center, dim);
        e << YAML::Key << "radius" << YAML::Value;
        emitNumber(e, s.radius);
        break;
    case ShapeKind::Rectangle:
    case ShapeKind::Box:
        e << YAML::Key << "lo" << YAML::Value;
        emitVector(e, s.lo, dim);
        e << YAML::Key << "hi" << YAML::Value;
        emitVector(e, s.hi, dim);
        break;
    case ShapeKind::Slab:
        e << YAML::Key << "axis" << YAML::Value << kAxisNames[std::clamp(s.axis, 0, 2)];
        e << YAML::Key << "from" << YAML::Value;
        emitNumber(e, s.from);
        e << YAML::Key << "to" << YAML::Value;
        emitNumber(e, s.to);
        break;
    case ShapeKind::Union:
    case ShapeKind::Difference:
        e << YAML::Key << "of" << YAML::Value << YAML::BeginSeq;
        for (const ShapeConfig& p : s.parts) {
            emitShape(e, p, dim);
        }
        e << YAML::EndSeq;
        break;
    }
    e << YAML::EndMap;
}

} // namespace

std::string toYaml(const CaseConfig& c) {
    const int dim = c.domain.dimension;
    YAML::Emitter e;
    e << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << c.name;

    e << YAML::Key << "domain" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "dimension" << YAML::Value << dim;
    e << YAML::Key << "lo" << YAML::Value;
    emitVector(e, c.domain.lo, dim);
    e << YAML::Key << "hi" << YAML::Value;
    emitVector(e, c.domain.hi, dim);
    e << YAML::EndMap;

    e << YAML::Key << "mesh" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "cubes" << YAML::Value;
    emitVector(e, c.mesh.cubes, dim);
    e << YAML::Key << "cells_per_cube" << YAML::Value << c.mesh.cellsPerCube;
    e << YAML::EndMap;

    e << YAML::Key << "fluid" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "density" << YAML::Value;
    emitNumber(e, c.fluid.density);
    e << YAML::Key << "viscosity" << YAML::Value;
    emitNumber(e, c.fluid.viscosity);
    e << YAML::Key << "gravity" << YAML::Value;
    emitVector(e, c.fluid.gravity, dim);
    e << YAML::Key << "viscous_time_integration" << YAML::Value
      << enumName(kViscousIntegrationNames, c.fluid.viscousIntegration);
    e << YAML::Key << "viscous_tolerance" << YAML::Value;
    emitNumber(e, c.fluid.viscousTolerance);
    e << YAML::EndMap;

    e << YAML::Key << "boundary" << YAML::Value << YAML::BeginMap;
    for (int f = 0; f < 2 * dim; ++f) {
        const FaceConfig& face = c.boundary.faces[f];
        e << YAML::Key << faceName(f) << YAML::Value << YAML::Flow << YAML::BeginMap;
        e << YAML::Key << "type" << YAML::Value << faceTypeName(face.type);
        if (face.type == FaceType::Wall || face.type == FaceType::Inflow) {
            e << YAML::Key << "velocity" << YAML::Value;
            emitVector(e, face.velocity, dim);
            if (face.exactProfile) {
                e << YAML::Key << "profile" << YAML::Value << "exact";
            }
            if (face.oscillation > 0.0) {
                e << YAML::Key << "oscillation" << YAML::Value;
                emitNumber(e, face.oscillation);
            }
        }
        e << YAML::EndMap;
    }
    e << YAML::EndMap;

    e << YAML::Key << "solids" << YAML::Value;
    if (c.solids.empty()) {
        e << YAML::Flow;
    }
    e << YAML::BeginSeq;
    for (const SolidConfig& s : c.solids) {
        e << YAML::BeginMap;
        e << YAML::Key << "name" << YAML::Value << s.name;
        e << YAML::Key << "shape" << YAML::Value;
        emitShape(e, s.shape, dim);
        e << YAML::Key << "material" << YAML::Value << YAML::BeginMap;
        e << YAML::Key << "density" << YAML::Value;
        emitNumber(e, s.material.density);
        e << YAML::Key << "shear_modulus" << YAML::Value;
        emitNumber(e, s.material.shearModulus);
        e << YAML::Key << "viscosity" << YAML::Value;
        emitNumber(e, s.material.viscosity);
        e << YAML::EndMap;
        e << YAML::Key << "particles_per_cell" << YAML::Value;
        emitVector(e, s.particlesPerCell, dim);
        e << YAML::Key << "velocity" << YAML::Value;
        emitVector(e, s.velocity, dim);
        e << YAML::EndMap;
    }
    e << YAML::EndSeq;

    e << YAML::Key << "time" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "end" << YAML::Value;
    emitNumber(e, c.time.end);
    if (c.time.mode == TimeStepMode::Fixed) {
        e << YAML::Key << "dt" << YAML::Value;
        emitNumber(e, c.time.dt);
    } else {
        e << YAML::Key << "cfl" << YAML::Value;
        emitNumber(e, c.time.cfl);
        e << YAML::Key << "max_dt" << YAML::Value;
        emitNumber(e, c.time.maxDt);
    }
    e << YAML::Key << "max_steps" << YAML::Value << c.time.maxSteps;
    e << YAML::Key << "walltime_limit" << YAML::Value;
    emitNumber(e, c.time.walltimeLimit);
    e << YAML::EndMap;

    e << YAML::Key << "solid_model" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "particle_velocity" << YAML::Value
      << enumName(kParticleVelocityNames, c.solidModel.particleVelocity);
    e << YAML::Key << "artificial_viscosity" << YAML::Value;
    emitNumber(e, c.solidModel.artificialViscosity);
    e << YAML::Key << "volume_fraction_kernel" << YAML::Value
      << enumName(kVolumeFractionKernelNames, c.solidModel.volumeFractionKernel);
    e << YAML::Key << "stress_transfer" << YAML::Value
      << enumName(kStressTransferNames, c.solidModel.stressTransfer);
    e << YAML::Key << "deformation" << YAML::Value
      << enumName(kDeformationModelNames, c.solidModel.deformation);
    e << YAML::Key << "edge_differences" << YAML::Value
      << enumName(kEdgeDifferencesNames, c.solidModel.edgeDifferences);
    e << YAML::EndMap;

    if (c.contact.enabled) {
        e << YAML::Key << "contact" << YAML::Value << YAML::BeginMap;
        e << YAML::Key << "range" << YAML::Value;
        emitNumber(e, c.contact.range);
        e << YAML::Key << "stiffness" << YAML::Value;
        emitNumber(e, c.contact.stiffness);
        e << YAML::Key << "walls" << YAML::Value << enumName(kWallContactNames, c.contact.walls);
        e << YAML::EndMap;
    }

    e << YAML::Key << "initial" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "velocity" << YAML::Value
      << enumName(kInitialVelocityNames, c.initial.velocity);
    e << YAML::Key << "amplitude" << YAML::Value;
    emitNumber(e, c.initial.amplitude);
    e << YAML::Key << "wavenumber" << YAML::Value;
    emitNumber(e, c.initial.wavenumber);
    e << YAML::EndMap;

    e << YAML::Key << "poisson" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "solver" << YAML::Value
      << enumName(kPoissonSolverKindNames, c.poisson.solver);
    e << YAML::Key << "tolerance" << YAML::Value;
    emitNumber(e, c.poisson.tolerance);
    e << YAML::Key << "max_iterations" << YAML::Value << c.poisson.maxIterations;
    e << YAML::Key << "sor_omega" << YAML::Value;
    emitNumber(e, c.poisson.sorOmega);
    e << YAML::Key << "multigrid_sweeps" << YAML::Value << c.poisson.multigridSweeps;
    e << YAML::Key << "multigrid_omega" << YAML::Value;
    emitNumber(e, c.poisson.multigridOmega);
    e << YAML::EndMap;

    e << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "directory" << YAML::Value << c.output.directory;
    e << YAML::Key << "every_steps" << YAML::Value << c.output.everySteps;
    e << YAML::Key << "every_time" << YAML::Value;
    emitNumber(e, c.output.everyTime);
    e << YAML::Key << "fields" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const std::string& f : c.output.fields) {
        e << f;
    }
    e << YAML::EndSeq;
    e << YAML::Key << "overwrite" << YAML::Value << c.output.overwrite;
    e << YAML::EndMap;

    e << YAML::Key << "checkpoint" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "every_steps" << YAML::Value << c.checkpoint.everySteps;
    e << YAML::Key << "every_time" << YAML::Value;
    emitNumber(e, c.checkpoint.everyTime);
    e << YAML::Key << "every_minutes" << YAML::Value;
    emitNumber(e, c.checkpoint.everyMinutes);
    e << YAML::Key << "keep" << YAML::Value << c.checkpoint.keep;
    e << YAML::EndMap;

    e << YAML::Key << "monitors" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "every_steps" << YAML::Value << c.monitors.everySteps;
    e << YAML::Key << "progress_every" << YAML::Value << c.monitors.progressEvery;
    e << YAML::Key << "stress_roughness" << YAML::Value << c.monitors.stressRoughness;
    e << YAML::EndMap;

    e << YAML::Key << "partition" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "rebalance_every" << YAML::Value << c.partition.rebalanceEvery;
    e << YAML::Key << "rebalance_threshold" << YAML::Value;
    emitNumber(e, c.partition.rebalanceThreshold);
    e << YAML::EndMap;

    e << YAML::EndMap;
    return std::string(e.c_str()) + "\n";
}

namespace {

void collectDifferences(const YAML::Node& a, const YAML::Node& b, const std::string& path,
                        std::vector<std::string>& out) {
    const std::string prefix = path.empty() ? "" : path + ".";
    if (a.IsMap() && b.IsMap()) {
        for (const auto& entry : a) {
            const std::string key = entry.first.as<std::string>();
            collectDifferences(entry.second, b[key], prefix + key, out);
        }
        for (const auto& entry : b) {
            const std::string key = entry.first.as<std::string>();
            if (!a[key]) {
                out.push_back(prefix + key);
            }
        }
    } else if (a.IsSequence() && b.IsSequence() && a.size() == b.size()) {
        for (std::size_t n = 0; n < a.size(); ++n) {
            collectDifferences(a[n], b[n], prefix + std::to_string(n), out);
        }
    } else if (YAML::Dump(a) != YAML::Dump(b)) {
        out.push_back(path);
    }
}

} // namespace

std::vector<std::string> differingKeys(const CaseConfig& a, const CaseConfig& b) {
    std::vector<std::string> out;
    collectDifferences(YAML::Load(toYaml(a)), YAML::Load(toYaml(b)), "", out);
    return out;
}

} // namespace cubefsi
