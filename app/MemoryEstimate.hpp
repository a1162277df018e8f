// MemoryEstimate: the expected peak resident memory of one rank of a run,
// from a linear model of what a rank holds (docs/running.md, "Memory"):
//   base + per cube of the grid (the replicated grid and partition)
//        + per cube of the rank + per cell of the rank's cubes, counted with
//          their ghost layers, (n + 4)^d per cube (2D and 3D, with and
//          without solids, differ) + per particle of the rank.
// The run refuses to start (InputError) when the ranks sharing a node are
// expected to need more than the node's MemAvailable.
#pragma once

#include "core/base/Comm.hpp"
#include "cube/CubeGrid.hpp"
#include "io/CaseConfig.hpp"

#include <string>
#include <vector>

namespace cubefsi {

class Partition;

// Expected peak bytes of one rank holding `cubes` cubes and `particles`
// particles.
double estimatedPeakBytes(const CaseConfig& config, const CubeGrid& grid, long long cubes,
                          long long particles);

// Per rank of the partition; particlesPerCube as buildPartition returns it
// (empty without solids).
std::vector<double> estimatedPeakBytesPerRank(const CaseConfig& config, const CubeGrid& grid,
                                              const Partition& partition,
                                              const std::vector<long long>& particlesPerCube);

// MemAvailable of /proc/meminfo in bytes; 0 when it cannot be read.
double availableMemoryBytes();

// "512.0 MiB", "3.21 GiB", "1.95 TiB"
std::string formatBytes(double bytes);

// Collective. Throws InputError (on every rank, the same message) when the
// estimate of the ranks on some node exceeds that node's MemAvailable.
// Without a partition every rank is given its even share of the cubes and no
// particles (the least the largest rank needs), so that a run far beyond the
// machine stops before it is partitioned.
void checkMemoryFits(const Comm& comm, const CaseConfig& config, const CubeGrid& grid,
                     const Partition* partition = nullptr,
                     const std::vector<long long>& particlesPerCube = {});

} // namespace cubefsi
