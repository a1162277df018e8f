"""Many soft bodies at several rank counts: 64 soft spheres on a lattice in
the lid-driven cube (cases/soft_sphere_cube.yaml with solids[].pack and
contact on), run at each rank count with rebalancing; checks that the
monitors are the same at every rank count (every column but wall_seconds),
reports the particle imbalance the rebalancing checks saw and the wall time
per unit of simulated time. Writes many_bodies.md.

    scripts/validate.py --only many_bodies [--ranks 1,2,4] [--end 4]

Ranks above the core count run oversubscribed (their wall times then say
little about speed). The row fails when the monitors differ. --quick: to
t = 0.2 (unless --end) at 1 and 2 ranks (unless --ranks). --np does not
apply (--ranks does).
"""
import os
import re
import time

import validate as V
from script_support import read_monitors, read_run_record

CASE = "soft_sphere_cube.yaml"
SPHERES = ("solids=[{name: s, shape: {type: sphere, center: [0, 0, 0], radius: 0.07}, "
           "material: {shear_modulus: 0.1, viscosity: 0.01}, pack: {arrangement: lattice, count: 64, "
           "region: {lo: [0.05, 0.05, 0.05], hi: [0.95, 0.95, 0.95]}}}]")


def add_options(group):
    group.add_argument("--ranks", default=None, help="comma-separated rank counts (default 1,2,4; quick 1,2)")


def run(runner, quick):
    options = runner.options
    ranks_text = options.ranks or ("1,2" if quick else "1,2,4")
    end = options.end if options.end is not None else (0.2 if quick else 4.0)
    ranks = [int(r) for r in ranks_text.split(",") if r]
    sets = [SPHERES, "contact.range=1.5", f"time.end={end:g}", "output.every_time=0",
            "monitors.every_steps=10", "partition.rebalance_every=1", "partition.rebalance_threshold=0.05"]
    table, tables, commands = [], {}, []
    for np_ in ranks:
        result = runner.run_process(f"many_bodies/np{np_}", CASE, sets, ranks=np_)
        commands.append(result.command)
        run_record, timing = read_run_record(result.directory)
        after = [float(m) for m in re.findall(r"particle imbalance [0-9.eE+-]+ -> ([0-9.eE+-]+)", result.stdout)]
        tables[np_] = read_monitors(os.path.join(result.directory, "monitors.csv"))
        table.append([np_, run_record["end_step"], f"{run_record['wall_seconds']:.1f}",
                      f"{run_record['wall_seconds'] / end:.1f}", timing["rebalances"],
                      f"{100 * timing['largest_particle_imbalance']:.1f} %" if np_ > 1 else "–",
                      f"{100 * max(after):.1f} %" if after else "–"])
    reference = tables[ranks[0]]
    columns = [c for c in reference if c != "wall_seconds"]
    differing = {np_: [c for c in columns if tables[np_][c] != reference[c]] for np_ in ranks[1:]}
    same = all(not d for d in differing.values())
    forces = max(abs(v) for c in columns if "_contact_force_" in c for v in reference[c])
    gaps = min(v for c in columns if c.endswith("_gap_bodies") for v in reference[c])
    verdict = "**the same at every rank count**." if same else \
        "differ: " + "; ".join(f"{n} ranks: {', '.join(d[:5])}" for n, d in differing.items() if d)
    made = f"scripts/validate.py --only many_bodies{' --quick' if quick else ''} --ranks {ranks_text} --end {end:g}"
    lines = ["# Many bodies at several rank counts", "",
             f"64 soft spheres (radius 0.07, G = 0.1) on a 4 × 4 × 4 lattice in the lid-driven cube, 32³ cells, "
             f"to t = {end:g}, contact range 1.5 cells, the particle imbalance checked every step and the cubes "
             f"repartitioned above 5 %, "
             f"made by `{made}` on "
             f"{time.strftime('%Y-%m-%d %H:%M')} ({os.cpu_count()} cores; more ranks run oversubscribed).", "",
             "| ranks | steps | wall s | wall s per unit time | rebalances | largest particle imbalance over the run "
             "| largest after a rebalance |", "|---|---|---|---|---|---|---|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in table]
    lines += ["", f"Monitors ({len(columns)} columns, every one but `wall_seconds`, {len(reference['t'])} rows): "
              + verdict,
              f"Largest contact force on a sphere {forces:.3g}; smallest gap between two spheres {gaps:.3g} "
              f"(h = {1 / 32:.4g}).", "", "Commands:", ""] + [f"    {c}" for c in commands]
    print("\n".join(lines[:12]))
    rows = [V.row("Many bodies", f"64 spheres, 32³, t = {end:g}, ranks {ranks_text}",
                  "the same monitors at every rank count", verdict.strip("*.").replace("**", ""),
                  "identical (but wall_seconds)", same, commands[-1])]
    return rows, {"many_bodies.md": "\n".join(lines) + "\n"}
