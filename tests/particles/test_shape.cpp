// Shape: membership of every primitive (closed sets), rectangle's unbounded z,
// union and difference (first minus the rest), nesting, bounding boxes, and
// the argument checks.
#include "core/base/Error.hpp"
#include "particles/Shape.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace cubefsi;

TEST_CASE("Shape primitives") {
    const Shape s = Shape::sphere(Vec3(1.0, 2.0, 3.0), 0.5);
    CHECK(s.contains(Vec3(1.0, 2.0, 3.0)));
    CHECK(s.contains(Vec3(1.5, 2.0, 3.0))); // closed
    CHECK_FALSE(s.contains(Vec3(1.5, 2.0, 3.01)));

    const Shape c = Shape::circle(0.5, 0.5, 0.25);
    CHECK(c.center[2] == 0.0);
    CHECK(c.contains(Vec3(0.7, 0.6, 0.0)));
    CHECK_FALSE(c.contains(Vec3(0.76, 0.5, 0.0)));

    const Shape b = Shape::box(Vec3(0.0, 0.0, 0.0), Vec3(1.0, 2.0, 3.0));
    CHECK(b.contains(Vec3(1.0, 2.0, 3.0)));
    CHECK(b.contains(Vec3(0.5, 1.0, 0.0)));
    CHECK_FALSE(b.contains(Vec3(0.5, 2.5, 1.0)));
    CHECK_FALSE(b.contains(Vec3(-0.1, 1.0, 1.0)));

    const Shape r = Shape::rectangle(0.0, 0.0, 1.0, 1.0);
    CHECK(r.contains(Vec3(0.5, 0.5, 0.0)));
    CHECK(r.contains(Vec3(0.5, 0.5, 1e30)));
    CHECK_FALSE(r.contains(Vec3(1.5, 0.5, 0.0)));

    const Shape slab = Shape::slab(1, 0.25, 0.5);
    CHECK(slab.contains(Vec3(1e9, 0.25, -1e9)));
    CHECK(slab.contains(Vec3(0.0, 0.5, 0.0)));
    CHECK_FALSE(slab.contains(Vec3(0.0, 0.51, 0.0)));
}

TEST_CASE("Shape union, difference and nesting") {
    const Shape u =
        Shape::unite({Shape::rectangle(0.0, 0.0, 1.0, 1.0), Shape::circle(2.0, 0.5, 0.5)});
    CHECK(u.contains(Vec3(0.5, 0.5, 0.0)));
    CHECK(u.contains(Vec3(2.2, 0.5, 0.0)));
    CHECK_FALSE(u.contains(Vec3(1.2, 0.9, 0.0)));

    // A square with two holes, one of them a union: first minus the rest.
    const Shape d =
        Shape::difference({Shape::rectangle(0.0, 0.0, 4.0, 4.0), Shape::circle(1.0, 1.0, 0.5),
                           Shape::unite({Shape::slab(0, 2.9, 3.1), Shape::circle(3.0, 3.0, 0.2)})});
    CHECK(d.contains(Vec3(0.1, 3.9, 0.0)));
    CHECK_FALSE(d.contains(Vec3(1.2, 1.1, 0.0)));
    CHECK_FALSE(d.contains(Vec3(3.0, 0.5, 0.0)));
    CHECK_FALSE(d.contains(Vec3(5.0, 0.5, 0.0)));

    // Nested difference inside a union: a ring plus a dot in its middle.
    const Shape ring =
        Shape::difference({Shape::circle(0.0, 0.0, 1.0), Shape::circle(0.0, 0.0, 0.5)});
    const Shape target = Shape::unite({ring, Shape::circle(0.0, 0.0, 0.1)});
    CHECK(target.contains(Vec3(0.0, 0.05, 0.0)));
    CHECK_FALSE(target.contains(Vec3(0.0, 0.3, 0.0)));
    CHECK(target.contains(Vec3(0.0, 0.75, 0.0)));
    CHECK_FALSE(target.contains(Vec3(0.0, 1.2, 0.0)));
}

TEST_CASE("Shape bounds hold the shape") {
    Vec3 lo;
    Vec3 hi;
    Shape::sphere(Vec3(1.0, 2.0, 3.0), 0.5).bounds(lo, hi);
    CHECK(lo == Vec3(0.5, 1.5, 2.5));
    CHECK(hi == Vec3(1.5, 2.5, 3.5));
    Shape::slab(2, -1.0, 1.0).bounds(lo, hi);
    CHECK(std::isinf(lo[0]));
    CHECK(std::isinf(hi[1]));
    CHECK(lo[2] == -1.0);
    CHECK(hi[2] == 1.0);
    Shape::unite(
        {Shape::box(Vec3(0, 0, 0), Vec3(1, 1, 1)), Shape::box(Vec3(2, -1, 0), Vec3(3, 0, 5))})
        .bounds(lo, hi);
    CHECK(lo == Vec3(0.0, -1.0, 0.0));
    CHECK(hi == Vec3(3.0, 1.0, 5.0));
    Shape::difference(
        {Shape::box(Vec3(0, 0, 0), Vec3(1, 1, 1)), Shape::sphere(Vec3(5, 5, 5), 10.0)})
        .bounds(lo, hi);
    CHECK(hi == Vec3(1.0, 1.0, 1.0));
}

TEST_CASE("Shape argument checks") {
    CHECK_THROWS_AS(Shape::sphere(Vec3::Zero(), -1.0), InputError);
    CHECK_THROWS_AS(Shape::box(Vec3(1, 0, 0), Vec3(0, 1, 1)), InputError);
    CHECK_THROWS_AS(Shape::slab(3, 0.0, 1.0), InputError);
    CHECK_THROWS_AS(Shape::slab(0, 1.0, 0.0), InputError);
    CHECK_THROWS_AS(Shape::unite({}), InputError);
    CHECK_THROWS_AS(Shape::difference({}), InputError);
    Shape bad = Shape::unite({Shape::circle(0, 0, 1)});
    bad.parts[0].radius = -2.0;
    CHECK_THROWS_AS(bad.validate(), InputError);
}
