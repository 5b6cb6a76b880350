#!/usr/bin/env python3
"""Stop a multi-step run with SIGTERM, restart it, and compare with an uninterrupted run.

    interrupt_restart.py --thinshell EXE --mpiexec "MPIEXEC ARGS" --np N --check CHECK_OUTPUT.py
                         --workdir DIR CASE.yaml [thinshell options...]

1. CASE into DIR/full (uninterrupted; must exit 0).
2. CASE into DIR/stopped; once solution.xdmf lists >= 2 steps, SIGTERM to the launcher (mpiexec
   forwards it to the ranks; with --np 1 thinshell runs without mpiexec and must exit 143).
   The run must end by itself, non-zero, with summary.json saying "interrupted": true, the output
   must pass check_output.py, and no *.tmp may be left.
3. CASE -restart DIR/stopped into DIR/restarted (must exit 0); check_output.py on it, and its
   steps (those taken over and those computed) equal to DIR/full's to --rtol (default 1e-10).
"""
import argparse
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time


def run_checked(cmd, what):
    print("+", " ".join(cmd), flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    print(r.stdout[-3000:])
    if r.returncode != 0:
        sys.exit(f"{what}: exit status {r.returncode}")
    return r.stdout


def xdmf_steps(folder):
    try:
        with open(os.path.join(folder, "solution.xdmf"), encoding="utf-8") as f:
            return f.read().count("<Time ")
    except OSError:
        return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--thinshell", required=True)
    ap.add_argument("--mpiexec", default="")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--check", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--rtol", default="1e-10")
    ap.add_argument("case")
    args, extra = ap.parse_known_args()
    launcher = [args.thinshell] if args.np == 1 else args.mpiexec.split() + [
        "-n", str(args.np), args.thinshell]
    py = sys.executable
    full, stopped, restarted = (os.path.join(args.workdir, d)
                                for d in ("full", "stopped", "restarted"))
    for d in (full, stopped, restarted):
        shutil.rmtree(d, ignore_errors=True)
    os.makedirs(args.workdir, exist_ok=True)

    run_checked(launcher + [args.case] + extra + ["-output", full], "uninterrupted run")
    n_full = len(json.load(open(os.path.join(full, "summary.json")))["steps"])

    cmd = launcher + [args.case] + extra + ["-output", stopped]
    print("+", " ".join(cmd), flush=True)
    log = open(os.path.join(args.workdir, "stopped.log"), "w")
    p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    t0 = time.time()
    while xdmf_steps(stopped) < 2 and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.01)
    if p.poll() is not None:
        sys.exit(f"the run ended (status {p.returncode}) before it could be interrupted")
    seen = xdmf_steps(stopped)
    p.send_signal(signal.SIGTERM)  # the launcher we started, by its pid
    try:
        rc = p.wait(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)  # the session we started
        sys.exit("the interrupted run did not stop within 120 s")
    log.close()
    out = open(os.path.join(args.workdir, "stopped.log")).read()
    print(out[-3000:])
    print(f"SIGTERM after {seen} saved step(s); exit status {rc}")
    if rc == 0 or (args.np == 1 and rc != 128 + signal.SIGTERM):
        sys.exit(f"interrupted run: exit status {rc}, expected {128 + signal.SIGTERM} (or non-zero"
                 " through mpiexec)")
    if "PETSC ERROR" in out or "interrupted by SIGTERM" not in out:
        sys.exit("interrupted run: expected one 'interrupted by SIGTERM' message, no traceback")
    s = json.load(open(os.path.join(stopped, "summary.json")))
    if not s.get("interrupted") or s["converged"] or "SIGTERM" not in s["message"]:
        sys.exit(f"summary.json of the interrupted run: {s.get('interrupted')}, {s['message']}")
    n_stopped = len(s["steps"])
    if not 2 <= n_stopped < n_full:
        sys.exit(f"the interrupted run saved {n_stopped} step(s) (full run: {n_full})")
    if glob.glob(os.path.join(stopped, "*.tmp")):
        sys.exit("a temporary file was left in the interrupted run's folder")
    run_checked([py, args.check, stopped], "check_output.py of the interrupted run")

    run_checked(launcher + [args.case] + extra + ["-restart", stopped, "-output", restarted],
                "restarted run")
    run_checked([py, args.check, restarted, "--compare", full, "--rtol", args.rtol],
                "restarted against uninterrupted")
    print(f"interrupted after {n_stopped} of {n_full} steps; the restarted run matches the "
          "uninterrupted one to " + args.rtol)


if __name__ == "__main__":
    main()
