#!/usr/bin/env python3
"""Check summary.json's "mpi_startup": what thinshell set before MPI_Init.

    check_startup.py DIR --singleton|--launched [--set NAME=VALUE ...]
    check_startup.py --self-test

"mpi_startup" must be {"singleton": <bool>, "set": {NAME: VALUE, ...}} with "singleton" true for
--singleton (no launcher: no mpiexec, mpirun or srun), false for --launched, and "set" exactly the
NAME=VALUE pairs given (none: thinshell set nothing, as under a launcher or where the user set
every variable). Exits 0 when it holds, 1 saying what differs. --self-test runs the checker on
summaries with one error each and fails unless each is caught.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def check(s, singleton, expected_set):
    """The list of what is wrong with summary s's "mpi_startup" (empty: nothing)."""
    m = s.get("mpi_startup")
    if not isinstance(m, dict):
        return ['no "mpi_startup" object']
    errors = []
    if m.get("singleton") is not singleton:
        errors.append(f"singleton is {m.get('singleton')!r}, expected {singleton!r}")
    if m.get("set") != expected_set:
        errors.append(f"set is {m.get('set')!r}, expected {expected_set!r}")
    return errors


def self_test():
    good = {"mpi_startup": {"singleton": True, "set": {"OMPI_MCA_pml": "ob1"}}}
    bad = {
        "launched": ({"mpi_startup": {"singleton": False, "set": {"OMPI_MCA_pml": "ob1"}}},
                     "singleton is False"),
        "a variable too many": ({"mpi_startup": {"singleton": True, "set": {
            "OMPI_MCA_pml": "ob1", "OMPI_MCA_ess_singleton_isolated": "1"}}}, "set is"),
        "another value": ({"mpi_startup": {"singleton": True, "set": {"OMPI_MCA_pml": "cm"}}},
                          "set is"),
        "missing": ({}, 'no "mpi_startup"'),
    }
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        def run(name, summary):
            d = os.path.join(tmp, name.replace(" ", "_"))
            os.makedirs(d)
            with open(os.path.join(d, "summary.json"), "w") as f:
                json.dump(summary, f)
            r = subprocess.run([sys.executable, os.path.abspath(__file__), d, "--singleton",
                                "--set", "OMPI_MCA_pml=ob1"], capture_output=True, text=True)
            return r.returncode, r.stdout + r.stderr

        rc, out = run("good", good)
        if rc != 0:
            failures.append(f"the good summary fails: {out.strip()}")
        for name, (summary, expect) in bad.items():
            rc, out = run(name, summary)
            if rc == 0 or expect not in out:
                failures.append(f"{name}: exit {rc}, output {out.strip()!r} (expected '{expect}')")
            else:
                print(f"caught: {name}: {out.strip().splitlines()[-1]}")
    if failures:
        print("check_startup.py --self-test: FAILED:\n  " + "\n  ".join(failures), file=sys.stderr)
        return 1
    print(f"check_startup.py --self-test: all {len(bad)} errors caught, the good summary passes")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", nargs="?", help="output folder (summary.json)")
    how = ap.add_mutually_exclusive_group()
    how.add_argument("--singleton", action="store_true", help="started without a launcher")
    how.add_argument("--launched", action="store_true", help="started by mpiexec")
    ap.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                    help="exactly the variables thinshell set")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    if not a.dir or not (a.singleton or a.launched):
        ap.error("give DIR and --singleton or --launched, or --self-test")
    expected = dict(kv.split("=", 1) for kv in a.set)
    path = os.path.join(a.dir, "summary.json")
    try:
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        print(f"check_startup.py: FAILED: cannot read {path}: {e}", file=sys.stderr)
        return 1
    errors = check(s, a.singleton, expected)
    if errors:
        print(f"check_startup.py: FAILED: {a.dir}: " + "; ".join(errors), file=sys.stderr)
        return 1
    print(f"check_startup.py: {a.dir}: {json.dumps(s['mpi_startup'])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
