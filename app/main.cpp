// cubefsi: the main program. Reads and validates the case on every rank (the
// text is read once, on rank 0, and broadcast), builds the mesh and its
// partition, and runs. Errors end the run with one message on rank 0 and the
// documented exit status; nothing is written before the input is validated.
#include "app/CommandLine.hpp"
#include "app/Decomposition.hpp"
#include "app/MemoryEstimate.hpp"
#include "app/NumericalFailure.hpp"
#include "app/Progress.hpp"
#include "app/RestartCase.hpp"
#include "app/RunChecks.hpp"
#include "app/RunControl.hpp"
#include "app/StepOutputs.hpp"
#include "core/Simulation.hpp"
#include "core/base/Comm.hpp"
#include "core/base/CommCounters.hpp"
#include "core/base/Error.hpp"
#include "core/base/Log.hpp"
#include "core/base/Timer.hpp"
#include "core/base/Version.hpp"
#include "core/state/MeshSetup.hpp"
#include "cube/Partition.hpp"
#include "io/CaseConfig.hpp"
#include "io/CaseReference.hpp"
#include "io/Checkpoint.hpp"
#include "io/MonitorWriter.hpp"
#include "io/RunRecord.hpp"
#include "io/SnapshotWriter.hpp"

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace cubefsi;

namespace {

// Rank 0 reads the file; every rank gets the text or the same InputError.
std::string readCaseText(const Comm& comm, const std::string& path) {
    std::string text;
    std::string problem;
    if (comm.isRoot()) {
        std::error_code ec;
        std::ifstream in;
        if (std::filesystem::is_directory(path, ec)) {
            // A directory opens on Linux and reads as empty text.
            problem = "'" + path + "' is a directory, not a case file";
        } else {
            in.open(path, std::ios::binary);
            std::ostringstream s;
            s << in.rdbuf();
            text = s.str();
            if (!in) {
                problem = "cannot read case file '" + path + "'";
            }
        }
    }
    comm.broadcast(problem);
    if (!problem.empty()) {
        throw InputError(problem);
    }
    comm.broadcast(text);
    return text;
}

int run(const Comm& comm, int argc, char** argv) {
    const double programStart = MPI_Wtime();
    const CommandLine cl = parseCommandLine(argc, argv);
    std::ostream& out = rootOut(comm);
    if (cl.help) {
        out << usageText();
        return ExitOk;
    }
    if (cl.version) {
        out << "cubefsi " << cubefsiVersion() << "\n";
        return ExitOk;
    }
    if (cl.caseReference) {
        out << caseReferenceMarkdown();
        return ExitOk;
    }
    CaseConfig config = parseCase(readCaseText(comm, cl.casePath), cl.casePath, cl.overrides);
    if (cl.printOutputDirectory) {
        out << config.output.directory << "\n";
        return ExitOk;
    }
    // A restart runs the case stored in its checkpoint (read before anything
    // is written), with this command line's --set on top.
    std::string restartFile;
    if (!cl.restart.empty()) {
        restartFile = cl.restart == "latest" ? latestCheckpoint(config, comm) : cl.restart;
        const CheckpointHeader header = readCheckpointHeader(restartFile, comm);
        config = restartCase(config, header, restartFile, cl.overrides, out);
        checkRestartHasWork(config, header);
    }
    const int ranks = cl.dryRun && cl.dryRunRanks > 0 ? cl.dryRunRanks : comm.size();
    validateForRanks(config, ranks);
    for (const std::string& warning : caseWarnings(config)) {
        out << "warning: " << warning << "\n";
    }
    CubeGrid grid = makeGrid(config);

    if (cl.dryRun) {
        // A hypothetical rank count is partitioned serially on rank 0.
        if (cl.dryRunRanks > 0) {
            if (comm.isRoot()) {
                std::vector<long long> particles;
                const Partition part(grid, partitionOwners(config, grid, ranks, &particles), ranks,
                                     0);
                printDecomposition(out, config, grid, part, particles);
            }
        } else {
            std::vector<long long> particles;
            const Partition part = buildPartition(config, grid, comm, &particles);
            printDecomposition(out, config, grid, part, particles);
        }
        checkDryRunFiles(out, cl, config, comm);
        out << "dry run: case is valid\n";
        return ExitOk;
    }

    std::vector<long long> particles;
    checkMemoryFits(comm, config, grid); // before partitioning a run far too large
    Partition partition = buildPartition(config, grid, comm, &particles);
    checkMemoryFits(comm, config, grid, &partition, particles);
    if (!cl.quiet) {
        printDecomposition(out, config, grid, partition, particles);
    }
    prepareOutputDirectory(config, comm, !restartFile.empty());
    const Simulation::Start start =
        restartFile.empty() ? Simulation::Start::Fresh : Simulation::Start::FromCheckpoint;
    Simulation simulation(config, comm, std::move(partition), start);
    if (!restartFile.empty()) {
        const CheckpointHeader h = readCheckpoint(restartFile, simulation.state(), config, comm);
        simulation.restored();
        out << "restarted from " << restartFile << ": step " << h.step << ", t = " << h.time
            << " (written by " << h.ranks << " ranks)\n";
    }
    const long long resumeStep = restartFile.empty() ? -1 : simulation.state().step;
    MonitorWriter monitors(config, comm, resumeStep);
    SnapshotWriter snapshots(config, comm, resumeStep);
    if (snapshots.due(simulation.state(), restartFile.empty())) {
        snapshots.write(simulation); // the initial state of a fresh run
    }
    RunControl control(config, comm, simulation.state().time);
    installStopSignalHandlers();
    Timer ioTimer;
    commCounters() = CommCounters{};
    const long long firstStep = simulation.state().step;
    if (!cl.quiet) {
        printStages(out, simulation);
    }
    ProgressPrinter progress(out, simulation, cl.quiet);
    const double loopStart = MPI_Wtime();
    // Timing table, then run.json and timing.json (collective).
    const auto finishRecords = [&](const std::string& status, const std::string& reason,
                                   int exitCode) {
        const CommCounters sent = commCounters();
        const long long steps = simulation.state().step - firstStep;
        const double loopSeconds = MPI_Wtime() - loopStart;
        printTimingSummary(out, comm, simulation, ioTimer.seconds(), loopSeconds, steps);
        const TimingRecord timing =
            timingRecord(comm, simulation, sent, ioTimer.seconds(), loopSeconds, steps);
        const RunRecord record{config.name,
                               toYaml(config),
                               cl.casePath,
                               restartFile,
                               comm.size(),
                               firstStep,
                               simulation.state().step,
                               simulation.state().time,
                               MPI_Wtime() - programStart,
                               status,
                               reason,
                               exitCode};
        return writeRunRecord(config.output.directory, record, timing, comm);
    };
    StepOutputs outputs(config, comm, simulation, monitors, snapshots, control, progress, ioTimer);
    try {
        simulation.run(
            [&](const StepReport& r, double wall) { return outputs.afterStep(r, wall); });
    } catch (const NumericalError& e) {
        // Thrown on every rank together: the failure state is written
        // collectively, the error itself is printed by main().
        {
            const ScopedTimer timedIo(ioTimer);
            writeFailureState(e, simulation, snapshots, comm, out, cl.casePath,
                              outputs.lastCheckpoint().empty() ? restartFile
                                                               : outputs.lastCheckpoint());
        }
        const std::string problem = finishRecords("numerical failure", e.what(), ExitNumerical);
        if (!problem.empty()) {
            out << "warning: run record not written: " << problem
                << "\n"; // the numerical error comes first
        }
        throw;
    }
    const SimulationState& state = simulation.state();
    const RunControl::Decision& stopped = outputs.stopped();
    const std::string& lastCheckpoint = outputs.lastCheckpoint();
    const std::string status = !stopped.stop ? "finished"
                               : stopped.reason == "time.walltime_limit"
                                   ? "stopped by walltime limit"
                                   : "stopped by signal";
    const std::string recordProblem = finishRecords(status, stopped.reason, ExitOk);
    if (!recordProblem.empty() && !stopped.stop) {
        throw IoError(recordProblem);
    }
    if (!recordProblem.empty()) {
        out << "warning: run record not written: " << recordProblem
            << "\n"; // the checkpoint is what counts
    }
    if (stopped.stop) {
        out << "stopped by " << stopped.reason << " at step " << state.step
            << ", t = " << state.time << "; checkpoint " << lastCheckpoint
            << "\nresume with: mpirun -n " << comm.size() << " cubefsi " << cl.casePath
            << " --restart " << lastCheckpoint << "\n";
        return ExitOk;
    }
    out << "finished: " << state.step << " steps, t = " << state.time << "; monitors in "
        << monitors.path();
    if (snapshots.enabled()) {
        out << "; ParaView: " << snapshots.fieldsXdmfPath();
    }
    if (!lastCheckpoint.empty()) {
        out << "; last checkpoint " << lastCheckpoint;
    }
    out << "\n";
    return ExitOk;
}

} // namespace

int main(int argc, char** argv) {
    // A file-size limit (ulimit -f) then fails the write with EFBIG, which the
    // writers report, instead of killing the process mid-file.
    std::signal(SIGXFSZ, SIG_IGN);
    MpiSession mpi(&argc, &argv);
    const Comm comm;
    try {
        return run(comm, argc, argv);
    } catch (const Error& e) {
        // Input errors are found identically on every rank: rank 0 speaks.
        // One write per line (std::cerr is unbuffered, and mpirun forwards
        // stdout and stderr separately): a line written in pieces can be
        // split by the other stream's output where the two are merged.
        if (comm.isRoot()) {
            std::cout << std::flush;
            std::cerr << (std::string("cubefsi: error: ") + e.what() + "\n") << std::flush;
        }
        return e.code();
    } catch (const std::exception& e) {
        std::cout << std::flush;
        std::cerr << ("cubefsi: internal error on rank " + std::to_string(comm.rank()) + ": " +
                      e.what() + "\n")
                  << std::flush;
        MPI_Abort(comm.raw(), ExitInternal);
    }
    return ExitInternal;
}
