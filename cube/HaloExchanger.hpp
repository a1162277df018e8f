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
        int recvCube; // global id of the cube whose ghosts are filled
        int offset;   // index into grid.offsets(): direction from recvCube to srcCube
        int srcCube;  // global id
    };
    struct Peer {
        int rank;
        std::vector<Item> sends; // items whose source I own, sorted by (recvCube, offset)
        std::vector<Item> recvs; // items whose receiver I own, same order on both sides
        std::vector<Real> sendBuffer;
        std::vector<Real> recvBuffer;
    };

    // The plan is walked in one of two directions: ToGhosts carries each
    // source region into the ghost region that mirrors it (exchange),
    // FromGhosts carries each ghost region back and adds it into its source
    // region (accumulate). The items, boxes and messages are the same; only
    // which end is read and which is written (and how) differ.
    enum class Direction { ToGhosts, FromGhosts };

    // A same-rank item with its local cube indices resolved once: the ghost
    // box start (index from a block's origin) and the constant shift from a
    // ghost cell to its source cell (the same layout on both sides).
    struct LocalCopy {
        Item item;
        int recv;
        int src;
        std::ptrdiff_t start;
        std::ptrdiff_t shift;
    };

    void checkFields(const std::vector<Field*>& fields) const;
    std::size_t valuesPerCell(const std::vector<Field*>& fields) const;
    // Posts the receives of the items arriving from each peer in direction
    // dir, then packs and sends the items leaving for it (requests appended
    // to m_requests).
    void post(const std::vector<Field*>& fields, Direction dir);
    // Packs the end an item leaves from in direction dir.
    void pack(const std::vector<Field*>& fields, const Item& item, Direction dir, Real*& out) const;
    // Writes packed values into the end an item arrives at: assigns them
    // (ToGhosts) or adds them (FromGhosts).
    template <Direction Dir>
    void unpack(const std::vector<Field*>& fields, const Item& item, const Real*& in) const;
    // The same for one component of a same-rank item, read straight from the
    // other cube.
    template <Direction Dir> void copyLocal(Field& f, int comp, const LocalCopy& local) const;

    const CubeGrid& m_grid;
    const Partition& m_partition;
    Comm m_comm;    // a duplicate owned by this plan
    bool m_counted; // in commCounters(): not for a private (MPI_COMM_SELF) plan
    CubeLayout m_layout;
    int m_width;
    std::vector<Box> m_ghostBox;          // per offset: ghost cells of the receiver
    std::vector<Box> m_sourceBox;         // per offset: interior cells of the source
    std::vector<LocalCopy> m_localCopies; // items with both cubes mine
    std::vector<Peer> m_peers;            // sorted by rank
    std::vector<MPI_Request> m_requests;
    std::vector<Field*> m_inFlight;
};

} // namespace cubefsi
