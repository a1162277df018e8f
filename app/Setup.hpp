// Setup: turns a validated CaseConfig into the mesh objects of the lower
// layers (CubeGrid, boundary faces). Local and deterministic.
#pragma once

#include "cube/BoundaryFill.hpp"
#include "cube/CubeGrid.hpp"
#include "io/CaseConfig.hpp"

#include <array>
#include <ostream>

namespace cubefsi {

class Partition;

CubeGrid makeGrid(const CaseConfig& config);
std::array<FaceBoundary, kNumFaces> makeFaceBoundaries(const CaseConfig& config);

// The decomposition report of --dry-run (and of a run's header).
void printDecomposition(std::ostream& out, const CaseConfig& config, const CubeGrid& grid,
                        const Partition& partition);

} // namespace cubefsi
