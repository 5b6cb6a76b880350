#!/usr/bin/env python3
"""tools/check_output.py must reject broken output: copy a good folder, break one thing at a time,
and expect exit status 1 with a message.

    check_detects_errors.py CHECK_OUTPUT_PY GOOD_DIR WORK_DIR [--resultants]

GOOD_DIR is the folder of tests/io's writer test (generic fields), or with --resultants a
thinshell run with -model_bending morley and probes (the stress resultants and edge rotations).
"""

import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

check, good, work = sys.argv[1:4]
resultants = "--resultants" in sys.argv[4:]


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


def set_h5(path, fn):
    """Replace dataset `path` by fn(its values)."""
    def edit(f):
        v = fn(f[path][()])
        del f[path]
        f[path] = v
    return edit


def probe_cell_off(key):
    def edit(s):
        p = next(p for p in s["steps"][-1]["probes"].values() if key in p)
        v = p[key]
        if isinstance(v[0], list):
            v[0][0] += 1e-6 * max(abs(c) for row in v for c in row)
        else:
            v[0] += 1e-6 * max(abs(c) for c in v)
    return edit


def drop_attribute(d, name):
    p = os.path.join(d, "solution.xdmf")
    with open(p) as f:
        t = f.read()
    start = t.index(f'<Attribute Name="{name}"')
    end = t.index("</Attribute>", start) + len("</Attribute>")
    with open(p, "w") as f:
        f.write(t[:start] + t[end:])


def asymmetric(a):
    a = a.copy()
    a[:, 0, 1] += 1e-6 * np.abs(a).max()
    return a


def off_plane(a):
    # Symmetric, but not tangent: a normal-tangent component (the plates lie in z = 0).
    a = a.copy()
    a[:, 0, 2] += 1e-6 * np.abs(a).max()
    a[:, 2, 0] = a[:, 0, 2]
    return a


def scaled(c):
    return lambda a: a * c


generic_cases = {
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
    "h5 field not in the XDMF": lambda d: drop_attribute(d, "cell_scalar"),
    "probe cell value off": lambda d: edit_json(d, probe_cell_off("cell_tensor")),
    "cell field non-finite": lambda d: edit_h5(d, set_h5("/steps/1/cell_scalar",
                                                         lambda a: a * np.nan)),
}

# A thinshell run's stress resultants and edge rotations (-model_bending morley).
resultant_cases = {
    "moment not symmetric": lambda d: edit_h5(d, set_h5("/steps/0/moment", asymmetric)),
    "membrane force not tangent": lambda d: edit_h5(d, set_h5("/steps/0/membrane_force",
                                                              off_plane)),
    "von Mises off": lambda d: edit_h5(d, set_h5("/steps/0/von_mises_top", scaled(1 + 1e-6))),
    # (von Mises scaled with it, so that only the relation to N and M is wrong)
    "top stress not N/t + 6M/t^2": lambda d: (
        edit_h5(d, set_h5("/steps/0/stress_top", scaled(1 + 1e-6))),
        edit_h5(d, set_h5("/steps/0/von_mises_top", scaled(1 + 1e-6)))),
    "one resultant missing": lambda d: (drop_attribute(d, "stress_bottom"),
                                        edit_h5(d, lambda f: f.__delitem__(
                                            "/steps/0/stress_bottom"))),
    "probe moment off": lambda d: edit_json(d, probe_cell_off("moment")),
    "probe membrane force off": lambda d: edit_json(d, probe_cell_off("membrane_force")),
    "triangle edge rotation differs": lambda d: edit_h5(d, set_h5(
        "/steps/0/triangle_edge_rotation", lambda a: a + 1e-9)),
    "triangle edges wrong": lambda d: edit_h5(d, set_h5("/topology/triangle_edges",
                                                        lambda a: a[:, [1, 2, 0]])),
}
cases = resultant_cases if resultants else generic_cases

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

# --compare must see a moved vertex, a changed displacement and a changed field.
field = "/steps/0/moment" if resultants else "/steps/0/cell_scalar"
compare_cases = {
    "compare: moved vertex": lambda d: edit_h5(d, move_vertex),
    "compare: displacement": lambda d: edit_h5(
        d, lambda f: f["/steps/0/displacement"].__setitem__(
            (5, 1), f["/steps/0/displacement"][5, 1] + 1e-6)),
    "compare: field": lambda d: edit_h5(d, set_h5(field, scaled(1 + 1e-6))),
}
if resultants:  # every resultant is cross-checked within a folder; the generic run covers this
    compare_cases = {}
for name, breaker in compare_cases.items():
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
print(f"{len(cases) + len(compare_cases) - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
