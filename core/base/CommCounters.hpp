// CommCounters: what this process sent, counted where it is sent (halo
// exchanges and accumulates, collectives), for the timing summary and the
// scaling model (scripts/bench/scaling_model.py). Process-wide, like a
// profiler's counters; plain increments, no MPI. Reset by whoever reports.
#pragma once

namespace cubefsi {

struct CommCounters {
    long long haloCalls = 0;    // exchange()/start() and accumulate() calls
    long long haloMessages = 0; // point-to-point messages to other ranks
    double haloBytes = 0.0;     // their payload
    double haloSeconds = 0.0;   // wall time in every HaloExchanger (state, solid, multigrid levels)
    long long collectives = 0;  // allreduce / allgather calls
    double collectiveBytes = 0.0; // each call's contribution per rank
};

inline CommCounters& commCounters() {
    static CommCounters counters;
    return counters;
}

inline void countCollective(double bytes) {
    CommCounters& c = commCounters();
    ++c.collectives;
    c.collectiveBytes += bytes;
}

} // namespace cubefsi
