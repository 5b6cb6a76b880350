"""Run with ParaView's pvbatch: open DIR/solution.xdmf with Xdmf3ReaderS (the reader ParaView's
GUI uses for .xdmf) and check that it sees what solution.h5 holds: the time values, the points,
the triangles, the displacement of every step and every other dataset of the step as a point or
cell array (n, n x 3 or n x 3 x 3 values as 1, 3 or 9 components), exactly.

    pvbatch paraview_check.py DIR
"""
import os
import sys

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview.simple import Xdmf3ReaderS
from vtk.numpy_interface import dataset_adapter as dsa

folder = sys.argv[1]
with h5py.File(os.path.join(folder, "solution.h5"), "r") as f:
    x = f["/geometry/coordinates"][()]
    tri = f["/topology/triangles"][()]
    steps = [(float(f["/steps"][str(k)].attrs["load_factor"]), f["/steps"][str(k)]["displacement"][()])
             for k in range(len(f["/steps"]))]
    # The other datasets of each step (edge_rotation has no cells on this grid: it is shown as
    # triangle_edge_rotation).
    extra = [{n: f["/steps"][str(k)][n][()] for n in f["/steps"][str(k)]
              if n not in ("displacement", "edge_rotation")} for k in range(len(f["/steps"]))]

reader = Xdmf3ReaderS(FileName=[os.path.join(folder, "solution.xdmf")])
reader.UpdatePipelineInformation()
tv = reader.TimestepValues  # a float, not a list, when there is one time step
times = ([float(tv)] if isinstance(tv, (int, float)) else list(tv)) if steps else []
errors = []
if times != [t for t, _ in steps]:
    errors.append(f"time values {times} != load factors {[t for t, _ in steps]}")


def fetch(t):
    reader.UpdatePipeline(t)
    d = sm.Fetch(reader)
    if d.IsA("vtkMultiBlockDataSet"):
        d = d.GetBlock(0)
    return dsa.WrapDataObject(d)


nfields = 0
for k, (t, u) in enumerate(steps or [(0.0, None)]):
    d = fetch(t)
    pts = np.asarray(d.Points)
    conn = np.asarray(d.Cells).reshape(-1, 4)  # VTK legacy cell array: 3, i, j, k
    if not np.array_equal(pts, x):
        errors.append(f"t={t}: points differ from /geometry/coordinates")
    if not (np.all(conn[:, 0] == 3) and np.array_equal(conn[:, 1:], tri)):
        errors.append(f"t={t}: cells differ from /topology/triangles")
    if u is not None:
        if "displacement" not in d.PointData.keys():
            errors.append(f"t={t}: no point array 'displacement'")
        elif not np.array_equal(np.asarray(d.PointData["displacement"]), u):
            errors.append(f"t={t}: displacement differs from solution.h5")
        for name, want in extra[k].items():
            data = d.CellData if len(want) == len(tri) else d.PointData
            if name not in data.keys():
                errors.append(f"t={t}: no cell or point array {name!r}")
                continue
            got = np.asarray(data[name])
            if not np.array_equal(got.reshape(want.shape), want):
                errors.append(f"t={t}: {name} differs from solution.h5 (shape {got.shape})")
            nfields += 1
if errors:
    print("paraview_check.py: FAILED: " + "; ".join(errors), file=sys.stderr)
    sys.exit(1)
print(f"paraview_check.py: Xdmf3ReaderS reads {folder}/solution.xdmf: {len(x)} points, "
      f"{len(tri)} triangles, {len(steps)} time steps, {nfields} field arrays, arrays identical to "
      "solution.h5")
