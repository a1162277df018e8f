#!/usr/bin/env bash
# The step as the method's flowchart, seen from outside: a run prints the
# stages of its step in the method's order at start-up (eleven with a solid,
# the reference map's two cell stages replaced by the velocity-gradient
# model's L and B stages, a contact stage with contact on, the three fluid
# stages without), and its timing summary has one row per stage, in the same
# order, whose seconds add up to no more than the loop.
#   test_stages.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"

solid_stages="particle velocity (v^n at x^n) -> predictor (u*, Rhie-Chow U*_f) -> pressure Poisson -> velocity correction -> particle move (AB2) -> particle migration -> X to cells -> F^-1 = dX/dx, F -> sigma on particles -> stress and phi to the mesh -> Poisson coefficients from rho"
gradient_stages="particle velocity (v^n at x^n) -> L^n = grad u at x^n -> predictor (u*, Rhie-Chow U*_f) -> pressure Poisson -> velocity correction -> B^{n+1} by AB2 -> particle move (AB2) -> particle migration -> sigma on particles -> stress and phi to the mesh -> Poisson coefficients from rho"
contact_stages="particle velocity (v^n at x^n) -> predictor (u*, Rhie-Chow U*_f) -> pressure Poisson -> velocity correction -> particle move (AB2) -> particle migration -> X to cells -> F^-1 = dX/dx, F -> sigma on particles -> contact gaps and forces -> stress and phi to the mesh -> Poisson coefficients from rho"
fluid_stages="predictor (u*, Rhie-Chow U*_f) -> pressure Poisson -> velocity correction"

# The timing rows: the stages, in the same order, each with its id, then the
# run loop's total; the stages' seconds (max over ranks) add up to no more
# than the total.
timing_check='
import re, sys
stages = sys.argv[1].split(" -> ")
rows = re.findall(r"^  (\S.*?)\s+(?:\[(\w+)\]\s+)?(-?[0-9.]+) /\s+(-?[0-9.]+)$", sys.stdin.read(), re.M)
names = [r[0] for r in rows]
seconds = {r[0]: float(r[3]) for r in rows}
assert names[:len(stages)] == stages, (names, stages)
ids = [r[1] for r in rows[:len(stages)]]
assert all(ids) and len(set(ids)) == len(ids), ids
assert all(seconds[s] >= 0 for s in stages), seconds
assert sum(seconds[s] for s in stages) <= 0.002 * len(stages) + 1.01 * seconds["total run loop"], seconds
'

# check NP CASE EXPECTED_STAGES overrides...
runs=0
check() {
  local np=$1 case=$2 stages=$3
  shift 3
  runs=$((runs + 1))
  run "$np" "$cases/$case" --set output.directory="$work/run$runs" "$@"
  [ "$rc" -eq 0 ] || { fail "$case at $np ranks: exit $rc"; echo "$out" | tail -5; return; }
  local printed
  printed=$(grep '^step stages: ' <<<"$out" | sed 's/^step stages: //')
  [ "$printed" = "$stages" ] || fail "$case at $np ranks: stages printed as '$printed', expected '$stages'"
  [ "$(grep -c '^step stages: ' <<<"$out")" = 1 ] || fail "$case at $np ranks: the stage list is not printed once"
  # The timing rows: the same stages, same order, then the run loop's total.
  python3 -c "$timing_check" "$stages" <<<"$out" || fail "$case at $np ranks: timing rows do not match the stages"
}

for np in 1 3; do
  check "$np" soft_disc_cavity.yaml "$solid_stages" --set mesh.cubes="[4,4]" --set mesh.cells_per_cube=8 --set time.max_steps=10
  check "$np" soft_disc_cavity.yaml "$gradient_stages" --set mesh.cubes="[4,4]" --set mesh.cells_per_cube=8 \
    --set time.max_steps=10 --set solid_model.deformation=velocity_gradient
  check "$np" soft_disc_cavity.yaml "$contact_stages" --set mesh.cubes="[4,4]" --set mesh.cells_per_cube=8 \
    --set time.max_steps=10 --set 'contact={range: 1}'
  check "$np" cavity2d_re100.yaml "$fluid_stages" --set mesh.cubes="[4,4]" --set mesh.cells_per_cube=8 --set time.max_steps=10
done

finish "stages: all checks passed"
