#!/usr/bin/python3
"""Check the recovered moments of a run of tests/recovery/clamped_edges.yaml or ss_edges.yaml.

usage: check_recovery.py DIR clamped|ss --edge-tol T --center-tol T [--compare DIR2 --rtol R]

The exact moments come from the series of tests/solver/plate_series.py, computed here (nu = 0.3:
-0.0513337 q a^2 at the middle of a clamped edge, 0.0229051 at the clamped center, 0.0478864 at
the simply supported center).
clamped: at every edge probe (bottom, left, top, right, on a vertex and off one) the recovered
  normal moment M_nn (summary.json probes' "moment_nodal": M_yy on y = 0, 1; M_xx on x = 0, 1)
  within --edge-tol of the series' value at the probe's point, and the center's M_xx within
  --center-tol.
ss: the center's recovered M_xx within --center-tol of the series, and no worse than the
  triangle's own value.
--compare DIR2: the same run on other ranks: every probe's recovered values equal to --rtol.
Prints each value and its error; exit 1 with the failures.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "solver"))
from plate_series import SquarePlate  # noqa: E402

Q, NU = 1e-4, 0.3


def probes(d):
    s = json.load(open(d + "/summary.json"))
    return s["steps"][-1]["probes"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("case", choices=["clamped", "ss"])
    ap.add_argument("--edge-tol", type=float, default=0.01)
    ap.add_argument("--center-tol", type=float, default=1e-3)
    ap.add_argument("--compare")
    ap.add_argument("--rtol", type=float, default=1e-10)
    a = ap.parse_args()
    p = probes(a.dir)
    bad = []

    def exact(plate, name, comp):
        x, y = p[name]["point"][0] - 0.5, p[name]["point"][1] - 0.5
        mx, my = plate.moments(x, y)
        return Q * (mx if comp == "xx" else my)

    def check(name, comp, ref, tol, raw_too=False):
        i = {"xx": (0, 0), "yy": (1, 1)}[comp]
        v = p[name]["moment_nodal"][i[0]][i[1]]
        raw = p[name]["moment"][i[0]][i[1]]
        e, er = v / ref - 1, raw / ref - 1
        print(f"{name:12s} M_{comp} recovered {v:.6e} ({e:+.3%})  triangle {raw:.6e} ({er:+.3%})"
              f"  reference {ref:.6e}")
        if not abs(e) <= tol:
            bad.append(f"{name}: recovered M_{comp} off by {e:+.3%} (allowed {tol:.2%})")
        if raw_too and not abs(e) <= max(abs(er), tol):
            bad.append(f"{name}: recovered M_{comp} ({e:+.3%}) worse than the triangle's ({er:+.3%})")

    if a.case == "clamped":
        plate = SquarePlate("clamped", NU)
        for side, comp in (("bottom", "yy"), ("top", "yy"), ("left", "xx"), ("right", "xx")):
            for name in (side, side + "_off"):
                check(name, comp, exact(plate, name, comp), a.edge_tol)
        check("center", "xx", exact(plate, "center", "xx"), a.center_tol)
    else:
        plate = SquarePlate("simply_supported", NU)
        check("center", "xx", exact(plate, "center", "xx"), a.center_tol, raw_too=True)
    if a.compare:
        o = probes(a.compare)
        for name, v in p.items():
            for k in ("moment_nodal", "membrane_force_nodal"):
                x, y = sum(v[k], []), sum(o[name][k], [])
                scale = max(max(abs(t) for t in x), 1e-300)
                d = max(abs(s - t) for s, t in zip(x, y))
                if not d <= a.rtol * scale:
                    bad.append(f"{name}: {k} differs from {a.compare}'s by {d:.3g} (scale {scale:.3g})")
        print(f"compared with {a.compare}: {'equal' if not bad else 'DIFFERENT'} to {a.rtol:g}")
    for b in bad:
        print("check_recovery.py: error:", b)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
