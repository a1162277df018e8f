#include "cube/CubeGather.hpp"

#include "core/base/CommCounters.hpp"
#include "core/base/Error.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"

#include <mpi.h>

namespace cubefsi {

CubeGather::CubeGather(const CubeGrid& grid, const Partition& partition, const Comm& comm)
    : m_comm(comm) {
    if (partition.numParts() != comm.size()) {
        throw InternalError("CubeGather: the partition does not match the communicator");
    }
    // Allgatherv delivers rank 0's cubes first, each rank's in increasing id.
    std::vector<std::vector<int>> byRank(static_cast<std::size_t>(comm.size()));
    for (int c = 0; c < grid.numCubes(); ++c) {
        byRank[static_cast<std::size_t>(partition.owner(c))].push_back(c);
    }
    for (const auto& cubes : byRank) {
        m_cubesOfRank.push_back(static_cast<int>(cubes.size()));
        m_cubeOfSlot.insert(m_cubeOfSlot.end(), cubes.begin(), cubes.end());
    }
}

void CubeGather::gather(const std::vector<double>& mine, int valuesPerCube,
                        std::vector<double>& out) const {
    const std::size_t numRanks = m_cubesOfRank.size();
    m_counts.resize(numRanks);
    m_displs.resize(numRanks);
    int offset = 0;
    for (std::size_t r = 0; r < numRanks; ++r) {
        m_counts[r] = m_cubesOfRank[r] * valuesPerCube;
        m_displs[r] = offset;
        offset += m_counts[r];
    }
    m_slots.resize(static_cast<std::size_t>(offset));
    countCollective(8.0 * static_cast<double>(offset));
    MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, m_slots.data(),
                   m_counts.data(), m_displs.data(), MPI_DOUBLE, m_comm.raw());
    out.resize(m_slots.size());
    const auto v = static_cast<std::size_t>(valuesPerCube);
    for (std::size_t s = 0; s < m_cubeOfSlot.size(); ++s) {
        const auto cube = static_cast<std::size_t>(m_cubeOfSlot[s]);
        for (std::size_t m = 0; m < v; ++m) {
            out[cube * v + m] = m_slots[s * v + m];
        }
    }
}

} // namespace cubefsi
