# The common start of the tests/app scripts. Source it right after
# `set -uo pipefail`, passing the cubefsi executable:
#   source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"
# It defines
#   exe          the executable, as an absolute path
#   root, cases  the repository (CUBEFSI_ROOT of scripts/env.sh, which also
#                sets up Open MPI and cubefsi_mpirun_flags) and its cases/
#   py           the Python of the checks (CUBEFSI_PYTHON, else python3)
#   work         a fresh temporary directory, made the current one, removed
#                on exit (made writable first; a script that defines
#                cleanup_first, e.g. to unmount, has it run before)
#   failures, fail MESSAGE   the count of failed checks and how to add one
#   finish MESSAGE           exit 1 naming the count if a check failed, else
#                            print MESSAGE
#   run_cubefsi NP ARGS...   cubefsi at NP ranks (0: one process, without
#                mpirun), under `timeout $run_timeout` when the script sets
#                run_timeout (seconds); prints its output (stdout and
#                stderr) and returns its status
#   run NP ARGS...           the same, the output in $out, the status in $rc
#   expect NP STATUS FRAGMENT ARGS...   checks the exit status, a fragment of
#                the output and that it reports no internal error; the
#                output in $LAST_OUT
#   expect_all NP STATUS FRAGMENT... -- ARGS...   the same with several
#                fragments
#   ck DIR STEP              the path of DIR's checkpoint of step STEP
#   compare A.h5 B.h5 TOL    every data set of fields/ and particles/ (and the
#                step, time and time-step history) of two checkpoints agree
#                to TOL relative to the largest value (0: bit for bit)

exe=$(realpath "$1")
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
root=$CUBEFSI_ROOT
cases="$root/cases"
py=${CUBEFSI_PYTHON:-python3}
run_timeout=""
work=$(mktemp -d)
test_lib_cleanup() {
  if declare -F cleanup_first >/dev/null; then
    cleanup_first
  fi
  chmod -R u+w "$work" 2>/dev/null
  rm -rf "$work"
}
trap test_lib_cleanup EXIT
cd "$work" || exit 1

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

finish() {
  if [ "$failures" -ne 0 ]; then
    echo "$failures check(s) failed"
    exit 1
  fi
  echo "$1"
}

run_cubefsi() {
  local np=$1
  shift
  local limit=()
  [ -n "$run_timeout" ] && limit=(timeout "$run_timeout")
  if [ "$np" -eq 0 ]; then
    "${limit[@]}" "$exe" "$@" 2>&1
  else
    # shellcheck disable=SC2046
    "${limit[@]}" mpirun $(cubefsi_mpirun_flags "$np") "$exe" "$@" 2>&1
  fi
}

run() {
  local np=$1
  shift
  out=$(run_cubefsi "$np" "$@")
  rc=$?
}


expect() {
  local np=$1 status=$2 fragment=$3
  shift 3
  expect_all "$np" "$status" "$fragment" -- "$@"
}

expect_all() {
  local np=$1 status=$2
  shift 2
  local fragments=()
  while [ "$1" != "--" ]; do
    fragments+=("$1")
    shift
  done
  shift
  local output status_seen f
  output=$(run_cubefsi "$np" "$@")
  status_seen=$?
  LAST_OUT=$output
  if [ "$status_seen" -ne "$status" ]; then
    fail "np=$np '${*:1:6}...': exit $status_seen, expected $status: $(tail -3 <<<"$output")"
    return
  fi
  for f in "${fragments[@]}"; do
    grep -qF -- "$f" <<<"$output" || fail "np=$np '${*:1:6}...': output lacks '$f': $(tail -3 <<<"$output")"
  done
  if grep -q "internal error" <<<"$output"; then
    fail "np=$np '${*:1:6}...': internal error: $(tail -3 <<<"$output")"
  fi
}

ck() { printf '%s/checkpoints/checkpoint_%09d.h5' "$1" "$2"; }
compare() { "$py" "$root/tests/support/compare_checkpoints.py" "$1" "$2" "$3"; }
