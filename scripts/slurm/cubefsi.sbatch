#!/bin/bash
# One cubefsi run as a SLURM job. Submit from the repository:
#   sbatch --export=ALL,CASE=cases/soft_disc_cavity.yaml scripts/slurm/cubefsi.sbatch
# RESTART=latest (or a file) continues a run; EXTRA holds more options
# (e.g. EXTRA="--set time.end=20"); LAUNCHER=mpirun starts the ranks with
# Open MPI's mpirun instead of srun (default: srun).
#SBATCH --job-name=cubefsi
#SBATCH --ntasks=4
#SBATCH --time=01:00:00
# SLURM sends SIGUSR1 to this batch shell (B:) about 120 s before the time
# limit; the trap below passes it to srun or mpirun, which both forward
# SIGUSR1 to every rank at once. cubefsi then finishes its step, writes a
# checkpoint and exits 0. Do not rely on the SIGTERM at the limit itself:
# SLURM SIGKILLs every process KillWait seconds after it (a site setting,
# often 30 s), and mpirun answers a SIGTERM of its own by SIGKILLing the
# ranks after twice odls_base_sigkill_timeout (docs/running.md, "Signals").
#SBATCH --signal=B:USR1@120
#SBATCH --output=cubefsi-%j.log
set -euo pipefail
: "${CASE:?set CASE=path/to/case.yaml}"
exe=${CUBEFSI:-$PWD/build/app/cubefsi}
args=("$CASE" --quiet)
[ -n "${RESTART:-}" ] && args+=(--restart "$RESTART")
# shellcheck disable=SC2206
[ -n "${EXTRA:-}" ] && args+=($EXTRA)
read -ra launcher <<<"${LAUNCHER:-srun}"
if [ "${launcher[0]}" = mpirun ]; then
  # mpirun's grace between its SIGTERM and SIGKILL to the ranks (1 s by
  # default): at the limit the ranks get SLURM's SIGTERM too and need time
  # to write their checkpoint. A failing job then ends this much later.
  export OMPI_MCA_odls_base_sigkill_timeout=${OMPI_MCA_odls_base_sigkill_timeout:-60}
fi
"${launcher[@]}" "$exe" "${args[@]}" &
step=$!
stop_requested=0
trap 'stop_requested=1; kill -USR1 "$step" 2>/dev/null || true' USR1
while :; do
  rc=0
  wait "$step" || rc=$?
  # The trap interrupts wait with a status above 128: wait again for the
  # run's own status.
  if [ "$rc" -gt 128 ] && [ "$stop_requested" -eq 1 ]; then
    stop_requested=0
    continue
  fi
  break
done
exit "$rc"
