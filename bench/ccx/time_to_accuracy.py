#!/usr/bin/python3
"""Time to accuracy: thinshell against CalculiX (ccx 2.20) on three reference problems.

usage:
  bench/ccx/time_to_accuracy.py [--cases plate_ss,plate_clamped,scordelis_lo]
                                [--targets 1e-2,1e-3] [--repeat 3] [--quick] [--out DIR]
                                [--codes ccx,thinshell] [--elements S8R,S6]
                                [--max-run-seconds 60] [--keep DIR]

What it measures: the wall time of ONE process (one ccx run, one thinshell run; no MPI, one
thread) to reach a stated accuracy, the true relative error |computed - reference| / |reference|
against the published reference of the case, for the targets 1 % and 0.1 %.

Cases (the thinshell example files; material, thickness, load, probe point and reference are
read from them):
  plate_ss       examples/plate_simply_supported.yaml  simply supported square, uniform pressure
  plate_clamped  examples/plate_clamped.yaml           clamped square, uniform pressure
  scordelis_lo   examples/scordelis_lo.yaml            Scordelis-Lo roof, quarter model, self weight

Rows recorded per case and target:
  ccx S8R, ccx S6      gmsh meshes of the case's .geo (8-node serendipity quads, recombined; 6-node
                       triangles) at a sequence of sizes h, an .inp written here, `ccx -i job`
  thinshell uniform    `build/thinshell CASE.yaml -mesh_size h -output DIR` at a sequence of h
  thinshell -accuracy  `build/thinshell CASE.yaml -accuracy TOL -output DIR` for TOL = target: the
                       run's own refinement loop; its true error is that of the answer it reports
                       (summary.json accuracy.answer where given, else accuracy.extrapolated, else
                       accuracy.finest); the row also gives its own error bar
                       (accuracy.estimated_error), the true errors of its finest and extrapolated
                       values, and whether the true error met the target. thinshell runs from a
                       copy of the executable taken at the start (others rebuild it meanwhile).

The rule (uniform mesh sequences): the time to a target is the wall time of the smallest mesh of
the sequence whose true error is below the target AND the errors of every finer mesh of the
sequence are below it too (a mesh that is right by a crossing of zero does not count). The
sequence stops once the finest target has held on --confirm (2) consecutive meshes, or once a run
takes more than --max-run-seconds, or after --max-meshes meshes; a target not reached is reported
as such (with the best error seen). Every mesh is run once; the meshes that the rule selects are
then run --repeat times in all and the best (smallest) wall time is kept. Each ccx run is timed
with time.perf_counter around the ccx process in a fresh temporary folder (gmsh's meshing time is
recorded apart, in the CSV, since ccx reads a ready mesh while thinshell meshes the .geo itself
inside its timed process); each thinshell run around the thinshell process.

One process: OMP_NUM_THREADS=1, CCX_NPROC_EQUATION_SOLVER=1 (and the other CCX_NPROC_* = 1) for
ccx; thinshell runs as an MPI singleton (no mpiexec) with OMPI_ALLOW_RUN_AS_ROOT=1,
OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 and OMP_NUM_THREADS=1.

Output: a markdown table (printed, and written to DIR/<date>.md), DIR/<date>.csv (one line per
mesh run), DIR/<date>.json, and DIR/<date>_<case>.png (error against wall time) when matplotlib is
there. DIR defaults to bench/ccx/results. Also the ratio thinshell / best ccx per case and target.

CalculiX missing: the script says how to install it (apt-get install -y calculix-ccx) and exits 0
with a 'skipped' message. --quick: the first 5 meshes of each sequence, one repeat, a 10 s cap,
and the -accuracy runs started from the sequence's coarsest h (-mesh_size): a smoke run of every
path, not a measurement.

Documentation: docs/verification/calculix.md.
"""

import argparse
import csv
import datetime
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

try:
    import yaml
except ImportError:
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != \
            os.path.realpath("/usr/bin/python3") and not os.environ.get("TTA_REEXEC"):
        os.environ["TTA_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    sys.exit("time_to_accuracy.py: error: PyYAML is missing (apt-get install python3-yaml)")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# The unit squares' mesh sizes: ccx (both elements), thinshell. (gmsh makes the same mesh at
# 1/3 as at 1/4: ceil(1 / h) intervals with rounding.)
PLATE_H_CCX = [1 / 2, 1 / 4, 1 / 6, 1 / 8, 1 / 12, 1 / 16, 1 / 24, 1 / 32, 1 / 48, 1 / 64, 1 / 96,
               1 / 128]
PLATE_H_TS = [1 / 8, 1 / 11, 1 / 16, 1 / 23, 1 / 32, 1 / 45, 1 / 64, 1 / 90, 1 / 128, 1 / 181,
              1 / 256]
COMP = {"x": 0, "y": 1, "z": 2}

# --------------------------------------------------------------------------------------------
# The cases. Material, load, probe and reference come from the yaml; the supports are translated
# here by hand (and checked against the yaml's bc block, so that a changed example is noticed).
#
# CalculiX shell supports (ccx manual, S8 and S8R): a translational dof fixed at a shell node
# holds the mean of the node's expanded nodes (a hinge); a rotational dof (4-6) becomes a mean
# rotation MPC on the expanded nodes, never to be imposed about the drilling axis (the shell
# normal) unless all three are. Where Kirchhoff-Love theory ties a rotation to a held
# displacement (w = 0 along an edge: no slope along the edge), that rotation is held too, which
# makes the shear-deformable ccx model converge to the Kirchhoff-Love answer up to its O((t/a)^2)
# shear correction instead of leaving a boundary layer:
#   plate_ss       dofs 1-3 on the edges, and the rotation about the edge's normal
#                  (x = 0, 1: dof 4; y = 0, 1: dof 5): a "hard" simple support
#   plate_clamped  dofs 1-6 on the edges
#   scordelis_lo   diaphragm (y = 0): u_x, u_z (1, 3) and the rotation about the axis y (5);
#                  crown (x = 0, symmetry): u_x (1), rotation about y (5) (about z: drilling);
#                  midspan (y = 25, symmetry): u_y (2), rotation about x (4): the MPC of a
#                  rotation about x on a node whose normal n lies in the x-z plane holds the
#                  difference of u_y across the thickness, i.e. the rotation about the hoop
#                  direction (n is never along x: |n_x| <= sin 40 deg).
# Not used, and why: the symmetry in a cylindrical *TRANSFORM (local radial, hoop, axial): ccx
# does not hold transformed SPCs exactly at expanded shell nodes (u_axial ~ 1e-5 left at the
# midspan's corner nodes, the answer drifting 0.4 % softer under refinement); the soft diaphragm
# and soft simple support (translations only): see docs/verification/calculix.md.
# --------------------------------------------------------------------------------------------
CASES = {
    "plate_ss": {
        "yaml": "examples/plate_simply_supported.yaml",
        "expect_bc": {"pinned": "boundary"},
        # a hard simple support: w = 0 and, as Kirchhoff's w = 0 along an edge implies, no
        # rotation about the edge's normal (x = 0, 1: about x; y = 0, 1: about y). The soft one
        # (dofs 1-3 only) leaves a shear boundary layer: its center deflection converges to
        # +0.8 % above the Kirchhoff value at t/a = 0.01 (see docs/verification/calculix.md).
        "ccx_bc": [("boundary", (1, 2, 3)), ("left", (4,)), ("right", (4,)),
                   ("bottom", (5,)), ("top", (5,))],
        "normal": lambda x: (0.0, 0.0, 1.0),
        "h_ccx": PLATE_H_CCX,
        "h_ts": PLATE_H_TS,
    },
    "plate_clamped": {
        "yaml": "examples/plate_clamped.yaml",
        "expect_bc": {"clamped": "boundary"},
        "ccx_bc": [("boundary", (1, 2, 3, 4, 5, 6))],
        "normal": lambda x: (0.0, 0.0, 1.0),
        "h_ccx": PLATE_H_CCX,
        "h_ts": PLATE_H_TS,
    },
    "scordelis_lo": {
        "yaml": "examples/scordelis_lo.yaml",
        "expect_bc": {"fix_x": "diaphragm", "fix_z": "diaphragm", "symmetry_y": "midspan",
                      "symmetry_x": "crown"},
        "ccx_bc": [("diaphragm", (1, 3, 5)), ("crown", (1, 5)), ("midspan", (2, 4))],
        # outward (away from the axis)
        "normal": lambda x: (x[0], 0.0, x[2]),
        "h_ccx": [6.0, 4.0, 3.0, 2.0, 1.5, 1.0, 0.75, 0.5, 0.35, 0.25],
        "h_ts": [2.0, 1.4, 1.0, 0.7, 0.5, 0.35, 0.25, 0.18, 0.125, 0.09],
    },
}
QUICK_N = 5   # --quick: the first meshes of each sequence only
OWN_TEMP = []  # temporary work folders of this run (removed at exit, also on an error)


def die(msg):
    sys.exit(f"time_to_accuracy.py: error: {msg}")


def note(msg):
    print(msg, flush=True)


# --------------------------------------------------------------------------------------------
# case files
# --------------------------------------------------------------------------------------------
def vec3(s):
    if isinstance(s, (list, tuple)):
        return [float(v) for v in s]
    return [float(v) for v in str(s).split(",")]


def load_case(name):
    spec = CASES[name]
    path = os.path.join(ROOT, spec["yaml"])
    with open(path) as f:
        y = yaml.safe_load(f)
    case = {"name": name, "yaml": path, "spec": spec}
    case["geo"] = os.path.normpath(os.path.join(os.path.dirname(path), y["mesh"]["file"]))
    m = y["material"]
    case["E"], case["nu"], case["t"] = float(m["E"]), float(m["nu"]), float(m["thickness"])
    bc = {k: str(v) for k, v in (y.get("bc") or {}).items()}
    if bc != spec["expect_bc"]:
        die(f"{spec['yaml']}: bc {bc} is not the {spec['expect_bc']} this script translates "
            "for CalculiX (update CASES in the script)")
    load = y.get("load") or {}
    case["pressure"] = float(load.get("pressure", 0.0))
    case["traction"] = vec3(load.get("traction", "0,0,0"))
    if set(load) - {"pressure", "traction"}:
        die(f"{spec['yaml']}: load {sorted(load)}: only pressure and traction are translated")
    ref = y["reference"]
    case["probe"] = str(ref["probe"])
    case["component"] = str(ref.get("component", "z"))
    case["ref"] = float(ref["value"])
    case["ref_source"] = str(ref.get("source", ""))
    case["probe_point"] = vec3(y[f"probe_{case['probe']}"])
    return case


def true_error(value, ref):
    return (value - ref) / abs(ref)


# --------------------------------------------------------------------------------------------
# CalculiX
# --------------------------------------------------------------------------------------------
def gmsh_mesh(geo, h, element, out):
    """Mesh the .geo with the gmsh CLI: second order, serendipity quads (S8R) or 6-node
    triangles (S6), every point's size overridden by h (as thinshell's -mesh_size does)."""
    cmd = ["gmsh", geo, "-2", "-order", "2", "-format", "msh2", "-o", out,
           "-setnumber", "Mesh.MeshSizeFromPoints", "0",
           "-setnumber", "Mesh.MeshSizeMax", repr(h),
           "-setnumber", "Mesh.MeshSizeMin", "0"]
    if element == "S8R":
        cmd += ["-setnumber", "Mesh.SecondOrderIncomplete", "1",
                "-setnumber", "Mesh.RecombineAll", "1",
                "-setnumber", "Mesh.RecombinationAlgorithm", "1"]   # blossom
    t0 = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0 or not os.path.exists(out):
        raise RuntimeError("gmsh failed: " + " ".join(cmd) + "\n" + r.stdout[-2000:])
    return dt


def read_msh2(path):
    """Nodes, 2-D elements and the node sets of the physical groups of an ASCII .msh 2.2."""
    names, nodes, elems, groups = {}, {}, [], {}
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        s = lines[i].strip()
        if s == "$PhysicalNames":
            n = int(lines[i + 1])
            for j in range(n):
                d, tag, nm = lines[i + 2 + j].split(maxsplit=2)
                names[(int(d), int(tag))] = nm.strip().strip('"')
            i += n + 2
        elif s == "$Nodes":
            n = int(lines[i + 1])
            for j in range(n):
                p = lines[i + 2 + j].split()
                nodes[int(p[0])] = (float(p[1]), float(p[2]), float(p[3]))
            i += n + 2
        elif s == "$Elements":
            n = int(lines[i + 1])
            dim_of = {15: 0, 1: 1, 8: 1, 2: 2, 3: 2, 9: 2, 16: 2, 10: 2}
            for j in range(n):
                p = [int(v) for v in lines[i + 2 + j].split()]
                etype, ntags = p[1], p[2]
                phys = p[3] if ntags > 0 else 0
                conn = p[3 + ntags:]
                dim = dim_of.get(etype)
                if dim is None:
                    raise RuntimeError(f"{path}: element type {etype} not handled")
                nm = names.get((dim, phys))
                if nm is not None:
                    groups.setdefault(nm, set()).update(conn)
                if dim == 2:
                    elems.append((etype, conn))
            i += n + 2
        else:
            i += 1
    return nodes, elems, groups


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def orient(nodes, elems, normal):
    """Turn every element so that its normal points along normal(x) (ccx builds its shell
    normals from the node order; mixed orientations would make knots)."""
    out, flipped = [], 0
    for etype, c in elems:
        if etype == 16:
            x = [nodes[k] for k in c[:4]]
            nrm = cross(sub(x[2], x[0]), sub(x[3], x[1]))
            centre = tuple(sum(p[i] for p in x) / 4 for i in range(3))
            if dot(nrm, normal(centre)) < 0:
                c = [c[0], c[3], c[2], c[1], c[7], c[6], c[5], c[4]]
                flipped += 1
        elif etype == 9:
            x = [nodes[k] for k in c[:3]]
            nrm = cross(sub(x[1], x[0]), sub(x[2], x[0]))
            centre = tuple(sum(p[i] for p in x) / 3 for i in range(3))
            if dot(nrm, normal(centre)) < 0:
                c = [c[0], c[2], c[1], c[5], c[4], c[3]]
                flipped += 1
        else:
            raise RuntimeError(f"element type {etype}: not a second-order quad or triangle")
        out.append((etype, c))
    return out, flipped


def nearest_node(nodes, point, used):
    best, bd = None, float("inf")
    for k in used:
        d = math.dist(nodes[k], point)
        if d < bd:
            best, bd = k, d
    return best, bd


def write_inp(case, msh, inp, element):
    nodes, elems, groups = read_msh2(msh)
    want = {"S8R": 16, "S6": 9}[element]
    types = {e[0] for e in elems}
    if types != {want}:
        raise RuntimeError(f"{msh}: element types {sorted(types)}, wanted only {want} for "
                           f"{element} (the recombination left triangles?)")
    elems, _ = orient(nodes, elems, case["spec"]["normal"])
    used = sorted({k for _, c in elems for k in c})
    probe, dist = nearest_node(nodes, case["probe_point"], used)
    if dist > 1e-6 * max(1.0, max(abs(v) for v in case["probe_point"])):
        raise RuntimeError(f"probe point {case['probe_point']} is no mesh node (nearest at "
                           f"{dist:.3g})")
    L = []
    L.append(f"** {case['name']}, {element}, written by bench/ccx/time_to_accuracy.py")
    L.append("*NODE, NSET=NALL")
    for k in used:
        x = nodes[k]
        L.append(f"{k}, {x[0]!r}, {x[1]!r}, {x[2]!r}")
    L.append(f"*ELEMENT, TYPE={element}, ELSET=EALL")
    for i, (_, c) in enumerate(elems, 1):
        # at most 16 entries per line in ccx; 9 (S8R) or 7 (S6) here
        L.append(f"{i}, " + ", ".join(str(k) for k in c))
    spec = case["spec"]
    for g in dict.fromkeys(g for g, _ in spec["ccx_bc"]):
        ids = group_nodes(groups, g, msh)
        if not ids:
            continue
        L.append(f"*NSET, NSET={nset_name(g)}")
        L += chunk_ids(sorted(ids))
    L.append("*NSET, NSET=NPROBE")
    L.append(str(probe))
    L.append("*MATERIAL, NAME=MAT")
    L.append("*ELASTIC")
    L.append(f"{case['E']!r}, {case['nu']!r}")
    g = case["traction"]
    gmag = math.sqrt(dot(g, g))
    if gmag > 0:
        # a dead load per unit (mid-surface) area = rho * t * gravity: rho = |g| / t, gravity 1
        L.append("*DENSITY")
        L.append(f"{gmag / case['t']!r}")
    L.append("*SHELL SECTION, ELSET=EALL, MATERIAL=MAT")
    L.append(f"{case['t']!r}")
    L.append("*BOUNDARY")
    for grp, dofs in spec["ccx_bc"]:
        if not group_nodes(groups, grp, msh):
            continue
        for d in dofs:
            L.append(f"{nset_name(grp)}, {d}, {d}")
    L.append("*STEP")
    L.append("*STATIC")
    if case["pressure"]:
        # thinshell's pressure acts along the shell's normal (+z on these plates: the reference
        # deflection is positive); so does a positive ccx P on a shell ("a positive value
        # corresponds to a pressure load in normal direction"; checked: P > 0 on elements whose
        # normal is +z deflects the plate to +z). The elements are oriented above.
        L.append("*DLOAD")
        L.append(f"EALL, P, {case['pressure']!r}")
    if gmag > 0:
        L.append("*DLOAD")
        L.append(f"EALL, GRAV, 1.0, {g[0] / gmag!r}, {g[1] / gmag!r}, {g[2] / gmag!r}")
    L.append("*NODE PRINT, NSET=NPROBE, GLOBAL=YES")
    L.append("U")
    L.append("*END STEP")
    with open(inp, "w") as f:
        f.write("\n".join(L) + "\n")
    return {"nodes": len(used), "elements": len(elems), "probe_node": probe}


def group_nodes(groups, name, msh):
    if name not in groups:
        raise RuntimeError(f"{msh}: no physical group {name}")
    return groups[name]


def nset_name(name):
    return "N" + name.upper()


def chunk_ids(ids, n=12):
    return [", ".join(str(k) for k in ids[i:i + n]) + ("," if i + n < len(ids) else "")
            for i in range(0, len(ids), n)]


def ccx_env():
    env = dict(os.environ)
    for k in ("OMP_NUM_THREADS", "CCX_NPROC_EQUATION_SOLVER", "CCX_NPROC_STIFFNESS",
              "CCX_NPROC_RESULTS", "NUMBER_OF_CPUS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        env[k] = "1"
    return env


def run_ccx_once(inp, keep=None):
    """One ccx process in a fresh folder; returns (seconds, displacement, equations)."""
    d = tempfile.mkdtemp(prefix="tta_ccx_")
    try:
        shutil.copy(inp, os.path.join(d, "job.inp"))
        t0 = time.perf_counter()
        r = subprocess.run(["ccx", "-i", "job"], cwd=d, env=ccx_env(), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        dt = time.perf_counter() - t0
        out = r.stdout
        dat = os.path.join(d, "job.dat")
        if r.returncode != 0 or not os.path.exists(dat) or "*ERROR" in out:
            raise RuntimeError("ccx failed:\n" + out[-3000:])
        with open(dat) as f:
            text = f.read()
        m = re.search(r"displacements \(vx,vy,vz\).*?\n\s*\n\s*(\d+)\s+(\S+)\s+(\S+)\s+(\S+)",
                      text, re.S)
        if not m:
            raise RuntimeError("no displacement in job.dat:\n" + text[-2000:])
        u = [float(m.group(i)) for i in (2, 3, 4)]
        m = re.search(r"number of equations\s*\n\s*(\d+)", out)
        neq = int(m.group(1)) if m else None
        if keep:
            os.makedirs(keep, exist_ok=True)
            for fn in ("job.dat", "job.inp"):
                shutil.copy(os.path.join(d, fn), os.path.join(keep, fn))
            with open(os.path.join(keep, "ccx.log"), "w") as f:
                f.write(out)
        return dt, u, neq
    finally:
        shutil.rmtree(d, ignore_errors=True)


# --------------------------------------------------------------------------------------------
# thinshell
# --------------------------------------------------------------------------------------------
def ts_env():
    env = dict(os.environ)
    env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
                "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"})
    return env


def run_thinshell_once(exe, case, args, outdir):
    shutil.rmtree(outdir, ignore_errors=True)
    cmd = [exe, case["yaml"]] + args + ["-output", outdir]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, env=ts_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    dt = time.perf_counter() - t0
    summ = os.path.join(outdir, "summary.json")
    if not os.path.exists(summ):
        raise RuntimeError(f"thinshell failed (status {r.returncode}): " + " ".join(cmd) +
                           "\n" + r.stdout[-3000:])
    with open(summ) as f:
        s = json.load(f)
    return dt, s, r.returncode, r.stdout


# --------------------------------------------------------------------------------------------
# sequences and the rule
# --------------------------------------------------------------------------------------------
def time_to_target(runs, target):
    """Index of the smallest mesh whose error and every finer mesh's error are below target."""
    idx = None
    for i in range(len(runs) - 1, -1, -1):
        e = runs[i].get("error")
        if e is None or abs(e) >= target:
            break
        idx = i
    return idx


def sweep(label, hs, run_one, targets, args):
    """Run the meshes of hs in order (once each) until the stop rule; then repeat the selected
    meshes. run_one(h, i) -> dict with error, seconds, ... (or raises)."""
    runs = []
    finest = min(targets)
    for i, h in enumerate(hs):
        try:
            r = run_one(h, i)
        except Exception as ex:  # noqa: BLE001  (a failed mesh ends the sequence, recorded)
            note(f"  {label} h={h:.4g}: FAILED: {str(ex).splitlines()[0]}")
            runs.append({"h": h, "error": None, "seconds": None, "failed": str(ex)[:500]})
            break
        r["h"] = h
        r["times"] = [r["seconds"]]
        runs.append(r)
        note(f"  {label} h={h:.4g}: {r.get('size', '')} error {r['error']:+.3e}  "
             f"{r['seconds']:.3f} s")
        tail = runs[-args.confirm:]
        if len(tail) == args.confirm and all(x.get("error") is not None and
                                              abs(x["error"]) < finest for x in tail):
            break
        if r["seconds"] > args.max_run_seconds:
            note(f"  {label}: stopped: the run took more than {args.max_run_seconds} s")
            break
    selected = sorted({i for t in targets for i in [time_to_target(runs, t)] if i is not None})
    for i in selected:
        for _ in range(args.repeat - 1):
            try:
                r = run_one(runs[i]["h"], i)
            except Exception as ex:  # noqa: BLE001  (keep the times that were measured)
                note(f"  {label} h={runs[i]['h']:.4g}: a repeat FAILED: {str(ex).splitlines()[0]}")
                break
            runs[i]["times"].append(r["seconds"])
        runs[i]["seconds"] = min(runs[i]["times"])
    return runs


# --------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n", 1)[1])
    ap.add_argument("--cases", default="plate_ss,plate_clamped,scordelis_lo")
    ap.add_argument("--targets", default="1e-2,1e-3")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs of a selected mesh (best)")
    ap.add_argument("--quick", action="store_true", help="a fast smoke run")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "ccx", "results"))
    ap.add_argument("--codes", default="ccx,thinshell")
    ap.add_argument("--elements", default="S8R,S6")
    ap.add_argument("--thinshell-modes", default="uniform,accuracy")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "thinshell"))
    ap.add_argument("--confirm", type=int, default=2,
                    help="consecutive meshes below the finest target that end a sequence")
    ap.add_argument("--max-run-seconds", type=float, default=60.0,
                    help="a sequence stops after a run slower than this")
    ap.add_argument("--max-meshes", type=int, default=0, help="meshes per sequence (0: all)")
    ap.add_argument("--keep", default="", help="keep the meshes, inputs and outputs here")
    ap.add_argument("--date", default=datetime.date.today().isoformat(),
                    help="name of the result files")
    args = ap.parse_args()

    alias = {os.path.splitext(os.path.basename(v["yaml"]))[0]: k for k, v in CASES.items()}
    cases = [alias.get(c, c) for c in args.cases.split(",") if c]
    for c in cases:
        if c not in CASES:
            die(f"unknown case {c} (known: {', '.join(CASES)})")
    targets = sorted((float(t) for t in args.targets.split(",")), reverse=True)
    codes = set(args.codes.split(","))
    elements = [e for e in args.elements.split(",") if e]
    modes = set(args.thinshell_modes.split(","))
    if args.quick:
        args.repeat = 1
        args.max_run_seconds = min(args.max_run_seconds, 10.0)
        args.max_meshes = args.max_meshes or QUICK_N
    if "ccx" in codes:
        missing = [p for p in ("ccx", "gmsh") if shutil.which(p) is None]
        if missing:
            note(f"skipped: {' and '.join(missing)} not found. CalculiX 2.20 is the Debian "
                 "package calculix-ccx: apt-get install -y calculix-ccx (gmsh: apt-get install "
                 "-y gmsh); then run this again.")
            return 0
    if "thinshell" in codes and not os.access(args.exe, os.X_OK):
        die(f"{args.exe}: no thinshell executable (build it: cmake --build build)")

    args.load_start = loadavg()
    args.started = datetime.datetime.now().isoformat(timespec="seconds")
    work = args.keep
    if not work:
        work = tempfile.mkdtemp(prefix="tta_")
        OWN_TEMP.append(work)
    os.makedirs(work, exist_ok=True)
    if "thinshell" in codes:
        exe = snapshot_exe(args.exe, work)
        args.exe_built = datetime.datetime.fromtimestamp(
            os.path.getmtime(args.exe)).isoformat(timespec="seconds")
    else:
        exe = args.exe
    rows, allruns = [], []
    ccx_version = ""
    if "ccx" in codes:
        r = subprocess.run(["ccx", "-v"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True)
        m = re.search(r"Version\s+(\S+)", r.stdout)
        ccx_version = m.group(1) if m else "?"

    for cname in cases:
        case = load_case(cname)
        spec = case["spec"]
        note(f"== {cname}: reference {case['component']} = {case['ref']:.6g} at probe "
             f"{case['probe']} ({case['ref_source']})")
        comp = COMP[case["component"]]

        def cut(hs):
            return hs[:args.max_meshes] if args.max_meshes else hs

        if "ccx" in codes:
            for el in elements:
                def run_one(h, i, el=el):
                    d = os.path.join(work, cname, f"ccx_{el}", f"h{i:02d}")
                    os.makedirs(d, exist_ok=True)
                    msh, inp = os.path.join(d, "mesh.msh"), os.path.join(d, "job.inp")
                    if not os.path.exists(inp):
                        tm = gmsh_mesh(case["geo"], h, el, msh)
                        info = write_inp(case, msh, inp, el)
                        with open(os.path.join(d, "info.json"), "w") as f:
                            json.dump(dict(info, gmsh_seconds=tm), f)
                    with open(os.path.join(d, "info.json")) as f:
                        info = json.load(f)
                    dt, u, neq = run_ccx_once(inp, keep=d if args.keep else None)
                    val = u[comp]
                    return {"code": "ccx", "variant": el, "seconds": dt, "value": val,
                            "error": true_error(val, case["ref"]), "unknowns": neq,
                            "nodes": info["nodes"], "elements": info["elements"],
                            "mesh_seconds": info["gmsh_seconds"],
                            "size": f"{info['elements']} el, {neq} eq"}
                runs = sweep(f"ccx {el}", cut(spec["h_ccx"]), run_one, targets, args)
                record(rows, allruns, cname, "ccx " + el, runs, targets)
        if "thinshell" in codes and "uniform" in modes:
            def run_one(h, i):
                d = os.path.join(work, cname, "thinshell_uniform", f"h{i:02d}")
                dt, s, rc, _ = run_thinshell_once(exe, case, ["-mesh_size", repr(h)], d)
                if rc != 0 or not s.get("converged", False):
                    raise RuntimeError(f"thinshell status {rc}, converged "
                                       f"{s.get('converged')}: {s.get('message', '')}")
                val = s["extra"]["reference_computed"]
                return {"code": "thinshell", "variant": "uniform", "seconds": dt,
                        "value": val, "error": s["extra"]["reference_relative_error"],
                        "unknowns": s["mesh"]["unknowns"], "nodes": s["mesh"]["vertices"],
                        "elements": s["mesh"]["triangles"],
                        "internal_seconds": s["timing"]["total_s"],
                        "size": f"{s['mesh']['triangles']} tri, {s['mesh']['unknowns']} unk"}
            runs = sweep("thinshell uniform", cut(spec["h_ts"]), run_one, targets, args)
            record(rows, allruns, cname, "thinshell uniform", runs, targets)
        if "thinshell" in codes and "accuracy" in modes:
            for tgt in targets:
                times, last = [], None
                for rep in range(args.repeat):
                    d = os.path.join(work, cname, f"thinshell_accuracy_{tgt:g}")
                    try:
                        extra = ["-mesh_size", repr(spec["h_ts"][0])] if args.quick else []
                        dt, s, rc, _ = run_thinshell_once(
                            exe, case, ["-accuracy", repr(tgt)] + extra, d)
                    except Exception as ex:  # noqa: BLE001
                        last = {"failed": str(ex)[:500]}
                        break
                    times.append(dt)
                    last = {"s": s, "rc": rc}
                rows.append(accuracy_row(cname, case, tgt, times, last, comp))
                r = rows[-1]
                note(f"  thinshell -accuracy {tgt:g}: true error "
                     f"{fmt_err(r['error'])}, its error bar {fmt_err(r.get('error_bar'))}, "
                     f"{fmt_s(r['seconds'])} ({r.get('note', '')})")
                allruns.append(dict(r, case=cname))

    # ---- report
    args.load_end = loadavg()
    args.finished = datetime.datetime.now().isoformat(timespec="seconds")
    args.commit = git_commit()
    os.makedirs(args.out, exist_ok=True)
    base = os.path.join(args.out, args.date + ("_quick" if args.quick else ""))
    md = report(rows, cases, targets, args, ccx_version)
    print(md)
    md += "\n" + runs_table(allruns)
    with open(base + ".md", "w") as f:
        f.write(md)
    keys = ["case", "code", "variant", "h", "nodes", "elements", "unknowns", "value", "error",
            "seconds", "times", "mesh_seconds", "internal_seconds", "failed"]
    with open(base + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in allruns:
            w.writerow([fmt_csv(r.get(k)) for k in keys])
    with open(base + ".json", "w") as f:
        json.dump({"rows": rows, "runs": allruns, "args": vars(args)}, f, indent=1,
                  default=str)
    plot(allruns, cases, targets, base)
    note(f"written: {base}.md, {base}.csv, {base}.json")
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


def snapshot_exe(exe, work):
    """A private copy of the thinshell executable (it links no library of the build tree), so
    that a rebuild while this runs (other engineers work in the same tree) changes nothing:
    copied once its file has stood still for 2 s, and checked to start."""
    dst = os.path.join(work, "thinshell")
    for _ in range(150):
        try:
            m0 = os.path.getmtime(exe)
            time.sleep(2)
            if os.path.getmtime(exe) != m0:
                continue
            shutil.copy2(exe, dst)
            r = subprocess.run([dst, "-help", "intro"], env=ts_env(), stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, timeout=60)
            if r.returncode == 0 and os.path.getmtime(exe) == m0:
                return dst
        except (OSError, subprocess.SubprocessError):
            time.sleep(2)
    die(f"{exe}: could not take a working copy (rebuilt all the time, or broken)")


def loadavg():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "?"


def git_commit():
    try:   # read-only
        r = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                           stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        return r.stdout.strip() or "?"
    except OSError:
        return "?"


def fmt_csv(v):
    if isinstance(v, float):
        return f"{v:.9g}"
    if isinstance(v, list):
        return " ".join(f"{x:.6g}" for x in v)
    return "" if v is None else v


def record(rows, allruns, cname, label, runs, targets):
    code, variant = label.split(" ", 1)
    for r in runs:
        allruns.append(dict(r, case=cname, code=code, variant=variant))
    good = [r for r in runs if r.get("error") is not None]
    for t in targets:
        i = time_to_target(runs, t)
        row = {"case": cname, "code": code, "variant": variant, "target": t}
        if i is None:
            best = min(good, key=lambda r: abs(r["error"])) if good else None
            row.update({"reached": False, "seconds": None,
                        "error": best["error"] if best else None,
                        "unknowns": best.get("unknowns") if best else None,
                        "h": best["h"] if best else None,
                        "elements": best.get("elements") if best else None,
                        "note": f"not reached: no mesh of the {len(good)} run from which on "
                                f"every finer one is below the target (best error shown; the "
                                f"finest mesh's: {fmt_err(good[-1]['error']) if good else 'n/a'})"})
        else:
            r = runs[i]
            row.update({"reached": True, "seconds": r["seconds"], "error": r["error"],
                        "unknowns": r.get("unknowns"), "h": r["h"],
                        "elements": r.get("elements"), "times": r["times"],
                        "note": f"mesh {i + 1} of {len(runs)}"})
        rows.append(row)


def accuracy_row(cname, case, tgt, times, last, comp):
    """The row of one -accuracy run. Two layouts of summary.json's accuracy section are read:
    the older one (finest and extrapolated: {probe: [x, y, z]}) and the newer one (the compared
    quantity as a number per probe, and answer / answer_kind: the value the run reports as its
    answer). The true error is that of the reported answer: answer where given, else
    extrapolated where available, else finest; the true errors of finest and extrapolated are
    kept too."""
    row = {"case": cname, "code": "thinshell", "variant": "-accuracy", "target": tgt,
           "times": times}
    if not last or "failed" in last:
        row.update({"reached": False, "seconds": None, "error": None,
                    "note": "FAILED: " + (last or {}).get("failed", "")[:200]})
        return row
    s = last["s"]
    acc = s.get("accuracy") or {}
    p = case["probe"]

    def value(section):
        v = (acc.get(section) or {}).get(p)
        if isinstance(v, list):
            return float(v[comp])
        return None if v is None else float(v)
    fin, ext, ans = value("finest"), value("extrapolated"), value("answer")
    if ans is not None:
        val, which = ans, str((acc.get("answer_kind") or {}).get(p, "answer"))
    elif ext is not None:
        val, which = ext, "extrapolated"
    elif fin is not None:
        val, which = fin, "finest"
    else:
        val, which = s["extra"]["reference_computed"], "last mesh"
    err = true_error(val, case["ref"])
    bar = (acc.get("estimated_error") or {}).get(p)
    if which == "extrapolated" and (acc.get("extrapolated_error") or {}).get(p) is not None:
        bar = acc["extrapolated_error"][p]
    meshes = acc.get("meshes") or []
    last_mesh = meshes[-1] if meshes else {}
    row.update({"seconds": min(times) if times else None, "error": err, "value": val,
                "error_bar": bar, "self_reached": acc.get("reached"),
                "reached": abs(err) < tgt,
                "h": last_mesh.get("h_effective", last_mesh.get("h")),
                "elements": last_mesh.get("triangles"),
                "unknowns": last_mesh.get("unknowns", s["mesh"]["unknowns"]),
                "meshes": len(meshes), "answer": which,
                "finest_error": None if fin is None else true_error(fin, case["ref"]),
                "extrapolated_error": None if ext is None else true_error(ext, case["ref"]),
                "adaptive": bool(last_mesh.get("adaptive", False)),
                "status": last["rc"]})
    row["note"] = (f"answer: {which} of {len(meshes)} "
                   f"{'adaptive ' if row['adaptive'] else ''}meshes; true error of the finest "
                   f"{fmt_err(row['finest_error'])}, of the extrapolated "
                   f"{fmt_err(row['extrapolated_error'])}; its own verdict: "
                   f"{acc.get('message', '?')}; true error "
                   f"{'met' if abs(err) < tgt else 'MISSED'} the target")
    return row


def fmt_err(e):
    return "n/a" if e is None else f"{e:+.2e}"


def fmt_s(s):
    return "n/a" if s is None else f"{s:.3g} s"


def report(rows, cases, targets, args, ccx_version):
    L = []
    L.append(f"# Time to accuracy: thinshell and CalculiX {ccx_version or '(not run)'} "
             f"({args.date})")
    L.append("")
    L.append("Generated by `bench/ccx/time_to_accuracy.py` (rule and setup: "
             "docs/verification/calculix.md). One process, one thread; time = wall time of the "
             f"process, best of {args.repeat}. True error = (computed - reference) / "
             "|reference|.")
    L.append("")
    L.append(f"Machine: {os.cpu_count()} cores; load average {args.load_start} at the start "
             f"({args.started}), {args.load_end} at the end ({args.finished}); thinshell "
             f"{args.exe} (built {getattr(args, 'exe_built', '?')}; run from a copy taken at "
             f"the start) at commit {args.commit} (the working tree may hold local changes). "
             "Timings taken while anything else ran are noisy.")
    if args.quick:
        L.append("")
        L.append("**--quick smoke run: coarse sequences, one repeat; not a measurement.**")
    L.append("")
    L.append("| case | code / element or mode | target | mesh | unknowns | true error | "
             "wall time (s) | note |")
    L.append("|---|---|---|---|---|---|---|---|")
    for r in rows:
        mesh = ""
        if r.get("h") is not None:
            mesh = f"h = {r['h']:.4g}"
            if r.get("elements"):
                mesh += f", {r['elements']} el"
            if r.get("meshes"):
                mesh += f" ({r['meshes']} meshes)"
        err = fmt_err(r.get("error"))
        if r["variant"] == "-accuracy" and r.get("error_bar") is not None:
            err += f" (its bar {r['error_bar']:.1e})"
        sec = f"{r['seconds']:.3g}" if r.get("seconds") is not None and r.get("reached") \
            else ("not reached" if r.get("seconds") is None else f"{r['seconds']:.3g} (missed)")
        L.append(f"| {r['case']} | {r['code']} {r['variant']} | {r['target']:g} | {mesh} | "
                 f"{r.get('unknowns') or ''} | {err} | {sec} | {r.get('note', '')} |")
    L.append("")
    L.append("Ratio thinshell / best CalculiX (wall time to the target; < 1: thinshell faster):")
    L.append("")
    L.append("| case | target | best ccx | s | thinshell uniform (s) | ratio | "
             "thinshell -accuracy (s) | ratio |")
    L.append("|---|---|---|---|---|---|---|---|")
    for c in cases:
        for t in targets:
            cc = [r for r in rows if r["case"] == c and r["target"] == t and r["code"] == "ccx"
                  and r.get("reached")]
            best = min(cc, key=lambda r: r["seconds"]) if cc else None
            tu = next((r for r in rows if r["case"] == c and r["target"] == t and
                       r["code"] == "thinshell" and r["variant"] == "uniform"), None)
            ta = next((r for r in rows if r["case"] == c and r["target"] == t and
                       r["code"] == "thinshell" and r["variant"] == "-accuracy"), None)

            def cell(r):
                if r is None:
                    return "-", "-"
                if not r.get("reached") or r.get("seconds") is None:
                    return "not reached", "-"
                if best is None:
                    return f"{r['seconds']:.3g}", "-"
                return f"{r['seconds']:.3g}", f"{r['seconds'] / best['seconds']:.2f}"
            u, ur = cell(tu)
            a, ar = cell(ta)
            L.append(f"| {c} | {t:g} | {best['variant'] if best else 'not reached'} | "
                     f"{best['seconds']:.3g} | " if best else
                     f"| {c} | {t:g} | not reached | - | ")
            L[-1] += f"{u} | {ur} | {a} | {ar} |"
    L.append("")
    return "\n".join(L) + "\n"


def runs_table(allruns):
    L = ["## Every mesh run", "",
         "Uniform sequences, in order (time: best of the repeats for the meshes the rule "
         "selected, else one run; ccx: the ccx process alone, gmsh's meshing apart).", "",
         "| case | code | h | elements | unknowns | value | true error | wall time (s) | "
         "gmsh (s) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in allruns:
        if r.get("variant") == "-accuracy":
            continue
        if r.get("error") is None:
            L.append(f"| {r['case']} | {r['code']} {r['variant']} | {r['h']:.4g} | FAILED | "
                     f"| | | | |")
            continue
        ms = f"{r['mesh_seconds']:.2f}" if r.get("mesh_seconds") is not None else ""
        L.append(f"| {r['case']} | {r['code']} {r['variant']} | {r['h']:.4g} | "
                 f"{r.get('elements', '')} | {r.get('unknowns', '')} | {r['value']:.7g} | "
                 f"{r['error']:+.3e} | {r['seconds']:.3g} | {ms} |")
    L.append("")
    return "\n".join(L) + "\n"


def plot(allruns, cases, targets, base):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    for c in cases:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        series = {}
        for r in allruns:
            if r.get("case") != c or r.get("error") is None or r.get("seconds") is None:
                continue
            series.setdefault(f"{r['code']} {r['variant']}", []).append(r)
        for lab, rs in series.items():
            if lab.endswith("-accuracy"):
                ax.plot([r["seconds"] for r in rs], [abs(r["error"]) for r in rs], "*",
                        ms=10, label=lab)
            else:
                ax.plot([r["seconds"] for r in rs], [max(abs(r["error"]), 1e-7) for r in rs],
                        "o-", label=lab)
        for t in targets:
            ax.axhline(t, color="gray", lw=0.7, ls="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time of the process (s)")
        ax.set_ylabel("|true error|")
        ax.set_title(c)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(f"{base}_{c}.png", dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    try:
        sys.exit(main())
    finally:   # a run cut short leaves no temporary work folder behind
        for _d in OWN_TEMP:
            shutil.rmtree(_d, ignore_errors=True)
