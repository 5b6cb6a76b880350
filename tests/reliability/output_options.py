#!/usr/bin/env python3
"""Outputs that fit (issue 27, item 2): -output_every, -output_fields, -output_compression and the
estimate of what a run writes, checked on solution.h5 and summary.json.

    output_options.py --thinshell EXE --mpiexec "MPIEXEC ARGS" --np N --check CHECK_OUTPUT.py
                      --workdir DIR --what every|fields|compression|estimate CASE.yaml [options]

every        CASE with -output_every 5 next to an ordinary run: solution.h5 holds exactly the
             steps 5, 10, ... and the last, equal to the ordinary run's, each summary.json step
             names its /steps/<h5_step> (or none), and check_output.py passes.
fields       CASE with -output_fields moment,membrane_force: those fields and no others in
             every step, the probes still report every field; an unknown name is exit 2.
(Runs on several ranks are compared to 1e-10, on one rank exactly.)
compression  CASE with -output_compression 4: the large datasets are chunked with shuffle and
             gzip, the values identical to an uncompressed run's; the sizes are printed.
estimate     CASE under a file size limit below what its estimate says solution.h5 will reach:
             exit 2 before the output folder exists, one error line with the numbers; and
             summary.json's "output" estimate of an ordinary run within 10 % of the file's size.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np


def fail(msg):
    sys.exit("FAIL: " + msg)


def run(cmd, expect=0, env=None):
    print("+", " ".join(cmd), flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=600, env=env)
    print(r.stdout[-2500:])
    if r.returncode != expect:
        fail(f"exit status {r.returncode}, expected {expect}")
    return r.stdout


def h5_steps(folder):
    with h5py.File(os.path.join(folder, "solution.h5"), "r") as f:
        n = int(f.attrs["num_steps"])
        return [(float(f[f"/steps/{k}"].attrs["load_factor"]),
                 np.array(f[f"/steps/{k}/displacement"]),
                 sorted(f[f"/steps/{k}"].keys())) for k in range(n)]


def summary(folder):
    with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--thinshell", required=True)
    ap.add_argument("--mpiexec", default="")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--check", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--what", required=True,
                    choices=("every", "fields", "compression", "estimate"))
    ap.add_argument("case")
    args, extra = ap.parse_known_args()
    launch = ([args.thinshell] if args.np == 1 else
              args.mpiexec.split() + ["-n", str(args.np), args.thinshell])
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)
    plain = os.path.join(args.workdir, "plain")
    out = os.path.join(args.workdir, args.what)
    py = sys.executable
    base = [args.case] + extra
    # Two runs on one rank are bitwise the same; on several, the parallel direct solver's
    # reductions may differ in round-off from run to run.
    rtol = 0.0 if args.np == 1 else 1e-10

    def same(a, b):
        return np.allclose(a, b, rtol=rtol, atol=rtol * float(np.abs(b).max(initial=0.0)))
    if args.what != "estimate":
        run(launch + base + ["-output", plain])
    if args.what == "every":
        run(launch + base + ["-output_every", "5", "-output", out])
        run([py, args.check, out])
        ref, got = h5_steps(plain), h5_steps(out)
        n = len(ref)
        want = [k for k in range(n) if (k + 1) % 5 == 0 or k == n - 1]
        if [lf for lf, _, _ in got] != [ref[k][0] for k in want]:
            fail(f"saved load factors {[lf for lf, _, _ in got]}, expected steps {want} of "
                 f"{[lf for lf, _, _ in ref]}")
        for (lf, u, _), k in zip(got, want):
            if not same(u, ref[k][1]):
                fail(f"saved step at load factor {lf} differs from the ordinary run's")
        steps = summary(out)["steps"]
        if len(steps) != n:
            fail(f"summary.json lists {len(steps)} steps, the ordinary run {n}")
        named = [k for k, st in enumerate(steps) if "h5_step" in st]
        if named != want:
            fail(f"summary.json names h5 steps for {named}, expected {want}")
        print(f"OK: {len(got)} of {n} steps saved ({[k + 1 for k in want]})")
    elif args.what == "fields":
        run(launch + base + ["-output_fields", "moment,membrane_force", "-output", out])
        run([py, args.check, out])
        allf = h5_steps(plain)[-1][2]
        for lf, _, names in h5_steps(out):
            fields = [n for n in names if n not in ("displacement", "edge_rotation",
                                                     "triangle_edge_rotation", "path_tangent",
                                                     "path_tangent_edge")]
            if sorted(fields) != ["membrane_force", "moment"]:
                fail(f"step at load factor {lf} holds {fields}")
        probes = summary(out)["steps"][-1]["probes"]
        ref_probes = summary(plain)["steps"][-1]["probes"]
        def flat(p):
            return np.array([x for name in sorted(p) for key in sorted(p[name])
                             if key not in ("point", "name")
                             for x in np.ravel(np.array(p[name][key], dtype=float))])
        if sorted(probes) != sorted(ref_probes) or any(
                sorted(probes[k]) != sorted(ref_probes[k]) for k in probes):
            fail("the probes do not report the same fields as without -output_fields")
        a, b = flat(probes), flat(ref_probes)
        if not np.allclose(a, b, rtol=1e-9, atol=1e-12 * np.abs(b).max()):
            fail("the probes' values differ from those without -output_fields")
        bad = os.path.join(args.workdir, "bad")
        text = run(launch + base + ["-output_fields", "moment,momnet", "-output", bad], expect=2)
        errors = [l for l in text.splitlines() if l.startswith("thinshell: error:")]
        if len(errors) != 1 or "momnet" not in errors[0] or "moment" not in errors[0]:
            fail(f"the error for an unknown field is not one line naming it and the fields: "
                 f"{errors}")
        if os.path.exists(bad) and os.listdir(bad):
            fail("exit 2 wrote into the output folder")
        print(f"OK: 2 of {len(allf)} datasets a step; unknown names rejected")
    elif args.what == "compression":
        run(launch + base + ["-output_compression", "4", "-output", out])
        run([py, args.check, out])
        run([py, args.check, plain, "--compare", out, "--rtol", str(rtol)])
        chunked = 0
        with h5py.File(os.path.join(out, "solution.h5"), "r") as f, \
                h5py.File(os.path.join(plain, "solution.h5"), "r") as g:
            def visit(name, obj):
                nonlocal chunked
                if not isinstance(obj, h5py.Dataset):
                    return
                a, b = obj[()], g[name][()]
                if not (np.array_equal(a, b) if a.dtype.kind != "f" else same(a, b)):
                    fail(f"{name} differs from the uncompressed run's")
                if obj.size >= 4096:
                    if obj.compression != "gzip" or not obj.shuffle or obj.chunks is None:
                        fail(f"{name} ({obj.size} values) is not chunked, shuffled and gzipped")
                    chunked += 1
                elif obj.compression is not None:
                    fail(f"{name} ({obj.size} values) is compressed")
            f.visititems(visit)
        if chunked == 0:
            fail("no dataset large enough to compress: use a finer mesh")
        a = os.path.getsize(os.path.join(plain, "solution.h5"))
        b = os.path.getsize(os.path.join(out, "solution.h5"))
        print(f"OK: {chunked} datasets compressed, {a} -> {b} bytes ({b / a:.3f})")
    else:
        run(launch + base + ["-output", plain])
        est = summary(plain)["output"]
        size = os.path.getsize(os.path.join(plain, "solution.h5"))
        if not 0.9 * size <= est["file_bytes_estimate"] <= 1.1 * size:
            fail(f"the estimate {est['file_bytes_estimate']} is not within 10 % of solution.h5's "
                 f"{size} bytes")
        limit = int(0.7 * est["file_bytes_estimate"])
        wrap = [py, "-c", "import os, resource, sys; resource.setrlimit(resource.RLIMIT_FSIZE, "
                f"({limit}, {limit})); os.execv(sys.argv[1], sys.argv[1:])"]
        launch_lim = args.mpiexec.split() + ["-n", str(args.np)] + wrap + [args.thinshell]
        env = dict(os.environ, OMPI_MCA_btl="self,tcp")
        text = run(launch_lim + base + ["-output", out], expect=2, env=env)
        errors = [l for l in text.splitlines() if l.startswith("thinshell: error:")]
        if len(errors) != 1 or "file size limit" not in errors[0] or "-output_every" not in \
                errors[0]:
            fail(f"expected one error line with the limit and what to change: {errors}")
        if os.path.exists(out):
            fail("exit 2, but the output folder was created")
        print(f"OK: estimate {est['file_bytes_estimate']:.0f} bytes for a {size}-byte file; "
              f"{errors[0]}")


if __name__ == "__main__":
    main()
