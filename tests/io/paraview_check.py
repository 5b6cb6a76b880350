"""Run with ParaView's pvbatch: open DIR/solution.xdmf with Xdmf3ReaderS (the reader ParaView's
GUI uses for .xdmf) and check that it sees what solution.h5 holds: the time values, the points,
the triangles and the displacement of every step (exactly).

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

reader = Xdmf3ReaderS(FileName=[os.path.join(folder, "solution.xdmf")])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues) if steps else []
errors = []
if times != [t for t, _ in steps]:
    errors.append(f"time values {times} != load factors {[t for t, _ in steps]}")


def fetch(t):
    reader.UpdatePipeline(t)
    d = sm.Fetch(reader)
    if d.IsA("vtkMultiBlockDataSet"):
        d = d.GetBlock(0)
    return dsa.WrapDataObject(d)


for t, u in steps or [(0.0, None)]:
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
if errors:
    print("paraview_check.py: FAILED: " + "; ".join(errors), file=sys.stderr)
    sys.exit(1)
print(f"paraview_check.py: Xdmf3ReaderS reads {folder}/solution.xdmf: {len(x)} points, "
      f"{len(tri)} triangles, {len(steps)} time steps, arrays identical to solution.h5")
