#!/bin/bash
# A chain of N dependent SLURM jobs: the first starts the case (or continues
# it with RESTART=latest), each next one restarts from the newest checkpoint
# the previous left (cubefsi checkpoints on SIGUSR1 before the time limit).
#   scripts/slurm/chain.sh cases/soft_disc_cavity.yaml 5 [sbatch options...]
set -euo pipefail
case_file=${1:?usage: chain.sh CASE.yaml N [sbatch options]}
n=${2:?usage: chain.sh CASE.yaml N [sbatch options]}
shift 2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
previous=$(sbatch --parsable "$@" --export=ALL,CASE="$case_file",RESTART="${RESTART:-}" "$here/cubefsi.sbatch")
echo "job 1: $previous"
for ((i = 2; i <= n; i++)); do
  # afterany: a job that ran out of time still left its checkpoint.
  previous=$(sbatch --parsable "$@" --dependency=afterany:"$previous" \
    --export=ALL,CASE="$case_file",RESTART=latest "$here/cubefsi.sbatch")
  echo "job $i: $previous (restarts from latest)"
done
