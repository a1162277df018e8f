#!/usr/bin/env bash
# Limits checked before a run (docs/running.md, "Limits checked before a run"):
#   (a) memory: the dry run prints the estimate (and the particles per rank
#       with solids); a run far beyond the node's memory stops with exit 2,
#       the figure and nothing written, within seconds;
#   (b) absurd values (viscosity, shear modulus, lid speed, dt, a fixed dt far
#       above the stability limit): exit 2 naming key and line; every case in
#       cases/ still passes;
#   (c) solid geometry (outside, second body outside, through a wall, across
#       a periodic boundary, covering the domain, overlapping): exit 2 naming
#       the solid, its shape and line; a body close to a wall warns and runs.
#   test_faults_limits.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"

line_of() { grep -n -- "$2" "$1" | head -1 | cut -d: -f1; }

# ---- (a) memory -------------------------------------------------------------
expect_all 2 0 "memory estimate (peak resident" "per rank (rank " "total " -- "$cases/cavity2d_re100.yaml" --dry-run
expect_all 1 0 "particles per rank: min / mean / max = " "imbalance: " "memory estimate" -- \
  "$cases/soft_disc_cavity.yaml" --dry-run=4
# 4.3e9 cells: refused before anything is partitioned, allocated or written.
# (The address-space cap keeps a regression from taking the machine's memory.)
for np in 2; do
  start=$(date +%s)
  out=$(ulimit -v 8000000; timeout 120 mpirun $(cubefsi_mpirun_flags "$np") "$exe" "$cases/cavity2d_re100.yaml" \
    --set "mesh.cubes=[1024,1024]" --set mesh.cells_per_cube=64 --set output.directory="$work/huge" 2>&1)
  rc=$?
  seconds=$(($(date +%s) - start))
  [ "$rc" -eq 2 ] || { fail "np=$np 1024^2 cubes of 64^2: exit $rc, expected 2"; echo "$out" | tail -3; }
  grep -q "expected to need [0-9.]* TiB of memory .* only [0-9.]* [GMT]iB available (MemAvailable)" <<<"$out" ||
    fail "np=$np 1024^2: message lacks the estimate and MemAvailable: $(grep error <<<"$out")"
  [ "$seconds" -le 20 ] || fail "np=$np 1024^2: refusal took $seconds s"
  [ -e "$work/huge" ] && fail "np=$np 1024^2: the output folder was created"
done

# ---- (b) absurd values ------------------------------------------------------
sed 's/viscosity: 0.01/viscosity: 1e308/' "$cases/cavity2d_re100.yaml" >visc.yaml
expect_all 1 2 "visc.yaml:$(line_of visc.yaml 1e308):" "fluid.viscosity: " "diffusion number" -- visc.yaml --dry-run
sed 's/viscosity: 0.01/viscosity: 1e308\n  viscous_time_integration: explicit/' "$cases/cavity2d_re100.yaml" >visc_explicit.yaml
expect_all 1 2 "visc_explicit.yaml:$(line_of visc_explicit.yaml 1e308):" "fluid.viscosity: " "steps" -- \
  visc_explicit.yaml --dry-run
sed 's/shear_modulus: 0.1/shear_modulus: 1e308/' "$cases/soft_disc_cavity.yaml" >stiff.yaml
expect_all 1 2 "stiff.yaml:$(line_of stiff.yaml 1e308):" "solids.0.material.shear_modulus: " "elastic limit" -- \
  stiff.yaml --dry-run
sed 's/velocity: \[1, 0\]/velocity: [1e300, 0]/' "$cases/cavity2d_re100.yaml" >lid.yaml
expect_all 1 2 "lid.yaml:$(line_of lid.yaml 1e300):" "boundary.y_hi.velocity: " "advective limit" -- lid.yaml --dry-run
sed 's/dt: 0.002 /dt: 1e-300 /' "$cases/taylor_green2d.yaml" >tiny_dt.yaml
expect_all 1 2 "tiny_dt.yaml:$(line_of tiny_dt.yaml 1e-300):" "time.dt: dt = 1e-300 with time.end = 0.2 makes 2e+299 steps" -- \
  tiny_dt.yaml --dry-run
# 130 times the advective limit h / U = 1/64 of the lid.
sed 's/cfl: 0.5/dt: 2.03/' "$cases/cavity2d_re100.yaml" >big_dt.yaml
expect_all 2 2 "big_dt.yaml:$(line_of big_dt.yaml 'dt: 2.03'):" "time.dt: dt = 2.03 exceeds the stability limit" \
  "0.01562 (advective" "factor 129.9" -- big_dt.yaml
[ -e output/cavity2d_re100 ] && fail "a refused case created its output folder"
# The same through --set names the --set.
expect_all 1 2 "--set time.dt: dt = 0.5 exceeds the stability limit" -- "$cases/cavity2d_re100.yaml" \
  --set time.cfl=null --set time.dt=0.5 --dry-run
# Legitimate cases are not refused (test_case_config parses every file in
# cases/ with these checks; here a long time.end bounded by max_steps).
expect_all 1 0 "dry run: case is valid" -- "$cases/cavity2d_re100.yaml" --set time.end=1e9 --set time.max_steps=10 --dry-run

# ---- (c) solid geometry -----------------------------------------------------
# case NAME SOLIDS [BOUNDARY]: the unit cavity with these solids
lid="  y_hi: {type: wall, velocity: [1, 0]}"
case_with() {
  cat >"$1.yaml" <<EOF
name: $1
domain: {dimension: 2, lo: [0, 0], hi: [1, 1]}
mesh: {cubes: [4, 4], cells_per_cube: 16}
fluid: {viscosity: 0.01}
boundary:
${3:-$lid}
solids:
$2
time: {end: 0.02, cfl: 0.5}
output: {directory: out_$1}
EOF
}
m="material: {shear_modulus: 0.1}"
case_with outside "  - {name: far, shape: {type: circle, center: [2, 2], radius: 0.2}, $m}"
expect_all 2 2 "outside.yaml:8:" "solids.0.shape: solid 0 'far' (circle at (2, 2), radius 0.2) lies entirely outside" -- \
  outside.yaml
[ -e out_outside ] && fail "a body outside the domain still created the output folder"
case_with second_outside "  - {name: in, shape: {type: circle, center: [0.5, 0.5], radius: 0.2}, $m}
  - name: out
    shape: {type: rectangle, lo: [1.5, 0.2], hi: [1.8, 0.4]}
    $m"
expect_all 1 2 "second_outside.yaml:10:" "solids.1.shape: solid 1 'out' (rectangle [1.5, 1.8] x [0.2, 0.4]) lies entirely outside" -- \
  second_outside.yaml --dry-run
case_with cut "  - {name: cut, shape: {type: circle, center: [0.1, 0.5], radius: 0.2}, $m}"
expect_all 1 2 "cut.yaml:8:" "solids.0.shape: solid 0 'cut' (circle" "reaches through the wall face x_lo" -- cut.yaml --dry-run
periodic_x="  x_lo: {type: periodic}
  x_hi: {type: periodic}"
case_with across "  - {name: wrap, shape: {type: circle, center: [0.05, 0.5], radius: 0.2}, $m}" "$periodic_x"
expect_all 1 2 "across.yaml:9:" "solids.0.shape: solid 0 'wrap' (circle" "crosses the periodic boundary in x" -- \
  across.yaml --dry-run
case_with band "  - {name: band, shape: {type: rectangle, lo: [-0.5, 0.4], hi: [1.5, 0.6]}, $m}" "$periodic_x"
expect_all 1 0 "dry run: case is valid" -- band.yaml --dry-run
case_with covers "  - {name: all, shape: {type: rectangle, lo: [-1, -1], hi: [2, 2]}, $m}"
expect_all 1 2 "covers.yaml:8:" "solids.0.shape: solid 0 'all' (rectangle" "covers the whole domain" -- covers.yaml --dry-run
case_with overlap "  - {name: a, shape: {type: circle, center: [0.4, 0.5], radius: 0.2}, $m}
  - {name: b, shape: {type: rectangle, lo: [0.55, 0.4], hi: [0.8, 0.6]}, $m}"
expect_all 1 2 "overlap.yaml:9:" "solids.1.shape: solid 1 'b' (rectangle" "overlaps solid 0 'a' (circle" -- overlap.yaml --dry-run
case_with ring_overlap "  - name: ring
    shape: {type: difference, of: [{type: circle, center: [0.5, 0.5], radius: 0.3},
                                   {type: circle, center: [0.5, 0.5], radius: 0.2}]}
    $m
  - {name: core, shape: {type: circle, center: [0.5, 0.5], radius: 0.22}, $m}"
expect_all 1 2 "ring_overlap.yaml:12:" "solid 1 'core'" "overlaps solid 0 'ring' (difference of 2 shapes)" -- \
  ring_overlap.yaml --dry-run
# Close to the floor: one warning line on rank 0, and the run goes on.
case_with near "  - {name: low, shape: {type: circle, center: [0.5, 0.22], radius: 0.2}, $m}"
expect_all 2 0 "warning: solids.0: solid 0 'low' (circle" "0.02 from the wall face y_lo" "finished: " -- near.yaml --quiet
n=$(grep -c "^warning:" <<<"$LAST_OUT")
[ "$n" -eq 1 ] || fail "the warning was printed $n times at 2 ranks, expected once"

finish "all limit checks passed"
