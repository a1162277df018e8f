#!/usr/bin/env python3
"""Turns the validation runs' CSV output into report/validation.md and plots.

usage: validation_report.py REPORT_DIR DATA_DIR
"""
import csv
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_table(path):
    rows = [line for line in open(path) if line.strip() and not line.startswith("#")]
    reader = csv.reader(rows)
    header = next(reader)
    data = np.array([[float(x) for x in row] for row in reader])
    return header, data


def plot_cavity(report, data_dir, path):
    match = re.search(r"cavity_re(\d+)_(\d+)\.csv", os.path.basename(path))
    re_number, cells = match.group(1), match.group(2)
    column = 1 if re_number == "100" else 2
    _, computed = read_table(path)
    _, ghia_u = read_table(os.path.join(data_dir, "ghia1982_u_vertical_centreline.csv"))
    _, ghia_v = read_table(os.path.join(data_dir, "ghia1982_v_horizontal_centreline.csv"))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    axes[0].plot(computed[:, 1], computed[:, 0], "-", label=f"cubefsi {cells}$^2$")
    axes[0].plot(ghia_u[:, column], ghia_u[:, 0], "o", mfc="none", label="Ghia et al. 1982")
    axes[0].set_xlabel("u(x = 0.5, y)")
    axes[0].set_ylabel("y")
    axes[1].plot(computed[:, 0], computed[:, 2], "-", label=f"cubefsi {cells}$^2$")
    axes[1].plot(ghia_v[:, 0], ghia_v[:, column], "o", mfc="none", label="Ghia et al. 1982")
    axes[1].set_xlabel("x")
    axes[1].set_ylabel("v(x, y = 0.5)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(f"Lid-driven cavity, Re = {re_number}, {cells}$^2$ cells")
    fig.tight_layout()
    out = os.path.join(report, f"cavity_re{re_number}_{cells}.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return os.path.basename(out)


def main():
    report, data_dir = sys.argv[1], sys.argv[2]
    lines = ["# cubefsi validation report", "", "Produced by `scripts/validate.sh`.", ""]
    summary = os.path.join(report, "summary.csv")
    if os.path.exists(summary):
        lines += ["| case | run | quantity | value |", "|---|---|---|---|"]
        for row in csv.reader(open(summary)):
            lines.append(f"| {row[0]} | {row[1]} | {row[2]} | {float(row[3]):.4g} |")
        lines.append("")
    for log in sorted(glob.glob(os.path.join(report, "*.log"))):
        wanted = [l.strip() for l in open(log) if "error" in l.lower() and "order" in l.lower()]
        if wanted:
            lines.append(f"**{os.path.basename(log)[:-4]}**:")
            lines += ["", "```"] + wanted + ["```", ""]
    for path in sorted(glob.glob(os.path.join(report, "cavity_re*_*.csv"))):
        png = plot_cavity(report, data_dir, path)
        lines.append(f"![{png}]({png})")
        lines.append("")
    open(os.path.join(report, "validation.md"), "w").write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
