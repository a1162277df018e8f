#!/usr/bin/env bash
# Runs the validation cases at their documented resolutions (longer than the
# CI suite allows), compares with the reference data and writes a report:
#   report/validation.md      error table
#   report/*.png              one plot per case (reference points over the result)
#   report/*.csv              the computed profiles
# Usage: scripts/validate.sh [NP]   (ranks, default 2)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$CUBEFSI_ROOT/scripts/setup.sh" > /dev/null
np=${1:-2}
report="$CUBEFSI_ROOT/report"
mkdir -p "$report"
rm -f "$report/summary.csv"
export CUBEFSI_REPORT_DIR="$report"
# shellcheck disable=SC2046
run() { mpirun $(cubefsi_mpirun_flags "$np") "$@"; }

echo "== 2D lid-driven cavity, Re 100 at 64^2 and Re 1000 at 128^2 (Ghia et al. 1982)"
run "$CUBEFSI_BUILD/tests/fluid/test_cavity" "[cavity100],[cavity1000]" | tee "$report/cavity.log"
echo "== Taylor-Green and Beltrami convergence"
run "$CUBEFSI_BUILD/tests/fluid/test_taylor_green" | tee "$report/taylor_green.log"
run "$CUBEFSI_BUILD/tests/fluid/test_beltrami" | tee "$report/beltrami.log"
echo "== 3D lid-driven cube, Re 1000 at 64^3 (Albensoeder & Kuhlmann 2005); long"
run "$CUBEFSI_BUILD/tests/fluid/test_cavity3d" "[cavity3d]" | tee "$report/cavity3d.log"

"$CUBEFSI_PYTHON" "$CUBEFSI_ROOT/scripts/validation_report.py" "$report" "$CUBEFSI_ROOT/tests/data"
echo "report written to $report/validation.md"
