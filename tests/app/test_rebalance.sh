#!/usr/bin/env bash
# Dynamic rebalancing of the cubefsi executable (partition.rebalance_*).
#   (a) the soft disc in the cavity at 2, 3, 4 ranks, rebalancing checked
#       every 5 steps with a tiny threshold, against the same run with it off:
#       monitors (all columns but wall_seconds) and the checkpoints at steps
#       150 and 300 bit for bit, and at least one rebalance (at 3 ranks
#       before step 150);
#   (b) the step-150 checkpoint of the 3-rank rebalanced run (written after a
#       rebalance) continues at 2 and 4 ranks to the end state of the run
#       without rebalancing to <= 1e-12;
#   (c) a bad key through --set: exit 2, the key named, nothing run.
#   test_rebalance.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"

# 32^2 as 8 x 8 cubes of 4^2: fine enough a cube lattice that a partition
# cheaper by the model exists as the disc moves, at every rank count.
disc=(--set mesh.cubes=[8,8] --set mesh.cells_per_cube=4 --set monitors.every_steps=5
      --set monitors.progress_every=1000000 --set time.max_steps=300 --set checkpoint.every_steps=150)
often=(--set partition.rebalance_every=5 --set partition.rebalance_threshold=1e-9)
off=(--set partition.rebalance_every=0)
run_disc() { # NP DIR EXTRA... -> runs cubefsi, echoes its output, returns its status
  local np=$1 dir=$2
  shift 2
  run_cubefsi "$np" "$cases/soft_disc_cavity.yaml" "${disc[@]}" --set output.directory="$dir" --quiet "$@"
}

# The monitors without their last column (wall_seconds).
monitors() { awk -F, 'BEGIN { OFS = "," } { NF = NF - 1; print }' "$1/monitors.csv"; }

# ---- (a) rebalanced == never rebalanced, bit for bit
for np in 2 3 4; do
  on=$work/on$np no=$work/off$np
  out=$(run_disc "$np" "$on" "${often[@]}") || fail "(a) np=$np: rebalanced run: $out"
  run_disc "$np" "$no" "${off[@]}" >/dev/null || fail "(a) np=$np: run without rebalancing"
  n=$(grep -c "^rebalanced at step" <<<"$out")
  [ "$n" -ge 1 ] || fail "(a) np=$np: no rebalance happened: $out"
  grep -qE "^  rebalances \(partition.rebalance_every\) +$n\$" <<<"$out" || fail "(a) np=$np: summary count: $out"
  grep -q "^  rebalance (check, partition, move)" <<<"$out" || fail "(a) np=$np: no timing row"
  first=$(grep -m1 "^rebalanced at step" <<<"$out" | sed 's/rebalanced at step \([0-9]*\):.*/\1/')
  [ "$np" -ne 3 ] || [ "${first:-999}" -lt 150 ] || fail "(a) np=3: first rebalance at step '$first', not before 150"
  [ "$(head -1 "$on/monitors.csv" | awk -F, '{ print $NF }')" = wall_seconds ] || fail "(a) monitors' last column"
  cmp -s <(monitors "$on") <(monitors "$no") || fail "(a) np=$np: monitors differ"
  [ "$(wc -l <"$on/monitors.csv")" -eq 61 ] || fail "(a) np=$np: $(wc -l <"$on/monitors.csv") monitor lines"
  for step in 150 300; do
    r=$(compare "$(ck "$on" $step)" "$(ck "$no" $step)" 0) || fail "(a) np=$np step $step: $r"
  done
  echo "(a) np=$np: $n rebalances, first at step $first"
done

# ---- (b) a checkpoint written after a rebalance continues on other rank counts
for np in 2 4; do
  part=$work/b$np
  mkdir -p "$part/checkpoints"
  cp "$(ck "$work/on3" 150)" "$part/checkpoints/"
  out=$(run_disc "$np" "$part" "${often[@]}" --restart latest) || fail "(b) np=$np: restart: $out"
  grep -q "restarted from .*checkpoint_000000150.h5: step 150, .*written by 3 ranks" <<<"$out" ||
    fail "(b) np=$np: restart line: $out"
  r=$(compare "$(ck "$work/off3" 300)" "$(ck "$part" 300)" 1e-12) || fail "(b) np=$np: $r"
done

# ---- (c) bad keys: exit 2 before anything runs
bad() { # FRAGMENT SET
  local out rc
  out=$(run_disc 2 "$work/c" --set "$2")
  rc=$?
  [ "$rc" -eq 2 ] || fail "(c) $2: exit $rc, expected 2: $out"
  grep -qF -- "$1" <<<"$out" || fail "(c) $2: message lacks '$1': $out"
  [ ! -e "$work/c" ] || fail "(c) $2: the output folder was created"
}
bad "partition.rebalance_every: -1 is out of range; must be >= 0" partition.rebalance_every=-1
bad "partition.rebalance_threshold: 0 is out of range; must be > 0" partition.rebalance_threshold=0
bad "partition.rebalance_every: got 'x'; expected an integer >= 0" partition.rebalance_every=x

finish "rebalance tests passed"
