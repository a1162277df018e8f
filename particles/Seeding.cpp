#include "particles/Seeding.hpp"

#include "core/base/Error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace cubefsi {

namespace {

// The sub-lattice indices of one axis whose points can lie in [bLo, bHi]:
// the cube's own range clipped by the shape's bounds, widened by one point on
// each side so round-off in the clip never drops a point (contains() decides).
void clipRange(long long& first, long long& last, Real lo, Real spacing, Real bLo, Real bHi) {
    const double from = std::floor((bLo - lo) / spacing - 0.5) - 1.0;
    const double to = std::ceil((bHi - lo) / spacing - 0.5) + 2.0;
    if (from > static_cast<double>(first)) {
        first = from >= static_cast<double>(last) ? last : static_cast<long long>(from);
    }
    if (to < static_cast<double>(last)) {
        last = to <= static_cast<double>(first) ? first : static_cast<long long>(to);
    }
}

} // namespace

SeedLattice::SeedLattice(const CubeGrid& grid, const Shape& shape,
                         const std::array<int, 3>& particlesPerCell)
    : m_grid(grid), m_shape(shape), m_dim(grid.dimension()) {
    for (int a = 0; a < m_dim; ++a) {
        const int v = particlesPerCell[static_cast<std::size_t>(a)];
        if (v < 1) {
            throw InputError("seedBody: particles per cell must be >= 1 in every direction, got " +
                             std::to_string(v) + " in direction " + std::to_string(a));
        }
        m_ppc[static_cast<std::size_t>(a)] = v;
    }
    const Int3 cells = grid.globalCells();
    for (std::size_t a = 0; a < 3; ++a) {
        m_extent[a] = static_cast<long long>(cells[a]) * m_ppc[a];
    }
    // Overflow-safe check that every sub-lattice index fits the body's range.
    if (m_extent[0] > kIdsPerBody / m_extent[1] ||
        m_extent[0] * m_extent[1] > kIdsPerBody / m_extent[2]) {
        throw InputError("seedBody: too many particles per body for 64-bit ids (at most 2^" +
                         std::to_string(kIdBodyShift) + " sub-lattice points)");
    }
    m_volume = 1.0;
    for (int a = 0; a < 3; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        m_spacing[ua] = grid.dx() / static_cast<Real>(m_ppc[ua]);
        if (a < m_dim) {
            m_volume *= m_spacing[ua];
        }
    }
    shape.bounds(m_boundsLo, m_boundsHi);
}

SeedLattice::Range SeedLattice::range(int cube) const {
    const Int3 origin = m_grid.cellOrigin(cube);
    const int n = m_grid.cellsPerCube();
    Range r;
    for (int a = 0; a < 3; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        if (a < m_dim) {
            r.first[ua] = static_cast<long long>(origin[ua]) * m_ppc[ua];
            r.last[ua] = r.first[ua] + static_cast<long long>(n) * m_ppc[ua];
            clipRange(r.first[ua], r.last[ua], m_grid.lo()[a], m_spacing[ua], m_boundsLo[a],
                      m_boundsHi[a]);
        } else {
            r.first[ua] = 0;
            r.last[ua] = 1;
        }
    }
    return r;
}

long long SeedLattice::count(int cube) const {
    long long points = 0;
    forEachPoint(cube, [&](const Vec3&, GlobalId) { ++points; });
    return points;
}

long long seedBody(ParticleContainer& particles, const CubeGrid& grid, const Partition& partition,
                   const Shape& shape, int bodyIndex, const std::array<int, 3>& particlesPerCell,
                   const Vec3& velocity) {
    if (!particles.matches(partition)) {
        throw InternalError("seedBody: the particle container does not match the partition");
    }
    if (bodyIndex < 0 || bodyIndex >= kMaxBodies) {
        throw InputError("seedBody: body index " + std::to_string(bodyIndex) + " outside [0, " +
                         std::to_string(kMaxBodies) + ")");
    }
    const SeedLattice lattice(grid, shape, particlesPerCell);
    const GlobalId base = seedingId(bodyIndex, 0);
    long long seeded = 0;
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        const std::size_t before = set.size();
        Particle p;
        p.body = bodyIndex;
        p.volume = lattice.volume();
        p.vPrev = velocity;
        lattice.forEachPoint(particles.cube(l), [&](const Vec3& x, GlobalId index) {
            p.x = x;
            p.X = x;
            p.id = base + index;
            set.push(p);
        });
        if (set.size() != before) {
            seeded += static_cast<long long>(set.size() - before);
            set.sortById();
        }
    }
    return seeded;
}

} // namespace cubefsi
