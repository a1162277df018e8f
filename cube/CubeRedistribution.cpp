#include "cube/CubeRedistribution.hpp"

#include "core/base/Error.hpp"

#include <algorithm>
#include <climits>
#include <cstring>

namespace cubefsi {

CubeRedistribution::CubeRedistribution(const Partition& from, const Partition& to, const Comm& comm)
    : m_comm(comm), m_fromCubes(from.numMyCubes()), m_toCubes(to.numMyCubes()) {
    if (from.owners().size() != to.owners().size()) {
        throw InternalError("CubeRedistribution: the two partitions are of different grids");
    }
    if (from.numParts() != comm.size() || to.numParts() != comm.size() ||
        from.myRank() != comm.rank() || to.myRank() != comm.rank()) {
        throw InternalError("CubeRedistribution: partition and communicator disagree");
    }
    const auto ranks = static_cast<std::size_t>(comm.size());
    const int me = comm.rank();
    m_sendCounts.assign(ranks, 0);
    m_recvCounts.assign(ranks, 0);
    // Both sides derive the same order from the two owner maps alone, so no
    // cube ids travel: cubes ascend by id inside every (old, new) owner pair.
    std::vector<std::vector<int>> sendTo(ranks), recvFrom(ranks);
    for (std::size_t c = 0; c < from.owners().size(); ++c) {
        const int oldOwner = from.owners()[c];
        const int newOwner = to.owners()[c];
        m_movedCubes += oldOwner != newOwner ? 1 : 0;
        if (oldOwner == me) {
            sendTo[static_cast<std::size_t>(newOwner)].push_back(
                from.localIndex(static_cast<int>(c)));
        }
        if (newOwner == me) {
            recvFrom[static_cast<std::size_t>(oldOwner)].push_back(
                to.localIndex(static_cast<int>(c)));
        }
    }
    m_sendDispls.assign(ranks, 0);
    m_recvDispls.assign(ranks, 0);
    for (std::size_t r = 0; r < ranks; ++r) {
        m_sendDispls[r] = static_cast<int>(m_sendOrder.size());
        m_sendCounts[r] = static_cast<int>(sendTo[r].size());
        m_sendOrder.insert(m_sendOrder.end(), sendTo[r].begin(), sendTo[r].end());
        m_recvDispls[r] = static_cast<int>(m_recvOrder.size());
        m_recvCounts[r] = static_cast<int>(recvFrom[r].size());
        m_recvOrder.insert(m_recvOrder.end(), recvFrom[r].begin(), recvFrom[r].end());
    }
}

void CubeRedistribution::move(const Field& from, Field& to) const {
    if (!(from.layout() == to.layout()) || from.numComponents() != to.numComponents()) {
        throw InternalError("CubeRedistribution: field '" + from.name() +
                            "' and its target differ in layout");
    }
    if (from.numCubes() != m_fromCubes || to.numCubes() != m_toCubes) {
        throw InternalError("CubeRedistribution: field '" + from.name() +
                            "' does not match the partitions");
    }
    // All components of a cube are adjacent in a Field (cube-major), so one
    // cube is one contiguous run of `words` values.
    const std::size_t words =
        static_cast<std::size_t>(from.numComponents()) * from.layout().blockSize();
    if (words > static_cast<std::size_t>(INT_MAX)) {
        throw InternalError("CubeRedistribution: one cube of '" + from.name() +
                            "' exceeds an MPI count");
    }
    std::vector<Real> sendBuffer(m_sendOrder.size() * words);
    for (std::size_t n = 0; n < m_sendOrder.size(); ++n) {
        std::memcpy(sendBuffer.data() + n * words, from.block(m_sendOrder[n]),
                    words * sizeof(Real));
    }
    std::vector<Real> recvBuffer(m_recvOrder.size() * words);
    MPI_Datatype cube = MPI_DATATYPE_NULL;
    MPI_Type_contiguous(static_cast<int>(words), MPI_DOUBLE, &cube);
    MPI_Type_commit(&cube);
    MPI_Alltoallv(sendBuffer.data(), m_sendCounts.data(), m_sendDispls.data(), cube,
                  recvBuffer.data(), m_recvCounts.data(), m_recvDispls.data(), cube, m_comm.raw());
    MPI_Type_free(&cube);
    for (std::size_t n = 0; n < m_recvOrder.size(); ++n) {
        std::memcpy(to.block(m_recvOrder[n]), recvBuffer.data() + n * words, words * sizeof(Real));
    }
}

} // namespace cubefsi
