"""Effective viscosity of a dilute suspension of elastic spheres in a Couette
cell (cases/suspension_couette.yaml) against the capillary number
Ca = mu gamma / G: runs the cell without spheres (the check that the wall
shear stress measures mu gamma) and with the spheres at each Ca, averages the
relative viscosity (tau_lo - tau_hi) / 2 / (mu gamma) over the second half
of the run, and writes suspension.md with a figure (suspension_<cells>.md
at other --cells).

    scripts/validate.py --only suspension [--ca 0.01,0.02,0.05,0.1,0.2,0.5,1,2] [--cells 32] [--np 2]
                        [--end 20] [--reuse]

--reuse keeps the runs already finished (or failed numerically) in --work
at the same end and runs the rest.

The deformation of the spheres is Taylor's D = (L - B) / (L + B) from the
principal axes of each sphere's particles at the end, averaged over them.
The row of the stiffest spheres fails when their viscosity is not within
10 % of Einstein's 1 + 2.5 phi. --quick: Ca = 0.1 alone (unless --ca) to
t = 1 (unless --end), the row then indicative.
"""
import glob
import math
import os
import time

import validate as V
from script_support import read_monitors, read_run_record

CASE = "suspension_couette.yaml"
MU, RATE, RADIUS, COUNT = 0.1, 1.0, 0.1, 12   # the case file's
PHI = COUNT * 4.0 / 3.0 * math.pi * RADIUS ** 3  # of the unit cell
CA = "0.01,0.02,0.05,0.1,0.2,0.5,1,2"


def add_options(group):
    group.add_argument("--ca", default=None, help=f"comma-separated capillary numbers (default {CA}; quick 0.1)")
    group.add_argument("--cells", type=int, default=32, help="cells per side, a multiple of 8 (default 32)")


def one(runner, name, sets, end):
    """Runs one variant into WORK/suspension/name (reusing a run at the same
    end). Returns (directory, command text, wall seconds, failure message or None)."""
    sets = sets + [f"time.end={end:g}"]

    def reusable(record):
        return record["status"] == "numerical failure" or abs(record["end_time"] - end) < 1e-9
    result = runner.run_process(f"suspension/{name}", CASE, sets, accept=(0, 3),
                                reusable=("finished", "numerical failure"), reuse_check=reusable)
    record, _ = read_run_record(result.directory)
    failure = None
    if record["status"] != "finished":
        failure = f"{record['status']} at t = {record['end_time']:.3g}: {record['reason']}"
    return result.directory, result.command, record["wall_seconds"], failure


def viscosity(monitors, start):
    """Mean and standard deviation of the relative viscosity for t >= start."""
    values = [(lo - hi) / 2.0 / (MU * RATE) for t, lo, hi in
              zip(monitors["t"], monitors["wall_shear_y_lo_x"], monitors["wall_shear_y_hi_x"]) if t >= start]
    mean = sum(values) / len(values)
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / len(values))


def taylor_deformation(directory):
    """Mean over the spheres of D = (L - B) / (L + B), L and B the largest and
    smallest principal semi-axes of each sphere's particles (last snapshot)."""
    np, h5py = V.np, V.h5py
    files = sorted(glob.glob(os.path.join(directory, "snapshots", "*.h5")))
    with h5py.File(files[-1], "r") as f:
        x = f["particles/x"][:]
        body = f["particles/body"][:]
    values = []
    for b in np.unique(body):
        # A sphere is far smaller than the cell: its nearest images across
        # the periodic x and z faces to one of its particles make it whole.
        r = x[body == b].copy()
        for a in (0, 2):
            r[:, a] -= np.round(r[:, a] - r[0, a])
        r -= r.mean(axis=0)
        axes = np.sqrt(np.linalg.eigvalsh(np.cov(r.T)))
        values.append((axes[-1] - axes[0]) / (axes[-1] + axes[0]))
    return float(np.mean(values))


def run(runner, quick):
    options = runner.options
    ca_text = options.ca or ("0.1" if quick else CA)
    end = options.end if options.end is not None else (1.0 if quick else 20.0)
    cells = options.cells
    capillary = [float(c) for c in ca_text.split(",") if c]
    if cells < 8 or cells % 8:
        raise SystemExit("validate.py: error: --cells: a multiple of 8 (cubes of 8^3 or 16^3 cells)")
    # Cubes of 16^3 where they fit: fewer ghost cells to fill than 8^3.
    side = 16 if cells % 16 == 0 else 8
    mesh = [f"mesh.cubes=[{cells // side},{cells // side},{cells // side}]",
            f"mesh.cells_per_cube={side}"] if cells != 32 else []
    # A snapshot at the end at least (the case's come every 5), for Taylor's D.
    output = [f"output.every_time={end:g}"] if end < 5.0 else []
    start = end / 2.0
    einstein = 1.0 + 2.5 * PHI
    batchelor = einstein + 6.2 * PHI ** 2

    directory, command, wall, failure = one(runner, f"n{cells}_fluid", mesh + output + ["solids=[]", "contact=null"],
                                            end)
    if failure:
        raise V.Failed(f"the run without spheres failed: {failure}")
    fluid_mean, _ = viscosity(read_monitors(os.path.join(directory, "monitors.csv")), start)
    commands = [command]
    table, points, failures, by_ca = [], [], [], {}
    for ca in capillary:
        shear = MU * RATE / ca
        directory, command, wall, failure = one(runner, f"n{cells}_ca{ca:g}",
                                                mesh + output + [f"solids.0.material.shear_modulus={shear:g}"], end)
        commands.append(command)
        if failure:
            failures.append(f"Ca = {ca:g} (G = {shear:g}): {failure}")
            continue
        mean, spread = viscosity(read_monitors(os.path.join(directory, "monitors.csv")), start)
        deformation = taylor_deformation(directory)
        points.append((ca, mean, spread))
        by_ca[ca] = command
        table.append(f"| {ca:g} | {shear:g} | {mean:.4f} ± {spread:.4f} | {(mean - 1) / PHI:.2f} | "
                     f"{100 * (mean / einstein - 1):+.1f} % | {100 * (mean / batchelor - 1):+.1f} % | "
                     f"{deformation:.4f} | {wall:.0f} |")

    plt = V.plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.errorbar([p[0] for p in points], [p[1] for p in points], yerr=[p[2] for p in points], fmt="o-",
                label=f"cubefsi, {cells}³")
    ax.axhline(einstein, color="C1", ls="--", label="Einstein 1 + 2.5Φ")
    ax.axhline(batchelor, color="C2", ls=":", label="Batchelor 1 + 2.5Φ + 6.2Φ²")
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("capillary number Ca = μγ / G")
    ax.set_ylabel("relative viscosity")
    ax.legend(fontsize=8)
    fig.tight_layout()
    name = "suspension" if cells == 32 else f"suspension_{cells}"
    fig.savefig(os.path.join(runner.out, name + ".png"), dpi=90)
    plt.close(fig)

    made = f"scripts/validate.py --only suspension{' --quick' if quick else ''} --ca {ca_text} --cells {cells} " \
           f"--np {runner.ranks} --end {end:g}"
    lines = [f"# Dilute suspension: effective viscosity against capillary number, {cells}³", "",
             f"{COUNT} elastic spheres of radius {RADIUS:g} (volume fraction Φ = {PHI:.4f}) at random positions "
             "in a Couette cell 1 × 1 × 1 (periodic in x and z, walls at y = 0 and 1 moving at ∓0.5, shear "
             f"rate 1), fluid viscosity {MU:g} (particle Reynolds number 0.1), the spheres' own viscosity the "
             f"fluid's, {cells}³ cells ({cells * 2 * RADIUS:.1f} per diameter), contact range 1 cell. Relative viscosity: the mean wall "
             f"shear stress (τ_lo − τ_hi)/2 over μγ, averaged over t ≥ {start:g} (± its standard deviation "
             f"there), to t = {end:g}. Without spheres the same cell gives {fluid_mean:.6f}. Made by "
             f"`{made}` on {time.strftime('%Y-%m-%d %H:%M')}.", "",
             "| Ca | G | relative viscosity | intrinsic (η_r − 1)/Φ | against Einstein "
             f"({einstein:.4f}) | against Batchelor ({batchelor:.4f}) | Taylor D at the end | wall s |",
             "|---|---|---|---|---|---|---|---|"] + table
    if failures:
        lines += ["", "Runs that did not finish: " + "; ".join(failures) + "."]
    lines += ["", f"![suspension]({name}.png)", "", "Commands:", ""] + [f"    {c}" for c in commands]
    print("\n".join(lines[2:]))
    setup = f"{cells}³, to t = {end:g}"
    if not points:
        rows = [V.row("Suspension viscosity", setup, "Einstein 1 + 2.5Φ", "no run finished", "within 10 %", False,
                      commands[-1])]
    else:
        ca, mean, _ = min(points)
        rows = [V.row("Suspension viscosity", f"{setup}, stiffest Ca = {ca:g}", f"Einstein 1 + 2.5Φ = {einstein:.4f}",
                      f"relative viscosity {mean:.4f} ({100 * (mean / einstein - 1):+.1f} %)",
                      "within 10 %" + (" (at t = 20)" if quick else ""),
                      None if quick else bool(abs(mean / einstein - 1.0) <= 0.10), by_ca[ca])]
    return rows, {name + ".md": "\n".join(lines) + "\n"}
