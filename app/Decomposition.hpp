// printDecomposition: the report of --dry-run (and of a run's header): cubes
// and cells per rank, imbalance, edge cut, neighbour ranks. Local.
#pragma once

#include "cube/CubeGrid.hpp"
#include "io/CaseConfig.hpp"

#include <array>
#include <ostream>

namespace cubefsi {

class Partition;

void printDecomposition(std::ostream& out, const CaseConfig& config, const CubeGrid& grid,
                        const Partition& partition);

} // namespace cubefsi
