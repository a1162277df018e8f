#include "cube/HaloExchanger.hpp"

#include "core/base/CommCounters.hpp"
#include "core/base/Error.hpp"
#include "cube/CellLoops.hpp"

#include <algorithm>
#include <map>
#include <tuple>

namespace cubefsi {

namespace {

// Times one call into the process-wide halo total (every exchanger: state,
// solid model, multigrid levels) and counts the calls. A private exchanger
// (on MPI_COMM_SELF: a replicated copy's levels) is local work of its owner,
// not communication, and is not counted.
class HaloTiming {
public:
    HaloTiming(bool counted, bool isCall)
        : m_counted(counted), m_start(counted ? MPI_Wtime() : 0.0) {
        if (counted && isCall) {
            ++commCounters().haloCalls;
        }
    }
    HaloTiming(const HaloTiming&) = delete;
    HaloTiming& operator=(const HaloTiming&) = delete;
    ~HaloTiming() {
        if (m_counted) {
            commCounters().haloSeconds += MPI_Wtime() - m_start;
        }
    }

private:
    bool m_counted;
    double m_start;
};

void countHaloMessage(std::size_t values) {
    CommCounters& c = commCounters();
    ++c.haloMessages;
    c.haloBytes += static_cast<double>(values * sizeof(Real));
}

// Each exchanger gets its own tag so that two plans in flight never match
// each other's messages. Exchangers are built collectively, in the same order
// on every rank, so the counters agree.
// Each exchanger talks on its own duplicate of the communicator, so its
// messages can never match another plan's (or another solver's) whatever the
// order plans are built in; within a plan, exchange and accumulate differ by tag.
constexpr int kExchangeTag = 1;
constexpr int kAccumulateTag = 2;

MPI_Comm duplicate(MPI_Comm comm) {
    MPI_Comm copy = MPI_COMM_NULL;
    MPI_Comm_dup(comm, &copy);
    return copy;
}

bool itemLess(int recvA, int offA, int recvB, int offB) {
    return std::tie(recvA, offA) < std::tie(recvB, offB);
}

} // namespace

std::size_t HaloExchanger::Box::volume() const {
    std::size_t v = 1;
    for (int a = 0; a < 3; ++a) {
        v *= static_cast<std::size_t>(hi[a] - lo[a]);
    }
    return v;
}

HaloExchanger::~HaloExchanger() {
    MPI_Comm handle = m_comm.raw();
    MPI_Comm_free(&handle);
}

HaloExchanger::HaloExchanger(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                             const CubeLayout& layout, int width)
    : m_grid(grid), m_partition(partition), m_comm(duplicate(comm.raw())),
      m_counted(comm.raw() != MPI_COMM_SELF), m_layout(layout), m_width(width) {
    if (width < 1 || width > layout.ghost || width > layout.n) {
        throw InternalError("HaloExchanger: width must be in [1, min(ghost, n)]");
    }
    if (layout.dim != grid.dimension()) {
        throw InternalError("HaloExchanger: layout and grid dimensions differ");
    }
    const int n = layout.n;
    for (const Offset& o : grid.offsets()) {
        Box ghost{};
        Box source{};
        for (int a = 0; a < 3; ++a) {
            if (a >= layout.dim) {
                ghost.lo[a] = source.lo[a] = 0;
                ghost.hi[a] = source.hi[a] = 1;
            } else if (o.d[a] < 0) {
                ghost.lo[a] = -width;
                ghost.hi[a] = 0;
                source.lo[a] = n - width;
                source.hi[a] = n;
            } else if (o.d[a] > 0) {
                ghost.lo[a] = n;
                ghost.hi[a] = n + width;
                source.lo[a] = 0;
                source.hi[a] = width;
            } else {
                ghost.lo[a] = source.lo[a] = 0;
                ghost.hi[a] = source.hi[a] = n;
            }
        }
        m_ghostBox.push_back(ghost);
        m_sourceBox.push_back(source);
    }

    const int me = partition.myRank();
    const auto& offsets = grid.offsets();
    std::map<int, Peer> peers;
    std::vector<Item> local;
    forEachOwnedCube(grid, partition, [&](const OwnedCube& cube) {
        const int recv = cube.id;
        for (std::size_t o = 0; o < offsets.size(); ++o) {
            const int src = grid.neighbour(recv, offsets[o]);
            if (src < 0) {
                continue;
            }
            const Item item{recv, static_cast<int>(o), src};
            if (partition.owner(src) == me) {
                local.push_back(item);
            } else {
                Peer& p = peers[partition.owner(src)];
                p.rank = partition.owner(src);
                p.recvs.push_back(item);
            }
        }
    });
    // The cubes that need my cubes' data: recv = neighbour(src, -o) for each
    // direction o from recv to src.
    forEachOwnedCube(grid, partition, [&](const OwnedCube& cube) {
        const int src = cube.id;
        for (std::size_t o = 0; o < offsets.size(); ++o) {
            const int recv = grid.neighbour(src, -offsets[o]);
            if (recv < 0 || partition.owner(recv) == me) {
                continue;
            }
            Peer& p = peers[partition.owner(recv)];
            p.rank = partition.owner(recv);
            p.sends.push_back(Item{recv, static_cast<int>(o), src});
        }
    });
    const std::ptrdiff_t sy = layout.sy();
    const std::ptrdiff_t sz = layout.sz();
    for (const Item& it : local) {
        const Box& g = m_ghostBox[static_cast<std::size_t>(it.offset)];
        const Box& src = m_sourceBox[static_cast<std::size_t>(it.offset)];
        m_localCopies.push_back(LocalCopy{
            it, partition.localIndex(it.recvCube), partition.localIndex(it.srcCube),
            g.lo[0] + sy * g.lo[1] + sz * g.lo[2],
            (src.lo[0] - g.lo[0]) + sy * (src.lo[1] - g.lo[1]) + sz * (src.lo[2] - g.lo[2])});
    }
    for (auto& [rank, peer] : peers) {
        auto byKey = [](const Item& a, const Item& b) {
            return itemLess(a.recvCube, a.offset, b.recvCube, b.offset);
        };
        std::sort(peer.sends.begin(), peer.sends.end(), byKey);
        std::sort(peer.recvs.begin(), peer.recvs.end(), byKey);
        m_peers.push_back(std::move(peer));
    }
}

void HaloExchanger::checkFields(const std::vector<Field*>& fields) const {
    for (const Field* f : fields) {
        if (!(f->layout() == m_layout) || f->numCubes() != m_partition.numMyCubes()) {
            throw InternalError("HaloExchanger: field '" + f->name() + "' does not match the plan");
        }
    }
}

std::size_t HaloExchanger::valuesPerCell(const std::vector<Field*>& fields) const {
    std::size_t n = 0;
    for (const Field* f : fields) {
        n += static_cast<std::size_t>(f->numComponents());
    }
    return n;
}

void HaloExchanger::post(const std::vector<Field*>& fields, Direction dir) {
    const std::size_t perCell = valuesPerCell(fields);
    const int tag = dir == Direction::ToGhosts ? kExchangeTag : kAccumulateTag;
    // A ghost box and its source box have the same shape, so an item carries
    // the same number of values either way.
    auto values = [&](const std::vector<Item>& items) {
        std::size_t count = 0;
        for (const Item& it : items) {
            count += m_ghostBox[static_cast<std::size_t>(it.offset)].volume() * perCell;
        }
        return count;
    };
    for (Peer& p : m_peers) {
        const std::vector<Item>& arriving = dir == Direction::ToGhosts ? p.recvs : p.sends;
        const std::size_t count = values(arriving);
        p.recvBuffer.resize(count);
        m_requests.emplace_back();
        MPI_Irecv(p.recvBuffer.data(), static_cast<int>(count), MPI_DOUBLE, p.rank, tag,
                  m_comm.raw(), &m_requests.back());
    }
    for (Peer& p : m_peers) {
        const std::vector<Item>& leaving = dir == Direction::ToGhosts ? p.sends : p.recvs;
        const std::size_t count = values(leaving);
        p.sendBuffer.resize(count);
        Real* out = p.sendBuffer.data();
        for (const Item& it : leaving) {
            pack(fields, it, dir, out);
        }
        m_requests.emplace_back();
        countHaloMessage(count);
        MPI_Isend(p.sendBuffer.data(), static_cast<int>(count), MPI_DOUBLE, p.rank, tag,
                  m_comm.raw(), &m_requests.back());
    }
}

void HaloExchanger::pack(const std::vector<Field*>& fields, const Item& item, Direction dir,
                         Real*& out) const {
    const bool fromGhost = dir == Direction::FromGhosts;
    const int cube = m_partition.localIndex(fromGhost ? item.recvCube : item.srcCube);
    const Box& box = (fromGhost ? m_ghostBox : m_sourceBox)[static_cast<std::size_t>(item.offset)];
    for (Field* f : fields) {
        for (int c = 0; c < f->numComponents(); ++c) {
            const ConstFieldView v = f->cview(cube, c);
            forEachCellInBox(box.lo, box.hi, [&](int i, int j, int k) { *out++ = v(i, j, k); });
        }
    }
}

template <HaloExchanger::Direction Dir>
void HaloExchanger::unpack(const std::vector<Field*>& fields, const Item& item,
                           const Real*& in) const {
    constexpr bool toGhost = Dir == Direction::ToGhosts;
    const int cube = m_partition.localIndex(toGhost ? item.recvCube : item.srcCube);
    const Box& box = (toGhost ? m_ghostBox : m_sourceBox)[static_cast<std::size_t>(item.offset)];
    for (Field* f : fields) {
        for (int c = 0; c < f->numComponents(); ++c) {
            const FieldView v = f->view(cube, c);
            forEachCellInBox(box.lo, box.hi, [&](int i, int j, int k) {
                if constexpr (toGhost) {
                    v(i, j, k) = *in++;
                } else {
                    v(i, j, k) += *in++;
                }
            });
        }
    }
}

template <HaloExchanger::Direction Dir>
void HaloExchanger::copyLocal(Field& f, int comp, const LocalCopy& local) const {
    constexpr bool toGhost = Dir == Direction::ToGhosts;
    const Box& g = m_ghostBox[static_cast<std::size_t>(local.item.offset)];
    const int nx = g.hi[0] - g.lo[0];
    const int ny = g.hi[1] - g.lo[1];
    const int nz = g.hi[2] - g.lo[2];
    const std::ptrdiff_t sy = m_layout.sy();
    const std::ptrdiff_t sz = m_layout.sz();
    // Row copies within the field's storage, ghost rows paired with source rows.
    Real* ghost = f.view(local.recv, comp).origin + local.start;
    Real* source = f.view(local.src, comp).origin + local.start + local.shift;
    Real* to = toGhost ? ghost : source;
    const Real* from = toGhost ? source : ghost;
    for (int k = 0; k < nz; ++k) {
        for (int j = 0; j < ny; ++j) {
            Real* t = to + j * sy + k * sz;
            const Real* s = from + j * sy + k * sz;
            for (int i = 0; i < nx; ++i) {
                if constexpr (toGhost) {
                    t[i] = s[i];
                } else {
                    t[i] += s[i];
                }
            }
        }
    }
}

void HaloExchanger::start(const std::vector<Field*>& fields) {
    const HaloTiming timed(m_counted, true);
    if (!m_inFlight.empty()) {
        throw InternalError("HaloExchanger::start: previous exchange not finished");
    }
    checkFields(fields);
    m_inFlight = fields;
    m_requests.clear();
    post(fields, Direction::ToGhosts);
    for (Field* f : fields) {
        for (int c = 0; c < f->numComponents(); ++c) {
            for (const LocalCopy& local : m_localCopies) {
                copyLocal<Direction::ToGhosts>(*f, c, local);
            }
        }
    }
}

void HaloExchanger::finish() {
    const HaloTiming timed(m_counted, false);
    MPI_Waitall(static_cast<int>(m_requests.size()), m_requests.data(), MPI_STATUSES_IGNORE);
    for (const Peer& p : m_peers) {
        const Real* in = p.recvBuffer.data();
        for (const Item& it : p.recvs) {
            unpack<Direction::ToGhosts>(m_inFlight, it, in);
        }
    }
    m_requests.clear();
    m_inFlight.clear();
}

void HaloExchanger::exchange(const std::vector<Field*>& fields) {
    start(fields);
    finish();
}

void HaloExchanger::accumulate(const std::vector<Field*>& fields) {
    const HaloTiming timed(m_counted, true);
    if (!m_inFlight.empty()) {
        throw InternalError("HaloExchanger::accumulate: an exchange is in flight");
    }
    checkFields(fields);
    const std::size_t perCell = valuesPerCell(fields);
    m_requests.clear();
    post(fields, Direction::FromGhosts);
    MPI_Waitall(static_cast<int>(m_requests.size()), m_requests.data(), MPI_STATUSES_IGNORE);
    m_requests.clear();

    // Every contribution to my interiors, local or received, applied in the
    // order of (source cube, receiving cube, offset): the same on any partition.
    struct Contribution {
        const Item* item;
        const LocalCopy* local; // a same-rank ghost region, or
        const Real* remote;     // its packed values from a peer
    };
    std::vector<Contribution> all;
    for (const LocalCopy& local : m_localCopies) {
        all.push_back({&local.item, &local, nullptr});
    }
    for (const Peer& p : m_peers) {
        const Real* in = p.recvBuffer.data();
        for (const Item& it : p.sends) {
            all.push_back({&it, nullptr, in});
            in += m_sourceBox[static_cast<std::size_t>(it.offset)].volume() * perCell;
        }
    }
    std::sort(all.begin(), all.end(), [](const Contribution& a, const Contribution& b) {
        return std::tie(a.item->srcCube, a.item->recvCube, a.item->offset) <
               std::tie(b.item->srcCube, b.item->recvCube, b.item->offset);
    });
    for (const Contribution& contribution : all) {
        if (contribution.local != nullptr) {
            for (Field* f : fields) {
                for (int c = 0; c < f->numComponents(); ++c) {
                    copyLocal<Direction::FromGhosts>(*f, c, *contribution.local);
                }
            }
        } else {
            const Real* in = contribution.remote;
            unpack<Direction::FromGhosts>(fields, *contribution.item, in);
        }
    }
    // The ghosts have been handed over: clear them so a second accumulate
    // cannot count them twice. They are the ghost ends of every item I receive.
    auto clearGhosts = [&](const Item& it) {
        const Box& g = m_ghostBox[static_cast<std::size_t>(it.offset)];
        const int recv = m_partition.localIndex(it.recvCube);
        for (Field* f : fields) {
            for (int c = 0; c < f->numComponents(); ++c) {
                const FieldView v = f->view(recv, c);
                forEachCellInBox(g.lo, g.hi, [&](int i, int j, int k) { v(i, j, k) = 0.0; });
            }
        }
    };
    for (const LocalCopy& local : m_localCopies) {
        clearGhosts(local.item);
    }
    for (const Peer& p : m_peers) {
        for (const Item& it : p.recvs) {
            clearGhosts(it);
        }
    }
}

} // namespace cubefsi
