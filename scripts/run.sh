#!/usr/bin/env bash
# Builds if needed, then runs cubefsi on a case with NP ranks (default 2) and
# plots its monitors. The default case is the soft disc in the lid-driven
# cavity (docs/verification.md S2) at 64^2 to t = 8; its plot (centroid path, kinetic
# energy, det F percentiles) ends up in output/soft_disc_cavity/monitors.png.
# Extra arguments go to cubefsi. A rerun replaces the previous run's output.
# Ctrl-C stops the run after its current step with a checkpoint (exit 0,
# the plot of what was run; docs/running.md, "Signals"); a second Ctrl-C
# ends it at once.
#   scripts/run.sh
#   NP=4 scripts/run.sh cases/cavity3d_re1000.yaml --set time.end=1
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$CUBEFSI_ROOT/scripts/setup.sh" > /dev/null

case_file=${1:-$CUBEFSI_ROOT/cases/soft_disc_cavity.yaml}
[ $# -gt 0 ] && shift
np=${NP:-2}
# shellcheck disable=SC2046
cubefsi_mpirun_stoppable $(cubefsi_mpirun_flags "$np") "$CUBEFSI_BUILD/app/cubefsi" "$case_file" \
  --set output.overwrite=true "$@"
dir=$("$CUBEFSI_BUILD/app/cubefsi" "$case_file" "$@" --print-output-directory)
"$CUBEFSI_PYTHON" "$CUBEFSI_ROOT/scripts/plot_monitors.py" "$dir/monitors.csv"
