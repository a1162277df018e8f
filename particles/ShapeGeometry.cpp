#include "particles/ShapeGeometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cubefsi {

namespace {

constexpr Real kInf = std::numeric_limits<Real>::infinity();

bool isPrimitive(const Shape& s) {
    return s.kind == Shape::Kind::Sphere || s.kind == Shape::Kind::Box ||
           s.kind == Shape::Kind::Slab;
}

// A box or a slab as the region it fills.
Region regionOf(const Shape& s) {
    Region r;
    s.bounds(r.lo, r.hi);
    return r;
}

Region clip(const Region& a, const Region& b) {
    return {a.lo.cwiseMax(b.lo), a.hi.cwiseMin(b.hi)};
}

bool hasVolume(const Region& r, int dim) {
    for (int a = 0; a < dim; ++a) {
        if (!(r.hi[a] > r.lo[a])) {
            return false;
        }
    }
    return true;
}

// Distance from x to the region (0 inside), over the first dim axes.
Real distance(const Vec3& x, const Region& r, int dim) {
    Real d2 = 0.0;
    for (int a = 0; a < dim; ++a) {
        const Real d = std::max({r.lo[a] - x[a], x[a] - r.hi[a], Real(0.0)});
        d2 += d * d;
    }
    return std::sqrt(d2);
}

Real centreDistance(const Shape& a, const Shape& b, int dim) {
    Real d2 = 0.0;
    for (int i = 0; i < dim; ++i) {
        d2 += (a.center[i] - b.center[i]) * (a.center[i] - b.center[i]);
    }
    return std::sqrt(d2);
}

// Calls fn(x) for the lattice points of `region` clipped to the window,
// cell-centred with about `pitch` spacing, until fn returns true; returns
// whether it did. In 2D the points have z = 0.
template <class Fn>
bool anySample(const Region& region, int dim, const Sampling& sampling, Fn&& fn) {
    const Region r = clip(region, sampling.window);
    if (!hasVolume(r, dim)) {
        return false;
    }
    // Points per axis for the pitch wanted; a coarser pitch when too many.
    std::array<long long, 3> count{1, 1, 1};
    std::array<double, 3> wanted{1.0, 1.0, 1.0};
    double total = 1.0;
    for (int a = 0; a < dim; ++a) {
        wanted[static_cast<std::size_t>(a)] =
            std::max(1.0, std::ceil((r.hi[a] - r.lo[a]) / sampling.pitch));
        total *= wanted[static_cast<std::size_t>(a)];
    }
    const double shrink = total > static_cast<double>(kMaxSamples)
                              ? std::pow(static_cast<double>(kMaxSamples) / total, 1.0 / dim)
                              : 1.0;
    for (int a = 0; a < dim; ++a) {
        count[static_cast<std::size_t>(a)] = std::max(
            1LL, static_cast<long long>(std::floor(wanted[static_cast<std::size_t>(a)] * shrink)));
    }
    Vec3 step = Vec3::Zero();
    for (int a = 0; a < dim; ++a) {
        step[a] = (r.hi[a] - r.lo[a]) / static_cast<Real>(count[static_cast<std::size_t>(a)]);
    }
    for (long long k = 0; k < count[2]; ++k) {
        for (long long j = 0; j < count[1]; ++j) {
            for (long long i = 0; i < count[0]; ++i) {
                Vec3 x(r.lo[0] + (static_cast<Real>(i) + 0.5) * step[0],
                       r.lo[1] + (static_cast<Real>(j) + 0.5) * step[1],
                       dim == 3 ? r.lo[2] + (static_cast<Real>(k) + 0.5) * step[2] : 0.0);
                if (fn(x)) {
                    return true;
                }
            }
        }
    }
    return false;
}

} // namespace

bool intersects(const Shape& s, const Region& region, int dim, const Sampling& sampling) {
    if (!hasVolume(region, dim)) {
        return false;
    }
    switch (s.kind) {
    case Shape::Kind::Sphere:
        // The closest point of a box with volume lies strictly inside the
        // sphere exactly when a region of positive measure does.
        return distance(s.center, region, dim) < s.radius;
    case Shape::Kind::Box:
    case Shape::Kind::Slab:
        return hasVolume(clip(regionOf(s), region), dim);
    case Shape::Kind::Union:
        return std::any_of(s.parts.begin(), s.parts.end(),
                           [&](const Shape& p) { return intersects(p, region, dim, sampling); });
    case Shape::Kind::Difference: {
        if (s.parts.empty() || !intersects(s.parts[0], region, dim, sampling)) {
            return false;
        }
        const Region near = clip(region, regionOf(s.parts[0]));
        bool removed = false;
        for (std::size_t n = 1; n < s.parts.size(); ++n) {
            removed = removed || intersects(s.parts[n], near, dim, sampling);
        }
        if (!removed) {
            return true;
        }
        return anySample(near, dim, sampling, [&](const Vec3& x) { return s.contains(x); });
    }
    }
    return false;
}

bool covers(const Shape& s, const Region& region, int dim, const Sampling& sampling) {
    switch (s.kind) {
    case Shape::Kind::Sphere: {
        // A ball is convex: it holds the box when it holds every corner.
        const int corners = 1 << dim;
        for (int c = 0; c < corners; ++c) {
            Real d2 = 0.0;
            for (int a = 0; a < dim; ++a) {
                const Real x = (c >> a) & 1 ? region.hi[a] : region.lo[a];
                d2 += (x - s.center[a]) * (x - s.center[a]);
            }
            if (d2 > s.radius * s.radius) {
                return false;
            }
        }
        return true;
    }
    case Shape::Kind::Box:
    case Shape::Kind::Slab: {
        const Region r = regionOf(s);
        for (int a = 0; a < dim; ++a) {
            if (r.lo[a] > region.lo[a] || r.hi[a] < region.hi[a]) {
                return false;
            }
        }
        return true;
    }
    case Shape::Kind::Union:
        if (std::any_of(s.parts.begin(), s.parts.end(),
                        [&](const Shape& p) { return covers(p, region, dim, sampling); })) {
            return true;
        }
        return !anySample(region, dim, sampling, [&](const Vec3& x) { return !s.contains(x); });
    case Shape::Kind::Difference:
        if (s.parts.empty() || !covers(s.parts[0], region, dim, sampling)) {
            return false;
        }
        for (std::size_t n = 1; n < s.parts.size(); ++n) {
            if (intersects(s.parts[n], region, dim, sampling)) {
                return false;
            }
        }
        return true;
    }
    return false;
}

bool overlap(const Shape& a, const Shape& b, const Region& within, int dim,
             const Sampling& sampling) {
    if (a.kind == Shape::Kind::Union || b.kind == Shape::Kind::Union) {
        const Shape& u = a.kind == Shape::Kind::Union ? a : b;
        const Shape& other = &u == &a ? b : a;
        return std::any_of(u.parts.begin(), u.parts.end(), [&](const Shape& p) {
            return overlap(p, other, within, dim, sampling);
        });
    }
    if (a.kind == Shape::Kind::Difference || b.kind == Shape::Kind::Difference) {
        const Shape& d = a.kind == Shape::Kind::Difference ? a : b;
        const Shape& other = &d == &a ? b : a;
        if (d.parts.empty() || !overlap(d.parts[0], other, within, dim, sampling)) {
            return false;
        }
        // On a lattice over the common part of the two bounding boxes.
        const Region common = clip(clip(regionOf(a), regionOf(b)), within);
        return anySample(common, dim, sampling,
                         [&](const Vec3& x) { return a.contains(x) && b.contains(x); });
    }
    if (a.kind == Shape::Kind::Sphere && b.kind == Shape::Kind::Sphere) {
        return centreDistance(a, b, dim) < a.radius + b.radius && hasVolume(within, dim);
    }
    // A box or slab against anything primitive: the other shape against its region.
    const Shape& boxLike = a.kind == Shape::Kind::Sphere ? b : a;
    const Shape& other = &boxLike == &a ? b : a;
    return intersects(other, clip(regionOf(boxLike), within), dim, sampling);
}

namespace {

// The distance from x to the shape, a lower bound: exact for primitives and
// unions, a difference's first part.
Real pointDistance(const Shape& s, const Vec3& x, int dim) {
    switch (s.kind) {
    case Shape::Kind::Sphere: {
        Real d2 = 0.0;
        for (int a = 0; a < dim; ++a) {
            d2 += (x[a] - s.center[a]) * (x[a] - s.center[a]);
        }
        return std::max(Real(0.0), std::sqrt(d2) - s.radius);
    }
    case Shape::Kind::Box:
    case Shape::Kind::Slab:
        return distance(x, regionOf(s), dim);
    case Shape::Kind::Union: {
        Real d = kInf;
        for (const Shape& p : s.parts) {
            d = std::min(d, pointDistance(p, x, dim));
        }
        return d;
    }
    case Shape::Kind::Difference:
        return s.parts.empty() ? kInf : pointDistance(s.parts[0], x, dim);
    }
    return kInf;
}

} // namespace

Real gap(const Shape& a, const Shape& b, int dim, const Sampling& sampling) {
    for (const Shape* u : {&a, &b}) {
        if (u->kind == Shape::Kind::Union) {
            const Shape& other = u == &a ? b : a;
            Real g = kInf;
            for (const Shape& p : u->parts) {
                g = std::min(g, gap(p, other, dim, sampling));
            }
            return g;
        }
    }
    if (a.kind == Shape::Kind::Difference || b.kind == Shape::Kind::Difference) {
        const Shape& d = a.kind == Shape::Kind::Difference ? a : b;
        const Shape& other = &d == &a ? b : a;
        if (d.parts.empty()) {
            return kInf;
        }
        // At least the first part's distance; the difference's own points, on
        // the lattice, are at most half a lattice diagonal from its nearest one.
        const Real bound = gap(d.parts[0], other, dim, sampling);
        Real nearest = kInf;
        anySample(regionOf(d.parts[0]), dim, sampling, [&](const Vec3& x) {
            if (d.contains(x)) {
                nearest = std::min(nearest, pointDistance(other, x, dim));
            }
            return false;
        });
        return std::isfinite(nearest)
                   ? std::max(bound, nearest - 0.5 * sampling.pitch * std::sqrt(Real(dim)))
                   : bound;
    }
    if (a.kind == Shape::Kind::Sphere && b.kind == Shape::Kind::Sphere) {
        return std::max(Real(0.0), centreDistance(a, b, dim) - a.radius - b.radius);
    }
    if (a.kind == Shape::Kind::Sphere || b.kind == Shape::Kind::Sphere) {
        const Shape& sphere = a.kind == Shape::Kind::Sphere ? a : b;
        const Shape& boxLike = &sphere == &a ? b : a;
        return std::max(Real(0.0), distance(sphere.center, regionOf(boxLike), dim) - sphere.radius);
    }
    const Region ra = regionOf(a);
    const Region rb = regionOf(b);
    Real d2 = 0.0;
    for (int i = 0; i < dim; ++i) {
        const Real d = std::max({rb.lo[i] - ra.hi[i], ra.lo[i] - rb.hi[i], Real(0.0)});
        d2 += d * d;
    }
    return std::sqrt(d2);
}

bool spansOrStaysInside(const Shape& s, int axis, Real lo, Real hi) {
    if (!isPrimitive(s)) {
        return std::all_of(s.parts.begin(), s.parts.end(),
                           [&](const Shape& p) { return spansOrStaysInside(p, axis, lo, hi); });
    }
    const Region r = regionOf(s);
    const bool inside = r.lo[axis] >= lo && r.hi[axis] <= hi;
    const bool spans = s.kind != Shape::Kind::Sphere && r.lo[axis] <= lo && r.hi[axis] >= hi;
    return inside || spans;
}

} // namespace cubefsi
