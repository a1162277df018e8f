// CubeGather: every rank's per-cube values, in global cube order, on every
// rank (one MPI_Allgatherv). The coarse pressure solves gather whole levels
// with it, so what they compute from the gathered values is the same on every
// rank and for every partition.
//
// Contract. gather() is collective; every rank passes the same valuesPerCube.
#pragma once

#include "core/base/Comm.hpp"

#include <vector>

namespace cubefsi {

class CubeGrid;
class Partition;

class CubeGather {
public:
    CubeGather(const CubeGrid& grid, const Partition& partition, const Comm& comm);

    // mine: valuesPerCube values per local cube, in local cube order. out:
    // numCubes * valuesPerCube values, cube c's from c * valuesPerCube.
    void gather(const std::vector<double>& mine, int valuesPerCube, std::vector<double>& out) const;

private:
    Comm m_comm;
    std::vector<int> m_cubeOfSlot;  // gathered slot (rank-major) -> cube id
    std::vector<int> m_cubesOfRank; // per rank
    mutable std::vector<double> m_slots;
    mutable std::vector<int> m_counts;
    mutable std::vector<int> m_displs;
};

} // namespace cubefsi
