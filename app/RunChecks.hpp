// RunChecks: what a run checks before it starts, beyond the case itself.
// A dry run makes the same checks as the run it stands for, without
// creating or writing anything. All functions are collective and throw the
// same error on every rank.
#pragma once

#include "app/CommandLine.hpp"
#include "core/base/Comm.hpp"
#include "core/state/CaseParameters.hpp"
#include "io/Checkpoint.hpp"

#include <iosfwd>

namespace cubefsi {

// A restart must have something left to do: InputError (exit 2) naming
// time.end (or time.max_steps) when the checkpoint is already there, since
// the run would otherwise end at once without a step.
void checkRestartHasWork(const CaseConfig& config, const CheckpointHeader& checkpoint);

// --dry-run: the --restart checkpoint (IoError, exit 4, if it is missing or
// not a cubefsi checkpoint, or --restart latest finds none), whether it has
// work left, and the output directory (checkOutputDirectory; a previous
// run's files there are a note on `out`, not an error).
void checkDryRunFiles(std::ostream& out, const CommandLine& cl, const CaseConfig& config,
                      const Comm& comm);

} // namespace cubefsi
