#include "core/state/SolidSeeding.hpp"

#include "core/base/Error.hpp"
#include "particles/Seeding.hpp"

namespace cubefsi {

Shape shapeFromConfig(const ShapeConfig& c) {
    auto v = [](const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); };
    std::vector<Shape> parts;
    for (const ShapeConfig& p : c.parts) {
        parts.push_back(shapeFromConfig(p));
    }
    switch (c.kind) {
    case ShapeKind::Circle:
        return Shape::circle(c.center[0], c.center[1], c.radius);
    case ShapeKind::Sphere:
        return Shape::sphere(v(c.center), c.radius);
    case ShapeKind::Rectangle:
        return Shape::rectangle(c.lo[0], c.lo[1], c.hi[0], c.hi[1]);
    case ShapeKind::Box:
        return Shape::box(v(c.lo), v(c.hi));
    case ShapeKind::Slab:
        return Shape::slab(c.axis, c.from, c.to);
    case ShapeKind::Union:
        return Shape::unite(std::move(parts));
    case ShapeKind::Difference:
        return Shape::difference(std::move(parts));
    }
    throw InternalError("shapeFromConfig: unknown shape kind");
}

long long seedSolids(const std::vector<SolidConfig>& solids, const CubeGrid& grid,
                     const Partition& partition, ParticleContainer& particles) {
    long long seeded = 0;
    for (std::size_t b = 0; b < solids.size(); ++b) {
        const SolidConfig& s = solids[b];
        const Vec3 velocity(s.velocity[0], s.velocity[1], s.velocity[2]);
        seeded += seedBody(particles, grid, partition, shapeFromConfig(s.shape),
                           static_cast<int>(b), s.particlesPerCell, velocity);
    }
    return seeded;
}

std::vector<long long> seededParticlesPerCube(const CaseConfig& config, const CubeGrid& grid,
                                              const std::vector<int>& cubes) {
    std::vector<long long> count(static_cast<std::size_t>(grid.numCubes()), 0);
    for (const SolidConfig& s : config.solids) {
        const Shape shape = shapeFromConfig(s.shape);
        const SeedLattice lattice(grid, shape, s.particlesPerCell);
        for (int cube : cubes) {
            count[static_cast<std::size_t>(cube)] += lattice.count(cube);
        }
    }
    return count;
}

} // namespace cubefsi
