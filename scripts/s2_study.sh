#!/usr/bin/env bash
# S2 (soft disc in the lid cavity) to t = 20, the whole inward spiral, at
# several resolutions with the default integration; then the centroid paths'
# self-convergence (max distance between successive resolutions at equal
# times) and each run's largest clipped area change.
#   scripts/s2_study.sh [NP] [SIZES...]     (default 2 ranks; 64 128 256)
# The runs go to $CUBEFSI_STUDY_DIR (default output/s2_study).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
np=${1:-2}
shift || true
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(64 128 256)
out=${CUBEFSI_STUDY_DIR:-$CUBEFSI_ROOT/output/s2_study}
mkdir -p "$out"
for n in "${sizes[@]}"; do
  # Cubes of at most 64^2, at least 2 x 2 of them (enough for 4 ranks).
  per=$((n / 2 < 64 ? n / 2 : 64))
  cubes=$((n / per))
  start=$(date +%s)
  # shellcheck disable=SC2046
  mpirun $(cubefsi_mpirun_flags "$np") "$CUBEFSI_BUILD/app/cubefsi" "$CUBEFSI_ROOT/cases/soft_disc_cavity.yaml" \
    --quiet --set mesh.cubes="[$cubes,$cubes]" --set mesh.cells_per_cube=$per --set time.end=20 \
    --set output.directory="$out/s2_$n" --set output.overwrite=true --set output.every_time=0 \
    --set monitors.every_steps=5 | tail -1
  echo "s2 $n^2: $(( $(date +%s) - start )) s wall at $np ranks"
done
"$CUBEFSI_PYTHON" - "$out" "${sizes[@]}" <<'PY'
import csv, sys
import numpy as np
out, sizes = sys.argv[1], [int(s) for s in sys.argv[2:]]
def load(n):
    rows = list(csv.DictReader(open("%s/s2_%d/monitors.csv" % (out, n))))
    col = lambda k: np.array([float(r[k]) for r in rows])
    return col("t"), col("disc_centroid_x"), col("disc_centroid_y"), col("solid_volume_mesh_clipped")
runs = {n: load(n) for n in sizes}
for n in sizes:
    t, x, y, a = runs[n]
    print("S2 %d^2 to t = %.1f: centroid at end (%.4f, %.4f), clipped area change max %.3f %%"
          % (n, t[-1], x[-1], y[-1], 100 * np.max(np.abs(a / a[0] - 1))))
for c, f in zip(sizes, sizes[1:]):
    tc, xc, yc, _ = runs[c]
    tf, xf, yf, _ = runs[f]
    d = np.hypot(np.interp(tf, tc, xc) - xf, np.interp(tf, tc, yc) - yf)
    print("S2 centroid paths %d^2 vs %d^2: max distance %.4f (at t = %.2f)" % (c, f, d.max(), tf[d.argmax()]))
PY
