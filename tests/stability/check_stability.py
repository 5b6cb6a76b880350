#!/usr/bin/env python3
"""Checks of the stability analyses against published answers, from a run's summary.json.

    check_stability.py roof DIR [TOL]      hinged roof (Sze, Liu & Lo 2004, table 9a), limit
                                           points and stiffening branch within TOL (0.02)
    check_stability.py residuals DIR TOL   every saved step is an equilibrium: |F| <= TOL
    check_stability.py buckling DIR VALUE TOL   first buckling load factor within TOL of VALUE
    check_stability.py elastica DIR        imperfect Euler strip against the pinned elastica
    check_stability.py same_stability DIR REF TOL   the same path as REF's run (load factors to
                                           1e-6), the same negative eigenvalue count at every
                                           step, the eigenvalue nearest zero within TOL
                                           (relative to REF's largest in magnitude)

Each check prints what it compares and exits non-zero on the first failure.
"""
import json
import math
import os
import sys


def load(folder):
    with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
        return json.load(f)


def fail(msg):
    sys.exit("check_stability.py: FAILED: " + msg)


def rel(a, b):
    return (a - b) / abs(b)


def roof(folder, tol=0.02):
    s = load(folder)
    steps = [st for st in s["steps"] if st["converged"]]
    if not s["converged"]:
        fail(f"the run did not end well: {s['message']}")
    if len(steps) > 150:
        fail(f"{len(steps)} steps, more than the 150 the roof may take")
    lam = [0.0] + [st["load_factor"] for st in steps]
    w = [0.0] + [-st["probes"]["center"]["displacement"][2] for st in steps]
    limits = [e for e in s["events"] if e["type"] == "limit"]
    if len(limits) != 2:
        fail(f"expected 2 limit points, found {s['events']}")
    for e, ref in zip(limits, (0.7421, 0.1729)):
        err = rel(e["load_factor"], ref)
        print(f"limit point at load factor {e['load_factor']:.5f}, Sze {ref}: {100 * err:+.2f} %")
        if abs(err) > tol:
            fail(f"limit point {e['load_factor']} is not within {100 * tol:g} % of {ref}")
    # The stiffening branch (after the lower limit point): -W_C at the given loads.
    start = limits[1]["step"] + 1  # index in lam/w of the first step past the lower limit
    lb, wb = lam[start:], w[start:]
    for p, ref in ((0.5093, 25.293), (1.0835, 29.374)):
        k = next((i for i in range(1, len(lb)) if lb[i - 1] <= p <= lb[i]), None)
        if k is None:
            fail(f"the stiffening branch does not reach P/Pmax {p} (load factors {lb})")
        t = (p - lb[k - 1]) / (lb[k] - lb[k - 1])
        wc = wb[k - 1] + t * (wb[k] - wb[k - 1])
        err = rel(wc, ref)
        print(f"stiffening branch at P/Pmax {p}: -W_C {wc:.3f}, Sze {ref}: {100 * err:+.2f} %")
        if abs(err) > tol:
            fail(f"-W_C {wc} at P/Pmax {p} is not within {100 * tol:g} % of {ref}")
    # Stability: no negative eigenvalue before the upper limit point, at least one between the
    # limit points, none after the lower one.
    i1, i2 = limits[0]["step"], limits[1]["step"]
    for i, st in enumerate(steps):
        n = st["negative_eigenvalues"]
        if n is None:
            fail(f"step {i}: negative_eigenvalues not reported")
        want_unstable = i1 <= i < i2
        if want_unstable and n < 1:
            fail(f"step {i} (load factor {st['load_factor']}) between the limit points has no "
                 "negative eigenvalue")
        if not want_unstable and n != 0:
            fail(f"step {i} (load factor {st['load_factor']}) off the unstable branch has {n} "
                 "negative eigenvalue(s)")
    print(f"negative eigenvalues: 0 on steps 0-{i1 - 1}, >= 1 on {i1}-{i2 - 1}, 0 from {i2}; "
          f"{len(steps)} steps")


def residuals(folder, tol):
    s = load(folder)
    worst = 0.0
    for i, st in enumerate(s["steps"]):
        if not st["converged"]:
            continue
        r = st.get("residual_norm")
        if r is None or not r <= tol:
            fail(f"step {i} at load factor {st['load_factor']} is saved as converged with "
                 f"|F| = {r} > {tol} ({st['newton_iterations']} Newton iterations)")
        worst = max(worst, r)
    n = sum(st["converged"] for st in s["steps"])
    print(f"{n} saved steps, every |F| <= {worst:.3g} <= {tol}; run converged: {s['converged']}")
    if not s["converged"] and "arclength" not in s["message"]:
        fail(f"a failed run should point at -load_control arclength: {s['message']}")


def buckling(folder, value, tol):
    s = load(folder)
    b = s.get("buckling")
    if not b or not b["load_factors"]:
        fail(f"no buckling load factors in summary.json: {b}")
    lf = b["load_factors"][0]
    err = rel(lf, value)
    print(f"first buckling load factor {lf:.6g}, reference {value:.6g}: {100 * err:+.3f} %")
    if abs(err) > tol:
        fail(f"{lf} is not within {tol} of {value}")
    if sorted(b["load_factors"]) != b["load_factors"] or min(b["load_factors"]) <= 0:
        fail(f"load factors not positive and ascending: {b['load_factors']}")


def elliptic_k(k):
    a, b = 1.0, math.sqrt(1.0 - k * k)
    for _ in range(60):
        a, b = (a + b) / 2, math.sqrt(a * b)
    return math.pi / (2 * a)


def elastica(folder, length=10.0, ei=100.0, p1=9.8696044, probe="mid", min_w=0.05, tol=0.01):
    """The pinned elastica: P / P_cr = (2 K(k) / pi)^2, midspan deflection w = k L / K(k)."""
    s = load(folder)
    pcr = math.pi ** 2 * ei / length ** 2
    checked, worst = 0, 0.0
    for st in s["steps"]:
        if not st["converged"]:
            continue
        w = abs(st["probes"][probe]["displacement"][2])
        if w / length < min_w:
            continue
        lo, hi = 0.0, 0.9999999
        for _ in range(200):
            m = (lo + hi) / 2
            if m / elliptic_k(m) < w / length:
                lo = m
            else:
                hi = m
        k = (lo + hi) / 2
        p_el = pcr * (2 * elliptic_k(k) / math.pi) ** 2
        err = rel(st["load_factor"] * p1, p_el)
        worst = max(worst, abs(err))
        checked += 1
        if abs(err) > tol:
            fail(f"at w/L = {w / length:.4f} the load is {st['load_factor'] * p1:.6g}, the "
                 f"elastica's {p_el:.6g} ({100 * err:+.2f} %)")
    if checked < 5:
        fail(f"only {checked} steps past w/L = {min_w}: the path was not followed far enough")
    print(f"{checked} steps with w/L >= {min_w}: load within {100 * worst:.3f} % of the elastica")


def same_stability(folder, ref_folder, tol):
    a, b = load(folder)["steps"], load(ref_folder)["steps"]
    if len(a) != len(b):
        fail(f"{len(a)} steps against the reference's {len(b)}")
    scale = max(abs(st["lowest_eigenvalue"]) for st in b)
    worst = 0.0
    for i, (x, y) in enumerate(zip(a, b)):
        if abs(x["load_factor"] - y["load_factor"]) > 1e-6 * max(1.0, abs(y["load_factor"])):
            fail(f"step {i}: load factor {x['load_factor']:.10g}, the reference's "
                 f"{y['load_factor']:.10g}")
        if x["negative_eigenvalues"] is None:
            fail(f"step {i}: negative_eigenvalues not reported")
        if x["negative_eigenvalues"] != y["negative_eigenvalues"]:
            fail(f"step {i}: {x['negative_eigenvalues']} negative eigenvalue(s), the reference "
                 f"{y['negative_eigenvalues']}")
        if x.get("lowest_eigenvalue") is None:
            fail(f"step {i}: lowest_eigenvalue not reported")
        d = abs(x["lowest_eigenvalue"] - y["lowest_eigenvalue"]) / scale
        worst = max(worst, d)
        if d > tol:
            fail(f"step {i}: eigenvalue nearest zero {x['lowest_eigenvalue']:.8g}, the "
                 f"reference's {y['lowest_eigenvalue']:.8g}")
    print(f"{len(a)} steps: the same load factors and negative eigenvalue counts as the "
          f"reference, eigenvalue nearest zero within {worst:.2e} of its scale {scale:.4g}")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    what, folder = sys.argv[1], sys.argv[2]
    if what == "roof":
        roof(folder, float(sys.argv[3]) if len(sys.argv) > 3 else 0.02)
    elif what == "residuals":
        residuals(folder, float(sys.argv[3]))
    elif what == "buckling":
        buckling(folder, float(sys.argv[3]), float(sys.argv[4]))
    elif what == "elastica":
        elastica(folder)
    elif what == "same_stability":
        same_stability(folder, sys.argv[3], float(sys.argv[4]))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
