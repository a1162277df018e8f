"""S5's reference-map settings elsewhere: S2 (the soft disc in the lid
cavity, 64² and 128², t = 8) and S3 (the soft sphere in the lid cube, 32³,
t = 8) with the defaults and with `solid_model.particle_velocity:
solid_face` and `solid_model.edge_differences: extend` (S5 adds
`contact.walls: cells`, which does nothing here without contact). Writes
reference_map_settings.md: the centroid at the end, the largest clipped
area change, the det F percentiles and the largest |sigma| over the run,
for deciding whether the settings could become defaults.

    scripts/validate.py --only reference_map_settings [--np 2] [--reuse]

A run that fails makes a failed row. --quick: to t = 0.25.
"""
import os
import time

import validate as V
from script_support import read_monitors

SETTINGS = ["solid_model.particle_velocity=solid_face", "solid_model.edge_differences=extend"]
RUNS = [  # label, case file, its own --set
    ("S2 64²", "soft_disc_cavity.yaml", []),
    ("S2 128²", "soft_disc_cavity.yaml", ["mesh.cells_per_cube=32"]),
    ("S3 32³", "soft_sphere_cube.yaml", []),
]


def add_options(group):
    pass  # --np and --reuse of validate.py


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


def run(runner, quick):
    made = f"scripts/validate.py --only reference_map_settings{' --quick' if quick else ''} --np {runner.ranks}"
    lines = ["# S5's reference-map settings on S2 and S3", "",
             "With the defaults and with " + ", ".join(f"`{s}`" for s in SETTINGS) + " (S5's settings without "
             f"the wall contact, which needs contact). Made by `{made}` on {time.strftime('%Y-%m-%d %H:%M')}.", "",
             "| case | settings | centroid at the end | largest clipped area change | det F p1 / p99 over the run | "
             "largest \\|σ\\| | wall s |", "|---|---|---|---|---|---|---|"]
    commands, rows = [], []
    for label, case, own in RUNS:
        for variant, extra in (("defaults", []), ("S5's", SETTINGS)):
            sets = own + ["output.fields=[]"] + extra + (["time.end=0.25"] if quick else [])
            tag = f"reference_map_settings/{case[:-5]}_{'_'.join(own) or 'default'}_{variant[:2]}"
            try:
                result = runner.run_process(tag, case, sets)
            except V.Failed as e:
                commands.append(runner.command_text(case, sets))
                lines.append(f"| {label} | {variant} | failed ({str(e).split(': ')[1]}) | | | | |")
                rows.append(V.row("S5's reference-map settings", f"{label}, {variant}", "runs", f"run failed: {e}",
                                  "finishes", False, commands[-1]))
                continue
            commands.append(result.command)
            s = summary(read_monitors(os.path.join(result.directory, "monitors.csv")))
            centroid = "(" + ", ".join(f"{c:.4f}" for c in s["centroid"]) + f") at t = {s['t']:g}"
            lines.append(f"| {label} | {variant} | {centroid} | {s['area']:.3f} % | {s['p01']:.3f} / {s['p99']:.3f} | "
                         f"{s['sigma']:.2f} | {'—' if result.reused else format(result.seconds, '.0f')} |")
            rows.append(V.row("S5's reference-map settings", f"{label}, {variant}, t = {s['t']:g}",
                              "(reference_map_settings.md)",
                              f"centroid {centroid.split(' at')[0]}, area change {s['area']:.3f} %, det F p1/p99 "
                              f"{s['p01']:.3f}/{s['p99']:.3f}, max |σ| {s['sigma']:.2f}", "(indicative)", None,
                              result.command))
    lines += ["", "Commands:", ""] + [f"    {c}" for c in commands]
    print("\n".join(lines[4:4 + 2 + 2 * len(RUNS)]))
    return rows, {"reference_map_settings.md": "\n".join(lines) + "\n"}
