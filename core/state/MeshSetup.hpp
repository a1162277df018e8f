// MeshSetup: the mesh objects of a case (CubeGrid, boundary faces, the
// partition) from its validated parameters. Deterministic; only
// buildPartition is collective.
#pragma once

#include "core/state/CaseParameters.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"

#include <array>
#include <vector>

namespace cubefsi {

CubeGrid makeGrid(const CaseConfig& config);
std::array<FaceBoundary, kNumFaces> makeFaceBoundaries(const CaseConfig& config);

// The owners of the cubes for `ranks` ranks: METIS balancing the cells and,
// as a second constraint, the particles the solids will seed in each cube
// (counted without seeding). Serial (a dry run's rank 0); the same owners as
// buildPartition.
// particlesPerCube (optional) receives the counts (empty without solids).
std::vector<int> partitionOwners(const CaseConfig& config, const CubeGrid& grid, int ranks,
                                 std::vector<long long>* particlesPerCube = nullptr);
// Collective: the partition of this run (the particle counts are computed
// in parallel over a cells-only partition first; the same on every rank).
Partition buildPartition(const CaseConfig& config, const CubeGrid& grid, const Comm& comm,
                         std::vector<long long>* particlesPerCube = nullptr);

} // namespace cubefsi
