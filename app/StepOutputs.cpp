#include "app/StepOutputs.hpp"

#include "io/Checkpoint.hpp"

namespace cubefsi {

StepOutputs::StepOutputs(const CaseConfig& config, const Comm& comm, Simulation& simulation,
                         MonitorWriter& monitors, SnapshotWriter& snapshots, RunControl& control,
                         ProgressPrinter& progress, Timer& ioTimer)
    : m_config(config), m_comm(comm), m_simulation(simulation), m_monitors(monitors),
      m_snapshots(snapshots), m_control(control), m_progress(progress), m_ioTimer(ioTimer) {}

bool StepOutputs::afterStep(const StepReport& report, double wallSeconds) {
    const SimulationState& s = m_simulation.state();
    const bool finished = m_simulation.finished();
    RunControl::Decision d;
    {
        const ScopedTimer timedIo(m_ioTimer);
        if (s.step % m_config.monitors.everySteps == 0 || finished) {
            m_monitors.write(m_simulation, report, wallSeconds);
        }
        d = m_control.afterStep(s, finished, wallSeconds);
        if (m_snapshots.due(s, finished || d.stop)) {
            m_snapshots.write(m_simulation);
        }
        if (d.checkpoint) {
            m_lastCheckpoint = checkpointPath(m_config, s.step);
            writeCheckpoint(m_lastCheckpoint, s, m_config, m_comm);
            pruneCheckpoints(m_config, m_config.checkpoint.keep, m_comm);
            m_control.checkpointWritten(wallSeconds);
        }
    }
    if (d.stop) {
        m_stopped = d;
    }
    m_progress.afterStep(report, wallSeconds, finished || d.stop);
    return !d.stop;
}

} // namespace cubefsi
