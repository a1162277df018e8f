// Where each cube's particles go in a global particle data set: particles are
// stored by cube id, and inside a cube in the set's (id) order. offsets[c] is
// the first row of cube c (offsets.back() the total); rows are this rank's
// blocks, in its cubes' (increasing id) order. Collective.
#pragma once

#include "core/base/Comm.hpp"
#include "io/Hdf5.hpp"
#include "particles/ParticleContainer.hpp"

#include <vector>

namespace cubefsi {

struct ParticleRows {
    std::vector<long long> offsets;
    hdf5::RowBlocks rows;
    long long total() const { return offsets.back(); }
};

inline ParticleRows particleRows(const ParticleContainer& particles, int numCubes,
                                 const Comm& comm) {
    ParticleRows out;
    std::vector<long long> counts(static_cast<std::size_t>(numCubes), 0);
    for (int l = 0; l < particles.numSets(); ++l) {
        counts[static_cast<std::size_t>(particles.cube(l))] =
            static_cast<long long>(particles.set(l).size());
    }
    MPI_Allreduce(MPI_IN_PLACE, counts.data(), numCubes, MPI_LONG_LONG, MPI_SUM, comm.raw());
    out.offsets.assign(counts.size() + 1, 0);
    for (std::size_t c = 0; c < counts.size(); ++c) {
        out.offsets[c + 1] = out.offsets[c] + counts[c];
    }
    for (int l = 0; l < particles.numSets(); ++l) {
        out.rows.first.push_back(
            static_cast<hsize_t>(out.offsets[static_cast<std::size_t>(particles.cube(l))]));
        out.rows.count.push_back(particles.set(l).size());
    }
    return out;
}

} // namespace cubefsi
