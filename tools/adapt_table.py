#!/usr/bin/python3
"""Adaptive against uniform refinement: -accuracy TOL with -accuracy_adapt true and false on the
same cases, the true error of the answer against the case's reference, the unknowns and the time.

usage: tools/adapt_table.py [--targets 1e-2,1e-3] [--cases NAME,...] [--out DIR] [--exe PATH]

Cases (name: case file and options): the clamped square's deflection and its edge moment, the
clamped square under a central point load, the simply supported square, Scordelis-Lo. Each run
is `build/thinshell CASE -accuracy TOL -accuracy_adapt A -output DIR`; its summary.json's
"accuracy" section gives the meshes, the answer (finest or extrapolated) and its error bar; the
true error is the answer's against the case's -reference_value. Prints a markdown table (and
writes DIR/adapt_table.md, .json) per case and target for both paths, and plots (DIR/<case>.png,
with matplotlib) every mesh's true error against its unknowns and against the loop's time so far,
uniform and adaptive on the same axes.
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = {
    "clamped_deflection": ["examples/plate_clamped.yaml"],
    "clamped_edge_moment": ["tests/accuracy/clamped_edge_moment.yaml"],
    "clamped_point": ["examples/plate_clamped_point.yaml"],
    "simply_supported": ["examples/plate_simply_supported.yaml"],
    "scordelis_lo": ["examples/scordelis_lo.yaml"],
}


def run(exe, case, tol, adapt, out):
    cmd = [exe] + [os.path.join(ROOT, case[0])] + case[1:] + [
        "-accuracy", str(tol), "-accuracy_adapt", "true" if adapt else "false", "-output", out]
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    try:
        s = json.load(open(os.path.join(out, "summary.json")))
    except (OSError, ValueError):
        return {"failed": p.stdout[-500:] + p.stderr[-500:], "wall_s": wall}
    acc = s["accuracy"]
    ref = s.get("extra", {}).get("reference_value")
    probe = next(iter(acc["answer"]))
    ans = acc["answer"][probe]
    if isinstance(ans, list):
        ans = ans[2]  # the cases' reference component: z
    true = abs(ans - ref) / abs(ref) if (ref and ans is not None) else None
    m = acc["meshes"]
    # Every mesh's true error: its reference quantity (or the probe's z displacement).
    curve, elapsed = [], 0.0
    for x in m:
        elapsed += x["seconds"]
        v = x.get("quantity", {}).get(probe)
        if v is None:
            v = x["probes"][probe][2]
        if ref:
            curve.append((x["unknowns"], elapsed, abs(v - ref) / abs(ref)))
    return {"curve": curve,"reached": acc["reached"], "meshes": len(m), "unknowns": m[-1]["unknowns"],
            "total_unknowns": sum(x["unknowns"] for x in m), "answer": ans,
            "kind": acc["answer_kind"][probe], "bar": acc["estimated_error"][probe],
            "true_error": true, "wall_s": wall, "exit": p.returncode}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--targets", default="1e-2,1e-3")
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "adapt_table"))
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "thinshell"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows, lines = [], []
    lines.append("| case | target | path | meshes | finest unknowns | answer | error bar | true error | wall s |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for name in a.cases.split(","):
        for tol in [float(t) for t in a.targets.split(",")]:
            res = {}
            for adapt in (True, False):
                r = run(a.exe, CASES[name], tol, adapt, os.path.join(a.out, f"{name}_{tol:g}_{'adapt' if adapt else 'uniform'}"))
                res[adapt] = r
                rows.append({"case": name, "target": tol, "adapt": adapt, **r})
                if "failed" in r:
                    lines.append(f"| {name} | {tol:g} | {'adaptive' if adapt else 'uniform'} | FAILED | | | | | {r['wall_s']:.1f} |")
                    continue
                te = f"{r['true_error']:.2e}" if r["true_error"] is not None else "n/a"
                lines.append(f"| {name} | {tol:g} | {'adaptive' if adapt else 'uniform'} | {r['meshes']}"
                             f"{'' if r['reached'] else ' (not reached)'} | {r['unknowns']} | {r['answer']:.6g} ({r['kind']}) |"
                             f" {r['bar']:.1e} | {te} | {r['wall_s']:.1f} |")
            print("\n".join(lines[-2:]), flush=True)
    with open(os.path.join(a.out, "adapt_table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(a.out, "adapt_table.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print("\n".join(lines))
    plot(rows, a.out)


def plot(rows, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("adapt_table.py: no matplotlib (apt-get install python3-matplotlib): no plots")
        return
    for case in sorted({r["case"] for r in rows}):
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for r in rows:
            if r["case"] != case or "curve" not in r or not r["curve"]:
                continue
            n, t, e = zip(*r["curve"])
            style = "o-" if r["adapt"] else "s--"
            label = f"{'adaptive' if r['adapt'] else 'uniform'} (target {r['target']:g})"
            ax[0].loglog(n, e, style, label=label)
            ax[1].loglog(t, e, style, label=label)
        ax[0].set_xlabel("unknowns")
        ax[1].set_xlabel("loop time so far (s)")
        for x in ax:
            x.set_ylabel("true relative error")
            x.grid(True, which="both", alpha=0.3)
        ax[0].legend(fontsize=8)
        fig.suptitle(case)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"{case}.png"), dpi=90)
        plt.close(fig)


if __name__ == "__main__":
    main()
