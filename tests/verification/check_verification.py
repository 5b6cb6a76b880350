#!/usr/bin/env python3
"""Checks on thinshell summary.json files for the verification tests.

usage:
  check_verification.py value DIR PROBE COMPONENT EXPECTED RTOL
      converged, and the probe's component within RTOL of EXPECTED (relative)
  check_verification.py ratio DIR_NUM DIR_DEN PROBE COMPONENT EXPECTED TOL
      both converged, and |ratio of the probe components - EXPECTED| <= TOL
  check_verification.py mirror DIR PROBE_A PROBE_B [ON_PLANE ...] --axis z --rtol R
      converged; probe B is probe A mirrored in the plane normal to the axis (that component
      opposite, the others equal, to R relative to the largest component of A); the probes
      ON_PLANE do not move along the axis (to R relative as well)
"""
import json
import math
import sys

C = {"x": 0, "y": 1, "z": 2}


def load(folder):
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    if not s.get("converged"):
        sys.exit(f"{folder}: the run did not converge: {s.get('message')}")
    steps = s["steps"]
    its = [st["newton_iterations"] for st in steps]
    print(f"{folder}: converged, {len(steps)} step(s), Newton iterations {its}")
    return s


def probe(s, name):
    p = s["steps"][-1]["probes"]
    if name not in p:
        sys.exit(f"no probe '{name}' in summary.json (has {sorted(p)})")
    return p[name]["displacement"]


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    cmd = argv[1]
    if cmd == "value" and len(argv) == 7:
        s = load(argv[2])
        v = probe(s, argv[3])[C[argv[4]]]
        exp, tol = float(argv[5]), float(argv[6])
        err = (v - exp) / abs(exp)
        print(f"{argv[3]} u_{argv[4]} = {v:.8g}, expected {exp:.8g}, relative error {err:+.3e}"
              f" (tolerance {tol:g})")
        ok = math.isfinite(err) and abs(err) <= tol
    elif cmd == "ratio" and len(argv) == 8:
        a, b = probe(load(argv[2]), argv[4]), probe(load(argv[3]), argv[4])
        c = C[argv[5]]
        r = a[c] / b[c]
        exp, tol = float(argv[6]), float(argv[7])
        print(f"{argv[4]} u_{argv[5]}: {a[c]:.8g} / {b[c]:.8g} = {r:.6f}, expected {exp:g} "
              f"+- {tol:g}")
        ok = math.isfinite(r) and abs(r - exp) <= tol
    elif cmd == "mirror" and len(argv) >= 5:
        args = argv[2:]
        axis, rtol = "z", 1e-6
        if "--axis" in args:
            i = args.index("--axis"); axis = args[i + 1]; del args[i:i + 2]
        if "--rtol" in args:
            i = args.index("--rtol"); rtol = float(args[i + 1]); del args[i:i + 2]
        s = load(args[0])
        a, b = probe(s, args[1]), probe(s, args[2])
        c = C[axis]
        scale = max(abs(x) for x in a)
        mirrored = [-x if k == c else x for k, x in enumerate(a)]
        dev = max(abs(x - y) for x, y in zip(mirrored, b)) / scale
        print(f"{args[1]} {a}\n{args[2]} {b}\nmirror deviation {dev:.3e} (relative, tol {rtol:g})")
        ok = dev <= rtol and scale > 0
        for name in args[3:]:
            d = abs(probe(s, name)[c]) / scale
            print(f"{name}: |u_{axis}| / max|u| = {d:.3e}")
            ok = ok and d <= rtol
    else:
        sys.exit(__doc__)
    if not ok:
        sys.exit("FAILED")


if __name__ == "__main__":
    main(sys.argv)
