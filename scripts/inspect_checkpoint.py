#!/usr/bin/env python3
"""Summary of a cubefsi checkpoint, like h5ls with meaning:
   scripts/inspect_checkpoint.py output/soft_disc_cavity/checkpoints/checkpoint_000001000.h5 [--case]
prints step, time, the case name, the rank count and version that wrote it,
the mesh and every data set with its shape; --case prints the case YAML."""
import sys

import h5py


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    with h5py.File(sys.argv[1], "r") as f:
        a = f.attrs
        def text(v):
            return v.decode() if isinstance(v, bytes) else str(v)
        if "--case" in sys.argv[2:]:
            print(text(a["case_yaml"]))
            return
        dim = int(a["dimension"][0])
        cubes = "x".join(str(c) for c in a["cubes"][:dim])
        print(f"checkpoint      {sys.argv[1]}")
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
