#!/usr/bin/env python3
"""Runs on many ranks: the stability events of two runs, and the memory of each rank.

    check_ranks.py run --exe THINSHELL --samples FILE -- COMMAND...
    check_ranks.py events DIR_A DIR_B [--rtol 1e-8] [--min-events N]
    check_ranks.py memory DIR SAMPLES
    check_ranks.py --self-test

run: runs COMMAND (mpiexec ... thinshell ...) and samples, every 0.1 s, every process of THINSHELL
it starts (the ranks): /proc/PID/smaps_rollup (Rss, Pss, Private_*) and VmHWM of
/proc/PID/status; writes each rank's peaks (kB) to FILE as JSON; exits with COMMAND's status.

events: summary.json's "events" of the two folders are the same: as many, each of the same type,
at the same step, with the same negative eigenvalue counts, at load factors equal to --rtol
(relative to max(1, |load factor|), as tools/check_output.py --compare treats load factors);
at least --min-events of them (so that a path without its limit points does not pass).

memory: the run's memory estimate (summary.json's solver.reason: "a direct factor would need
about E GB", per machine, every rank of the run on this one; printed to 3 digits, hence 0.5 %
of slack) against the sampled peaks: per rank, the largest rank's peak proportional set size
(Pss: its private pages and its share of the pages it shares, the library code above all) at
most E / ranks (so their sum, the machine's, is at most E). The sampling must have
seen each rank's peak: its largest sampled Rss at least 0.9 of its final VmHWM. summary.json's
"memory" (VmHWM: the shared library pages counted in full by every rank) is printed beside.

Exits 0 when everything holds, 1 with a message otherwise; --self-test feeds events and memory
checks one error each and fails unless each is caught.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

ESTIMATE = re.compile(r"would need about ([0-9.eE+-]+) GB")


class Failed(Exception):
    pass


def load_summary(d):
    path = os.path.join(d, "summary.json")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise Failed(f"cannot read {path}: {e}")


# ---- run: sample the ranks' memory -------------------------------------------------------------

def _ppid(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return int(f.read().rsplit(")", 1)[1].split()[1])
    except (OSError, ValueError, IndexError):
        return None


def _descendants(root):
    parent = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            p = _ppid(int(d))
            if p is not None:
                parent[int(d)] = p
    out, todo = [], [root]
    while todo:
        p = todo.pop()
        kids = [c for c, pp in parent.items() if pp == p]
        out += kids
        todo += kids
    return out


def _sample(pid):
    """{'rss', 'pss', 'private', 'hwm'} in kB, or None when the process is gone."""
    try:
        with open(f"/proc/{pid}/smaps_rollup") as f:
            rollup = f.read()
        with open(f"/proc/{pid}/status") as f:
            status = f.read()
    except OSError:
        return None
    v = {}
    for line in rollup.splitlines()[1:]:
        k, _, rest = line.partition(":")
        if rest.split():
            v[k.strip()] = int(rest.split()[0])
    hwm = re.search(r"^VmHWM:\s+(\d+) kB", status, re.M)
    return {"rss": v.get("Rss", 0), "pss": v.get("Pss", 0),
            "private": v.get("Private_Clean", 0) + v.get("Private_Dirty", 0),
            "hwm": int(hwm.group(1)) if hwm else 0}


def cmd_run(a):
    exe = os.path.realpath(a.exe)
    proc = subprocess.Popen(a.command)
    peaks, ranks, last_scan = {}, set(), 0.0
    while proc.poll() is None:
        now = time.monotonic()
        if now - last_scan > 1.0:
            for p in _descendants(proc.pid):
                try:
                    if os.path.realpath(f"/proc/{p}/exe") == exe:
                        ranks.add(p)
                except OSError:
                    pass
            last_scan = now
        for p in list(ranks):
            s = _sample(p)
            if s is None:
                continue
            b = peaks.setdefault(str(p), {"rss": 0, "pss": 0, "private": 0, "hwm": 0,
                                          "samples": 0})
            for k in ("rss", "pss", "private"):
                b[k] = max(b[k], s[k])
            b["hwm"] = max(b["hwm"], s["hwm"])  # VmHWM only grows: the last read is the peak
            b["samples"] += 1
        time.sleep(0.1)
    with open(a.samples, "w") as f:
        json.dump({"unit": "kB", "ranks": peaks}, f, indent=1)
    return proc.returncode


# ---- events -------------------------------------------------------------------------------------

def compare_events(sa, sb, rtol, min_events):
    ea, eb = sa.get("events", []), sb.get("events", [])
    if len(ea) != len(eb):
        raise Failed(f"{len(ea)} events vs {len(eb)}: {ea} vs {eb}")
    if len(ea) < min_events:
        raise Failed(f"{len(ea)} events, expected at least {min_events}")
    worst = 0.0
    for i, (a, b) in enumerate(zip(ea, eb)):
        for k in ("type", "step", "negative_eigenvalues_before", "negative_eigenvalues_after"):
            if a.get(k) != b.get(k):
                raise Failed(f"event {i}: {k} {a.get(k)!r} vs {b.get(k)!r}")
        la, lb = a["load_factor"], b["load_factor"]
        scale = max(1.0, abs(la), abs(lb))
        rel = abs(la - lb) / scale
        if not rel <= rtol:
            raise Failed(f"event {i} ({a['type']}, step {a['step']}): load factor {la!r} vs "
                         f"{lb!r} (relative {rel:.3g} > {rtol:g})")
        worst = max(worst, rel)
    return ea, worst


def cmd_events(a):
    ea, worst = compare_events(load_summary(a.dir_a), load_summary(a.dir_b), a.rtol, a.min_events)
    for e in ea:
        print(f"  {e['type']} at step {e['step']}: load factor {e['load_factor']:.12g} "
              f"(negative eigenvalues {e['negative_eigenvalues_before']} -> "
              f"{e['negative_eigenvalues_after']})")
    print(f"check_ranks.py: {a.dir_a} vs {a.dir_b}: {len(ea)} events agree (largest relative "
          f"difference of their load factors {worst:.3g} <= {a.rtol:g})")


# ---- memory -------------------------------------------------------------------------------------

def check_memory(s, samples, where):
    """Lines to print; raises Failed when the estimate does not hold."""
    reason = (s.get("solver") or {}).get("reason", "")
    m = ESTIMATE.search(reason)
    if not m:
        raise Failed(f"{where}: no memory estimate in solver.reason ({reason!r}; -solver auto "
                     "prints it)")
    est = float(m.group(1)) * 1e9 * (1 + 5e-3)  # bytes per machine, printed to 3 digits
    ranks = int(s["ranks"])
    per = samples.get("ranks", {})
    if len(per) != ranks:
        raise Failed(f"{where}: {len(per)} ranks sampled, the run has {ranks}")
    kb = 1024.0
    missed = [p for p, b in per.items() if not b["rss"] >= 0.9 * b["hwm"]]
    if missed:
        raise Failed(f"{where}: the sampling missed the peak of rank(s) with pid {missed} "
                     f"(sampled Rss below 0.9 VmHWM): {[per[p] for p in missed]}")
    pss = sorted(b["pss"] * kb for b in per.values())
    priv = max(b["private"] * kb for b in per.values())
    largest, total = pss[-1], sum(pss)
    lines = [f"estimate {est / 1e9:.4g} GB on the machine, {est / ranks / 1e9:.4g} GB per rank "
             f"({ranks} ranks)",
             f"measured peak Pss: largest rank {largest / 1e9:.4g} GB "
             f"({largest / (est / ranks):.2f} of the per-rank estimate; private pages "
             f"{priv / 1e9:.4g} GB), all ranks {total / 1e9:.4g} GB ({total / est:.2f} of the "
             "estimate)"]
    mem = s.get("memory") or {}
    if "peak_rss_largest_rank_gb" in mem:
        lines.append(f"summary.json memory (VmHWM, shared pages in every rank): largest rank "
                     f"{mem['peak_rss_largest_rank_gb']:.4g} GB, all ranks "
                     f"{mem['peak_rss_all_ranks_gb']:.4g} GB")
    if not largest <= est / ranks:
        raise Failed(f"{where}: the largest rank's peak Pss {largest / 1e9:.4g} GB exceeds the "
                     f"estimate per rank {est / ranks / 1e9:.4g} GB; " + "; ".join(lines))
    return lines


def cmd_memory(a):
    with open(a.samples, encoding="utf-8") as f:
        samples = json.load(f)
    for line in check_memory(load_summary(a.dir), samples, a.dir):
        print("  " + line)
    print(f"check_ranks.py: {a.dir}: the memory estimate holds per rank (and for the machine)")


# ---- self-test ----------------------------------------------------------------------------------

def self_test():
    ev = [{"type": "limit", "step": 13, "load_factor": 0.74017, "negative_eigenvalues_before": 0,
           "negative_eigenvalues_after": 1},
          {"type": "limit", "step": 27, "load_factor": 0.16953, "negative_eigenvalues_before": 1,
           "negative_eigenvalues_after": 0}]
    good_summary = {"ranks": 2, "events": ev,
                    "solver": {"reason": "auto: 4.8e+03 unknowns on 2 rank(s); a direct factor "
                                         "would need about 0.2 GB of the 24.6 GB available"},
                    "memory": {"peak_rss_largest_rank_gb": 0.1, "peak_rss_all_ranks_gb": 0.2}}
    rank = {"rss": 90000, "pss": 40000, "private": 30000, "hwm": 95000, "samples": 10}
    good_samples = {"ranks": {"1": dict(rank), "2": dict(rank)}}

    def with_events(edit):
        s = json.loads(json.dumps(good_summary))
        edit(s["events"])
        return s

    def with_sample(edit):
        s = json.loads(json.dumps(good_samples))
        edit(s["ranks"])
        return s

    cases = {
        "a limit load off by 1e-6": (
            "events", with_events(lambda e: e[0].update(load_factor=0.74017 * (1 + 1e-6))),
            "load factor"),
        "a limit point missing": ("events", with_events(lambda e: e.pop()), "events vs"),
        "another step": ("events", with_events(lambda e: e[1].update(step=28)), "step"),
        "no limit points at all": ("events_min", with_events(lambda e: e.clear()), "at least"),
        "the largest rank above its share": (
            "memory", with_sample(lambda r: r["2"].update(pss=110000, rss=120000, hwm=120000)),
            "per rank"),
        "the peak not sampled": (
            "memory", with_sample(lambda r: r["1"].update(hwm=200000)), "missed the peak"),
        "a rank not sampled": ("memory", with_sample(lambda r: r.pop("2")), "ranks sampled"),
        "no estimate": ("memory_noest", good_samples, "no memory estimate"),
    }
    failures = []
    try:
        compare_events(good_summary, good_summary, 1e-8, 2)
        check_memory(good_summary, good_samples, "good")
    except Failed as e:
        failures.append(f"the good run fails: {e}")
    for name, (kind, data, expect) in cases.items():
        try:
            if kind == "events":
                compare_events(good_summary, data, 1e-8, 0)
            elif kind == "events_min":
                compare_events(data, data, 1e-8, 2)
            elif kind == "memory":
                check_memory(good_summary, data, name)
            else:
                s = json.loads(json.dumps(good_summary))
                s["solver"]["reason"] = "-solver direct"
                check_memory(s, data, name)
            failures.append(f"{name}: not caught")
        except Failed as e:
            if expect not in str(e):
                failures.append(f"{name}: caught as {e} (expected '{expect}')")
            else:
                print(f"caught: {name}: {str(e)[:160]}")
    if failures:
        print("check_ranks.py --self-test: FAILED:\n  " + "\n  ".join(failures), file=sys.stderr)
        return 1
    print(f"check_ranks.py --self-test: all {len(cases)} errors caught, the good run passes")
    return 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        return self_test()
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="what", required=True)
    r = sub.add_parser("run")
    r.add_argument("--exe", required=True)
    r.add_argument("--samples", required=True)
    r.add_argument("command", nargs=argparse.REMAINDER)
    e = sub.add_parser("events")
    e.add_argument("dir_a")
    e.add_argument("dir_b")
    e.add_argument("--rtol", type=float, default=1e-8)
    e.add_argument("--min-events", type=int, default=0)
    m = sub.add_parser("memory")
    m.add_argument("dir")
    m.add_argument("samples")
    a = ap.parse_args()
    try:
        if a.what == "run":
            if a.command and a.command[0] == "--":
                a.command = a.command[1:]
            if not a.command:
                ap.error("run: give the command after --")
            return cmd_run(a)
        if a.what == "events":
            cmd_events(a)
        else:
            cmd_memory(a)
    except Failed as err:
        print(f"check_ranks.py: FAILED: {err}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
