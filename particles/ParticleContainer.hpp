// ParticleContainer: the particles of every cube this rank owns, one
// ParticleSet per owned cube, in the Partition's local cube order (increasing
// cube id), so that set(partition.localIndex(cube)) is that cube's set, the
// same indexing as a Field. "For each cube I own" reaches particles and fields
// the same way. The container remembers which cubes it was built for, so
// migration can check that it is handed the partition it matches.
// Everything is local except globalCount() and globalCountPerCube(), which are
// collective over the communicator.
#pragma once

#include "cube/Partition.hpp"
#include "particles/ParticleSet.hpp"

#include <cstddef>
#include <vector>

namespace cubefsi {

class Comm;

class ParticleContainer {
public:
    ParticleContainer() = default;
    explicit ParticleContainer(const Partition& partition);

    // Drops every particle and rebuilds empty sets for partition's cubes.
    void reset(const Partition& partition);

    int numSets() const { return static_cast<int>(m_sets.size()); }
    ParticleSet& set(int localIndex) { return m_sets[static_cast<std::size_t>(localIndex)]; }
    const ParticleSet& set(int localIndex) const {
        return m_sets[static_cast<std::size_t>(localIndex)];
    }
    // Global id of the cube whose particles set(localIndex) holds.
    int cube(int localIndex) const { return m_cubes[static_cast<std::size_t>(localIndex)]; }
    const std::vector<int>& cubes() const { return m_cubes; }
    // True when the sets are exactly partition.myCubes(), in that order.
    bool matches(const Partition& partition) const { return m_cubes == partition.myCubes(); }

    std::size_t localCount() const;
    long long globalCount(const Comm& comm) const;
    // Particles per cube for the whole lattice (e.g. a particle weight for
    // Partition::build), identical on every rank.
    std::vector<long long> globalCountPerCube(const Comm& comm, int numCubes) const;

    void sortById();

private:
    std::vector<int> m_cubes;
    std::vector<ParticleSet> m_sets;
};

} // namespace cubefsi
