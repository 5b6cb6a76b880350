#!/usr/bin/env python3
"""Estimated against true error of -accuracy on the reference cases (docs/VERIFICATION.md).

usage: tools/accuracy_table.py [--exe build/thinshell] [--out results/accuracy_table]
                               [--np 1] [CASE:H0 ...]

Runs `thinshell examples/CASE.yaml -mesh_size H0 -accuracy TOL` for TOL = 1e-2 and 1e-3 and
prints a markdown table: the meshes (their effective sizes sqrt(area / triangles), "a" marking
the adapted ones), the finest mesh's unknowns, the loop's total time, the reference probe's
estimated error, the true error of the loop's answer against the case's -reference_value, their
ratio and whether the loop reached the target (exit status 0) or stopped (1).
"""
import json
import os
import subprocess
import sys
import time

CASES = ["plate_simply_supported:0.125", "plate_clamped:0.125", "disk_clamped:0.25",
         "scordelis_lo:2", "pinched_hemisphere:1"]
TARGETS = ["1e-2", "1e-3"]


def run(exe, np, case, h0, tol, out):
    cmd = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(np), exe,
           f"examples/{case}.yaml", "-mesh_size", h0, "-accuracy", tol, "-output", out]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    lines = [l for l in p.stdout.splitlines() + p.stderr.splitlines()
             if l.startswith("accuracy:") or l.startswith("thinshell: error")]
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return p.returncode, wall, lines, s


def main():
    args = sys.argv[1:]
    exe, out, np = "build/thinshell", "results/accuracy_table", 1
    cases = []
    while args:
        a = args.pop(0)
        if a == "--exe":
            exe = args.pop(0)
        elif a == "--out":
            out = args.pop(0)
        elif a == "--np":
            np = int(args.pop(0))
        else:
            cases.append(a)
    cases = cases or CASES
    rows = ["| case | target | meshes h | finest unknowns | total s | estimated error | "
            "true error | estimated / true | order | reached |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for spec in cases:
        case, h0 = spec.split(":")
        for tol in TARGETS:
            d = os.path.join(out, f"{case}_{tol}")
            rc, wall, lines, s = run(exe, np, case, h0, tol, d)
            print("\n".join(lines), file=sys.stderr)
            acc, extra = s["accuracy"], s["extra"]
            probe = next(iter(acc["estimated_error"]))
            est = acc["estimated_error"][probe]
            order = acc["order"][probe]
            ref = extra.get("reference_value")
            # The loop's answer (the finest value, or the extrapolated one), its z component.
            ans = acc["answer"][probe]
            ans = ans[2] if isinstance(ans, list) else ans
            true = abs(ans - ref) / abs(ref) if ref and ans is not None else None
            hs = ", ".join(f"{m['h_effective']:.3g}{'a' if m['adaptive'] else ''}"
                           for m in acc["meshes"])
            fmt = lambda v, f: "n/a" if v is None else format(v, f)
            ratio = est / true if est is not None and true else None
            rows.append(f"| {case} | {tol} | {hs} | {acc['meshes'][-1]['unknowns']} | "
                        f"{wall:.1f} | {fmt(est, '.2e')} | {fmt(true, '.2e')} | "
                        f"{fmt(ratio, '.2f')} | {fmt(order, '.2f')} | "
                        f"{'yes' if rc == 0 else 'no (exit %d)' % rc} |")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
