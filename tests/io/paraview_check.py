"""Opens a cubefsi output folder in ParaView (run by pvpython) with each of
ParaView's XDMF readers and checks what a user would see: the fields and the
particles in the same plane and bounds, particle cells present, every array's
name, components and values (compared with the HDF5 files), the time steps.
Renders volume_fraction with the particles over it into a PNG.

  pvpython paraview_check.py OUTPUT_DIR DIMENSION LO HI PNG
    LO, HI: the domain corners, comma separated ("0,0" or "0,0,0")
Exit status 0 when everything holds; a line per failure otherwise.
"""
import csv
import os
import sys

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview.simple import (ColorBy, GetActiveViewOrCreate, Render, SaveScreenshot, Show, Slice,
                             Xdmf3ReaderS, Xdmf3ReaderT, XDMFReader)

out, dim, lo, hi, png = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
lo = [float(v) for v in lo.split(",")] + [0.0] * (3 - dim)
hi = [float(v) for v in hi.split(",")] + [0.0] * (3 - dim)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


READERS = {
    "XDMF (legacy)": lambda f: XDMFReader(FileNames=[f]),
    "Xdmf3ReaderS": lambda f: Xdmf3ReaderS(FileName=[f]),
    "Xdmf3ReaderT": lambda f: Xdmf3ReaderT(FileName=[f]),
}

with open(os.path.join(out, "snapshots.csv")) as f:
    series = [(int(r["step"]), float(r["time"])) for r in csv.DictReader(f)]
check(len(series) >= 2, "at least two snapshots")
step, time = series[-1]
snapshot = h5py.File(os.path.join(out, "snapshots", "snapshot_%09d.h5" % step), "r")
cells_h5 = snapshot["cells"]
parts_h5 = snapshot["particles"]
n_particles = parts_h5["x"].shape[0]
shape = cells_h5["pressure"].shape  # [z][y][x] (3D) or [y][x] (2D)
nx, ny = shape[-1], shape[-2]
nz = shape[0] if dim == 3 else 1
h = (hi[0] - lo[0]) / nx

EXPECTED_CELL_ARRAYS = {"velocity": 3, "pressure": 1, "volume_fraction": 1}
EXPECTED_POINT_ARRAYS = {"reference_map": 3, "det_F": 1, "sigma": 9, "body": 1, "id": 1}


def fetch(reader, t):
    reader.UpdatePipeline(t)
    data = sm.Fetch(reader)
    while data.IsA("vtkCompositeDataSet"):
        data = data.GetBlock(0)
    return data


def close(a, b, tol=1e-12):
    return abs(a - b) <= tol * max(1.0, abs(b))


for name, make in READERS.items():
    fields = make(os.path.join(out, "fields.xmf"))
    particles = make(os.path.join(out, "particles.xmf"))
    for what, reader in (("fields", fields), ("particles", particles)):
        times = list(reader.TimestepValues)
        check(len(times) == len(series) and all(close(a, b[1]) for a, b in zip(times, series)),
              f"{name} {what}: time steps {times} are the snapshots' {[t for _, t in series]}")
    grid = fetch(fields, time)
    cloud = fetch(particles, time)
    gb, pb = grid.GetBounds(), cloud.GetBounds()
    for a in range(dim):
        check(close(gb[2 * a], lo[a]) and close(gb[2 * a + 1], hi[a]),
              f"{name}: fields bounds along axis {a} are {gb[2 * a]}..{gb[2 * a + 1]}, the domain's {lo[a]}..{hi[a]}")
        check(gb[2 * a] <= pb[2 * a] and pb[2 * a + 1] <= gb[2 * a + 1],
              f"{name}: particles along axis {a} ({pb[2 * a]}..{pb[2 * a + 1]}) lie inside the fields' bounds")
    if dim == 2:
        # One layer of cells under the particles' plane z = 0.
        check(close(gb[5], 0.0) and close(gb[4], -h), f"{name}: 2D fields span z = -h..0, got {gb[4]}..{gb[5]}")
        check(pb[4] == 0.0 and pb[5] == 0.0, f"{name}: 2D particles lie in z = 0, got {pb[4]}..{pb[5]}")
    check(grid.GetNumberOfCells() == nx * ny * nz, f"{name}: {grid.GetNumberOfCells()} cells, expected {nx * ny * nz}")
    check(cloud.GetNumberOfPoints() == n_particles, f"{name}: {cloud.GetNumberOfPoints()} particles, expected {n_particles}")
    check(cloud.GetNumberOfCells() == n_particles,
          f"{name}: {cloud.GetNumberOfCells()} particle cells (nothing drawn without them), expected {n_particles}")

    cd = grid.GetCellData()
    for array, comps in EXPECTED_CELL_ARRAYS.items():
        a = cd.GetArray(array)
        check(a is not None and a.GetNumberOfComponents() == comps, f"{name}: cell array {array} with {comps} components")
    # A few cells: VTK's cell id runs x fastest, like the HDF5 [z][y][x] layout.
    for (i, j, k) in [(0, 0, 0), (nx - 1, ny // 2, nz - 1), (nx // 3, ny - 1, nz // 2)]:
        cell = i + nx * (j + ny * k)
        centre = [0.0, 0.0, 0.0]
        c = grid.GetCell(cell)
        bounds = c.GetBounds()
        centre = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2]
        check(close(centre[0], lo[0] + (i + 0.5) * h, 1e-9) and close(centre[1], lo[1] + (j + 0.5) * h, 1e-9),
              f"{name}: cell ({i},{j},{k}) centred at {centre}")
        index = (k, j, i) if dim == 3 else (j, i)
        for array in ("pressure", "volume_fraction"):
            got = cd.GetArray(array).GetValue(cell)
            check(close(got, float(cells_h5[array][index])), f"{name}: {array} at cell ({i},{j},{k}) = {got}")
        vel = cd.GetArray("velocity")
        for comp in range(3):
            got = vel.GetComponent(cell, comp)
            check(close(got, float(cells_h5["velocity"][index][comp])), f"{name}: velocity[{comp}] at ({i},{j},{k})")

    pd = cloud.GetPointData()
    for array, comps in EXPECTED_POINT_ARRAYS.items():
        a = pd.GetArray(array)
        check(a is not None and a.GetNumberOfComponents() == comps,
              f"{name}: particle array {array} with {comps} components")
    sigma = pd.GetArray("sigma")
    ids = pd.GetArray("id")
    rows = {int(v): r for r, v in enumerate(parts_h5["id"][:])}
    stressed = int(np.argmax(np.abs(parts_h5["sigma"][:]).sum(axis=1)))
    for p in sorted({0, n_particles // 2, n_particles - 1, stressed}):
        row = rows[int(ids.GetValue(p))]
        tensor = parts_h5["sigma"][row]
        for slot in range(9):
            check(close(sigma.GetComponent(p, slot), float(tensor[slot])),
                  f"{name}: sigma slot {slot} of particle id {int(ids.GetValue(p))}")
        # The slots are the row-major tensor: xy and yx agree, xx and yy differ in general.
        check(close(sigma.GetComponent(p, 1), sigma.GetComponent(p, 3)), f"{name}: sigma is symmetric (xy = yx)")
        x = cloud.GetPoint(p)
        for a in range(3):
            check(close(x[a], float(parts_h5["x"][row][a])), f"{name}: position of particle id {int(ids.GetValue(p))}")
    check(float(np.abs(parts_h5["sigma"][:, 1]).max()) > 0.0, "the run has shear stress on the particles (a real test)")

# The picture a user makes first: volume fraction with the particles on top.
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [800, int(800 * (hi[1] - lo[1]) / (hi[0] - lo[0]))]
fields = Xdmf3ReaderS(FileName=[os.path.join(out, "fields.xmf")])
particles = Xdmf3ReaderS(FileName=[os.path.join(out, "particles.xmf")])
view.ViewTime = time
if dim == 3:  # the mid-plane z = const through the volume
    fields = Slice(Input=fields)
    fields.SliceType.Origin = [(lo[a] + hi[a]) / 2 for a in range(3)]
    fields.SliceType.Normal = [0.0, 0.0, 1.0]
shown = Show(fields, view)
shown.SetRepresentationType("Surface")  # ParaView shows structured 3D data as an outline
ColorBy(shown, ("CELLS", "volume_fraction"))
dots = Show(particles, view)
dots.SetRepresentationType("Points")
dots.PointSize = 2
dots.AmbientColor = dots.DiffuseColor = [1.0, 1.0, 1.0]
ColorBy(dots, None)
view.ResetCamera()
Render(view)
SaveScreenshot(png, view)
check(os.path.getsize(png) > 1000, f"rendered {png}")

print(f"paraview_check: {out}: {len(failures)} failure(s)", flush=True)
# Leave without ParaView's own teardown: under Xvfb it can abort on a GLX
# context error after everything above is done, which says nothing of the data.
sys.stderr.flush()
os._exit(1 if failures else 0)
