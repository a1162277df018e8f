// Checkpoint: one parallel-HDF5 file holding everything a run needs to
// continue bit for bit (docs/method.md; layout in docs/running.md,
// "Checkpoints"). Cell fields are stored per cube with their ghost layers, in
// global cube order ([cube][component][k][j][i] of the padded block), so any
// rank count can read them; particles are global 1D/2D data sets ordered by
// cube and, inside a cube, by id (the order the sets keep), with the offsets
// of each cube's range. All functions are collective.
#pragma once

#include "core/base/Comm.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"

#include <string>

namespace cubefsi {

constexpr int kCheckpointFormatVersion = 1;

struct CheckpointHeader {
    int formatVersion = 0;
    std::string version; // cubefsi version that wrote it
    std::string caseName;
    std::string caseText; // the case as run (YAML, overrides applied)
    long long step = 0;
    double time = 0.0;
    int ranks = 0; // rank count that wrote it
};

// Writes `path` atomically: data to path + ".tmp", flushed and closed, then
// renamed (a run killed while writing leaves any previous file intact).
// IoError (exit 4) if the file cannot be written.
void writeCheckpoint(const std::string& path, const SimulationState& state,
                     const CaseConfig& config, const Comm& comm);

// Fills `state` (fields, particles, step, time, time-step history) from
// `path`. The state must have been built for the same mesh. IoError naming
// the problem for an unreadable or truncated file, a newer format, a file of
// another case (mesh, bodies) or a missing data set; `state` is then unusable
// but no file has been touched.
CheckpointHeader readCheckpoint(const std::string& path, SimulationState& state,
                                const CaseConfig& config, const Comm& comm);

// The header alone (rank 0 reads, every rank gets it). IoError as above.
CheckpointHeader readCheckpointHeader(const std::string& path, const Comm& comm);

// <output.directory>/checkpoints
std::string checkpointDirectory(const CaseConfig& config);
// <checkpointDirectory>/checkpoint_<step, 9 digits>.h5
std::string checkpointPath(const CaseConfig& config, long long step);
// The newest complete checkpoint of the run (highest step whose header reads),
// or IoError when there is none.
std::string latestCheckpoint(const CaseConfig& config, const Comm& comm);
// Deletes all but the newest `keep` checkpoints of the run (rank 0).
void pruneCheckpoints(const CaseConfig& config, int keep, const Comm& comm);

} // namespace cubefsi
