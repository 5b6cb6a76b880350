#!/usr/bin/env python3
"""Check summary.json of a run that did not finish.

    check_summary.py DIR --converged-steps N_MIN [--interrupted] --message WORDS...

summary.json must say "converged": false, give a message containing every WORD, hold at least
N_MIN converged steps (and as many steps in solution.h5, per "steps_written"), and with
--interrupted say "interrupted": true.
"""
import argparse
import json
import os
import sys

ap = argparse.ArgumentParser()
ap.add_argument("dir")
ap.add_argument("--converged-steps", type=int, default=1)
ap.add_argument("--interrupted", action="store_true")
ap.add_argument("--message", nargs="*", default=[])
a = ap.parse_args()
s = json.load(open(os.path.join(a.dir, "summary.json")))
conv = [st for st in s["steps"] if st["converged"]]
errors = []
if s["converged"]:
    errors.append("summary.json says converged")
if len(conv) < a.converged_steps:
    errors.append(f"{len(conv)} converged step(s), expected >= {a.converged_steps}")
if s["solution"]["steps_written"] != len(conv):
    errors.append(f"steps_written {s['solution']['steps_written']} != {len(conv)} converged")
if a.interrupted != bool(s.get("interrupted")):
    errors.append(f"interrupted is {s.get('interrupted')}")
for w in a.message:
    if w not in s["message"]:
        errors.append(f"the message lacks '{w}': {s['message']}")
if errors:
    sys.exit("check_summary.py: " + "; ".join(errors))
print(f"check_summary.py: {len(conv)} converged step(s) kept; message: {s['message']}")
