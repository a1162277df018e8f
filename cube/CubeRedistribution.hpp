// CubeRedistribution: moves whole cube blocks of Fields from the owners of
// one Partition to the owners of another (a change of partition, e.g.
// rebalancing). A cube's data travels as raw bytes, ghost layers included:
// the block is the cube's state as its old owner held it, so nothing has to
// be refilled and the moved field is bitwise what a run that never moved
// would hold. The plan (which cubes go where, in which order) is built once
// per pair of partitions; move() is collective over the communicator and
// sends one MPI_Alltoallv per field, counted in whole blocks (one derived
// datatype per field), so the message size limit is 2^31 cubes, not words,
// and only one field's buffers exist at a time on top of the two fields.
#pragma once

#include "core/base/Comm.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"

#include <vector>

namespace cubefsi {

class CubeRedistribution {
public:
    // Both partitions must be of the same grid and of this communicator.
    CubeRedistribution(const Partition& from, const Partition& to, const Comm& comm);

    // Cubes whose owner changes (the same number on every rank).
    int movedCubes() const { return m_movedCubes; }

    // Fills `to` (laid out for the new partition's cubes) from `from` (laid
    // out for the old one): every cube's blocks, all components. The two
    // fields must have the same layout and component count. Collective.
    void move(const Field& from, Field& to) const;

private:
    Comm m_comm;
    int m_fromCubes = 0, m_toCubes = 0;
    int m_movedCubes = 0;
    // Local indices (old order) of my cubes in the order they are sent:
    // grouped by new owner, increasing cube id inside a group.
    std::vector<int> m_sendOrder;
    // Local indices (new order) of the cubes I receive, in arrival order:
    // grouped by old owner, increasing cube id inside a group.
    std::vector<int> m_recvOrder;
    std::vector<int> m_sendCounts, m_sendDispls, m_recvCounts, m_recvDispls; // in cubes
};

} // namespace cubefsi
