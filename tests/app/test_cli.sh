#!/usr/bin/env bash
# Command-line behaviour of the cubefsi executable: dry runs at 1-4 ranks,
# bad input -> one message on rank 0 and exit 2, no files written.
#   test_cli.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"

for np in 1 2 3 4; do
  expect "$np" 0 "imbalance:" "$cases/cavity2d_re100.yaml" --dry-run
  expect "$np" 0 "partition over $np rank(s)" "$cases/cavity3d_re1000.yaml" --dry-run
  expect "$np" 0 "dry run: case is valid" "$cases/taylor_green2d.yaml" --dry-run
done
expect 1 0 "partition over 64 rank(s) (METIS by cells)" "$cases/cavity3d_re1000.yaml" --dry-run=64
expect 1 0 "    63" "$cases/cavity3d_re1000.yaml" --dry-run=64

# Bad input: exit 2, the key named, printed once (rank 0 only).
expect 3 2 "fluid.viscosty" "$cases/cavity2d_re100.yaml" --set fluid.viscosty=0.1
n=$(grep -c "cubefsi: error" <<<"$LAST_OUT")
[ "$n" -eq 1 ] || fail "error printed $n times at 3 ranks, expected once"
expect 2 2 "did you mean 'viscosity'" "$cases/cavity2d_re100.yaml" --set fluid.viscosty=0.1
expect 3 2 "only 2 cubes" "$cases/cavity2d_re100.yaml" --set "mesh.cubes=[1,2]" --set "domain.hi=[0.5,1]"
expect 1 2 "cannot read case file" "$work/no-such-case.yaml"
expect 2 2 "unknown option '--frobnicate'" "$cases/cavity2d_re100.yaml" --frobnicate
expect 1 2 "no case file given" --quiet
expect 1 2 "--set" "$cases/cavity2d_re100.yaml" --set novalue
printf 'domain:\n  dimension: 2\n  lo: [0, 0]\n  hi: [1, 1]\nmesh:\n  cubes: [2, 2]\n  cells_per_cube: 12\nfluid:\n  viscosity: 0.01\ntime:\n  end: 1\n  dt: 0.01\n' > "$work/bad.yaml"
expect 2 2 "bad.yaml:7:" "$work/bad.yaml"
expect 1 0 "usage: cubefsi" --help

# Nothing was written by any of the failing runs (only bad.yaml is here).
left=$(ls -A "$work")
[ "$left" = "bad.yaml" ] || fail "files left behind: $left"

# The default case runs (briefly) and exits 0, with progress lines.
expect 2 0 "finished: " "$cases/cavity2d_re100.yaml" --set time.end=0.05
grep -q "^step .* poisson .* ETA" <<<"$LAST_OUT" || fail "no progress line in the output"
expect 3 0 "finished: " "$cases/taylor_green2d.yaml" --set time.end=0.01 --quiet
grep -q "^step" <<<"$LAST_OUT" && fail "--quiet still printed progress lines"
[ -s output/cavity2d_re100/monitors.csv ] || fail "no monitors.csv written"
head -1 output/cavity2d_re100/monitors.csv | grep -q "^t,step,dt,kinetic_energy" || fail "monitors.csv header"
# A second run into the same directory is refused unless told to overwrite.
expect 1 2 "holds the files of a previous run" "$cases/cavity2d_re100.yaml" --set time.end=0.01
expect 1 0 "finished: " "$cases/cavity2d_re100.yaml" --set time.end=0.01 --set output.overwrite=true
# A flow that outruns its step stops with exit 3, naming step, cube and cell
# (a fixed dt above the initial limit is refused before the run instead, see
# test_faults_limits.sh; here gravity, which sets no limit, accelerates a
# heavy disc beyond the CFL limit within the first step).
expect 2 3 "advective CFL number" "$cases/soft_disc_cavity.yaml" --set "fluid.gravity=[0, -1e5]" \
  --set solids.0.material.density=2 --set output.directory=output/blowup
grep -q "at step 1, t = 0.00781[0-9]*, cube [0-9]*, cell (" <<<"$LAST_OUT" || fail "CFL message lacks step/cube/cell: $LAST_OUT"
# A solid case runs and reports its body.
expect 2 0 "disc: centroid" "$cases/soft_disc_cavity.yaml" --set time.end=0.05 --set monitors.progress_every=10
grep -q "disc_centroid_x" output/soft_disc_cavity/monitors.csv || fail "no body columns in monitors.csv"

finish "all command-line checks passed"
