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
  * fields: every other Attribute of a grid is Center Node or Cell, AttributeType Scalar, Vector
    or Tensor, and its dataset has the matching shape (n, n x 3, n x 3 x 3; n vertices or
    triangles) and finite values; every dataset of /steps/<k> is an Attribute of grid k (so
    ParaView shows everything solution.h5 holds);
  * stress resultants (membrane_force, moment, stress_top, stress_bottom, von_mises_top,
    von_mises_bottom; all six or none): tensors exactly symmetric and tangent to the deformed
    triangles (to the rest triangles with -model_linear); the face stresses are N/t +- 6 M/t^2
    with one thickness t for the whole mesh; the von Mises values are those of the face stresses;
  * with edge unknowns: /topology/triangle_edges names each triangle's three edges and
    /steps/<k>/triangle_edge_rotation is exactly edge_rotation of those edges;
  * every probe of every converged step: the h5 displacement interpolated in Python at the probe
    point, on the nearest triangle (closest point), matches summary.json to --probe-tol relative
    to the largest displacement component of the step; so does the probe's distance (relative
    to 1 + distance), when summary.json gives one; a probe's cell values ("moment",
    "membrane_force", ...) are those of the field on the triangle under the point (one of the
    nearest triangles) to --probe-tol relative to the field's largest component, and its
    recovered values ("moment_nodal", ...) the node field interpolated there (one surface
    section only: where groups meet a triangle keeps its own group's value).
With --compare OTHER_DIR, OTHER_DIR is checked the same way and then compared: same mesh arrays
(exactly), same load factors, converged flags and step counts; displacements, edge rotations,
fields, probe values and energies equal to --rtol (relative to the largest component of the
step's displacement or field, or to the energy's magnitude); with --krylov-within N, the two
runs' Krylov iterations within N of each other.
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
            for k, v in probe_cells(p).items():
                if not isinstance(v, list) or not all(
                        isinstance(c, NUM_OR_NULL) and not isinstance(c, bool)
                        for c in np.asarray(v, dtype=object).ravel()) or np.shape(v) not in (
                            (3, 3), (3,), (1,)):
                    fail(f"summary.json: {w}.probes.{name}.{k} = {v!r} is not a 3 x 3 matrix, 3 "
                         "numbers or 1 number")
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


PROBE_KEYS = ("point", "displacement", "distance")
RESULTANTS = ("membrane_force", "moment", "stress_top", "stress_bottom", "von_mises_top",
              "von_mises_bottom")


def probe_cells(p):
    """A probe's cell values: every member besides point, displacement and distance."""
    return {k: v for k, v in p.items() if k not in PROBE_KEYS}


def field_shape(atype, n):
    return {"Scalar": (n,), "Vector": (n, 3), "Tensor": (n, 3, 3)}[atype]


def triangle_normals(x, tri):
    n = np.cross(x[tri[:, 1]] - x[tri[:, 0]], x[tri[:, 2]] - x[tri[:, 0]])
    return n / np.linalg.norm(n, axis=1)[:, None]


def von_mises(s):
    tr = np.trace(s, axis1=1, axis2=2)
    return np.sqrt(np.maximum(0.0, 1.5 * np.einsum("tij,tij->t", s, s) - 0.5 * tr * tr))


def proportional(a, b, tol, scale):
    """c with a == c b to tol * scale, or None when b is zero (and a is); False otherwise."""
    bb = float(np.sum(b * b))
    if bb == 0.0:
        return None if float(np.abs(a).max()) <= tol * max(scale, 1e-300) else False
    c = float(np.sum(a * b)) / bb
    return c if float(np.abs(a - c * b).max()) <= tol * max(scale, 1e-300) else False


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
        self.times, self.disp, self.fields = [], [], []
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
                self.fields.append(self._grid_fields(g, f"grid {i}"))
            if any(b <= a for a, b in zip(self.times, self.times[1:])):
                fail(f"{path}: time values are not increasing: {self.times}")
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

    def _grid_fields(self, g, where):
        """Every Attribute of a timed grid besides displacement: name -> center, type, array,
        dataset path."""
        fields = {}
        for a in g.findall("Attribute"):
            name = a.get("Name")
            if name == "displacement":
                continue
            w = f"{where} Attribute {name!r}"
            if name in fields:
                fail(f"solution.xdmf: {w} appears twice")
            center, atype = a.get("Center"), a.get("AttributeType")
            if center not in ("Node", "Cell"):
                fail(f"solution.xdmf: {w}: Center={center!r}, expected Node or Cell")
            if atype not in ("Scalar", "Vector", "Tensor"):
                fail(f"solution.xdmf: {w}: AttributeType={atype!r}, expected Scalar, Vector or "
                     "Tensor")
            arr = data_item(a, w, self.h5files, self.folder)
            n = len(self.x) if center == "Node" else len(self.tri)
            if arr.shape != field_shape(atype, n):
                fail(f"solution.xdmf: {w}: a {center} {atype} needs shape "
                     f"{field_shape(atype, n)}, its dataset has {arr.shape}")
            if not np.all(np.isfinite(arr)):
                fail(f"solution.xdmf: {w}: values are not finite")
            path = a.find("DataItem").text.strip().split(":", 1)[1]
            fields[name] = {"center": center, "type": atype, "array": arr, "path": path}
        return fields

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
                if "triangle_edges" not in f["/topology"]:
                    fail(f"{path}: /topology/edges but no /topology/triangle_edges")
                te = f["/topology/triangle_edges"][()]
                if te.shape != (nt, 3) or te.min() < 0 or te.max() >= len(edges):
                    fail(f"{path}: /topology/triangle_edges has shape {te.shape} or rows outside "
                         f"0..{len(edges) - 1}")
                for k in range(3):
                    want = np.sort(tri[:, [(k + 1) % 3, (k + 2) % 3]], axis=1)
                    if not np.array_equal(edges[te[:, k]], want):
                        fail(f"{path}: /topology/triangle_edges column {k} does not name the edges "
                             f"opposite vertex {k} of /topology/triangles")
                self.tri_edges = te
            elif "triangle_edges" in f["/topology"]:
                fail(f"{path}: /topology/triangle_edges without /topology/edges")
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
                # Everything in the step is in the XDMF (and so in ParaView).
                shown = {v["path"] for v in self.fields[k].values()}
                for name in g.keys():
                    if name in ("displacement", "edge_rotation", "path_tangent",
                                "path_tangent_edge"):
                        continue
                    if f"/steps/{k}/{name}" not in shown:
                        fail(f"{path}: /steps/{k}/{name} is not an Attribute of solution.xdmf's "
                             f"grid {k} (ParaView would not show it)")
                if self.edges is not None:
                    te = self.fields[k].get("triangle_edge_rotation")
                    if te is None or te["center"] != "Cell" or te["type"] != "Vector":
                        fail(f"{path}: step {k} has no cell Vector triangle_edge_rotation")
                    if not np.array_equal(te["array"], self.rotations[-1][self.tri_edges]):
                        fail(f"{path}: /steps/{k}/triangle_edge_rotation is not edge_rotation of "
                             "/topology/triangle_edges")
                self._check_resultants(k, u, x, tri)
                self.load_factors.append(lf)
            # XDMF Time is the load factor while it increases, else the step number (1, 2, ...).
            increasing = all(b > a for a, b in zip(self.load_factors, self.load_factors[1:]))
            for k, lf in enumerate(self.load_factors):
                want = lf if increasing else float(k + 1)
                if want != self.times[k]:
                    fail(f"{path}: /steps/{k} load_factor {lf!r} but XDMF Time {self.times[k]!r} "
                         f"(expected {want!r})")
            self.node_tags, self.tri_tags = tags, ttags
        if not np.array_equal(x, self.x) or not np.array_equal(tri, self.tri):
            fail(f"{path}: arrays differ from what solution.xdmf reads")
        self.log(f"{path}: {nv} vertices, {nt} triangles, {n} steps; tags increasing, "
                 "indices valid")

    def _check_resultants(self, k, u, x, tri):
        """The stress resultants of step k, when the step has them."""
        where = f"{os.path.join(self.folder, 'solution.h5')}: step {k}"
        f = self.fields[k]
        present = [n for n in RESULTANTS if n in f]
        if not present:
            return
        declared = self.summary.get("output", {}).get("fields")
        if declared is not None:
            # -output_fields: exactly the fields summary.json says are written.
            want = [n for n in RESULTANTS if n in declared]
            if present != want:
                fail(f"{where}: has {present}, summary.json's output.fields says {want}")
            if len(present) != len(RESULTANTS):
                for n in present:
                    want_t = "Tensor" if n.startswith(("membrane", "moment", "stress")) else "Scalar"
                    if f[n]["center"] != "Cell" or f[n]["type"] != want_t:
                        fail(f"{where}: {n} is a {f[n]['center']} {f[n]['type']}, expected a Cell "
                             f"{want_t}")
                return
        if len(present) != len(RESULTANTS):
            fail(f"{where}: has {present} but not {sorted(set(RESULTANTS) - set(present))}")
        for n in RESULTANTS:
            want = "Tensor" if n.startswith(("membrane", "moment", "stress")) else "Scalar"
            if f[n]["center"] != "Cell" or f[n]["type"] != want:
                fail(f"{where}: {n} is a {f[n]['center']} {f[n]['type']}, expected a Cell {want}")
        N, M, top, bot = (f[n]["array"] for n in RESULTANTS[:4])
        linear = bool(self.summary.get("analysis", {}).get("linear", False))
        normals = triangle_normals(x if linear else x + u, tri)
        for n, A in zip(RESULTANTS[:4], (N, M, top, bot)):
            scale = max(float(np.abs(A).max()), 1e-300)
            asym = float(np.abs(A - A.transpose(0, 2, 1)).max())
            if asym > 0:  # written exactly symmetric
                fail(f"{where}: {n} is not symmetric (|A - A^T| = {asym:.3g}, |A| {scale:.3g})")
            off = float(np.abs(np.einsum("tij,tj->ti", A, normals)).max())
            if off > 1e-8 * scale:
                fail(f"{where}: {n} is not tangent to the {'rest' if linear else 'deformed'} "
                     f"triangles (|A n| = {off:.3g}, |A| {scale:.3g})")
        for n, s in (("von_mises_top", top), ("von_mises_bottom", bot)):
            vm = f[n]["array"]
            err = float(np.abs(vm - von_mises(s)).max())
            if err > 1e-12 * max(float(np.abs(vm).max()), 1e-300):
                fail(f"{where}: {n} differs from the von Mises stress of its face by {err:.3g}")
        # (top + bottom) / 2 = N / t and (top - bottom) / 2 = 6 M / t^2, to the round-off of the
        # faces (N / t may be tiny beside 6 M / t^2): with sections, t is each triangle's own
        # (the cell field "thickness"), otherwise one t for the mesh.
        faces = max(float(np.abs(top).max()), float(np.abs(bot).max()))
        if "thickness" in f:
            t = f["thickness"]["array"].reshape(-1, 1, 1)
            e1 = float(np.abs(0.5 * (top + bot) - N / t).max())
            e2 = float(np.abs(0.5 * (top - bot) - 6 * M / (t * t)).max())
            if not max(e1, e2) <= 1e-9 * max(faces, 1e-300):
                fail(f"{where}: stress_top and stress_bottom are not N/t +- 6 M/t^2 with each "
                     f"triangle's thickness ({e1:.3g}, {e2:.3g}, faces {faces:.3g})")
            return
        c1 = proportional(0.5 * (top + bot), N, 1e-9, faces)
        c2 = proportional(0.5 * (top - bot), M, 1e-9, faces)
        if c1 is False or c2 is False or (c1 is not None and c1 <= 0) or (
                c2 is not None and c2 <= 0):
            fail(f"{where}: stress_top and stress_bottom are not N/t +- 6 M/t^2 for one thickness "
                 f"t ({c1!r}, {c2!r})")
        if c1 is not None and c2 is not None and abs(c2 - 6 * c1 * c1) > 1e-9 * c2:
            fail(f"{where}: the faces give t = {1 / c1:.10g} from N but {math.sqrt(6 / c2):.10g} "
                 "from M")

    def _check_against_summary(self, probe_tol):
        s = self.summary
        where = os.path.join(self.folder, "summary.json")
        if s["mesh"]["vertices"] != len(self.x) or s["mesh"]["triangles"] != len(self.tri):
            fail(f"{where}: mesh {s['mesh']} but solution.h5 has {len(self.x)} vertices and "
                 f"{len(self.tri)} triangles")
        conv = [st for st in s["steps"] if st["converged"]]
        if any("h5_step" in st for st in s["steps"]):
            # Each saved step names its group /steps/<h5_step>; -output_every skips some.
            saved = [st for st in conv if "h5_step" in st]
            if [st["h5_step"] for st in saved] != list(range(len(saved))):
                fail(f"{where}: the steps' h5_step are {[st['h5_step'] for st in saved]}, "
                     f"expected 0..{len(saved) - 1} in order")
            if conv and "h5_step" not in conv[-1]:
                fail(f"{where}: the last converged step is not saved")
            conv = saved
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
                self._check_probe_cells(k, name, p, probe_tol, where)
                nprobes += 1
        self.log(f"{where}: {len(conv)} converged steps match solution.h5 (load factors exact), "
                 f"{nprobes} probe values reproduced to {probe_tol:g}")


    def _check_probe_cells(self, k, name, p, probe_tol, where):
        cells = probe_cells(p)
        if not cells:
            return
        a, b, c = self.x[self.tri[:, 0]], self.x[self.tri[:, 1]], self.x[self.tri[:, 2]]
        _, d2 = closest_points(np.asarray(p["point"], dtype=float), a, b, c)
        diag = float(np.linalg.norm(self.x.max(axis=0) - self.x.min(axis=0)))
        near = np.flatnonzero(d2 <= d2.min() + (1e-12 * diag) ** 2)
        bary, _ = closest_points(np.asarray(p["point"], dtype=float), a, b, c)
        for key, v in cells.items():
            fld = self.fields[k].get(key)
            if key.endswith("_nodal"):
                self._check_probe_nodal(k, name, key, v, fld, near, bary, probe_tol, where)
                continue
            if fld is None and key in RESULTANTS and not any(n in self.fields[k]
                                                             for n in RESULTANTS):
                continue  # -output_resultants false: the probes only
            declared = self.summary.get("output", {}).get("fields")
            if fld is None and declared is not None and key not in declared:
                continue  # -output_fields left it out: the probes only
            if fld is None or fld["center"] != "Cell":
                fail(f"{where}: step {k} probe {name} reports {key!r}, which step {k} has no cell "
                     "field of")
            want = np.array([np.nan if e is None else e for e in np.ravel(v)], dtype=float)
            arr = fld["array"].reshape(len(self.tri), -1)
            scale = max(float(np.abs(arr).max()), 1e-300)
            errs = [float(np.max(np.abs(arr[t] - want))) if arr.shape[1] == want.size else np.inf
                    for t in near]
            if not min(errs) <= probe_tol * scale:
                fail(f"{where}: step {k} probe {name}: {key} {want.tolist()} is not the value of "
                     f"any nearest triangle {near.tolist()} (closest differs by {min(errs):.3g}, "
                     f"field scale {scale:.3g})")


    def _check_probe_nodal(self, k, name, key, v, fld, near, bary, probe_tol, where):
        """A probe's recovered value ("moment_nodal", ...): the node field interpolated at the
        point on one of the nearest triangles. Where surface groups meet, a triangle's corner
        holds its own group's value and the node field their mean: not compared there."""
        declared = self.summary.get("output", {}).get("fields")
        if fld is None and (declared is not None and key not in declared or
                            not any(n.endswith("_nodal") for n in self.fields[k])):
            return  # not written (-output_fields, -output_resultants false): the probes only
        if fld is None or fld["center"] != "Node":
            fail(f"{where}: step {k} probe {name} reports {key!r}, which step {k} has no node "
                 "field of")
        if len(self.summary.get("sections", {})) > 1:
            return
        want = np.array([np.nan if e is None else e for e in np.ravel(v)], dtype=float)
        arr = fld["array"].reshape(len(self.x), -1)
        scale = max(float(np.abs(arr).max()), 1e-300)
        errs = []
        for t in near:
            val = sum(bary[t, j] * arr[self.tri[t, j]] for j in range(3))
            errs.append(float(np.max(np.abs(val - want))) if val.size == want.size else np.inf)
        if not min(errs) <= probe_tol * scale:
            fail(f"{where}: step {k} probe {name}: {key} {want.tolist()} is not the node field "
                 f"interpolated on any nearest triangle {near.tolist()} (closest differs by "
                 f"{min(errs):.3g}, field scale {scale:.3g})")


def estimate_floor(summary, k, ntri):
    """The scale a triangle's error estimate is compared at: 1e-3 of the resultants' norm per
    triangle (norm / sqrt(triangles), the norm from summary.json's total and relative estimate
    of the step written as h5 step k). Where the recovered resultants equal the raw ones (a
    uniform membrane state) the estimate is round-off, and its relative differences noise."""
    for st in summary.get("steps", []):
        if st.get("h5_step") != k:
            continue
        e = st.get("error_estimate") or {}
        total, rel = e.get("total"), e.get("relative")
        if not total or not rel or not rel > 0:
            return 0.0
        norm = total * math.sqrt(max(1.0 / (rel * rel) - 1.0, 0.0))
        return 1e-3 * norm / math.sqrt(max(ntri, 1))
    return 0.0


def resultant_floor(fields, name):
    """The scale below which a stress resultant is round-off: the membrane force N and the moment
    M of a step are compared relative to the surface stress they are part of (sigma = N/t +-
    6 M/t^2), not to their own largest value alone. In pure bending N is round-off of the
    bending strain (about 1e-10 of the bending stress times t), and comparing it relative to
    itself would compare noise. t comes from the fields themselves: 6 |M| / t^2 is half the
    difference of the surface stresses, taken at the triangle of the largest moment. The
    recovered node fields (membrane_force_nodal, moment_nodal) take their cell field's floor."""
    if name.endswith("_nodal"):
        name = name[: -len("_nodal")]
    if name not in ("membrane_force", "moment") or not {"moment", "stress_top",
                                                         "stress_bottom"} <= set(fields):
        return 0.0
    m = fields["moment"]["array"]
    half = 0.5 * (fields["stress_bottom"]["array"] - fields["stress_top"]["array"])
    i = np.unravel_index(int(np.abs(m).argmax()), m.shape)
    if "thickness" in fields:
        t = float(fields["thickness"]["array"].max())
    elif not abs(half[i]) > 0 or not abs(m[i]) > 0:
        return 0.0
    else:
        t = math.sqrt(6.0 * abs(m[i]) / abs(half[i]))
    sigma = max(float(np.abs(fields[f]["array"]).max()) for f in ("stress_top", "stress_bottom"))
    return sigma * (t if name == "membrane_force" else t * t / 6.0)


def compare(a, b, rtol, log, floors=None):
    where = f"{a.folder} vs {b.folder}"
    for name in ("x", "tri", "node_tags", "tri_tags"):
        if not np.array_equal(getattr(a, name), getattr(b, name)):
            fail(f"{where}: mesh array {name} differs")
    # Load control: the same load factors exactly; arc-length: the load factor is an unknown,
    # the same to rtol.
    if len(a.load_factors) != len(b.load_factors) or any(
            abs(la - lb) > rtol * max(1.0, abs(la), abs(lb))
            for la, lb in zip(a.load_factors, b.load_factors)):
        fail(f"{where}: load factors differ: {a.load_factors} vs {b.load_factors}")
    worst = 0.0

    def agree(xa, xb, what, floor=0.0):
        """xa == xb to rtol relative to their largest component (at least floor); the relative
        difference."""
        scale = max(float(np.abs(xa).max()), float(np.abs(xb).max()), floor, 1e-300)
        err = float(np.abs(xa - xb).max())
        if not err <= rtol * scale:
            fail(f"{where}: {what} differs by {err:.3g} (relative {err / scale:.3g} > {rtol:g})")
        return err / scale

    floors = floors or {}
    for k, (ua, ub) in enumerate(zip(a.disp, b.disp)):
        worst = max(worst, agree(ua, ub, f"step {k} displacement", floors.get("displacement", 0)))
    if (a.edges is None) != (b.edges is None) or (
            a.edges is not None and not np.array_equal(a.edges, b.edges)):
        fail(f"{where}: /topology/edges differ (or only one has edge unknowns)")
    for k, (ra, rb) in enumerate(zip(a.rotations, b.rotations)):
        worst = max(worst, agree(ra, rb, f"step {k} edge_rotation",
                                 floors.get("edge_rotation", 0)))
    for k, (fa, fb) in enumerate(zip(a.fields, b.fields)):
        if set(fa) != set(fb):
            fail(f"{where}: step {k} fields differ: {sorted(fa)} vs {sorted(fb)}")
        for name in fa:
            xa, xb = fa[name]["array"], fb[name]["array"]
            if fa[name]["center"] != fb[name]["center"] or xa.shape != xb.shape:
                fail(f"{where}: step {k} field {name}: center or shape differs")
            # A recovered node field takes its cell field's floor (--floor moment=.. holds for
            # moment_nodal too).
            base = name[: -len("_nodal")] if name.endswith("_nodal") else name
            floor = max(resultant_floor(fa, name), (floors or {}).get(name, 0.0),
                        (floors or {}).get(base, 0.0))
            if name == "error_estimate":
                floor = max(floor, estimate_floor(a.summary, k, len(a.tri)))
            worst = max(worst, agree(xa, xb, f"step {k} field {name}", floor))
    sa, sb = a.summary, b.summary
    for key in ("vertices", "triangles", "hinges", "unknowns"):
        if sa["mesh"][key] != sb["mesh"][key]:
            fail(f"{where}: summary mesh.{key} {sa['mesh'][key]} vs {sb['mesh'][key]}")
    if len(sa["steps"]) != len(sb["steps"]) or sa["converged"] != sb["converged"]:
        fail(f"{where}: {len(sa['steps'])} vs {len(sb['steps'])} summary steps, converged "
             f"{sa['converged']} vs {sb['converged']}")
    conv_ids = [i for i, st in enumerate(sa["steps"]) if st["converged"]]
    for k, (ta, tb) in enumerate(zip(sa["steps"], sb["steps"])):
        la, lb = ta["load_factor"], tb["load_factor"]
        if abs(la - lb) > rtol * max(1.0, abs(la), abs(lb)) or ta["converged"] != tb["converged"]:
            fail(f"{where}: summary step {k}: load factor / converged differ")
        ea, eb = ta["energy"], tb["energy"]
        if (ea is None) != (eb is None) or (ea is not None and not abs(ea - eb) <= rtol * max(
                abs(ea), abs(eb), floors.get("energy", 0.0))):
            fail(f"{where}: summary step {k}: energy {ea!r} vs {eb!r}")
        if set(ta["probes"]) != set(tb["probes"]):
            fail(f"{where}: summary step {k}: probe names differ")
        pa = {n: np.array(p["displacement"], dtype=float) for n, p in ta["probes"].items()}
        pb = {n: np.array(p["displacement"], dtype=float) for n, p in tb["probes"].items()}
        scale = max([1e-300, floors.get("displacement", 0.0)] +
                    [float(np.abs(v).max()) for v in list(pa.values()) + list(pb.values())])
        for n in pa:
            err = float(np.abs(pa[n] - pb[n]).max())
            if not err <= rtol * scale:
                fail(f"{where}: summary step {k} probe {n}: {pa[n].tolist()} vs {pb[n].tolist()}")
            ca, cb = probe_cells(ta["probes"][n]), probe_cells(tb["probes"][n])
            if set(ca) != set(cb):
                fail(f"{where}: summary step {k} probe {n}: cell values {sorted(ca)} vs "
                     f"{sorted(cb)}")
            for key in ca:
                va = np.array(ca[key], dtype=float)
                vb = np.array(cb[key], dtype=float)
                # Relative to the field over the whole step (the probe's triangle may carry a
                # small value of a large field).
                j = conv_ids.index(k) if k in conv_ids else -1
                field = a.fields[j][key]["array"] if 0 <= j < len(a.fields) and key in a.fields[
                    j] else va
                floor = resultant_floor(a.fields[j], key) if 0 <= j < len(a.fields) else 0.0
                base = key[: -len("_nodal")] if key.endswith("_nodal") else key
                floor = max(floor, (floors or {}).get(key, 0.0), (floors or {}).get(base, 0.0))
                fscale = max(float(np.abs(field).max()), floor, 1e-300)
                if va.shape != vb.shape or not float(np.abs(va - vb).max()) <= rtol * fscale:
                    fail(f"{where}: summary step {k} probe {n} {key}: {va.tolist()} vs "
                         f"{vb.tolist()}")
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
    ap.add_argument("--floor", action="append", default=[], metavar="FIELD=VALUE",
                    help="with --compare: compare FIELD relative to at least VALUE (a field whose "
                         "values are all round-off, such as the moments of a free plate under a "
                         "temperature change, against the scale they would have)")
    ap.add_argument("--krylov-within", type=int, default=None, metavar="N",
                    help="with --compare: the two runs' Krylov iterations (summary.json "
                         "solver.krylov_iterations, all solves) differ by at most N")
    args = ap.parse_args()
    floors = {}
    for item in args.floor:
        name, _, value = item.partition("=")
        floors[name] = float(value)
    log = (lambda m: None) if args.quiet else (lambda m: print(m, flush=True))
    try:
        a = Output(args.dir, args.probe_tol, log)
        if args.compare:
            b = Output(args.compare, args.probe_tol, log)
            compare(a, b, args.rtol, log, floors)
            if args.krylov_within is not None:
                ka = a.summary["solver"]["krylov_iterations"]
                kb = b.summary["solver"]["krylov_iterations"]
                if abs(ka - kb) > args.krylov_within:
                    raise CheckError(f"Krylov iterations {ka} ({args.dir}) and {kb} "
                                     f"({args.compare}) differ by more than {args.krylov_within}")
                log(f"Krylov iterations {ka} and {kb}, within {args.krylov_within}")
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
