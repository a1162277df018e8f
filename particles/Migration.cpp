#include "particles/Migration.hpp"

#include "core/base/Error.hpp"
#include "cube/CellLoops.hpp"

#include <climits>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace cubefsi {

namespace {

// Fixed tags are enough: migrate() completes every message it starts before
// returning, and MPI keeps messages between two ranks in order. They sit above
// the HaloExchanger range (1000..30999) and below the guaranteed 32767.
constexpr int kCountTag = 32100;
constexpr int kPayloadTag = 32101;

// A message record: destination cube, then the packed particle.
constexpr std::size_t kRecordWords = 1 + ParticleSet::kPackedWords;

// locate() results besides a cube id.
constexpr int kOutside = -1; // beyond a non-periodic face (cubeContaining's -1)
constexpr int kNonFinite = -2;

Real wrapCoordinate(Real x, Real lo, Real length) {
    const Real hi = lo + length;
    if (x >= lo && x < hi) {
        return x;
    }
    Real y = x - length * std::floor((x - lo) / length);
    // Round-off can leave y a hair outside [lo, hi) (e.g. x just below lo);
    // fold it back so the wrapped point is always inside. A NaN stays NaN.
    if (y < lo) {
        y += length;
    }
    if (y >= hi) {
        y = lo;
    }
    return y;
}

// The periodic wrap of the domain, per axis, applied in place to whole sets.
struct DomainWrap {
    bool periodic[3] = {false, false, false};
    Real lo[3] = {0.0, 0.0, 0.0};
    Real length[3] = {0.0, 0.0, 0.0};

    explicit DomainWrap(const CubeGrid& grid) {
        for (int a = 0; a < grid.dimension(); ++a) {
            periodic[a] = grid.periodic(a);
            lo[a] = grid.lo()[a];
            // The same expression as CubeGrid::hi(), so hi agrees bit for bit.
            length[a] = grid.dx() * grid.cellsPerCube() * grid.cubes()[static_cast<std::size_t>(a)];
        }
    }

    void apply(ParticleSet& set) const {
        for (int a = 0; a < 3; ++a) {
            if (!periodic[a]) {
                continue;
            }
            const std::span<Real> x = set.x(a);
            const std::span<Real> shift = set.wrapShift(a);
            for (std::size_t p = 0; p < x.size(); ++p) {
                const Real wrapped = wrapCoordinate(x[p], lo[a], length[a]);
                if (wrapped != x[p]) {
                    shift[p] += wrapped - x[p]; // the translation, a multiple of the length
                    x[p] = wrapped;
                }
            }
        }
    }
};

int locate(const CubeGrid& grid, const Vec3& x) {
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) {
        return kNonFinite;
    }
    return grid.cubeContaining(x);
}

// True when lattice positions a and b are equal or neighbours (periodic wrap
// included): the only moves migrate() accepts in one step.
bool adjacent(const CubeGrid& grid, const Int3& a, const Int3& b) {
    for (int axis = 0; axis < grid.dimension(); ++axis) {
        const auto ua = static_cast<std::size_t>(axis);
        const int count = grid.cubes()[ua];
        int d = b[ua] - a[ua];
        if (grid.periodic(axis)) {
            d = ((d % count) + count) % count;
            if (count > 2 && d == count - 1) {
                d = -1;
            }
        }
        if (d < -1 || d > 1) {
            return false;
        }
    }
    return true;
}

// The offending particle with the lowest id on this rank, and how many.
struct Offence {
    enum Kind { Jump, Outside, NonFinite };
    long long count = 0;
    Kind kind = Jump;
    GlobalId id = 0;
    int body = 0;
    Vec3 x = Vec3::Zero();
    int cube = -1;
    int dest = -1;

    void note(const ParticleSet& set, std::size_t p, int fromCube, int toCube) {
        ++count;
        if (count > 1 && set.ids()[p] >= id) {
            return;
        }
        kind = toCube == kNonFinite ? NonFinite : (toCube == kOutside ? Outside : Jump);
        id = set.ids()[p];
        body = set.bodies()[p];
        x = set.position(p);
        cube = fromCube;
        dest = toCube;
    }

    std::string describe(long long total) const {
        std::ostringstream s;
        s << std::setprecision(10) << "particle " << id << " (body " << body << ") at (" << x[0]
          << ", " << x[1] << ", " << x[2] << ")";
        if (cube >= 0) {
            s << " in cube " << cube;
        }
        switch (kind) {
        case Jump:
            s << " moved more than one cube in a step (it is now in cube " << dest
              << "): CFL violation";
            break;
        case Outside:
            s << " is outside the domain, beyond a non-periodic face";
            break;
        case NonFinite:
            s << " has a non-finite position";
            break;
        }
        if (total > 1) {
            s << " (" << total << " particles in error)";
        }
        return s.str();
    }
};

// Collective: every rank throws the same NumericalError, describing the
// lowest-id offender over all ranks. Call only when the global count > 0.
[[noreturn]] void throwCollectively(const Comm& comm, const Offence& local, long long total) {
    long long mine = local.count > 0 ? local.id : LLONG_MAX;
    long long lowest = 0;
    MPI_Allreduce(&mine, &lowest, 1, MPI_LONG_LONG, MPI_MIN, comm.raw());
    int candidate = local.count > 0 && local.id == lowest ? comm.rank() : INT_MAX;
    int root = 0;
    MPI_Allreduce(&candidate, &root, 1, MPI_INT, MPI_MIN, comm.raw());
    std::string message = comm.rank() == root ? local.describe(total) : std::string();
    comm.broadcast(message, root);
    throw NumericalError(message);
}

void checkPartition(const Partition& partition, const Comm& comm, const char* where) {
    if (partition.numParts() != comm.size() || partition.myRank() != comm.rank()) {
        throw InternalError(std::string(where) + ": partition and communicator disagree");
    }
}

int toInt(std::size_t n, const char* where) {
    if (n > static_cast<std::size_t>(INT_MAX)) {
        throw InternalError(std::string(where) + ": message too large for one MPI call");
    }
    return static_cast<int>(n);
}

// Adds the records (kRecordWords each) to the sets of their cubes, which must
// be mine under partition; marks the sets touched.
void placeRecords(ParticleContainer& particles, const Partition& partition, const std::int64_t* in,
                  std::size_t records, std::vector<std::uint8_t>& touched) {
    const auto numCubes = static_cast<std::int64_t>(partition.owners().size());
    for (std::size_t r = 0; r < records; ++r, in += kRecordWords) {
        const std::int64_t cube = in[0];
        if (cube < 0 || cube >= numCubes || !partition.isMine(static_cast<int>(cube))) {
            throw InternalError("migration: received a particle for a cube this rank does not own");
        }
        const int local = partition.localIndex(static_cast<int>(cube));
        particles.set(local).unpack(in + 1, 1);
        touched[static_cast<std::size_t>(local)] = 1;
    }
}

// Sends every particle of `sources` to the owner under `to` of its cube in
// `dest` (one entry per particle, sources in order) and returns the records
// this rank receives, grouped by sending rank, each group in the senders'
// order. Sources are emptied. Collective.
MigrationStats exchangeRecords(const std::vector<ParticleSet*>& sources,
                               const std::vector<int>& dest, const Partition& to, const Comm& comm,
                               std::vector<std::int64_t>& received) {
    const auto numRanks = static_cast<std::size_t>(comm.size());
    std::vector<std::size_t> perRank(numRanks, 0);
    for (int cube : dest) {
        ++perRank[static_cast<std::size_t>(to.owner(cube))];
    }
    std::vector<int> sendCounts(numRanks);
    std::vector<int> sendDispls(numRanks);
    std::vector<std::size_t> cursor(numRanks);
    std::size_t totalSend = 0;
    for (std::size_t r = 0; r < numRanks; ++r) {
        sendCounts[r] = toInt(perRank[r], "migrateGlobal");
        sendDispls[r] = toInt(totalSend, "migrateGlobal");
        cursor[r] = totalSend * kRecordWords;
        totalSend += perRank[r];
    }
    toInt(totalSend, "migrateGlobal");
    std::vector<std::int64_t> sendBuffer(totalSend * kRecordWords);
    std::size_t n = 0;
    for (ParticleSet* set : sources) {
        for (std::size_t p = 0; p < set->size(); ++p, ++n) {
            std::size_t& at = cursor[static_cast<std::size_t>(to.owner(dest[n]))];
            sendBuffer[at] = dest[n];
            set->pack(p, sendBuffer.data() + at + 1);
            at += kRecordWords;
        }
        set->clear();
    }

    std::vector<int> recvCounts(numRanks);
    MPI_Alltoall(sendCounts.data(), 1, MPI_INT, recvCounts.data(), 1, MPI_INT, comm.raw());
    std::vector<int> recvDispls(numRanks);
    std::size_t totalRecv = 0;
    for (std::size_t r = 0; r < numRanks; ++r) {
        recvDispls[r] = toInt(totalRecv, "migrateGlobal");
        totalRecv += static_cast<std::size_t>(recvCounts[r]);
    }
    toInt(totalRecv, "migrateGlobal");
    received.assign(totalRecv * kRecordWords, 0);
    // Counts are in records, so a rank can hold up to 2^31 particles, not words.
    MPI_Datatype record = MPI_DATATYPE_NULL;
    MPI_Type_contiguous(static_cast<int>(kRecordWords), MPI_INT64_T, &record);
    MPI_Type_commit(&record);
    MPI_Alltoallv(sendBuffer.data(), sendCounts.data(), sendDispls.data(), record, received.data(),
                  recvCounts.data(), recvDispls.data(), record, comm.raw());
    MPI_Type_free(&record);

    const auto me = static_cast<std::size_t>(comm.rank());
    MigrationStats stats;
    stats.movedLocally = static_cast<long long>(perRank[me]);
    stats.sent = static_cast<long long>(totalSend - perRank[me]);
    stats.received = static_cast<long long>(totalRecv) - recvCounts[me];
    return stats;
}

// Sends every particle of `sources` to the owner under `to` of the cube that
// contains it (after the periodic wrap) and returns the records this rank
// receives. Sources are emptied. Collective.
MigrationStats exchangeGlobal(const std::vector<ParticleSet*>& sources,
                              const std::vector<int>& sourceCubes, const CubeGrid& grid,
                              const Partition& to, const Comm& comm,
                              std::vector<std::int64_t>& received) {
    const DomainWrap wrap(grid);
    std::vector<int> dest;
    Offence offence;
    for (std::size_t s = 0; s < sources.size(); ++s) {
        ParticleSet& set = *sources[s];
        wrap.apply(set);
        for (std::size_t p = 0; p < set.size(); ++p) {
            const int cube = locate(grid, set.position(p));
            if (cube < 0) {
                offence.note(set, p, sourceCubes[s], cube);
            }
            dest.push_back(cube);
        }
    }
    const long long offences = comm.sum(offence.count);
    if (offences > 0) {
        throwCollectively(comm, offence, offences);
    }
    return exchangeRecords(sources, dest, to, comm, received);
}

} // namespace

Vec3 wrapIntoDomain(const CubeGrid& grid, const Vec3& x) {
    const DomainWrap wrap(grid);
    Vec3 y = x;
    for (int a = 0; a < 3; ++a) {
        if (wrap.periodic[a]) {
            y[a] = wrapCoordinate(x[a], wrap.lo[a], wrap.length[a]);
        }
    }
    return y;
}

MigrationPlan::MigrationPlan(const CubeGrid& grid, const Partition& partition, const Comm& comm)
    : m_grid(grid), m_partition(partition), m_comm(comm) {
    checkPartition(partition, comm, "MigrationPlan");
    const int me = partition.myRank();
    std::vector<std::uint8_t> isPeer(static_cast<std::size_t>(partition.numParts()), 0);
    forEachOwnedCube(grid, partition, [&](const OwnedCube& cube) {
        for (const Offset& o : grid.offsets()) {
            const int n = grid.neighbour(cube.id, o);
            if (n >= 0 && partition.owner(n) != me) {
                isPeer[static_cast<std::size_t>(partition.owner(n))] = 1;
            }
        }
    });
    m_slotOfRank.assign(isPeer.size(), -1);
    for (std::size_t r = 0; r < isPeer.size(); ++r) {
        if (isPeer[r] != 0) {
            m_slotOfRank[r] = static_cast<int>(m_peers.size());
            m_peers.push_back(static_cast<int>(r));
        }
    }
    m_slotOfRank[static_cast<std::size_t>(me)] = static_cast<int>(m_peers.size());
    m_sendBuffers.resize(m_peers.size() + 1);
    m_recvBuffers.resize(m_peers.size());
    m_sendCounts.resize(m_peers.size());
    m_recvCounts.resize(m_peers.size());
}

MigrationStats migrate(ParticleContainer& particles, MigrationPlan& plan) {
    const CubeGrid& grid = plan.m_grid;
    const Partition& partition = plan.m_partition;
    if (!particles.matches(partition)) {
        throw InternalError("migrate: the particle container does not match the plan's partition");
    }

    // 1. Wrap, and find every particle whose cube changed.
    const DomainWrap wrap(grid);
    plan.m_leavers.clear();
    Offence offence;
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        const int cube = particles.cube(l);
        wrap.apply(set);
        const Int3 home = grid.lattice(cube);
        const std::span<const Real> xs = set.x(0);
        const std::span<const Real> ys = set.x(1);
        const std::span<const Real> zs = set.x(2);
        for (std::size_t p = 0; p < set.size(); ++p) {
            const int dest = locate(grid, Vec3(xs[p], ys[p], zs[p]));
            if (dest == cube) {
                continue;
            }
            if (dest < 0 || !adjacent(grid, home, grid.lattice(dest))) {
                offence.note(set, p, cube, dest);
                continue;
            }
            plan.m_leavers.push_back(MigrationPlan::Leaver{l, static_cast<int>(p), dest});
        }
    }

    // 2. One reduction decides for everyone: error, nothing to do, or move.
    long long local[2] = {static_cast<long long>(plan.m_leavers.size()), offence.count};
    long long global[2] = {0, 0};
    MPI_Allreduce(local, global, 2, MPI_LONG_LONG, MPI_SUM, plan.m_comm.raw());
    if (global[1] > 0) {
        throwCollectively(plan.m_comm, offence, global[1]);
    }
    MigrationStats stats;
    stats.leftGlobal = global[0];
    if (global[0] == 0) {
        return stats;
    }

    // 3. Pack leavers per destination rank; the last slot is this rank.
    const std::size_t numPeers = plan.m_peers.size();
    for (auto& b : plan.m_sendBuffers) {
        b.clear();
    }
    for (const MigrationPlan::Leaver& leaver : plan.m_leavers) {
        const int slot =
            plan.m_slotOfRank[static_cast<std::size_t>(partition.owner(leaver.destCube))];
        if (slot < 0) {
            throw InternalError("migrate: destination owner is not a neighbour rank");
        }
        std::vector<std::int64_t>& buffer = plan.m_sendBuffers[static_cast<std::size_t>(slot)];
        const std::size_t at = buffer.size();
        buffer.resize(at + kRecordWords);
        buffer[at] = leaver.destCube;
        particles.set(leaver.set)
            .pack(static_cast<std::size_t>(leaver.index), buffer.data() + at + 1);
    }

    // 4. Counts to and from every neighbour rank (zeros included), so both
    // sides know which payloads follow.
    std::vector<MPI_Request>& requests = plan.m_requests;
    requests.clear();
    const MPI_Comm comm = plan.m_comm.raw();
    for (std::size_t s = 0; s < numPeers; ++s) {
        plan.m_sendCounts[s] = static_cast<long long>(plan.m_sendBuffers[s].size() / kRecordWords);
        requests.emplace_back();
        MPI_Irecv(&plan.m_recvCounts[s], 1, MPI_LONG_LONG, plan.m_peers[s], kCountTag, comm,
                  &requests.back());
    }
    for (std::size_t s = 0; s < numPeers; ++s) {
        requests.emplace_back();
        MPI_Isend(&plan.m_sendCounts[s], 1, MPI_LONG_LONG, plan.m_peers[s], kCountTag, comm,
                  &requests.back());
    }
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);

    // 5. Payloads; remove the leavers and place same-rank movers meanwhile.
    requests.clear();
    for (std::size_t s = 0; s < numPeers; ++s) {
        const auto words = static_cast<std::size_t>(plan.m_recvCounts[s]) * kRecordWords;
        plan.m_recvBuffers[s].resize(words);
        if (words > 0) {
            requests.emplace_back();
            MPI_Irecv(plan.m_recvBuffers[s].data(), toInt(words, "migrate"), MPI_INT64_T,
                      plan.m_peers[s], kPayloadTag, comm, &requests.back());
        }
        stats.received += plan.m_recvCounts[s];
    }
    for (std::size_t s = 0; s < numPeers; ++s) {
        const std::vector<std::int64_t>& buffer = plan.m_sendBuffers[s];
        if (!buffer.empty()) {
            requests.emplace_back();
            MPI_Isend(buffer.data(), toInt(buffer.size(), "migrate"), MPI_INT64_T, plan.m_peers[s],
                      kPayloadTag, comm, &requests.back());
        }
        stats.sent += plan.m_sendCounts[s];
    }
    // Leavers are listed set by set, in scan order: compact each run.
    for (std::size_t first = 0; first < plan.m_leavers.size();) {
        const int l = plan.m_leavers[first].set;
        ParticleSet& set = particles.set(l);
        plan.m_keep.assign(set.size(), 1);
        std::size_t last = first;
        for (; last < plan.m_leavers.size() && plan.m_leavers[last].set == l; ++last) {
            plan.m_keep[static_cast<std::size_t>(plan.m_leavers[last].index)] = 0;
        }
        set.compact(plan.m_keep);
        first = last;
    }
    std::vector<std::uint8_t>& touched = plan.m_touched;
    touched.assign(static_cast<std::size_t>(particles.numSets()), 0);
    const std::vector<std::int64_t>& self = plan.m_sendBuffers[numPeers];
    stats.movedLocally = static_cast<long long>(self.size() / kRecordWords);
    placeRecords(particles, partition, self.data(), self.size() / kRecordWords, touched);
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
    for (std::size_t s = 0; s < numPeers; ++s) {
        placeRecords(particles, partition, plan.m_recvBuffers[s].data(),
                     plan.m_recvBuffers[s].size() / kRecordWords, touched);
    }

    // 6. Arrivals were appended: restore id order where anything arrived.
    for (int l = 0; l < particles.numSets(); ++l) {
        if (touched[static_cast<std::size_t>(l)] != 0) {
            particles.set(l).sortById();
        }
    }
    return stats;
}

MigrationStats migrateGlobal(ParticleContainer& particles, const CubeGrid& grid,
                             const Partition& from, const Partition& to, const Comm& comm) {
    if (!particles.matches(from)) {
        throw InternalError(
            "migrateGlobal: the particle container does not match the old partition");
    }
    checkPartition(from, comm, "migrateGlobal");
    checkPartition(to, comm, "migrateGlobal");
    std::vector<ParticleSet*> sources;
    for (int l = 0; l < particles.numSets(); ++l) {
        sources.push_back(&particles.set(l));
    }
    std::vector<std::int64_t> received;
    const MigrationStats stats =
        exchangeGlobal(sources, particles.cubes(), grid, to, comm, received);
    particles.reset(to);
    std::vector<std::uint8_t> touched(static_cast<std::size_t>(particles.numSets()), 0);
    placeRecords(particles, to, received.data(), received.size() / kRecordWords, touched);
    particles.sortById();
    return stats;
}

MigrationStats insertGlobal(ParticleContainer& particles, ParticleSet& loose, const CubeGrid& grid,
                            const Partition& partition, const Comm& comm) {
    if (!particles.matches(partition)) {
        throw InternalError("insertGlobal: the particle container does not match the partition");
    }
    checkPartition(partition, comm, "insertGlobal");
    std::vector<std::int64_t> received;
    const MigrationStats stats = exchangeGlobal({&loose}, {-1}, grid, partition, comm, received);
    std::vector<std::uint8_t> touched(static_cast<std::size_t>(particles.numSets()), 0);
    placeRecords(particles, partition, received.data(), received.size() / kRecordWords, touched);
    for (int l = 0; l < particles.numSets(); ++l) {
        if (touched[static_cast<std::size_t>(l)] != 0) {
            particles.set(l).sortById();
        }
    }
    return stats;
}

} // namespace cubefsi

namespace cubefsi {

MigrationStats moveSets(ParticleContainer& particles, const Partition& from, const Partition& to,
                        const Comm& comm) {
    if (!particles.matches(from)) {
        throw InternalError("moveSets: the particle container does not match the old partition");
    }
    checkPartition(from, comm, "moveSets");
    checkPartition(to, comm, "moveSets");
    std::vector<ParticleSet*> sources;
    std::vector<int> dest;
    for (int l = 0; l < particles.numSets(); ++l) {
        sources.push_back(&particles.set(l));
        dest.insert(dest.end(), particles.set(l).size(), particles.cube(l));
    }
    std::vector<std::int64_t> received;
    const MigrationStats stats = exchangeRecords(sources, dest, to, comm, received);
    particles.reset(to);
    // A cube's particles all come from its one old owner, in that set's
    // order, so appending them rebuilds each set exactly; no sort needed.
    std::vector<std::uint8_t> touched(static_cast<std::size_t>(particles.numSets()), 0);
    placeRecords(particles, to, received.data(), received.size() / kRecordWords, touched);
    return stats;
}

} // namespace cubefsi
