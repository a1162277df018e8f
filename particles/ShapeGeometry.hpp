// ShapeGeometry: how a Shape lies against an axis-aligned box (the domain, or
// the half-space beyond one of its faces) and against another shape, so that
// a case can be checked before anything is seeded.
//
// Only the first `dim` axes count: in 2D circles and rectangles live in the
// plane z = 0 and z is ignored. Shapes are the closed sets of Shape.hpp and
// every test is about regions of positive measure, so a shape that only
// touches a box or another shape does not intersect or overlap it.
// Exact for spheres, boxes, slabs and their unions. Where a difference
// decides (or, for covers(), a union none of whose parts covers the box
// alone), the test looks at the shape's points on a lattice of pitch
// sampling.pitch inside sampling.window, with at most kMaxSamples points (a
// coarser pitch when the region would need more); a sliver thinner than the
// pitch can be missed there. Local and pure.
#pragma once

#include "core/base/Types.hpp"
#include "particles/Shape.hpp"

namespace cubefsi {

// An axis-aligned box, unbounded (+-infinity) where a half-space needs it.
struct Region {
    Vec3 lo;
    Vec3 hi;
};

struct Sampling {
    Region window; // bounded: samples are never taken outside it
    Real pitch;    // the lattice spacing wanted
};

constexpr long long kMaxSamples = 1LL << 21;

// The shape holds a region of positive measure inside `region`.
bool intersects(const Shape& shape, const Region& region, int dim, const Sampling& sampling);
// Every point of the bounded `region` lies in the shape.
bool covers(const Shape& shape, const Region& region, int dim, const Sampling& sampling);
// The two shapes share a region of positive measure inside `within`.
bool overlap(const Shape& a, const Shape& b, const Region& within, int dim,
             const Sampling& sampling);
// The distance between the two shapes, 0 when they touch or overlap: exact
// for spheres, boxes, slabs and their unions; with a difference, the
// distance of its points on the sampling lattice less half a lattice
// diagonal (never below that of its first part).
Real gap(const Shape& a, const Shape& b, int dim, const Sampling& sampling);
// Along `axis`, every primitive of the shape either stays inside [lo, hi] or,
// being a box or a slab, spans all of it. Seeding takes positions as they
// are, without wrapping them around a periodic boundary, so only such a
// shape gives a body that continues across that boundary.
bool spansOrStaysInside(const Shape& shape, int axis, Real lo, Real hi);

} // namespace cubefsi
