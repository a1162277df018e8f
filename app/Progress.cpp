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
    for (const Stage stage : simulation.stages()) {
        out << separator << simulation.stageName(stage);
        separator = " -> ";
    }
    out << "\n";
}

ProgressPrinter::ProgressPrinter(std::ostream& out, const Simulation& simulation, bool quiet)
    : m_out(out), m_simulation(simulation), m_quiet(quiet), m_firstStep(simulation.state().step),
      m_firstTime(simulation.state().time) {}

void ProgressPrinter::afterStep(const StepReport& r, double wall, bool force) {
    if (m_quiet) {
        return;
    }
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
    if (const SolidModel* solid = m_simulation.solid()) {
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

void printTimingSummary(std::ostream& out, const Comm& comm, const Simulation& simulation,
                        double io, double total, long long steps) {
    const CommCounters sent = commCounters(); // before this summary's own reductions
    std::vector<std::pair<std::string, double>> rows;
    for (const StageSeconds& stage : simulation.stageSeconds()) {
        rows.emplace_back(stage.name, stage.seconds);
    }
    rows.emplace_back("I/O (monitors, snapshots, checkpoints)", io);
    rows.emplace_back("  of all the above: halo exchange", sent.haloSeconds);
    rows.emplace_back("total run loop", total);
    out << "timing (wall seconds, min / max over " << comm.size() << " ranks):\n";
    char line[160];
    for (const auto& [name, seconds] : rows) {
        const double lo = comm.min(seconds);
        const double hi = comm.max(seconds);
        std::snprintf(line, sizeof line, "  %-40s %10.3f / %10.3f\n", name.c_str(), lo, hi);
        out << line;
    }
    std::snprintf(line, sizeof line, "  %-40s %10lld\n", "rebalances (partition.rebalance_every)",
                  simulation.rebalances());
    out << line;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double mib =
        static_cast<double>(usage.ru_maxrss) / 1024.0; // ru_maxrss is in KiB on Linux
    std::snprintf(line, sizeof line, "  %-40s %10.1f / %10.1f\n",
                  "peak resident memory per rank (MiB)", comm.min(mib), comm.max(mib));
    out << line;
    // What a rank sends per step (the scaling model's input).
    const double perStep = 1.0 / static_cast<double>(std::max(steps, 1LL));
    const std::pair<const char*, double> sends[] = {
        {"halo exchanges + accumulates", static_cast<double>(sent.haloCalls)},
        {"halo messages to other ranks", static_cast<double>(sent.haloMessages)},
        {"halo bytes to other ranks", sent.haloBytes},
        {"collectives (allreduce, allgather)", static_cast<double>(sent.collectives)},
        {"collective bytes contributed", sent.collectiveBytes}};
    out << "communication per step (min / max over ranks):\n";
    for (const auto& [name, count] : sends) {
        std::snprintf(line, sizeof line, "  %-40s %10.1f / %10.1f\n", name,
                      comm.min(count * perStep), comm.max(count * perStep));
        out << line;
    }
}

} // namespace cubefsi
