#!/usr/bin/python3
"""Runs the verification and validation benchmarks of docs/verification.md with
the cubefsi executable on the case files of cases/ (with --set for the
resolution and the run length), reads what the runs write (monitors.csv,
run.json, the HDF5 snapshots) and writes docs/verification/results.md (one
table: case, set-up, reference, measured, target, pass/fail, command) and
one plot per benchmark; and the studies of scripts/studies/, each with its
own page of docs/verification/.

    scripts/validate.py [--quick] [--only cavity,s2,...] [--np N] [--work DIR] [--out DIR]
                         [--set KEY=VALUE ...] [--reuse] [--exe EXE] [study options]

The registry: the benchmarks cavity, cavity3d, taylor_green, beltrami,
couette, s2, s3, s4, s5 (functions of this file) and the studies
  dkt                     drafting, kissing, tumbling of two discs: dkt.md
  s5_default              S5 at the default damping, with contact: s5_default*.md
  suspension              suspension viscosity against Ca: suspension*.md
  many_bodies             64 spheres at several rank counts: many_bodies.md
  reference_map_settings  S5's reference-map settings on S2, S3: reference_map_settings.md
  models                  the two deformation models side by side: models*.md
(scripts/studies/NAME.py, whose docstring says what it runs). --only picks
any of them, comma-separated. Without --only the benchmarks run, not the
studies: those write their own pages rather than rows of results.md, and
at full length take from a minute (many_bodies, reference_map_settings) to
hours (suspension), so they run when named. results.md is written when
benchmarks ran (with the rows of any study run beside them); a study alone
writes its page and prints its rows.

--quick runs coarse resolutions and short ends (minutes in total); the
targets of a quick run are the suite's smoke checks where the suite has
them, otherwise the row is indicative (pass/fail "-"); a study's quick page
says so under its title. The full runs take hours (S2 at 256^2, S3 at
64^3, the 64^3 cube). Every run is niced and started by
script_support.Runner (one output directory per run under --work); --set
adds to every run, benchmark or study; --reuse takes a finished run found
in --work instead of running it again.
Exit status 0 when every checked target is met, 1 otherwise.
"""
import argparse
import importlib
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
if __name__ == "__main__":  # the studies' `import validate` is this module, not a second copy
    sys.modules.setdefault("validate", sys.modules[__name__])
from script_support import (Failed, Runner, default_exe, import_or_exit, read_monitors,  # noqa: E402,F401
                            read_run_record)

np = import_or_exit("numpy")
h5py = import_or_exit("h5py")
matplotlib = import_or_exit("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data")
# The registry. Benchmarks: functions of this file, name(runner, quick, out)
# -> (rows, plots), their rows make results.md. Studies: modules of
# scripts/studies/, each with run(runner, quick) -> (rows, pages) and
# add_options(group) for its own command-line options.
BENCHMARKS = ["cavity", "cavity3d", "taylor_green", "beltrami", "couette", "s2", "s3", "s4", "s5"]
STUDIES = ["dkt", "s5_default", "suspension", "many_bodies", "reference_map_settings", "models"]


# ---------------------------------------------------------------- reading the output


def snapshots(directory):
    """[(time, path)] of a run's snapshots, in order."""
    rows = []
    index = os.path.join(directory, "snapshots.csv")
    with open(index) as f:
        for line in f:
            parts = line.strip().split(",")
            if not parts or not parts[0].isdigit():
                continue
            path = os.path.join(directory, "snapshots", "snapshot_%09d.h5" % int(parts[0]))
            rows.append((float(parts[1]), path))
    return rows


def read_cells(path, *names):
    """Cell arrays of a snapshot ([ny, nx(, c)] or [nz, ny, nx(, c)]) and its time."""
    with h5py.File(path, "r") as f:
        return [np.array(f["cells"][n]) for n in names] + [float(f.attrs["time"])]


def last_snapshot(directory):
    return snapshots(directory)[-1][1]


def cell_centres(n, lo=0.0, hi=1.0):
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def interpolate_cells(values, wall_lo, wall_hi, x):
    """A cell-centred profile on [0, 1] at x, linear between the cells and to the
    wall values (tests/support's interpolateCellProfile)."""
    n = len(values)
    return np.interp(x, np.concatenate(([0.0], cell_centres(n), [1.0])),
                     np.concatenate(([wall_lo], values, [wall_hi])))


def read_table(path):
    rows = [line for line in open(path) if line.strip() and not line.startswith("#")]
    return np.array([[float(x) for x in row.split(",")] for row in rows[1:]])


def row(case, setup, reference, measured, target, passed, command):
    return {"case": case, "setup": setup, "reference": reference, "measured": measured, "target": target,
            "passed": passed, "command": command}


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=100)
    plt.close(fig)
    return name


# ---------------------------------------------------------------- fluid


def cavity(runner, quick, out):
    """2D lid cavity at Re 100 and 1000 against Ghia, Ghia & Shin (1982)."""
    ghia_u = read_table(os.path.join(DATA, "ghia1982_u_vertical_centreline.csv"))
    ghia_v = read_table(os.path.join(DATA, "ghia1982_v_horizontal_centreline.csv"))
    # Re, case, cells per cube (4 x 4 cubes), end, target, checked
    runs = [(100, "cavity2d_re100.yaml", 8, 12.0, 0.04, True), (1000, "cavity2d_re1000.yaml", 8, 10.0, 0.02, False)] \
        if quick else [(100, "cavity2d_re100.yaml", 16, 30.0, 0.01, True),
                       (1000, "cavity2d_re1000.yaml", 32, 50.0, 0.02, True)]
    rows, plots = [], []
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for re_number, case, n, end, target, checked in runs:
        cells = 4 * n
        sets = [f"mesh.cells_per_cube={n}", f"time.end={end:g}", f"output.every_time={end:g}",
                "output.fields=[velocity]"]
        directory, command = runner.run(f"cavity_re{re_number}_{cells}", case, sets)
        velocity, _ = read_cells(last_snapshot(directory), "velocity")
        mid = cells // 2
        u_mid = 0.5 * (velocity[:, mid - 1, 0] + velocity[:, mid, 0])  # u(x = 0.5, y)
        v_mid = 0.5 * (velocity[mid - 1, :, 1] + velocity[mid, :, 1])  # v(x, y = 0.5)
        column = 1 if re_number == 100 else 2
        dev_u = np.max(np.abs(interpolate_cells(u_mid, 0.0, 1.0, ghia_u[:, 0]) - ghia_u[:, column]))
        dev_v = np.max(np.abs(interpolate_cells(v_mid, 0.0, 0.0, ghia_v[:, 0]) - ghia_v[:, column]))
        setup = f"Re {re_number}, {cells}², t = {end:g}"
        for name, dev in (("u(y) at x = 0.5", dev_u), ("v(x) at y = 0.5", dev_v)):
            rows.append(row("2D lid cavity", setup, f"Ghia et al. 1982, {name}", f"max dev {dev:.4f}",
                            f"≤ {target}" + ("" if checked else " (at 128², t = 50)"),
                            bool(dev <= target) if checked else None, command))
        y = cell_centres(cells)
        axes[0].plot(u_mid, y, "-", label=f"Re {re_number}, {cells}²")
        axes[0].plot(ghia_u[:, column], ghia_u[:, 0], "o", mfc="none", label=f"Ghia Re {re_number}")
        axes[1].plot(y, v_mid, "-", label=f"Re {re_number}, {cells}²")
        axes[1].plot(ghia_v[:, 0], ghia_v[:, column], "o", mfc="none", label=f"Ghia Re {re_number}")
    axes[0].set_xlabel("u(x = 0.5, y)")
    axes[0].set_ylabel("y")
    axes[1].set_xlabel("x")
    axes[1].set_ylabel("v(x, y = 0.5)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("2D lid-driven cavity against Ghia, Ghia & Shin (1982)")
    plots.append(save(fig, out, "cavity2d.png"))
    return rows, plots


def centreline(field, component, axis):
    """Component on the line through the centre along axis (0 = x, 1 = y, 2 = z),
    the mean of the 2 x 2 cells around the line; field [nz, ny, nx, 3]."""
    f = field[..., component]
    m = f.shape[0] // 2
    if axis == 2:
        return f[:, m - 1:m + 1, m - 1:m + 1].mean(axis=(1, 2))
    if axis == 0:
        return f[m - 1:m + 1, m - 1:m + 1, :].mean(axis=(0, 1))
    return f[m - 1:m + 1, :, m - 1:m + 1].mean(axis=(0, 2))


def cavity3d(runner, quick, out):
    """Lid-driven cube at Re 1000 against Albensoeder & Kuhlmann (2005)."""
    n, end = (4, 1.0) if quick else (16, 30.0)
    cells = 4 * n
    sets = [f"mesh.cells_per_cube={n}", f"time.end={end:g}", f"output.every_time={end:g}", "output.fields=[velocity]"]
    directory, command = runner.run(f"cavity3d_{cells}", "cavity3d_re1000.yaml", sets)
    velocity, _ = read_cells(last_snapshot(directory), "velocity")
    uz = centreline(velocity, 0, 2)  # u(z) at x = y = 0.5
    wx = centreline(velocity, 2, 0)  # w(x) at y = z = 0.5
    ak = read_table(os.path.join(DATA, "albensoeder_kuhlmann2005_cube_re1000.csv"))
    # Their frame (tests/data): x_AK = 1/2 - z, v_AK = u; y_AK = x - 1/2, u_AK = -w.
    dev_u = np.max(np.abs(interpolate_cells(uz, 0.0, 1.0, 0.5 - ak[:, 0]) - ak[:, 1]))
    dev_w = np.max(np.abs(-interpolate_cells(wx, 0.0, 0.0, ak[:, 2] + 0.5) - ak[:, 3]))
    setup = f"Re 1000, {cells}³, t = {end:g}"
    rows = []
    if quick:
        # The suite's smoke check: the lid drags the top fluid in +x, return flow below.
        rows.append(row("3D lid cube", setup, "lid drags the flow", f"u top {uz[-1]:.3f}, min u {uz.min():.3f}",
                        "u top > 0.2, min u < -0.01", bool(uz[-1] > 0.2 and uz.min() < -0.01), command))
    for name, dev in (("u(z) at x = y = 0.5", dev_u), ("w(x) at y = z = 0.5", dev_w)):
        rows.append(row("3D lid cube", setup, f"Albensoeder & Kuhlmann 2005, {name}", f"max dev {dev:.4f}",
                        "< 0.05" + (" (at 64³, t = 30)" if quick else ""), None if quick else bool(dev < 0.05),
                        command))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    z = cell_centres(cells)
    axes[0].plot(uz, z, "-", label=f"cubefsi {cells}³")
    axes[0].plot(ak[:, 1], 0.5 - ak[:, 0], "o", mfc="none", label="Albensoeder & Kuhlmann")
    axes[0].set_xlabel("u(x = y = 0.5, z)")
    axes[0].set_ylabel("z")
    axes[1].plot(z, wx, "-", label=f"cubefsi {cells}³")
    axes[1].plot(ak[:, 2] + 0.5, -ak[:, 3], "o", mfc="none", label="Albensoeder & Kuhlmann")
    axes[1].set_xlabel("x")
    axes[1].set_ylabel("w(x, y = z = 0.5)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Lid-driven cube, Re 1000, {cells}³, t = {end:g}")
    return rows, [save(fig, out, "cavity3d.png")]


def convergence_plot(out, name, title, hs, errors, labels):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for e, label in zip(errors, labels):
        ax.loglog(hs, e, "o-", label=label)
    ref = np.array(hs)
    ax.loglog(ref, errors[0][0] * (ref / ref[0]) ** 2, "k:", label="second order")
    ax.set_xlabel("h")
    ax.set_ylabel("L2 error")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title(title)
    return save(fig, out, name)


def taylor_green(runner, quick, out):
    """2D Taylor-Green vortex: L2 errors at 32², 64², 128² converge at second order.
    Crank-Nicolson viscosity (the default) at the step of CFL 0.5 rounded down
    to end on t = 0.2 (explicit viscosity at 128² would break the viscous limit)."""
    nu, end = 0.05, 0.2
    hs, eu, ep, commands = [], [], [], []
    for n in (8, 16, 32):
        h = 2.0 * math.pi / (4 * n)
        dt = end / math.ceil(end / (0.25 * h))
        sets = [f"mesh.cells_per_cube={n}", f"time.dt={dt!r}", f"time.end={end:g}",
                "fluid.viscous_tolerance=1e-10", f"output.every_time={end:g}", "output.fields=[velocity, pressure]"]
        directory, command = runner.run(f"taylor_green_{4 * n}", "taylor_green2d.yaml", sets)
        velocity, pressure, t = read_cells(last_snapshot(directory), "velocity", "pressure")
        x = cell_centres(4 * n, 0.0, 2.0 * math.pi)
        X, Y = np.meshgrid(x, x)  # [ny, nx]
        decay = math.exp(-2.0 * nu * t)
        du = velocity[..., 0] + np.cos(X) * np.sin(Y) * decay
        dv = velocity[..., 1] - np.sin(X) * np.cos(Y) * decay
        pe = -0.25 * (np.cos(2 * X) + np.cos(2 * Y)) * decay ** 2
        dp = (pressure - pressure.mean()) - (pe - pe.mean())
        hs.append(h)
        eu.append(math.sqrt(np.mean(du ** 2 + dv ** 2)))
        ep.append(math.sqrt(np.mean(dp ** 2)))
        commands.append(command)
    order_u = [math.log2(eu[0] / eu[1]), math.log2(eu[1] / eu[2])]
    order_p = math.log2(ep[1] / ep[2])
    setup = "32², 64², 128², t = 0.2, dt at CFL 0.5"
    rows = [row("Taylor-Green 2D", setup, "exact solution", "velocity order %.2f, %.2f" % tuple(order_u),
                "≥ 1.9", bool(min(order_u) >= 1.9), commands[-1]),
            row("Taylor-Green 2D", setup, "exact solution", f"pressure order {order_p:.2f} (64² to 128²)",
                "(converges)", None, commands[-1]),
            row("Taylor-Green 2D", "128², t = 0.2", "exact solution", f"L2 velocity error {eu[2]:.2e}", "< 3e-5",
                bool(eu[2] < 3e-5), commands[-1])]
    plot = convergence_plot(out, "taylor_green.png", "Taylor-Green vortex, t = 0.2", hs, [eu, ep],
                            ["velocity", "pressure (mean removed)"])
    return rows, [plot]


def beltrami(runner, quick, out):
    """3D Ethier-Steinman Beltrami flow: L2 velocity errors converge at second order."""
    a, d, nu, end = math.pi / 4.0, math.pi / 2.0, 0.1, 0.1
    resolutions = (2, 4) if quick else (2, 4, 6)
    hs, errors, commands = [], [], []
    for cubes in resolutions:
        h = 2.0 / (cubes * 8)
        dt = end / math.ceil(end / min(0.05 * h, 0.5 * h * h / (16.0 * nu)))
        sets = [f"mesh.cubes=[{cubes},{cubes},{cubes}]", "mesh.cells_per_cube=8",
                f"time={{end: {end:g}, dt: {dt!r}}}", "poisson.tolerance=1e-10", f"output.every_time={end:g}",
                "output.fields=[velocity]"]
        directory, command = runner.run(f"beltrami_{cubes * 8}", "beltrami3d.yaml", sets)
        velocity, t = read_cells(last_snapshot(directory), "velocity")
        x = cell_centres(cubes * 8, -1.0, 1.0)
        Z, Y, X = np.meshgrid(x, x, x, indexing="ij")  # [nz, ny, nx]
        e = math.exp(-nu * d * d * t)
        exact = [-a * (np.exp(a * X) * np.sin(a * Y + d * Z) + np.exp(a * Z) * np.cos(a * X + d * Y)) * e,
                 -a * (np.exp(a * Y) * np.sin(a * Z + d * X) + np.exp(a * X) * np.cos(a * Y + d * Z)) * e,
                 -a * (np.exp(a * Z) * np.sin(a * X + d * Y) + np.exp(a * Y) * np.cos(a * Z + d * X)) * e]
        hs.append(h)
        errors.append(math.sqrt(np.mean(sum((velocity[..., c] - exact[c]) ** 2 for c in range(3)))))
        commands.append(command)
    orders = [math.log2(errors[0] / errors[1])]
    if len(errors) > 2:
        orders.append(math.log(errors[1] / errors[2]) / math.log(1.5))
    setup = ", ".join(f"{int(round(2 / h))}³" for h in hs) + ", t = 0.1, dt ∝ h"
    rows = [row("Beltrami 3D", setup, "exact solution", "velocity order " + ", ".join(f"{o:.2f}" for o in orders),
                "≥ 1.8", bool(min(orders) >= 1.8), commands[-1])]
    plot = convergence_plot(out, "beltrami.png", "Ethier-Steinman Beltrami flow, t = 0.1", hs, [errors], ["velocity"])
    return rows, [plot]


# ---------------------------------------------------------------- FSI


def exact_couette(y, t):
    """u(y, t) of the periodic state of the oscillating Couette sandwich
    (V = 1, omega = pi, rho = 1, mu_f = 1, mu_s = 0, G = 5, slab |y| <= 1/2)."""
    omega, G, mu_f, ls, lf = math.pi, 5.0, 1.0, 0.5, 0.5
    mu_star = G / (1j * omega)
    kf = np.sqrt(1j * omega / mu_f)
    ks = np.sqrt(1j * omega / mu_star)
    c = 1.0 / (np.sinh(ks * ls) * np.cosh(kf * lf) + (mu_star * ks / (mu_f * kf)) * np.cosh(ks * ls) * np.sinh(kf * lf))
    yy = np.abs(y)
    solid = c * np.sinh(ks * yy)
    d1 = c * np.sinh(ks * ls)
    d2 = mu_star * ks * c * np.cosh(ks * ls) / (mu_f * kf)
    fluid = d1 * np.cosh(kf * (yy - ls)) + d2 * np.sinh(kf * (yy - ls))
    u = np.where(yy <= ls, solid, fluid)
    return np.sign(y) * np.imag(u * np.exp(1j * omega * t))


def couette(runner, quick, out):
    """S1: oscillating Couette sandwich against the exact periodic solution at phases 0 and 0.8."""
    # cells per cube (1 x 8 cubes over y in [-1, 1]: h = 1 / (4 n)), phase-0 time, target
    runs = [(4, 4.0, None), (8, 4.0, None)] if quick else [(8, 16.0, 0.03), (16, 16.0, 0.015)]
    errors, rows = [], []
    fig, ax = plt.subplots(figsize=(6, 5))
    for n, t0, target in runs:
        end = t0 + 0.8
        sets = [f"mesh.cells_per_cube={n}", f"time.end={end:g}", "output.every_time=0.4", "output.fields=[velocity]"]
        directory, command = runner.run(f"couette_{4 * n}", "couette_sandwich.yaml", sets)
        worst = 0.0
        for phase in (0.0, 0.8):
            t_snap, path = min(snapshots(directory), key=lambda s: abs(s[0] - (t0 + phase)))
            velocity, t = read_cells(path, "velocity")
            u = velocity[..., 0].mean(axis=1)  # mean over x, [ny]
            y = cell_centres(len(u), -1.0, 1.0)
            worst = max(worst, float(np.max(np.abs(u - exact_couette(y, t)))))
            ax.plot(u, y, "-", label=f"h = 1/{4 * n}, t = {t:.2f}")
            if n == runs[-1][0]:
                fine = np.linspace(-1, 1, 400)
                ax.plot(exact_couette(fine, t), fine, "k:", lw=1)
        errors.append(worst)
        rows.append(row("S1 Couette sandwich", f"h = 1/{4 * n}, phases 0 and 0.8 after t = {t0:g}",
                        "exact periodic solution", f"max |u - exact| {worst:.4f}",
                        f"≤ {target}" if target else "(periodic state from t ≈ 14)",
                        bool(worst <= target) if target else None, command))
    order = math.log2(errors[0] / errors[1])
    rows.append(row("S1 Couette sandwich", "h = 1/%d vs 1/%d" % (4 * runs[0][0], 4 * runs[1][0]),
                    "exact periodic solution", f"order {order:.2f}", "≥ 0.9" if not quick else "(at t = 16)",
                    None if quick else bool(order >= 0.9), ""))
    ax.set_xlabel("mean u over x")
    ax.set_ylabel("y")
    ax.axhspan(-0.5, 0.5, color="0.9", label="solid slab")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("S1: oscillating Couette sandwich (dotted: exact)")
    return rows, [save(fig, out, "couette.png")]


def body_path(monitors, body, dim):
    """(t, centroid [n, dim]) of a body from monitors.csv."""
    axes = "xyz"[:dim]
    return np.array(monitors["t"]), np.column_stack([monitors[f"{body}_centroid_{a}"] for a in axes])


def path_distance(a, b):
    """Max distance of two centroid paths at the times of the first (the second
    interpolated), up to the shorter one's end."""
    (ta, pa), (tb, pb) = a, b
    keep = ta <= tb[-1]
    other = np.column_stack([np.interp(ta[keep], tb, pb[:, c]) for c in range(pa.shape[1])])
    return float(np.max(np.linalg.norm(pa[keep] - other, axis=1))), float(ta[keep][-1])


def solid_change(monitors):
    """Relative change of the clipped solid area/volume on the mesh against the
    first row of monitors.csv (step 1: monitors.csv has no row of t = 0)."""
    v = np.array(monitors["solid_volume_mesh_clipped"])
    return (v - v[0]) / v[0]


def s2(runner, quick, out):
    """S2: soft disc in the lid cavity (Zhao, Freund & Moser 2008)."""
    # cells, cubes per axis, end
    runs = [(32, 4, 0.5), (64, 4, 0.5)] if quick else [(64, 4, 8.0), (128, 4, 8.0), (256, 8, 8.0)]
    rows, paths = [], {}
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for cells, cubes, end in runs:
        sets = [f"mesh.cubes=[{cubes},{cubes}]", f"mesh.cells_per_cube={cells // cubes}", f"time.end={end:g}",
                "monitors.every_steps=1", f"output.every_time={end:g}", "output.fields=[particles]"]
        directory, command = runner.run(f"s2_{cells}", "soft_disc_cavity.yaml", sets)
        m = read_monitors(os.path.join(directory, "monitors.csv"))
        t, c = body_path(m, "disc", 2)
        paths[cells] = (t, c)
        change = solid_change(m)
        setup = f"{cells}², t = {end:g}"
        worst = float(np.max(np.abs(change)))
        detf = (min(m["detF_min"]), max(m["detF_max"]))
        if quick and cells == 32:
            ok = detf[0] >= 0.9 and detf[1] <= 1.1 and c[-1, 0] < 0.6 and c[-1, 1] < 0.5 and abs(change[-1]) < 0.01
            rows.append(row("S2 soft disc in cavity", setup, "suite smoke check",
                            f"centroid ({c[-1, 0]:.4f}, {c[-1, 1]:.4f}), det F [{detf[0]:.3f}, {detf[1]:.3f}], "
                            f"area change {change[-1]:.2e}",
                            "x < 0.6, y < 0.5, det F in [0.9, 1.1], |area change| < 1 %", bool(ok), command))
        target = cells == 128
        rows.append(row("S2 soft disc in cavity", setup, "area conservation",
                        f"max clipped area change {100 * worst:.3f} %",
                        "≤ 1 %" if target else "(target at 128²)", bool(worst <= 0.01) if target else None, command))
        rows.append(row("S2 soft disc in cavity", setup, "Zhao et al. 2008 (trajectory)",
                        f"centroid at end ({c[-1, 0]:.4f}, {c[-1, 1]:.4f}); det F over run "
                        f"[{detf[0]:.3f}, {detf[1]:.3f}]", "(indicative)", None, command))
        line, = axes[0].plot(c[:, 0], c[:, 1], "-", lw=1, label=f"{cells}² (t ≤ {t[-1]:g})")
        with h5py.File(last_snapshot(directory), "r") as f:  # the disc's particles at the end
            x = np.array(f["particles"]["x"])
        axes[0].plot(x[:, 0], x[:, 1], ",", color=line.get_color(), alpha=0.3)
        axes[1].plot(t, 100 * change, "-", label=f"{cells}²")
    sizes = sorted(paths)
    for a, b in zip(sizes, sizes[1:]):
        d, until = path_distance(paths[a], paths[b])
        rows.append(row("S2 soft disc in cavity", f"{a}² vs {b}²", "self-convergence",
                        f"max centroid distance {d:.4f} (t ≤ {until:g})", "(indicative)", None, ""))
    axes[0].plot([0.6], [0.5], "k+", ms=10)
    axes[0].set_xlim(0, 1)
    axes[0].set_ylim(0, 1)
    axes[0].set_aspect("equal")
    axes[0].set_xlabel("$x_c$")
    axes[0].set_ylabel("$y_c$")
    axes[0].set_title("centroid trajectory, particles at the end")
    axes[1].set_xlabel("t")
    axes[1].set_ylabel("clipped area change [%]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("S2: soft disc in the lid-driven cavity")
    return rows, [save(fig, out, "s2.png")]


def s3(runner, quick, out):
    """S3: soft sphere in the lid-driven cube."""
    runs = [(16, ["time.max_steps=10"], 8.0)] if quick else [(32, [], 8.0), (64, [], 8.0)]
    rows, paths = [], {}
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for cells, extra, end in runs:
        sets = [f"mesh.cells_per_cube={cells // 4}", f"time.end={end:g}", "monitors.every_steps=1",
                "output.every_time=0", "output.every_steps=0"] + extra
        directory, command = runner.run(f"s3_{cells}", "soft_sphere_cube.yaml", sets)
        m = read_monitors(os.path.join(directory, "monitors.csv"))
        t, c = body_path(m, "sphere", 3)
        paths[cells] = (t, c)
        change = solid_change(m)
        worst = float(np.max(np.abs(change)))
        detf = (min(m["detF_min"]), max(m["detF_max"]))
        setup = f"{cells}³, " + ("10 steps" if quick else f"t = {end:g}")
        if quick:
            ok = detf[0] >= 0.9 and detf[1] <= 1.1 and c[-1, 0] < 0.6 and worst < 0.01
            rows.append(row("S3 soft sphere in cube", setup, "suite smoke check",
                            f"x {c[-1, 0]:.5f}, det F [{detf[0]:.3f}, {detf[1]:.3f}], max volume change {worst:.2e}",
                            "x < 0.6, det F in [0.9, 1.1], volume change < 1 %", bool(ok), command))
        else:
            rows.append(row("S3 soft sphere in cube", setup, "volume conservation",
                            f"max clipped volume change {100 * worst:.3f} %", "≤ 1 %", bool(worst <= 0.01), command))
            rows.append(row("S3 soft sphere in cube", setup, "(trajectory)",
                            "centroid at end (%.4f, %.4f, %.4f)" % tuple(c[-1]), "(indicative)", None, command))
        axes[0].plot(c[:, 0], c[:, 2], "-", lw=1, label=f"{cells}³")
        axes[1].plot(t, 100 * change, "-", label=f"{cells}³")
    sizes = sorted(paths)
    for a, b in zip(sizes, sizes[1:]):
        d, until = path_distance(paths[a], paths[b])
        rows.append(row("S3 soft sphere in cube", f"{a}³ vs {b}³", "self-convergence",
                        f"max centroid distance {d:.4f} (t ≤ {until:g})", "(indicative)", None, ""))
    axes[0].set_xlabel("$x_c$")
    axes[0].set_ylabel("$z_c$")
    axes[0].set_title("centroid path (x, z)")
    axes[1].set_xlabel("t")
    axes[1].set_ylabel("clipped volume change [%]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("S3: soft sphere in the lid-driven cube")
    return rows, [save(fig, out, "s3.png")]


def energy_terms(path, h, shear_modulus):
    """(t, kinetic, strain, dissipation rate) of a 2D snapshot: kinetic
    sum 1/2 rho |u|^2 h^2, strain sum min(phi, 1) G/2 (tr B - 2) h^2 of the
    cells' F, rate sum 2 mu D:D h^2 with central differences of the cell
    velocity (one-sided at the walls)."""
    velocity, density, viscosity, phi, deformation, t = read_cells(
        path, "velocity", "density", "viscosity", "volume_fraction", "deformation")
    u = velocity[..., :2]
    kinetic = 0.5 * np.sum(density * np.sum(u ** 2, axis=-1)) * h * h
    F = deformation.reshape(deformation.shape[:-1] + (3, 3))[..., :2, :2]
    tr_b = np.sum(F ** 2, axis=(-2, -1))
    strain = np.sum(np.minimum(phi, 1.0) * 0.5 * shear_modulus * (tr_b - 2.0)) * h * h
    grad = [[np.gradient(u[..., a], h, axis=1 - b) for b in range(2)] for a in range(2)]  # d_b u_a; axis 1 = x
    dd = sum((0.5 * (grad[a][b] + grad[b][a])) ** 2 for a in range(2) for b in range(2))
    rate = np.sum(2.0 * viscosity * dd) * h * h
    return t, kinetic, strain, rate


def s4(runner, quick, out):
    """S4: soft disc in a Taylor-Green vortex, energy budget (Jain et al. 2019)."""
    cells, end, every = (32, 0.1, 0.005) if quick else (128, 1.0, 0.01)
    sets = [f"mesh.cells_per_cube={cells // 4}", f"time.end={end:g}", f"output.every_time={every:g}",
            "output.fields=[velocity, density, viscosity, volume_fraction, deformation]"]
    directory, command = runner.run(f"s4_{cells}", "disc_taylor_green.yaml", sets)
    h = 1.0 / cells
    terms = np.array([energy_terms(p, h, 1.0) for _, p in snapshots(directory)])
    t, kinetic, strain, rate = terms.T
    dissipated = np.concatenate(([0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))))
    total = kinetic + strain + dissipated
    drift = float(np.max(np.abs(total - total[0])) / total[0])
    setup = f"{cells}², t = {end:g}, snapshots every {every:g}"
    with open(os.path.join(out, "s4_energy.csv"), "w") as f:
        f.write(f"# cubefsi S4 {cells}^2 from snapshots: dissipated = trapezoid integral of sum 2 mu D:D V\n"
                "t,kinetic,strain,dissipated,total\n")
        for values in zip(t, kinetic, strain, dissipated, total):
            f.write(",".join("%.10g" % v for v in values) + "\n")
    rows = [row("S4 disc in Taylor-Green vortex", setup, "energy budget (kinetic + strain + dissipated)",
                f"max |total - initial| / initial {100 * drift:.2f} %", "≤ 5 % (central-difference dissipation)",
                bool(drift <= 0.05), command),
            row("S4 disc in Taylor-Green vortex", setup, "(energies)",
                f"kinetic {kinetic[0]:.4g} → {kinetic[-1]:.4g}, max strain {strain.max():.3g}", "(indicative)", None,
                command)]
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(t, kinetic, "-", label="kinetic")
    ax.plot(t, strain, "-", label="strain (cells' F)")
    ax.plot(t, dissipated, "-", label="dissipated (2 mu D:D, trapezoid over snapshots)")
    ax.plot(t, total, "k-", lw=2, label="total")
    ax.axhspan(0.95 * total[0], 1.05 * total[0], color="0.85", alpha=0.6, label="±5 % of initial")
    ax.set_xlabel("t")
    ax.set_ylabel("energy")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"S4: disc in a Taylor-Green vortex, {cells}²")
    return rows, [save(fig, out, "s4.png")]


def s5(runner, quick, out):
    """S5: heavy elastic disc settling onto the bottom wall."""
    n, end = (16, 0.5) if quick else (32, 24.0)
    sets = [f"mesh.cells_per_cube={n}", f"time.end={end:g}", "monitors.every_steps=1", f"output.every_time={end:g}",
            "output.fields=[particles]"]
    directory, command = runner.run(f"s5_{2 * n}", "heavy_disc_settling.yaml", sets)
    m = read_monitors(os.path.join(directory, "monitors.csv"))
    t, c = body_path(m, "disc", 2)
    vx, vy = np.array(m["disc_velocity_x"]), np.array(m["disc_velocity_y"])
    speed = np.hypot(vx, vy)
    change = solid_change(m)
    worst = float(np.max(np.abs(change)))
    with h5py.File(last_snapshot(directory), "r") as f:
        lowest = float(np.min(f["particles"]["x"][:, 1]))
    setup = f"{2 * n} x {4 * n}, t = {end:g}"
    rows = []
    if quick:
        ok = c[-1, 1] < 1.49 and vy[-1] < 0 and abs(c[-1, 0] - 0.5) < 1e-6 and min(m["detF_min"]) >= 0.9 \
            and max(m["detF_max"]) <= 1.1
        rows.append(row("S5 heavy disc settling", setup, "suite smoke check",
                        f"y {c[-1, 1]:.4f}, v_y {vy[-1]:.4f}, |x - 0.5| {abs(c[-1, 0] - 0.5):.1e}",
                        "falls, symmetric, det F in [0.9, 1.1]", bool(ok), command))
    else:
        # At rest: it has moved, and its mean speed stayed below 1e-3 for 0.5.
        still = (speed < 1e-3) & (c[:, 1] < 1.0)
        rest_at = None
        since = None
        for k in range(len(t)):
            since = (t[k] if since is None else since) if still[k] else None
            if since is not None and t[k] - since >= 0.5:
                rest_at = since
                break
        rows.append(row("S5 heavy disc settling", setup, "comes to rest at the bottom",
                        f"at rest from t = {rest_at:g}" if rest_at is not None else "not at rest",
                        "|v| < 1e-3 for 0.5", rest_at is not None, command))
        rows.append(row("S5 heavy disc settling", setup, "volume conservation",
                        f"max clipped volume change {100 * worst:.3f} %", "≤ 1 %", bool(worst <= 0.01), command))
    rows.append(row("S5 heavy disc settling", setup, "no particle below the wall", f"lowest particle y {lowest:.4f}",
                    "≥ 0", bool(lowest >= 0.0), command))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    axes[0].plot(t, c[:, 1], "-", label="centroid y")
    axes[0].axhline(0.125, color="k", lw=0.8, ls=":", label="y = r (touching)")
    axes[0].set_xlabel("t")
    axes[0].set_ylabel("y")
    axes[1].plot(t, vy, "-", label="mean $v_y$")
    axes[1].set_xlabel("t")
    axes[1].set_ylabel("$v_y$")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"S5: heavy elastic disc settling, {2 * n} x {4 * n}")
    return rows, [save(fig, out, "s5.png")]


# ---------------------------------------------------------------- report


def markdown(rows, plots, header):
    def cell(text):
        return str(text).replace("|", "\\|")

    lines = header + ["", "| case | set-up | reference | measured | target | pass | command |",
                      "|---|---|---|---|---|---|---|"]
    for r in rows:
        verdict = "-" if r["passed"] is None else ("pass" if r["passed"] else "**FAIL**")
        command = f"`{r['command']}`" if r["command"] else ""
        lines.append("| " + " | ".join(cell(x) for x in (r["case"], r["setup"], r["reference"], r["measured"],
                                                            r["target"], verdict)) + " | " + command + " |")
    lines.append("")
    for p in plots:
        lines += [f"![plot: {p}]({p})", ""]
    return "\n".join(lines) + "\n"


def study(name):
    """The module scripts/studies/<name>.py."""
    return importlib.import_module("studies." + name)


def write_page(out, name, text, quick):
    """A study's page into `out`; a quick run's says so under its title."""
    if quick and "Quick run" not in text:
        title, _, rest = text.partition("\n")
        text = title + "\n\nQuick run (`--quick`: short runs that check the study's script, not its numbers).\n" + rest
    with open(os.path.join(out, name), "w") as f:
        f.write(text)
    print(f"  page {os.path.join(out, name)}", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--quick", action="store_true", help="coarse resolutions and short ends (minutes)")
    parser.add_argument("--only", default=",".join(BENCHMARKS),
                        help="comma-separated benchmarks (default all of them): " + ", ".join(BENCHMARKS)
                        + "; and studies: " + ", ".join(STUDIES))
    parser.add_argument("--np", type=int, default=2, help="MPI ranks per run (default 2)")
    parser.add_argument("--work", default=os.path.join(ROOT, "output", "validate"), help="the runs' output")
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "verification"),
                        help="results.md, the studies' pages and the plots")
    parser.add_argument("--exe", default=default_exe(), help="the cubefsi executable "
                        "(default $CUBEFSI_BUILD/app/cubefsi, CUBEFSI_BUILD defaulting to build/)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="added to every run after the benchmark's own (repeatable), e.g. to validate a "
                             "non-default setting; use with --out and --work elsewhere")
    parser.add_argument("--reuse", action="store_true",
                        help="take a run whose directory in --work holds a finished run.json (from an earlier "
                             "call with the same options) instead of running it again")
    parser.add_argument("--end", type=float, default=None, metavar="T",
                        help="dkt, suspension, many_bodies: the simulated end time (default each study's own)")
    for name in STUDIES:
        study(name).add_options(parser.add_argument_group(f"{name} (with --only {name})"))
    args = parser.parse_args()
    only = [b for b in args.only.split(",") if b]
    for b in only:
        if b not in BENCHMARKS + STUDIES:
            parser.error(f"unknown benchmark '{b}'; known: {', '.join(BENCHMARKS)}; studies: {', '.join(STUDIES)}")
    if not os.access(args.exe, os.X_OK):
        parser.error(f"no cubefsi executable at {args.exe} (build it, or give --exe)")
    if args.np < 1:
        parser.error("--np: expected at least 1")
    os.makedirs(args.out, exist_ok=True)
    os.makedirs(args.work, exist_ok=True)
    runner = Runner(args.np, args.work, args.exe, args.set, out=args.out, reuse=args.reuse, options=args)
    rows, plots = [], []
    start = time.time()
    for name in only:
        print(f"== {name}", flush=True)
        try:
            if name in STUDIES:
                r, pages = study(name).run(runner, args.quick)
                p = []
                for page, text in pages.items():
                    write_page(args.out, page, text, args.quick)
            else:
                r, p = globals()[name](runner, args.quick, args.out)
        except Failed as e:
            r, p = [row(name, "", "", f"run failed: {e}", "", False, "")], []
            print(f"  FAILED: {e}", flush=True)
        rows += r
        plots += p
    for r in rows:
        if r["passed"] is not None:
            print(f"  {'pass' if r['passed'] else 'FAIL'}: {r['case']}, {r['setup']}: {r['measured']}")
    if not any(name in BENCHMARKS for name in only):
        return 0 if all(r["passed"] is not False for r in rows) else 1  # studies alone: their pages, no results.md
    version = "unknown"
    try:
        version = read_run_record(runner.last)[0]["cubefsi_version"] if runner.last else version
    except (RuntimeError, KeyError):
        pass
    command = "scripts/validate.py" + (" --quick" if args.quick else "") + \
        (f" --only {args.only}" if set(only) != set(BENCHMARKS) else "") + f" --np {args.np}"
    header = ["# cubefsi verification and validation results", "",
              f"{'Quick run (coarse resolutions, short ends: smoke checks, not the documented targets)' if args.quick else 'Full run (the documented resolutions and run lengths)'}"
              f", produced by `{command}` on {time.strftime('%Y-%m-%d %H:%M')} "
              f"with cubefsi {version}, {args.np} rank(s) per run, {time.time() - start:.0f} s in total.",
              "Regenerate with `scripts/validate.py` (see docs/verification.md). Pass \"-\": indicative, "
              "no target at this set-up."]
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write(markdown(rows, plots, header))
    print(f"results in {os.path.join(args.out, 'results.md')}")
    return 0 if all(r["passed"] is not False for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
