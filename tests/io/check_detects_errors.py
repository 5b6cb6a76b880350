#!/usr/bin/env python3
"""tools/check_output.py must reject broken output: copy a good folder, break one thing at a time,
and expect exit status 1 with a message.

    check_detects_errors.py CHECK_OUTPUT_PY GOOD_DIR WORK_DIR
"""

import json
import os
import shutil
import subprocess
import sys

import h5py

check, good, work = sys.argv[1:4]


def edit_json(d, fn):
    p = os.path.join(d, "summary.json")
    with open(p) as f:
        s = json.load(f)
    fn(s)
    with open(p, "w") as f:
        json.dump(s, f)


def edit_text(d, name, old, new):
    p = os.path.join(d, name)
    with open(p) as f:
        t = f.read()
    assert old in t, (name, old)
    with open(p, "w") as f:
        f.write(t.replace(old, new, 1))


def edit_h5(d, fn):
    with h5py.File(os.path.join(d, "solution.h5"), "r+") as f:
        fn(f)


def probe_off(s):
    p = next(iter(s["steps"][0]["probes"].values()))
    p["displacement"][1] += 1e-9


def drop_step(f):
    del f["/steps/2"]


def bad_index(f):
    t = f["/topology/triangles"]
    t[0, 0] = len(f["/geometry/coordinates"])


def move_vertex(f):
    x = f["/geometry/coordinates"]
    x[3, 0] += 1e-3


def lf_attr(f):
    f["/steps/1"].attrs["load_factor"] = 0.7


def nan_text(d):
    edit_text(d, "summary.json", '"energy": -0.2', '"energy": NaN')


cases = {
    "probe value off by 1e-9": lambda d: edit_json(d, probe_off),
    "summary step unconverged": lambda d: edit_json(
        d, lambda s: s["steps"][2].__setitem__("converged", False)),
    "summary key missing": lambda d: edit_json(d, lambda s: s.pop("timing")),
    "mesh count wrong": lambda d: edit_json(d, lambda s: s["mesh"].__setitem__("vertices", 1)),
    "NaN in JSON": nan_text,
    "XDMF time differs": lambda d: edit_text(d, "solution.xdmf", '<Time Value="0.75"/>',
                                             '<Time Value="0.7"/>'),
    "XDMF dimensions wrong": lambda d: edit_text(d, "solution.xdmf", 'NumberType="Int" Precision="8"',
                                                 'NumberType="Int" Precision="4"'),
    "XDMF reference missing": lambda d: edit_text(d, "solution.xdmf", "/steps/1/displacement",
                                                  "/steps/9/displacement"),
    "h5 step missing": lambda d: edit_h5(d, drop_step),
    "h5 triangle index out of range": lambda d: edit_h5(d, bad_index),
    "h5 load factor attribute": lambda d: edit_h5(d, lf_attr),
    "temporary file left": lambda d: open(os.path.join(d, "solution.h5.tmp"), "w").close(),
}

failures = 0
for name, breaker in cases.items():
    d = os.path.join(work, "broken")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(good, d)
    breaker(d)
    r = subprocess.run([sys.executable, check, d, "--quiet"], capture_output=True, text=True)
    ok = r.returncode == 1 and "FAILED" in r.stderr
    print(f"{'ok ' if ok else 'MISSED'} {name}: exit {r.returncode}: {r.stderr.strip()}")
    failures += not ok

# --compare must see a moved vertex and a changed displacement.
for name, breaker in {"compare: moved vertex": lambda d: edit_h5(d, move_vertex),
                      "compare: displacement": lambda d: edit_h5(
                          d, lambda f: f["/steps/0/displacement"].__setitem__(
                              (5, 1), f["/steps/0/displacement"][5, 1] + 1e-6))}.items():
    d = os.path.join(work, "broken")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(good, d)
    breaker(d)
    r = subprocess.run([sys.executable, check, good, "--compare", d, "--rtol", "1e-9",
                        "--probe-tol", "1", "--quiet"], capture_output=True, text=True)
    ok = r.returncode == 1 and "FAILED" in r.stderr
    print(f"{'ok ' if ok else 'MISSED'} {name}: exit {r.returncode}: {r.stderr.strip()}")
    failures += not ok

shutil.rmtree(os.path.join(work, "broken"), ignore_errors=True)
print(f"{len(cases) + 2 - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
