// HaloExchanger: fills the ghost cells of cube fields from the cubes they
// mirror (faces, edges and corners; periodic wrap included), and the reverse,
// accumulate(), which adds ghost contributions into the owners' interiors.
//
// The plan is built once per (grid, partition, layout, width): same-rank
// neighbours are copied directly; each neighbour rank gets one message per
// exchange carrying every field and component of that exchange.
// All calls are collective over the communicator. On return from exchange()
// (or finish()), every ghost cell within `width` layers that has a neighbour
// cube holds that cube's value; ghosts beyond a non-periodic domain face are
// untouched (BoundaryFill fills them). Fields in one call must share the
// exchanger's layout.
#pragma once


#include "core/base/Comm.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"

#include <mpi.h>

#include <vector>

namespace cubefsi {

class HaloExchanger {
public:
    HaloExchanger(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                  const CubeLayout& layout, int width);
    ~HaloExchanger(); // collective: frees the plan's communicator
    HaloExchanger(const HaloExchanger&) = delete;
    HaloExchanger& operator=(const HaloExchanger&) = delete;

    void exchange(const std::vector<Field*>& fields);
    void exchange(Field& field) { exchange(std::vector<Field*>{&field}); }
    // Split form for overlapping interior work with communication. Ghosts are
    // valid only after finish(); the fields must not be modified in between.
    void start(const std::vector<Field*>& fields);
    void finish();

    // Adds each ghost cell (within `width` layers, with a neighbour cube) into
    // the interior cell it mirrors, then zeroes those ghosts. Contributions
    // are added in a fixed global order, so the result does not depend on the
    // partition.
    void accumulate(const std::vector<Field*>& fields);
    void accumulate(Field& field) { accumulate(std::vector<Field*>{&field}); }

    int width() const { return m_width; }
    const CubeLayout& layout() const { return m_layout; }
    // Number of distinct ranks this rank exchanges with.
    int numPeers() const { return static_cast<int>(m_peers.size()); }
    // (Wall time in exchange/start/finish/accumulate goes to
    // commCounters().haloSeconds, summed over every exchanger.)

private:
    struct Box {
        int lo[3];
        int hi[3];
        std::size_t volume() const;
    };
    // One ghost region of one receiving cube, filled from one source cube.
    struct Item {
        int recvCube;  // global id of the cube whose ghosts are filled
        int offset;    // index into grid.offsets(): direction from recvCube to srcCube
        int srcCube;   // global id
    };
    struct Peer {
        int rank;
        std::vector<Item> sends; // items whose source I own, sorted by (recvCube, offset)
        std::vector<Item> recvs; // items whose receiver I own, same order on both sides
        std::vector<Real> sendBuffer;
        std::vector<Real> recvBuffer;
    };

    void checkFields(const std::vector<Field*>& fields) const;
    std::size_t valuesPerCell(const std::vector<Field*>& fields) const;
    void pack(const std::vector<Field*>& fields, const Item& item, const Box& box, bool fromGhost,
              Real*& out) const;

    const CubeGrid& m_grid;
    const Partition& m_partition;
    Comm m_comm; // a duplicate owned by this plan
    bool m_counted; // in commCounters(): not for a private (MPI_COMM_SELF) plan
    CubeLayout m_layout;
    int m_width;
    std::vector<Box> m_ghostBox;  // per offset: ghost cells of the receiver
    std::vector<Box> m_sourceBox; // per offset: interior cells of the source
    std::vector<Item> m_local;    // both cubes mine
    // m_local as flat copies: ghost box start (index from a block's origin),
    // and the constant shift from a ghost cell to its source cell (the same
    // layout on both sides), local cube indices resolved once.
    struct LocalCopy {
        int recv;
        int src;
        int offset;
        std::ptrdiff_t start;
        std::ptrdiff_t shift;
    };
    std::vector<LocalCopy> m_localCopies;
    std::vector<Peer> m_peers;    // sorted by rank
    std::vector<MPI_Request> m_requests;
    std::vector<Field*> m_inFlight;
};

} // namespace cubefsi
