#include "io/CaseChecks.hpp"

#include "core/TimeStepControl.hpp"
#include "core/state/SolidSeeding.hpp"
#include "io/CaseConfig.hpp"
#include "particles/ShapeGeometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cubefsi {

namespace {

// Fails at the key of a dotted path below `root` ("solids.1.shape",
// "boundary.y_hi.velocity"), located like every other parse error.
[[noreturn]] void failAt(NodeReader& root, const std::string& path, const std::string& message) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
        parts.push_back(path.substr(start, dot - start));
        start = dot + 1;
    }
    parts.push_back(path.substr(start));
    if (parts.size() == 1) {
        root.fail(parts[0], message);
    }
    YAML::Node node = root.value(parts[0]);
    YAML::Mark mark = root.markOf(parts[0]);
    std::string walked = parts[0];
    for (std::size_t i = 1; i + 1 < parts.size(); ++i) {
        const YAML::Node parent = node;
        const YAML::Node child =
            parent.IsSequence() ? parent[std::stoul(parts[i])] : parent[parts[i]];
        if (child.IsDefined() && !child.Mark().is_null()) {
            mark = child.Mark();
        }
        node.reset(child);
        walked += "." + parts[i];
    }
    const NodeReader at(root.source(), node, walked, mark);
    at.fail(parts.back(), message);
}

// Computed values, to 4 significant digits (given values use formatNumber).
std::string approx(double value) {
    std::ostringstream s;
    s.precision(4);
    s << value;
    return s.str();
}

std::string point(const std::array<double, 3>& x, int dim) {
    std::string s = "(";
    for (int a = 0; a < dim; ++a) {
        s += (a ? ", " : "") + formatNumber(x[static_cast<std::size_t>(a)]);
    }
    return s + ")";
}

std::string intervals(const std::array<double, 3>& lo, const std::array<double, 3>& hi, int dim) {
    std::string s;
    for (int a = 0; a < dim; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        s += (a ? " x [" : "[") + formatNumber(lo[ua]) + ", " + formatNumber(hi[ua]) + "]";
    }
    return s;
}

std::string describeShape(const ShapeConfig& s, int dim) {
    switch (s.kind) {
    case ShapeKind::Circle:
    case ShapeKind::Sphere:
        return std::string(enumName(kShapeKindNames, s.kind)) + " at " + point(s.center, dim) +
               ", radius " + formatNumber(s.radius);
    case ShapeKind::Rectangle:
    case ShapeKind::Box:
        return std::string(s.kind == ShapeKind::Rectangle ? "rectangle " : "box ") +
               intervals(s.lo, s.hi, dim);
    case ShapeKind::Slab:
        return "slab " + formatNumber(s.from) + " <= " + axisName(std::clamp(s.axis, 0, 2)) +
               " <= " + formatNumber(s.to);
    case ShapeKind::Union:
        return "union of " + std::to_string(s.parts.size()) + " shapes";
    case ShapeKind::Difference:
        return "difference of " + std::to_string(s.parts.size()) + " shapes";
    }
    return "shape";
}

// "solid 1 'b' (circle at (2, 2), radius 0.2)"
std::string describeSolid(const CaseConfig& c, std::size_t i) {
    return "solid " + std::to_string(i) + " '" + c.solids[i].name + "' (" +
           describeShape(c.solids[i].shape, c.domain.dimension) + ")";
}

// The shapes of a case and where they live.
struct SolidScene {
    int dim;
    double h;
    Region domain;
    Sampling sampling;
    std::vector<Shape> shapes;
};

SolidScene sceneOf(const CaseConfig& c) {
    SolidScene s;
    s.dim = c.domain.dimension;
    s.h = c.dx();
    const auto v = [](const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); };
    s.domain = {v(c.domain.lo), v(c.domain.hi)};
    // Samples (only where a difference or union decides) four to a cell
    // edge, finer than the particles of up to 4 per cell, within the domain
    // widened by its own size on every side.
    const Vec3 size = s.domain.hi - s.domain.lo;
    s.sampling = {{s.domain.lo - size, s.domain.hi + size}, s.h / 4.0};
    for (const SolidConfig& solid : c.solids) {
        s.shapes.push_back(shapeFromConfig(solid.shape));
    }
    return s;
}

// The half-space beyond face f of the domain.
Region beyond(const SolidScene& s, int f) {
    const double inf = std::numeric_limits<double>::infinity();
    Region r{Vec3::Constant(-inf), Vec3::Constant(inf)};
    const int a = f / 2;
    if (f % 2 == 0) {
        r.hi[a] = s.domain.lo[a];
    } else {
        r.lo[a] = s.domain.hi[a];
    }
    return r;
}

std::string domainText(const CaseConfig& c) {
    return intervals(c.domain.lo, c.domain.hi, c.domain.dimension);
}

} // namespace

void checkSolidGeometry(NodeReader& root, const CaseConfig& c) {
    if (c.solids.empty()) {
        return;
    }
    const SolidScene s = sceneOf(c);
    for (std::size_t i = 0; i < c.solids.size(); ++i) {
        const std::string key = "solids." + std::to_string(i) + ".shape";
        const Shape& shape = s.shapes[i];
        if (!intersects(shape, s.domain, s.dim, s.sampling)) {
            failAt(root, key,
                   describeSolid(c, i) + " lies entirely outside the domain " + domainText(c) +
                       "; every body must lie inside the domain");
        }
        if (covers(shape, s.domain, s.dim, s.sampling)) {
            failAt(root, key,
                   describeSolid(c, i) + " covers the whole domain " + domainText(c) +
                       ", which leaves no fluid; a body must leave fluid around it");
        }
        for (int a = 0; a < s.dim; ++a) {
            const auto ua = static_cast<std::size_t>(a);
            if (c.boundary.periodic(a)) {
                if (!spansOrStaysInside(shape, a, c.domain.lo[ua], c.domain.hi[ua])) {
                    failAt(root, key,
                           describeSolid(c, i) + " crosses the periodic boundary in " +
                               axisName(a) + " (" + formatNumber(c.domain.lo[ua]) + " or " +
                               formatNumber(c.domain.hi[ua]) +
                               "); bodies are seeded without wrapping around a periodic boundary, "
                               "so a body "
                               "must stay inside the period or span it whole (a slab or a box as "
                               "wide as the "
                               "domain)");
                }
                continue;
            }
            for (int f = 2 * a; f < 2 * a + 2; ++f) {
                if (intersects(shape, beyond(s, f), s.dim, s.sampling)) {
                    const double wall = f % 2 == 0 ? c.domain.lo[ua] : c.domain.hi[ua];
                    failAt(root, key,
                           describeSolid(c, i) + " reaches through the " +
                               faceTypeName(c.boundary.faces[f].type) + " face " + faceName(f) +
                               " (" + axisName(a) + " = " + formatNumber(wall) +
                               "): part of it lies outside the domain " + domainText(c) +
                               "; a body must lie inside the domain (only a periodic boundary may "
                               "cut it)");
                }
            }
        }
    }
    for (std::size_t j = 1; j < c.solids.size(); ++j) {
        for (std::size_t i = 0; i < j; ++i) {
            if (overlap(s.shapes[i], s.shapes[j], s.domain, s.dim, s.sampling)) {
                failAt(root, "solids." + std::to_string(j) + ".shape",
                       describeSolid(c, j) + " overlaps " + describeSolid(c, i) + " (solids." +
                           std::to_string(i) +
                           "); bodies must not overlap: a cell holds one body's reference map");
            }
        }
    }
}

std::vector<std::string> solidGeometryWarnings(const CaseConfig& c) {
    std::vector<std::string> out;
    if (c.solids.empty()) {
        return out;
    }
    const SolidScene s = sceneOf(c);
    const double near = 2.0 * s.h;
    const std::string why =
        " (less than 2 cells, 2 h = " + approx(near) +
        "): the gap is not resolved (the particles' kernels and the extension of F reach 2 cells)";
    for (std::size_t i = 0; i < c.solids.size(); ++i) {
        for (int f = 0; f < 2 * s.dim; ++f) {
            if (c.boundary.periodic(f / 2)) {
                continue;
            }
            const Region wall = beyond(s, f);
            const double distance =
                gap(s.shapes[i], Shape::box(wall.lo, wall.hi), s.dim, s.sampling);
            if (distance < near) {
                out.push_back("solids." + std::to_string(i) + ": " + describeSolid(c, i) + " is " +
                              approx(distance) + " from the " +
                              faceTypeName(c.boundary.faces[f].type) + " face " + faceName(f) +
                              why);
            }
        }
    }
    for (std::size_t j = 1; j < c.solids.size(); ++j) {
        for (std::size_t i = 0; i < j; ++i) {
            const double distance = gap(s.shapes[i], s.shapes[j], s.dim, s.sampling);
            if (distance < near) {
                out.push_back("solids." + std::to_string(j) + ": " + describeSolid(c, j) + " is " +
                              approx(distance) + " from " + describeSolid(c, i) + why);
            }
        }
    }
    return out;
}

void checkTimeStep(NodeReader& root, const CaseConfig& c) {
    const InitialTimeStepLimits init = initialTimeStepLimits(c);
    const TimeConfig& t = c.time;
    const double h = c.dx();

    // The limits of the initial state, each with the parameter behind it.
    struct Limit {
        double value;
        std::string kind;  // what the limit is
        std::string what;  // the quantity that sets it ("the speed", "mu / rho")
        double causeValue; // its value; the limit is inversely proportional to it
        std::string cause; // where it comes from, as text
        std::string key;   // the key to change
    };
    std::vector<Limit> limits;
    if (init.limits.advective > 0.0) {
        const std::string key =
            init.speedFace >= 0 ? std::string("boundary.") + faceName(init.speedFace) + ".velocity"
                                : "initial.amplitude";
        limits.push_back({init.limits.advective, "advective limit h / max sum|u_a|", "the speed",
                          init.speed,
                          "a speed of " + approx(init.speed) +
                              (init.speedFace >= 0 ? std::string(" on ") + faceName(init.speedFace)
                                                   : std::string(" in the initial velocity")),
                          key});
    }
    // A ratio is named by whichever of its terms is further from 1.
    auto fartherFromOne = [](double a, const std::string& keyA, double b, const std::string& keyB) {
        return std::abs(std::log10(a)) >= std::abs(std::log10(b)) ? keyA : keyB;
    };
    std::string nuKey =
        fartherFromOne(c.fluid.viscosity, "fluid.viscosity", c.fluid.density, "fluid.density");
    std::string nuText = "mu / rho = " + approx(init.nu) + " of the fluid";
    if (init.nuSolid >= 0) {
        const auto b = static_cast<std::size_t>(init.nuSolid);
        const MaterialConfig& m = c.solids[b].material;
        const std::string prefix = "solids." + std::to_string(b) + ".material.";
        const double damping = init.nu * m.density - m.viscosity;
        const std::string muKey =
            m.viscosity >= damping ? prefix + "viscosity" : prefix + "shear_modulus";
        nuKey = fartherFromOne(m.viscosity >= damping ? m.viscosity : m.shearModulus, muKey,
                               m.density, prefix + "density");
        nuText = "mu / rho = " + approx(init.nu) + " of " + describeSolid(c, b) +
                 " (mu with the artificial damping)";
    }
    if (init.limits.viscous > 0.0) {
        limits.push_back({init.limits.viscous, "explicit viscous limit h^2 / (4 (d+1) mu / rho)",
                          "mu / rho", init.nu, nuText, nuKey});
    }
    if (init.limits.elastic > 0.0) {
        const auto b = static_cast<std::size_t>(init.waveSolid);
        const MaterialConfig& m = c.solids[b].material;
        const std::string prefix = "solids." + std::to_string(b) + ".material.";
        limits.push_back({init.limits.elastic, "elastic limit h / sqrt(G / rho_s)",
                          "sqrt(G / rho_s)", init.waveSpeed,
                          "a wave speed sqrt(G / rho_s) = " + approx(init.waveSpeed) + " of " +
                              describeSolid(c, b),
                          fartherFromOne(m.shearModulus, prefix + "shear_modulus", m.density,
                                         prefix + "density")});
    }
    const Limit* binding = nullptr;
    for (const Limit& l : limits) {
        if (binding == nullptr || l.value < binding->value) {
            binding = &l;
        }
    }

    // The first step, as nextTimeStep takes it.
    double dt = t.dt;
    if (t.mode == TimeStepMode::Cfl) {
        dt = binding ? t.cfl * binding->value : std::numeric_limits<double>::infinity();
        if (t.maxDt > 0.0) {
            dt = std::min(dt, t.maxDt);
        }
        if (!std::isfinite(dt)) {
            dt = t.end;
        }
    }
    const std::string hText = "h = " + approx(h);

    if (t.mode == TimeStepMode::Fixed && binding && t.dt > binding->value * (1.0 + 1e-9)) {
        // The cfl rule with cfl = 1: a fixed step above it is unstable from
        // the first step on (checkHealth would stop the run only once the
        // velocity has grown, if at all).
        failAt(root, "time.dt",
               "dt = " + formatNumber(t.dt) +
                   " exceeds the stability limit of the initial state, " + approx(binding->value) +
                   " (" + binding->kind + ", " + hText + ", from " + binding->cause + ", " +
                   binding->key + "), by a factor " + approx(t.dt / binding->value) +
                   "; use dt <= " + approx(binding->value) +
                   ", or cfl instead of dt for an adaptive step");
    }

    double steps = std::ceil(t.end / dt);
    if (t.maxSteps > 0) {
        steps = std::min(steps, static_cast<double>(t.maxSteps));
    }
    if (steps > kMaxSteps) {
        const std::string tail = ", more than the " + approx(kMaxSteps) +
                                 " steps allowed; shorten time.end or set time.max_steps";
        if (t.mode == TimeStepMode::Fixed) {
            failAt(root, "time.dt",
                   "dt = " + formatNumber(t.dt) + " with time.end = " + formatNumber(t.end) +
                       " makes " + approx(steps) + " steps" + tail + ", or use dt >= time.end / " +
                       approx(kMaxSteps) + " = " + approx(t.end / kMaxSteps));
        }
        if (t.maxDt > 0.0 && (binding == nullptr || t.maxDt < t.cfl * binding->value)) {
            failAt(root, "time.max_dt",
                   "max_dt = " + formatNumber(t.maxDt) + " with time.end = " + formatNumber(t.end) +
                       " makes " + approx(steps) + " steps" + tail + ", or raise max_dt");
        }
        // The limit that would make kMaxSteps steps, and the cause it allows.
        const double needed = t.end / (kMaxSteps * t.cfl);
        failAt(root, binding->key,
               binding->cause + " limits the step to cfl times the " + binding->kind + " = " +
                   approx(dt) + " (cfl = " + formatNumber(t.cfl) + ", " + hText +
                   "), so time.end = " + formatNumber(t.end) + " takes about " + approx(steps) +
                   " steps" + tail + ", or keep " + binding->what +
                   " <= " + approx(binding->causeValue * binding->value / needed));
    }

    const double diffusion = init.nu * dt / (h * h);
    if (!(diffusion <= kMaxDiffusionNumber)) {
        failAt(root, nuKey,
               nuText + " gives with the first step dt = " + approx(dt) + " (" + hText +
                   ") a diffusion number mu dt / (rho h^2) = " + approx(diffusion) +
                   ", more than the " + approx(kMaxDiffusionNumber) +
                   " allowed (beyond it a viscous step loses the flow's "
                   "inertia to rounding); use mu / rho <= " +
                   approx(kMaxDiffusionNumber * h * h / dt));
    }
}

} // namespace cubefsi
