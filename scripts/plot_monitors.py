#!/usr/bin/env python3
"""Plots a run's monitors.csv: the solid centroids' paths (if any) and the
kinetic energy, into monitors.png next to it.

usage: plot_monitors.py OUTPUT_DIR/monitors.csv
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    path = sys.argv[1]
    header = open(path).readline().strip().split(",")
    data = np.atleast_2d(np.loadtxt(path, delimiter=",", skiprows=1))
    col = {name: data[:, i] for i, name in enumerate(header)}
    bodies = sorted({h[: -len("_centroid_x")] for h in header if h.endswith("_centroid_x")})
    fig, axes = plt.subplots(1, 2 if bodies else 1, figsize=(11 if bodies else 6, 5))
    axes = np.atleast_1d(axes)
    if bodies:
        ax = axes[0]
        for b in bodies:
            ax.plot(col[b + "_centroid_x"], col[b + "_centroid_y"], "-", label=f"{b} centroid")
            ax.plot(col[b + "_centroid_x"][:1], col[b + "_centroid_y"][:1], "o", color="k")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
        ax.legend()
        ax.set_title(f"solid centroid path, t = 0 .. {col['t'][-1]:.3g}")
    ax = axes[-1]
    ax.plot(col["t"], col["kinetic_energy"], label="kinetic energy")
    if "detF_min" in col:
        ax2 = ax.twinx()
        ax2.plot(col["t"], col["detF_p01"], "--", color="C1", label="det F 1st percentile")
        ax2.plot(col["t"], col["detF_p99"], "--", color="C2", label="det F 99th percentile")
        ax2.set_ylabel("det F")
        ax2.legend(loc="lower right")
    ax.set_xlabel("t")
    ax.set_ylabel("kinetic energy")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    out = os.path.join(os.path.dirname(os.path.abspath(path)), "monitors.png")
    fig.savefig(out, dpi=110)
    print(f"plot written to {out}")


if __name__ == "__main__":
    main()
