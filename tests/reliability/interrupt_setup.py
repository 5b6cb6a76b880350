#!/usr/bin/env python3
"""SIGINT or SIGTERM during the setup ends the run at once (issue 27's "never a hang").

    interrupt_setup.py --thinshell EXE --signal TERM|INT --workdir DIR CASE.yaml [options...]

The case is started as one process (no mpiexec: the way a user runs a small case) with options
that make its setup long (a mesh size that gmsh would take hours to mesh); once it runs, the
signal is sent. Before the output folder is open nothing polls the signal (gmsh's meshing does
not return until done), so the handler must end the process itself: within 10 s, exit status
128 + the signal, one line 'thinshell: interrupted by SIG... during the setup', no traceback,
no core dump, and no output folder (nothing was saved).
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time

NOISE = ("PETSC ERROR", "Segmentation", "core dumped", "error:")


def fail(msg):
    sys.exit("FAIL: " + msg)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--thinshell", required=True)
    ap.add_argument("--signal", choices=("TERM", "INT"), required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("case")
    args, extra = ap.parse_known_args()
    os.makedirs(args.workdir, exist_ok=True)
    out = os.path.join(args.workdir, "out")
    shutil.rmtree(out, ignore_errors=True)
    sig = getattr(signal, "SIG" + args.signal)
    cmd = [args.thinshell, args.case] + extra + ["-output", out]
    print("+", " ".join(cmd), flush=True)
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(2.0)  # in gmsh's meshing by now (its start-up takes about 0.3 s)
    if p.poll() is not None:
        print(p.communicate()[0])
        fail(f"the run ended before the signal (exit {p.returncode}): its setup was not long")
    sent = time.time()
    p.send_signal(sig)
    try:
        text, _ = p.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        fail(f"still running 10 s after SIG{args.signal}")
    took = time.time() - sent
    print(text[-3000:])
    if p.returncode != 128 + sig:
        fail(f"exit status {p.returncode}, expected {128 + sig}")
    want = f"thinshell: interrupted by SIG{args.signal} during the setup"
    if sum(1 for l in text.splitlines() if l.startswith(want)) != 1:
        fail(f"no single line '{want} ...'")
    for n in NOISE:
        if n in text:
            fail(f"the output holds '{n}'")
    if os.path.exists(out):
        fail(f"the output folder {out} exists: nothing was solved, nothing should be there")
    print(f"OK: SIG{args.signal} ended the setup in {took:.2f} s, exit {p.returncode}")


if __name__ == "__main__":
    main()
