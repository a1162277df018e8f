#!/usr/bin/python3
"""S5 with the default damping: the heavy disc settling onto the floor
(cases/heavy_disc_settling.yaml) with the default artificial viscosity 0.1
(the case file sets 0.5) and contact on, to t = 30, with each deformation
model. Checks what the disc must do, and writes
docs/verification/s5_default.md with a figure (s5_default_off_axis.md with
--center-x, ..._plain.md with --plain).

    scripts/s5_default_damping.py [--ranks 2] [--only reference_map,velocity_gradient]
                                  [--range 1] [--center-x 0.5] [--plain] [--reuse]
                                  [--work DIR] [--out DIR]

The checks: the disc comes to rest on the floor (its mean speed below 1e-3
for 0.5, as scripts/validate.py's S5) and stays there (mean speed below
1e-3 from then to t = 30, and at t = 30 within 0.01 of where it came to
rest), its clipped area on the mesh within 0.5 % of the start over the run,
no particle below the floor. The reference-map run uses the settings it
needs for that (REFERENCE_MAP_SETTINGS: the wall contact on the cells,
solid-weighted particle velocities, F left to the extension at the body's
edge; docs/verification.md, "S5 with the default damping"); --plain runs it
with the defaults instead, for comparison. Exit status 1 when a check fails.
"""
import argparse
import glob
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from script_support import import_or_exit, mpirun_cubefsi, read_monitors, read_run_record, user_command  # noqa: E402,E501

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("CUBEFSI_BUILD", os.path.join(ROOT, "build"))
CASE = os.path.join(ROOT, "cases", "heavy_disc_settling.yaml")
END = 30.0
MODELS = ("reference_map", "velocity_gradient")
REFERENCE_MAP_SETTINGS = ["contact.walls=cells", "solid_model.particle_velocity=solid_face",
                          "solid_model.edge_differences=extend"]


def checks(m, directory):
    np = import_or_exit("numpy")
    h5py = import_or_exit("h5py")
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
        "median_late": float(np.median(speed[late])), "area": area_change, "lowest": lowest,
        "x_end": float(x[-1]), "t_end": float(t[-1]),
        "passed": (rest is not None and fastest < 1e-3 and drift < 0.01 and area_change <= 0.005
                   and lowest >= 0.0 and t[-1] >= END - 1e-9),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--only", default=",".join(MODELS))
    parser.add_argument("--range", type=float, default=1.0, help="contact.range in cells (default 1)")
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--center-x", type=float, default=0.5,
                        help="the disc's initial centre x (0.5: on the axis; off it the symmetry is broken at once)")
    parser.add_argument("--plain", action="store_true",
                        help="run the reference map with the default settings (it then does not pass)")
    parser.add_argument("--work", default=os.path.join(ROOT, "output", "s5_default"))
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "verification"))
    parser.add_argument("--exe", default=os.path.join(BUILD, "app", "cubefsi"))
    args = parser.parse_args()
    models = [m for m in args.only.split(",") if m]
    for m in models:
        if m not in MODELS:
            parser.error(f"--only: unknown model '{m}' (allowed: {', '.join(MODELS)})")
    flags = (f" --center-x {args.center_x!r}" if args.center_x != 0.5 else "") + (" --plain" if args.plain else "")
    page = "s5_default" + ("_off_axis" if args.center_x != 0.5 else "") + ("_plain" if args.plain else "")
    results, commands = {}, []
    for model in models:
        sets = ["solid_model.artificial_viscosity=0.1", f"solid_model.deformation={model}",
                f"contact.range={args.range:g}", f"time.end={END:g}", "monitors.every_steps=10",
                "output.every_time=2.5", "output.fields=[particles]"]
        if args.center_x != 0.5:
            sets.append(f"solids.0.shape.center=[{args.center_x!r}, 1.5]")
        if model == "reference_map" and not args.plain:
            sets += REFERENCE_MAP_SETTINGS
        directory = os.path.join(args.work, page, model)
        commands.append(user_command(args.ranks, "heavy_disc_settling.yaml", sets))
        if not args.reuse:
            out = mpirun_cubefsi(args.exe, CASE, directory, sets, args.ranks, model)
            if out.returncode != 0:
                print(out.stdout[-2000:] + out.stderr[-2000:])
                sys.exit(f"the {model} run failed (exit {out.returncode})")
        run, _ = read_run_record(directory)
        m = read_monitors(os.path.join(directory, "monitors.csv"))
        results[model] = (m, checks(m, directory), run["wall_seconds"])

    plt = import_or_exit("matplotlib.pyplot")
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
    fig.suptitle(f"S5 with artificial viscosity 0.1 and contact (range {args.range:g} cells), 64 × 128")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    fig.savefig(os.path.join(args.out, page + ".png"), dpi=90)

    lines = ["# S5 with the default damping", "",
             "The heavy disc of cases/heavy_disc_settling.yaml (64 × 128, density ratio 2, G = 10) with the "
             f"default artificial viscosity 0.1 and contact (range {args.range:g} cell{'' if args.range == 1 else 's'}), "
             f"to t = {END:g}, the disc starting at x = {args.center_x!r}; the reference map "
             + ("with the default settings" if args.plain else "with " + ", ".join(f"`{x}`" for x in REFERENCE_MAP_SETTINGS))
             + ". Made by "
             f"`scripts/s5_default_damping.py --ranks {args.ranks} --range {args.range:g}{flags}` on "
             f"{time.strftime('%Y-%m-%d %H:%M')}.", "",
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
    with open(os.path.join(args.out, page + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[4:4 + 2 + len(results)]))
    return 0 if all(c["passed"] for _, c, _ in results.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
