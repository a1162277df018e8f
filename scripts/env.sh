# Sourced by the other scripts: paths, MPI launch settings, Python.
# shellcheck shell=bash
CUBEFSI_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# A build directory the user exported is kept; one this file chose for
# another checkout (a shell that sourced that checkout's env.sh) is not, or
# a clone's scripts would build and test the other tree.
if [ -n "${CUBEFSI_BUILD_CHOSEN_FOR:-}" ] && [ "$CUBEFSI_BUILD_CHOSEN_FOR" != "$CUBEFSI_ROOT" ]; then
  unset CUBEFSI_BUILD
fi
if [ -z "${CUBEFSI_BUILD:-}" ]; then
  CUBEFSI_BUILD=$CUBEFSI_ROOT/build
  CUBEFSI_BUILD_CHOSEN_FOR=$CUBEFSI_ROOT
  export CUBEFSI_BUILD_CHOSEN_FOR
fi
export CUBEFSI_ROOT CUBEFSI_BUILD

# Open MPI refuses to run as root unless told; only then do we tell it.
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
# Waiting ranks: Open MPI yields the core by itself when a node is
# oversubscribed (more ranks than cores, --oversubscribe) and spins otherwise.
# Forcing the yield for every job puts a sched_yield system call into every
# poll of every halo exchange, which makes B1 at 2 ranks on 2 cores slower
# (docs/benchmarks.md has the interleaved A/B).

# mpirun flags for N ranks: --oversubscribe only when N exceeds the cores.
cubefsi_mpirun_flags() {
  local np=$1 cores
  cores=$(nproc)
  if [ "$np" -gt "$cores" ]; then
    echo "-n $np --oversubscribe"
  else
    echo "-n $np"
  fi
}

# Debian's Python has numpy/h5py/matplotlib from apt; a pyenv or venv python
# first on PATH may not.
CUBEFSI_PYTHON=${CUBEFSI_PYTHON:-/usr/bin/python3}
export CUBEFSI_PYTHON

# mpirun ARGS... in its own process group, waited for; returns its status.
# Ctrl-C (which then reaches only this shell) and SIGTERM to this shell are
# passed on as SIGUSR1, the stop signal mpirun forwards to the ranks at
# once: the run finishes its step, writes a checkpoint and exits 0. (mpirun
# answers SIGINT and SIGTERM itself by sending the ranks SIGTERM only
# odls_base_sigkill_timeout seconds later, 1 s by default, and SIGKILL as
# long again after that; a longer timeout delays every abnormal end of a
# job by twice its length, so it is not raised here.) A second Ctrl-C is
# passed on as SIGTERM, which mpirun answers by ending the ranks.
cubefsi_mpirun_stoppable() {
  local pid rc stops=0 seen=0 monitor=+m
  [[ $- == *m* ]] && monitor=-m
  set -m
  mpirun "$@" &
  pid=$!
  set "$monitor"
  trap 'stops=$((stops + 1)); if [ "$stops" -eq 1 ]; then kill -USR1 "$pid"; else kill -TERM "$pid"; fi 2>/dev/null || true' INT TERM
  while :; do
    rc=0
    wait "$pid" || rc=$?
    # A status above 128 with a new stop counted is the trap interrupting
    # the wait, not mpirun's end: wait again (bash keeps the status).
    if [ "$rc" -gt 128 ] && [ "$stops" -gt "$seen" ]; then
      seen=$stops
      continue
    fi
    break
  done
  trap - INT TERM
  return "$rc"
}
