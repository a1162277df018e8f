// What a run leaves when it fails numerically (a NumericalError out of
// Simulation::run): the failure state as the last snapshot, for ParaView, and
// a note of where it and the last good checkpoint are. No checkpoint is
// written of that state, so `--restart latest` still finds the last good one.
#pragma once

#include "core/Simulation.hpp"
#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"
#include "io/SnapshotWriter.hpp"

#include <ostream>
#include <string>

namespace cubefsi {

// Collective: NumericalError is thrown on every rank together (every check
// that raises it rests on globally reduced values), so all ranks arrive here.
// lastCheckpoint: the newest checkpoint of the run ("" when none).
void writeFailureState(const NumericalError& error, const Simulation& simulation,
                       SnapshotWriter& snapshots, const Comm& comm, std::ostream& out,
                       const std::string& casePath, const std::string& lastCheckpoint);

} // namespace cubefsi
