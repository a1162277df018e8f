// Seeding: fills a body's shape with marker particles on the regular
// sub-lattice of ppc[a] points per cell in direction a, point centres at
// (m + 0.5) h / ppc[a] inside each cell (in 2D one point per column, z = 0).
// A point is kept when shape.contains() it. Each particle gets
//   volume = h^d / (ppc_x ppc_y [ppc_z]),  X = x,  vPrev = velocity,
//   id     = seedingId(bodyIndex, gx + Gx (gy + Gy gz)),
// where (gx, gy, gz) is the point's global sub-lattice index and G its extent,
// so ids are unique across bodies (a fixed id range per body, whatever its
// ppc) and do not depend on the partition. Positions are computed from the
// global index too, so every rank count gives the same bits.
// Local: each rank seeds only the cubes it owns, no communication, and each
// touched cube's set is sorted by id on return.
#pragma once

#include "core/base/Types.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"
#include "particles/ParticleContainer.hpp"
#include "particles/Shape.hpp"

#include <array>

namespace cubefsi {

// Every body owns the id range [body << 40, (body + 1) << 40).
constexpr int kIdBodyShift = 40;
constexpr GlobalId kIdsPerBody = GlobalId{1} << kIdBodyShift;
constexpr int kMaxBodies = 1 << 22;

constexpr GlobalId seedingId(int bodyIndex, GlobalId subLatticeIndex) {
    return static_cast<GlobalId>(bodyIndex) * kIdsPerBody + subLatticeIndex;
}
constexpr int bodyOfSeedingId(GlobalId id) {
    return static_cast<int>(id >> kIdBodyShift);
}

// The seeding sub-lattice of one body: which points of a cube lie in the
// shape. Throws InputError for ppc < 1 or a sub-lattice too large for the id
// range. Local; the shape must outlive it.
class SeedLattice {
public:
    SeedLattice(const CubeGrid& grid, const Shape& shape,
                const std::array<int, 3>& particlesPerCell);

    Real volume() const { return m_volume; } // of one particle
    // fn(x, sub-lattice index gx + Gx (gy + Gy gz)) for every point of `cube`
    // inside the shape, in increasing index order.
    template <class Fn> void forEachPoint(int cube, Fn&& fn) const;
    // The number of those points (no storage): a cube's particle count, for
    // partitioning before seeding.
    long long count(int cube) const;

private:
    struct Range {
        std::array<long long, 3> first{}, last{};
    };
    Range range(int cube) const;

    const CubeGrid& m_grid;
    const Shape& m_shape;
    int m_dim;
    std::array<long long, 3> m_ppc{1, 1, 1};
    std::array<long long, 3> m_extent{};
    std::array<Real, 3> m_spacing{};
    Real m_volume = 1.0;
    Vec3 m_boundsLo, m_boundsHi;
};

template <class Fn> void SeedLattice::forEachPoint(int cube, Fn&& fn) const {
    const Range r = range(cube);
    const Vec3& lo = m_grid.lo();
    // lo + (m + 0.5) (h / ppc) from the global index m: the same bits on
    // whichever rank seeds the point.
    auto coordinate = [&](int a, long long m) {
        return lo[a] + (static_cast<Real>(m) + 0.5) * m_spacing[static_cast<std::size_t>(a)];
    };
    for (long long gz = r.first[2]; gz < r.last[2]; ++gz) {
        const Real z = m_dim == 3 ? coordinate(2, gz) : 0.0;
        for (long long gy = r.first[1]; gy < r.last[1]; ++gy) {
            const Real y = coordinate(1, gy);
            for (long long gx = r.first[0]; gx < r.last[0]; ++gx) {
                const Vec3 x(coordinate(0, gx), y, z);
                if (m_shape.contains(x)) {
                    fn(x, static_cast<GlobalId>(gx + m_extent[0] * (gy + m_extent[1] * gz)));
                }
            }
        }
    }
}

// Returns the number of particles seeded on this rank. Throws InputError for
// ppc < 1, a body index outside [0, kMaxBodies) or a sub-lattice too large for
// the id range; InternalError when particles does not match partition.
long long seedBody(ParticleContainer& particles, const CubeGrid& grid, const Partition& partition,
                   const Shape& shape, int bodyIndex, const std::array<int, 3>& particlesPerCell,
                   const Vec3& velocity);

} // namespace cubefsi
