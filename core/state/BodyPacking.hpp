// BodyPacking: the centres of N equal discs or spheres of radius r inside a
// box region, on a lattice or by random sequential addition, no two closer
// than 2r + minGap and none closer than r + minGap / 2 to the region's faces
// (key solids[].pack; docs/running.md). Deterministic: the random packing
// draws from a splitmix64 sequence of the seed, the same on every machine
// and rank. Pure; throws InputError naming what cannot be met.
#pragma once

#include "core/base/EnumNames.hpp"
#include "core/base/Types.hpp"

#include <cstdint>
#include <vector>

namespace cubefsi {

enum class PackArrangement { Lattice, Random };
inline constexpr EnumName<PackArrangement> kPackArrangementNames[] = {
    {PackArrangement::Lattice, "lattice"}, {PackArrangement::Random, "random"}};

struct PackRequest {
    PackArrangement arrangement = PackArrangement::Lattice;
    int count = 0;
    int dimension = 2;
    double radius = 0.0;
    double minGap = 0.0;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero(); // the region (z ignored in 2D)
    std::uint64_t seed = 1;
};

// The centres, in placement order (lattice: x fastest, then y, then z).
std::vector<Vec3> packCentres(const PackRequest& request);

} // namespace cubefsi
