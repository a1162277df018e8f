#include "app/RunChecks.hpp"

#include "core/base/Error.hpp"
#include "io/CaseReader.hpp"
#include "io/MonitorWriter.hpp"

#include <cmath>
#include <ostream>
#include <string>

namespace cubefsi {

void checkRestartHasWork(const CaseConfig& config, const CheckpointHeader& checkpoint) {
    const TimeConfig& t = config.time;
    const std::string at = "the checkpoint is at step " + std::to_string(checkpoint.step) +
                           ", t = " + formatNumber(checkpoint.time);
    // The same test as Simulation::finished(), so that a refused restart is
    // exactly one that would end without a step.
    if (checkpoint.time >= t.end * (1.0 - 1e-14)) {
        throw InputError(
            "time.end = " + formatNumber(t.end) + " is not after the checkpoint's time: " + at +
            ", so the restart has nothing to do; run longer with e.g. --set time.end=" +
            formatNumber(std::ceil(2.0 * checkpoint.time)));
    }
    if (t.maxSteps > 0 && checkpoint.step >= t.maxSteps) {
        throw InputError(
            "time.max_steps = " + std::to_string(t.maxSteps) +
            " is not after the checkpoint's step: " + at +
            ", so the restart has nothing to do; run longer with e.g. --set time.max_steps=" +
            std::to_string(2 * checkpoint.step));
    }
}

void checkDryRunFiles(std::ostream& out, const CommandLine& cl, const CaseConfig& config,
                      const Comm& comm) {
    if (!cl.restart.empty()) {
        const std::string file =
            cl.restart == "latest" ? latestCheckpoint(config, comm) : cl.restart;
        checkRestartHasWork(config, readCheckpointHeader(file, comm));
    }
    const std::string note = checkOutputDirectory(config, comm, !cl.restart.empty());
    if (!note.empty()) {
        out << "note (the run itself would stop with exit 2): " << note << "\n";
    }
}

} // namespace cubefsi
