// The solids section of a case: each body's shape, material, seeding and
// packing (readSolids); the other sections are read in CaseConfig.cpp.
#include "io/CaseSolids.hpp"

#include "core/base/Error.hpp"
#include "core/state/BodyPacking.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace cubefsi {

namespace {

void checkBoxCorners(NodeReader& r, const ShapeConfig& s, int dim) {
    for (int a = 0; a < dim; ++a) {
        if (!(s.hi[a] > s.lo[a])) {
            r.fail("hi", std::string("hi.") + axisName(a) + " = " + formatNumber(s.hi[a]) +
                             " is not above lo." + axisName(a) + " = " + formatNumber(s.lo[a]) +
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
        r.requireEnum("axis", s.axis, kAxisNames);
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

} // namespace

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

} // namespace cubefsi
