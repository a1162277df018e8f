// The case a restart runs: the one stored in the checkpoint (the case as it
// was run, its --set overrides included), with this command line's --set
// applied on top. So `--restart` needs no repetition of the first run's
// overrides, and --set may still change what can change mid-run (time.end,
// output, checkpoints, monitors, physical parameters); the mesh, the domain
// and the bodies' geometry cannot change (exit 2). A case file of another
// name is another case (exit 4).
#pragma once

#include "core/base/Comm.hpp"
#include "io/CaseConfig.hpp"
#include "io/Checkpoint.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace cubefsi {

// `fromFile` is the case file with the overrides; differences between it and
// the stored case are reported on `out` (the stored case wins).
CaseConfig restartCase(const CaseConfig& fromFile, const CheckpointHeader& header,
                       const std::string& checkpoint, const std::vector<Override>& overrides,
                       std::ostream& out);

} // namespace cubefsi
