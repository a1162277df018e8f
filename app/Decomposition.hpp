// printDecomposition: the report of --dry-run (and of a run's header): cubes
// and cells per rank, imbalance, edge cut, neighbour ranks, and the solids'
// particles per rank when particlesPerCube (one count per cube, as
// buildPartition / partitionOwners computed them) is given, with their
// min / mean / max, and the memory estimate of app/MemoryEstimate. Local.
#pragma once

#include "cube/CubeGrid.hpp"
#include "io/CaseConfig.hpp"

#include <array>
#include <ostream>
#include <vector>

namespace cubefsi {

class Partition;

void printDecomposition(std::ostream& out, const CaseConfig& config, const CubeGrid& grid,
                        const Partition& partition,
                        const std::vector<long long>& particlesPerCube = {});

} // namespace cubefsi
