#!/usr/bin/env bash
# Numerical failures, body velocities and the progress line of cubefsi:
#   (A) a non-finite pressure solve (a lid velocity of 1e200 for at most 20
#       steps, accepted, whose advective flux overflows) and a pressure solve
#       that cannot converge:
#       exit 3, the message names the solver, step, time, cube, cell and
#       position, the same at 1 and 3 ranks;
#   (B) at that failure: the failure state as the last snapshot (readable,
#       attribute "failure", in fields.xmf), the timing table, no checkpoint
#       of it; the last good checkpoint is still `latest` and continues;
#   (C) solids[].velocity: the body starts moving (a heavy disc at the given
#       velocity, a neutrally buoyant one at half of it: the projection
#       conserves momentum), identical monitors at 1 and 3 ranks;
#   (D) the ETA counts the steps left to time.max_steps, and each body gets
#       its own progress line with its own figures.
#   test_faults_failures.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"
has() { grep -qF -- "$1" <<<"$out" || fail "$2: output lacks '$1'"; }

# ---- (A) the first bad cell of the pressure solve, named the same at any rank count
cavity=("$cases/cavity2d_re100.yaml" --set mesh.cubes=[4,4] --set mesh.cells_per_cube=8
        --set fluid.viscous_time_integration=explicit --quiet)
blowup=(--set "boundary.y_hi.velocity=[1e200,0]" --set time.max_steps=20)
declare -A message
for np in 1 3; do
  run "$np" "${cavity[@]}" "${blowup[@]}" --set output.directory=nan$np
  [ "$rc" -eq 3 ] || fail "(A) np=$np: NaN in the Poisson solve: exit $rc, expected 3"
  for f in "pressure solver multigrid: NaN/Inf in the right-hand side" "at step 1, t = 1.5625e-202" "cube 12, cell (0, 7)" \
           "global cell (0, 31)" "x = (0.015625, 0.984375)"; do
    has "$f" "(A) np=$np"
  done
  message[$np]=$(grep "cubefsi: error" <<<"$out")
done
[ "${message[1]}" = "${message[3]}" ] || fail "(A) the message differs between 1 and 3 ranks: ${message[1]} / ${message[3]}"
run 2 "${cavity[@]}" --set poisson.max_iterations=1 --set poisson.tolerance=1e-12 --set output.directory=slow
[ "$rc" -eq 3 ] || fail "(A) no convergence: exit $rc, expected 3"
grep -q "at step 1, t = [0-9.e-]* (dt = [0-9.e-]*): pressure solver multigrid: not converged after 1 iterations (relative residual [0-9.e-]*, tolerance 1e-12)" <<<"$out" ||
  fail "(A) no convergence: message lacks solver, step, time, residual or tolerance: $(grep error <<<"$out")"

# ---- (B) failure state, timing table, the last good checkpoint stays `latest`
ck=(--set output.directory=run --set output.every_steps=5 --set checkpoint.every_steps=5)
run 3 "${cavity[@]}" "${ck[@]}" --set time.max_steps=10
[ "$rc" -eq 0 ] || fail "(B) the good run: exit $rc: $out"
good=run/checkpoints/checkpoint_000000010.h5
sum=$(md5sum <"$good")
# The same case from step 10 with the overflowing lid: it fails a few steps on.
run 3 "${cavity[@]}" "${ck[@]}" --set time.max_steps=20 "${blowup[@]}" --restart latest
[ "$rc" -eq 3 ] || fail "(B) the failing restart: exit $rc, expected 3"
for f in "step" "t =" "cube" "cell" "timing (wall seconds" "communication per step" \
         "last good checkpoint $good"; do
  has "$f" "(B)"
done
step=$(sed -n 's/^numerical failure at step \([0-9]*\),.*/\1/p' <<<"$out")
if [ -z "$step" ]; then
  fail "(B) no 'numerical failure at step' line"
else
  snap=$(printf 'run/snapshots/snapshot_%09d.h5' "$step")
  has "failure state written to $snap" "(B)"
  [ -e "$(printf 'run/checkpoints/checkpoint_%09d.h5' "$step")" ] && fail "(B) a checkpoint of the failure state was written"
  r=$("$py" - "$snap" "$step" <<'EOF'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    step, msg = int(f.attrs["step"][0]), f.attrs["failure"].decode()
    assert step == int(sys.argv[2]), f"step attribute {step}"
    assert "pressure solver" in msg and "cube" in msg, f"failure attribute: {msg}"
    u = f["cells/velocity"][...]
    assert u.shape == (32, 32, 3), f"velocity shape {u.shape}"
    print("ok")
EOF
  ) || fail "(B) failure snapshot unreadable or wrong: $r"
  grep -q "snapshots/$(basename "$snap"):/cells/velocity" run/fields.xmf || fail "(B) the failure snapshot is not in fields.xmf"
fi
[ "$(md5sum <"$good")" = "$sum" ] || fail "(B) the last good checkpoint changed"
run 3 "${cavity[@]}" "${ck[@]}" --set time.max_steps=15 --restart latest
[ "$rc" -eq 0 ] || fail "(B) restart from latest after the failure: exit $rc"
has "restarted from $good: step 10" "(B) restart after the failure"

# ---- (C) solids[].velocity
cat >disc.yaml <<'EOF'
name: moving_disc
domain: {dimension: 2, lo: [0, 0], hi: [1, 1]}
mesh: {cubes: [4, 4], cells_per_cube: 8}
fluid: {density: 1, viscosity: 0.01}
boundary:
  x_lo: {type: periodic}
  x_hi: {type: periodic}
  y_lo: {type: periodic}
  y_hi: {type: periodic}
solids:
  - name: disc
    shape: {type: circle, center: [0.5, 0.5], radius: 0.15}
    material: {density: 100, shear_modulus: 1, viscosity: 0.01}
    velocity: [1, 0]
time: {end: 1, cfl: 0.5, max_steps: 3}
monitors: {every_steps: 1}
output: {directory: out, overwrite: true}
EOF
# velocity_x of the disc at step 1 (column disc_velocity_x of monitors.csv)
vx() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "disc_velocity_x") c = i } NR == 2 { print $c }' "$1"; }
within() { awk -v v="$1" -v ref="$2" -v tol="$3" 'BEGIN { d = v - ref; if (d < 0) d = -d; exit !(d <= tol) }'; }
run 1 disc.yaml --quiet --set output.directory=heavy1
v=$(vx heavy1/monitors.csv)
within "$v" 1 0.05 || fail "(C) heavy disc: velocity $v at step 1, expected 1 within 5 %"
run 3 disc.yaml --quiet --set output.directory=heavy3
r=$("$py" - heavy1/monitors.csv heavy3/monitors.csv <<'EOF'
import sys, csv
a, b = (list(csv.reader(open(p))) for p in sys.argv[1:])
assert a[0] == b[0] and len(a) == len(b) == 4, "rows or columns differ"
for ra, rb in zip(a[1:], b[1:]):
    for name, x, y in zip(a[0], ra, rb):
        if name != "wall_seconds" and abs(float(x) - float(y)) > 1e-12 * max(1.0, abs(float(x))):
            raise SystemExit(f"{name}: {x} at 1 rank, {y} at 3")
EOF
) || fail "(C) monitors at 1 and 3 ranks differ: $r"
run 1 disc.yaml --quiet --set output.directory=still --set "solids.0.velocity=[0,0]"
v=$(vx still/monitors.csv)
within "$v" 0 0.01 || fail "(C) a disc without velocity moves: $v"
# Neutrally buoyant: the added mass of a disc is the fluid it displaces.
run 1 disc.yaml --quiet --set output.directory=neutral --set solids.0.material.density=1
v=$(vx neutral/monitors.csv)
within "$v" 0.5 0.05 || fail "(C) neutrally buoyant disc: velocity $v at step 1, expected 0.5 within 10 %"

# ---- (D) progress lines: ETA to max_steps, one line per body
cat >two.yaml <<'EOF'
name: two_discs
domain: {dimension: 2, lo: [0, 0], hi: [1, 1]}
mesh: {cubes: [4, 4], cells_per_cube: 8}
fluid: {density: 1, viscosity: 0.01}
boundary:
  y_hi: {type: wall, velocity: [1, 0]}
solids:
  - name: small
    shape: {type: circle, center: [0.3, 0.5], radius: 0.1}
    material: {density: 1, shear_modulus: 0.1}
  - name: large
    shape: {type: circle, center: [0.65, 0.5], radius: 0.2}
    material: {density: 1, shear_modulus: 10}
time: {end: 1000, cfl: 0.5, max_steps: 40}
monitors: {every_steps: 100, progress_every: 10}
output: {directory: two, overwrite: true}
EOF
run 2 two.yaml
[ "$rc" -eq 0 ] || fail "(D) two bodies: exit $rc"
# At step 10 of 40 the ETA is about 30 steps' time, not (t_end - t) / t of it.
line=$(grep "^step *10 " <<<"$out")
eta=$(sed -n 's/.* \([0-9.e+-]*\) ms\/step  ETA \([0-9.e+-]*\) s$/\1 \2/p' <<<"$line")
awk -v ms="${eta% *}" -v eta="${eta#* }" 'BEGIN { exit !(eta != "" && eta <= 3 * 30 * ms / 1000 + 0.5) }' ||
  fail "(D) ETA at step 10 of 40 ignores max_steps: $line"
grep -q "^step *40 .*ETA 0 s$" <<<"$out" || fail "(D) no ETA 0 at the last step"
# Each body its own line, area close to pi r^2.
for body in "small 0.1" "large 0.2"; do
  name=${body% *} radius=${body#* }
  n=$(grep -c "^    $name: centroid (" <<<"$out")
  [ "$n" -eq 4 ] || fail "(D) $n progress lines of body $name, expected 4"
  area=$(grep "^    $name: centroid (" <<<"$out" | tail -1 | sed -n 's/.*area on mesh (clipped) \([0-9.e+-]*\) .*/\1/p')
  within "${area:-0}" "$(awk -v r="$radius" 'BEGIN { print 3.14159265 * r * r }')" \
    "$(awk -v r="$radius" 'BEGIN { print 0.05 * 3.14159265 * r * r }')" ||
    fail "(D) body $name: area on mesh ${area:-none}, expected pi r^2 = pi $radius^2 within 5 %"
done
grep -q "^    small: .*large" <<<"$out" && fail "(D) the bodies share a progress line"

finish "all failure, body velocity and progress checks passed"
