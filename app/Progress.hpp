// Progress: what a run prints while and after it runs, on rank 0: the step's
// stages at start-up, a progress line every monitors.progress_every steps
// (one more line per body), a line per rebalance, and the timing summary.
// The calls that reduce over ranks are collective; the text goes to `out`,
// which is a null stream on the other ranks.
#pragma once

#include "core/Simulation.hpp"
#include "core/base/Comm.hpp"
#include "core/base/CommCounters.hpp"
#include "io/RunRecord.hpp"

#include <ostream>

namespace cubefsi {

// "step stages: particle velocity -> predictor -> ..." (the stages this case runs).
void printStages(std::ostream& out, const Simulation& simulation);

class ProgressPrinter {
public:
    // quiet: no progress lines (rebalances are still reported). The ETA comes from whichever limit
    // (t_end or time.max_steps) ends the run first, counted from the simulation's state now.
    ProgressPrinter(std::ostream& out, Simulation& simulation, bool quiet);

    // After each step, with run()'s wall seconds. Collective (max |div| and
    // the body figures are reductions), on every rank alike. force: print
    // now whatever the step (the last step of a run, or a stop).
    void afterStep(const StepReport& report, double wallSeconds, bool force);

private:
    std::ostream& m_out;
    Simulation& m_simulation;
    bool m_quiet;
    long long m_firstStep;
    double m_firstTime;
};

// Per-stage wall seconds, min and max over the ranks, I/O and the run loop's
// total, memory and the communication per step. Collective.
void printTimingSummary(std::ostream& out, const Comm& comm, const Simulation& simulation,
                        double ioSeconds, double totalSeconds, long long steps);

// The same figures as max and mean over the ranks, for timing.json (disjoint
// stages, I/O the last). `sent`: the communication counters taken before the
// table's reductions. Collective.
TimingRecord timingRecord(const Comm& comm, const Simulation& simulation, const CommCounters& sent,
                          double ioSeconds, double totalSeconds, long long steps);

} // namespace cubefsi
