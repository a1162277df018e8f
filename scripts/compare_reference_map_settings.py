#!/usr/bin/python3
"""S5's reference-map settings elsewhere: S2 (the soft disc in the lid
cavity, 64² and 128², t = 8) and S3 (the soft sphere in the lid cube, 32³,
t = 8) with the defaults and with `solid_model.particle_velocity:
solid_face` and `solid_model.edge_differences: extend` (S5 adds
`contact.walls: cells`, which does nothing here without contact). Writes
docs/verification/reference_map_settings.md: the centroid at the end, the
largest clipped area change, the det F percentiles and the largest |sigma|
over the run, for deciding whether the settings could become defaults.

    scripts/compare_reference_map_settings.py [--ranks 2] [--reuse] [--work DIR] [--out DIR]
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from script_support import mpirun_cubefsi, read_monitors, user_command  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("CUBEFSI_BUILD", os.path.join(ROOT, "build"))
SETTINGS = ["solid_model.particle_velocity=solid_face", "solid_model.edge_differences=extend"]
RUNS = [  # label, case file, its own --set
    ("S2 64²", "soft_disc_cavity.yaml", []),
    ("S2 128²", "soft_disc_cavity.yaml", ["mesh.cells_per_cube=32"]),
    ("S3 32³", "soft_sphere_cube.yaml", []),
]


def summary(m):
    area = m["solid_volume_mesh_clipped"]
    centroid = [k for k in m if k.endswith("_centroid_x")][0][:-1]
    axes = "xyz" if centroid + "z" in m else "xy"
    return {
        "centroid": tuple(m[centroid + a][-1] for a in axes),
        "area": 100 * max(abs(a / area[0] - 1) for a in area),
        "p01": min(m["detF_p01"]), "p99": max(m["detF_p99"]), "sigma": max(m["max_stress"]),
        "t": m["t"][-1],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--work", default=os.path.join(ROOT, "output", "reference_map_settings"))
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "verification"))
    parser.add_argument("--exe", default=os.path.join(BUILD, "app", "cubefsi"))
    args = parser.parse_args()
    lines = ["# S5's reference-map settings on S2 and S3", "",
             "With the defaults and with " + ", ".join(f"`{s}`" for s in SETTINGS) + " (S5's settings without "
             "the wall contact, which needs contact). Made by `scripts/compare_reference_map_settings.py "
             f"--ranks {args.ranks}` on {time.strftime('%Y-%m-%d %H:%M')}.", "",
             "| case | settings | centroid at the end | largest clipped area change | det F p1 / p99 over the run | "
             "largest \\|σ\\| | wall s |", "|---|---|---|---|---|---|---|"]
    commands = []
    failed = False
    for label, case, own in RUNS:
        for variant, extra in (("defaults", []), ("S5's", SETTINGS)):
            sets = own + ["output.fields=[]"] + extra
            directory = os.path.join(args.work, f"{case[:-5]}_{'_'.join(own) or 'default'}_{variant[:2]}")
            commands.append(user_command(args.ranks, case, sets))
            start = time.time()
            if not args.reuse:
                out = mpirun_cubefsi(args.exe, os.path.join(ROOT, "cases", case), directory, sets, args.ranks,
                                     f"{label}, {variant}")
                if out.returncode != 0:
                    print(out.stdout[-2000:] + out.stderr[-2000:])
                    failed = True
                    lines.append(f"| {label} | {variant} | failed (exit {out.returncode}) | | | | |")
                    continue
            wall = time.time() - start
            s = summary(read_monitors(os.path.join(directory, "monitors.csv")))
            centroid = "(" + ", ".join(f"{c:.4f}" for c in s["centroid"]) + f") at t = {s['t']:g}"
            lines.append(f"| {label} | {variant} | {centroid} | {s['area']:.3f} % | {s['p01']:.3f} / {s['p99']:.3f} | "
                         f"{s['sigma']:.2f} | {'—' if args.reuse else format(wall, '.0f')} |")
    lines += ["", "Commands:", ""] + [f"    {c}" for c in commands]
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "reference_map_settings.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[4:4 + 2 + 2 * len(RUNS)]))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
