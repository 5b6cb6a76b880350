#!/usr/bin/env python3
"""Check which steps a run with a large -output_every saved.

    check_saved_events.py DIR

summary.json must list events (limit or bifurcation points), and the steps with an h5_step
(saved in solution.h5) must be exactly the two steps around each event and the last converged
step, in order, numbered 0, 1, ...
"""
import json
import os
import sys

s = json.load(open(os.path.join(sys.argv[1], "summary.json")))
steps = s["steps"]
events = s.get("events", [])
if not events:
    sys.exit("check_saved_events.py: the run passed no event; choose a case with limit points")
want = set()
for ev in events:
    want.update((ev["step"] - 1, ev["step"]))  # the steps (1-based) ev.step and ev.step + 1
conv = [k for k, st in enumerate(steps) if st["converged"]]
want.add(conv[-1])
saved = [k for k, st in enumerate(steps) if "h5_step" in st]
if saved != sorted(want):
    sys.exit(f"check_saved_events.py: saved steps {saved}, expected {sorted(want)} (events at "
             f"{[ev['step'] for ev in events]}, last {conv[-1]})")
if [steps[k]["h5_step"] for k in saved] != list(range(len(saved))):
    sys.exit("check_saved_events.py: h5_step is not 0, 1, ... in order")
print(f"check_saved_events.py: {len(saved)} of {len(steps)} steps saved: {saved}")
