#!/usr/bin/env python3
"""Check a run's summary.json: converged, and the reference probe within a relative tolerance.

usage: check_reference.py OUTPUT_DIR TOLERANCE
       check_reference.py OUTPUT_DIR --none    converged, and no reference comparison at all
"""
import json
import math
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    folder = sys.argv[1]
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    if not s.get("converged"):
        sys.exit(f"{folder}: the run did not converge: {s.get('message')}")
    extra = s.get("extra", {})
    if sys.argv[2] == "--none":
        found = sorted(k for k in extra if k.startswith("reference_"))
        if found:
            sys.exit(f"{folder}: summary.json compares with a reference: {found}")
        print(f"{s['case']}: converged, no reference comparison in summary.json")
        return
    if "reference_relative_error" not in extra:
        sys.exit(f"{folder}: summary.json has no reference comparison (-reference_probe)")
    tol = float(sys.argv[2])
    err = extra["reference_relative_error"]
    computed, ref = extra["reference_computed"], extra["reference_value"]
    print(f"{s['case']} on {s['ranks']} rank(s), {s['mesh']['unknowns']} unknowns: "
          f"computed {computed:.8g}, reference {ref:.8g}, relative error {err:+.3e} "
          f"(tolerance {tol:g})")
    # One sign convention everywhere (driver, study.py, the verification document): positive
    # when the computed value lies above the reference, whatever the reference's sign.
    if not math.isclose(err, (computed - ref) / abs(ref), rel_tol=1e-12, abs_tol=1e-15):
        sys.exit(f"{folder}: relative error {err!r} is not (computed - reference)/|reference| = "
                 f"{(computed - ref) / abs(ref)!r}")
    if not math.isfinite(err) or abs(err) > tol:
        sys.exit(f"{folder}: relative error {err:+.3e} exceeds {tol:g}")


if __name__ == "__main__":
    main()
