#!/bin/bash
# One cubefsi run as a SLURM job. Submit from the repository:
#   sbatch --export=ALL,CASE=cases/soft_disc_cavity.yaml scripts/slurm/cubefsi.sbatch
# RESTART=latest (or a file) continues a run; EXTRA holds more options
# (e.g. EXTRA="--set time.end=20").
#SBATCH --job-name=cubefsi
#SBATCH --ntasks=4
#SBATCH --time=01:00:00
# SLURM sends SIGUSR1 this long before the time limit; cubefsi then finishes
# its step, writes a checkpoint and exits 0 (B: to the batch shell, which
# forwards it below).
#SBATCH --signal=B:USR1@120
#SBATCH --output=cubefsi-%j.log
set -euo pipefail
: "${CASE:?set CASE=path/to/case.yaml}"
exe=${CUBEFSI:-$PWD/build/app/cubefsi}
args=("$CASE" --quiet)
[ -n "${RESTART:-}" ] && args+=(--restart "$RESTART")
# shellcheck disable=SC2206
[ -n "${EXTRA:-}" ] && args+=($EXTRA)
# srun delivers the signal to every task; the trap forwards the batch
# shell's copy to the job step.
srun "$exe" "${args[@]}" &
step=$!
trap 'kill -USR1 $step' USR1
wait $step || wait $step
