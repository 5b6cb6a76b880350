#!/usr/bin/env python3
"""The bending moment of a square plate run against Timoshenko and the exact series, and its
convergence under refinement.

usage: check_moments.py FINE_DIR COARSE_DIR PROBE COMPONENT SUPPORT NU QA2 TIMOSHENKO TOLERANCE

FINE_DIR and COARSE_DIR: the same unit-square case (side a = 1, load q, QA2 = q a^2) on two meshes;
SUPPORT simply_supported or clamped, NU Poisson's ratio; COMPONENT xx or yy of the moment.
  1. The "moment" of probe PROBE in FINE_DIR/summary.json (the triangle under the point) is within
     TOLERANCE (relative) of TIMOSHENKO * QA2 (the tabulated coefficient).
  2. Convergence: against the exact moment at the probe point (plate_series.py), the largest error
     over the triangles around the point (within one edge length h of it; at a boundary point the
     triangles with an edge on the boundary there) is smaller on FINE_DIR than on COARSE_DIR.
Both runs must have converged.
"""
import json
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # tiny products; threads only thrash
import h5py  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from check_output import closest_points  # noqa: E402
from plate_series import SquarePlate  # noqa: E402

COMPONENTS = {"xx": 0, "yy": 1}


def read(folder, probe):
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    if not s.get("converged"):
        sys.exit(f"{folder}: the run did not converge: {s.get('message')}")
    p = s["steps"][-1]["probes"].get(probe)
    if p is None or "moment" not in p:
        sys.exit(f"{folder}: no probe {probe!r} with a \"moment\" in the last step")
    with h5py.File(f"{folder}/solution.h5", "r") as f:
        x = f["/geometry/coordinates"][()]
        tri = f["/topology/triangles"][()]
        M = f[f"/steps/{len(f['/steps']) - 1}/moment"][()]
    return p, x, tri, M


def patch(x, tri, point):
    """The triangles around point: within one edge length of it (the nearest triangle's longest
    edge); at a boundary point only those with a boundary edge within that distance."""
    a, b, c = x[tri[:, 0]], x[tri[:, 1]], x[tri[:, 2]]
    _, d2 = closest_points(point, a, b, c)
    t0 = int(np.argmin(d2))
    h = max(np.linalg.norm(x[tri[t0, i]] - x[tri[t0, (i + 1) % 3]]) for i in range(3))
    edges = np.sort(tri[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 3, 2), axis=2)
    keys, inv, count = np.unique(edges.reshape(-1, 2), axis=0, return_inverse=True,
                                 return_counts=True)
    boundary = count[inv.reshape(-1, 3)] == 1  # (nt, 3): edge i of triangle t is on the boundary
    bt, bi = np.nonzero(boundary)
    bx = x[edges[bt, bi]]  # (nb, 2, 3)
    _, db2 = closest_points(point, bx[:, 0], bx[:, 1], bx[:, 1])
    if db2.min() <= (1e-9 * h) ** 2:
        return np.unique(bt[db2 <= h * h]), h, True
    return np.flatnonzero(d2 <= h * h), h, False


def main():
    if len(sys.argv) != 10 or sys.argv[4] not in COMPONENTS:
        sys.exit(__doc__)
    fine, coarse, probe, comp, support = sys.argv[1:6]
    nu, qa2, timoshenko, tol = (float(v) for v in sys.argv[6:10])
    i = COMPONENTS[comp]
    plate = SquarePlate(support, nu)
    ok = True
    errs = []
    for folder in (coarse, fine):
        p, x, tri, M = read(folder, probe)
        point = np.array(p["point"], dtype=float)
        exact = qa2 * plate.moments(point[0] - 0.5, point[1] - 0.5)[i]
        value = p["moment"][i][i]
        sel, h, on_boundary = patch(x, tri, point)
        e = (M[sel, i, i] - exact) / exact
        errs.append(float(np.abs(e).max()))
        print(f"{folder}: {len(tri)} triangles, h {h:.4g}: probe {probe} M_{comp} {value:.6g}; "
              f"Timoshenko {timoshenko * qa2:.6g} ({value / (timoshenko * qa2) - 1:+.2%}), "
              f"exact {exact:.7g} ({value / exact - 1:+.2%}); {len(sel)} "
              f"{'boundary ' if on_boundary else ''}triangles around it: error mean "
              f"{e.mean():+.2%}, largest {errs[-1]:.2%}")
        if folder == fine and not abs(value / (timoshenko * qa2) - 1) <= tol:
            print(f"FAILED: {folder}: M_{comp} at {probe} is off Timoshenko's value by more than "
                  f"{tol:.1%}")
            ok = False
    if not errs[1] < errs[0]:
        print(f"FAILED: M_{comp} around {probe} does not converge: largest error {errs[0]:.2%} "
              f"on {coarse}, {errs[1]:.2%} on {fine}")
        ok = False
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
