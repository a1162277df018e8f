#!/usr/bin/python3
"""Turns the validation runs' CSV output (REPORT_DIR, written by
scripts/validate.sh) into REPORT_DIR/validation.md and plots, with the
reference data of DATA_DIR (tests/data)."""
import argparse
import csv
import glob
import os
import re

from script_support import import_or_exit

matplotlib = import_or_exit("matplotlib")
matplotlib.use("Agg")
np = import_or_exit("numpy")
import matplotlib.pyplot as plt  # noqa: E402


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


# ---------------------------------------------------------------- FSI (S2-S5)


def fsi_files(report, pattern, regex):
    """(key, columns) for the readable files matching pattern, key = the int from regex, sorted."""
    found = []
    for path in glob.glob(os.path.join(report, pattern)):
        match = re.fullmatch(regex, os.path.basename(path))
        if match:
            columns = read_columns(path)
            if columns is not None:
                found.append((int(match.group(1)), columns))
    return sorted(found, key=lambda item: item[0])


def read_columns(path):
    """Columns by header name; None for an empty or unreadable file (a run still writing it)."""
    try:
        header, data = read_table(path)
    except (StopIteration, ValueError):
        return None
    if data.size == 0:
        return None
    data = data.reshape(-1, len(header))
    return {name.strip(): data[:, i] for i, name in enumerate(header)}


def save(fig, report, name):
    fig.tight_layout()
    fig.savefig(os.path.join(report, name), dpi=110)
    plt.close(fig)
    return name


def plot_s2(report):
    """Centroid trajectories of every resolution; disc outlines at t = 2, 4, 6, 8."""
    out = []
    runs = fsi_files(report, "s2_centroid_*.csv", r"s2_centroid_(\d+)\.csv")
    if runs:
        fig, axes = plt.subplots(1, 2, figsize=(11, 5))
        for cells, c in runs:
            axes[0].plot(c["x"], c["y"], "-", lw=1, label=f"{cells}$^2$ (t $\\leq$ {c['t'][-1]:g})")
            if "area_change" in c:
                axes[1].plot(c["t"], 100 * c["area_change"], "-", label=f"{cells}$^2$")
        axes[0].plot([0.6], [0.5], "k+", ms=10)
        axes[0].set_xlim(0, 1)
        axes[0].set_ylim(0, 1)
        axes[0].set_aspect("equal")
        axes[0].set_xlabel("$x_c$")
        axes[0].set_ylabel("$y_c$")
        axes[0].set_title("centroid trajectory")
        axes[1].set_xlabel("t")
        axes[1].set_ylabel("clipped area change [%]")
        axes[1].set_title("area change")
        for ax in axes:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        fig.suptitle("S2: soft disc in the lid-driven cavity (Zhao et al. 2008)")
        out.append(save(fig, report, "s2_centroid.png"))
    shapes = {}
    for path in glob.glob(os.path.join(report, "s2_shape_*_t*.csv")):
        match = re.fullmatch(r"s2_shape_(\d+)_t(\d+)\.csv", os.path.basename(path))
        if match:
            columns = read_columns(path)
            if columns is not None:
                shapes.setdefault(int(match.group(2)), []).append((int(match.group(1)), columns))
    if shapes:
        times = [2, 4, 6, 8]
        fig, axes = plt.subplots(2, 2, figsize=(9, 9))
        theta = np.linspace(0, 2 * np.pi, 200)
        for ax, t in zip(axes.flat, times):
            ax.plot(0.6 + 0.2 * np.cos(theta), 0.5 + 0.2 * np.sin(theta), "k:", lw=0.8, label="t = 0")
            for cells, c in sorted(shapes.get(t, []), key=lambda item: item[0]):
                order = np.argsort(c["theta_ref"])
                x = np.append(c["x"][order], c["x"][order][0])
                y = np.append(c["y"][order], c["y"][order][0])
                ax.plot(x, y, "-", lw=1.2, label=f"{cells}$^2$")
            ax.set_xlim(0, 1)
            ax.set_ylim(0, 1)
            ax.set_aspect("equal")
            ax.set_title(f"t = {t}")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="lower left")
        fig.suptitle("S2: disc outlines (outermost particle per reference angle)")
        out.append(save(fig, report, "s2_shapes.png"))
    return out


def plot_s3(report):
    runs = fsi_files(report, "s3_centroid_*.csv", r"s3_centroid_(\d+)\.csv")
    if not runs:
        return []
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for cells, c in runs:
        axes[0].plot(c["x"], c["z"], "-", lw=1, label=f"{cells}$^3$ (t $\\leq$ {c['t'][-1]:g})")
        if "volume_change" in c:
            axes[1].plot(c["t"], 100 * c["volume_change"], "-", label=f"{cells}$^3$")
    axes[0].plot([0.6], [0.5], "k+", ms=10)
    axes[0].set_xlim(0, 1)
    axes[0].set_ylim(0, 1)
    axes[0].set_aspect("equal")
    axes[0].set_xlabel("$x_c$")
    axes[0].set_ylabel("$z_c$")
    axes[0].set_title("centroid path (x, z)")
    axes[1].set_xlabel("t")
    axes[1].set_ylabel("clipped volume change [%]")
    axes[1].set_title("volume change")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("S3: soft sphere in the lid-driven cube")
    return [save(fig, report, "s3_centroid.png")]


def plot_s4(report):
    out = []
    for path in sorted(glob.glob(os.path.join(report, "s4_energy_*.csv"))):
        name = os.path.basename(path)[:-4]
        c = read_columns(path)
        if c is None:
            continue
        fig, ax = plt.subplots(figsize=(7, 5))
        ax.plot(c["t"], c["kinetic"], "-", label="kinetic (cells)")
        if "kinetic_faces" in c:
            ax.plot(c["t"], c["kinetic_faces"], ":", color="C0", label="kinetic (faces, check)")
        ax.plot(c["t"], c["strain"], "-", label="strain")
        ax.plot(c["t"], c["dissipated"], "-", label="dissipated (time integral)")
        ax.plot(c["t"], c["total"], "k-", lw=2, label="total (central-difference dissipation)")
        if "total_scheme" in c:
            ax.plot(c["t"], c["total_scheme"], "k--", lw=1.5, label="total (the scheme's viscous power)")
        e0 = c["total"][0]
        ax.axhspan(0.98 * e0, 1.02 * e0, color="0.85", alpha=0.6, label="$\\pm$2 % of initial")
        ax.set_xlabel("t")
        ax.set_ylabel("energy")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        match = re.fullmatch(r"s4_energy_(\d+)(?:_cfl(.+))?", name)
        label = f"{match.group(1)}$^2$" if match else name
        if match and match.group(2):
            label += f", cfl {match.group(2)}"
        ax.set_title(f"S4: disc in a Taylor-Green vortex, {label}")
        out.append(save(fig, report, f"{name}.png"))
    return out


def plot_s5(report):
    runs = fsi_files(report, "s5_centroid_*.csv", r"s5_centroid_(\d+)\.csv")
    if not runs:
        return []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for cells, c in runs:
        axes[0].plot(c["t"], c["y"], "-", label=f"centroid, {cells} x {2 * cells}")
        if "lowest_y" in c:
            axes[0].plot(c["t"], c["lowest_y"], "--", label=f"lowest particle, {cells} x {2 * cells}")
        axes[1].plot(c["t"], c["vy"], "-", label=f"{cells} x {2 * cells}")
    axes[0].axhline(0.125, color="k", lw=0.8, ls=":", label="y = r (touching)")
    axes[0].set_xlabel("t")
    axes[0].set_ylabel("y")
    axes[0].set_title("height")
    axes[1].set_xlabel("t")
    axes[1].set_ylabel("mean $v_y$")
    axes[1].set_title("settling velocity")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("S5: heavy elastic disc settling")
    return [save(fig, report, "s5_centroid.png")]


def fsi_section(report):
    lines = []
    pngs = plot_s2(report) + plot_s3(report) + plot_s4(report) + plot_s5(report)
    if pngs:
        lines += ["## FSI benchmarks (S2-S5)", ""]
        for png in pngs:
            lines += [f"![{png}]({png})", ""]
    return lines


def summary_rows(path):
    """case, run, quantity, value per row; a quantity may itself contain commas."""
    rows = []
    for row in csv.reader(open(path)):
        if len(row) < 4:
            continue
        rows.append((row[0], row[1], ",".join(row[2:-1]), row[-1]))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("report", metavar="REPORT_DIR", help="the validation runs' output (e.g. report/)")
    parser.add_argument("data_dir", metavar="DATA_DIR", help="the reference data (tests/data)")
    args = parser.parse_args()
    for d in (args.report, args.data_dir):
        if not os.path.isdir(d):
            parser.error(f"'{d}' is not a directory")
    report, data_dir = args.report, args.data_dir
    lines = ["# cubefsi validation report", "", "Produced by `scripts/validate.sh`.", ""]
    summary = os.path.join(report, "summary.csv")
    if os.path.exists(summary):
        lines += ["| case | run | quantity | value |", "|---|---|---|---|"]
        for row in summary_rows(summary):
            case, run, quantity = (cell.replace("|", "\\|") for cell in row[:3])
            lines.append(f"| {case} | {run} | {quantity} | {float(row[3]):.4g} |")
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
    lines += fsi_section(report)
    open(os.path.join(report, "validation.md"), "w").write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
