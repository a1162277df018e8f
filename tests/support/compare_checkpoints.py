#!/usr/bin/python3
"""compare_checkpoints.py A.h5 B.h5 TOL: every data set of fields/ and
particles/ of two cubefsi checkpoints agrees to TOL relative to its largest
value (0: bit for bit), and so do the step, time and time-step history
attributes (exactly). Prints "equal" or the differences; exit 1 on any."""
import sys, h5py, numpy as np
a, b, tol = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r"), float(sys.argv[3])
bad = []
for g in ("fields", "particles"):
    if set(a[g]) != set(b[g]):
        bad.append(f"{g}: data sets differ")
        continue
    for k in a[g]:
        x, y = a[g][k][...], b[g][k][...]
        if x.shape != y.shape:
            bad.append(f"{g}/{k}: shape {x.shape} vs {y.shape}")
        elif tol == 0.0:
            if x.tobytes() != y.tobytes():
                bad.append(f"{g}/{k}: not bit-identical")
        elif x.size:
            scale = max(np.max(np.abs(x)), 1e-300)
            d = np.max(np.abs(x.astype(float) - y.astype(float))) / scale
            if d > tol:
                bad.append(f"{g}/{k}: relative difference {d:.3e}")
for k in ("step", "time", "dt_prev", "particle_dt_prev", "has_rhs_history"):
    if a.attrs[k] != b.attrs[k]:
        bad.append(f"attribute {k}: {a.attrs[k]} vs {b.attrs[k]}")
print("\n".join(bad) if bad else "equal")
sys.exit(1 if bad else 0)
