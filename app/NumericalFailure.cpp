#include "app/NumericalFailure.hpp"

namespace cubefsi {

void writeFailureState(const NumericalError& error, const Simulation& simulation,
                       SnapshotWriter& snapshots, const Comm& comm, std::ostream& out,
                       const std::string& casePath, const std::string& lastCheckpoint) {
    const SimulationState& s = simulation.state();
    out << "numerical failure at step " << s.step << ", t = " << s.time << "\n";
    try {
        const std::string path = snapshots.writeFailure(simulation, error.what());
        out << "failure state written to " << path << " (the last time of the snapshot series)\n";
    } catch (const Error& e) {
        // The numerical error stays the run's verdict (exit 3).
        out << "the failure state could not be written: " << e.what() << "\n";
    }
    if (!lastCheckpoint.empty()) {
        out << "last good checkpoint " << lastCheckpoint << "; continue from it with: mpirun -n "
            << comm.size() << " cubefsi " << casePath << " --restart " << lastCheckpoint << "\n";
    }
    out << std::flush;
}

} // namespace cubefsi
