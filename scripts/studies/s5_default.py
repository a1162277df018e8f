"""S5 with the default damping: the heavy disc settling onto the floor
(cases/heavy_disc_settling.yaml) with the default artificial viscosity 0.1
(the case file sets 0.5) and contact on, to t = 30, with each deformation
model. Checks what the disc must do, and writes s5_default.md with a figure
(s5_default_off_axis.md with --center-x, ..._plain.md with --plain).

    scripts/validate.py --only s5_default [--np 2] [--s5-models reference_map,velocity_gradient]
                        [--range 1] [--center-x 0.5] [--plain] [--reuse]

The checks: the disc comes to rest on the floor (its mean speed below 1e-3
for 0.5, as validate.py's S5) and stays there (mean speed below 1e-3 from
then to t = 30, and at t = 30 within 0.01 of where it came to rest), its
clipped area on the mesh within 0.5 % of the start over the run, no
particle below the floor. The reference-map run uses the settings it needs
for that (REFERENCE_MAP_SETTINGS: the wall contact on the cells,
solid-weighted particle velocities, F left to the extension at the body's
edge; docs/verification.md, "S5 with the default damping"); --plain runs it
with the defaults instead, for comparison. A row fails when a check fails.
--quick: to t = 1 (the checks then indicative).
"""
import glob
import math
import os
import time

import validate as V
from script_support import read_monitors, read_run_record

CASE = "heavy_disc_settling.yaml"
END = 30.0
MODELS = ("reference_map", "velocity_gradient")
REFERENCE_MAP_SETTINGS = ["contact.walls=cells", "solid_model.particle_velocity=solid_face",
                          "solid_model.edge_differences=extend"]


def add_options(group):
    group.add_argument("--s5-models", default=",".join(MODELS), help="comma-separated: " + ", ".join(MODELS))
    group.add_argument("--range", type=float, default=1.0, help="contact.range in cells (default 1)")
    group.add_argument("--center-x", type=float, default=0.5,
                       help="the disc's initial centre x (0.5: on the axis; off it the symmetry is broken at once)")
    group.add_argument("--plain", action="store_true",
                       help="run the reference map with the default settings (it then does not pass)")


def checks(m, directory, end):
    np, h5py = V.np, V.h5py
    t = np.array(m["t"])
    speed = np.hypot(m["disc_velocity_x"], m["disc_velocity_y"])
    y = np.array(m["disc_centroid_y"])
    x = np.array(m["disc_centroid_x"])
    area = np.array(m["solid_volume_mesh_clipped"])
    rest, since = None, None
    for k in range(len(t)):
        still = speed[k] < 1e-3 and y[k] < 1.0
        since = (t[k] if since is None else since) if still else None
        if since is not None and t[k] - since >= 0.5:
            rest = since
            break
    after = t >= rest if rest is not None else np.zeros_like(t, dtype=bool)
    fastest = float(speed[after].max()) if after.any() else math.nan
    k0 = int(np.argmax(after)) if after.any() else 0
    drift = float(math.hypot(x[-1] - x[k0], y[-1] - y[k0])) if after.any() else math.nan
    late = t >= 18.0
    with h5py.File(sorted(glob.glob(os.path.join(directory, "snapshots", "*.h5")))[-1], "r") as f:
        lowest = float(np.min(f["particles"]["x"][:, 1]))
    area_change = float(np.max(np.abs(area / area[0] - 1.0)))
    return {
        "rest": rest, "fastest_after": fastest, "drift": drift,
        "median_late": float(np.median(speed[late])) if late.any() else math.nan, "area": area_change,
        "lowest": lowest, "x_end": float(x[-1]), "t_end": float(t[-1]),
        "passed": (rest is not None and fastest < 1e-3 and drift < 0.01 and area_change <= 0.005
                   and lowest >= 0.0 and t[-1] >= end - 1e-9),
    }


def run(runner, quick):
    options = runner.options
    end = 1.0 if quick else END
    models = [m for m in options.s5_models.split(",") if m]
    for m in models:
        if m not in MODELS:
            raise SystemExit(f"validate.py: error: --s5-models: unknown model '{m}' (allowed: {', '.join(MODELS)})")
    flags = (f" --center-x {options.center_x!r}" if options.center_x != 0.5 else "") + \
        (" --plain" if options.plain else "")
    page = "s5_default" + ("_off_axis" if options.center_x != 0.5 else "") + ("_plain" if options.plain else "")
    results, commands, rows = {}, [], []
    for model in models:
        sets = ["solid_model.artificial_viscosity=0.1", f"solid_model.deformation={model}",
                f"contact.range={options.range:g}", f"time.end={end:g}", "monitors.every_steps=10",
                f"output.every_time={min(2.5, end):g}", "output.fields=[particles]"]
        if options.center_x != 0.5:
            sets.append(f"solids.0.shape.center=[{options.center_x!r}, 1.5]")
        if model == "reference_map" and not options.plain:
            sets += REFERENCE_MAP_SETTINGS
        directory, command = runner.run(f"s5_default/{page}/{model}", CASE, sets)
        commands.append(command)
        run_record, _ = read_run_record(directory)
        m = read_monitors(os.path.join(directory, "monitors.csv"))
        c = checks(m, directory, end)
        results[model] = (m, c, run_record["wall_seconds"])
        rows.append(V.row("S5 with the default damping", f"{model}, α = 0.1, contact range {options.range:g}, "
                          f"x0 = {options.center_x!r}, t = {end:g}" + (", reference map plain" if options.plain else ""),
                          f"comes to rest and stays ({page}.md)",
                          ("not at rest" if c["rest"] is None else f"at rest from t = {c['rest']:.2f}")
                          + f", largest speed after {c['fastest_after']:.2e}, moved {c['drift']:.4f}, "
                          f"area change {100 * c['area']:.3f} %, lowest y {c['lowest']:.4f}",
                          "< 1e-3, < 0.01, ≤ 0.5 %, ≥ 0" + (" (at t = 30)" if quick else ""),
                          None if quick else bool(c["passed"]), command))

    plt = V.plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for model, (m, _, _) in results.items():
        speed = [math.hypot(a, b) for a, b in zip(m["disc_velocity_x"], m["disc_velocity_y"])]
        axes[0].semilogy(m["t"], speed, lw=0.8, label=model)
        axes[1].plot(m["t"], [100 * (a / m["solid_volume_mesh_clipped"][0] - 1) for a in m["solid_volume_mesh_clipped"]],
                     lw=0.8, label=model)
    axes[0].axhline(1e-3, color="k", lw=0.8, ls=":")
    axes[0].set_ylabel("mean speed of the disc")
    axes[1].set_ylabel("clipped area change (%)")
    for ax in axes:
        ax.set_xlabel("t")
        ax.legend(fontsize=8)
    fig.suptitle(f"S5 with artificial viscosity 0.1 and contact (range {options.range:g} cells), 64 × 128")
    fig.tight_layout()
    fig.savefig(os.path.join(runner.out, page + ".png"), dpi=90)
    plt.close(fig)

    made = f"scripts/validate.py --only s5_default{' --quick' if quick else ''} --np {runner.ranks} " \
           f"--range {options.range:g}{flags}"
    lines = ["# S5 with the default damping", "",
             "The heavy disc of cases/heavy_disc_settling.yaml (64 × 128, density ratio 2, G = 10) with the "
             f"default artificial viscosity 0.1 and contact (range {options.range:g} cell{'' if options.range == 1 else 's'}), "
             f"to t = {end:g}, the disc starting at x = {options.center_x!r}; the reference map "
             + ("with the default settings" if options.plain else "with " + ", ".join(f"`{x}`" for x in REFERENCE_MAP_SETTINGS))
             + f". Made by `{made}` on {time.strftime('%Y-%m-%d %H:%M')}.", "",
             "| model | at rest from t | largest speed after | moved after | median speed, t ≥ 18 | "
             "clipped area change | lowest particle y | passes | wall s |", "|---|---|---|---|---|---|---|---|---|"]
    for model, (_, c, wall) in results.items():
        lines.append(f"| {model} | {'not at rest' if c['rest'] is None else format(c['rest'], '.2f')} | "
                     f"{c['fastest_after']:.2e} | {c['drift']:.4f} | {c['median_late']:.2e} | "
                     f"{100 * c['area']:.3f} % | {c['lowest']:.4f} | {'yes' if c['passed'] else '**no**'} | "
                     f"{wall:.0f} |")
    lines += ["", "Targets: at rest (mean speed < 1e-3 for 0.5) and staying so to t = 30 (largest mean speed "
              "after < 1e-3, moved < 0.01), clipped area within 0.5 %, no particle below the floor (y ≥ 0).",
              "", f"![S5]({page}.png)", "", "Commands:", ""] + [f"    {c}" for c in commands]
    print("\n".join(lines[4:4 + 2 + len(results)]))
    return rows, {page + ".md": "\n".join(lines) + "\n"}
