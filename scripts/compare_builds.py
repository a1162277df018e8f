#!/usr/bin/python3
"""Runs the same short cases with two cubefsi executables at several rank
counts and checks that their monitors.csv are the same in every column but
wall_seconds: the check that a refactoring changed no result.

    scripts/compare_builds.py BASE_EXE NEW_EXE [--ranks 1,2,4] [--work DIR]

The cases cover the solid's paths: the soft disc in the cavity with both
deformation models, two discs drafting with their contact on, the Couette
suspension with rebalancing, 64 spheres with contact and rebalancing every
step, and the heavy disc resting on the floor with cell wall contact,
solid-weighted particle velocities and F left to the extension at the edge.
Exit status 1 when any pair differs (the differing cases are listed).
"""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from script_support import cubefsi_command, read_monitors  # noqa: E402

SPHERES = ("solids=[{name: s, shape: {type: sphere, center: [0, 0, 0], radius: 0.07}, material: "
           "{shear_modulus: 0.1, viscosity: 0.01}, pack: {arrangement: lattice, count: 64, "
           "region: {lo: [0.05, 0.05, 0.05], hi: [0.95, 0.95, 0.95]}}}]")
DISC = ["mesh.cells_per_cube=8", "time.end=0.6", "monitors.every_steps=5"]
# name -> case file, overrides
CASES = {
    "disc": ("soft_disc_cavity.yaml", DISC),
    "disc_velocity_gradient": ("soft_disc_cavity.yaml", DISC + ["solid_model.deformation=velocity_gradient"]),
    "dkt_touching": ("dkt_two_discs.yaml", ["mesh.cells_per_cube=8", "solids.1.shape.center=[0.999,7.03]",
                                            "time.end=0.3", "monitors.every_steps=5"]),
    "suspension": ("suspension_couette.yaml", ["time.end=0.4", "monitors.every_steps=5",
                                               "partition.rebalance_every=3"]),
    "spheres64": ("soft_sphere_cube.yaml", [SPHERES, "contact.range=1.5", "time.end=0.3", "monitors.every_steps=5",
                                            "partition.rebalance_every=1", "partition.rebalance_threshold=0.05"]),
    "heavy_disc_floor": ("heavy_disc_settling.yaml", [
        "mesh.cells_per_cube=16", "solids.0.shape.center=[0.5,0.14]", "time.end=0.5", "monitors.every_steps=5",
        "contact={range: 1, walls: cells}", "solid_model.particle_velocity=solid_face",
        "solid_model.edge_differences=extend", "solid_model.artificial_viscosity=0.1"]),
}


def monitors(exe, case, sets, ranks, directory):
    cmd = cubefsi_command(exe, case, directory, ["output.every_time=0"] + sets, ranks, nice=None)
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        sys.exit("run failed: %s\n%s%s" % (" ".join(cmd), out.stdout[-2000:], out.stderr[-2000:]))
    columns = read_monitors(os.path.join(directory, "monitors.csv"))
    columns.pop("wall_seconds", None)
    return columns


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("base")
    parser.add_argument("new")
    parser.add_argument("--ranks", default="1,2,4")
    parser.add_argument("--work", default=None, help="folder for the runs (default: a temporary one)")
    args = parser.parse_args()
    ranks = [int(r) for r in args.ranks.split(",") if r]
    differing = []
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or tmp
        for name, (case, sets) in CASES.items():
            for np_ in ranks:
                a = monitors(os.path.abspath(args.base), case, sets, np_, os.path.join(work, name, "base%d" % np_))
                b = monitors(os.path.abspath(args.new), case, sets, np_, os.path.join(work, name, "new%d" % np_))
                same = a == b
                print("%-24s %d rank(s): %s (%d columns, %d rows)" % (
                    name, np_, "same" if same else "DIFFERENT", len(a), len(a.get("t", []))))
                if not same:
                    differing.append("%s at %d ranks" % (name, np_))
    if differing:
        sys.exit("monitors differ: " + ", ".join(differing))
    print("monitors the same in every case at every rank count")


if __name__ == "__main__":
    main()
