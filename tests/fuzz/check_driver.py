#!/usr/bin/env python3
"""Shows that run_batch.py fails when a run misbehaves (ctest fuzz_detects_failures).

    check_driver.py --thinshell EXE --mpiexec "mpiexec ..." --source REPO --work DIR

A fake thinshell (this script with --fake) crashes, hangs, prints two error lines or a PETSc
traceback, writes into its output folder on exit 2, exits 3, exits 2 without an error line, or
fails on one rank count only; and the real thinshell runs a good case marked as certainly wrong
("expect": "error", which it rightly accepts) and one NaN coordinate (which it must reject).
run_batch.py must report every one of them by name, with what went wrong, and pass the
well-behaved runs.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# name: (the fake's behaviour, expect, what run_batch.py must say; None: the run passes)
FAKES = {
    "fake_ok": ("ok", "any", None),
    "fake_one_error": ("error", "any", None),
    "fake_two_errors": ("two_errors", "any", "2 'thinshell: error:' lines"),
    "fake_writes_on_error": ("writes", "any", "the output folder was touched"),
    "fake_segfault": ("segv", "any", "signal"),
    "fake_hang": ("hang", "any", "no exit within"),
    "fake_traceback": ("traceback", "any", "a PETSc traceback"),
    "fake_exit3": ("exit3", "any", "exit status 3"),
    "fake_silent": ("silent", "any", "without a 'thinshell: error:' line"),
    "fake_accepts_bad": ("ok", "error", "it must be an input error"),
    "fake_rejects_good": ("error", "ok", "it must run (exit 0)"),
    "fake_np2_only": ("np2_only", "any", "on some rank counts only"),
    "fake_tmp_left": ("tmp", "any", "temporary files left"),
}


def fake(argv):
    """The fake thinshell: argv is [mode, ..., -output DIR]. Rank 0 speaks; the others wait a
    little before they exit, as thinshell's ranks wait for each other in PetscFinalize (else
    mpiexec may kill rank 0 before it prints)."""
    rc = fake_rank(argv)
    if int(os.environ.get("OMPI_COMM_WORLD_RANK", "0")) != 0:
        time.sleep(0.5)
    return rc


def fake_rank(argv):
    mode = argv[0]
    out = argv[argv.index("-output") + 1]
    rank = int(os.environ.get("OMPI_COMM_WORLD_RANK", "0"))
    size = int(os.environ.get("OMPI_COMM_WORLD_SIZE", "1"))
    say = rank == 0
    if mode == "ok":
        return 0
    if mode == "error":
        if say:
            print("thinshell: error: a fake input error", file=sys.stderr)
        return 2
    if mode == "two_errors":
        if say:
            print("thinshell: error: one\nthinshell: error: two", file=sys.stderr)
        return 2
    if mode == "writes":
        if say:
            open(os.path.join(out, "summary.json"), "w").write("{}\n")
            print("thinshell: error: a fake input error", file=sys.stderr)
        return 2
    if mode == "segv":
        os.kill(os.getpid(), signal.SIGSEGV)
    if mode == "hang":
        time.sleep(600)
    if mode == "traceback":
        if say:
            print("[0]PETSC ERROR: --------------------- Error Message ----", file=sys.stderr)
            print("thinshell: error: a fake failure", file=sys.stderr)
        return 1
    if mode == "exit3":
        return 3
    if mode == "silent":
        return 2
    if mode == "np2_only":
        if size == 2:
            if say:
                print("thinshell: error: a fake input error", file=sys.stderr)
            return 2
        return 0
    if mode == "tmp":
        if say:
            open(os.path.join(out, "solution.h5.tmp"), "w").write("x")
        return 0
    return 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--fake":
        return fake(sys.argv[2:])
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--thinshell", required=True)
    ap.add_argument("--mpiexec", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    # The fake thinshell: a script mpiexec can start.
    exe = os.path.join(a.work, "fake_thinshell")
    with open(exe, "w") as f:
        f.write("#!/bin/sh\nexec %s %s --fake \"$@\"\n" %
                (sys.executable, os.path.abspath(__file__)))
    os.chmod(exe, 0o755)
    inputs = [{"name": n, "args": [mode], "expect": expect, "what": "fake: " + mode, "batch": 0}
              for n, (mode, expect, _) in FAKES.items()]
    manifest = os.path.join(a.work, "fake_manifest.json")
    json.dump({"seed": 0, "batches": 1, "inputs": inputs}, open(manifest, "w"))
    cmd = [sys.executable, os.path.join(HERE, "run_batch.py"), "--manifest", manifest,
           "--batch", "0", "--thinshell", exe, "--mpiexec", a.mpiexec, "--work",
           os.path.join(a.work, "fake_runs"), "--timeout", "5", "--jobs", "3"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    report = r.stdout.decode("utf-8", "replace")
    problems = []
    if r.returncode != 1:
        problems.append("run_batch.py exited %d on the fakes, not 1" % r.returncode)
    failed = report[report.find("FAILED run(s):"):] if "FAILED run(s):" in report else ""
    for name, (mode, _, says) in FAKES.items():
        blocks = [b for b in failed.split("\nFAILED ")[1:] if b.split(":")[0].split()[0] == name]
        text = "\n".join(blocks)
        if says is None and blocks:
            problems.append("%s (%s) should pass, but run_batch.py failed it:\n%s" %
                            (name, mode, text))
        elif says is not None and says not in text:
            problems.append("%s (%s): run_batch.py did not report '%s'" % (name, mode, says))

    # The real thinshell: a good case marked certainly wrong must fail the driver, and a mesh
    # with a NaN coordinate must be an input error.
    square = os.path.join(a.source, "tests/meshes/square_msh4.msh")
    nan_mesh = os.path.join(a.work, "nan.msh")
    lines = open(square).read().split("\n")
    i = lines.index("0.5 0.5 0")
    lines[i] = "nan 0.5 0"
    open(nan_mesh, "w").write("\n".join(lines))
    case = os.path.join(a.work, "good.yaml")
    open(case, "w").write("material: {E: 1.092e6, nu: 0.3, thickness: 0.01}\n"
                          "bc: {pinned: boundary}\nload: {pressure: 1.0e-4}\n")
    real = [{"name": "real_good_marked_wrong", "args": [case, "-mesh_file", square],
             "expect": "error", "what": "a good case marked wrong", "batch": 0},
            {"name": "real_nan_coordinate", "args": [case, "-mesh_file", nan_mesh],
             "expect": "error", "what": "a NaN coordinate", "batch": 0}]
    manifest = os.path.join(a.work, "real_manifest.json")
    json.dump({"seed": 0, "batches": 1, "inputs": real}, open(manifest, "w"))
    cmd[cmd.index("--manifest") + 1] = manifest
    cmd[cmd.index("--thinshell") + 1] = a.thinshell
    cmd[cmd.index("--timeout") + 1] = "60"
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    real_report = r.stdout.decode("utf-8", "replace")
    if r.returncode != 1 or "FAILED real_good_marked_wrong" not in real_report:
        problems.append("run_batch.py did not fail the good case marked wrong")
    if "FAILED real_nan_coordinate" in real_report:
        problems.append("thinshell did not reject a NaN coordinate with exit 2")
    print(report)
    print(real_report)
    if problems:
        print("check_driver.py: %d problem(s):\n- %s" % (len(problems), "\n- ".join(problems)))
        return 1
    print("check_driver.py: run_batch.py reported every misbehaving run (%d fakes, 2 real runs)"
          % len(FAKES))
    return 0


if __name__ == "__main__":
    sys.exit(main())
