// Shape: the geometry of one solid body, as a plain value type that a config
// layer fills in: a kind, the parameters of that kind, and sub-shapes for the
// set operations (recursive). Primitives are closed sets:
//   Sphere      |x - center| <= radius (a circle in 2D: center z = 0, and
//               particles have z = 0)
//   Box         lo <= x <= hi componentwise (rectangle() leaves z unbounded)
//   Slab        from <= x[axis] <= to, unbounded in the other directions
//   Union       inside any part
//   Difference  inside parts[0] and inside none of parts[1..]
// The factories check their arguments (InputError); validate() does the same
// for a Shape built field by field. Everything here is local and pure.
#pragma once

#include "core/base/Types.hpp"

#include <vector>

namespace cubefsi {

struct Shape {
    enum class Kind { Sphere, Box, Slab, Union, Difference };

    Kind kind = Kind::Sphere;
    Vec3 center = Vec3::Zero(); // Sphere
    Real radius = 0.0;          // Sphere
    Vec3 lo = Vec3::Zero();     // Box
    Vec3 hi = Vec3::Zero();     // Box
    int axis = 0;               // Slab
    Real from = 0.0;            // Slab
    Real to = 0.0;              // Slab
    std::vector<Shape> parts;   // Union, Difference

    static Shape sphere(const Vec3& center, Real radius);
    static Shape circle(Real cx, Real cy, Real radius);
    static Shape box(const Vec3& lo, const Vec3& hi);
    static Shape rectangle(Real x0, Real y0, Real x1, Real y1);
    static Shape slab(int axis, Real from, Real to);
    static Shape unite(std::vector<Shape> parts);
    // parts[0] minus every later part.
    static Shape difference(std::vector<Shape> parts);

    bool contains(const Vec3& x) const;
    // An axis-aligned box holding the shape (infinite where it is unbounded);
    // seeding uses it to skip cubes and sub-lattice rows.
    void bounds(Vec3& boxLo, Vec3& boxHi) const;
    // Throws InputError for a negative radius, lo > hi, from > to, an axis
    // outside 0..2 or a set operation without parts, naming the problem.
    void validate() const;
};

} // namespace cubefsi
