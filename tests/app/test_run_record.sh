#!/usr/bin/env bash
# run.json and timing.json (docs/output.md, "Run record"): written by rank 0
# into the output directory at the end of a run, a numerical failure and a
# signal stop, read back with python3's json module.
#   test_run_record.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"

# check DIR NP STATUS: the records' fields, ranks, status and the timing sums.
check() {
  "$py" - "$1" "$2" "$3" <<'PY' || fail "records in $1 (np=$2, $3)"
import json, math, sys
directory, ranks, status = sys.argv[1], int(sys.argv[2]), sys.argv[3]
run = json.load(open(directory + "/run.json"))
timing = json.load(open(directory + "/timing.json"))
problems = []
for key in ("case_name", "case_file", "case_yaml", "cubefsi_version", "ranks", "start_step", "end_step",
            "end_time", "wall_seconds", "status", "reason", "exit_status", "restart_from"):
    if key not in run:
        problems.append("run.json lacks " + key)
for key in ("ranks", "stages", "loop_seconds_max", "loop_seconds_mean", "peak_resident_mib_max",
            "peak_resident_mib_mean", "halo_seconds_max", "communication_per_step"):
    if key not in timing:
        problems.append("timing.json lacks " + key)
if problems:
    sys.exit("; ".join(problems))
if run["ranks"] != ranks or timing["ranks"] != ranks:
    problems.append(f"ranks {run['ranks']} / {timing['ranks']}, expected {ranks}")
if run["status"] != status:
    problems.append(f"status '{run['status']}', expected '{status}'")
if run["end_step"] <= run["start_step"]:
    problems.append(f"steps {run['start_step']} .. {run['end_step']}")
names = [s["name"] for s in timing["stages"]]
if len(names) < 5 or "pressure Poisson" not in names:
    problems.append(f"stages {names}")
# Scripts key on the stable ids, never on the labels.
ids = [s["id"] for s in timing["stages"]]
if len(set(ids)) != len(ids) or not {"predictor", "poisson", "correction", "rebalance", "io"} <= set(ids):
    problems.append(f"stage ids {ids}")
for s in timing["stages"]:
    if not (s["seconds_max"] >= 0 and s["seconds_mean"] >= 0 and s["seconds_mean"] <= s["seconds_max"] * (1 + 1e-12)):
        problems.append(f"stage {s}")
wall = run["wall_seconds"]
for kind in ("seconds_max", "seconds_mean"):
    total = sum(s[kind] for s in timing["stages"])
    if not total <= wall:
        problems.append(f"stages' {kind} sum to {total} > wall {wall}")
if not timing["loop_seconds_max"] <= wall:
    problems.append(f"loop {timing['loop_seconds_max']} > wall {wall}")
if not timing["peak_resident_mib_max"] > 0:
    problems.append("no peak memory")
if problems:
    sys.exit("; ".join(problems))
PY
}

short=(--set mesh.cells_per_cube=8 --set time.end=0.05 --quiet)
for np in 1 3; do
  run "$np" "$cases/cavity2d_re100.yaml" "${short[@]}" --set output.directory=out$np
  [ "$rc" -eq 0 ] || fail "np=$np: exit $rc: $out"
  check "out$np" "$np" finished
done

# The case as run re-reads to the same case: valid for a dry run, and run
# again (from another directory, where its relative output directory is new)
# it records the identical text.
"$py" -c 'import json, sys; open(sys.argv[2], "w").write(json.load(open(sys.argv[1]))["case_yaml"])' \
  out3/run.json as_run.yaml || fail "no case_yaml"
grep -q "cells_per_cube: 8" as_run.yaml || fail "case_yaml lacks the --set value: $(grep cells_per_cube as_run.yaml)"
run 2 as_run.yaml --dry-run
[ "$rc" -eq 0 ] || fail "the recorded case does not dry-run: $out"
mkdir again && (cd again && mpirun $(cubefsi_mpirun_flags 1) "$exe" ../as_run.yaml --quiet >/dev/null 2>&1) || fail "the recorded case does not run"
"$py" -c 'import json, sys; a, b = (json.load(open(p))["case_yaml"] for p in sys.argv[1:]); sys.exit(a != b)' \
  out3/run.json again/out3/run.json || fail "the recorded case re-reads to a different case"

# A numerical failure and a signal stop leave their records too.
run 3 "$cases/cavity2d_re100.yaml" "${short[@]}" --set "boundary.y_hi.velocity=[1e200,0]" --set time.max_steps=20 \
  --set fluid.viscous_time_integration=explicit --set output.directory=nan
[ "$rc" -eq 3 ] || fail "blow-up: exit $rc, expected 3"
"$py" -c 'import json, sys; r = json.load(open("nan/run.json")); sys.exit(r["status"] != "numerical failure" or "NaN" not in r["reason"] or r["exit_status"] != 3)' ||
  fail "blow-up: run.json: $(cat nan/run.json 2>&1 | head -12)"
# shellcheck disable=SC2046
mpirun $(cubefsi_mpirun_flags 2) "$exe" "$cases/cavity2d_re100.yaml" --quiet --set mesh.cells_per_cube=8 \
  --set time.end=100 --set output.directory=sig --set checkpoint.every_steps=1000000 >sig.log 2>&1 &
job=$!
for _ in $(seq 1 300); do [ -f sig/monitors.csv ] && [ "$(wc -l <sig/monitors.csv)" -gt 3 ] && break; sleep 0.1; done
kill -USR1 "$job"
wait "$job" || fail "SIGUSR1: exit $?: $(tail -3 sig.log)"
"$py" -c 'import json, sys; r = json.load(open("sig/run.json")); sys.exit(r["status"] != "stopped by signal" or r["reason"] != "SIGUSR1")' ||
  fail "SIGUSR1: run.json: $(head -12 sig/run.json 2>&1)"
# The restart names its checkpoint and starts at its step.
end=$("$py" -c 'import json; print(json.load(open("sig/run.json"))["end_time"] + 0.05)')
run 2 "$cases/cavity2d_re100.yaml" --quiet --set mesh.cells_per_cube=8 --set output.directory=sig --set time.end="$end" \
  --restart latest
[ "$rc" -eq 0 ] || fail "restart: exit $rc: $out"
"$py" -c 'import json, sys; r = json.load(open("sig/run.json")); sys.exit(r["status"] != "finished" or r["start_step"] <= 0 or "checkpoint_" not in (r["restart_from"] or ""))' ||
  fail "restart: run.json: $(head -14 sig/run.json 2>&1)"

finish "run records: all checks passed"
