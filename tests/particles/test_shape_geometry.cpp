// ShapeGeometry: shapes against a box (inside, through a face, covering it),
// overlap and distance of two shapes, spanning a periodic axis; exact for
// primitives and unions, sampled where a difference decides; touching is
// neither intersecting nor overlapping.
#include "particles/ShapeGeometry.hpp"

#include <catch2/catch.hpp>

#include <limits>

using namespace cubefsi;

namespace {

constexpr Real kInf = std::numeric_limits<Real>::infinity();
const Region kUnit{Vec3(0, 0, 0), Vec3(1, 1, 1)};
const Sampling kFine{{Vec3(-1, -1, -1), Vec3(2, 2, 2)}, 1.0 / 256};

Region beyondXLo() {
    return {Vec3(-kInf, -kInf, -kInf), Vec3(0, kInf, kInf)};
}

} // namespace

TEST_CASE("A shape against the domain box") {
    const Shape inside = Shape::circle(0.5, 0.5, 0.2);
    CHECK(intersects(inside, kUnit, 2, kFine));
    CHECK_FALSE(intersects(inside, beyondXLo(), 2, kFine));
    CHECK_FALSE(covers(inside, kUnit, 2, kFine));

    const Shape far = Shape::circle(2.0, 2.0, 0.2);
    CHECK_FALSE(intersects(far, kUnit, 2, kFine));
    // Tangent to the wall x = 0: touches, does not reach through.
    CHECK_FALSE(intersects(Shape::circle(0.2, 0.5, 0.2), beyondXLo(), 2, kFine));
    CHECK(intersects(Shape::circle(0.1, 0.5, 0.2), beyondXLo(), 2, kFine));
    // In 2D a circle's z does not matter against a 3D-looking box.
    CHECK(intersects(inside, Region{Vec3(0, 0, 5), Vec3(1, 1, 6)}, 2, kFine));

    CHECK(covers(Shape::rectangle(-1, -1, 2, 2), kUnit, 2, kFine));
    CHECK(covers(Shape::circle(0.5, 0.5, 0.75), kUnit, 2, kFine));
    CHECK_FALSE(covers(Shape::circle(0.5, 0.5, 0.7), kUnit, 2, kFine)); // corners at 0.707
    CHECK(covers(Shape::unite({Shape::rectangle(-1, -1, 0.5, 2), Shape::rectangle(0.4, -1, 2, 2)}),
                 kUnit, 2, kFine));
    CHECK_FALSE(
        covers(Shape::difference({Shape::rectangle(-1, -1, 2, 2), Shape::circle(0.5, 0.5, 0.1)}),
               kUnit, 2, kFine));

    // A difference whose only part beyond the wall is removed stays inside.
    const Shape trimmed =
        Shape::difference({Shape::rectangle(-0.5, 0.2, 0.5, 0.4), Shape::rectangle(-1, 0, 0, 1)});
    CHECK_FALSE(intersects(trimmed, beyondXLo(), 2, kFine));
    CHECK(intersects(Shape::difference(
                         {Shape::rectangle(-0.5, 0.2, 0.5, 0.4), Shape::rectangle(-1, 0, -0.1, 1)}),
                     beyondXLo(), 2, kFine));

    const Shape sphere = Shape::sphere(Vec3(0.5, 0.5, 0.9), 0.2);
    CHECK(intersects(sphere, Region{Vec3(-kInf, -kInf, 1), Vec3(kInf, kInf, kInf)}, 3, kFine));
}

TEST_CASE("Overlap and distance of two shapes") {
    const Shape a = Shape::circle(0.4, 0.5, 0.2);
    CHECK(overlap(a, Shape::rectangle(0.55, 0.4, 0.8, 0.6), kUnit, 2, kFine));
    CHECK_FALSE(overlap(Shape::circle(0.25, 0.5, 0.25), Shape::rectangle(0.5, 0.4, 0.8, 0.6), kUnit,
                        2, kFine)); // touching
    CHECK(gap(a, Shape::rectangle(0.65, 0.4, 0.8, 0.6), 2, kFine) == Approx(0.05));
    CHECK(gap(a, Shape::circle(0.4, 0.95, 0.2), 2, kFine) == Approx(0.05));
    CHECK(gap(Shape::rectangle(0, 0, 0.1, 0.1), Shape::rectangle(0.4, 0.5, 0.6, 0.6), 2, kFine) ==
          Approx(0.5));

    // A ring and a disc in its hole: apart, unless the disc reaches the ring.
    const Shape ring =
        Shape::difference({Shape::circle(0.5, 0.5, 0.3), Shape::circle(0.5, 0.5, 0.2)});
    CHECK_FALSE(overlap(ring, Shape::circle(0.5, 0.5, 0.1), kUnit, 2, kFine));
    CHECK(overlap(Shape::circle(0.5, 0.5, 0.22), ring, kUnit, 2, kFine));
    CHECK(gap(ring, Shape::circle(0.5, 0.5, 0.1), 2, kFine) == Approx(0.1).margin(2.0 / 256));
    // A union overlaps through any of its parts.
    const Shape two = Shape::unite({Shape::circle(0.2, 0.2, 0.1), Shape::circle(0.8, 0.8, 0.1)});
    CHECK(overlap(two, Shape::circle(0.85, 0.85, 0.1), kUnit, 2, kFine));
    CHECK_FALSE(overlap(two, Shape::circle(0.5, 0.5, 0.1), kUnit, 2, kFine));

    CHECK(overlap(Shape::sphere(Vec3(0.3, 0.5, 0.5), 0.15),
                  Shape::sphere(Vec3(0.55, 0.5, 0.5), 0.15), kUnit, 3, kFine));
}

TEST_CASE("Spanning a periodic axis") {
    CHECK(spansOrStaysInside(Shape::circle(0.5, 0.5, 0.2), 0, 0.0, 1.0));
    CHECK_FALSE(spansOrStaysInside(Shape::circle(0.05, 0.5, 0.2), 0, 0.0, 1.0));
    CHECK(spansOrStaysInside(Shape::slab(1, 0.4, 0.6), 0, 0.0, 1.0));
    CHECK(spansOrStaysInside(Shape::rectangle(-0.5, 0.4, 1.5, 0.6), 0, 0.0, 1.0));
    CHECK_FALSE(spansOrStaysInside(Shape::rectangle(-0.5, 0.4, 0.5, 0.6), 0, 0.0, 1.0));
    CHECK_FALSE(
        spansOrStaysInside(Shape::circle(0.5, 0.5, 2.0), 0, 0.0, 1.0)); // a disc never spans
    CHECK_FALSE(spansOrStaysInside(
        Shape::unite({Shape::slab(1, 0.4, 0.6), Shape::circle(0.95, 0.2, 0.1)}), 0, 0.0, 1.0));
}
