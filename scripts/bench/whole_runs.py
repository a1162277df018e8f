#!/usr/bin/python3
"""Whole-run benchmarks of cubefsi: time to solution, in wall seconds per unit
of simulated time, over complete runs (set-up included, I/O off).

    scripts/bench/whole_runs.py [--only S2-128,cavity-1000] [--ranks 1,2] [--rounds 2]
                                [--variant NAME=EXE[:key=value,...]] ... [--out output/whole_runs]

Cases (each a case file of cases/ with overrides):
  S2-128        soft disc in the lid cavity, 128^2 (2 x 2 cubes of 64^2), to t = 8
  S3-64-nu0.01  soft sphere in the lid cube, 64^3 (2^3 cubes of 32^3), to t = 2
  S3-64-nu0.001 the same with fluid viscosity 0.001
  cavity-1000   2D lid cavity at Re 1000, 128^2 (2 x 2 cubes of 64^2), to t = 50
  S2-128-c16-t20  S2 at 128^2 in 8 x 8 cubes of 16^2 to t = 20 (rebalancing; the
                solid update's mean / max over ranks shows the balance)

A variant is an executable and optional extra overrides, e.g.
  --variant base=/work/wt-base/build/app/cubefsi
  --variant explicit=build/app/cubefsi:fluid.viscous_time_integration=explicit
  --variant cn=build/app/cubefsi
(default: this checkout's build alone). Runs are interleaved: for each round,
each case and rank count, every variant runs once, one after the other, so
that the machine's drift (25 % or more over minutes here) falls on all
variants alike; the table shows the fastest round and every round is in
results.json. Reported: steps, wall seconds, wall seconds per unit of
simulated time, and the stage times (max over ranks) of the run's timing.json
(docs/output.md).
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
from script_support import cubefsi_command, read_run_record, stage_seconds  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CUBEFSI_BUILD", os.path.join(ROOT, "build"))

# name -> case file, overrides, end time
CASES = {
    "S2-128": ("soft_disc_cavity.yaml", ["mesh.cubes=[2,2]", "mesh.cells_per_cube=64"], 8.0),
    "S3-64-nu0.01": ("soft_sphere_cube.yaml", ["mesh.cubes=[2,2,2]", "mesh.cells_per_cube=32"], 2.0),
    "S3-64-nu0.001": ("soft_sphere_cube.yaml",
                      ["mesh.cubes=[2,2,2]", "mesh.cells_per_cube=32", "fluid.viscosity=0.001"], 2.0),
    "cavity-1000": ("cavity2d_re1000.yaml", ["mesh.cubes=[2,2]", "mesh.cells_per_cube=64"], 50.0),
    # Small cubes, so that rebalancing has cubes to move; the whole inward spiral.
    "S2-128-c16-t20": ("soft_disc_cavity.yaml", ["mesh.cubes=[8,8]", "mesh.cells_per_cube=16"], 20.0),
}


def parse_variant(text):
    name, _, rest = text.partition("=")
    exe, _, keys = rest.partition(":")
    if not name or not exe:
        raise SystemExit("--variant: expected NAME=EXE[:key=value,...], got " + text)
    return name, os.path.abspath(exe), [k for k in keys.split(",") if k]


def run(exe, case, overrides, end, ranks, workdir):
    # The command line from script_support, not niced; the wall time around
    # the bare process measured here (script_support.Runner's runs are niced).
    cmd = cubefsi_command(exe, case, workdir, ["output.every_steps=0", "output.every_time=0",
                                               "checkpoint.every_steps=0", "checkpoint.every_time=0",
                                               "checkpoint.every_minutes=0", "monitors.every_steps=1000000",
                                               "time.end=%g" % end] + list(overrides), ranks, nice=None)
    start = time.time()
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    wall = time.time() - start
    if out.returncode != 0:
        return {"error": (out.stdout + out.stderr)[-2000:], "command": " ".join(cmd)}
    try:
        run_record, timing = read_run_record(workdir)
    except RuntimeError as e:  # an executable older than the run record
        return {"error": str(e), "command": " ".join(cmd)}
    steps = run_record["end_step"] - run_record["start_step"]
    t = run_record["end_time"]
    stages, stages_mean = stage_seconds(timing, "seconds_max"), stage_seconds(timing, "seconds_mean")
    for kind, into in (("max", stages), ("mean", stages_mean)):  # the table's last two rows
        into["of these: halo exchange"] = timing["halo_seconds_" + kind]
        into["total run loop"] = timing["loop_seconds_" + kind]
    return {"command": " ".join(cmd), "wall": wall, "steps": steps, "t": t, "per_unit_time": wall / t,
            "stages": stages, "stages_mean": stages_mean, "rebalances": timing["rebalances"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", default=",".join(CASES), help="comma-separated case names")
    ap.add_argument("--ranks", default="1,2", help="comma-separated rank counts")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--variant", action="append", default=[], help="NAME=EXE[:key=value,...]")
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "whole_runs"))
    args = ap.parse_args()
    variants = [parse_variant(v) for v in args.variant] or [("this", os.path.join(BUILD, "app", "cubefsi"), [])]
    names = [n for n in args.only.split(",") if n]
    for n in names:
        if n not in CASES:
            raise SystemExit("unknown case %s; known: %s" % (n, ", ".join(CASES)))
    ranks = [int(r) for r in args.ranks.split(",")]
    os.makedirs(args.out, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for rnd in range(args.rounds):
            for name in names:
                case, overrides, end = CASES[name]
                for np_ in ranks:
                    for vname, exe, extra in variants:
                        r = run(exe, case, overrides + extra, end, np_, os.path.join(tmp, "run"))
                        r.update({"case": name, "ranks": np_, "variant": vname, "round": rnd})
                        results.append(r)
                        status = r.get("error", "").splitlines()[-1:] if "error" in r else \
                            ["%d steps, %.1f s, %.2f s per unit t" % (r["steps"], r["wall"], r["per_unit_time"])]
                        print("round %d  %-14s %d rank(s)  %-10s %s" % (rnd, name, np_, vname, status[0] if status else
                                                                         "failed"), flush=True)
    machine = "%s, %d cores, %s" % (platform.node(), os.cpu_count() or 0, time.strftime("%Y-%m-%d %H:%M"))
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"machine": machine, "runs": results}, f, indent=1)
    lines = ["Machine: " + machine, "",
             "| case | ranks | variant | steps | wall s | s per unit t | Poisson s | viscous s "
             "| solid update s (mean / max over ranks) | rebalances |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name in names:
        for np_ in ranks:
            for vname, _, _ in variants:
                ok = [r for r in results if r["case"] == name and r["ranks"] == np_ and r["variant"] == vname
                      and "error" not in r]
                if not ok:
                    lines.append("| %s | %d | %s | failed | | | | | | |" % (name, np_, vname))
                    continue
                best = min(ok, key=lambda r: r["wall"])
                st = best["stages"]
                solid = "solid update (X, F, sigma, phi)"
                lines.append("| %s | %d | %s | %d | %.1f | %.2f | %.1f | %.1f | %.1f / %.1f | %d |" % (
                    name, np_, vname, best["steps"], best["wall"], best["per_unit_time"],
                    st.get("pressure Poisson", 0.0), st.get("implicit viscous solve", 0.0),
                    best["stages_mean"].get(solid, 0.0), st.get(solid, 0.0), best["rebalances"]))
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0 if all("error" not in r for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
