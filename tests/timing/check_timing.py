#!/usr/bin/env python3
"""Check the "timing" of summary.json: each phase counted once.

    check_timing.py DIR... [--tol 1e-3]
    check_timing.py --self-test

summary.json's "timing" (docs/guide/output.md#timing) must hold setup_s, assembly_s, solve_s and
total_s, each a finite number >= 0, with
  * setup_s + solve_s <= total_s + tol: setup and solve are disjoint parts of the run;
  * assembly_s <= solve_s + tol: the assembly is a part of the solve (hence also
    assembly_s <= setup_s + solve_s);
and, for an -accuracy run, every mesh's "seconds" >= 0 and the summary's own run (the last mesh
solved, whose output the folder holds) no longer than that mesh's seconds + tol.
Tests never assert on how long anything takes; this checks the accounting only. Exits 0 when
every folder passes, 1 naming the folder and the relation that fails. --self-test runs the
checker on summaries with one error each and fails unless each is caught.
"""
import argparse
import copy
import json
import math
import os
import subprocess
import sys
import tempfile

KEYS = ("setup_s", "assembly_s", "solve_s", "total_s")


def check_summary(s, tol):
    """The list of what is wrong with summary s's timing (empty: nothing)."""
    errors = []
    t = s.get("timing")
    if not isinstance(t, dict):
        return ["no \"timing\" object"]
    for k in KEYS:
        v = t.get(k)
        if k not in t:
            errors.append(f"timing has no {k}")
        elif isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            errors.append(f"timing.{k} = {v!r} is not a finite number")
        elif v < 0:
            errors.append(f"timing.{k} = {v!r} is negative")
    if errors:
        return errors
    setup, asm, solve, total = (t[k] for k in KEYS)
    if not setup + solve <= total + tol:
        errors.append(f"setup_s + solve_s = {setup:.6g} + {solve:.6g} = {setup + solve:.6g} > "
                      f"total_s {total:.6g} (+ {tol:g}): a phase is counted twice")
    if not asm <= solve + tol:
        errors.append(f"assembly_s {asm:.6g} > solve_s {solve:.6g} (+ {tol:g}): the assembly is "
                      "a part of the solve")
    acc = s.get("accuracy")
    if isinstance(acc, dict):
        meshes = acc.get("meshes") or []
        for i, m in enumerate(meshes):
            sec = m.get("seconds")
            if isinstance(sec, bool) or not isinstance(sec, (int, float)) or not sec >= 0:
                errors.append(f"accuracy.meshes[{i}].seconds = {sec!r} is not a number >= 0")
        if meshes and isinstance(meshes[-1].get("seconds"), (int, float)) and \
                not total <= meshes[-1]["seconds"] + tol:
            errors.append(f"total_s {total:.6g} > accuracy.meshes[-1].seconds "
                          f"{meshes[-1]['seconds']:.6g} (+ {tol:g}): the summary is that mesh's run")
    return errors


def check_dir(d, tol):
    path = os.path.join(d, "summary.json")
    try:
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        return [f"cannot read {path}: {e}"]
    return check_summary(s, tol)


def self_test():
    good = {"timing": {"setup_s": 0.5, "assembly_s": 0.2, "solve_s": 3.0, "total_s": 3.6},
            "accuracy": {"meshes": [{"seconds": 1.0}, {"seconds": 3.7}]}}
    bad = {
        "setup counts the solve (the buckling bug)":
            (lambda t: t.update(setup_s=3.5), "counted twice"),
        "negative": (lambda t: t.update(solve_s=-1.0), "negative"),
        "null": (lambda t: t.update(total_s=None), "not a finite number"),
        "missing": (lambda t: t.pop("assembly_s"), "no assembly_s"),
        "assembly outside the solve": (lambda t: t.update(assembly_s=3.2), "part of the solve"),
        "accuracy mesh shorter than its run": (lambda t: t.update(total_s=3.8), "meshes[-1]"),
    }
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        def run(name, summary):
            d = os.path.join(tmp, name.replace(" ", "_"))
            os.makedirs(d)
            with open(os.path.join(d, "summary.json"), "w") as f:
                json.dump(summary, f)
            r = subprocess.run([sys.executable, os.path.abspath(__file__), d],
                               capture_output=True, text=True)
            return r.returncode, r.stdout + r.stderr

        rc, out = run("good", good)
        if rc != 0:
            failures.append(f"the good summary fails: {out.strip()}")
        for name, (edit, expect) in bad.items():
            s = copy.deepcopy(good)
            edit(s["timing"])
            if name.startswith("accuracy"):
                s["timing"]["setup_s"] = 0.1  # only the accuracy relation is off
            rc, out = run(name, s)
            if rc == 0 or expect not in out:
                failures.append(f"{name}: exit {rc}, output {out.strip()!r} (expected "
                                f"'{expect}')")
            else:
                print(f"caught: {name}: {out.strip().splitlines()[-1]}")
    if failures:
        print("check_timing.py --self-test: FAILED:\n  " + "\n  ".join(failures), file=sys.stderr)
        return 1
    print(f"check_timing.py --self-test: all {len(bad)} errors caught, the good summary passes")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="*", help="output folders (summary.json)")
    ap.add_argument("--tol", type=float, default=1e-3, help="seconds of slack (default 1e-3)")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    if not a.dirs:
        ap.error("give output folders, or --self-test")
    bad = 0
    for d in a.dirs:
        errors = check_dir(d, a.tol)
        if errors:
            bad += 1
            print(f"check_timing.py: FAILED: {d}: " + "; ".join(errors), file=sys.stderr)
        else:
            with open(os.path.join(d, "summary.json"), encoding="utf-8") as f:
                t = json.load(f)["timing"]
            print(f"check_timing.py: {d}: setup {t['setup_s']:.4g} s + solve {t['solve_s']:.4g} s "
                  f"(assembly {t['assembly_s']:.4g} s) <= total {t['total_s']:.4g} s")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
