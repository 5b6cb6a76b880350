#!/usr/bin/env python3
"""Check the model advice a run stored in its summary.json ("warnings").

    check_warnings.py DIR [CODE ...]

DIR/summary.json must have a "warnings" list of {"code", "message", "remedy"} (non-empty strings)
with no code twice, and its codes must be exactly the CODEs given: no CODE means no warning at
all (a clean case). Exit status 0 when it holds, 1 (with the reason) otherwise.
"""
import json
import sys


def main(argv):
    if len(argv) < 2 or argv[1].startswith("-"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    folder, expected = argv[1], argv[2:]
    try:
        with open(f"{folder}/summary.json", encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        print(f"check_warnings: {folder}/summary.json: {e}", file=sys.stderr)
        return 1
    warnings = summary.get("warnings")
    if not isinstance(warnings, list):
        print(f"check_warnings: {folder}/summary.json has no \"warnings\" list", file=sys.stderr)
        return 1
    codes = []
    for i, w in enumerate(warnings):
        for k in ("code", "message", "remedy"):
            if not isinstance(w, dict) or not isinstance(w.get(k), str) or not w[k]:
                print(f"check_warnings: warnings[{i}] has no {k}: {w!r}", file=sys.stderr)
                return 1
        codes.append(w["code"])
    if len(set(codes)) != len(codes):
        print(f"check_warnings: a code appears twice: {codes}", file=sys.stderr)
        return 1
    if sorted(codes) != sorted(expected):
        print(f"check_warnings: {folder}: warnings {codes or 'none'}, expected "
              f"{expected or 'none'}", file=sys.stderr)
        for w in warnings:
            print(f"  {w['code']}: {w['message']}; {w['remedy']}", file=sys.stderr)
        return 1
    print(f"check_warnings: {folder}: {', '.join(codes) if codes else 'no warnings'}, as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
