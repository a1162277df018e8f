// SolidSeeding: the case file's solids as marker particles: each body's shape
// and its seeding lattice (particles/Seeding.hpp), and the number of
// particles each cube will get, known before seeding so that the partition
// can balance the particle work.
#pragma once

#include "core/state/CaseParameters.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"
#include "particles/ParticleContainer.hpp"
#include "particles/Shape.hpp"

#include <vector>

namespace cubefsi {

Shape shapeFromConfig(const ShapeConfig& config);

// Seeds every body into the cubes this rank owns (local, deterministic,
// rank-independent ids and positions; body b is solids[b]); returns the count.
long long seedSolids(const std::vector<SolidConfig>& solids, const CubeGrid& grid,
                     const Partition& partition, ParticleContainer& particles);

// Particles every body puts into each of `cubes` (all bodies summed; one entry
// per cube of the grid, zero for cubes not listed). Local, no storage of
// particles.
std::vector<long long> seededParticlesPerCube(const CaseConfig& config, const CubeGrid& grid,
                                              const std::vector<int>& cubes);

} // namespace cubefsi
