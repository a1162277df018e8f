// RunRecord: the machine-readable record of a run, written by rank 0 into the
// output directory at its end (finished, stopped, or failed numerically):
//   run.json    what was run (the case as YAML after --set), by which version,
//               on how many ranks, from which step to which, and how it ended;
//   timing.json the wall seconds per stage (max and mean over the ranks), the
//               peak resident memory per rank and the communication per step.
// Scripts (scripts/validate.py, scripts/bench/) read these instead of the
// human text on stdout. The layout is described in docs/output.md. The
// record knows nothing of how the stages are timed: callers hand it plain
// (name, max, mean) rows, already reduced over the ranks.
#pragma once

#include "core/base/Comm.hpp"

#include <string>
#include <vector>

namespace cubefsi {

// One row of the timing table, reduced over the ranks.
struct StageSeconds {
    std::string id;   // stable (scripts key on it)
    std::string name; // the label people read
    double max = 0.0;
    double mean = 0.0;
    long long calls = -1; // how often the stage ran; < 0 = not counted (left out of timing.json)
};

// A per-rank quantity reduced over the ranks.
struct RankSpread {
    std::string name;
    double max = 0.0;
    double mean = 0.0;
};

struct TimingRecord {
    // Disjoint stages of the run loop, in the order they run; their sum is at
    // most the loop's wall time.
    std::vector<StageSeconds> stages;
    RankSpread loopSeconds{"total run loop"};
    long long rebalances = 0;
    double largestParticleImbalance = 0.0; // at the rebalancing checks, before their rebalances
    RankSpread peakResidentMiB{"peak resident memory per rank (MiB)"};
    // Time and traffic of the halo exchanges and collectives: the time is
    // spent inside the stages, the counts are per step.
    double haloSecondsMax = 0.0;
    double haloSecondsMean = 0.0;
    std::vector<RankSpread> communicationPerStep;
};

struct RunRecord {
    std::string caseName;
    std::string caseYaml;    // the case as run (every key, --set applied)
    std::string caseSource;  // the case file named on the command line
    std::string restartFrom; // the checkpoint the run started from ("" = fresh)
    int ranks = 1;
    long long startStep = 0;
    long long endStep = 0;
    double endTime = 0.0;
    double wallSeconds = 0.0; // since the program started
    std::string
        status; // "finished", "stopped by signal", "stopped by walltime limit", "numerical failure"
    std::string reason; // the signal, or the error message ("" when finished)
    int exitCode = 0;   // the exit status the run ends with (core/base/Error.hpp)
};

// The JSON texts (exposed for tests and for the writer below).
std::string runJson(const RunRecord& run);
std::string timingJson(const TimingRecord& timing, int ranks);

// Collective. Rank 0 replaces `directory`/run.json and timing.json
// atomically (io/TextFile); returns "" or what went wrong, the same on every
// rank.
std::string writeRunRecord(const std::string& directory, const RunRecord& run,
                           const TimingRecord& timing, const Comm& comm);

} // namespace cubefsi
