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
    const int dim = grid.dimension();
    std::array<long long, 3> ppc{1, 1, 1};
    for (int a = 0; a < dim; ++a) {
        const int v = particlesPerCell[static_cast<std::size_t>(a)];
        if (v < 1) {
            throw InputError("seedBody: particles per cell must be >= 1 in every direction, got " +
                             std::to_string(v) + " in direction " + std::to_string(a));
        }
        ppc[static_cast<std::size_t>(a)] = v;
    }
    const Int3 cells = grid.globalCells();
    std::array<long long, 3> extent{};
    for (std::size_t a = 0; a < 3; ++a) {
        extent[a] = static_cast<long long>(cells[a]) * ppc[a];
    }
    // Overflow-safe check that every sub-lattice index fits the body's range.
    if (extent[0] > kIdsPerBody / extent[1] || extent[0] * extent[1] > kIdsPerBody / extent[2]) {
        throw InputError("seedBody: too many particles per body for 64-bit ids (at most 2^" +
                         std::to_string(kIdBodyShift) + " sub-lattice points)");
    }

    const Real h = grid.dx();
    const Vec3& lo = grid.lo();
    std::array<Real, 3> spacing{};
    Real volume = 1.0;
    for (int a = 0; a < 3; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        spacing[ua] = h / static_cast<Real>(ppc[ua]);
        if (a < dim) {
            volume *= spacing[ua];
        }
    }
    Vec3 bLo;
    Vec3 bHi;
    shape.bounds(bLo, bHi);

    const GlobalId base = seedingId(bodyIndex, 0);
    const int n = grid.cellsPerCube();
    long long seeded = 0;
    for (int l = 0; l < particles.numSets(); ++l) {
        const int cube = particles.cube(l);
        const Int3 origin = grid.cellOrigin(cube);
        std::array<long long, 3> first{};
        std::array<long long, 3> last{};
        for (int a = 0; a < 3; ++a) {
            const auto ua = static_cast<std::size_t>(a);
            if (a < dim) {
                first[ua] = static_cast<long long>(origin[ua]) * ppc[ua];
                last[ua] = first[ua] + static_cast<long long>(n) * ppc[ua];
                clipRange(first[ua], last[ua], lo[a], spacing[ua], bLo[a], bHi[a]);
            } else {
                first[ua] = 0;
                last[ua] = 1;
            }
        }
        ParticleSet& set = particles.set(l);
        const std::size_t before = set.size();
        Particle p;
        p.body = bodyIndex;
        p.volume = volume;
        p.vPrev = velocity;
        // lo + (m + 0.5) (h / ppc) from the global index m: the same bits on
        // whichever rank seeds the point.
        auto coordinate = [&](int a, long long m) {
            return lo[a] + (static_cast<Real>(m) + 0.5) * spacing[static_cast<std::size_t>(a)];
        };
        for (long long gz = first[2]; gz < last[2]; ++gz) {
            const Real z = dim == 3 ? coordinate(2, gz) : 0.0;
            for (long long gy = first[1]; gy < last[1]; ++gy) {
                const Real y = coordinate(1, gy);
                for (long long gx = first[0]; gx < last[0]; ++gx) {
                    p.x = Vec3(coordinate(0, gx), y, z);
                    if (!shape.contains(p.x)) {
                        continue;
                    }
                    p.id = base + gx + extent[0] * (gy + extent[1] * gz);
                    p.X = p.x;
                    set.push(p);
                }
            }
        }
        if (set.size() != before) {
            seeded += static_cast<long long>(set.size() - before);
            set.sortById();
        }
    }
    return seeded;
}

} // namespace cubefsi
