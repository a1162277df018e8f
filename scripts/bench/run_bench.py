#!/usr/bin/env python3
"""cubefsi benchmark suite (issue 6): fixed cases, fixed step counts after a
warm-up, per-stage split from cubefsi's own timing table.

    scripts/bench/run_bench.py [--quick] [--only B1,B3-2D] [--out output/bench]

Each case runs twice at each rank count, W and W + N steps; the difference of
the two runs' wall times (stage by stage, max over ranks) is the cost of N
steps without set-up and warm-up. Reported per case: us per cell-step
(wall / (cells x steps)), wall seconds per unit of simulated time, the stage
split, Poisson iterations (last step), peak resident memory per cell (largest
rank), parallel efficiency 1 -> 2 ranks, and the STREAM-triad bandwidth of
this machine (one core) with each case's cost as bytes of triad traffic per
cell-step. Writes results.json and results.md into the output folder.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CUBEFSI_BUILD", os.path.join(ROOT, "build"))
EXE = os.path.join(BUILD, "app", "cubefsi")

# name, case file, overrides, cells, warm-up steps, measured steps, ranks
CASES = [
    ("B1", "soft_disc_cavity.yaml", ["mesh.cubes=[8,8]", "mesh.cells_per_cube=16"], 128 ** 2, 20, 200, [1, 2]),
    ("B2", "soft_sphere_cube.yaml", ["mesh.cubes=[4,4,4]", "mesh.cells_per_cube=16"], 64 ** 3, 3, 15, [1, 2]),
    ("B3-2D", "cavity2d_re1000.yaml", ["mesh.cubes=[16,16]", "mesh.cells_per_cube=32"], 512 ** 2, 3, 20, [1, 2]),
    ("B3-3D", "cavity3d_re1000.yaml", ["mesh.cubes=[6,6,6]", "mesh.cells_per_cube=16"], 96 ** 3, 2, 8, [1, 2]),
]
STAGES = ["fluid predictor + correction", "pressure Poisson", "particles (velocity, AB2)", "particle migration",
          "solid update (X, F, sigma, phi)", "I/O (monitors, snapshots, checkpoints)", "of these: halo exchange",
          "total run loop"]


def mpirun(ranks):
    cmd = ["mpirun", "-n", str(ranks)]
    if ranks > (os.cpu_count() or 1):
        cmd.append("--oversubscribe")
    return cmd


def run_case(case, overrides, ranks, steps, workdir):
    cmd = mpirun(ranks) + [EXE, os.path.join(ROOT, "cases", case), "--quiet",
                           "--set", "output.directory=" + workdir, "--set", "output.overwrite=true",
                           "--set", "output.every_steps=0", "--set", "output.every_time=0",
                           "--set", "monitors.every_steps=1000000",
                           "--set", "time.max_steps=%d" % steps, "--set", "time.end=1e9"]
    for o in overrides:
        cmd += ["--set", o]
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        sys.exit("benchmark run failed: %s\n%s%s" % (" ".join(cmd), out.stdout[-2000:], out.stderr[-2000:]))
    m = re.search(r"peak resident memory per rank \(MiB\)\s+([0-9.]+) /\s+([0-9.]+)", out.stdout)
    rss = float(m.group(2)) * 1024.0 * 1024.0 if m else 0.0  # bytes, largest rank
    stages = {}
    for name in STAGES:
        m = re.search(re.escape(name) + r"\s+([0-9.]+) /\s+([0-9.]+)", out.stdout)
        stages[name] = float(m.group(2)) if m else 0.0
    t = float(re.search(r"finished: \d+ steps, t = ([0-9.eE+-]+)", out.stdout).group(1))
    return stages, t, rss


def poisson_iterations(case, overrides, workdir):
    cmd = [EXE, os.path.join(ROOT, "cases", case), "--set", "output.directory=" + workdir,
           "--set", "output.overwrite=true", "--set", "time.max_steps=5", "--set", "time.end=1e9",
           "--set", "monitors.progress_every=1", "--set", "output.every_steps=0", "--set", "output.every_time=0"]
    for o in overrides:
        cmd += ["--set", o]
    out = subprocess.run(cmd, capture_output=True, text=True, check=False).stdout
    its = re.findall(r"poisson\s+(\d+) it", out)
    return int(its[-1]) if its else None


def stream_bandwidth(workdir):
    exe = os.path.join(workdir, "stream")
    subprocess.run(["g++", "-O3", "-march=native", os.path.join(ROOT, "scripts", "bench", "stream.cpp"), "-o", exe],
                   check=True)
    return float(subprocess.run([exe], capture_output=True, text=True, check=True).stdout.split()[0])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="a tenth of the measured steps (a smoke run)")
    p.add_argument("--only", default="", help="comma-separated case names")
    p.add_argument("--out", default=os.path.join(ROOT, "output", "bench"))
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="cubefsi_bench_")
    bandwidth = stream_bandwidth(work)  # before the cases: its process is not one of theirs
    results = {"machine": {"host": platform.node(), "cpus": os.cpu_count(), "processor": platform.processor(),
                           "stream_triad_GBps_one_core": bandwidth},
               "date": time.strftime("%Y-%m-%d %H:%M"), "cases": []}
    only = set(filter(None, args.only.split(",")))
    for name, case, overrides, cells, warm, steps, ranks_list in CASES:
        if only and name not in only:
            continue
        if args.quick:
            steps = max(2, steps // 10)
        entry = {"name": name, "case": case, "overrides": overrides, "cells": cells, "steps": steps, "runs": []}
        for ranks in ranks_list:
            a, ta, _ = run_case(case, overrides, ranks, warm, os.path.join(work, name))
            b, tb, rss = run_case(case, overrides, ranks, warm + steps, os.path.join(work, name))
            diff = {k: max(b[k] - a[k], 0.0) for k in STAGES}
            wall = diff["total run loop"]
            entry["runs"].append({
                "ranks": ranks,
                "us_per_cell_step": 1e6 * wall / (cells * steps),
                "wall_per_unit_time": wall / (tb - ta) if tb > ta else None,
                "stages_seconds_per_step": {k: v / steps for k, v in diff.items()},
                "peak_rss_bytes_per_cell_largest_rank": rss / (cells / ranks),
                "stream_bytes_per_cell_step": bandwidth * 1e9 * wall * ranks / (cells * steps),
            })
            print("%-6s %d rank(s): %.3f us/cell-step" % (name, ranks, entry["runs"][-1]["us_per_cell_step"]),
                  flush=True)
        entry["poisson_iterations"] = poisson_iterations(case, overrides, os.path.join(work, name))
        one = [r for r in entry["runs"] if r["ranks"] == 1]
        two = [r for r in entry["runs"] if r["ranks"] == 2]
        if one and two:
            entry["efficiency_1_to_2"] = one[0]["us_per_cell_step"] / (2.0 * two[0]["us_per_cell_step"])
        results["cases"].append(entry)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    lines = ["Machine: %s, %s cores, STREAM triad (1 core) %.1f GB/s; %s" % (
        results["machine"]["host"], results["machine"]["cpus"], bandwidth, results["date"]), "",
             "| case | cells | ranks | us/cell-step | s per unit t | predictor | Poisson | particles | migration "
             "| solid update | halo | Poisson it | RSS B/cell | triad B/cell-step | eff. 1->2 |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for e in results["cases"]:
        for r in e["runs"]:
            s = r["stages_seconds_per_step"]
            tot = max(s["total run loop"], 1e-30)
            pct = lambda k: "%.0f %%" % (100.0 * s[k] / tot)
            lines.append("| %s | %d | %d | %.3f | %s | %s | %s | %s | %s | %s | %s | %s | %.0f | %.0f | %s |" % (
                e["name"], e["cells"], r["ranks"], r["us_per_cell_step"],
                "%.3g" % r["wall_per_unit_time"] if r["wall_per_unit_time"] else "-",
                pct(STAGES[0]), pct(STAGES[1]), pct(STAGES[2]), pct(STAGES[3]), pct(STAGES[4]), pct(STAGES[6]),
                e["poisson_iterations"], r["peak_rss_bytes_per_cell_largest_rank"], r["stream_bytes_per_cell_step"],
                "%.0f %%" % (100 * e["efficiency_1_to_2"]) if "efficiency_1_to_2" in e and r["ranks"] == 2 else ""))
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
