#!/usr/bin/env bash
# Output a user can trust, fault by fault:
#   overwrite  output.overwrite removes the previous run's files, so
#              `--restart latest` cannot pick the old run's checkpoint
#   checksum   a checkpoint with damaged data bytes is refused (exit 4, the
#              data set named)
#   disk full  a 3 MiB tmpfs (needs root; else reported as skipped): the run
#              stops with exit 4 and the reason, leaves no .tmp, no hang, no
#              crash, and the previous checkpoint restarts
#   resume     a run with --set overrides stopped by SIGUSR1 resumes with the
#              command it prints, as printed
#   test_faults_output.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"
cavity="$cases/cavity2d_re100.yaml"
mounted=""
cleanup_first() { [ -n "${mounted:-}" ] && umount -l "$mounted" 2>/dev/null; }
run_timeout=120
small=(--set mesh.cells_per_cube=8 --quiet)

# --- overwrite -------------------------------------------------------------
run 2 "$cavity" "${small[@]}" --set output.directory=ow --set time.end=1 --set checkpoint.every_steps=20
[ "$rc" -eq 0 ] || fail "overwrite: run A exit $rc"
old=$(ls ow/checkpoints | tail -1)
run 2 "$cavity" "${small[@]}" --set output.directory=ow --set time.end=0.3 --set checkpoint.every_steps=20 \
  --set output.overwrite=true
[ "$rc" -eq 0 ] || fail "overwrite: run B exit $rc"
last=$(sed -n 's/.*last checkpoint \(.*\.h5\).*/\1/p' <<<"$out")
[ -f "$last" ] || fail "overwrite: run B's last checkpoint '$last' does not exist"
[ ! -f "ow/checkpoints/$old" ] || fail "overwrite: run A's checkpoint $old survived"
run 2 "$cavity" "${small[@]}" --set output.directory=ow --restart latest --set time.end=0.4
grep -qF "restarted from $last" <<<"$out" || fail "overwrite: --restart latest did not pick run B's $last"
steps=$(tail -n +2 ow/monitors.csv | cut -d, -f2 | tr '\n' ' ')
sort -n -c <(tr ' ' '\n' <<<"$steps" | sed '/^$/d') 2>/dev/null || fail "overwrite: monitor steps not increasing: $steps"

# --- checksum --------------------------------------------------------------
cp "$last" damaged.h5
/usr/bin/python3 - damaged.h5 <<'EOF' || fail "checksum: could not damage the file"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    d = f["fields/velocity"]
    assert d.fletcher32, "no checksum filter"
    chunk = d.id.get_chunk_info(0)
with open(sys.argv[1], "r+b") as g:  # flip 8 bytes inside the first chunk's data
    g.seek(chunk.byte_offset + chunk.size // 2)
    b = g.read(8)
    g.seek(chunk.byte_offset + chunk.size // 2)
    g.write(bytes(x ^ 0x5A for x in b))
EOF
for np in 1 3; do
  run "$np" "$cavity" "${small[@]}" --set output.directory=ow --restart damaged.h5 --set time.end=0.5
  [ "$rc" -eq 4 ] || fail "checksum: np=$np damaged checkpoint: exit $rc, expected 4"
  grep -qF "/fields/velocity" <<<"$out" || { fail "checksum: message does not name /fields/velocity"; echo "$out" | grep error; }
done

# --- disk full ---------------------------------------------------------------
mkdir -p full
skipped=""
if mount -t tmpfs -o size=3m tmpfs "$work/full" 2>/dev/null; then
  mounted="$work/full"
  for np in 1 2; do
    rm -rf full/run
    run "$np" "$cavity" --quiet --set output.directory="$work/full/run" --set time.end=3 \
      --set checkpoint.every_steps=20 --set checkpoint.keep=100
    [ "$rc" -eq 4 ] || { fail "disk full: np=$np exit $rc, expected 4"; echo "$out" | tail -5; }
    grep -qF "No space left on device" <<<"$out" || { fail "disk full: np=$np no reason given"; echo "$out" | grep error; }
    left=$(find full/run -name '*.tmp' | wc -l)
    [ "$left" -eq 0 ] || fail "disk full: np=$np left $left .tmp file(s)"
    ls full/run/checkpoints/checkpoint_*.h5 >/dev/null 2>&1 || fail "disk full: np=$np no checkpoint before the disk filled"
  done
  rm -rf copy && cp -r full/run copy
  run 2 "$cavity" --quiet --set output.directory=copy --restart latest --set time.end=0.7 --set checkpoint.every_steps=0
  [ "$rc" -eq 0 ] || { fail "disk full: the previous checkpoint does not restart (exit $rc)"; echo "$out" | tail -3; }
else
  # `ulimit -f` cannot stand in: Open MPI's shared-memory files exceed it and
  # the ranks die in MPI_Init.
  skipped="disk full: mounting a small tmpfs needs root (CI runs as root)"
fi

# --- resume as printed -------------------------------------------------------
# shellcheck disable=SC2046
mpirun $(cubefsi_mpirun_flags 2) "$exe" "$cavity" --set mesh.cells_per_cube=8 --set fluid.viscosity=0.02 \
  --set output.directory=rs --set time.end=100 --set monitors.progress_every=1 >resume.log 2>&1 &
pid=$!
for _ in $(seq 200); do
  grep -q "^step " resume.log && break
  sleep 0.1
done
kill -USR1 "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 0 ] || fail "resume: the stopped run exit $rc"
command=$(sed -n 's/^resume with: //p' resume.log)
grep -q -- "--restart rs/checkpoints/checkpoint_" <<<"$command" || fail "resume: printed command '$command'"
# As printed, with the program's path and a bound of 5 more steps added.
stopped=$(sed -n 's/^stopped by .* at step \([0-9]*\),.*/\1/p' resume.log)
command=${command/ cubefsi / $exe }
# shellcheck disable=SC2046,SC2086
out=$(timeout 120 mpirun $(cubefsi_mpirun_flags 2) ${command#mpirun -n 2 } --set time.max_steps=$((stopped + 5)) \
  --quiet 2>&1)
rc=$?
[ "$rc" -eq 0 ] || { fail "resume: the printed command failed with exit $rc"; echo "$out" | tail -3; }
grep -q "viscosity: 0.02" <<<"$(/usr/bin/python3 -c "
import h5py, glob; print(h5py.File(sorted(glob.glob('rs/checkpoints/*.h5'))[-1])['/'].attrs['case_yaml'].decode())")" ||
  fail "resume: the continued run lost the first run's --set fluid.viscosity=0.02"

if [ "$failures" -eq 0 ] && [ -n "$skipped" ]; then
  echo "SKIPPED: $skipped"
  exit 77
fi
finish "all output faults handled"
