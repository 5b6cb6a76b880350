#!/usr/bin/env python3
"""Check that no file of src/ or include/ is longer than a limit (one job per file).

    check_file_lengths.py SOURCE_DIR [LIMIT]

Every C++ source or header (.cpp, .hpp, .h) under SOURCE_DIR/src and SOURCE_DIR/include longer
than LIMIT lines (default 600) is printed as `file: N lines (limit LIMIT)`; the exit status is 1
when there is any, 0 otherwise (2 when SOURCE_DIR has neither folder).
"""

import os
import sys


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = argv[1]
    limit = int(argv[2]) if len(argv) > 2 else 600
    offences, seen = [], 0
    for top in ("src", "include"):
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".cpp", ".hpp", ".h")):
                    continue
                path = os.path.join(folder, name)
                with open(path, "rb") as f:
                    n = sum(1 for _ in f)
                seen += 1
                if n > limit:
                    offences.append((os.path.relpath(path, root), n))
    if seen == 0:
        print(f"check_file_lengths.py: no C++ file under {root}/src or {root}/include",
              file=sys.stderr)
        return 2
    for path, n in sorted(offences):
        print(f"{path}: {n} lines (limit {limit})")
    print(f"{seen} file(s) checked, {len(offences)} over {limit} lines")
    return 1 if offences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
