#!/usr/bin/env bash
# The velocity-gradient model's particle state through checkpoints:
#   (a) 40 steps vs 20 + restart + 20, at 1 and 3 ranks: bit for bit, B and
#       its rate included (the checkpoint holds them and says which model
#       wrote it);
#   (b) written at 2 ranks, restarted at 3: the same to <= 1e-12;
#   (c) a restart that changes solid_model.deformation is refused (exit 2,
#       naming the key), and so is a checkpoint whose model differs from
#       its case (exit 4), with nothing written;
#   (d) monitors.stress_roughness adds its two columns (and only then), and
#       on the disc in the cavity (64^2, t = 1) the velocity-gradient model's
#       stress is rougher near the interface than the reference map's
#       (measured 5x; the check asks for 2x), not inside.
#   test_deformation_models.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"

disc=(--set mesh.cubes=[4,4] --set mesh.cells_per_cube=8 --set monitors.every_steps=5
      --set monitors.progress_every=1000000 --set solid_model.deformation=velocity_gradient)
run_disc() { # NP DIR EXTRA...
  local np=$1 dir=$2
  shift 2
  run_cubefsi "$np" "$cases/soft_disc_cavity.yaml" "${disc[@]}" --set output.directory="$dir" --quiet "$@"
}

# ---- (a) same rank count, bit for bit
for np in 1 3; do
  full=$work/a$np-full part=$work/a$np-part
  run_disc "$np" "$full" --set time.max_steps=40 --set checkpoint.every_steps=20 >/dev/null || fail "(a) np=$np: full run"
  mkdir -p "$part/checkpoints"
  cp "$(ck "$full" 20)" "$part/checkpoints/"
  out=$(run_disc "$np" "$part" --set time.max_steps=40 --set checkpoint.every_steps=20 --restart latest) ||
    fail "(a) np=$np: restart: $out"
  r=$(compare "$(ck "$full" 40)" "$(ck "$part" 40)" 0) || fail "(a) np=$np: $r"
done
# The checkpoint says which model wrote it and carries a B that has left I.
"$py" - "$(ck "$work/a1-full" 20)" <<'PY' || fail "(a) checkpoint contents"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    model = f.attrs["deformation_model"]
    model = model.decode() if isinstance(model, bytes) else str(model)
    assert model == "velocity_gradient", model
    B = np.array(f["particles/left_cauchy_green"])
    rate = np.array(f["particles/cauchy_green_rate_prev"])
    assert B.shape == rate.shape == (len(f["particles/id"]), 6), (B.shape, rate.shape)
    assert np.max(np.abs(B[:, 3])) > 1e-4, "B_xy stayed 0"
    assert np.max(np.abs(rate)) > 0.0, "no rate history"
PY

# ---- (b) written at 2 ranks, read at 3
part=$work/b3
mkdir -p "$part/checkpoints"
run_disc 2 "$work/b2" --set time.max_steps=40 --set checkpoint.every_steps=20 >/dev/null || fail "(b) 2-rank run"
cp "$(ck "$work/b2" 20)" "$part/checkpoints/"
out=$(run_disc 3 "$part" --set time.max_steps=40 --set checkpoint.every_steps=20 --restart latest) ||
  fail "(b) restart at 3 ranks: $out"
r=$(compare "$(ck "$work/b2" 40)" "$(ck "$part" 40)" 1e-12) || fail "(b) $r"

# ---- (c) the model cannot change on a restart
wrong=$work/c
mkdir -p "$wrong/checkpoints"
cp "$(ck "$work/a1-full" 20)" "$wrong/checkpoints/"
expect 2 2 "solid_model.deformation: cannot change on a restart" "$cases/soft_disc_cavity.yaml" "${disc[@]}" \
  --set output.directory="$wrong" --set time.max_steps=40 --set solid_model.deformation=reference_map --restart latest
# A checkpoint whose stored case disagrees with its particle data (edited by hand).
cp "$(ck "$work/a1-full" 20)" "$wrong/edited.h5"
"$py" - "$wrong/edited.h5" <<'PY'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:  # a fixed-length string, as cubefsi writes it
    f.attrs["deformation_model"] = np.bytes_("reference_map")
PY
expect 2 4 "was written by the reference_map solid model" "$cases/soft_disc_cavity.yaml" "${disc[@]}" \
  --set output.directory="$wrong" --set time.max_steps=40 --restart "$wrong/edited.h5"
[ -z "$(ls "$wrong/checkpoints" | grep -v checkpoint_000000020.h5)" ] || fail "(c) a refused restart wrote a checkpoint"

# ---- (d) the roughness columns, and the difference they show
for model in reference_map velocity_gradient; do
  run 2 "$cases/soft_disc_cavity.yaml" --set output.directory="$work/d-$model" --set time.end=1 \
    --set monitors.every_steps=5 --set monitors.stress_roughness=true --set solid_model.deformation=$model -q
  [ "$rc" -eq 0 ] || fail "(d) $model: exit $rc: $(tail -2 <<<"$out")"
done
"$py" - "$work/d-reference_map/monitors.csv" "$work/d-velocity_gradient/monitors.csv" "$work/a1-full/monitors.csv" <<'PY' ||
import csv, sys
rows = [list(csv.DictReader(open(p))) for p in sys.argv[1:3]]
reference, gradient = (r[-1] for r in rows)
assert float(gradient["stress_roughness_interface"]) > 2 * float(reference["stress_roughness_interface"]), \
    (gradient["stress_roughness_interface"], reference["stress_roughness_interface"])
assert float(gradient["stress_roughness_interior"]) < 3 * float(reference["stress_roughness_interior"]), \
    (gradient["stress_roughness_interior"], reference["stress_roughness_interior"])
header = open(sys.argv[3]).readline()
assert "stress_roughness" not in header and "detB_minus_1_p50" in header, header
PY
  fail "(d) roughness columns or their values"

finish "deformation models: all checks passed"
