#!/usr/bin/env bash
# Runs the validation cases at their documented resolutions (longer than the
# CI suite allows), compares with the reference data and writes a report:
#   report/validation.md      error table
#   report/*.png              one plot per case (reference points over the result)
#   report/*.csv              the computed profiles
# Usage: scripts/validate.sh [NP]   (ranks, default 2)
#   CUBEFSI_VALIDATE="fluid fsi"  which groups to run (default both)
#   FSI run lengths: CUBEFSI_S2_END, CUBEFSI_S2_END_<n>, CUBEFSI_S2_SIZES (64,128,256),
#   CUBEFSI_S3_END, CUBEFSI_S3_END_<n>, CUBEFSI_S3_SIZES (32,64), CUBEFSI_S4_END,
#   CUBEFSI_S5_END, CUBEFSI_COUETTE_END (see tests/solid/test_benchmarks.cpp)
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

groups=${CUBEFSI_VALIDATE:-fluid fsi}
failed=()

if [[ " $groups " == *" fluid "* ]]; then
  echo "== 2D lid-driven cavity, Re 100 at 64^2 and Re 1000 at 128^2 (Ghia et al. 1982)"
  run "$CUBEFSI_BUILD/tests/fluid/test_cavity" "[cavity100],[cavity1000]" | tee "$report/cavity.log"
  echo "== Taylor-Green and Beltrami convergence"
  run "$CUBEFSI_BUILD/tests/fluid/test_taylor_green" | tee "$report/taylor_green.log"
  run "$CUBEFSI_BUILD/tests/fluid/test_beltrami" | tee "$report/beltrami.log"
  echo "== 3D lid-driven cube, Re 1000 at 64^3 (Albensoeder & Kuhlmann 2005); long"
  run "$CUBEFSI_BUILD/tests/fluid/test_cavity3d" "[cavity3d]" | tee "$report/cavity3d.log"
fi

if [[ " $groups " == *" fsi "* ]]; then
  # A benchmark that misses its target (or fails numerically) is reported and
  # the others still run; the script exits non-zero at the end.
  # Long runs are niced: the machine may be shared.
  fsi() {
    local name=$1; shift
    # shellcheck disable=SC2046
    if ! nice -n 5 mpirun $(cubefsi_mpirun_flags "$np") "$@" | tee "$report/$name.log"; then
      failed+=("$name")
    fi
  }
  echo "== FSI S1: oscillating Couette sandwich, h = 1/32 and 1/64 (Sugiyama et al. 2011)"
  fsi couette "$CUBEFSI_BUILD/tests/solid/test_couette" "[couette]"
  echo "== FSI S4: soft disc in a Taylor-Green vortex at 128^2, energy budget (Jain et al. 2019)"
  fsi s4 "$CUBEFSI_BUILD/tests/solid/test_benchmarks" "[s4]"
  echo "== FSI S5: heavy elastic disc settling at 64 x 128"
  fsi s5 "$CUBEFSI_BUILD/tests/solid/test_benchmarks" "[s5]"
  echo "== FSI S2: soft disc in the lid cavity at 64^2, 128^2, 256^2 to t = 8 (Zhao et al. 2008); long"
  fsi s2 "$CUBEFSI_BUILD/tests/solid/test_benchmarks" "[s2]"
  echo "== FSI S3: soft sphere in the lid cube at 32^3 and 64^3 to t = 8; long"
  fsi s3 "$CUBEFSI_BUILD/tests/solid/test_benchmarks" "[s3]"
fi

"$CUBEFSI_PYTHON" "$CUBEFSI_ROOT/scripts/validation_report.py" "$report" "$CUBEFSI_ROOT/tests/data"
echo "report written to $report/validation.md"
if [ ${#failed[@]} -gt 0 ]; then
  echo "FAILED (target missed or run failed): ${failed[*]}" >&2
  exit 1
fi
