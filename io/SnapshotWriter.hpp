// SnapshotWriter: field output for ParaView (docs/method.md). Every
// output.every_steps steps / output.every_time of simulated time it writes
// <output.directory>/snapshots/snapshot_<step, 9 digits>.h5 with the fields of
// output.fields as global cell arrays (C order [z][y][x] (3D) or [y][x], a
// trailing component axis for vectors and tensors; each rank writes its
// cubes' blocks) and, when "particles" is listed, the particles as 1D data
// sets. Two XDMF files index the series and are rewritten after every
// snapshot: fields.xmf (a 2D/3D CoRectMesh with cell-centred attributes) and
// particles.xmf (Polyvertex). snapshots.csv (step, time) is what they are
// rebuilt from; a restart keeps its rows up to the restart step.
// Construction and write() are collective.
#pragma once

#include "core/Simulation.hpp"
#include "core/base/Comm.hpp"
#include "core/base/TimeSchedule.hpp"
#include "core/state/CaseParameters.hpp"

#include <string>
#include <utility>
#include <vector>

namespace cubefsi {

class SnapshotWriter {
public:
    // resumeStep >= 0: a restart (earlier snapshots stay in the series).
    SnapshotWriter(const CaseConfig& config, const Comm& comm, long long resumeStep = -1);

    bool enabled() const { return m_everySteps > 0 || m_everyTime.enabled(); }
    // True when the state just reached is an output time, or when `force`
    // (the first or last state of a run), unless this step is already written.
    // Collective-safe: depends only on step and time.
    bool due(const SimulationState& state, bool force = false);
    void write(const Simulation& simulation);

    std::string fieldsXdmfPath() const;
    std::string particlesXdmfPath() const;

private:
    // Rank 0: rewrites fields.xmf and particles.xmf; "" or what went wrong.
    std::string writeXdmf() const;

    CaseConfig m_config;
    Comm m_comm;
    long long m_everySteps;
    TimeSchedule m_everyTime;
    struct Entry {
        long long step;
        double time;
        long long particles;
    };
    std::vector<Entry> m_series; // the snapshots written, oldest first

public:
    // The state a numerical failure left (Simulation::step: labelled with the
    // failing step) as the snapshot of that step, the last entry of the
    // series, with the error message as the file's attribute "failure".
    // Written whether or not snapshots are due; returns the file's path.
    std::string writeFailure(const Simulation& simulation, const std::string& message);
};

} // namespace cubefsi
