#include "particles/Shape.hpp"

#include "core/base/Error.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace cubefsi {

namespace {

constexpr Real kInf = std::numeric_limits<Real>::infinity();

} // namespace

Shape Shape::sphere(const Vec3& center, Real radius) {
    Shape s;
    s.kind = Kind::Sphere;
    s.center = center;
    s.radius = radius;
    s.validate();
    return s;
}

Shape Shape::circle(Real cx, Real cy, Real radius) {
    return sphere(Vec3(cx, cy, 0.0), radius);
}

Shape Shape::box(const Vec3& lo, const Vec3& hi) {
    Shape s;
    s.kind = Kind::Box;
    s.lo = lo;
    s.hi = hi;
    s.validate();
    return s;
}

Shape Shape::rectangle(Real x0, Real y0, Real x1, Real y1) {
    return box(Vec3(x0, y0, -kInf), Vec3(x1, y1, kInf));
}

Shape Shape::slab(int axis, Real from, Real to) {
    Shape s;
    s.kind = Kind::Slab;
    s.axis = axis;
    s.from = from;
    s.to = to;
    s.validate();
    return s;
}

Shape Shape::unite(std::vector<Shape> parts) {
    Shape s;
    s.kind = Kind::Union;
    s.parts = std::move(parts);
    s.validate();
    return s;
}

Shape Shape::difference(std::vector<Shape> parts) {
    Shape s;
    s.kind = Kind::Difference;
    s.parts = std::move(parts);
    s.validate();
    return s;
}

bool Shape::contains(const Vec3& x) const {
    switch (kind) {
    case Kind::Sphere:
        return (x - center).squaredNorm() <= radius * radius;
    case Kind::Box:
        return x[0] >= lo[0] && x[0] <= hi[0] && x[1] >= lo[1] && x[1] <= hi[1] && x[2] >= lo[2] &&
               x[2] <= hi[2];
    case Kind::Slab:
        return x[axis] >= from && x[axis] <= to;
    case Kind::Union:
        for (const Shape& p : parts) {
            if (p.contains(x)) {
                return true;
            }
        }
        return false;
    case Kind::Difference:
        if (parts.empty() || !parts[0].contains(x)) {
            return false;
        }
        for (std::size_t n = 1; n < parts.size(); ++n) {
            if (parts[n].contains(x)) {
                return false;
            }
        }
        return true;
    }
    return false;
}

void Shape::bounds(Vec3& boxLo, Vec3& boxHi) const {
    switch (kind) {
    case Kind::Sphere:
        boxLo = center.array() - radius;
        boxHi = center.array() + radius;
        return;
    case Kind::Box:
        boxLo = lo;
        boxHi = hi;
        return;
    case Kind::Slab:
        boxLo = Vec3::Constant(-kInf);
        boxHi = Vec3::Constant(kInf);
        boxLo[axis] = from;
        boxHi[axis] = to;
        return;
    case Kind::Union:
        boxLo = Vec3::Constant(kInf);
        boxHi = Vec3::Constant(-kInf);
        for (const Shape& p : parts) {
            Vec3 l;
            Vec3 h;
            p.bounds(l, h);
            boxLo = boxLo.cwiseMin(l);
            boxHi = boxHi.cwiseMax(h);
        }
        return;
    case Kind::Difference:
        // Removing parts never grows a set: the first part's box is enough.
        if (parts.empty()) {
            boxLo = Vec3::Constant(kInf);
            boxHi = Vec3::Constant(-kInf);
        } else {
            parts[0].bounds(boxLo, boxHi);
        }
        return;
    }
}

void Shape::validate() const {
    switch (kind) {
    case Kind::Sphere:
        if (!(radius >= 0.0)) {
            throw InputError("shape: sphere radius must be >= 0, got " + std::to_string(radius));
        }
        return;
    case Kind::Box:
        for (int a = 0; a < 3; ++a) {
            if (!(lo[a] <= hi[a])) {
                throw InputError("shape: box needs lo <= hi in every direction (direction " +
                                 std::to_string(a) + ")");
            }
        }
        return;
    case Kind::Slab:
        if (axis < 0 || axis > 2) {
            throw InputError("shape: slab axis must be 0, 1 or 2, got " + std::to_string(axis));
        }
        if (!(from <= to)) {
            throw InputError("shape: slab needs from <= to");
        }
        return;
    case Kind::Union:
    case Kind::Difference:
        if (parts.empty()) {
            throw InputError(std::string("shape: ") +
                             (kind == Kind::Union ? "union" : "difference") +
                             " needs at least one part");
        }
        for (const Shape& p : parts) {
            p.validate();
        }
        return;
    }
}

} // namespace cubefsi
