#!/usr/bin/python3
"""Effectivity of thinshell's error estimate: the estimate over the true error of the resultants.

usage:
  tools/effectivity.py RUN_DIR --E E --nu NU --t T (--exact CASE --q Q [--a A] | --reference DIR
                       [--param plane|cylinder_y])

RUN_DIR holds a run's solution.h5 and summary.json (its last step). The true error is the energy
norm of the exact minus the computed (per-triangle) membrane force and moment,
  ||e||^2 = sum_T int_T e . C e dA
(C the isotropic compliance of the section: the metric thinshell's estimate uses,
src/assembly/recovery.cpp), by the three-edge-midpoint rule on each triangle. The exact field:
  --exact ss_square   Navier's series for the simply supported square of side A under pressure Q
                      (terms to m, n = 199, computed here)
  --exact ss_disk     the simply supported disk of radius A (closed form)
  --exact clamped_disk the clamped disk of radius A (closed form)
  --reference DIR     a finer run's recovered nodal fields (moment_nodal, membrane_force_nodal),
                      interpolated linearly in the parameter plane (--param plane: (x, y);
                      cylinder_y: (angle about the y axis, y)), for cases without a closed form.
Prints the estimate, the true error and their ratio (one line, also as JSON with --json); with
--min/--max, exits 1 when the ratio falls outside them.
"""
import argparse
import json
import math
import sys

import h5py
import numpy as np


def load(run):
    f = h5py.File(run + "/solution.h5", "r")
    steps = sorted(f["steps"].keys(), key=int)
    s = f["steps"][steps[-1]]
    x = f["geometry/coordinates"][()]
    tri = f["topology/triangles"][()]
    out = {"x": x, "tri": tri}
    for k in ("moment", "membrane_force", "moment_nodal", "membrane_force_nodal", "error_estimate"):
        if k in s:
            out[k] = s[k][()].reshape(len(s[k][()]), -1)
    summ = json.load(open(run + "/summary.json"))
    out["estimate"] = summ["steps"][-1]["error_estimate"]["total"]
    return out


def density(e, inv, c):
    """e : C e of tangent 3 x 3 tensors e (n x 9) for an isotropic compliance."""
    ee = np.einsum("ij,ij->i", e, e)
    tr = e[:, 0] + e[:, 4] + e[:, 8]
    return inv * (ee - c * tr * tr)


def exact_moment(kind, p, q, a, nu):
    """The exact moment tensors (n x 9) at points p (n x 3), sagging positive."""
    n = len(p)
    M = np.zeros((n, 9))
    if kind == "ss_square":
        x, y = p[:, 0] / a, p[:, 1] / a
        wxx = np.zeros(n); wyy = np.zeros(n); wxy = np.zeros(n)
        for m in range(1, 200, 2):
            for k in range(1, 200, 2):
                c = 16 * q * a**4 / (math.pi**6 * m * k * (m * m + k * k) ** 2)  # times 1/D
                sm, sk = np.sin(m * math.pi * x), np.sin(k * math.pi * y)
                cm, ck = np.cos(m * math.pi * x), np.cos(k * math.pi * y)
                wxx -= c * (m * math.pi / a) ** 2 * sm * sk
                wyy -= c * (k * math.pi / a) ** 2 * sm * sk
                wxy += c * (m * math.pi / a) * (k * math.pi / a) * cm * ck
        # D w (D cancels): M = -D[(1 - nu) grad grad w + nu lap w I]
        M[:, 0] = -(wxx + nu * wyy)
        M[:, 4] = -(wyy + nu * wxx)
        M[:, 1] = M[:, 3] = -(1 - nu) * wxy
        return M
    r2 = p[:, 0] ** 2 + p[:, 1] ** 2
    r = np.sqrt(r2)
    if kind == "ss_disk":
        Mr = q / 16 * (3 + nu) * (a * a - r2)
        Mt = q / 16 * ((3 + nu) * a * a - (1 + 3 * nu) * r2)
    elif kind == "clamped_disk":
        Mr = q / 16 * ((1 + nu) * a * a - (3 + nu) * r2)
        Mt = q / 16 * ((1 + nu) * a * a - (1 + 3 * nu) * r2)
    else:
        sys.exit(f"effectivity.py: error: unknown --exact {kind}")
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(r > 0, p[:, 0] / r, 1.0)
        s = np.where(r > 0, p[:, 1] / r, 0.0)
    M[:, 0] = Mr * c * c + Mt * s * s
    M[:, 4] = Mr * s * s + Mt * c * c
    M[:, 1] = M[:, 3] = (Mr - Mt) * c * s
    return M


def param(p, kind):
    if kind == "plane":
        return p[:, :2]
    if kind == "cylinder_y":
        return np.column_stack([25.0 * np.arctan2(p[:, 0], p[:, 2]), p[:, 1]])
    sys.exit(f"effectivity.py: error: unknown --param {kind}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--E", type=float, required=True)
    ap.add_argument("--nu", type=float, required=True)
    ap.add_argument("--t", type=float, required=True)
    ap.add_argument("--exact")
    ap.add_argument("--q", type=float, default=1.0)
    ap.add_argument("--a", type=float, default=1.0)
    ap.add_argument("--reference")
    ap.add_argument("--param", default="plane")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--min", type=float, help="fail (exit 1) below this effectivity")
    ap.add_argument("--max", type=float, help="fail (exit 1) above this effectivity")
    a = ap.parse_args()
    run = load(a.run)
    x, tri = run["x"], run["tri"]
    P = [x[tri[:, k]] for k in range(3)]
    area = 0.5 * np.linalg.norm(np.cross(P[1] - P[0], P[2] - P[0]), axis=1)
    mids = [0.5 * (P[k] + P[(k + 1) % 3]) for k in range(3)]
    D = a.E * a.t**3 / (12 * (1 - a.nu**2))
    A = a.E * a.t / (1 - a.nu**2)
    c = a.nu / (1 + a.nu)
    Mh, Nh = run["moment"], run["membrane_force"]
    err2 = np.zeros(len(tri))
    if a.exact:
        for m in mids:
            err2 += area / 3 * density(exact_moment(a.exact, m, a.q, a.a, a.nu) - Mh, 1 / (D * (1 - a.nu)), c)
            err2 += area / 3 * density(Nh, 1 / (A * (1 - a.nu)), c)  # exact N = 0 (plates)
    else:
        from scipy.interpolate import LinearNDInterpolator
        ref = load(a.reference)
        xr = param(ref["x"], a.param)
        iM = LinearNDInterpolator(xr, ref["moment_nodal"])
        iN = LinearNDInterpolator(xr, ref["membrane_force_nodal"])
        for m in mids:
            u = param(m, a.param)
            err2 += area / 3 * density(iM(u) - Mh, 1 / (D * (1 - a.nu)), c)
            err2 += area / 3 * density(iN(u) - Nh, 1 / (A * (1 - a.nu)), c)
    true = math.sqrt(np.nansum(err2))
    est = run["estimate"]
    res = {"estimate": est, "true_error": true, "effectivity": est / true if true > 0 else float("nan")}
    if a.json:
        print(json.dumps(res))
    else:
        print(f"estimate {est:.4e}  true error {true:.4e}  effectivity {res['effectivity']:.3f}")
    eff = res["effectivity"]
    if (a.min is not None and not eff >= a.min) or (a.max is not None and not eff <= a.max):
        sys.exit(f"effectivity.py: error: effectivity {eff:.3f} outside [{a.min}, {a.max}]")


if __name__ == "__main__":
    main()
