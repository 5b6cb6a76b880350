#!/usr/bin/env python3
"""Run one batch of the fuzz corpus (make_corpus.py) on 1 and 2 ranks and check each run.

    run_batch.py --manifest DIR/manifest.json --batch K --thinshell EXE --work WORKDIR
                 [--mpiexec "mpiexec --allow-run-as-root --oversubscribe --bind-to none"]
                 [--np 1,2] [--timeout 60] [--jobs 2] [--only NAME...]

Every run must
- end within --timeout seconds, by itself (no signal, no hang), with exit 0, 1 or 2 (2 when
  the manifest says the input is certainly wrong, "expect": "error"; 0 when it says the input is
  valid, "expect": "ok");
- print at most one line starting 'thinshell: error:' (exactly one when it fails), and no PETSc
  traceback ('PETSC ERROR'), no core dump, crash, uncaught exception or MPI abort;
- on exit 2 (bad input), leave its output folder as it was: each run writes into a fresh folder
  holding one sentinel file, which must be all the folder holds afterwards; on exit 0 or 1 it
  must hold no temporary file.
- fail the same way on 1 and 2 ranks: an input error (exit 2) on one rank count is one on the
  other.

Each failing input is printed with its name, the mutation, the command and what went wrong; the
exit status is 1 when any run failed.
"""
import argparse
import concurrent.futures
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time

ERROR_LINE = re.compile(r"^thinshell: error:", re.M)
NOISE = [
    ("PETSC ERROR", "a PETSc traceback"),
    ("Segmentation", "a segmentation fault"),
    ("ore dumped", "a core dump"),
    ("terminate called", "an uncaught C++ exception"),
    ("MPI_ABORT", "an MPI abort"),
    ("WARNING! There are options you set", "PETSc's unused-options warning"),
    ("Caught signal", "a caught signal"),
    ("exited on signal", "a rank killed by a signal"),
    ("AddressSanitizer", "an AddressSanitizer report"),
    ("Traceback (most recent call last)", "a Python traceback"),
]
SENTINEL = "fuzz-sentinel.txt"
SENTINEL_TEXT = "make_corpus.py sentinel: an input error must leave this folder as it was\n"


def run_one(cmd, timeout, env):
    """(exit status or None on timeout, output, seconds). The run is its own process group,
    killed whole on timeout."""
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         start_new_session=True, env=env)
    try:
        out, err = p.communicate(timeout=timeout)
        rc = p.returncode
    except subprocess.TimeoutExpired:
        # SIGTERM first (mpiexec forwards it to the ranks), then SIGKILL to the whole group.
        os.killpg(p.pid, signal.SIGTERM)
        try:
            out, err = p.communicate(timeout=3)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            out, err = p.communicate()
        rc = None
    return rc, out.decode("utf-8", "replace"), err.decode("utf-8", "replace"), time.time() - t0


def check(entry, np, rc, out, err, outdir, timeout):
    """What went wrong with one run, a list of strings (empty: it passed)."""
    problems = []
    both = out + err
    if rc is None:
        return ["no exit within %g s (a hang?)" % timeout]
    if rc < 0:
        problems.append("killed by signal %d" % -rc)
    elif rc not in (0, 1, 2):
        problems.append("exit status %d (expected 0, 1 or 2)" % rc)
    if entry["expect"] == "error" and rc != 2:
        problems.append("exit %s, but the input is wrong: it must be an input error (exit 2)" % rc)
    if entry["expect"] == "ok" and rc != 0:
        problems.append("exit %s, but the input is valid: it must run (exit 0)" % rc)
    n = len(ERROR_LINE.findall(both))
    if n > 1:
        problems.append("%d 'thinshell: error:' lines (at most one)" % n)
    if rc in (1, 2) and n == 0:
        problems.append("exit %d without a 'thinshell: error:' line" % rc)
    if rc == 0 and n:
        problems.append("exit 0 with an error line")
    for pattern, what in NOISE:
        if pattern in both:
            problems.append(what + " ('%s' in the output)" % pattern)
    left = sorted(os.listdir(outdir)) if os.path.isdir(outdir) else None
    if rc == 2:
        if left != [SENTINEL]:
            problems.append("exit 2, but the output folder was touched: it holds %s" % left)
        elif open(os.path.join(outdir, SENTINEL)).read() != SENTINEL_TEXT:
            problems.append("exit 2, but the sentinel file was changed")
    elif left is not None and any(f.endswith(".tmp") for f in left):
        problems.append("temporary files left: %s" % [f for f in left if f.endswith(".tmp")])
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--batch", type=int, help="the batch to run (default: every input)")
    ap.add_argument("--only", nargs="*", help="run these inputs (by name) instead of a batch")
    ap.add_argument("--thinshell", required=True)
    ap.add_argument("--mpiexec", default="mpiexec --allow-run-as-root --oversubscribe "
                                         "--bind-to none")
    ap.add_argument("--np", default="1,2")
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--work", required=True, help="folder for the runs' output folders")
    ap.add_argument("--keep", action="store_true", help="keep the output folders of passing runs")
    ap.add_argument("--jobs", type=int, default=2, help="inputs run at a time")
    a = ap.parse_args()
    manifest = json.load(open(a.manifest))
    inputs = manifest["inputs"]
    if a.only:
        inputs = [e for e in inputs if e["name"] in a.only]
        missing = set(a.only) - {e["name"] for e in inputs}
        if missing:
            sys.exit("run_batch.py: no input named %s" % sorted(missing))
    elif a.batch is not None:
        inputs = [e for e in inputs if e["batch"] == a.batch]
    nps = [int(x) for x in a.np.split(",")]
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    # Faster runs, for the tests only: ob1 starts quicker than the default pml, and mpiexec
    # need not wait a second before it kills what is left of a job whose rank exited non-zero.
    env.setdefault("OMPI_MCA_pml", "ob1")
    env.setdefault("OMPI_MCA_odls_base_sigkill_timeout", "0")
    # The corpus's inputs live in the build tree: run them from the corpus folder, where no
    # results/ folder could be written by accident (every run has -output anyway).
    def run_input(e):
        """The report lines and failures of one input on every rank count."""
        lines, fails, rcs = [], [], {}
        for np in nps:
            outdir = os.path.join(a.work, "%s_np%d" % (e["name"], np))
            if os.path.exists(outdir):
                shutil.rmtree(outdir)
            os.makedirs(outdir)
            with open(os.path.join(outdir, SENTINEL), "w") as f:
                f.write(SENTINEL_TEXT)
            cmd = shlex.split(a.mpiexec) + ["-n", str(np), a.thinshell] + e["args"] + [
                "-output", outdir]
            rc, out, err, secs = run_one(cmd, a.timeout, env)
            rcs[np] = rc
            problems = check(e, np, rc, out, err, outdir, a.timeout)
            errline = next((l for l in (out + err).splitlines()
                            if l.startswith("thinshell: error:")), "")
            lines.append("%-50s np%d exit %-4s %5.2f s  %s" % (e["name"], np, rc, secs,
                                                              errline[18:][:110]))
            if problems:
                fails.append((e, np, cmd, problems, out, err))
            elif not a.keep:
                shutil.rmtree(outdir, ignore_errors=True)
        if len(nps) > 1 and len(set(rcs.values())) > 1 and 2 in rcs.values():
            fails.append((e, None, None, ["an input error on some rank counts only: exit %s" %
                                          rcs], "", ""))
        return lines, fails, rcs

    failures = []
    t_start = time.time()
    counts = {0: 0, 1: 0, 2: 0}
    # Runs spend much of their time starting (mpiexec, the libraries): a few at a time.
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for lines, fails, rcs in pool.map(run_input, inputs):
            print("\n".join(lines), flush=True)
            failures += fails
            for rc in rcs.values():
                if rc in counts:
                    counts[rc] += 1
    print("\n%d input(s), %d run(s) in %.1f s: exit 0: %d, exit 1: %d, exit 2: %d" %
          (len(inputs), len(inputs) * len(nps), time.time() - t_start, counts[0], counts[1],
           counts[2]))
    if not failures:
        print("every run passed")
        return 0
    print("\n%d FAILED run(s):" % len(failures))
    for e, np, cmd, problems, out, err in failures:
        print("\nFAILED %s%s: %s" % (e["name"], " np%d" % np if np else "", e["what"]))
        if cmd:
            print("  command: %s" % " ".join(shlex.quote(x) for x in cmd))
        for p in problems:
            print("  - " + p)
        tail = (out + err).strip().splitlines()[-12:]
        for l in tail:
            print("  | " + l[:300])
    return 1


if __name__ == "__main__":
    sys.exit(main())
