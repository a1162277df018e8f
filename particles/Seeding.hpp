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

// Returns the number of particles seeded on this rank. Throws InputError for
// ppc < 1, a body index outside [0, kMaxBodies) or a sub-lattice too large for
// the id range; InternalError when particles does not match partition.
long long seedBody(ParticleContainer& particles, const CubeGrid& grid, const Partition& partition,
                   const Shape& shape, int bodyIndex, const std::array<int, 3>& particlesPerCell,
                   const Vec3& velocity);

} // namespace cubefsi
