// RunControl: when a run writes checkpoints and when it stops early.
//   - SIGTERM, SIGINT and SIGUSR1 (what batch systems send before the time
//     limit) only set a flag; the run finishes its step, writes a checkpoint
//     and exits 0 with a message saying how to resume. Under mpirun only
//     SIGUSR1 reaches the ranks at once; mpirun answers SIGINT and SIGTERM
//     with SIGTERM to the ranks odls_base_sigkill_timeout seconds later and
//     SIGKILL as long again after that (docs/running.md, "Signals").
//   - time.walltime_limit: the same, when the next step might not fit.
//   - checkpoint.every_steps / every_time / every_minutes: periodic
//     checkpoints, the last checkpoint.keep kept.
// Decisions are taken on rank 0's clock and flags and shared, so every rank
// agrees. afterStep() is collective.
#pragma once

#include "core/base/Comm.hpp"
#include "core/base/TimeSchedule.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"

#include <string>

namespace cubefsi {

void installStopSignalHandlers();

class RunControl {
public:
    RunControl(const CaseConfig& config, const Comm& comm, double startTime);

    struct Decision {
        bool checkpoint = false;
        bool stop = false;
        std::string reason; // why the run stops ("SIGTERM", "time.walltime_limit")
    };
    // After every step; `wallSeconds` since the run started.
    Decision afterStep(const SimulationState& state, bool finished, double wallSeconds);
    void checkpointWritten(double wallSeconds) { m_lastCheckpointWall = wallSeconds; }
    bool checkpointsEnabled() const;

private:
    CaseConfig m_config;
    Comm m_comm;
    TimeSchedule m_everyTime;
    double m_lastCheckpointWall = 0.0;
    double m_lastWall = 0.0;
    double m_maxStepWall = 0.0;
};

} // namespace cubefsi
