#!/usr/bin/env python3
"""Check a run's linear-solver setups against its solves (summary.json's "solver" section).

    check_setups.py OUTDIR --reuse on|off [--min-setups N]

--reuse on: pc_reuse is true and 1 <= setups < solves (a setup kept for later solves), and at
least --min-setups setups (a setup renewed when the convergence slowed, or one per load step).
--reuse off: pc_reuse is false and there are as many setups as solves.
"""
import argparse
import json
import os
import sys

ap = argparse.ArgumentParser()
ap.add_argument("outdir")
ap.add_argument("--reuse", choices=["on", "off"], required=True)
ap.add_argument("--min-setups", type=int, default=1)
a = ap.parse_args()
with open(os.path.join(a.outdir, "summary.json")) as f:
    s = json.load(f)["solver"]
solves, setups, reuse = s["solves"], s["setups"], s["pc_reuse"]
print(f"{a.outdir}: {s['description']}; {solves} solves, {setups} setups, "
      f"{s['krylov_iterations']} Krylov iterations")
ok = True
if a.reuse == "on":
    if not reuse:
        print("FAIL: pc_reuse is false")
        ok = False
    if not (a.min_setups <= setups < solves):
        print(f"FAIL: expected {a.min_setups} <= setups < solves")
        ok = False
else:
    if reuse or setups != solves:
        print("FAIL: expected pc_reuse false and a setup per solve")
        ok = False
sys.exit(0 if ok else 1)
