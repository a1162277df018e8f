#!/usr/bin/env bash
# Builds if needed, then runs cubefsi on a case (default: the 2D lid-driven
# cavity) with NP ranks (default 2). Extra arguments go to cubefsi.
#   scripts/run.sh                          default case, 2 ranks
#   NP=4 scripts/run.sh cases/cavity3d_re1000.yaml --set time.end=1
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$CUBEFSI_ROOT/scripts/setup.sh" > /dev/null

case_file=${1:-$CUBEFSI_ROOT/cases/cavity2d_re100.yaml}
[ $# -gt 0 ] && shift
np=${NP:-2}
# shellcheck disable=SC2046
exec mpirun $(cubefsi_mpirun_flags "$np") "$CUBEFSI_BUILD/app/cubefsi" "$case_file" "$@"
