#!/usr/bin/env bash
# Checkpoint / restart of the cubefsi executable (issue: checkpoints).
#   (a) 2N steps vs N + restart + N at the same rank count: bit-for-bit
#       (also a fluid-only case, whose particle data sets are empty);
#   (b) written at 4 ranks, restarted at 1, 2, 3: identical to <= 1e-12;
#   (c) truncated, other case, newer format, missing data set: exit 4, a
#       clear message, nothing in the output folder changed;
#   kill -9 while a checkpoint is being written: the previous one stays
#   readable and `--restart latest` continues from it to the same result;
#   SIGUSR1 (through mpirun) and SIGTERM (to the ranks) and
#   time.walltime_limit: checkpoint, exit 0, resume message.
#   test_restart.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"

# The soft disc in the cavity at 32^2: fluid, particles, migration.
disc=(--set mesh.cubes=[4,4] --set mesh.cells_per_cube=8 --set monitors.every_steps=5
      --set monitors.progress_every=1000000)
run_disc() { # NP DIR EXTRA... -> runs cubefsi, echoes its output, returns its status
  local np=$1 dir=$2
  shift 2
  run_cubefsi "$np" "$cases/soft_disc_cavity.yaml" "${disc[@]}" --set output.directory="$dir" --quiet "$@"
}

# ---- (a) same rank count, bit for bit; monitors without duplicate rows
for np in 1 2 3 4; do
  full=$work/a$np-full part=$work/a$np-part
  run_disc "$np" "$full" --set time.max_steps=40 --set checkpoint.every_steps=20 >/dev/null || fail "(a) np=$np: full run"
  mkdir -p "$part/checkpoints"
  cp "$(ck "$full" 20)" "$part/checkpoints/"
  head -5 "$full/monitors.csv" >"$part/monitors.csv" # header + steps 5..20
  echo "0.1,25,junk row a killed run left" >>"$part/monitors.csv"
  out=$(run_disc "$np" "$part" --set time.max_steps=40 --set checkpoint.every_steps=20 --restart latest) ||
    fail "(a) np=$np: restart: $out"
  grep -q "restarted from .*checkpoint_000000020.h5: step 20" <<<"$out" || fail "(a) np=$np: no restart line: $out"
  r=$(compare "$(ck "$full" 40)" "$(ck "$part" 40)" 0) || fail "(a) np=$np: $r"
  cmp -s <(cut -d, -f2 "$full/monitors.csv") <(cut -d, -f2 "$part/monitors.csv") ||
    fail "(a) np=$np: monitor steps differ after the restart"
done

# ---- (a') a fluid-only case: empty particle data sets, bit for bit
fluid() { # NP DIR EXTRA...
  local np=$1 dir=$2
  shift 2
  # shellcheck disable=SC2046
  mpirun $(cubefsi_mpirun_flags "$np") "$exe" "$cases/cavity2d_re100.yaml" --set mesh.cubes=[4,4] \
    --set mesh.cells_per_cube=8 --set output.directory="$dir" --quiet "$@" 2>&1
}
for np in 1 2; do
  full=$work/f$np-full part=$work/f$np-part
  out=$(fluid "$np" "$full" --set time.max_steps=40 --set checkpoint.every_steps=20) ||
    fail "(a') np=$np: fluid-only run with checkpoints: $out"
  mkdir -p "$part/checkpoints"
  cp "$(ck "$full" 20)" "$part/checkpoints/"
  out=$(fluid "$np" "$part" --set time.max_steps=40 --set checkpoint.every_steps=20 --restart latest) ||
    fail "(a') np=$np: restart: $out"
  r=$(compare "$(ck "$full" 40)" "$(ck "$part" 40)" 0) || fail "(a') np=$np: $r"
done

# ---- (b) written at 4 ranks, read at 1, 2, 3
for np in 1 2 3; do
  part=$work/b$np
  mkdir -p "$part/checkpoints"
  cp "$(ck "$work/a4-full" 20)" "$part/checkpoints/"
  out=$(run_disc "$np" "$part" --set time.max_steps=40 --set checkpoint.every_steps=20 \
    --restart "$(ck "$part" 20)") || fail "(b) np=$np: restart: $out"
  grep -q "written by 4 ranks" <<<"$out" || fail "(b) np=$np: header: $out"
  r=$(compare "$(ck "$work/a4-full" 40)" "$(ck "$part" 40)" 1e-12) || fail "(b) np=$np: $r"
done

# ---- (c) bad checkpoints: exit 4, message, the output folder untouched
bad=$work/c
mkdir -p "$bad/checkpoints"
cp "$(ck "$work/a2-full" 20)" "$bad/good.h5"
head -c 4000 "$bad/good.h5" >"$bad/truncated.h5"
cp "$bad/good.h5" "$bad/newer.h5"
cp "$bad/good.h5" "$bad/missing.h5"
"$py" -c "import h5py; f = h5py.File('$bad/newer.h5', 'r+'); f.attrs['format_version'] = 99"
"$py" -c "import h5py; f = h5py.File('$bad/missing.h5', 'r+'); del f['fields/pressure']"
echo "t,step" >"$bad/monitors.csv"
before=$(cd "$bad" && find . -type f -exec md5sum {} + | sort)
expect_io() { # NAME FRAGMENT ARGS...
  local name=$1 fragment=$2
  shift 2
  local out rc
  out=$(run_disc 2 "$bad" "$@")
  rc=$?
  [ "$rc" -eq 4 ] || fail "(c) $name: exit $rc, expected 4: $out"
  grep -qF -- "$fragment" <<<"$out" || fail "(c) $name: message lacks '$fragment': $out"
  [ "$(grep -c "error" <<<"$out")" -eq 1 ] || fail "(c) $name: the message is not printed once: $out"
}
expect_io truncated "truncated or not an HDF5 file" --restart "$bad/truncated.h5"
expect_io newer "newer than this cubefsi reads" --restart "$bad/newer.h5"
expect_io missing "the data set /fields/pressure is missing or damaged" --restart "$bad/missing.h5"
expect_io nofile "does not exist" --restart "$bad/nothing.h5"
# shellcheck disable=SC2046
out=$(run_disc 2 "$bad" --set mesh.cubes=[2,2] --restart "$bad/good.h5")
[ $? -eq 2 ] && grep -qF "mesh.cubes.0, mesh.cubes.1: cannot change on a restart" <<<"$out" ||
  fail "(c) --set of the mesh on a restart: $out"
expect_io latest-none "no readable checkpoint" --restart latest
after=$(cd "$bad" && find . -type f -exec md5sum {} + | sort)
[ "$before" = "$after" ] || fail "(c) a refused restart changed the output folder"
# A fluid-only case cannot continue a checkpoint with a solid in it.
# shellcheck disable=SC2046
out=$(mpirun $(cubefsi_mpirun_flags 1) "$exe" "$cases/cavity2d_re100.yaml" --set mesh.cubes=[4,4] \
  --set mesh.cells_per_cube=8 --set output.directory="$work/c-fluid" --quiet --restart "$bad/good.h5" 2>&1)
[ $? -eq 4 ] && grep -qF "is from another case: it was written by case 'soft_disc_cavity'" <<<"$out" ||
  fail "(c) other case: $out"

# ---- kill -9 while writing: the previous checkpoint survives
kill9=$work/kill9
# shellcheck disable=SC2046
CUBEFSI_TEST_CHECKPOINT_DELAY=30 setsid mpirun $(cubefsi_mpirun_flags 2) "$exe" "$cases/soft_disc_cavity.yaml" \
  "${disc[@]}" --set output.directory="$kill9" --quiet --set time.max_steps=40 \
  --set checkpoint.every_steps=20 >/dev/null 2>&1 &
job=$!
for _ in $(seq 1 600); do # the first checkpoint is delayed too: wait for its rename, then the second .tmp
  [ -f "$(ck "$kill9" 20)" ] && [ -f "$(ck "$kill9" 40).tmp" ] && break
  sleep 0.2
done
[ -f "$(ck "$kill9" 40).tmp" ] || fail "kill -9: the second checkpoint was never being written"
kill -9 -- -"$job" 2>/dev/null
wait "$job" 2>/dev/null
[ -f "$(ck "$kill9" 40)" ] && fail "kill -9: a complete-looking checkpoint of the killed write exists"
out=$(run_disc 2 "$kill9" --set time.max_steps=40 --set checkpoint.every_steps=20 --restart latest) ||
  fail "kill -9: restart: $out"
grep -q "checkpoint_000000020.h5: step 20" <<<"$out" || fail "kill -9: did not restart from step 20: $out"
r=$(compare "$(ck "$work/a2-full" 40)" "$(ck "$kill9" 40)" 0) || fail "kill -9: result differs: $r"

# ---- signals and the wall-time limit: checkpoint, exit 0, how to resume
long=(--set time.end=100 --set checkpoint.keep=1)
sig=$work/usr1
# shellcheck disable=SC2046
mpirun $(cubefsi_mpirun_flags 2) "$exe" "$cases/soft_disc_cavity.yaml" "${disc[@]}" --set output.directory="$sig" \
  --quiet "${long[@]}" >"$work/usr1.log" 2>&1 &
job=$!
for _ in $(seq 1 200); do [ -f "$sig/monitors.csv" ] && [ "$(wc -l <"$sig/monitors.csv")" -gt 3 ] && break; sleep 0.1; done
kill -USR1 "$job"
wait "$job"
rc=$?
[ "$rc" -eq 0 ] || fail "SIGUSR1: exit $rc: $(tail -3 "$work/usr1.log")"
grep -q "stopped by SIGUSR1 at step" "$work/usr1.log" || fail "SIGUSR1: no stop message: $(tail -3 "$work/usr1.log")"
grep -q "resume with: mpirun -n 2 cubefsi .* --restart .*/checkpoints/checkpoint_[0-9]*.h5" "$work/usr1.log" ||
  fail "SIGUSR1: no resume hint"
n=$(find "$sig/checkpoints" -name 'checkpoint_*.h5' | wc -l)
[ "$n" -eq 1 ] || fail "SIGUSR1: $n checkpoints, expected 1"
out=$(run_disc 2 "$sig" --set time.max_steps=$(($(cut -d, -f2 <"$sig/monitors.csv" | tail -1) + 5)) --restart latest) ||
  fail "SIGUSR1: restart: $out"

term=$work/term
"$exe" "$cases/soft_disc_cavity.yaml" "${disc[@]}" --set output.directory="$term" --quiet "${long[@]}" \
  >"$work/term.log" 2>&1 &
job=$!
for _ in $(seq 1 200); do [ -f "$term/monitors.csv" ] && [ "$(wc -l <"$term/monitors.csv")" -gt 3 ] && break; sleep 0.1; done
kill -TERM "$job"
wait "$job"
rc=$?
[ "$rc" -eq 0 ] && grep -q "stopped by SIGTERM" "$work/term.log" || fail "SIGTERM: exit $rc: $(tail -3 "$work/term.log")"
[ -n "$(find "$term/checkpoints" -name 'checkpoint_*.h5')" ] || fail "SIGTERM: no checkpoint"

wall=$work/wall
out=$(run_disc 2 "$wall" "${long[@]}" --set time.walltime_limit=3)
rc=$?
[ "$rc" -eq 0 ] && grep -q "stopped by time.walltime_limit" <<<"$out" || fail "walltime: exit $rc: $out"
[ -n "$(find "$wall/checkpoints" -name 'checkpoint_*.h5')" ] || fail "walltime: no checkpoint"

finish "restart tests passed"
