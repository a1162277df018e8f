// MonitorWriter: the per-step CSV monitor of a run (docs/method.md),
// written by rank 0 to <output.directory>/monitors.csv. One header line
// naming every column with its unit, then one row every monitors.every_steps
// steps. Construction is collective (it checks, on rank 0, that it will not
// overwrite another run's file unless output.overwrite is set, and every
// rank gets the same verdict); write() is collective (diagnostics reduce).
#pragma once

#include "core/Simulation.hpp"
#include "core/base/Comm.hpp"
#include "core/state/CaseParameters.hpp"

#include <fstream>
#include <string>
#include <vector>

namespace cubefsi {

class MonitorWriter {
public:
    // resumeStep >= 0 (a restart): keeps the existing file's header and its
    // rows up to that step, and appends after them (no duplicate rows).
    MonitorWriter(const CaseConfig& config, const Comm& comm, long long resumeStep = -1);

    const std::string& path() const { return m_path; }
    // Appends one row for the current state (every rank must call).
    // Non-const: the solid's gaps are measured first when no stage did (Solid::diagnostics).
    void write(Simulation& simulation, const StepReport& report, double wallSeconds);

private:
    // Rank 0: opens the file (see the constructor); "" or what went wrong.
    std::string open(const CaseConfig& config, long long resumeStep);
    void writeRow(const SimulationState& s, const StepReport& report, const SolidDiagnostics& d,
                  const StressQuality& quality, double energy, double divergence,
                  const std::vector<double>& wallShear, double wallSeconds);

    Comm m_comm;
    std::string m_path;
    std::ofstream m_out;
    int m_bodies;
    int m_dim;
    bool m_stressRoughness; // monitors.stress_roughness
    bool m_contact;         // contact on: per-body force columns
};

// Creates the output directory (rank 0) after refusing to overwrite a previous
// run's monitors unless output.overwrite is true or the run restarts
// (InputError, exit 2). A directory that cannot be created or written into
// is an IoError (exit 4). Collective.
void prepareOutputDirectory(const CaseConfig& config, const Comm& comm, bool restart = false);
// The same checks without creating anything (for --dry-run): the directory,
// or else its nearest existing ancestor, must be a directory this process
// can write into (IoError otherwise). A previous run's files are not an
// error here (a dry run plans, e.g. for another rank count): what the run
// would say about them is returned ("" when nothing). Collective.
std::string checkOutputDirectory(const CaseConfig& config, const Comm& comm, bool restart = false);

} // namespace cubefsi
