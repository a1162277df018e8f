#!/usr/bin/python3
"""Summary of a cubefsi checkpoint, like h5ls with meaning: step, time, the
case name, the rank count and version that wrote it, the mesh and every data
set with its shape; --case prints the case YAML instead."""
import argparse
import os

from script_support import import_or_exit

# Attributes every cubefsi checkpoint has (docs/checkpoint-format.md).
REQUIRED = ("format_version", "cubefsi_version", "case_name", "case_yaml", "step", "time", "ranks",
            "dimension", "cubes", "cells_per_cube", "ghost_width", "num_bodies")


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("checkpoint", metavar="CHECKPOINT.h5",
                        help="e.g. output/soft_disc_cavity/checkpoints/checkpoint_000001000.h5")
    parser.add_argument("--case", action="store_true", help="print the case YAML the run used")
    args = parser.parse_args()
    path = args.checkpoint
    if not os.path.exists(path):
        parser.error(f"'{path}' does not exist")
    h5py = import_or_exit("h5py")  # only now: --help and a wrong argument answer at once
    try:
        f = h5py.File(path, "r")
    except OSError:
        parser.error(f"'{path}' is not an HDF5 file (or is truncated)")
    with f:
        a = f.attrs
        missing = [name for name in REQUIRED if name not in a]
        if missing or "fields" not in f or "particles" not in f:
            parser.error(f"'{path}' is HDF5 but not a cubefsi checkpoint (it lacks "
                         f"{', '.join(missing) if missing else 'the fields/ or particles/ group'})")
        if args.case:
            print(text(a["case_yaml"]))
            return
        dim = int(a["dimension"][0])
        cubes = "x".join(str(c) for c in a["cubes"][:dim])
        print(f"checkpoint      {path}")
        print(f"format          {int(a['format_version'][0])}, written by cubefsi {text(a['cubefsi_version'])} "
              f"on {int(a['ranks'][0])} ranks")
        print(f"case            {text(a['case_name'])}")
        print(f"step, time      {int(a['step'][0])}, {float(a['time'][0]):.10g}")
        print(f"mesh            {dim}D, {cubes} cubes of {int(a['cells_per_cube'][0])} cells, "
              f"ghost width {int(a['ghost_width'][0])}, solid bodies {int(a['num_bodies'][0])}")
        for group in ("fields", "particles"):
            for name, d in f[group].items():
                print(f"  /{group}/{name:20s} {str(d.shape):18s} {d.dtype}")


if __name__ == "__main__":
    main()
