#!/usr/bin/env python3
"""A write that fails mid-run is an error, not a crash (issue 27, item 1).

    write_failure.py --thinshell EXE --mpiexec "MPIEXEC ARGS" --np N
                     --mode fsize|tmpfs|moved|budget [--shim SHIM.so --budgets K]
                     --workdir DIR CASE.yaml [thinshell options...]

1. CASE into DIR/full, uninterrupted (must exit 0): the reference steps and the size of
   solution.h5 after each step (from the sizes of its datasets, read back with h5py).
2. CASE again; once two steps are saved (the run has passed its check of the output size before
   the first step), the output stops taking more:
   fsize  a file size limit (RLIMIT_FSIZE, prlimit on every rank) that does not admit the copy
          of solution.h5 with the third step;
   tmpfs  the output folder is on a tmpfs mounted for the test, and a file fills it but for less
          than the third step needs (needs root and mount; otherwise the test is skipped: exit 77);
   moved  the output folder is renamed away (a folder that is gone).
   budget a disk that fills at a chosen byte (enospc_shim.c, preloaded): K runs, the disk full at
          K bytes spread over all that the uninterrupted run writes into its folder, so that the
          failure falls in every part of the writes (the geometry, a step's datasets, the copy of
          the last step into the shadow file, the flush and the close). Where a real disk fills
          (tmpfs) depends on a race; this one is the same every run.
3. The failed run must exit 1 by itself, with exactly one line 'thinshell: error:' that names
   solution.h5, solution.xdmf or summary.json (or the folder) and the reason (errno's text), no PETSc traceback, no signal, no
   core dump; every step it saved must be readable and equal to the reference's (1e-12), no
   *.tmp left beside them, and summary.json (where there was room) must say converged false
   with the message of the step that could not be saved.
"""
import argparse
import glob
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

ERROR = "thinshell: error:"
OUTPUTS = ("solution.h5", "solution.xdmf", "summary.json")
NOISE = ("PETSC ERROR", "Segmentation", "core dumped", "signal", "infinite loop")


def fail(msg):
    sys.exit("FAIL: " + msg)


def launcher(args):
    if args.np == 1:
        return [args.thinshell]
    return args.mpiexec.split() + ["-n", str(args.np)]


def rank_pids(thinshell, out):
    """The processes of the run writing into out (the ranks, not mpiexec)."""
    r = subprocess.run(["pgrep", "-f", out], stdout=subprocess.PIPE, text=True)
    pids = []
    for pid in r.stdout.split():
        try:
            with open(f"/proc/{pid}/exe") as _:
                pass
            if os.path.realpath(f"/proc/{pid}/exe") == os.path.realpath(thinshell):
                pids.append(int(pid))
        except OSError:
            pass
    return pids


def steps_of(folder):
    with h5py.File(os.path.join(folder, "solution.h5"), "r") as f:
        n = int(f.attrs["num_steps"])
        return [np.array(f[f"/steps/{k}/displacement"]) for k in range(n)]


def check_failed(args, text, rc, folder, reference, reason, lo):
    """The checks of a failed run (3. above); returns its error line and the steps it saved."""
    print(text[-4000:])
    if rc != 1:
        fail(f"exit status {rc}, expected 1" + (" (a signal)" if rc < 0 or rc > 128 else ""))
    errors = [l for l in text.splitlines() if l.startswith(ERROR)]
    if len(errors) != 1:
        fail(f"{len(errors)} error lines, expected exactly one")
    line = errors[0]
    if reason not in line:
        fail(f"the error line does not give the reason '{reason}': {line}")
    # The file system may fill at solution.xdmf's or summary.json's write as well as at
    # solution.h5's (the filler races with the run's writes): any of them is named.
    if args.mode != "moved" and not any(f in line for f in OUTPUTS):
        fail(f"the error line names none of {', '.join(OUTPUTS)}: {line}")
    for n in NOISE:
        if n in text:
            fail(f"the output holds '{n}'")
    if glob.glob(os.path.join(folder, "core*")):
        fail("a core file was written")
    if lo == 0 and not os.path.exists(os.path.join(folder, "solution.h5")):
        saved = []  # the disk filled at the geometry's write: nothing was published
    else:
        saved = steps_of(folder)
    if not lo <= len(saved) < len(reference):
        fail(f"{len(saved)} steps saved, expected {lo} to {len(reference) - 1}")
    for k, u in enumerate(saved):
        ref = reference[k]
        err = np.max(np.abs(u - ref)) / max(np.max(np.abs(ref)), 1e-300)
        if err > 1e-12:
            fail(f"saved step {k} differs from the reference by {err:.3e}")
    left = glob.glob(os.path.join(folder, "*.tmp"))
    if left:
        fail(f"temporary files left: {left}")
    summary_path = os.path.join(folder, "summary.json")
    if lo == 0 and not os.path.exists(summary_path):
        return line, saved  # failed before the first summary
    with open(summary_path, encoding="utf-8") as f:
        summary = json.load(f)
    if summary.get("converged") is not False:
        fail("summary.json does not say converged false")
    msg = summary.get("message", "")
    if args.mode == "moved":
        # The folder is gone: its summary is the last one written there.
        if not msg.startswith("running:"):
            fail(f"summary.json's message '{msg}' is not the last good one")
    elif f"cannot save step {len(saved) + 1}" not in msg:
        # The output may have filled between the writer's check and HDF5's write: then the
        # run ends at once after the one line, and the last summary written stays.
        if not msg.startswith("running:"):
            fail(f"summary.json's message '{msg}' does not name the step not saved")
    return line, saved


def budget_runs(args, base, exe, extra, env):
    """--mode budget: the uninterrupted run through the shim, then one run a budget."""
    env = dict(env, LD_PRELOAD=os.path.abspath(args.shim))
    full = os.path.join(args.workdir, "full")
    shutil.rmtree(full, ignore_errors=True)
    r = subprocess.run(base + exe + [args.case] + extra + ["-output", full],
                       env=dict(env, THINSHELL_SHIM_DIR=full, THINSHELL_SHIM_REPORT="1"),
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    if r.returncode != 0:
        print(r.stdout[-3000:])
        fail(f"the reference run exited {r.returncode}")
    reference = steps_of(full)
    counts = [int(l.split()[-1]) for l in r.stdout.splitlines()
              if l.startswith("enospc_shim: written")]
    if not counts or max(counts) == 0:
        fail("the shim saw no writes (is it preloaded into the ranks?)")
    total = max(counts)
    print(f"the uninterrupted run writes {total} bytes into its folder, {len(reference)} steps")
    outcomes = {}
    for i in range(args.budgets):
        budget = total * (2 * i + 1) // (2 * args.budgets)
        out = os.path.join(args.workdir, f"budget_{i}")
        shutil.rmtree(out, ignore_errors=True)
        print(f"+ disk full at byte {budget} of {total}", flush=True)
        r = subprocess.run(base + exe + [args.case] + extra + ["-output", out],
                           env=dict(env, THINSHELL_SHIM_DIR=out,
                                    THINSHELL_SHIM_BUDGET=str(budget)),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=600)
        line, saved = check_failed(args, r.stdout, r.returncode, out, reference,
                                   "No space left on device", 0)
        where = line.split("':", 1)[-1].split(":", 1)[0].split(" of /")[0].strip()
        outcomes[where] = outcomes.get(where, 0) + 1
        shutil.rmtree(out, ignore_errors=True)
    print(f"OK: {args.budgets} runs, each exit 1 with one error line and the steps before "
          f"intact; where the write failed: {outcomes}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--thinshell", required=True)
    ap.add_argument("--mpiexec", default="")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--mode", choices=("fsize", "tmpfs", "moved", "budget"), required=True)
    ap.add_argument("--shim", help="enospc_shim's library (--mode budget)")
    ap.add_argument("--budgets", type=int, default=24, help="runs of --mode budget")
    ap.add_argument("--workdir", required=True)
    ap.add_argument("case")
    args, extra = ap.parse_known_args()
    os.makedirs(args.workdir, exist_ok=True)
    full = os.path.join(args.workdir, "full")
    shutil.rmtree(full, ignore_errors=True)
    env = dict(os.environ)
    # Open MPI's shared-memory transport sizes its backing file with ftruncate, which a file
    # size limit refuses: the ranks talk over tcp in this test.
    env["OMPI_MCA_btl"] = "self,tcp"

    base = launcher(args)
    exe = [args.thinshell] if base[0] != args.thinshell else []
    if args.mode == "budget":
        if not args.shim:
            fail("--mode budget needs --shim")
        budget_runs(args, base, exe, extra, env)
        return
    r = subprocess.run(base + exe + [args.case] + extra + ["-output", full], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    if r.returncode != 0:
        print(r.stdout[-3000:])
        fail(f"the reference run exited {r.returncode}")
    reference = steps_of(full)
    if len(reference) < 6:
        fail(f"the reference run saved {len(reference)} steps; the test needs at least 6")
    # solution.h5 grows by about the same amount every step.
    per_step = os.path.getsize(os.path.join(full, "solution.h5")) / (len(reference) + 1)

    out = os.path.join(args.workdir, args.mode)
    mounted = None
    cmd = list(base)
    if args.mode == "fsize":
        reason = "File too large"
    elif args.mode == "tmpfs":
        mounted = os.path.join(args.workdir, "tmpfs")
        os.makedirs(mounted, exist_ok=True)
        subprocess.run(["umount", mounted], stderr=subprocess.DEVNULL)
        # Room for the whole run as its estimate counts it (the file and its copy at the last
        # step), so that it starts; the filler takes most of it later.
        size_kb = int(2.5 * per_step * (len(reference) + 2) / 1024) + 256
        m = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size_kb}k", "tmpfs", mounted],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if m.returncode != 0:
            print("SKIP: cannot mount a tmpfs here: " + m.stdout.strip())
            sys.exit(77)
        out = os.path.join(mounted, "out")
        reason = "No space left on device"
    else:
        reason = "No such file or directory"
    cmd += exe
    shutil.rmtree(out, ignore_errors=True)
    cmd += [args.case] + extra + ["-output", out]
    print("+", " ".join(cmd), flush=True)
    try:
        p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True)
        moved = None
        deadline = time.time() + 300
        while time.time() < deadline and p.poll() is None:
            try:
                with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
                    if len(json.load(f)["steps"]) >= 2:
                        break
            except (OSError, ValueError, KeyError):
                pass
            time.sleep(0.01)
        if args.mode == "fsize":
            # The copy with the third step holds about four step sizes.
            limit = int(3.5 * per_step)
            pids = rank_pids(args.thinshell, out)
            if len(pids) != args.np:
                fail(f"found {len(pids)} rank processes of the run, expected {args.np}")
            for pid in pids:
                resource.prlimit(pid, resource.RLIMIT_FSIZE, (limit, limit))
        elif args.mode == "tmpfs":
            st = os.statvfs(mounted)
            free = st.f_bavail * st.f_frsize
            left = max(0, free - int(1.5 * per_step))
            try:  # the run writes meanwhile: the file system may fill before the filler does
                with open(os.path.join(mounted, "filler"), "wb") as f:
                    while left > 0:
                        n = min(left, 1 << 20)
                        f.write(b"\0" * n)
                        left -= n
            except OSError:
                pass
        else:
            moved = out + ".moved"
            shutil.rmtree(moved, ignore_errors=True)
            os.rename(out, moved)
        text, _ = p.communicate(timeout=600)
        line, saved = check_failed(args, text, p.returncode, moved or out, reference, reason, 2)
        print(f"OK: exit 1, one error line, {len(saved)} step(s) intact; {line}")
    finally:
        if mounted:
            subprocess.run(["umount", mounted], stderr=subprocess.DEVNULL)


if __name__ == "__main__":
    main()
