"""The two deformation models side by side: the reference map (the method)
and the velocity-gradient model (B advanced on the particles with the mesh's
velocity gradient, the earlier marker-particle model), on the same solid
benchmarks with the same settings. Writes models.md (the list of pages) and
a page per case, models_<case>.md (tables and figures, with the commands),
from the runs' monitors and snapshots.

    scripts/validate.py --only models [--quick] [--models-cases s1,s2,s3,s4s5] [--np N] [--jobs J] [--reuse]

  s1  oscillating Couette sandwich (mu_s = 0), h = 1/32 and 1/64, to t = 16.8:
      velocity error and the solid's shear stress at the particles against
      the exact periodic solution, at phases 0 and 0.8 of the period 2
  s2  soft disc in the lid cavity, 64^2 and 128^2 to t = 8: centroid paths
      (between the models, and to the reference map at 128^2), clipped area,
      stress roughness near the interface over time, |sigma| at t = 2, 4, 8
  s3  soft sphere in the lid cube, 32^3 to t = 8: the same measures
  s4s5  the disc in the Taylor-Green vortex (to t = 1) and the heavy disc
      settling (to t = 24) on their case files' meshes: both models run them

--quick: coarse and short (a few minutes; for checking the script). Every
run is `cubefsi cases/X.yaml --set ... --set solid_model.deformation=M`;
--jobs runs that many at once (default 2, each with --np ranks; the pages
of docs/verification were made with --np 1). --reuse takes a run whose
directory holds a finished run.json (from an earlier call with the same
options) instead of running it again.
"""
import concurrent.futures
import math
import os
import time

import validate as V  # the readers of the benchmarks
from script_support import Failed, read_monitors, read_run_record

np, h5py, plt = V.np, V.h5py, V.plt
MODELS = ["reference_map", "velocity_gradient"]
LABEL = {"reference_map": "reference map", "velocity_gradient": "velocity gradient"}
STYLE = {"reference_map": "-", "velocity_gradient": "--"}


RUN_SECONDS = []  # wall seconds of every run of the current case (their run.json)


def run_all(runner, jobs, specs):
    """Runs [(tag, case, sets)] with `jobs` at once; {tag: (directory, command, error or None)}.
    A failed run keeps what it wrote (monitors up to the failure)."""
    def one(spec):
        tag, case, sets = spec
        try:
            directory, command = runner.run("models/" + tag, case, sets)
            return tag, (directory, command, None)
        except Failed as e:
            print(f"    FAILED: {e}", flush=True)
            return tag, (os.path.join(runner.work, "models", tag), runner.command_text(case, sets), str(e))
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        runs = dict(pool.map(one, specs))
    for directory, _, _ in runs.values():
        try:
            RUN_SECONDS.append(float(read_run_record(directory)[0]["wall_seconds"]))
        except (RuntimeError, KeyError, ValueError):
            pass
    return runs


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
    return lines


def monitors_of(directory):
    path = os.path.join(directory, "monitors.csv")
    return read_monitors(path) if os.path.exists(path) else None


def ended(m, error):
    return f"failed at t = {m['t'][-1]:.3g}" if error and m else ("failed" if error else "")


def stress_norm(sigma):
    """Frobenius norm of the (n, 9) stress rows of a snapshot."""
    return np.sqrt(np.sum(sigma ** 2, axis=1))


# ---------------------------------------------------------------- S1


def exact_couette_shear(y, t):
    """The solid's shear stress sigma_xy(y, t) of the periodic Couette
    sandwich (G = 5, omega = pi, mu_f = 1, slab |y| <= 1/2): in the solid
    u = Im(c sinh(k_s y) e^{i omega t}), so sigma_xy = G d(disp)/dy =
    Im(mu* c k_s cosh(k_s y) e^{i omega t}), mu* = G / (i omega)."""
    omega, G, mu_f, ls, lf = math.pi, 5.0, 1.0, 0.5, 0.5
    mu_star = G / (1j * omega)
    kf = np.sqrt(1j * omega / mu_f)
    ks = np.sqrt(1j * omega / mu_star)
    c = 1.0 / (np.sinh(ks * ls) * np.cosh(kf * lf) + (mu_star * ks / (mu_f * kf)) * np.cosh(ks * ls) * np.sinh(kf * lf))
    return np.imag(mu_star * c * ks * np.cosh(ks * y) * np.exp(1j * omega * t))


def s1(runner, jobs, quick, out):
    """S1: oscillating Couette sandwich, h = 1/32 and 1/64."""
    sizes = [4, 8] if quick else [8, 16]  # cells per cube: h = 1 / (4 n)
    t0 = 4.0 if quick else 16.0
    specs = []
    for n in sizes:
        for model in MODELS:
            sets = [f"mesh.cells_per_cube={n}", f"time.end={t0 + 0.8:g}", "output.every_time=0.4",
                    "output.fields=[velocity,particles]", f"solid_model.deformation={model}",
                    "monitors.stress_roughness=true"]
            specs.append((f"s1_{4 * n}_{model}", "couette_sandwich.yaml", sets))
    runs = run_all(runner, jobs, specs)
    rows, commands = [], []
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    fine = np.linspace(-0.5, 0.5, 200)
    for n in sizes:
        for model in MODELS:
            directory, command, error = runs[f"s1_{4 * n}_{model}"]
            commands.append(command)
            m = monitors_of(directory)
            if error:
                rows.append([f"1/{4 * n}", LABEL[model], ended(m, error), "", "", "", ""])
                continue
            u_err, s_max, s_rms, scale = 0.0, 0.0, 0.0, 0.0
            for phase in (0.0, 0.8):
                _, path = min(V.snapshots(directory), key=lambda s: abs(s[0] - (t0 + phase)))
                velocity, t = V.read_cells(path, "velocity")
                u = velocity[..., 0].mean(axis=1)
                y = V.cell_centres(len(u), -1.0, 1.0)
                u_err = max(u_err, float(np.max(np.abs(u - V.exact_couette(y, t)))))
                with h5py.File(path, "r") as f:
                    xp = np.array(f["particles"]["x"])
                    sxy = np.array(f["particles"]["sigma"])[:, 1]
                exact = exact_couette_shear(xp[:, 1], t)
                scale = max(scale, float(np.max(np.abs(exact_couette_shear(fine, t)))))
                s_max = max(s_max, float(np.max(np.abs(sxy - exact))))
                s_rms = max(s_rms, float(np.sqrt(np.mean((sxy - exact) ** 2))))
                if n == sizes[-1] and phase == 0.0:
                    axes[0].plot(xp[:, 1], sxy, ".", ms=2, label=f"{LABEL[model]}, h = 1/{4 * n}")
                    if model == MODELS[0]:
                        axes[0].plot(fine, exact_couette_shear(fine, t), "k-", lw=1, label="exact")
            rough = (m["stress_roughness_interface"][-1], m["stress_roughness_interior"][-1])
            rows.append([f"1/{4 * n}", LABEL[model], f"{u_err:.4f}", f"{s_max / scale:.3f}", f"{s_rms / scale:.4f}",
                         f"{rough[0]:.2e} / {rough[1]:.2e}",
                         f"{max(abs(min(m['detB_minus_1_p01'])), abs(max(m['detB_minus_1_p99']))):.1e}"])
            axes[1].semilogy(m["t"], m["stress_roughness_interface"], STYLE[model],
                             label=f"{LABEL[model]}, h = 1/{4 * n}")
    axes[0].set_xlabel("y")
    axes[0].set_ylabel(r"$\sigma_{xy}$ at the particles")
    axes[0].set_title(f"S1: solid shear stress at phase 0 (t = {t0:g})")
    axes[1].set_xlabel("t")
    axes[1].set_ylabel("stress roughness within 2h of the interface")
    axes[1].set_title("S1: roughness near the interface")
    axes[1].set_ylim(bottom=1e-4)  # the first rows start from the unstressed slab
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    lines = ["# S1: oscillating Couette sandwich (μ_s = 0)", "",
             f"Errors against the exact periodic solution at phases 0 and 0.8 after t = {t0:g} (the larger of "
             "the two): the velocity as in docs/verification.md (max over y of |mean_x u − exact|), the solid's "
             "shear stress σ_xy at the particles (max and RMS, relative to the exact amplitude max |σ_xy|). "
             "Roughness: the monitors' `stress_roughness_interface / _interior` at the end; det B − 1: the "
             "largest |1st or 99th percentile| over the run.", ""]
    lines += table(["h", "model", "max \\|u − exact\\|", "σ_xy max error / amplitude",
                    "σ_xy RMS error / amplitude", "roughness interface / interior", "\\|det B − 1\\|"], rows)
    lines += ["", "![S1: shear stress and roughness](models_s1.png)", "", "Commands:", ""]
    lines += [f"    {c}" for c in commands]
    return lines, [V.save(fig, out, "models_s1.png")]


# ---------------------------------------------------------------- S2 and S3


def body_runs(runner, jobs, quick, case, body, dim, sizes, end, extra):
    specs = []
    for cells in sizes:
        for model in MODELS:
            sets = [f"mesh.cells_per_cube={cells // 4}", f"time.end={end:g}", "monitors.every_steps=5",
                    "monitors.stress_roughness=true", f"solid_model.deformation={model}"] + extra(cells)
            specs.append((f"{case.split('.')[0]}_{cells}_{model}", case, sets))
    runs = run_all(runner, jobs, specs)
    results = {}
    for cells in sizes:
        for model in MODELS:
            directory, command, error = runs[f"{case.split('.')[0]}_{cells}_{model}"]
            m = monitors_of(directory)
            results[(cells, model)] = {"dir": directory, "command": command, "error": error, "m": m,
                                       "path": V.body_path(m, body, dim) if m else None}
    return results


def body_table(results, sizes, dim):
    finest = results[(sizes[-1], MODELS[0])]
    rows = []
    for cells in sizes:
        for model in MODELS:
            r = results[(cells, model)]
            m = r["m"]
            if m is None:
                rows.append([f"{cells}^{dim}", LABEL[model], "no output", "", "", "", "", ""])
                continue
            other = results[(cells, MODELS[0])]
            between = "—" if model == MODELS[0] or other["m"] is None else \
                "%.3g" % V.path_distance(r["path"], other["path"])[0]
            to_finest = "—" if (cells, model) == (sizes[-1], MODELS[0]) or finest["m"] is None else \
                "%.3g" % V.path_distance(r["path"], finest["path"])[0]
            change = V.solid_change(m)
            rows.append([f"{cells}^{dim}" + (f" ({ended(m, r['error'])})" if r["error"] else ""), LABEL[model],
                         between, to_finest, f"{100 * float(np.max(np.abs(change))):.2f} %",
                         "%.2e / %.2e" % (np.mean(m["stress_roughness_interface"]),
                                          np.mean(m["stress_roughness_interior"])),
                         "%.1e" % max(abs(min(m["detB_minus_1_p01"])), abs(max(m["detB_minus_1_p99"]))),
                         "%.3f" % max(m["max_stress"])])
    header = ["mesh", "model", "centroid distance to the reference map (same mesh)",
              f"to the reference map at {sizes[-1]}^{dim}", "max clipped area/volume change",
              "roughness interface / interior (mean over the run)", "\\|det B − 1\\| (1st/99th pct)", "max \\|σ\\|"]
    return table(header, rows)


def roughness_plot(ax, results, sizes, dim, title):
    for cells in sizes:
        for model in MODELS:
            m = results[(cells, model)]["m"]
            if m is None:
                continue
            line, = ax.semilogy(m["t"], m["stress_roughness_interface"], STYLE[model],
                                label=f"{LABEL[model]}, {cells}^{dim}, interface")
            ax.semilogy(m["t"], m["stress_roughness_interior"], STYLE[model], color=line.get_color(), alpha=0.35,
                        lw=0.8)
    ax.set_xlabel("t")
    ax.set_ylabel(r"RMS $|\sigma_p - \bar\sigma_p|$ (faint: interior)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def det_b_split(directory, centre, radius, h):
    """det B - 1 = (det F)^2 - 1 at the last snapshot's particles: (1st, 99th
    percentile) within 2h of the reference circle's edge and inside it."""
    with h5py.File(V.last_snapshot(directory), "r") as f:
        X = np.array(f["particles"]["reference_map"])
        det_b = np.array(f["particles"]["det_F"]).ravel() ** 2 - 1.0
    near = np.hypot(X[:, 0] - centre[0], X[:, 1] - centre[1]) > radius - 2.0 * h
    return np.percentile(det_b[near], [1, 99]), np.percentile(det_b[~near], [1, 99])


def s2(runner, jobs, quick, out):
    """S2: soft disc in the lid-driven cavity, 64² and 128²."""
    sizes = [32, 64] if quick else [64, 128]
    end = 1.0 if quick else 8.0
    times = [0.5, 1.0] if quick else [2.0, 4.0, 8.0]
    every = times[0]
    results = body_runs(runner, jobs, quick, "soft_disc_cavity.yaml", "disc", 2, sizes, end,
                        lambda cells: [f"output.every_time={every:g}", "output.fields=[particles]"])
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for cells in sizes:
        for model in MODELS:
            p = results[(cells, model)]["path"]
            if p is not None:
                axes[0].plot(p[1][:, 0], p[1][:, 1], STYLE[model], lw=1, label=f"{LABEL[model]}, {cells}²")
    axes[0].set_xlim(0.3, 0.8)
    axes[0].set_ylim(0.3, 0.8)
    axes[0].set_aspect("equal")
    axes[0].set_title("S2: centroid paths")
    axes[0].grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    roughness_plot(axes[1], results, sizes, 2, "S2: stress roughness")
    plots = [V.save(fig, out, "models_s2.png")]
    # |sigma| with the particles at the snapshot times, finest mesh, both models.
    fig, axes = plt.subplots(2, len(times), figsize=(4 * len(times), 8), squeeze=False)
    for row_index, model in enumerate(MODELS):
        r = results[(sizes[-1], model)]
        shots = V.snapshots(r["dir"]) if os.path.exists(os.path.join(r["dir"], "snapshots.csv")) else []
        for col, t_want in enumerate(times):
            ax = axes[row_index][col]
            near = [s for s in shots if abs(s[0] - t_want) < 1e-6 * max(1.0, t_want) + 1e-9]
            if near:
                with h5py.File(near[0][1], "r") as f:
                    x = np.array(f["particles"]["x"])
                    s = stress_norm(np.array(f["particles"]["sigma"]))
                sc = ax.scatter(x[:, 0], x[:, 1], c=s, s=1, cmap="viridis", vmin=0.0, vmax=0.25)
                fig.colorbar(sc, ax=ax, shrink=0.8)
            ax.set_title(f"{LABEL[model]}, t = {t_want:g}")
            ax.set_aspect("equal")
            ax.set_xlim(0.2, 0.9)
            ax.set_ylim(0.2, 0.9)
    fig.suptitle(rf"S2 at {sizes[-1]}²: $|\sigma_p|$ on the particles")
    plots.append(V.save(fig, out, "models_s2_stress.png"))
    lines = ["# S2: soft disc in the lid-driven cavity", "",
             f"To t = {end:g}. Centroid distance: the largest distance between two centroid paths at the same "
             "times. Roughness and det B from the monitors (every 5 steps).", ""]
    lines += body_table(results, sizes, 2)
    split = []
    for cells in sizes:
        for model in MODELS:
            r = results[(cells, model)]
            if r["m"] is None or r["error"]:
                continue
            near, inside = det_b_split(r["dir"], (0.6, 0.5), 0.2, 1.0 / cells)
            split.append([f"{cells}²", LABEL[model], "%.3g / %.3g" % tuple(near), "%.3g / %.3g" % tuple(inside)])
    lines += ["", f"det B − 1 at t = {end:g} (last snapshot), 1st / 99th percentile over the particles whose "
              "reference position is within 2h of the disc's edge, and over the others:", ""]
    lines += table(["mesh", "model", "within 2h of the edge", "inside"], split)
    lines += ["", "![S2: paths and roughness](models_s2.png)", "",
              "![S2: stress on the particles](models_s2_stress.png)", "", "Commands:", ""]
    lines += [f"    {results[(c, m)]['command']}" for c in sizes for m in MODELS]
    return lines, plots


def s3(runner, jobs, quick, out):
    """S3: soft sphere in the lid-driven cube, 32³."""
    sizes = [16] if quick else [32]
    end = 0.25 if quick else 8.0
    results = body_runs(runner, jobs, quick, "soft_sphere_cube.yaml", "sphere", 3, sizes, end,
                        lambda cells: ["output.every_time=0", "output.every_steps=0"])
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for model in MODELS:
        p = results[(sizes[-1], model)]["path"]
        if p is not None:
            axes[0].plot(p[1][:, 0], p[1][:, 2], STYLE[model], lw=1, label=f"{LABEL[model]}, {sizes[-1]}³")
    axes[0].set_xlabel("$x_c$")
    axes[0].set_ylabel("$z_c$")
    axes[0].set_title("S3: centroid path (x, z)")
    axes[0].grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    roughness_plot(axes[1], results, sizes, 3, "S3: stress roughness")
    lines = ["# S3: soft sphere in the lid-driven cube", "", f"To t = {end:g}, as S2.", ""]
    lines += body_table(results, sizes, 3)
    lines += ["", "![S3: path and roughness](models_s3.png)", "", "Commands:", ""]
    lines += [f"    {results[(c, m)]['command']}" for c in sizes for m in MODELS]
    return lines, [V.save(fig, out, "models_s3.png")]


def s4s5(runner, jobs, quick, out):
    """S4 and S5: both models run them (the case files' meshes)."""
    cases = [("S4 disc in a Taylor-Green vortex", "disc_taylor_green.yaml", 0.2 if quick else 1.0),
             ("S5 heavy disc settling", "heavy_disc_settling.yaml", 0.5 if quick else 24.0)]
    specs = [(f"{case.split('.')[0]}_{model}", case,
              [f"time.end={end:g}", "monitors.every_steps=5", "monitors.stress_roughness=true", "output.every_time=0",
               "output.every_steps=0", f"solid_model.deformation={model}"])
             for _, case, end in cases for model in MODELS]
    runs = run_all(runner, jobs, specs)
    rows, commands = [], []
    for title, case, end in cases:
        for model in MODELS:
            directory, command, error = runs[f"{case.split('.')[0]}_{model}"]
            commands.append(command)
            m = monitors_of(directory)
            if m is None:
                rows.append([title, LABEL[model], "no output", "", "", "", ""])
                continue
            speed = np.hypot(m["disc_velocity_x"][-1], m["disc_velocity_y"][-1])
            rows.append([title, LABEL[model], ended(m, error) or f"to t = {m['t'][-1]:g}",
                         f"{100 * float(np.max(np.abs(V.solid_change(m)))):.2f} %",
                         "%.2e / %.2e" % (np.mean(m["stress_roughness_interface"]),
                                          np.mean(m["stress_roughness_interior"])),
                         "%.1e" % max(abs(min(m["detB_minus_1_p01"])), abs(max(m["detB_minus_1_p99"]))),
                         f"{speed:.2e}"])
    lines = ["# S4 and S5: both models run them", "",
             "On the meshes of their case files (S4 128², S5 64 × 128 with its artificial viscosity 0.5).", ""]
    lines += table(["case", "model", "run", "max clipped area change", "roughness interface / interior (mean)",
                    "\\|det B − 1\\|", "body speed at the end"], rows)
    lines += ["", "Commands:", ""] + [f"    {c}" for c in commands]
    return lines, []


CASES = {"s1": s1, "s2": s2, "s3": s3, "s4s5": s4s5}


def add_options(group):
    group.add_argument("--models-cases", default=",".join(CASES), help="comma-separated: " + ", ".join(CASES))
    group.add_argument("--jobs", type=int, default=2, help="runs at once (default 2)")


def run(runner, quick):
    """Runs the cases of --models-cases into WORK/models; the pages
    models_<case>.md and models.md (listing those there are in --out)."""
    options = runner.options
    only = [c for c in options.models_cases.split(",") if c]
    for c in only:
        if c not in CASES:
            raise SystemExit(f"validate.py: error: --models-cases: unknown case '{c}'; known: {', '.join(CASES)}")
    out = runner.out
    pages = {}
    for name in only:
        print(f"== models: {name}", flush=True)
        RUN_SECONDS.clear()
        lines, _ = CASES[name](runner, options.jobs, quick, out)
        command = f"scripts/validate.py --only models{' --quick' if quick else ''} --models-cases {name} " \
                  f"--np {runner.ranks} --jobs {options.jobs}"
        header = [("Quick run (coarse, short: checks the script, not the comparison)" if quick else
                   "Full run") + f", produced by `{command}` on {time.strftime('%Y-%m-%d %H:%M')}, "
                  f"{len(RUN_SECONDS)} runs of {sum(RUN_SECONDS):.0f} wall seconds in all (their run.json), "
                  f"{runner.ranks} rank(s) each.", ""]
        pages[f"models_{name}.md"] = "\n".join(lines[:2] + header + lines[2:]) + "\n"
    listed = [n for n in CASES if f"models_{n}.md" in pages or os.path.exists(os.path.join(out, f"models_{n}.md"))]
    index = ["# The two deformation models side by side", "",
             "`solid_model.deformation: reference_map` (the method) against `velocity_gradient` (B advanced "
             "on the particles with the mesh's velocity gradient), on the same benchmarks with the same "
             "settings, made by `scripts/validate.py --only models` (each page says how and when). What the "
             "measures are: docs/method.md (\"Stress quality\"); what the tables show: docs/verification.md "
             "(\"Reference map against velocity gradient\").", ""]
    index += [f"- [{CASES[n].__doc__.strip().splitlines()[0]}](models_{n}.md)" for n in listed]
    pages["models.md"] = "\n".join(index) + "\n"
    return [], pages
