#!/usr/bin/env python3
"""Compare one component (x, y or z) of a probe's final displacement between two runs.

usage: compare_probe.py DIR_A DIR_B PROBE COMPONENT RTOL
"""
import json
import sys


def final_probe(folder, name):
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    if not s.get("converged"):
        sys.exit(f"{folder}: the run did not converge: {s.get('message')}")
    return s["steps"][-1]["probes"][name]["displacement"]


def main():
    if len(sys.argv) != 6 or sys.argv[4] not in ("x", "y", "z"):
        sys.exit(__doc__)
    a, b, name, comp, rtol = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5])
    k = "xyz".index(comp)
    va, vb = final_probe(a, name)[k], final_probe(b, name)[k]
    diff = abs(va - vb) / abs(va)
    print(f"probe {name} u_{comp}: {va:.8g} vs {vb:.8g}: relative difference {diff:.3e} "
          f"(tolerance {rtol:g})")
    if diff > rtol:
        sys.exit(f"probe {name} differs by {diff:.3e} > {rtol:g}")


if __name__ == "__main__":
    main()
