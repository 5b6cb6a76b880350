#!/usr/bin/env python3
"""Check that the Krylov iterations a solve of one run grow at most by a factor over another's
(summary.json's "solver" section: krylov_iterations over solves).

    check_iteration_growth.py BASE_OUTDIR OUTDIR --max-ratio R

Both runs must have converged every step. Fails when OUTDIR's iterations per solve exceed R times
BASE_OUTDIR's.
"""
import argparse
import json
import os
import sys

ap = argparse.ArgumentParser()
ap.add_argument("base")
ap.add_argument("run")
ap.add_argument("--max-ratio", type=float, required=True)
a = ap.parse_args()


def per_solve(outdir):
    with open(os.path.join(outdir, "summary.json")) as f:
        s = json.load(f)
    steps = s["steps"]
    if not steps or not all(st["converged"] for st in steps):
        print(f"FAIL: {outdir}: not every step converged")
        sys.exit(1)
    sol = s["solver"]
    its = sol["krylov_iterations"] / max(sol["solves"], 1)
    print(f"{outdir}: {sol['description']}; {sol['krylov_iterations']} Krylov iterations over "
          f"{sol['solves']} solve(s), {its:.1f} a solve")
    return its


base, run = per_solve(a.base), per_solve(a.run)
ratio = run / base
print(f"ratio {ratio:.2f} (at most {a.max_ratio})")
sys.exit(0 if ratio <= a.max_ratio else 1)
