#!/usr/bin/env python3
"""Check a thinshell output folder (solution.xdmf, solution.h5, summary.json).

    python3 tools/check_output.py DIR [--compare OTHER_DIR] [--rtol 1e-9] [--probe-tol 1e-12]

Reads solution.xdmf with xml.etree, follows its HDF5 references with h5py and checks:
  * the three files exist and no temporary file ("*.tmp") is left;
  * summary.json is strict JSON (no NaN) with the documented keys and types;
  * every XDMF DataItem names an existing dataset whose shape and type match Dimensions,
    NumberType and Precision; topology Triangle, geometry XYZ, a node Vector "displacement";
  * coordinates nv x 3, node tags increasing, triangles nt x 3 with valid 0-based indices (every
    vertex used), triangle tags increasing; the mesh counts of summary.json;
  * with edge unknowns (-model_bending morley): /topology/edges is the sorted list of the mesh's
    edges and every step has a finite /steps/<k>/edge_rotation, one value per edge;
  * one time grid and one /steps/<k>/displacement (nv x 3, finite) per converged step of
    summary.json, in order, with Time Value == load_factor attribute == summary load_factor;
  * every probe of every converged step: the h5 displacement interpolated in Python at the probe
    point, on the nearest triangle (closest point), matches summary.json to --probe-tol relative
    to the largest displacement component of the step; so does the probe's distance (relative
    to 1 + distance), when summary.json gives one.
With --compare OTHER_DIR, OTHER_DIR is checked the same way and then compared: same mesh arrays
(exactly), same load factors, converged flags and step counts; displacements, edge rotations,
probe values and energies equal to --rtol (relative to the largest displacement component of the step, or to the
energy's magnitude).
Exits 0 when everything holds, 1 with a message naming the file and the mismatch otherwise.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    import h5py
    import numpy as np
except ImportError as e:  # e.g. a pyenv python first on PATH; Debian's has python3-h5py
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath(
            "/usr/bin/python3") and not os.environ.get("THINSHELL_CHECK_REEXEC"):
        env = dict(os.environ, THINSHELL_CHECK_REEXEC="1")
        sys.exit(subprocess.call(["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:],
                                 env=env))
    sys.exit(f"check_output.py: {e}; install python3-h5py and python3-numpy")


class CheckError(Exception):
    pass


def fail(msg):
    raise CheckError(msg)


def strict_json(path):
    def no_constant(name):
        fail(f"{path}: {name} is not JSON (non-finite numbers must be null)")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f, parse_constant=no_constant)
    except json.JSONDecodeError as e:
        fail(f"{path}: not valid JSON: {e}")


def need(obj, key, types, where):
    if not isinstance(obj, dict) or key not in obj:
        fail(f"summary.json: {where} has no \"{key}\"")
    v = obj[key]
    if isinstance(v, bool) and bool not in types:
        fail(f"summary.json: {where}.{key} is a boolean, expected {types}")
    if not isinstance(v, types):
        fail(f"summary.json: {where}.{key} = {v!r} is not of type {types}")
    return v


NUM = (int, float)
NUM_OR_NULL = (int, float, type(None))


def check_summary_schema(s):
    need(s, "case", (str,), "top")
    need(s, "ranks", (int,), "top")
    mesh = need(s, "mesh", (dict,), "top")
    for k in ("vertices", "triangles", "hinges", "unknowns"):
        need(mesh, k, (int,), "mesh")
    steps = need(s, "steps", (list,), "top")
    for i, st in enumerate(steps):
        w = f"steps[{i}]"
        need(st, "load_factor", NUM_OR_NULL, w)
        need(st, "converged", (bool,), w)
        need(st, "newton_iterations", (int,), w)
        need(st, "energy", NUM_OR_NULL, w)
        probes = need(st, "probes", (dict,), w)
        for name, p in probes.items():
            for k in ("point", "displacement"):
                v = need(p, k, (list,), f"{w}.probes.{name}")
                if len(v) != 3 or not all(isinstance(c, NUM_OR_NULL) and not isinstance(c, bool)
                                          for c in v):
                    fail(f"summary.json: {w}.probes.{name}.{k} = {v!r} is not 3 numbers")
    need(s, "converged", (bool,), "top")
    need(s, "message", (str,), "top")
    timing = need(s, "timing", (dict,), "top")
    for k in ("setup_s", "assembly_s", "solve_s", "total_s"):
        need(timing, k, NUM_OR_NULL, "timing")
    # Model advice (thinshell's warnings): each a code, the reason and the remedy.
    if "warnings" in s:
        for i, wa in enumerate(need(s, "warnings", (list,), "top")):
            for k in ("code", "message", "remedy"):
                if not need(wa, k, (str,), f"warnings[{i}]"):
                    fail(f"summary.json: warnings[{i}].{k} is empty")
    if "extra" in s:
        for k, v in need(s, "extra", (dict,), "top").items():
            if not isinstance(v, NUM_OR_NULL) or isinstance(v, bool):
                fail(f"summary.json: extra.{k} = {v!r} is not a number or null")


def data_item(elem, where, h5files, folder):
    """The numpy array a DataItem references, after checking its attributes against it."""
    items = elem.findall("DataItem")
    if len(items) != 1:
        fail(f"solution.xdmf: {where} has {len(items)} DataItems, expected 1")
    item = items[0]
    if item.get("Format") != "HDF":
        fail(f"solution.xdmf: {where}: Format={item.get('Format')!r}, expected 'HDF'")
    text = (item.text or "").strip()
    if ":" not in text:
        fail(f"solution.xdmf: {where}: reference {text!r} is not FILE:/PATH")
    fname, dset = text.split(":", 1)
    path = os.path.join(folder, fname)
    if path not in h5files:
        if not os.path.exists(path):
            fail(f"solution.xdmf: {where} refers to {fname}, which does not exist")
        h5files[path] = h5py.File(path, "r")
    f = h5files[path]
    if dset not in f:
        fail(f"solution.xdmf: {where} refers to {text}, which {fname} does not have")
    d = f[dset]
    dims = tuple(int(x) for x in item.get("Dimensions", "").split())
    if dims != d.shape:
        fail(f"solution.xdmf: {where}: Dimensions {dims} but {text} has shape {d.shape}")
    ntype = item.get("NumberType", item.get("DataType", "Float"))
    prec = int(item.get("Precision", "4"))
    kind = {"Float": "f", "Int": "i", "UInt": "u", "Char": "i", "UChar": "u"}.get(ntype)
    if kind is None:
        fail(f"solution.xdmf: {where}: unknown NumberType {ntype!r}")
    if d.dtype.kind != kind or d.dtype.itemsize != prec:
        fail(f"solution.xdmf: {where}: NumberType={ntype} Precision={prec} but {text} is "
             f"{d.dtype}")
    return d[()]


def closest_points(p, a, b, c):
    """Vectorized Ericson closest point of p on triangles (a, b, c): (bary (n,3), dist2 (n,))."""
    n = a.shape[0]
    bary = np.zeros((n, 3))
    done = np.zeros(n, dtype=bool)

    def assign(mask, u, v, w):
        m = mask & ~done
        bary[m, 0] = u[m] if np.ndim(u) else u
        bary[m, 1] = v[m] if np.ndim(v) else v
        bary[m, 2] = w[m] if np.ndim(w) else w
        done[m] = True

    with np.errstate(all="ignore"):
        ab, ac = b - a, c - a
        ap, bp, cp = p - a, p - b, p - c
        d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
        d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
        d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
        zero = np.zeros(n)
        one = np.ones(n)
        assign((d1 <= 0) & (d2 <= 0), one, zero, zero)
        assign((d3 >= 0) & (d4 <= d3), zero, one, zero)
        vc = d1 * d4 - d3 * d2
        v = d1 / (d1 - d3)
        assign((vc <= 0) & (d1 >= 0) & (d3 <= 0), 1 - v, v, zero)
        assign((d6 >= 0) & (d5 <= d6), zero, zero, one)
        vb = d5 * d2 - d1 * d6
        w = d2 / (d2 - d6)
        assign((vb <= 0) & (d2 >= 0) & (d6 <= 0), 1 - w, zero, w)
        va = d3 * d6 - d5 * d4
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        assign((va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0), zero, 1 - w, w)
        denom = 1 / (va + vb + vc)
        v, w = vb * denom, vc * denom
        assign(np.ones(n, dtype=bool), 1 - v - w, v, w)
    q = bary[:, :1] * a + bary[:, 1:2] * b + bary[:, 2:] * c
    return bary, np.einsum("ij,ij->i", p - q, p - q)


def interpolate(x, tri, u, point):
    """Displacement at a rest point on its nearest triangle (smallest index among ties)."""
    a, b, c = x[tri[:, 0]], x[tri[:, 1]], x[tri[:, 2]]
    bary, d2 = closest_points(np.asarray(point, dtype=float), a, b, c)
    t = int(np.argmin(d2))
    return bary[t] @ u[tri[t]], math.sqrt(d2[t])


class Output:
    """One checked output folder."""

    def __init__(self, folder, probe_tol, log):
        self.folder = folder
        self.log = log
        try:
            self._check(probe_tol)
        except CheckError as e:
            if folder in str(e):
                raise
            raise CheckError(f"{folder}: {e}") from None

    def _check(self, probe_tol):
        folder = self.folder
        for name in ("solution.h5", "solution.xdmf", "summary.json"):
            if not os.path.isfile(os.path.join(folder, name)):
                fail(f"{folder}: {name} is missing")
        left = sorted(n for n in os.listdir(folder) if n.endswith(".tmp"))
        if left:
            fail(f"{folder}: temporary files left behind: {', '.join(left)}")
        self.summary = strict_json(os.path.join(folder, "summary.json"))
        check_summary_schema(self.summary)
        self.log(f"{folder}/summary.json: schema ok, {len(self.summary['steps'])} steps")
        self._read_xdmf()
        self._check_h5()
        self._check_against_summary(probe_tol)

    def _read_xdmf(self):
        path = os.path.join(self.folder, "solution.xdmf")
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            fail(f"{path}: not valid XML: {e}")
        if root.tag != "Xdmf" or not root.get("Version", "").startswith("3"):
            fail(f"{path}: root is <{root.tag} Version={root.get('Version')!r}>, expected Xdmf 3")
        domain = root.find("Domain")
        if domain is None:
            fail(f"{path}: no <Domain>")
        grids = domain.findall("Grid")
        if len(grids) != 1:
            fail(f"{path}: {len(grids)} top-level grids, expected 1")
        top = grids[0]
        self.h5files, self.x, self.tri = {}, None, None
        self.times, self.disp = [], []
        if top.get("GridType") == "Collection":
            if top.get("CollectionType") != "Temporal":
                fail(f"{path}: collection is not Temporal")
            steps = top.findall("Grid")
            if not steps:
                fail(f"{path}: empty temporal collection")
            for i, g in enumerate(steps):
                _, _, u, t = self._check_grid(g, f"grid {i}", timed=True)
                self.times.append(t)
                self.disp.append(u)
            if any(b <= a for a, b in zip(self.times, self.times[1:])):
                self.log(f"note: {path}: time values are not increasing: {self.times}")
        else:
            self._check_grid(top, "mesh grid", timed=False)
        for f in self.h5files.values():
            f.close()
        self.log(f"{path}: {len(self.times)} time steps, references resolve, shapes and types "
                 "match")

    def _check_grid(self, g, where, timed):
        if g.get("GridType", "Uniform") != "Uniform":
            fail(f"solution.xdmf: {where} is not Uniform")
        t = None
        if timed:
            te = g.find("Time")
            if te is None or te.get("Value") is None:
                fail(f"solution.xdmf: {where} has no <Time Value=...>")
            t = float(te.get("Value"))
        topo = g.find("Topology")
        if topo is None or topo.get("TopologyType") != "Triangle":
            fail(f"solution.xdmf: {where}: Topology is not TopologyType=\"Triangle\"")
        tri = data_item(topo, f"{where} Topology", self.h5files, self.folder)
        if tri.ndim != 2 or tri.shape[1] != 3 or int(topo.get("NumberOfElements", -1)) != len(tri):
            fail(f"solution.xdmf: {where}: NumberOfElements {topo.get('NumberOfElements')} vs "
                 f"triangles {tri.shape}")
        geo = g.find("Geometry")
        if geo is None or geo.get("GeometryType") != "XYZ":
            fail(f"solution.xdmf: {where}: Geometry is not GeometryType=\"XYZ\"")
        x = data_item(geo, f"{where} Geometry", self.h5files, self.folder)
        if self.x is not None and (not np.array_equal(x, self.x) or not np.array_equal(tri, self.tri)):
            fail(f"solution.xdmf: {where}: geometry or topology differs from the first grid")
        self.x, self.tri = x, tri
        u = None
        if timed:
            attrs = [a for a in g.findall("Attribute") if a.get("Name") == "displacement"]
            if len(attrs) != 1:
                fail(f"solution.xdmf: {where}: no Attribute Name=\"displacement\"")
            a = attrs[0]
            if a.get("AttributeType") != "Vector" or a.get("Center") != "Node":
                fail(f"solution.xdmf: {where}: displacement is not a node Vector")
            u = data_item(a, f"{where} displacement", self.h5files, self.folder)
        return x, tri, u, t

    def _check_h5(self):
        path = os.path.join(self.folder, "solution.h5")
        with h5py.File(path, "r") as f:
            x = f["/geometry/coordinates"][()]
            tags = f["/geometry/node_tags"][()]
            tri = f["/topology/triangles"][()]
            ttags = f["/topology/triangle_tags"][()]
            nv, nt = len(x), len(tri)
            if x.shape != (nv, 3) or not np.all(np.isfinite(x)):
                fail(f"{path}: coordinates have shape {x.shape} or are not finite")
            if tags.shape != (nv,) or np.any(np.diff(tags.astype(np.int64)) <= 0):
                fail(f"{path}: node_tags are not {nv} increasing tags")
            if tri.shape != (nt, 3) or tri.min() < 0 or tri.max() >= nv:
                fail(f"{path}: triangles {tri.shape} index outside 0..{nv - 1}")
            if len(np.unique(tri)) != nv:
                fail(f"{path}: {nv - len(np.unique(tri))} vertices are in no triangle")
            if np.any((tri[:, 0] == tri[:, 1]) | (tri[:, 1] == tri[:, 2]) | (tri[:, 0] == tri[:, 2])):
                fail(f"{path}: a triangle repeats a vertex")
            if ttags.shape != (nt,) or np.any(np.diff(ttags.astype(np.int64)) <= 0):
                fail(f"{path}: triangle_tags are not {nt} increasing tags")
            # Edge unknowns (-model_bending morley): /topology/edges must be exactly the mesh's
            # edges, as sorted (smaller, larger) pairs, and every step has one rotation per edge.
            self.edges = None
            if "edges" in f["/topology"]:
                edges = f["/topology/edges"][()]
                pairs = np.sort(tri[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
                mesh_edges = np.unique(pairs, axis=0)
                if edges.shape != mesh_edges.shape or not np.array_equal(edges, mesh_edges):
                    fail(f"{path}: /topology/edges ({edges.shape}) is not the sorted list of the "
                         f"{len(mesh_edges)} mesh edges")
                self.edges = edges
            steps = f["/steps"]
            n = len(steps)
            if int(f.attrs["num_steps"]) != n or sorted(steps.keys(), key=int) != [
                    str(k) for k in range(n)]:
                fail(f"{path}: /steps holds {sorted(steps.keys())}, num_steps = "
                     f"{f.attrs['num_steps']}; expected 0..{n - 1}")
            if n != len(self.disp):
                fail(f"{path}: {n} steps but solution.xdmf has {len(self.disp)} time grids")
            self.load_factors = []
            self.rotations = []
            for k in range(n):
                g = steps[str(k)]
                u = g["displacement"][()]
                lf = float(g.attrs["load_factor"])
                if u.shape != (nv, 3) or not np.all(np.isfinite(u)):
                    fail(f"{path}: /steps/{k}/displacement has shape {u.shape} or is not finite")
                if self.edges is not None:
                    if "edge_rotation" not in g:
                        fail(f"{path}: /topology/edges but no /steps/{k}/edge_rotation")
                    r = g["edge_rotation"][()]
                    if r.shape != (len(self.edges),) or not np.all(np.isfinite(r)):
                        fail(f"{path}: /steps/{k}/edge_rotation has shape {r.shape} (expected "
                             f"{len(self.edges)}) or is not finite")
                    self.rotations.append(r)
                elif "edge_rotation" in g:
                    fail(f"{path}: /steps/{k}/edge_rotation without /topology/edges")
                if lf != self.times[k]:
                    fail(f"{path}: /steps/{k} load_factor {lf!r} but XDMF Time {self.times[k]!r}")
                self.load_factors.append(lf)
            self.node_tags, self.tri_tags = tags, ttags
        if not np.array_equal(x, self.x) or not np.array_equal(tri, self.tri):
            fail(f"{path}: arrays differ from what solution.xdmf reads")
        self.log(f"{path}: {nv} vertices, {nt} triangles, {n} steps; tags increasing, "
                 "indices valid")

    def _check_against_summary(self, probe_tol):
        s = self.summary
        where = os.path.join(self.folder, "summary.json")
        if s["mesh"]["vertices"] != len(self.x) or s["mesh"]["triangles"] != len(self.tri):
            fail(f"{where}: mesh {s['mesh']} but solution.h5 has {len(self.x)} vertices and "
                 f"{len(self.tri)} triangles")
        conv = [st for st in s["steps"] if st["converged"]]
        written = s.get("solution", {}).get("steps_written", len(conv))
        if written != len(self.disp) or len(conv) != len(self.disp):
            fail(f"{where}: {len(conv)} converged steps (steps_written {written}) but solution.h5 "
                 f"has {len(self.disp)}")
        nprobes = 0
        for k, (st, u) in enumerate(zip(conv, self.disp)):
            if st["load_factor"] != self.load_factors[k]:
                fail(f"{where}: converged step {k} has load_factor {st['load_factor']!r}, "
                     f"solution.h5 {self.load_factors[k]!r}")
            scale = max(float(np.abs(u).max()), 1e-300)
            for name, p in st["probes"].items():
                got, dist = interpolate(self.x, self.tri, u, p["point"])
                want = np.array([np.nan if c is None else c for c in p["displacement"]])
                err = float(np.max(np.abs(got - want)))
                if not err <= probe_tol * scale:
                    fail(f"{where}: step {k} probe {name} at {p['point']}: summary says "
                         f"{want.tolist()}, interpolating solution.h5 gives {got.tolist()} "
                         f"(difference {err:.3g} > {probe_tol:g} x {scale:.3g})")
                if p.get("distance") is not None and not abs(p["distance"] - dist) <= probe_tol * (
                        1 + dist):
                    fail(f"{where}: step {k} probe {name}: distance {p['distance']!r}, "
                         f"Python finds {dist!r}")
                nprobes += 1
        self.log(f"{where}: {len(conv)} converged steps match solution.h5 (load factors exact), "
                 f"{nprobes} probe values reproduced to {probe_tol:g}")


def compare(a, b, rtol, log):
    where = f"{a.folder} vs {b.folder}"
    for name in ("x", "tri", "node_tags", "tri_tags"):
        if not np.array_equal(getattr(a, name), getattr(b, name)):
            fail(f"{where}: mesh array {name} differs")
    if a.load_factors != b.load_factors:
        fail(f"{where}: load factors differ: {a.load_factors} vs {b.load_factors}")
    worst = 0.0
    for k, (ua, ub) in enumerate(zip(a.disp, b.disp)):
        scale = max(float(np.abs(ua).max()), float(np.abs(ub).max()), 1e-300)
        err = float(np.abs(ua - ub).max())
        worst = max(worst, err / scale)
        if not err <= rtol * scale:
            fail(f"{where}: step {k} displacement differs by {err:.3g} (relative {err / scale:.3g}"
                 f" > {rtol:g})")
    if (a.edges is None) != (b.edges is None) or (
            a.edges is not None and not np.array_equal(a.edges, b.edges)):
        fail(f"{where}: /topology/edges differ (or only one has edge unknowns)")
    for k, (ra, rb) in enumerate(zip(a.rotations, b.rotations)):
        scale = max(float(np.abs(ra).max()), float(np.abs(rb).max()), 1e-300)
        err = float(np.abs(ra - rb).max())
        worst = max(worst, err / scale)
        if not err <= rtol * scale:
            fail(f"{where}: step {k} edge_rotation differs by {err:.3g} (relative "
                 f"{err / scale:.3g} > {rtol:g})")
    sa, sb = a.summary, b.summary
    for key in ("vertices", "triangles", "hinges", "unknowns"):
        if sa["mesh"][key] != sb["mesh"][key]:
            fail(f"{where}: summary mesh.{key} {sa['mesh'][key]} vs {sb['mesh'][key]}")
    if len(sa["steps"]) != len(sb["steps"]) or sa["converged"] != sb["converged"]:
        fail(f"{where}: {len(sa['steps'])} vs {len(sb['steps'])} summary steps, converged "
             f"{sa['converged']} vs {sb['converged']}")
    for k, (ta, tb) in enumerate(zip(sa["steps"], sb["steps"])):
        if ta["load_factor"] != tb["load_factor"] or ta["converged"] != tb["converged"]:
            fail(f"{where}: summary step {k}: load factor / converged differ")
        ea, eb = ta["energy"], tb["energy"]
        if (ea is None) != (eb is None) or (ea is not None and not abs(ea - eb) <= rtol * max(
                abs(ea), abs(eb))):
            fail(f"{where}: summary step {k}: energy {ea!r} vs {eb!r}")
        if set(ta["probes"]) != set(tb["probes"]):
            fail(f"{where}: summary step {k}: probe names differ")
        pa = {n: np.array(p["displacement"], dtype=float) for n, p in ta["probes"].items()}
        pb = {n: np.array(p["displacement"], dtype=float) for n, p in tb["probes"].items()}
        scale = max([1e-300] + [float(np.abs(v).max()) for v in list(pa.values()) + list(pb.values())])
        for n in pa:
            err = float(np.abs(pa[n] - pb[n]).max())
            if not err <= rtol * scale:
                fail(f"{where}: summary step {k} probe {n}: {pa[n].tolist()} vs {pb[n].tolist()}")
        if ta["newton_iterations"] != tb["newton_iterations"]:
            log(f"note: step {k}: newton iterations {ta['newton_iterations']} vs "
                f"{tb['newton_iterations']}")
    log(f"{where}: mesh arrays identical, {len(a.disp)} steps agree (worst relative "
        f"difference {worst:.3g} <= {rtol:g}), summaries agree")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="output folder (solution.xdmf, solution.h5, summary.json)")
    ap.add_argument("--compare", metavar="OTHER_DIR", help="a second output folder to compare")
    ap.add_argument("--rtol", type=float, default=1e-9, help="tolerance of --compare")
    ap.add_argument("--probe-tol", type=float, default=1e-12,
                    help="tolerance of the probe interpolation check, relative to the largest "
                         "displacement component of the step")
    ap.add_argument("--quiet", action="store_true", help="print only failures")
    args = ap.parse_args()
    log = (lambda m: None) if args.quiet else (lambda m: print(m, flush=True))
    try:
        a = Output(args.dir, args.probe_tol, log)
        if args.compare:
            b = Output(args.compare, args.probe_tol, log)
            compare(a, b, args.rtol, log)
    except CheckError as e:
        print(f"check_output.py: FAILED: {e}", file=sys.stderr)
        return 1
    except (OSError, KeyError) as e:
        print(f"check_output.py: FAILED: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    log("check_output.py: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
