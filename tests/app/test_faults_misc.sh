#!/usr/bin/env bash
# Faults from a user report, each refused with one message and the
# documented exit status instead of an internal error, a traceback or
# silence:
#   (1) output.directory over PATH_MAX / NAME_MAX: exit 2 naming the limit;
#   (2) a YAML alias bomb in --set and in a case file: exit 2, at once;
#   (3) a directory as the case file: exit 2 saying so;
#   (4) an output directory that cannot be created: exit 4;
#   (5) --dry-run checks the output folder (not creating it) and the
#       --restart checkpoint: exit 4 / 2;
#   (6) a restart with time.end at or before the checkpoint: exit 2;
#   (7) a tab in YAML indentation (file and --set): exit 2 naming the line;
#   (8) the Python scripts: --help, no argument, a missing or wrong file, a
#       missing module: a message and exit 2, no traceback; /usr/bin/python3;
#   (9) signals: SIGUSR1 to mpirun, SIGTERM to mpirun with a grace, SIGINT
#       to one process, Ctrl-C through scripts/run.sh's launcher, SIGUSR1 to
#       the sbatch template's shell: a checkpoint and the right message;
#       SIGKILL of the ranks mid-write: --restart latest uses the newest
#       complete checkpoint.
#   test_faults_misc.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"
cavity=$root/cases/cavity2d_re100.yaml
py=${CUBEFSI_PYTHON:-/usr/bin/python3}

small=(--set mesh.cells_per_cube=8 --set output.every_time=null --set monitors.progress_every=1000000)

run_timeout=60

# ---- (1) output paths beyond the system's limits
name300=$(printf 'n%.0s' $(seq 300))
path4500=$(printf 'abcdefgh/%.0s' $(seq 500))
expect 0 2 "output.directory: has a name of 300 characters" "$cavity" "${small[@]}" \
  --set output.directory="out/$name300"
grep -qF "NAME_MAX = 255" <<<"$LAST_OUT" || fail "(1) NAME_MAX not named: $LAST_OUT"
expect 2 2 "output.directory: is 4500 characters long" "$cavity" "${small[@]}" --set output.directory="$path4500"
grep -qF "PATH_MAX = 4096" <<<"$LAST_OUT" || fail "(1) PATH_MAX not named: $LAST_OUT"
printf 'output:\n  directory: %s\n' "$path4500" >long.yaml
grep -v '^output:\|^  directory:\|^  every_time:\|^  fields:' "$cavity" >>long.yaml
expect 0 2 "long.yaml:2:14: output.directory: is 4500 characters long" long.yaml --set mesh.cells_per_cube=8

# ---- (2) alias bombs: 9 levels of 9 aliases (9^9 nodes), refused before any expansion
bomb_lines() {
  echo 'a0: &a0 [x,x,x,x,x,x,x,x,x]'
  for i in 1 2 3 4 5 6 7 8; do
    printf 'a%d: &a%d [' "$i" "$i"
    for _ in 1 2 3 4 5 6 7 8; do printf '*a%d,' $((i - 1)); done
    printf '*a%d]\n' $((i - 1))
  done
}
bomb="{$(bomb_lines | paste -sd,)}"
# (memory bounded, so that an expansion fails fast instead of filling the machine)
start=$(date +%s)
( ulimit -v 4000000; failures=0
  expect 0 2 "YAML aliases here repeat more than 10000 nodes" "$cavity" --set "fluid=$bomb"
  exit "$failures" ) || fail "(2) --set alias bomb"
{ bomb_lines; cat "$cavity"; } >bomb.yaml
( ulimit -v 4000000; failures=0
  expect 0 2 "bomb.yaml:5:" bomb.yaml; grep -qF "aliases" <<<"$LAST_OUT" || fail "$LAST_OUT"
  exit "$failures" ) || fail "(2) case-file alias bomb"
[ $(($(date +%s) - start)) -lt 20 ] || fail "(2) alias bombs took $(($(date +%s) - start)) s"
# An alias of a few nodes is still fine.
sed 's/^  cubes: \[4, 4\].*/  cubes: \&c [4, 4]/' "$cavity" >alias.yaml
expect 0 0 "dry run: case is valid" alias.yaml --dry-run

# ---- (3) a directory as the case file
mkdir casedir
expect 2 2 "'casedir' is a directory, not a case file" casedir

# ---- (4) an output directory that cannot be created: an I/O error
touch plainfile
expect 0 4 "output.directory: cannot create 'plainfile/out': 'plainfile' is not a directory" "$cavity" \
  "${small[@]}" --set time.end=0.02 --set output.directory=plainfile/out

# ---- (5) --dry-run checks the output folder and the --restart checkpoint
expect 2 4 "cannot create 'plainfile/out'" "$cavity" "${small[@]}" --set output.directory=plainfile/out --dry-run
expect 0 4 "'plainfile' exists and is not a directory" "$cavity" "${small[@]}" --set output.directory=plainfile \
  --dry-run
expect 2 0 "dry run: case is valid" "$cavity" "${small[@]}" --set output.directory=fresh/sub --dry-run
[ -e fresh ] && fail "(5) the dry run created its output folder"
if command -v setpriv >/dev/null; then # a read-only parent, seen by an unprivileged user
  mkdir -p ro && chmod 555 ro && chmod 755 "$work"
  out=$(setpriv --reuid=65534 --regid=65534 --clear-groups "$exe" "$cavity" "${small[@]}" \
    --set output.directory="$work/ro/out" --dry-run 2>&1)
  rc=$?
  [ "$rc" -eq 4 ] && grep -qF "cannot create '$work/ro/out' in '$work/ro': Permission denied" <<<"$out" ||
    fail "(5) read-only parent: exit $rc: $(tail -2 <<<"$out")"
fi
expect 0 4 "checkpoint 'nothing.h5' does not exist" "$cavity" "${small[@]}" --restart nothing.h5 --dry-run
expect 0 4 "truncated or not an HDF5 file" "$cavity" "${small[@]}" --restart "$cavity" --dry-run
expect 2 4 "--restart latest: no readable checkpoint" "$cavity" "${small[@]}" --set output.directory=none \
  --restart latest --dry-run

# ---- (6) a restart with nothing left to do
ck=$work/ck
expect 2 0 "finished: " "$cavity" "${small[@]}" --set output.directory="$ck" --set time.end=0.1 \
  --set checkpoint.every_steps=4
# A dry run into another run's folder only notes what the run would refuse.
expect 2 0 "note (the run itself would stop with exit 2): output.directory: '$ck' holds the files of a previous run" \
  "$cavity" "${small[@]}" --set output.directory="$ck" --dry-run
latest=$work/latest.h5
cp "$(find "$ck/checkpoints" -name 'checkpoint_*.h5' | sort | tail -1)" "$latest"
expect 2 2 "time.end = 0.1 is not after the checkpoint's time" "$cavity" "${small[@]}" \
  --set output.directory="$ck" --set time.end=0.1 --restart latest
grep -qF "t = 0.1" <<<"$LAST_OUT" && grep -qF -- "--set time.end=" <<<"$LAST_OUT" ||
  fail "(6) message lacks the checkpoint's time or the hint: $LAST_OUT"
expect 0 2 "time.end = 0.05 is not after" "$cavity" "${small[@]}" --set output.directory="$ck" \
  --set time.end=0.05 --restart "$latest" --dry-run
expect 0 0 "finished: " "$cavity" "${small[@]}" --set output.directory="$ck" --set time.end=0.15 --restart latest

# ---- (7) tabs in YAML indentation
sed 's/^  viscosity:/\tviscosity:/' "$cavity" >tab.yaml
line=$(grep -n "$(printf '^\t')" tab.yaml | cut -d: -f1)
expect 0 2 "tab.yaml:$line:1: tab character in indentation; YAML allows only spaces" tab.yaml
expect 0 2 "line 3 of the value: tab character in indentation" "$cavity" \
  --set "$(printf 'fluid=\n  density: 1\n\tviscosity: 0.1')"

# ---- (8) the Python scripts
pyexpect() { # STATUS FRAGMENT SCRIPT ARGS...: status, message, no traceback
  local status=$1 fragment=$2 out rc
  shift 2
  out=$("$@" 2>&1)
  rc=$?
  [ "$rc" -eq "$status" ] || fail "(8) '$*': exit $rc, expected $status: $out"
  grep -qF -- "$fragment" <<<"$out" || fail "(8) '$*': output lacks '$fragment': $out"
  grep -q "Traceback" <<<"$out" && fail "(8) '$*': traceback: $out"
}
plot=$root/scripts/plot_monitors.py inspect=$root/scripts/inspect_checkpoint.py
"$py" -c "import h5py; h5py.File('other.h5', 'w').attrs['x'] = 1"
for s in "$plot" "$inspect"; do
  pyexpect 0 "usage: " "$s" --help
  pyexpect 2 "the following arguments are required" "$s"
done
pyexpect 0 "usage: " "$root/scripts/validate.py" --help
pyexpect 2 "unknown benchmark 'nothing'" "$root/scripts/validate.py" --only nothing
pyexpect 2 "'nothing.csv' does not exist" "$plot" nothing.csv
pyexpect 2 "is not a cubefsi monitors.csv" "$plot" "$cavity"
pyexpect 2 "is not a file" "$plot" casedir
pyexpect 0 "plot written to $ck/monitors.png" "$plot" "$ck/monitors.csv"
pyexpect 2 "'nothing.h5' does not exist" "$inspect" nothing.h5
pyexpect 2 "is not an HDF5 file" "$inspect" "$cavity"
pyexpect 2 "is HDF5 but not a cubefsi checkpoint" "$inspect" other.h5
pyexpect 0 "step, time" "$inspect" "$latest"
pyexpect 0 "name: cavity2d_re100" "$inspect" "$latest" --case
# Without site packages Debian's python lacks h5py and matplotlib.
pyexpect 2 "install it with 'sudo apt-get install python3-h5py'" /usr/bin/python3 -S "$inspect" "$latest"
pyexpect 2 "install it with 'sudo apt-get install python3-numpy'" /usr/bin/python3 -S "$plot" "$ck/monitors.csv"
for s in "$root"/scripts/*.py "$root"/scripts/bench/*.py; do
  first=$(head -1 "$s")
  case $s in */script_support.py) continue ;; esac
  [ "$first" = "#!/usr/bin/python3" ] || fail "(8) $s starts with '$first', not #!/usr/bin/python3"
  [ -x "$s" ] || fail "(8) $s is not executable"
done

# ---- (9) signals
long=(--set time.end=300 --set checkpoint.keep=1)
started() { # DIR: the run is stepping (its handlers are installed)
  for _ in $(seq 1 300); do
    [ -f "$1/monitors.csv" ] && [ "$(wc -l <"$1/monitors.csv")" -gt 3 ] && return 0
    sleep 0.05
  done
  return 1
}
checkpoints() { find "$1/checkpoints" -name 'checkpoint_*.h5' 2>/dev/null | wc -l; }

# SIGUSR1 to mpirun: exit 0, the message, a checkpoint that restarts.
d=$work/usr1
# shellcheck disable=SC2046
mpirun $(cubefsi_mpirun_flags 2) "$exe" "$cavity" "${small[@]}" "${long[@]}" --set output.directory="$d" \
  --quiet >usr1.log 2>&1 &
job=$!
started "$d" || fail "(9) SIGUSR1 run did not start"
kill -USR1 "$job"
wait "$job"
rc=$?
[ "$rc" -eq 0 ] && grep -q "stopped by SIGUSR1 at step" usr1.log || fail "(9) SIGUSR1: exit $rc: $(tail -2 usr1.log)"
[ "$(checkpoints "$d")" -eq 1 ] || fail "(9) SIGUSR1: no checkpoint"
step=$(grep -o "stopped by SIGUSR1 at step [0-9]*" usr1.log | grep -o "[0-9]*$")
expect 2 0 "restarted from $d/checkpoints/checkpoint_$(printf %09d "${step:-0}").h5" "$cavity" "${small[@]}" \
  "${long[@]}" --set output.directory="$d" --set time.max_steps=$((${step:-0} + 5)) --restart latest

# SIGTERM to mpirun with a grace: the ranks get SIGTERM after it, write the
# checkpoint, and say what mpirun did (mpirun itself exits 1).
d=$work/term
# shellcheck disable=SC2046
OMPI_MCA_odls_base_sigkill_timeout=3 mpirun $(cubefsi_mpirun_flags 2) "$exe" "$cavity" "${small[@]}" \
  "${long[@]}" --set output.directory="$d" --quiet >term.log 2>&1 &
job=$!
started "$d" || fail "(9) SIGTERM run did not start"
kill -TERM "$job"
wait "$job"
grep -qF "stopped by SIGTERM (mpirun turns SIGINT and SIGTERM into SIGTERM) at step" term.log ||
  fail "(9) SIGTERM to mpirun: $(tail -2 term.log)"
[ "$(checkpoints "$d")" -eq 1 ] || fail "(9) SIGTERM to mpirun: no checkpoint"

# SIGINT to a single process (no mpirun): reported as SIGINT.
d=$work/int
"$py" -c 'import signal, subprocess, sys
signal.signal(signal.SIGINT, signal.SIG_DFL)  # a background job of a script ignores SIGINT
sys.exit(subprocess.call(sys.argv[1:]))' "$exe" "$cavity" "${small[@]}" "${long[@]}" \
  --set output.directory="$d" --quiet >int.log 2>&1 &
job=$!
started "$d" || fail "(9) SIGINT run did not start"
pkill -INT -P "$job"
wait "$job"
rc=$?
[ "$rc" -eq 0 ] && grep -q "stopped by SIGINT at step" int.log || fail "(9) SIGINT: exit $rc: $(tail -2 int.log)"
[ "$(checkpoints "$d")" -eq 1 ] || fail "(9) SIGINT: no checkpoint"

# Ctrl-C to scripts/run.sh's launcher (SIGINT to its process group): the
# ranks get SIGUSR1, exit 0.
d=$work/ctrlc
"$py" -c 'import signal, subprocess, sys
signal.signal(signal.SIGINT, signal.SIG_DFL)
p = subprocess.Popen(sys.argv[1:], start_new_session=True)
open("ctrlc.pgid", "w").write(str(p.pid))
sys.exit(p.wait())' bash -c 'source "$0"/scripts/env.sh; cubefsi_mpirun_stoppable "${@}"' "$root" \
  $(cubefsi_mpirun_flags 2) "$exe" "$cavity" "${small[@]}" "${long[@]}" --set output.directory="$d" --quiet \
  >ctrlc.log 2>&1 &
job=$!
started "$d" || fail "(9) Ctrl-C run did not start"
kill -INT -- -"$(cat ctrlc.pgid)"
wait "$job"
rc=$?
[ "$rc" -eq 0 ] && grep -q "stopped by SIGUSR1 at step" ctrlc.log || fail "(9) Ctrl-C: exit $rc: $(tail -2 ctrlc.log)"

# The sbatch template run by hand (its #SBATCH lines are comments): SIGUSR1
# to the batch shell, as SLURM's --signal=B:USR1 sends it.
d=$work/sbatch
CASE=$cavity CUBEFSI=$exe LAUNCHER="mpirun $(cubefsi_mpirun_flags 2)" \
  EXTRA="${small[*]} ${long[*]} --set output.directory=$d" bash "$root/scripts/slurm/cubefsi.sbatch" \
  >sbatch.log 2>&1 &
job=$!
started "$d" || fail "(9) sbatch run did not start"
kill -USR1 "$job"
wait "$job"
rc=$?
[ "$rc" -eq 0 ] && grep -q "stopped by SIGUSR1 at step" sbatch.log || fail "(9) sbatch: exit $rc: $(tail -2 sbatch.log)"
[ "$(checkpoints "$d")" -eq 1 ] || fail "(9) sbatch: no checkpoint"

# SIGKILL of the ranks while the second checkpoint is being written: the
# first stays the latest, and the run continues from it.
d=$work/kill9
# shellcheck disable=SC2046
CUBEFSI_TEST_CHECKPOINT_DELAY=2 mpirun $(cubefsi_mpirun_flags 2) "$exe" "$cavity" "${small[@]}" \
  --set time.max_steps=40 --set checkpoint.every_steps=10 --set output.directory="$d" --quiet >kill9.log 2>&1 &
job=$!
for _ in $(seq 1 300); do
  [ -f "$d/checkpoints/checkpoint_000000010.h5" ] && [ -f "$d/checkpoints/checkpoint_000000020.h5.tmp" ] && break
  sleep 0.05
done
[ -f "$d/checkpoints/checkpoint_000000020.h5.tmp" ] || fail "(9) SIGKILL: the second checkpoint was never being written"
pkill -KILL -P "$job"
wait "$job"
[ -f "$d/checkpoints/checkpoint_000000020.h5" ] && fail "(9) SIGKILL: the killed write left a complete-looking file"
expect 2 0 "restarted from $d/checkpoints/checkpoint_000000010.h5: step 10" "$cavity" "${small[@]}" \
  --set time.max_steps=40 --set checkpoint.every_steps=10 --set output.directory="$d" --restart latest
grep -q "finished: 40 steps" <<<"$LAST_OUT" || fail "(9) SIGKILL: the restart did not finish: $LAST_OUT"

finish "all fault checks passed"
