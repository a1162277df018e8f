// Migration: moves particles to the cube that contains them after they moved.
// A particle's cube is grid.cubeContaining(x) after x is wrapped into the
// domain in every periodic direction (the wrap changes x in place; X is never
// wrapped: it is the reference map, a label in the initial configuration).
//
// migrate() is the every-step, neighbours-only form. Its MigrationPlan is
// built once per (grid, partition): the set of neighbour ranks (owners of the
// 26/8 neighbours of my cubes, a symmetric relation, so both sides of every
// message know each other), and reusable send lists and buffers. Per call:
// each particle's destination is found; a particle outside a non-periodic
// face, with a non-finite position, or whose destination is neither its cube
// nor one of that cube's neighbours is an error (moved more than one cube in a
// step: CFL violation). One global reduction counts leavers and errors: on an
// error EVERY rank throws the same NumericalError (naming the lowest-id
// offender), and when nobody leaves anywhere migrate() returns at once.
// Otherwise same-rank moves are done directly and each neighbour rank gets
// one count message and one payload message (Irecv/Isend), even when empty.
//
// migrateGlobal() is the any-rank form, for a change of owners (rebalancing,
// restart on another rank count): counts by MPI_Alltoall, payload by
// MPI_Alltoallv; the container is rebuilt for the new partition. It has no
// one-cube limit but the same domain check. insertGlobal() sends a loose set
// of particles, held on any rank, to the owners of their cubes (seeding from
// a file, reading a checkpoint).
//
// moveSets() hands whole cube sets to new owners, unchanged: no particle is
// relocated, so each set is on return exactly what it was.
//
// All four are collective over the communicator. On return of the other three
// every particle is in the set of the cube containing it, and every touched
// set is sorted by id,
// so the order of a cube's particles depends neither on the partition nor on
// the history of moves. F and sigma are not sent (recomputed every step).
#pragma once

#include "core/base/Comm.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"
#include "particles/ParticleContainer.hpp"

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace cubefsi {

struct MigrationStats {
    long long sent = 0;         // particles this rank sent to other ranks
    long long received = 0;     // particles this rank received from other ranks
    long long movedLocally = 0; // particles moved between two cubes of this rank
    long long leftGlobal = 0;   // particles that changed cube, all ranks (migrate() only)
};

// The periodic image of x inside the domain in every periodic direction;
// other directions untouched. Local.
Vec3 wrapIntoDomain(const CubeGrid& grid, const Vec3& x);

class MigrationPlan {
public:
    // The grid and partition must outlive the plan; rebuild the plan whenever
    // the partition changes.
    MigrationPlan(const CubeGrid& grid, const Partition& partition, const Comm& comm);
    MigrationPlan(const MigrationPlan&) = delete;
    MigrationPlan& operator=(const MigrationPlan&) = delete;

    const CubeGrid& grid() const { return m_grid; }
    const Partition& partition() const { return m_partition; }
    // Ranks owning a neighbour cube of one of mine, increasing, without me.
    const std::vector<int>& neighbourRanks() const { return m_peers; }

private:
    friend MigrationStats migrate(ParticleContainer& particles, MigrationPlan& plan);

    // One particle leaving its cube (per call).
    struct Leaver {
        int set;      // local index of the cube it leaves
        int index;    // position in that set
        int destCube; // global id of the cube it enters
    };

    const CubeGrid& m_grid;
    const Partition& m_partition;
    Comm m_comm;
    std::vector<int> m_peers;
    std::vector<int> m_slotOfRank; // rank -> index in m_peers; m_peers.size() = me; -1 otherwise
    // Reused between calls so a step allocates nothing once warmed up.
    std::vector<Leaver> m_leavers;
    std::vector<std::vector<std::int64_t>> m_sendBuffers; // per slot, last = same rank
    std::vector<std::vector<std::int64_t>> m_recvBuffers; // per peer
    std::vector<long long> m_sendCounts;
    std::vector<long long> m_recvCounts;
    std::vector<std::uint8_t> m_keep;
    std::vector<std::uint8_t> m_touched;
    std::vector<MPI_Request> m_requests;
};

// Every-step migration to neighbour cubes. particles must match
// plan.partition(). Collective.
MigrationStats migrate(ParticleContainer& particles, MigrationPlan& plan);

// Moves particles from the cubes of `from` (which particles must match) to
// the owners under `to` of the cubes containing them; on return particles
// matches `to`. Collective.
MigrationStats migrateGlobal(ParticleContainer& particles, const CubeGrid& grid,
                             const Partition& from, const Partition& to, const Comm& comm);

// Moves every cube's whole set, as it is, to the cube's owner under `to`
// (whatever the particles' positions; the sets keep their order); on return
// particles matches `to`. For a change of owners of cubes whose particles
// are already where they belong (rebalancing): no search, no domain check.
// Collective.
MigrationStats moveSets(ParticleContainer& particles, const Partition& from, const Partition& to,
                        const Comm& comm);

// Sends each particle of `loose` (any particles, on any rank) to the owner of
// the cube containing it and adds it there; particles must match partition.
// loose is left empty. Collective.
MigrationStats insertGlobal(ParticleContainer& particles, ParticleSet& loose, const CubeGrid& grid,
                            const Partition& partition, const Comm& comm);

} // namespace cubefsi
