#!/usr/bin/python3
"""Scaling projection for cubefsi past this machine (issue 6). A MODEL, not a
measurement: measured single-node inputs, a stated network model.

    scripts/bench/scaling_model.py [--latency 1.5e-6] [--bandwidth 6e9]
                                   [--ranks 1,8,64,512,4096] [--out output/bench]

Measured here (B2's case, the soft sphere in the lid cube, 16^3 cells per cube):
  * compute seconds per cell-step at 1 rank (run loop minus halo time),
    Poisson V-cycles per step;
  * per step at 2 ranks, from cubefsi's "communication per step" table: halo
    exchanges, halo bytes per halo face cell (with --dry-run's halo face cells
    of the same partition), collectives and their bytes per step (the
    rank-independent sums reduce a fixed ~0.55 KB exact accumulator each,
    whatever the number of cubes; B2's copy gathers are in them too and are
    counted again in "copy": a small double count at small P);
  * the replicated copy of the coarse levels (ReplicatedCoarseSolver: every
    rank gathers the first level with at most max(256, min(4096, finest/64))
    cells, or the cube lattice, and runs its V-cycles alone): time per V-cycle and per
    density update of a one-rank, one-cube multigrid of 16^3 and 64^3 cells
    (cubefsi-poisson-bench --cells c --cube c), fitted as a N^b.
Partitions at the projected sizes come from `cubefsi --dry-run=P` (METIS):
per rank cells, halo face cells, neighbour ranks.

Model per step on rank r (the step takes the slowest rank):
  compute    cells_r * t_cell
  halo       E * (neighbours_r * latency) + beta * haloFaceCells_r / bandwidth
  collective C * 2 log2(P) latency + 2 * gamma / bandwidth
  copy       on every rank: setup(Nc) + V * k * vcycle(Nc), plus the gathers:
             V * (log2(P) latency + 8 Nc / bandwidth) for the right-hand side,
             log2(P) latency + 48 Nc / bandwidth for the coefficients; Nc the
             copy's cells (the first level with at most
             max(256, min(4096, cells/64)) cells, never below the lattice:
             Nc >= numCubes), k = 2 copy cycles while Nc <= 4096, else 1
Weak scaling: 64 cubes of 16^3 per rank; strong scaling: 1024^3 cells
(64^3 cubes). Writes scaling.json and scaling.md.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_bench  # noqa: E402  (shares the run helpers)

CASE = "soft_sphere_cube.yaml"
N = 16  # cells per cube side


def overrides(cubes):
    return ["mesh.cubes=[%d,%d,%d]" % (cubes, cubes, cubes), "mesh.cells_per_cube=%d" % N]


def dry_run(cubes, ranks):
    cmd = [run_bench.EXE, os.path.join(run_bench.ROOT, "cases", CASE), "--dry-run=%d" % ranks]
    for o in overrides(cubes):
        cmd += ["--set", o]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    rows = []
    for line in out.splitlines():
        # rank, cubes, cells, halo face cells, neighbour ranks[, particles]
        m = re.match(r"\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\S+)(?:\s+\d+)?$", line)
        if m:
            nbrs = [] if m.group(5) == "-" else m.group(5).split(",")
            rows.append({"cells": int(m.group(3)), "halo": int(m.group(4)), "neighbours": len(nbrs)})
    return rows


def copy_costs():
    """Setup and V-cycle seconds of a one-rank multigrid on one cube of c^3 cells,
    c = 16 and 64, fitted as a N^b: the replicated copy's cost for N cells."""
    exe = os.path.join(run_bench.BUILD, "app", "cubefsi-poisson-bench")
    points = []
    for cells in (16, 64):
        out = subprocess.run([exe, "--cells", str(cells), "--cube", str(cells), "--repeat", "3"],
                             capture_output=True, text=True, check=True).stdout
        r = json.loads(out)
        points.append((cells ** 3, r["set_density_seconds"], r["seconds_per_iteration"]))

    def fit(i):
        (n0, *a), (n1, *b) = points
        y0, y1 = a[i], b[i]
        exp = math.log(y1 / y0) / math.log(n1 / n0)
        return lambda n: y0 * (n / n0) ** exp, exp

    return fit(0), fit(1), points


def copy_cells(cubes):
    """Cells of the replicated copy for cubes^3 cubes of N^3 cells (Multigrid's rule)."""
    ncubes = cubes ** 3
    cells = ncubes * N ** 3
    limit = max(256, min(4096, cells // 64))
    side = N
    while side > 1:
        side //= 2
        if ncubes * side ** 3 <= limit:
            break
    return ncubes * side ** 3


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latency", type=float, default=1.5e-6, help="seconds per message (default 1.5e-6)")
    p.add_argument("--bandwidth", type=float, default=6e9, help="bytes/s per rank (default 6e9)")
    p.add_argument("--ranks", default="1,8,64,512,4096", help="weak scaling (cubes of 64 cubes per rank)")
    p.add_argument("--strong-ranks", default="512,1024,2048,4096", help="strong scaling of 1024^3 cells")
    p.add_argument("--out", default=os.path.join(run_bench.ROOT, "output", "bench"))
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="cubefsi_scaling_")
    L, B = args.latency, args.bandwidth

    # 1. compute rate at 1 rank (B2: 4^3 cubes), differenced runs.
    warm, steps = 3, 12
    a = run_bench.run_case(CASE, overrides(4), 1, warm, work)[0]
    b = run_bench.run_case(CASE, overrides(4), 1, warm + steps, work)[0]
    cells_b2 = 64 ** 3
    compute = ((b["total run loop"] - b["of these: halo exchange"]) -
               (a["total run loop"] - a["of these: halo exchange"])) / (cells_b2 * steps)
    vcycles = run_bench.poisson_iterations(CASE, overrides(4), work) or 8
    # 2. communication per step at 2 ranks.
    comm = run_bench.communication(CASE, overrides(4), 2, warm + steps, work)
    two = dry_run(4, 2)
    beta = comm["halo bytes to other ranks"] / max(r["halo"] for r in two)
    exchanges = comm["halo exchanges + accumulates"]
    collectives = comm["collectives (allreduce, allgather)"]
    gamma = comm["collective bytes contributed"]  # per step (includes B2's copy gathers)
    # 3. the replicated copy of the coarse levels.
    (setup, fexp), (vcycle, sexp), points = copy_costs()

    def project(cubes, ranks):
        rows = dry_run(cubes, ranks)
        nc = copy_cells(cubes)
        cycles = 2 if nc <= 4096 else 1
        lg = math.log2(ranks) if ranks > 1 else 0.0
        worst = None
        for r in rows:
            parts = {
                "compute": r["cells"] * compute,
                "halo": (exchanges * r["neighbours"] * L + beta * r["halo"] / B) if ranks > 1 else 0.0,
                "collectives": (collectives * 2 * lg * L + 2 * gamma / B) if ranks > 1 else 0.0,
                "copy": setup(nc) + vcycles * cycles * vcycle(nc) +
                           ((vcycles * (lg * L + 8.0 * nc / B) + lg * L + 48.0 * nc / B)
                            if ranks > 1 else 0.0),
            }
            total = sum(parts.values())
            if worst is None or total > worst["total"]:
                worst = dict(parts, total=total, cells=r["cells"])
        worst["copy_cells"] = nc
        return worst

    ranks_list = [int(x) for x in args.ranks.split(",")]
    weak, strong = [], []
    for P in ranks_list:
        side = round(4 * P ** (1.0 / 3.0))
        if side ** 3 != 64 * P:
            continue  # weak scaling needs a cube of cubes
        weak.append(dict(project(side, P), ranks=P, cubes=side ** 3))
        print("weak   P=%5d: %s" % (P, weak[-1]), flush=True)
    for P in [int(x) for x in args.strong_ranks.split(",")]:
        strong.append(dict(project(64, P), ranks=P, cubes=64 ** 3))
        print("strong P=%5d: %s" % (P, strong[-1]), flush=True)
    # "without copy": the same with the replicated copy's cost set to zero,
    # i.e. what a coarse solve that costs nothing would leave.
    for rows in (weak, strong):
        for s in rows:
            s["total_without_copy"] = s["total"] - s["copy"]
    for s in weak:
        s["efficiency"] = weak[0]["total"] / s["total"]
        s["efficiency_without_copy"] = weak[0]["total_without_copy"] / s["total_without_copy"]
    for s in strong:
        s["efficiency"] = strong[0]["total"] * strong[0]["ranks"] / (s["total"] * s["ranks"])
        s["efficiency_without_copy"] = (strong[0]["total_without_copy"] * strong[0]["ranks"] /
                                           (s["total_without_copy"] * s["ranks"]))

    inputs = {"compute_seconds_per_cell_step": compute, "vcycles_per_step": vcycles,
              "halo_exchanges_per_step": exchanges, "halo_bytes_per_halo_face_cell": beta,
              "collectives_per_step": collectives, "collective_bytes_per_step": gamma,
              "copy_points": points, "copy_setup_exponent": fexp, "copy_vcycle_exponent": sexp,
              "latency": L, "bandwidth": B}
    with open(os.path.join(args.out, "scaling.json"), "w") as f:
        json.dump({"inputs": inputs, "weak": weak, "strong": strong}, f, indent=1)
    lines = ["PROJECTION (model, not measured): latency %.1f us, %.1f GB/s per rank; inputs measured on this "
             "machine: %.3f us/cell-step compute, %d V-cycles/step, %.0f halo exchanges/step, %.1f B per halo "
             "face cell/step, %.0f collectives/step with %.0f B in all; replicated copy of N cells: setup ~ N^%.2f, "
             "V-cycle ~ N^%.2f." % (L * 1e6, B / 1e9, compute * 1e6, vcycles, exchanges, beta, collectives, gamma, fexp,
                          sexp), "",
             "| scaling | ranks | cubes | cells/rank | compute s | halo s | collectives s | copy cells | copy s "
             "| step s | efficiency | without copy |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, rows in (("weak", weak), ("strong", strong)):
        for s in rows:
            lines.append("| %s | %d | %d | %d | %.3g | %.3g | %.3g | %d | %.3g | %.3g | %.0f %% | %.0f %% |" % (
                name, s["ranks"], s["cubes"], s["cells"], s["compute"], s["halo"], s["collectives"],
                s["copy_cells"], s["copy"], s["total"], 100 * s["efficiency"],
                100 * s["efficiency_without_copy"]))
    with open(os.path.join(args.out, "scaling.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
