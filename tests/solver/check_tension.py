#!/usr/bin/env python3
"""The membrane force of tests/solver/cases/tension.yaml against the exact uniform state.

usage: check_tension.py OUTPUT_DIR E NU T PX PY MEMBRANE [TOL]

A square of side 1 under dead tractions PX (per rest length, along x, on x = 1) and PY (along y,
on y = 1), x held on x = 0, y on y = 0. MEMBRANE stvk: plane-stress St. Venant-Kirchhoff, the
stretches l1, l2 solve t l_i S_ii = P_i with S = E/(1-nu^2) [G11 + nu G22, G22 + nu G11],
G_ii = (l_i^2 - 1)/2, and the Cauchy membrane force (per deformed length) is
N = diag(PX / l2, PY / l1). MEMBRANE linear: t S_ii = P_i with the small strains, and N = t S =
diag(PX, PY) (the small-strain membrane's force per rest length; there is no rotation). Every
triangle's membrane_force, the probes' and the displacement field u = ((l1-1) x, (l2-1) y, 0)
must match to TOL (default 1e-10) relative; the moment must vanish (1e-10 of |N| times the
thickness).
"""
import json
import sys

import h5py
import numpy as np


def stretches(E, nu, t, px, py, membrane):
    C = E / (1 - nu * nu)
    if membrane == "linear":
        # t C [e1 + nu e2, e2 + nu e1] = [px, py]
        e = np.linalg.solve(t * C * np.array([[1, nu], [nu, 1]]), [px, py])
        return 1 + e[0], 1 + e[1]
    l = np.array([1.0, 1.0])
    for _ in range(50):  # Newton on r(l) = t l_i S_ii(l) - P_i
        G = 0.5 * (l * l - 1)
        S = C * np.array([G[0] + nu * G[1], G[1] + nu * G[0]])
        r = t * l * S - np.array([px, py])
        dS = C * np.array([[l[0], nu * l[1]], [nu * l[0], l[1]]])
        J = t * (np.diag(S) + l[:, None] * dS)
        dl = np.linalg.solve(J, -r)
        l = l + dl
        if np.abs(dl).max() < 1e-16:
            break
    return l[0], l[1]


def main():
    if len(sys.argv) not in (8, 9):
        sys.exit(__doc__)
    folder = sys.argv[1]
    E, nu, t, px, py = (float(a) for a in sys.argv[2:7])
    membrane = sys.argv[7]
    tol = float(sys.argv[8]) if len(sys.argv) == 9 else 1e-10
    l1, l2 = stretches(E, nu, t, px, py, membrane)
    want = np.zeros((3, 3))
    want[0, 0], want[1, 1] = (px / l2, py / l1) if membrane == "stvk" else (px, py)
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    if not s["converged"]:
        sys.exit(f"{folder}: the run did not converge: {s['message']}")
    with h5py.File(f"{folder}/solution.h5", "r") as f:
        x = f["/geometry/coordinates"][()]
        k = str(len(f["/steps"]) - 1)
        u = f[f"/steps/{k}/displacement"][()]
        N = f[f"/steps/{k}/membrane_force"][()]
        M = f[f"/steps/{k}/moment"][()]
    scale = np.abs(want).max()
    errs = {
        "membrane_force": np.abs(N - want).max() / scale,
        "displacement": np.abs(u - np.c_[(l1 - 1) * x[:, 0], (l2 - 1) * x[:, 1],
                                         0 * x[:, 0]]).max() / max(l1 - 1, l2 - 1),
        "moment": np.abs(M).max() / (scale * t),
    }
    for name, p in s["steps"][-1]["probes"].items():
        errs[f"probe {name} membrane_force"] = np.abs(np.array(p["membrane_force"]) -
                                                      want).max() / scale
    print(f"{folder}: {membrane} membrane, stretches {l1:.12g}, {l2:.12g}; exact N = "
          f"diag({want[0, 0]:.12g}, {want[1, 1]:.12g}); computed N[0] = "
          f"diag({N[0, 0, 0]:.12g}, {N[0, 1, 1]:.12g}), {len(N)} triangles")
    bad = []
    for name, e in errs.items():
        print(f"  {name}: relative error {e:.3g} (tolerance {tol:g})")
        if not e <= tol:
            bad.append(name)
    if bad:
        sys.exit(f"{folder}: not exact: {', '.join(bad)}")


if __name__ == "__main__":
    main()
