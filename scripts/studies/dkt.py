"""Drafting, kissing and tumbling of two elastic discs settling in a channel
(cases/dkt_two_discs.yaml): runs the pair of the case file (G = 50) and a
softer pair (G = 10), finds the events in the monitors and writes dkt.md
with a figure (dkt.png).

    scripts/validate.py --only dkt [--np 2] [--dkt-variants stiff,soft] [--end 4] [--reuse]

Events, from the monitors (every 10 steps):
  drafting  the upper disc falls faster than the lower one by 10 %;
  kissing   the surface gap first falls within the contact range;
  tumbling  the line of centres first turns past 45 degrees from vertical;
  overtaken the upper disc's centre first passes below the lower one's.
--quick: to t = 0.2 (unless --end), which checks the script only.
"""
import math
import os
import time

import validate as V
from script_support import read_monitors, read_run_record

CASE = "dkt_two_discs.yaml"
H = 2.0 / 128          # the case's cell size
RANGE = 1.0            # its contact range, cells
DIAMETER = 0.2
VARIANTS = {
    "stiff": ("G = 50 (the case file)", []),
    "soft": ("G = 10", ["solids.0.material.shear_modulus=10", "solids.1.material.shear_modulus=10"]),
}


def add_options(group):
    group.add_argument("--dkt-variants", default=",".join(VARIANTS),
                       help="comma-separated: " + ", ".join(VARIANTS) + " (default both)")


def first(t, condition):
    for k, c in enumerate(condition):
        if c:
            return t[k]
    return None


def events(m):
    t = m["t"]
    vl = [-v for v in m["lower_velocity_y"]]
    vu = [-v for v in m["upper_velocity_y"]]
    gap = m["lower_gap_bodies"]
    dx = [a - b for a, b in zip(m["upper_centroid_x"], m["lower_centroid_x"])]
    dy = [a - b for a, b in zip(m["upper_centroid_y"], m["lower_centroid_y"])]
    finite = [(g, k) for k, g in enumerate(gap) if math.isfinite(g)]
    gmin, kmin = min(finite) if finite else (math.inf, None)
    return {
        "drafting": first(t, [u > 1.1 * l and l > 0.0 for u, l in zip(vu, vl)]),
        "kissing": first(t, [g <= RANGE * H for g in gap]),
        "tumbling": first(t, [abs(x) > abs(y) for x, y in zip(dx, dy)]),
        "overtaken": first(t, [y < 0.0 for y in dy]),
        "gap_min": gmin, "t_gap_min": t[kmin] if kmin is not None else None,
        "speed_max": max(max(vl), max(vu)),
        "detF": (min(min(m["lower_detF_min"]), min(m["upper_detF_min"])),
                 max(max(m["lower_detF_max"]), max(m["upper_detF_max"]))),
        "stress_max": max(max(m["lower_max_stress"]), max(m["upper_max_stress"])),
        "volume": max(max(abs(v / m[b + "_volume_mesh"][0] - 1.0) for v in m[b + "_volume_mesh"])
                      for b in ("lower", "upper")),
        "t_end": t[-1],
    }


def fmt(v, spec=".2f"):
    return "–" if v is None else format(v, spec)


def run(runner, quick):
    options = runner.options
    end = options.end if options.end is not None else (0.2 if quick else 4.0)
    names = [n for n in options.dkt_variants.split(",") if n]
    for n in names:
        if n not in VARIANTS:
            raise SystemExit(f"validate.py: error: --dkt-variants: unknown variant '{n}' "
                             f"(allowed: {', '.join(VARIANTS)})")
    results, commands, walls, rows = {}, [], {}, []
    for name in names:
        label, sets = VARIANTS[name]
        sets = sets + [f"time.end={end:g}"]
        directory, command = runner.run(f"dkt/{name}", CASE, sets)
        commands.append(command)
        run_record, _ = read_run_record(directory)
        walls[name] = run_record["wall_seconds"]
        results[name] = (label, read_monitors(os.path.join(directory, "monitors.csv")))

    plt = V.plt
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    styles = {"stiff": "-", "soft": "--"}
    for name, (label, m) in results.items():
        for body, colour in (("lower", "C0"), ("upper", "C3")):
            axes[0].plot(m["t"], m[body + "_centroid_y"], styles[name], color=colour, label=f"{body}, {label}")
            axes[1].plot(m["t"], m[body + "_centroid_x"], styles[name], color=colour, label=f"{body}, {label}")
        gap = [g / H if math.isfinite(g) else float("nan") for g in m["lower_gap_bodies"]]
        axes[2].plot(m["t"], gap, styles[name], color="k", label=label)
    axes[2].axhline(RANGE, color="0.6", lw=0.8)
    for ax, ylabel in zip(axes, ["centre y", "centre x", "surface gap / h (within reach)"]):
        ax.set_xlabel("t (s)")
        ax.set_ylabel(ylabel)
    axes[0].legend(fontsize=7)
    axes[2].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(runner.out, "dkt.png"), dpi=90)
    plt.close(fig)

    made = f"scripts/validate.py --only dkt{' --quick' if quick else ''} --np {runner.ranks} --end {end:g}"
    lines = ["# Drafting, kissing and tumbling", "",
             "Two elastic discs (diameter 0.2, density 1.01) settling in a closed channel 2 × 8 of fluid "
             "(density 1, viscosity 0.01, g = 981), centres at (0.999, 7.2) and (1, 6.8): the set-up as commonly "
             "quoted from Glowinski et al. (2001), the upper disc 0.001 off the axis to break the symmetry. 128 × 512 cells (12.8 per diameter), contact range 1 cell. "
             f"Made by `{made}` on {time.strftime('%Y-%m-%d %H:%M')}.",
             "", "| variant | drafting | kissing | tumbling | overtaken | smallest gap / h (at t) "
             "| largest fall speed | det F range | max abs(σ) | area change | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (name, (label, m)), command in zip(results.items(), commands):
        e = events(m)
        lines.append(f"| {label} | {fmt(e['drafting'])} | {fmt(e['kissing'])} | {fmt(e['tumbling'])} | "
                     f"{fmt(e['overtaken'])} | {fmt(e['gap_min'] / H if math.isfinite(e['gap_min']) else None)} "
                     f"({fmt(e['t_gap_min'])}) | {e['speed_max']:.2f} | {e['detF'][0]:.3f}–{e['detF'][1]:.3f} | "
                     f"{e['stress_max']:.3g} | {100 * e['volume']:.2f} % | {walls[name]:.0f} |")
        rows.append(V.row("DKT two discs", f"{label}, t = {end:g}", "drafting, kissing, tumbling (dkt.md)",
                          f"drafting {fmt(e['drafting'])}, kissing {fmt(e['kissing'])}, tumbling "
                          f"{fmt(e['tumbling'])}, overtaken {fmt(e['overtaken'])}", "(indicative)", None, command))
    lines += ["", "Times in s; '–': not within the run (to t = %g)." % end,
              "Drafting: the upper disc falls 10 % faster than the lower; kissing: the surface gap first within "
              "the contact range; tumbling: the line of centres first past 45° from the vertical; overtaken: "
              "the upper centre first below the lower one. Area change: largest relative change of each "
              "disc's clipped area on the mesh.", "", "![DKT](dkt.png)", "", "Commands:", ""]
    lines += [f"    {c}" for c in commands]
    print("\n".join(lines[4:4 + 2 + len(results)]))
    return rows, {"dkt.md": "\n".join(lines) + "\n"}
