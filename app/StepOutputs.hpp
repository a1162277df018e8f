// StepOutputs: what a run does after each step, in order: the monitors row
// (every monitors.every_steps and at the end), the stop and checkpoint
// decision (RunControl), a snapshot when due, a checkpoint when decided (the
// last checkpoint.keep kept), then the progress line. All but the progress
// line is timed as I/O. afterStep() is collective.
#pragma once

#include "app/Progress.hpp"
#include "app/RunControl.hpp"
#include "core/Simulation.hpp"
#include "core/base/Comm.hpp"
#include "core/base/Timer.hpp"
#include "io/MonitorWriter.hpp"
#include "io/SnapshotWriter.hpp"

#include <string>

namespace cubefsi {

class StepOutputs {
public:
    // Keeps references to all of its arguments.
    StepOutputs(const CaseConfig& config, const Comm& comm, Simulation& simulation,
                MonitorWriter& monitors, SnapshotWriter& snapshots, RunControl& control,
                ProgressPrinter& progress, Timer& ioTimer);

    // As Simulation::StepObserver: false when the run is to stop now.
    bool afterStep(const StepReport& report, double wallSeconds);

    // Why the run stopped early (stop false while it did not).
    const RunControl::Decision& stopped() const { return m_stopped; }
    // The last checkpoint written by this run ("" for none).
    const std::string& lastCheckpoint() const { return m_lastCheckpoint; }

private:
    const CaseConfig& m_config;
    const Comm& m_comm;
    Simulation& m_simulation;
    MonitorWriter& m_monitors;
    SnapshotWriter& m_snapshots;
    RunControl& m_control;
    ProgressPrinter& m_progress;
    Timer& m_ioTimer;
    RunControl::Decision m_stopped;
    std::string m_lastCheckpoint;
};

} // namespace cubefsi
