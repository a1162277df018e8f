#!/usr/bin/python3
"""cubefsi benchmark suite (issue 6): fixed cases, fixed step counts after a
warm-up, per-stage split from cubefsi's own timing table.

    scripts/bench/run_bench.py [--quick] [--only B1,B3-2D,B4] [--out output/bench] [--repeat 3]

Each case runs twice at each rank count, W and W + N steps; the difference of
the two runs' wall times (stage by stage, max over ranks) is the cost of N
steps without set-up and warm-up. That pair is measured --repeat times, the
rank counts interleaved, and the fastest kept (this VM's speed drifts by up
to ~1.5x over minutes; all repeats are in results.json). Reported per case: us per cell-step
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
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # scripts/
from script_support import (communication_per_step, cubefsi_command, mpirun_prefix, read_monitors,  # noqa: E402
                            read_run_record, stage_seconds)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CUBEFSI_BUILD", os.path.join(ROOT, "build"))
EXE = os.path.join(BUILD, "app", "cubefsi")

# name, case file, overrides, cells, warm-up steps, measured steps, ranks
# (particles: the seeding count of the case's body at 2 per cell and axis)
CASES = [
    ("B1", "soft_disc_cavity.yaml", ["mesh.cubes=[8,8]", "mesh.cells_per_cube=16"], 128 ** 2, 20, 200, [1, 2]),
    ("B1-c64", "soft_disc_cavity.yaml", ["mesh.cubes=[2,2]", "mesh.cells_per_cube=64"], 128 ** 2, 20, 200, [1, 2]),
    ("B2", "soft_sphere_cube.yaml", ["mesh.cubes=[4,4,4]", "mesh.cells_per_cube=16"], 64 ** 3, 3, 15, [1, 2]),
    ("B2-c32", "soft_sphere_cube.yaml", ["mesh.cubes=[2,2,2]", "mesh.cells_per_cube=32"], 64 ** 3, 3, 15, [1, 2]),
    ("B3-2D", "cavity2d_re1000.yaml", ["mesh.cubes=[16,16]", "mesh.cells_per_cube=32"], 512 ** 2, 3, 20, [1, 2]),
    ("B3-3D", "cavity3d_re1000.yaml", ["mesh.cubes=[6,6,6]", "mesh.cells_per_cube=16"], 96 ** 3, 2, 8, [1, 2]),
]
# The same cases with larger cubes (the -cN variants): fewer, longer loops
# and fewer ghost cells per cell; the cube size is a case choice.
DIMENSION = {"B1": 2, "B1-c64": 2, "B2": 3, "B2-c32": 3, "B3-2D": 2, "B3-3D": 3}
PARTICLES = {"B1": 3.14159 * 0.2 ** 2 * 128 ** 2 * 4, "B2": 4.18879 * 0.2 ** 3 * 64 ** 3 * 8}
PARTICLES["B1-c64"] = PARTICLES["B1"]
PARTICLES["B2-c32"] = PARTICLES["B2"]

# Lower bounds of the memory traffic (bytes), each array a stage must read or
# write streamed once (8-byte values, d = dimension; a write counts once):
#   predictor + correction, per cell: predictor reads u (d), U_f (d), rho, mu,
#     p, the AB2 history (d) and with solids the face stresses (d^2), writes
#     the history (d) and u* (d); the Poisson rhs reads u* (d), p, rho and
#     writes 1; the correction reads u* (d), the increment, rho, p and writes
#     p, u (d), U_f (d)
#   Poisson, per cell and V-cycle: 2 x 3 red-black sweeps (poisson.multigrid_sweeps
#     = 3 before and after the coarse correction; each x read + write, b, d
#     couplings, inverse diagonal), the residual (x, b, d couplings, diagonal,
#     r), restriction (r + 1/2^d) and prolongation (x read + write + 1/2^d),
#     times 2^d / (2^d - 1) for the coarse levels
#   particles, per particle: x (d) read + write, v_prev (d) read + write
#   solid update, per particle: displacement and frame position (x, X, shift
#     read; 2d written, read back by the moment deposit), F interpolated (x
#     read, d^2 written), stress (d^2 read, 9 + 6 written), face-stress deposit
#     (x + d stress components per face family), phi (x, V); per cell: weight,
#     2d moments, mask and owner written and read, F (d^2) written and read
#     three times (differencing, two extension passes), face weights and
#     values (1 + d per family) written and read, phi, rho, mu, d^2 face
#     stresses written.
MULTIGRID_SWEEPS = 3  # the default of poisson.multigrid_sweeps


def lower_bound_bytes(name, solids):
    d = DIMENSION[name]
    predictor = (d + d + 3 + d + (d * d if solids else 0)) + 2 * d
    rhs = d + 2 + 1
    correction = d + 4 + 1 + 2 * d
    cycle_fine = 2 * MULTIGRID_SWEEPS * (3 + d + 1) + (3 + d + 1) + (1 + 1.0 / 2 ** d) + (2 + 1.0 / 2 ** d)
    cycle = cycle_fine * 2 ** d / (2 ** d - 1)
    bounds = {"fluid predictor + correction": 8 * (predictor + rhs + correction), "poisson_per_cycle": 8 * cycle}
    if solids:
        n_p = PARTICLES[name]
        per_particle = (3 * d + 2 * d + 2 * d) + (d + d * d) + (d * d + 15) + d * (d + d) + (d + 1)
        per_cell = 2 * (1 + 2 * d + 2) + 4 * d * d + d * 2 * (1 + d) + 3 + d * d
        bounds["particles (velocity, AB2)"] = 8 * 4 * d * n_p
        bounds["solid update (X, F, sigma, phi)"] = 8 * per_particle * n_p
        bounds["solid_per_cell"] = 8 * per_cell
    return bounds
COMM = ["halo exchanges + accumulates", "halo messages to other ranks", "halo bytes to other ranks",
        "collectives (allreduce, allgather)", "collective bytes contributed"]
STAGES = ["fluid predictor + correction", "pressure Poisson", "particles (velocity, AB2)", "particle migration",
          "solid update (X, F, sigma, phi)", "I/O (monitors, snapshots, checkpoints)", "of these: halo exchange",
          "total run loop"]


# The command lines come from script_support (cubefsi_command, mpirun_prefix;
# Open MPI's as-root permission is set there too); the runs are not niced
# and are timed here, from timing.json, not by script_support.Runner.


def run_case(case, overrides, ranks, steps, workdir):
    cmd = cubefsi_command(EXE, case, workdir, ["output.every_steps=0", "output.every_time=0",
                                               "monitors.every_steps=1000000", "time.max_steps=%d" % steps,
                                               "time.end=1e9"] + list(overrides), ranks, nice=None)
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        sys.exit("benchmark run failed: %s\n%s%s" % (" ".join(cmd), out.stdout[-2000:], out.stderr[-2000:]))
    run, timing = read_run_record(workdir)
    rss = timing["peak_resident_mib_max"] * 1024.0 * 1024.0  # bytes, largest rank
    # Max over ranks, as the table's right column; the halo time (spent inside
    # the stages) and the whole loop are fields of their own in timing.json.
    seconds = stage_seconds(timing, "seconds_max")
    seconds["of these: halo exchange"] = timing["halo_seconds_max"]
    seconds["total run loop"] = timing["loop_seconds_max"]
    stages = {name: seconds.get(name, 0.0) for name in STAGES}
    t = run["end_time"]
    sent = communication_per_step(timing, "max")  # per step, largest rank
    comm = {name: sent.get(name, 0.0) for name in COMM}
    return stages, t, rss, comm


def communication(case, overrides, ranks, steps, workdir):
    """What the largest rank sends per step (cubefsi's communication table)."""
    return run_case(case, overrides, ranks, steps, workdir)[3]


def poisson_iterations(case, overrides, workdir):
    cmd = cubefsi_command(EXE, case, workdir, ["time.max_steps=5", "time.end=1e9", "monitors.every_steps=1",
                                               "output.every_steps=0", "output.every_time=0"] + list(overrides),
                          None, nice=None, quiet=False)
    subprocess.run(cmd, capture_output=True, text=True, check=False)
    monitors = os.path.join(workdir, "monitors.csv")
    if not os.path.exists(monitors):
        return None
    its = read_monitors(monitors).get("poisson_iterations", [])
    return int(its[-1]) if its else None


def stream_bandwidth(workdir):
    exe = os.path.join(workdir, "stream")
    subprocess.run(["g++", "-O3", "-march=native", os.path.join(ROOT, "scripts", "bench", "stream.cpp"), "-o", exe],
                   check=True)
    return float(subprocess.run([exe], capture_output=True, text=True, check=True).stdout.split()[0])


def poisson_alone(sizes):
    """B4: cubefsi-poisson-bench at each size on 1 rank, the largest also on 2."""
    exe = os.path.join(BUILD, "app", "cubefsi-poisson-bench")
    runs = []
    for solver, cells, ranks in [(s, c, 1) for s in ("multigrid", "mgcg") for c in sizes] + \
            [(s, sizes[-1], 2) for s in ("multigrid", "mgcg")]:
        out = subprocess.run(mpirun_prefix(ranks) + [exe, "--cells", str(cells), "--solver", solver, "--repeat", "3"],
                             capture_output=True, text=True, check=False)
        if out.returncode != 0:
            sys.exit("B4 failed: %s%s" % (out.stdout[-2000:], out.stderr[-2000:]))
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print("B4     %s %d^3, %d rank(s): %d V-cycles, %.3f s" % (solver, cells, ranks, r["iterations"],
                                                              r["solve_seconds"]), flush=True)
        runs.append(r)
    return runs


def add_lower_bounds(results, bandwidth):
    """Per stage at 1 rank: the model bound (lower_bound_bytes) as seconds at
    the one-core triad bandwidth, and measured / bound."""
    bw = bandwidth * 1e9
    for e in results["cases"]:
        one = [r for r in e["runs"] if r["ranks"] == 1]
        if not one:
            continue
        s = one[0]["stages_seconds_per_step"]
        solids = e["name"] in PARTICLES
        b = lower_bound_bytes(e["name"], solids)
        its = e["poisson_iterations"] or 1
        bound = {"fluid predictor + correction": b["fluid predictor + correction"] * e["cells"] / bw,
                 "pressure Poisson": b["poisson_per_cycle"] * its * e["cells"] / bw}
        if solids:
            bound["particles (velocity, AB2)"] = b["particles (velocity, AB2)"] / bw
            bound["solid update (X, F, sigma, phi)"] = (b["solid update (X, F, sigma, phi)"] +
                                                        b["solid_per_cell"] * e["cells"]) / bw
        e["lower_bound_seconds_per_step_1rank"] = bound
        e["measured_over_bound_1rank"] = {k: s[k] / v for k, v in bound.items()}
    for r in results.get("B4", []):
        cells = r["cells"] ** 3
        r["stream_bytes_per_cell_cycle"] = bw * r["seconds_per_iteration"] * r["ranks"] / cells
        r["bound_bytes_per_cell_cycle"] = lower_bound_bytes("B2", False)["poisson_per_cycle"]


def bound_table(results):
    lines = ["", "Stages against their memory-traffic lower bound (1 rank, bound = bytes / one-core triad "
             "bandwidth; model in lower_bound_bytes):", "",
             "| case | stage | measured ms/step | bound ms/step | measured / bound |", "|---|---|---|---|---|"]
    for e in results["cases"]:
        for k, v in e.get("lower_bound_seconds_per_step_1rank", {}).items():
            m = [r for r in e["runs"] if r["ranks"] == 1][0]["stages_seconds_per_step"][k]
            lines.append("| %s | %s | %.2f | %.2f | %.1f |" % (e["name"], k, 1e3 * m, 1e3 * v, m / v))
    return lines


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="a tenth of the measured steps (a smoke run)")
    p.add_argument("--only", default="", help="comma-separated case names")
    p.add_argument("--out", default=os.path.join(ROOT, "output", "bench"))
    p.add_argument("--repeat", type=int, default=3, help="measurements per case and rank count; the fastest is kept")
    p.add_argument("--tables-only", action="store_true",
                   help="re-render results.md (and the bounds) from the results.json in --out, no runs")
    args = p.parse_args()
    if args.tables_only:
        with open(os.path.join(args.out, "results.json")) as f:
            write_results(json.load(f), args.out)
        return
    os.makedirs(args.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="cubefsi_bench_")
    bandwidth = stream_bandwidth(work)  # before the cases: its process is not one of theirs
    results = {"machine": {"host": platform.node(), "cpus": os.cpu_count(), "processor": platform.processor(),
                           "stream_triad_GBps_one_core": bandwidth,
                           "mpi_yield_when_idle": os.environ.get("OMPI_MCA_mpi_yield_when_idle", "Open MPI default")},
               "date": time.strftime("%Y-%m-%d %H:%M"), "cases": []}
    only = set(filter(None, args.only.split(",")))
    for name, case, overrides, cells, warm, steps, ranks_list in CASES:
        if only and name not in only:
            continue
        if args.quick:
            steps = max(2, steps // 10)
        entry = {"name": name, "case": case, "overrides": overrides, "cells": cells, "steps": steps, "runs": []}
        # The VM's speed drifts by up to ~1.5x over minutes: each rank count is
        # measured `repeat` times, interleaved (1, 2, 1, 2, ...) so that a slow
        # phase hits both, and the fastest pair is kept; the spread is recorded.
        pairs = {ranks: [] for ranks in ranks_list}
        for _ in range(args.repeat):
            for ranks in ranks_list:
                a, ta, _, _ = run_case(case, overrides, ranks, warm, os.path.join(work, name))
                b, tb, rss, _ = run_case(case, overrides, ranks, warm + steps, os.path.join(work, name))
                diff = {k: max(b[k] - a[k], 0.0) for k in STAGES}
                pairs[ranks].append((diff["total run loop"], diff, ta, tb, rss))
        for ranks in ranks_list:
            wall, diff, ta, tb, rss = min(pairs[ranks], key=lambda q: q[0])
            walls = [q[0] for q in pairs[ranks]]
            entry["runs"].append({
                "ranks": ranks,
                "us_per_cell_step": 1e6 * wall / (cells * steps),
                "us_per_cell_step_all_repeats": [1e6 * w / (cells * steps) for w in walls],
                "wall_per_unit_time": wall / (tb - ta) if tb > ta else None,
                "stages_seconds_per_step": {k: v / steps for k, v in diff.items()},
                "peak_rss_bytes_per_cell_largest_rank": rss / (cells / ranks),
                "stream_bytes_per_cell_step": bandwidth * 1e9 * wall * ranks / (cells * steps),
            })
            print("%-6s %d rank(s): %.3f us/cell-step (fastest of %s)" % (
                name, ranks, entry["runs"][-1]["us_per_cell_step"],
                ", ".join("%.3f" % v for v in entry["runs"][-1]["us_per_cell_step_all_repeats"])), flush=True)
        entry["poisson_iterations"] = poisson_iterations(case, overrides, os.path.join(work, name))
        one = [r for r in entry["runs"] if r["ranks"] == 1]
        two = [r for r in entry["runs"] if r["ranks"] == 2]
        if one and two:
            entry["efficiency_1_to_2"] = one[0]["us_per_cell_step"] / (2.0 * two[0]["us_per_cell_step"])
        results["cases"].append(entry)
    if not only or "B4" in only:
        results["B4"] = poisson_alone([32, 64] if args.quick else [32, 64, 128])
    results["repeat"] = args.repeat
    write_results(results, args.out)


def write_results(results, out):
    """results.json and results.md (tables) in out; the bounds are recomputed."""
    add_lower_bounds(results, results["machine"]["stream_triad_GBps_one_core"])
    bandwidth = results["machine"]["stream_triad_GBps_one_core"]
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    lines = ["Machine: %s, %s cores, STREAM triad (1 core) %.1f GB/s; MPI yield when idle: %s; %s" % (
        results["machine"]["host"], results["machine"]["cpus"], bandwidth,
        results["machine"].get("mpi_yield_when_idle", "?"), results["date"]), "",
             "| case | cells | ranks | us/cell-step (fastest of %d) | s per unit t | predictor | Poisson | particles | migration " % results.get("repeat", 1) +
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
    lines += bound_table(results)
    if "B4" in results:
        lines += ["", "B4, Poisson alone (3D, walls, density ratio 1000 ball, rough rhs, to 1e-8 from p = 0; mgcg: "
                  "CG preconditioned by one symmetric V-cycle per iteration):", "",
                  "| solver | cells | ranks | V-cycles | solve s | setDensity s | us per cell and V-cycle | B/cell per "
                  "V-cycle (triad) | bound B | ratio |", "|---|---|---|---|---|---|---|---|---|---|"]
        for r in results["B4"]:
            lines.append("| %s | %d^3 | %d | %d | %.4f | %.4f | %.4f | %.0f | %.0f | %.1f |" % (
                r["solver"], r["cells"], r["ranks"], r["iterations"], r["solve_seconds"], r["set_density_seconds"],
                r["us_per_cell_iteration"], r["stream_bytes_per_cell_cycle"], r["bound_bytes_per_cell_cycle"],
                r["stream_bytes_per_cell_cycle"] / r["bound_bytes_per_cell_cycle"]))
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
