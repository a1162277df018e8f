#!/usr/bin/python3
"""Plots a run's monitors.csv: the solid centroids' paths (if any) and the
kinetic energy (with the det F percentiles of a solid), into monitors.png
next to it."""
import argparse
import os

from script_support import import_or_exit


def read_monitors(parser, np, path):
    """Header names and columns of a cubefsi monitors.csv; parser.error (exit 2) otherwise."""
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
        if header[:2] != ["t", "step"] or "kinetic_energy" not in header:
            parser.error(f"'{path}' is not a cubefsi monitors.csv (its first line should start with "
                         f"'t,step,' and name kinetic_energy)")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        parser.error(f"cannot read '{path}' as a monitors.csv: {e}")
    if data.shape[0] == 0:
        parser.error(f"'{path}' has no rows yet (the run has not written a monitor row)")
    if data.shape[1] != len(header):
        parser.error(f"'{path}': {data.shape[1]} values per row but {len(header)} column names")
    return header, {name: data[:, i] for i, name in enumerate(header)}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("monitors", metavar="OUTPUT_DIR/monitors.csv", help="the monitors file of a run")
    args = parser.parse_args()
    path = args.monitors
    if not os.path.isfile(path):
        parser.error(f"'{path}' does not exist" if not os.path.exists(path) else f"'{path}' is not a file")
    # Imported only now: --help and a wrong argument answer at once.
    np = import_or_exit("numpy")
    matplotlib = import_or_exit("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    header, col = read_monitors(parser, np, path)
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
    try:
        fig.savefig(out, dpi=110)
    except OSError as e:
        parser.exit(2, f"{parser.prog}: error: cannot write '{out}': {e.strerror}\n")
    print(f"plot written to {out}")


if __name__ == "__main__":
    main()
