#include "app/Progress.hpp"

#include "core/base/CommCounters.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace cubefsi {

void printStages(std::ostream& out, const Simulation& simulation) {
    out << "step stages:";
    const char* separator = " ";
    for (const StageTime& stage : simulation.stepStages()) {
        out << separator << stage.label;
        separator = " -> ";
    }
    out << "\n";
}

ProgressPrinter::ProgressPrinter(std::ostream& out, Simulation& simulation, bool quiet)
    : m_out(out), m_simulation(simulation), m_quiet(quiet), m_firstStep(simulation.state().step),
      m_firstTime(simulation.state().time) {}

void ProgressPrinter::afterStep(const StepReport& r, double wall, bool force) {
    const SimulationState& s = m_simulation.state();
    const CaseConfig& config = m_simulation.config();
    if (r.rebalance) {
        const RebalanceReport& b = *r.rebalance;
        std::ostringstream line; // its own stream: the progress stream's precision stays as it was
        line << "rebalanced at step " << b.step << ": particle imbalance " << std::setprecision(3)
             << b.particleImbalanceBefore << " -> " << b.particleImbalanceAfter << ", cells "
             << b.cellImbalanceBefore << " -> " << b.cellImbalanceAfter << ", " << b.cubesMoved
             << " cubes moved, " << b.seconds << " s\n";
        m_out << line.str() << std::flush;
    }
    if (m_quiet) {
        return; // a rebalance is reported even then: it changes what the run costs
    }
    const long long every = std::max(1LL, config.monitors.progressEvery);
    if (!force && s.step % every != 0) {
        return;
    }
    const double perStep = wall / static_cast<double>(std::max(1LL, s.step - m_firstStep));
    // Done so far towards t_end or towards max_steps, whichever ends the run first.
    double fraction = (s.time - m_firstTime) / (config.time.end - m_firstTime);
    if (config.time.maxSteps > m_firstStep) {
        fraction = std::max(fraction, static_cast<double>(s.step - m_firstStep) /
                                          static_cast<double>(config.time.maxSteps - m_firstStep));
    }
    fraction = std::min(fraction, 1.0);
    const double eta = fraction > 0.0 ? wall * (1.0 - fraction) / fraction : 0.0;
    const double maxDivergence = m_simulation.maxDivergence(); // collective
    m_out << "step " << std::setw(7) << s.step << "  t " << std::setprecision(5) << std::setw(9)
          << s.time << " / " << config.time.end << "  dt " << std::setprecision(3) << r.dt
          << "  poisson " << std::setw(3) << r.fluid.poisson.iterations << " it";
    if (config.fluid.viscousIntegration == ViscousIntegration::CrankNicolson) {
        m_out << "  viscous " << std::setw(2) << r.fluid.viscous.iterations << " it";
    }
    m_out << "  max|div| " << maxDivergence << "  " << std::setprecision(3) << perStep * 1e3
          << " ms/step  ETA " << std::setprecision(4) << eta << " s\n";
    if (Solid* solid = m_simulation.solid()) {
        // One line per body, with that body's own figures.
        const SolidDiagnostics d = solid->diagnostics(); // collective
        for (std::size_t b = 0; b < d.bodies.size(); ++b) {
            const SolidBodyDiagnostics& body = d.bodies[b];
            const Vec3& c = body.centroid;
            m_out << "    " << config.solids[b].name << ": centroid (" << std::setprecision(5)
                  << c[0] << ", " << c[1];
            if (s.dimension() == 3) {
                m_out << ", " << c[2];
            }
            m_out << ")  " << (s.dimension() == 3 ? "volume" : "area") << " on mesh (clipped) "
                  << std::setprecision(6) << body.clippedMeshVolume << "  det F ["
                  << std::setprecision(4) << body.detFMin << ", " << body.detFMax
                  << "]  max|sigma| " << body.maxStress << "\n";
        }
    }
    m_out << std::flush;
}

namespace {

// This rank's disjoint wall seconds of the run loop, in the order they run:
// the step's stages, rebalancing, then I/O.
std::vector<StageTime> loopRows(const Simulation& simulation, double io) {
    std::vector<StageTime> rows = simulation.stageTimes();
    rows.push_back({"io", "I/O (monitors, snapshots, checkpoints)", io});
    return rows;
}

double peakResidentMiB() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / 1024.0; // ru_maxrss is in KiB on Linux
}

// What a rank sent per step (the scaling model's input).
std::vector<std::pair<const char*, double>> sentPerStep(const CommCounters& sent, long long steps) {
    const double perStep = 1.0 / static_cast<double>(std::max(steps, 1LL));
    return {{"halo exchanges + accumulates", static_cast<double>(sent.haloCalls) * perStep},
            {"halo messages to other ranks", static_cast<double>(sent.haloMessages) * perStep},
            {"halo bytes to other ranks", sent.haloBytes * perStep},
            {"collectives (allreduce, allgather)", static_cast<double>(sent.collectives) * perStep},
            {"collective bytes contributed", sent.collectiveBytes * perStep}};
}

} // namespace

void printTimingSummary(std::ostream& out, const Comm& comm, const Simulation& simulation,
                        double io, double total, long long steps) {
    const CommCounters sent = commCounters(); // before this summary's own reductions
    std::vector<StageTime> rows = loopRows(simulation, io);
    if (simulation.config().fluid.viscousIntegration == ViscousIntegration::CrankNicolson) {
        // A part of the predictor, shown under it.
        const auto predictor = std::find_if(
            rows.begin(), rows.end(), [](const StageTime& row) { return row.id == "predictor"; });
        rows.insert(predictor + 1,
                    {"", "  of which implicit viscous", simulation.viscousSeconds()});
    }
    // Rows that are not stages (a part of one, sums) have no id.
    rows.push_back({"", "  of all the above: halo exchange", sent.haloSeconds});
    rows.push_back({"", "total run loop", total});
    out << "timing (wall seconds, min / max over " << comm.size()
        << " ranks; [the stage's id in timing.json]):\n";
    char line[200];
    for (const StageTime& row : rows) {
        const std::string id = row.id.empty() ? "" : "[" + row.id + "]";
        std::snprintf(line, sizeof line, "  %-40s %-24s %10.3f / %10.3f\n", row.label.c_str(),
                      id.c_str(), comm.min(row.seconds), comm.max(row.seconds));
        out << line;
    }
    std::snprintf(line, sizeof line, "  %-40s %24s %10lld\n",
                  "rebalances (partition.rebalance_every)", "", simulation.rebalances());
    out << line;
    std::snprintf(line, sizeof line, "  %-40s %24s %10.2f %%\n",
                  "largest particle imbalance at the checks", "",
                  100.0 * simulation.largestParticleImbalance());
    out << line;
    const double mib = peakResidentMiB();
    std::snprintf(line, sizeof line, "  %-40s %24s %10.1f / %10.1f\n",
                  "peak resident memory per rank (MiB)", "", comm.min(mib), comm.max(mib));
    out << line;
    out << "communication per step (min / max over ranks):\n";
    for (const auto& [name, count] : sentPerStep(sent, steps)) {
        std::snprintf(line, sizeof line, "  %-40s %24s %10.1f / %10.1f\n", name, "",
                      comm.min(count), comm.max(count));
        out << line;
    }
}

TimingRecord timingRecord(const Comm& comm, const Simulation& simulation, const CommCounters& sent,
                          double io, double total, long long steps) {
    const double ranks = static_cast<double>(comm.size());
    const auto reduced = [&](const std::string& name, double local) {
        return RankSpread{name, comm.max(local), comm.sum(local) / ranks};
    };
    TimingRecord record;
    for (const StageTime& row : loopRows(simulation, io)) {
        const RankSpread s = reduced(row.label, row.seconds);
        record.stages.push_back(StageSeconds{row.id, s.name, s.max, s.mean});
    }
    record.loopSeconds = reduced(record.loopSeconds.name, total);
    record.rebalances = simulation.rebalances();
    record.largestParticleImbalance = simulation.largestParticleImbalance();
    record.peakResidentMiB = reduced(record.peakResidentMiB.name, peakResidentMiB());
    const RankSpread halo = reduced("halo exchange", sent.haloSeconds);
    record.haloSecondsMax = halo.max;
    record.haloSecondsMean = halo.mean;
    for (const auto& [name, count] : sentPerStep(sent, steps)) {
        record.communicationPerStep.push_back(reduced(name, count));
    }
    return record;
}

} // namespace cubefsi
