#include "particles/ParticleContainer.hpp"

#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"

namespace cubefsi {

ParticleContainer::ParticleContainer(const Partition& partition) {
    reset(partition);
}

void ParticleContainer::reset(const Partition& partition) {
    m_cubes = partition.myCubes();
    m_sets.assign(m_cubes.size(), ParticleSet{});
}

std::size_t ParticleContainer::localCount() const {
    std::size_t n = 0;
    for (const ParticleSet& s : m_sets) {
        n += s.size();
    }
    return n;
}

long long ParticleContainer::globalCount(const Comm& comm) const {
    return comm.sum(static_cast<long long>(localCount()));
}

std::vector<long long> ParticleContainer::globalCountPerCube(const Comm& comm, int numCubes) const {
    std::vector<long long> local(static_cast<std::size_t>(numCubes), 0);
    for (std::size_t l = 0; l < m_sets.size(); ++l) {
        if (m_cubes[l] < 0 || m_cubes[l] >= numCubes) {
            throw InternalError("ParticleContainer::globalCountPerCube: cube id out of range");
        }
        local[static_cast<std::size_t>(m_cubes[l])] = static_cast<long long>(m_sets[l].size());
    }
    std::vector<long long> global(local.size(), 0);
    MPI_Allreduce(local.data(), global.data(), numCubes, MPI_LONG_LONG, MPI_SUM, comm.raw());
    return global;
}

void ParticleContainer::sortById() {
    for (ParticleSet& s : m_sets) {
        s.sortById();
    }
}

} // namespace cubefsi
