#!/usr/bin/python3
"""Write docs/VERIFICATION.md and docs/verification/ from the study folders of tools/verify.sh.

usage: make_verification_doc.py STUDY_ROOT DOCS_DIR   (tools/verify.sh calls it)
"""
import json
import math
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# Section 5's studies (tools/verify.sh), in the order of the document.
SECTION_STUDIES = ["sections_stepped", "sections_ortho", "sections_crossply",
                   "sections_angleply", "sections_bimetal", "sections_bimetal_arc",
                   "sections_i_beam", "sections_i_beam_offset"]


def load(root):
    studies = {}
    for name in sorted(os.listdir(root)):
        p = os.path.join(root, name, "study.json")
        if os.path.exists(p):
            with open(p) as f:
                studies[name] = json.load(f)
    return studies


def row(st, label, variant, h):
    for r in st.get(label, {}).get("rows", []):
        if r["variant"] == variant and abs(r["size"] - h) < 1e-12:
            return r
    return None


def e(st, label, variant, h):
    r = row(st, label, variant, h)
    if not r or r["status"] != "ok":
        return "n/a (missing or FAILED)"
    return f"{100 * r['rel_error']:+.2f} %"


# The bending models and the variant names tools/verify.sh gives them (the first one present in
# a study is used: hinge_stvk in the plate studies that also vary the membrane, hinge in the
# others; "default" in studies run without variants before the default became morley).
MODELS = ["hinge", "midedge", "morley"]
VARIANT_NAMES = {"hinge": ("hinge_stvk", "hinge", "default"), "midedge": ("midedge",),
                 "morley": ("morley",)}


def variant(st, label, model):
    have = {r["variant"] for r in st.get(label, {}).get("rows", [])}
    for name in VARIANT_NAMES.get(model, (model,)):
        if name in have:
            return name
    return None


def rows_of(st, label, model):
    """The model's rows of a study, coarse to fine (empty when the study or variant is missing)."""
    v = variant(st, label, model)
    rs = [r for r in st.get(label, {}).get("rows", []) if r["variant"] == v] if v else []
    return sorted(rs, key=lambda r: -r["size"])


def ok(r):
    return bool(r) and r.get("status") == "ok" and isinstance(r.get("rel_error"), (int, float)) \
        and math.isfinite(r["rel_error"])


def rm(st, label, model, h):
    v = variant(st, label, model)
    return row(st, label, v, h) if v else None


def em(st, label, model, h):
    """Relative error of a model at size h, as text ("n/a ..." when missing or failed)."""
    v = variant(st, label, model)
    return e(st, label, v, h) if v else "n/a (missing)"


def sense(r):
    """too stiff / too flexible: |computed| below or above |reference|."""
    if not ok(r) or r["rel_error"] == 0 or not math.isfinite(r.get("reference", float("nan"))):
        return ""
    return "too flexible" if r["rel_error"] * r["reference"] > 0 else "too stiff"


def es(st, label, model, h):
    """em() with too stiff / too flexible."""
    r = rm(st, label, model, h)
    text = em(st, label, model, h)
    return f"{text} ({sense(r)})" if ok(r) and sense(r) else text


def hfmt(h):
    """1/64 for the plate sizes, 0.5 for the shells'."""
    if 0 < h <= 1 / 16 and abs(1 / h - round(1 / h)) < 1e-9:
        return f"1/{round(1 / h)}"
    return f"{h:g}"


def orders(st, label, model):
    """The study's order column for a model: '1/16 -> 1/32: 1.87, ...' (n/a when none)."""
    rs, out = rows_of(st, label, model), []
    for a, b in zip(rs, rs[1:]):
        o = b.get("order")
        if ok(a) and ok(b) and isinstance(o, (int, float)) and math.isfinite(o):
            out.append(f"{o:.2f} ({hfmt(a['size'])} -> {hfmt(b['size'])})")
    return ", ".join(out) if out else "n/a"


def within(st, label, model, tol):
    """The coarsest run from which every finer size of the study is within tol (or None)."""
    rs = rows_of(st, label, model)
    for i, r in enumerate(rs):
        if all(ok(x) and abs(x["rel_error"]) <= tol for x in rs[i:]):
            return r
    return None


def within_text(st, label, model, tol):
    rs = rows_of(st, label, model)
    if not rs:
        return "n/a"
    r = within(st, label, model, tol)
    if r is None:
        fin = [x for x in rs if ok(x)]
        return f"no ({100 * fin[-1]['rel_error']:+.2f} % at {hfmt(fin[-1]['size'])})" if fin \
            else "no (FAILED)"
    return f"{hfmt(r['size'])}: {r['total_s']:.2f} s"


def cheapest(st, label, tol):
    """The model that reaches tol (from some size on) in the least total time, as text."""
    best = None
    for m in MODELS:
        r = within(st, label, m, tol)
        if r is not None and math.isfinite(r.get("total_s", float("nan"))) and \
                (best is None or r["total_s"] < best[1]["total_s"]):
            best = (m, r)
    if best is None:
        return "none of the models" if any(rows_of(st, label, m) for m in MODELS) else "n/a"
    m, r = best
    return f"{m} (h = {hfmt(r['size'])}, {r['unknowns']} unknowns, {r['total_s']:.2f} s)"


def need(st, label, model, tol):
    """'h = 1/128 (57708 unknowns, 4.68 s)': where a model gets within tol for good."""
    r = within(st, label, model, tol)
    if r is None:
        return "n/a" if not rows_of(st, label, model) else "a finer mesh than the study's"
    return f"h = {hfmt(r['size'])} ({r['unknowns']} unknowns, {r['total_s']:.2f} s)"


def closest(st, label, h):
    """The model with the smallest |error| at size h, as text."""
    rs = [(m, rm(st, label, m, h)) for m in MODELS]
    rs = [(m, r) for m, r in rs if ok(r)]
    if not rs:
        return "n/a"
    m, r = min(rs, key=lambda x: abs(x[1]["rel_error"]))
    return f"{m} ({100 * r['rel_error']:+.2f} %)"


def val(st, label, model, h, key, spec):
    r = rm(st, label, model, h)
    x = r.get(key) if r and r.get("status") == "ok" else None
    if not isinstance(x, (int, float)) or not math.isfinite(x):
        return "n/a"
    return format(x, spec)


def ratio(st, label, model, base, h, key):
    a, b = rm(st, label, model, h), rm(st, label, base, h)
    try:
        x = a[key] / b[key] if a["status"] == b["status"] == "ok" else float("nan")
    except (TypeError, KeyError, ZeroDivisionError):
        x = float("nan")
    return f"{x:.2f}" if math.isfinite(x) else "n/a"


def per_step(st, label, model, h):
    r = rm(st, label, model, h)
    if not r or r.get("status") != "ok" or not r.get("steps"):
        return "n/a"
    return f"{r['newton'] / r['steps']:.1f}"


# The summary by model: (label, what, sizes).
SUMMARY = [
    ("plate_simply_supported", "square, simply supported, unstructured", [1 / 64, 1 / 128]),
    ("plate_clamped", "square, clamped, unstructured", [1 / 64, 1 / 128]),
    ("plate_ss_point", "square, simply supported, point load", [1 / 64, 1 / 128]),
    ("plate_clamped_point", "square, clamped, point load", [1 / 64, 1 / 128]),
    ("disk_clamped", "disk, clamped", [1 / 64, 1 / 128]),
    ("disk_clamped_point", "disk, clamped, point load", [1 / 64, 1 / 128]),
    ("plate_simply_supported_structured_p0", "square, s.s., structured, one diagonal direction",
     [1 / 64, 1 / 128]),
    ("plate_simply_supported_structured_p1", "square, s.s., structured, alternating diagonals",
     [1 / 64, 1 / 128]),
    ("plate_simply_supported_structured_p2", "square, s.s., structured, mirrored quadrants",
     [1 / 64, 1 / 128]),
    ("plate_clamped_structured_p0", "square, clamped, structured, one diagonal direction",
     [1 / 64, 1 / 128]),
    ("plate_clamped_structured_p1", "square, clamped, structured, alternating diagonals",
     [1 / 64, 1 / 128]),
    ("plate_clamped_structured_p2", "square, clamped, structured, mirrored quadrants",
     [1 / 64, 1 / 128]),
    ("scordelis_lo", "Scordelis-Lo roof, quarter (nu = 0)", [0.5, 0.25]),
    ("scordelis_lo_full", "Scordelis-Lo roof, full (nu = 0)", [0.5]),
    ("pinched_cylinder", "pinched cylinder, octant (nu = 0.3)", [5, 2.5]),
    ("pinched_hemisphere", "pinched hemisphere, quarter (nu = 0.3)", [0.5, 0.25]),
    ("cantilever_shear", "cantilever, end shear (large deflection)", [0.25, 0.125]),
    ("rollup", "roll-up by an end moment", [0.25, 0.125]),
    ("slit_annulus", "slit annular plate", [0.5]),
]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    root, docs = sys.argv[1], sys.argv[2]
    st = load(root)
    if not st:
        sys.exit(f"make_verification_doc.py: no study.json under {root} (run tools/verify.sh)")
    vdir = os.path.join(docs, "verification")
    os.makedirs(vdir, exist_ok=True)
    for label in st:
        for ext in ("md", "csv", "png"):
            src = os.path.join(root, label, f"study.{ext}")
            if os.path.exists(src):
                shutil.copy(src, os.path.join(vdir, f"{label}.{ext}"))
    try:
        commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "src", "include"],
                               capture_output=True, text=True).stdout.strip()
    except OSError:
        commit, dirty = "?", ""
    out = []
    w = out.append
    w("# Verification of thinshell\n")
    wall = sum(r.get("wall_s", 0) for s in st.values() for r in s.get("rows", [])
               if isinstance(r.get("wall_s"), (int, float)) and math.isfinite(r["wall_s"]))
    w("Generated by **`tools/verify.sh`** (about 16 minutes on 2 cores; the thinshell runs "
      f"behind this document took {wall / 60:.1f} minutes of wall time); do not edit by hand. "
      f"Source: commit {commit}{' with local changes in src/ or include/' if dirty else ''}, "
      f"{os.cpu_count()} cores. Each table is one `tools/study.py` run; its CSV and plot are in "
      "`docs/verification/`, the raw runs (summary.json, stdout, command line) in "
      "`results/study/<label>/`. The reference cases are in [docs/benchmarks.md](benchmarks.md); "
      "the ctest tests with their tolerances are in `tests/verification/CMakeLists.txt` and "
      "`tests/solver/CMakeLists.txt`.\n")
    w("Columns: h the target element size (`-mesh_size`, or 1/n for the structured square), "
      "unknowns 3 x vertices (hinge and midedge models; the morley model adds one rotation per "
      "edge, about twice as many on the same mesh), relative error (computed - reference)/"
      "|reference| of the reference probe (the center deflection for the plates), observed "
      "order log(e1/e2)/log(h1/h2) between successive sizes (noisy "
      "where the error changes sign or is near zero), Newton iterations summed over the load "
      "steps, thinshell's own timing (setup = mesh generation, partition, distribution, "
      "preallocation; assembly; solve = Newton including factorizations; total), peak = max "
      "RSS of the largest rank.\n")

    w("## Summary: the three bending models, error against cost\n")
    w("`hinge` (discrete-shells hinges, effective Poisson ratio -1/3, "
      "[theory/hinge_energies.md](theory/hinge_energies.md)), "
      "`midedge` (averaged mid-edge normals, the material's nu, no extra unknowns) and `morley` "
      "(the default; mid-edge edge directors, the material's nu, one rotation unknown per edge; "
      "Morley's plate element in the flat limit), [theory/midedge.md](theory/midedge.md); "
      "`-model_bending hinge|midedge|morley`, "
      "the variants of the same name in the tables below (`hinge_stvk` in the plate studies that "
      "also vary the membrane). Error and total time (thinshell's setup + solve, 1 rank) of each "
      "model on the same mesh; unknowns: hinge and midedge / morley.\n")
    w("| case | h | unknowns | hinge error | s | midedge error | s | morley error | s |")
    w("|---|---|---|---|---|---|---|---|---|")
    for label, what, sizes in SUMMARY:
        if label not in st:
            w(f"| {what} | | n/a (study missing) | | | | | | |")
            continue
        sizes = [h for h in sizes if any(rm(st, label, m, h) for m in MODELS)]
        if not sizes:
            w(f"| {what} | | n/a (sizes missing) | | | | | | |")
        for h in sizes:
            cells = []
            for m in MODELS:
                r = rm(st, label, m, h)
                if r is None:
                    cells += ["n/a", ""]
                elif r["status"] != "ok":
                    cells += ["FAILED", ""]
                else:
                    cells += [f"{100 * r['rel_error']:+.3f} %", f"{r['total_s']:.2f}"]
            unk = " / ".join(val(st, label, m, h, "unknowns", "d") for m in ("hinge", "morley"))
            w(f"| {what} | {hfmt(h)} | {unk} | " + " | ".join(cells) + " |")
    w("")
    w("Where each model gets to a given accuracy, and at what cost: the coarsest size from which "
      "every finer size of the study is within the tolerance, with its total time (\"no\": "
      "not within it at the finest size that ran, whose error is given). Plots of error "
      "against time and against unknowns, one line per model, are under each table below.\n")
    w("| case | hinge 1 % | midedge 1 % | morley 1 % | hinge 0.2 % | midedge 0.2 % | "
      "morley 0.2 % |")
    w("|---|---|---|---|---|---|---|")
    for label, what, _ in SUMMARY:
        if label in st:
            w(f"| {what} | " + " | ".join(within_text(st, label, m, tol) for tol in (0.01, 0.002)
                                         for m in MODELS) + " |")
    w("")

    w("## Summary: what each accuracy costs (section 1, hinge model, unstructured meshes)\n")
    w("| case | h | unknowns | error | Newton its | total s | peak MiB |")
    w("|---|---|---|---|---|---|---|")
    for label in ["plate_simply_supported", "plate_clamped", "plate_ss_point",
                  "plate_clamped_point", "disk_clamped", "disk_clamped_point"]:
        for r in st.get(label, {}).get("rows", []):
            if r["variant"] != "hinge_stvk":
                continue
            if r["status"] != "ok":
                w(f"| {label} | {r['size']:g} | FAILED: {r['message']} | | | | |")
                continue
            w(f"| {label} | {r['size']:g} | {r['unknowns']} | {100 * r['rel_error']:+.3f} % | "
              f"{r['newton']} | {r['total_s']:.2f} | {r['peak_mib']:.0f} |")
    w("")

    w("## Reading\n")
    w("**Where the hinge model converges.** On the unstructured (gmsh Frontal-Delaunay, nearly "
      "equilateral) meshes every section-1 plate converges to its reference: at h = 1/128 the "
      f"simply supported square is at {e(st, 'plate_simply_supported', 'hinge_stvk', 0.0078125)}, "
      f"the clamped square at {e(st, 'plate_clamped', 'hinge_stvk', 0.0078125)}, the point-loaded "
      f"squares at {e(st, 'plate_ss_point', 'hinge_stvk', 0.0078125)} (simply supported) and "
      f"{e(st, 'plate_clamped_point', 'hinge_stvk', 0.0078125)} (clamped), the clamped disk at "
      f"{e(st, 'disk_clamped', 'hinge_stvk', 0.0078125)} (uniform) and "
      f"{e(st, 'disk_clamped_point', 'hinge_stvk', 0.0078125)} (point). The clamped square "
      "converges monotonically, at order 1.7-1.9 down to h = 1/128, slowing to 1.2 at 1/256 "
      "(+0.027 %, 2 ranks, plate_clamped_2ranks). The simply supported square does not "
      "converge monotonically: its error changes sign between sizes (-1.3 % at h = 1/32, "
      "+0.01 % at 1/64, +0.08 % at 1/128), so its observed orders are meaningless and the "
      "1/64 figure is partly luck; what is solid is |error| < 0.2 % from h = 1/64 on. These "
      "deflections do not depend on nu, so the hinge model's effective Poisson ratio of -1/3 "
      "([Effective Poisson ratio](theory/hinge_energies.md#effective-poisson-ratio)) does not show "
      "here; that is exactly why they pass. Anything "
      "that does depend on nu (moments, free edges, curved simply supported edges, twisting) "
      "would be biased and is not verified by these cases.\n")
    w("**The mid-edge models on unstructured meshes** (`-model_bending midedge` and `morley`, "
      "variants `midedge` and `morley` in every section-1 table except the sliver and 2-rank "
      "studies). Both use the material's nu, so they are the models for the cases of sections 2 "
      "and 3 where nu matters; on these plates, whose deflection does not depend on nu, they "
      "just have to converge. **morley** (one rotation unknown per edge; in the flat limit "
      "Morley's plate element, which converges on any mesh): simply supported "
      f"{es(st, 'plate_simply_supported', 'morley', 0.015625)} at h = 1/64 and "
      f"{es(st, 'plate_simply_supported', 'morley', 0.0078125)} at 1/128, clamped "
      f"{es(st, 'plate_clamped', 'morley', 0.015625)} and "
      f"{es(st, 'plate_clamped', 'morley', 0.0078125)}. **midedge** (averaged mid-edge normals, "
      "no extra unknowns) is exact only where neighbouring triangles are point-symmetric about "
      "their shared edge (regular grids, [theory/midedge.md](theory/midedge.md#accuracy)), which a "
      "Frontal-Delaunay mesh is "
      "not, so a small bias remains: simply supported "
      f"{es(st, 'plate_simply_supported', 'midedge', 0.015625)} at h = 1/64 and "
      f"{es(st, 'plate_simply_supported', 'midedge', 0.0078125)} at 1/128, clamped "
      f"{es(st, 'plate_clamped', 'midedge', 0.015625)} and "
      f"{es(st, 'plate_clamped', 'midedge', 0.0078125)}.\n")
    w("**Observed order at clamped edges** (plate_clamped, the order column between successive "
      f"sizes): hinge {orders(st, 'plate_clamped', 'hinge')}; midedge "
      f"{orders(st, 'plate_clamped', 'midedge')}; morley {orders(st, 'plate_clamped', 'morley')}. "
      "Order 2 is what Morley's element gives for the deflection (O(h^2); O(h) in the energy). "
      "A negative or erratic order means the error changed sign or stopped shrinking: midedge's "
      "clamped errors at h = 1/16, 1/32, 1/64, 1/128 are "
      + ", ".join(em(st, 'plate_clamped', 'midedge', h) for h in (0.0625, 0.03125, 0.015625,
                                                                   0.0078125))
      + ", i.e. its bias, not a rate. Simply supported (plate_simply_supported): hinge "
      f"{orders(st, 'plate_simply_supported', 'hinge')}; midedge "
      f"{orders(st, 'plate_simply_supported', 'midedge')}; morley "
      f"{orders(st, 'plate_simply_supported', 'morley')}.\n")
    w("**Point loads.** Kirchhoff theory gives a finite deflection under a point load (only the "
      "moments are log-singular), and the discrete model converges to it, more slowly and less "
      "regularly than under a uniform load (the stencil at the load point carries the "
      "singularity). The clamped square's reference is the series of "
      "tests/solver/plate_series.py, 0.00561202 P a^2/D (Timoshenko tabulates 0.0056; the "
      "tables below computed against 0.0056 are 0.21 % higher than against the series until "
      "tools/verify.sh is run again). All four point-load cases are within 1 % "
      "at the ctest sizes (h = 1/64 squares, 1/32 disks). The mid-edge models at h = 1/64: "
      f"simply supported midedge {em(st, 'plate_ss_point', 'midedge', 0.015625)}, morley "
      f"{em(st, 'plate_ss_point', 'morley', 0.015625)}; clamped midedge "
      f"{em(st, 'plate_clamped_point', 'midedge', 0.015625)}, morley "
      f"{em(st, 'plate_clamped_point', 'morley', 0.015625)}; at h = 1/128 morley "
      f"{em(st, 'plate_ss_point', 'morley', 0.0078125)} and "
      f"{em(st, 'plate_clamped_point', 'morley', 0.0078125)}, midedge "
      f"{em(st, 'plate_ss_point', 'midedge', 0.0078125)} and "
      f"{em(st, 'plate_clamped_point', 'midedge', 0.0078125)}.\n")
    w("**Disks.** The boundary of disk.geo is a polygon inscribed in the circle (radius short "
      "by about h^2/8 between the boundary nodes), which alone would make the disk slightly "
      "stiff; the computed deflections are nevertheless slightly large (the hinge model's "
      "discretization error dominates) and converge irregularly below 0.1 % from h = 1/32 on. "
      "The mid-edge models, uniform load: midedge "
      f"{em(st, 'disk_clamped', 'midedge', 0.015625)} at h = 1/64 and "
      f"{em(st, 'disk_clamped', 'midedge', 0.0078125)} at 1/128, morley "
      f"{em(st, 'disk_clamped', 'morley', 0.015625)} and "
      f"{em(st, 'disk_clamped', 'morley', 0.0078125)}; point load: midedge "
      f"{em(st, 'disk_clamped_point', 'midedge', 0.015625)} and "
      f"{em(st, 'disk_clamped_point', 'midedge', 0.0078125)}, morley "
      f"{em(st, 'disk_clamped_point', 'morley', 0.015625)} and "
      f"{em(st, 'disk_clamped_point', 'morley', 0.0078125)}.\n")
    w("**Structured against unstructured meshes.** On the structured right-triangle meshes "
      "(meshes/square_structured.geo, all diagonals one way, alternating, or mirrored by "
      "quadrant) the hinge model does **not** converge: the error stalls at a mesh-dependent "
      "bias that refinement does not remove. Simply supported square at h = 1/128: "
      f"{em(st, 'plate_simply_supported_structured_p0', 'hinge', 0.0078125)} (one diagonal "
      f"direction), {em(st, 'plate_simply_supported_structured_p1', 'hinge', 0.0078125)} "
      f"(alternating), {em(st, 'plate_simply_supported_structured_p2', 'hinge', 0.0078125)} "
      "(mirrored quadrants); clamped: "
      f"{em(st, 'plate_clamped_structured_p0', 'hinge', 0.0078125)}, "
      f"{em(st, 'plate_clamped_structured_p1', 'hinge', 0.0078125)}, "
      f"{em(st, 'plate_clamped_structured_p2', 'hinge', 0.0078125)}. The discrete-shells "
      "weight 3|e|^2/A_e is consistent with a Kirchhoff plate only on (nearly) equilateral "
      "meshes; on right triangles the bending energy is anisotropic and too stiff "
      "([Bias on structured meshes and "
      "slivers](theory/hinge_energies.md#bias-on-structured-meshes-and-slivers)), and refining "
      "keeps the same triangle shapes and so the same "
      "bias. **Use unstructured, near-equilateral meshes with the hinge model.**\n")

    def pat3(case, model, h):
        return ", ".join(em(st, f"{case}_structured_p{p}", model, h) for p in (0, 1, 2))

    w("**The mid-edge models on structured meshes** (variants `midedge` and `morley` of the same "
      "studies; errors for patterns 0 / 1 / 2 = one diagonal direction / alternating / mirrored "
      "quadrants). **morley converges on every pattern**, as Morley's element does on any mesh: "
      f"simply supported {pat3('plate_simply_supported', 'morley', 0.015625)} at h = 1/64 and "
      f"{pat3('plate_simply_supported', 'morley', 0.0078125)} at 1/128; clamped "
      f"{pat3('plate_clamped', 'morley', 0.015625)} and "
      f"{pat3('plate_clamped', 'morley', 0.0078125)}. **midedge fails on alternating "
      "diagonals**: its averaged normals are exact only where neighbouring triangles are "
      "point-symmetric about their shared edge ([theory/midedge.md](theory/midedge.md#accuracy)), "
      "true with all diagonals one "
      "way (pattern 0) and inside each quadrant of pattern 2, but across an edge of pattern 1 the "
      "two triangles are mirror images. Simply supported "
      f"{pat3('plate_simply_supported', 'midedge', 0.015625)} at h = 1/64 and "
      f"{pat3('plate_simply_supported', 'midedge', 0.0078125)} at 1/128; clamped "
      f"{pat3('plate_clamped', 'midedge', 0.015625)} and "
      f"{pat3('plate_clamped', 'midedge', 0.0078125)}: on pattern 1 the error stays at tens of "
      "percent, more than the hinge model's there. **On structured meshes use the morley "
      "model.**\n")
    # The sliver studies' hinge variant ("default" in studies run when hinge was the default).
    sliver = variant(st, "plate_simply_supported_sliver", "hinge") or "hinge"
    w("**Sliver triangles.** meshes/square_sliver.geo puts a strip of width 1.5e-5 along the "
      "left edge (slivers of aspect ratio h/w, about 1e3 at h = 1/64). Newton converges in 2-3 "
      "iterations with the default tolerances. Clamped, the slivers are harmless "
      f"({e(st, 'plate_clamped_sliver', sliver, 0.015625)} at h = 1/64, "
      f"{e(st, 'plate_clamped_sliver', sliver, 0.0078125)} at 1/128). Simply supported, "
      f"the plate is far too stiff ({e(st, 'plate_simply_supported_sliver', sliver, 0.015625)}"
      " at h = 1/64), and refinement does not help: the hinges between two slivers have weight "
      "3|e|^2/A_e ~ 3 h/w, about 1e3 times a normal hinge, and penalize the twist w_xy along "
      "the pinned edge, which the simply supported solution needs (corner reactions). The "
      "slivers act as a partial clamp. This is a property of the hinge model, not of the "
      "solver; avoid slivers at simply supported or free edges. The morley model, where the "
      "study ran it, is unaffected: simply supported "
      f"{e(st, 'plate_simply_supported_sliver', 'morley', 0.015625)} at h = 1/64.\n")
    w("**Membrane: stvk against linear, nonlinear against -model_linear.** At w/t ~ 1e-4 the "
      "three variants agree to 6-7 digits (the tables list them side by side), so the "
      "section-1 figures do not depend on the membrane model. The nonlinear path costs 2 "
      "Newton iterations instead of one linear solve: about 2x the solve time at every size.\n")
    w("**Cost.** The direct solver (MUMPS LU) dominates: the time grows a little faster than "
      "the unknowns (about 4x per halving of h at these sizes); with the hinge model 0.1 % on "
      f"the clamped square needs {need(st, 'plate_clamped', 'hinge', 0.001)}, 1 % needs "
      f"{need(st, 'plate_clamped', 'hinge', 0.01)}. See the plots (error against total wall "
      "time) for each case. On 2 "
      "ranks (plate_clamped_2ranks) the same answers are reproduced to round-off; the "
      "speed-up on this 2-core machine is modest.\n")
    pc, h128 = "plate_clamped", 0.0078125
    w("**Cost of the three models** (plate_clamped at h = 1/128, the same mesh, 1 rank, 2 Newton "
      "iterations each). Unknowns: hinge and midedge "
      f"{val(st, pc, 'hinge', h128, 'unknowns', 'd')}, morley "
      f"{val(st, pc, 'morley', h128, 'unknowns', 'd')} "
      f"(x {ratio(st, pc, 'morley', 'hinge', h128, 'unknowns')}: 3 per vertex plus one per edge, "
      "and a triangle mesh has about 3 edges per vertex). Total time hinge "
      f"{val(st, pc, 'hinge', h128, 'total_s', '.2f')} s, midedge "
      f"{val(st, pc, 'midedge', h128, 'total_s', '.2f')} s "
      f"(x {ratio(st, pc, 'midedge', 'hinge', h128, 'total_s')}), morley "
      f"{val(st, pc, 'morley', h128, 'total_s', '.2f')} s "
      f"(x {ratio(st, pc, 'morley', 'hinge', h128, 'total_s')}); of it the assembly "
      f"{val(st, pc, 'hinge', h128, 'assembly_s', '.2f')} / "
      f"{val(st, pc, 'midedge', h128, 'assembly_s', '.2f')} / "
      f"{val(st, pc, 'morley', h128, 'assembly_s', '.2f')} s and the solve (factorizations) "
      f"{val(st, pc, 'hinge', h128, 'solve_s', '.2f')} / "
      f"{val(st, pc, 'midedge', h128, 'solve_s', '.2f')} / "
      f"{val(st, pc, 'morley', h128, 'solve_s', '.2f')} s; peak memory "
      f"{val(st, pc, 'hinge', h128, 'peak_mib', '.0f')} / "
      f"{val(st, pc, 'midedge', h128, 'peak_mib', '.0f')} / "
      f"{val(st, pc, 'morley', h128, 'peak_mib', '.0f')} MiB. midedge pays for its wider stencil "
      "(a triangle and its three neighbours, 18 dofs) in assembly and fill-in, morley (21 dofs "
      "per triangle) in unknowns. Per accuracy (the second summary table), the cheapest model "
      "within 0.5 % from some size on: simply supported square "
      f"{cheapest(st, 'plate_simply_supported', 0.005)}; clamped "
      f"{cheapest(st, 'plate_clamped', 0.005)}; clamped, alternating structured "
      f"{cheapest(st, 'plate_clamped_structured_p1', 0.005)}; clamped disk "
      f"{cheapest(st, 'disk_clamped', 0.005)}.\n")

    def tables(labels):
        for label in labels:
            if label not in st:
                w(f"### {label}\n\nTODO: study missing (tools/verify.sh did not produce it).\n")
                continue
            w(f"### {label}\n")
            with open(os.path.join(vdir, f"{label}.md")) as f:
                w(f.read())
            w(f"![{label}](verification/{label}.png)  CSV: "
              f"[verification/{label}.csv](verification/{label}.csv)\n")

    w("## 1. Kirchhoff plates, small deflection\n")
    order = ["plate_simply_supported", "plate_clamped", "plate_ss_point", "plate_clamped_point",
             "disk_clamped", "disk_clamped_point", "plate_clamped_2ranks",
             "plate_simply_supported_structured_p0", "plate_simply_supported_structured_p1",
             "plate_simply_supported_structured_p2", "plate_clamped_structured_p0",
             "plate_clamped_structured_p1", "plate_clamped_structured_p2",
             "plate_simply_supported_sliver", "plate_clamped_sliver"]
    later = {"scordelis_lo", "scordelis_lo_full", "pinched_cylinder", "pinched_hemisphere",
             "cantilever_shear", "rollup", "slit_annulus"} | set(SECTION_STUDIES)
    order += [k for k in st if k not in order and k not in later]
    tables(order)

    w("## 2. Linear shells (Scordelis-Lo, pinched cylinder, pinched hemisphere)\n")
    w("The three bending models (variants `hinge`, `midedge`, `morley`), `-model_linear`, "
      "unstructured meshes, symmetry supports as in the references (quarter, octant and quarter "
      "models; all three models support symmetry planes; the ctest `scordelis_lo_symmetry` "
      "checks that the quarter roof and the full roof on its own mesh agree to 2e-5). "
      "scordelis_lo_full, the whole roof without symmetry planes, checks the symmetry planes "
      "of every model: at h = 0.5 quarter / full roof hinge "
      f"{em(st, 'scordelis_lo', 'hinge', 0.5)} / {em(st, 'scordelis_lo_full', 'hinge', 0.5)}, "
      f"midedge {em(st, 'scordelis_lo', 'midedge', 0.5)} / "
      f"{em(st, 'scordelis_lo_full', 'midedge', 0.5)}, morley "
      f"{em(st, 'scordelis_lo', 'morley', 0.5)} / {em(st, 'scordelis_lo_full', 'morley', 0.5)} "
      "(different meshes, so they agree to the discretization error, not to round-off).\n")
    w("**Reading.** The pinched cylinder (nu = 0.3, membrane and bending mixed, a point load) "
      "converges with the hinge model to within about 1-2 % of 1.8248e-5 "
      f"({em(st, 'pinched_cylinder', 'hinge', 5)} "
      f"at h = 5, {em(st, 'pinched_cylinder', 'hinge', 2.5)} at h = 2.5), slightly too "
      "flexible; the remaining error does not shrink steadily (the point load's stencil and the "
      "hinge model's bias). The Scordelis-Lo roof (nu = 0, free straight edges) stalls about "
      f"10 % too stiff ({em(st, 'scordelis_lo', 'hinge', 0.25)} at h = 0.25): the answer is "
      "governed by bending with twist near the free edge, where the hinge model's effective "
      "Poisson ratio of -1/3 ([Effective Poisson "
      "ratio](theory/hinge_energies.md#effective-poisson-ratio)) replaces the material's 0. The "
      "pinched hemisphere is the worst case: about half the reference displacement "
      f"({em(st, 'pinched_hemisphere', 'hinge', 0.25)} at h = 0.25). Its deformation is nearly "
      "inextensional bending with tr K ~ 0, where the Kirchhoff-Love energy density is "
      "(D/2)[(tr K)^2 - 2(1 - nu) det K] = (D/2)(1.4 |det K|) for nu = 0.3, but the hinge model's "
      "is (D/2)(2(1 + 1/3)|det K|) = (D/2)(2.67 |det K|): 1.9 times stiffer, which is the "
      "factor observed. Refining the hinge model does not help these two cases; the mid-edge "
      "models do.\n")
    w("**The mid-edge models, where nu matters** ([theory/midedge.md](theory/midedge.md): the "
      "mid-edge shape operator "
      "with the material's nu, which removes the hinge model's Poisson bias). Scordelis-Lo "
      "quarter roof (nu = 0, bending with twist at the free edges): midedge "
      f"{es(st, 'scordelis_lo', 'midedge', 0.5)} at h = 0.5 and "
      f"{es(st, 'scordelis_lo', 'midedge', 0.25)} at 0.25, morley "
      f"{es(st, 'scordelis_lo', 'morley', 0.5)} and {es(st, 'scordelis_lo', 'morley', 0.25)}, "
      f"against the hinge model's {em(st, 'scordelis_lo', 'hinge', 0.25)}. Pinched hemisphere "
      "(nu = 0.3, nearly inextensional bending, the 1.4 |det K| energy above): morley "
      f"{es(st, 'pinched_hemisphere', 'morley', 0.5)} at h = 0.5 and "
      f"{es(st, 'pinched_hemisphere', 'morley', 0.25)} at 0.25; midedge "
      f"{es(st, 'pinched_hemisphere', 'midedge', 0.5)} and "
      f"{es(st, 'pinched_hemisphere', 'midedge', 0.25)}: the right energy, but the averaged "
      "normals keep their bias on the unstructured mesh of the sphere, as on the unstructured "
      "plates; the edge directors do not. Pinched cylinder (nu = 0.3, point load, membrane and "
      f"bending mixed): midedge {es(st, 'pinched_cylinder', 'midedge', 5)} at h = 5 and "
      f"{es(st, 'pinched_cylinder', 'midedge', 2.5)} at 2.5, morley "
      f"{es(st, 'pinched_cylinder', 'morley', 5)} and "
      f"{es(st, 'pinched_cylinder', 'morley', 2.5)}, hinge "
      f"{es(st, 'pinched_cylinder', 'hinge', 5)} and {es(st, 'pinched_cylinder', 'hinge', 2.5)}; "
      f"closest at h = 2.5: {closest(st, 'pinched_cylinder', 2.5)}. Cost at the finest size "
      "(total time hinge / midedge / morley): Scordelis-Lo "
      + " / ".join(val(st, 'scordelis_lo', m, 0.25, 'total_s', '.2f') for m in MODELS)
      + " s, hemisphere "
      + " / ".join(val(st, 'pinched_hemisphere', m, 0.25, 'total_s', '.2f') for m in MODELS)
      + " s, cylinder "
      + " / ".join(val(st, 'pinched_cylinder', m, 2.5, 'total_s', '.2f') for m in MODELS)
      + " s.\n")
    tables(["scordelis_lo", "scordelis_lo_full", "pinched_cylinder", "pinched_hemisphere"])
    w("## 3. Large deflection (cantilever, roll-up, slit annular plate)\n")
    w("Load steps with the energy line search (examples/*.yaml); the error is that of the tip "
      "(or rim) displacement at the full load.\n")
    w("**Reading.** The cantilever under end shear (nu = 0) is within about 1 % of the "
      f"elastica at P L^2/EI = 4 with the hinge model ({em(st, 'cantilever_shear', 'hinge', 0.25)} "
      "at h = 0.25), slightly too flexible, more so at smaller loads (+4 % at P L^2/EI = 1, "
      "+2.5 % at 2 on h = 0.25): a narrow strip with the hinge model's effective Poisson ratio "
      "-1/3 is up to 9/8 as flexible as a nu = 0 plate strip (the free long edges are where nu "
      "shows). The mid-edge models, with the material's nu = 0: midedge "
      f"{es(st, 'cantilever_shear', 'midedge', 0.25)} at h = 0.25 and "
      f"{es(st, 'cantilever_shear', 'midedge', 0.125)} at 0.125, morley "
      f"{es(st, 'cantilever_shear', 'morley', 0.25)} and "
      f"{es(st, 'cantilever_shear', 'morley', 0.125)} (hinge at 0.125: "
      f"{em(st, 'cantilever_shear', 'hinge', 0.125)}). The roll-up reaches the full circle "
      f"({em(st, 'rollup', 'hinge', 0.25)} on the tip's u_x at h = 0.25 with the hinge model, "
      f"morley {em(st, 'rollup', 'morley', 0.25)}; at 0.125 {em(st, 'rollup', 'hinge', 0.125)} "
      f"and {em(st, 'rollup', 'morley', 0.125)}; the hinge model's tip 0.006 above "
      "the clamp) only with u_y held on the strip (the benchmark is plane bending): without it, "
      "the unstructured mesh, which is not mirror-symmetric about the strip's midline, lets the "
      "strip twist sideways once the end has turned by about 150 degrees, and Newton fails "
      "there. The slit annular plate (nu = 0, bending and twisting) reaches the full lifting "
      f"load with {em(st, 'slit_annulus', 'hinge', 0.5)} on w_B at h = 0.5 (w_A -3.8 %) with the "
      f"hinge model, {em(st, 'slit_annulus', 'morley', 0.5)} with morley (at h = 1: "
      f"{em(st, 'slit_annulus', 'hinge', 1)} and {em(st, 'slit_annulus', 'morley', 1)}); "
      "on this thin (t = 0.03) plate Newton needs about 13 iterations per step with the "
      "secant predictor between load steps (-load_predictor secant, the default; 27 per step "
      "and 3 times the wall time without it), and still cuts back a few steps. Newton "
      "iterations per load step at h = 0.5: hinge "
      f"{per_step(st, 'slit_annulus', 'hinge', 0.5)}, morley "
      f"{per_step(st, 'slit_annulus', 'morley', 0.5)}; total time "
      f"{val(st, 'slit_annulus', 'hinge', 0.5, 'total_s', '.1f')} s and "
      f"{val(st, 'slit_annulus', 'morley', 0.5, 'total_s', '.1f')} s.\n")
    tables(["cantilever_shear", "rollup", "slit_annulus"])

    w("## 4. Stability at the extremes (ctest, label `verification`)\n")
    w("| test | what | tolerance | result (at writing) |")
    w("|---|---|---|---|")
    w("| thickness_1e-1 .. 1e-4, thin_plate_1e-5 | simply supported square, h = 1/64, t/a = "
      "1e-1 .. 1e-5, load scaled to w = 4e-4 t, the default morley model | 1 % | all +0.063 %, "
      "2 Newton iterations each (the hinge model: all +0.011 %) |")
    w("| large_deflection_ratio | clamped disk, t = 1e-3, h = 0.05, 10 load steps, the hinge "
      "model (morley gives the same to 1e-4): w/t = 46.4 and 93.0 under q and 8q | "
      "w(8q)/w(q) = 2 +- 0.01 (membrane limit w ~ q^(1/3)) | 2.0021 |")
    w("| large_deflection_hencky | the 8q run against Hencky's membrane solution (nu = 0.3) "
      "w0 = 0.662 a (q a/(E t))^(1/3) = 0.09400 (Timoshenko & Woinowsky-Krieger sec. 96) | "
      "2 % | -1.1 % (0.09298); h = 0.025 gives the same to 1e-4 |")
    w("| sliver_clamped | clamped square with the sliver strip, h = 1/64, hinge model | 1 % | "
      "+0.31 % |")
    w("| sliver_ss_converges | simply supported square with the sliver strip, hinge model | "
      "converges (35 %: documents the bias) | -30 % (see the reading) |")
    w("| sliver_ss_morley | the same with the morley model | 1 % | +0.064 % (as without the "
      "slivers) |")
    w("| v_fold_np1, v_fold_np2 | V folded by 179 deg (meshes/v_fold.geo), hinge model, far "
      "edges clamped, "
      "flaps pushed apart | mirror symmetry to 1e-6 relative, fold line u_z = 0 | "
      "symmetric to round-off, 3 Newton iterations |")
    w("")
    w("Timoshenko's energy approximation w/t + 0.488 (w/t)^3 = q a^4/(64 D t) (same section) "
      "gives w/t = 50 at q; the computed 46.4 is 7 % below it, consistent with the known "
      "stiffness of that one-term approximation; Hencky's membrane series is the sharper "
      "comparison at w/t ~ 100.\n")
    w("## 5. Real structures: sections, laminates, temperature, junctions\n")
    w("The cases of `tests/sections` ([guide/sections.md](guide/sections.md), theory in "
      "[theory/laminates.md](theory/laminates.md)), each against a reference that "
      "`tests/solver/check_sections.py value` computes from the case's own numbers: beam theory "
      "for the stepped cantilever (two sections, nu = 0); the Navier double series with D11, "
      "D22, D12 + 2 D66 of classical lamination theory for the orthotropic (E1/E2 = 25) and "
      "cross-ply [0/90/0] squares; the angle-ply [45/-45/-45/45] (D16, D26 nonzero, no series) "
      "against the converged reference in its case file; the bimetal strip's tip rise k L^2 / 2 "
      "with lamination theory's curvature (equal to Timoshenko's bimetal formula), on the "
      "linear model and, on the nonlinear path with its plies expanding along the strip only, "
      "the tip of the circular arc it curls into (0.79 rad); the I-beam cantilever (flanges and "
      "web joined at junction edges, span / depth 20) against beam theory with the web's shear, "
      "and the same with the web off the flanges' middle. The hinge model has no anisotropic "
      "form and no junctions: morley, and midedge on the plates. The ctest checks (tolerances "
      "of the issue: 0.5 % stepped and bimetal, 1 % plates, 2 % I-beams) run the examples' "
      "sizes; `ortho_buckling` (the orthotropic square's buckling load in uniaxial compression "
      "against the closed form) and the thermal plates (exact to round-off: a free plate "
      "curves by alpha dTg / t without a moment, a clamped one carries the moment and membrane "
      "force of its temperature, its edges' reactions N_T per length) are ctest only.\n")
    w("Reading. The stepped cantilever, the plates and the bimetal arc converge to their "
      "references at second order (the plates' morley error at h = 1/128: orthotropic "
      f"{es(st, 'sections_ortho', 'morley', 0.0078125)}, cross-ply "
      f"{es(st, 'sections_crossply', 'morley', 0.0078125)}, angle-ply "
      f"{es(st, 'sections_angleply', 'morley', 0.0078125)}; midedge, first order and below on "
      "these unstructured meshes, "
      f"{es(st, 'sections_ortho', 'midedge', 0.0078125)} on the orthotropic square). The "
      "isotropic bimetal strip converges to "
      f"{es(st, 'sections_bimetal', 'morley', 0.0625)}, not to zero: its plies also expand "
      "across the 1-wide strip, which curls that way too except at the clamp, whose restraint of "
      "that curl is a plate effect beam theory leaves out (the arc case's plies expand along the "
      "strip only, and it converges to the arc). The I-beam converges to its beam-theory "
      "reference within "
      f"{es(st, 'sections_i_beam', 'morley', 0.025)} at h = 0.025; the offset web to about "
      f"{es(st, 'sections_i_beam_offset', 'morley', 0.025)}: the reference is the symmetric "
      "section's, and the web meeting the flanges off their middle shares the shear and "
      "the flanges' stress differently (within the 2 % of its check).\n")
    tables(SECTION_STUDIES)
    # The accuracy-on-demand section (tools/accuracy_table.py prints its table) and the error
    # estimate's (docs/verification/error_estimate.md) are kept as they are,
    # its relative links rewritten from docs/verification/ to docs/.
    for name in ("accuracy.md", "adaptive.md", "error_estimate.md"):
        kept = os.path.join(vdir, name)
        if os.path.exists(kept):
            with open(kept) as f:
                out.append(f.read().rstrip("\n").replace("](../", "]("))
    path = os.path.join(docs, "VERIFICATION.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(path + ".tmp", path)
    print(f"wrote {path} and {vdir}/ ({len(st)} studies)")


if __name__ == "__main__":
    main()
