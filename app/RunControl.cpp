#include "app/RunControl.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <string>

namespace cubefsi {

namespace {

volatile std::sig_atomic_t g_stopSignal = 0;

extern "C" void onStopSignal(int signal) {
    g_stopSignal = signal;
}

// mpirun sets OMPI_COMM_WORLD_SIZE for every process it starts; read at
// load time, before MPI_Init can change the environment.
const bool g_startedByMpirun = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr;

std::string signalName(int signal) {
    switch (signal) {
    case SIGTERM:
        // mpirun cannot forward SIGINT or SIGTERM: it answers both by
        // sending the ranks SIGTERM (after odls_base_sigkill_timeout
        // seconds, and SIGKILL as long again later), so the user may have
        // pressed Ctrl-C.
        return g_startedByMpirun ? "SIGTERM (mpirun turns SIGINT and SIGTERM into SIGTERM)"
                                 : "SIGTERM";
    case SIGINT:
        return "SIGINT";
    case SIGUSR1:
        return "SIGUSR1";
    default:
        return "a signal";
    }
}

} // namespace

void installStopSignalHandlers() {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    for (const int s : {SIGTERM, SIGINT, SIGUSR1}) {
        sigaction(s, &action, nullptr);
    }
}

RunControl::RunControl(const CaseConfig& config, const Comm& comm, double startTime)
    : m_config(config), m_comm(comm), m_everyTime(config.checkpoint.everyTime, startTime) {}

bool RunControl::checkpointsEnabled() const {
    const CheckpointConfig& c = m_config.checkpoint;
    return c.everySteps > 0 || c.everyTime > 0.0 || c.everyMinutes > 0.0;
}

RunControl::Decision RunControl::afterStep(const SimulationState& state, bool finished,
                                           double wallSeconds) {
    Decision d;
    const CheckpointConfig& c = m_config.checkpoint;
    m_maxStepWall = std::max(m_maxStepWall, wallSeconds - m_lastWall);
    m_lastWall = wallSeconds;
    // Rank 0 decides on its clock and signal flag; a signal that reaches any
    // rank counts.
    int signal = static_cast<int>(g_stopSignal);
    MPI_Allreduce(MPI_IN_PLACE, &signal, 1, MPI_INT, MPI_MAX, m_comm.raw());
    int flags[2] = {0, 0}; // walltime reached, every_minutes due
    if (m_comm.isRoot()) {
        const double limit = m_config.time.walltimeLimit;
        // Stop while two more of the slowest steps still fit.
        flags[0] = limit > 0.0 && wallSeconds + 2.0 * m_maxStepWall >= limit;
        flags[1] =
            c.everyMinutes > 0.0 && wallSeconds - m_lastCheckpointWall >= 60.0 * c.everyMinutes;
    }
    MPI_Bcast(flags, 2, MPI_INT, 0, m_comm.raw());
    const bool timeDue = m_everyTime.due(state.time); // simulated time: the same on every rank
    if (signal != 0) {
        d.stop = true;
        d.reason = signalName(signal);
    } else if (flags[0]) {
        d.stop = true;
        d.reason = "time.walltime_limit";
    }
    d.checkpoint = d.stop || flags[1] || timeDue ||
                   (c.everySteps > 0 && state.step % c.everySteps == 0) ||
                   (finished && checkpointsEnabled());
    return d;
}

} // namespace cubefsi
