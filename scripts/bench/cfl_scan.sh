#!/usr/bin/env bash
# The largest time.cfl at which a case runs to its end: runs the case at each
# cfl given and prints whether it finished, its steps and wall time, or the
# step and message it stopped with (a CFL number above 1 or a NaN).
#   scripts/bench/cfl_scan.sh NP CASE.yaml "0.5 0.6 0.7" [--set key=value ...]
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../env.sh"
np=$1 case=$2 cfls=$3
shift 3
exe="$CUBEFSI_BUILD/app/cubefsi"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for cfl in $cfls; do
  start=$(date +%s%N)
  # shellcheck disable=SC2046
  out=$(mpirun $(cubefsi_mpirun_flags "$np") "$exe" "$case" --quiet --set time.cfl="$cfl" \
        --set output.directory="$work/run" --set output.overwrite=true --set output.every_time=0 \
        --set output.every_steps=0 "$@" 2>&1)
  status=$?
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  if [ $status -eq 0 ]; then
    echo "cfl $cfl: $(grep -o 'finished: [0-9]* steps, t = [0-9.e+-]*' <<<"$out"), $((ms / 1000)).$(( (ms % 1000) / 100 )) s"
  else
    echo "cfl $cfl: FAILED (exit $status): $(grep -m1 'error' <<<"$out")"
  fi
done
