// The reference of the rank-independence tests: one computation on the whole
// communicator and the same computation on one rank.
#pragma once

#include "core/base/Comm.hpp"

#include <mpi.h>

#include <utility>

namespace cubefsi::test {

// {measure(world), measure(one rank)}. Every rank runs the one-rank
// computation on MPI_COMM_SELF, not rank 0 alone: HaloExchanger draws its
// message tags from a process-wide counter, so objects built on one rank
// only would put that rank's tags ahead of the others' and make a later
// parallel run in the same process deadlock. `measure(comm)` returns what
// the test compares (gathered fields, diagnostics), identical on every rank
// of `comm`; each rank then compares its own pair.
template <class Measure> auto parallelAndSerial(const Comm& world, Measure&& measure) {
    auto parallel = measure(world);
    const Comm self(MPI_COMM_SELF);
    auto serial = measure(self);
    return std::pair{std::move(parallel), std::move(serial)};
}

} // namespace cubefsi::test
