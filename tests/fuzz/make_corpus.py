#!/usr/bin/env python3
"""The fuzz corpus (issue 27, "inputs no one meant to write"): mutations of the valid examples.

    make_corpus.py --source REPO --out DIR [--gmsh gmsh] [--batches 24] [--seed 27]

writes DIR/manifest.json and the inputs under DIR: case files (examples/*.yaml broken one way
each), meshes (tests/meshes/square_*.msh and meshes/*.geo meshed by gmsh in formats 2.2 and 4.1,
ASCII and binary, broken one way each) and a few .geo files. Every input is one thinshell
command line (without -output); run_batch.py runs a batch of them on 1 and 2 ranks.

The corpus is deterministic: each input's random choices come from a random.Random seeded by
the seed and the input's name, so adding an input changes no other. Each manifest entry:
    name     unique, also the name of its files
    args     thinshell's arguments (absolute paths)
    expect   "any" (exit 0, 1 or 2), "error" (must be exit 2: the input is certainly wrong),
             "ok" (must be exit 0: the input is valid, such as a mesh with CRLF line ends)
    what     the mutation, one line
    batch    the ctest batch it runs in
"""
import argparse
import json
import os
import random
import shutil
import struct
import subprocess
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from msh_mutate import MshText, Msh4Binary, msh2_binary  # noqa: E402
from yaml_spans import spans  # noqa: E402

# Each example's mesh size in the corpus (coarse: a few hundred triangles at most), written into
# its mesh: {size: ...} before it is mutated.
COARSE = {
    "bimetal_strip": 0.5, "cantilever_shear": 0.5, "disk_clamped": 0.25,
    "disk_clamped_point": 0.25, "euler_strip_buckling": 0.5, "hinged_roof": 40, "i_beam": 0.2,
    "laminated_plate": 0.25, "pinched_cylinder": 40, "pinched_hemisphere": 2,
    "plate_buckling": 0.25, "plate_clamped": 0.25, "plate_clamped_point": 0.25,
    "plate_simply_supported": 0.25, "plate_ss_point": 0.25, "rollup": 0.5, "scordelis_lo": 5,
    "scordelis_lo_full": 5, "slit_annulus": 2, "stiffened_panel": 0.2,
}

# Lighter loads and fewer steps for the examples whose nonlinear paths are long (on 2 ranks of a
# busy machine a few of them take tens of seconds even on the coarse mesh): text replaced in the
# example before it is mutated.
FAST = {
    "bimetal_strip": [("steps: 5", "steps: 2")],
    "cantilever_shear": [("force_tip: [0, 0, 4]", "force_tip: [0, 0, 0.4]"),
                         ("steps: 8", "steps: 2")],
    "hinged_roof": [("steps: 150", "steps: 10"), ("max_factor: 1.1", "max_factor: 0.2")],
    "rollup": [("-52.35987755982988", "-5.235987755982988"), ("steps: 32", "steps: 2")],
    "slit_annulus": [("[0, 0, 3.2]", "[0, 0, 0.0032]"), ("steps: 20", "steps: 1")],
}


def fast_example(name, text):
    """The example with its coarse mesh size (and FAST's replacements) written in."""
    sp = spans(text)
    size = next(x for x in sp if x.kind == "scalar" and x.path == ("mesh", "size"))
    text = replace(text, size, str(COARSE[name]))
    for old, new in FAST.get(name, []):
        assert old in text, (name, old)
        text = text.replace(old, new)
    return text


# The meshes the mesh mutations start from: (name, source, size for gmsh, the case that uses it).
GEO_SOURCES = [
    ("strip", "meshes/cantilever_strip.geo", 1.0, "examples/cantilever_shear.yaml"),
    ("disk", "meshes/disk.geo", 0.4, "examples/disk_clamped.yaml"),
    ("ibeam", "meshes/i_beam.geo", 0.25, "examples/i_beam.yaml"),
    ("hemi", "meshes/hemisphere_quarter.geo", 3.0, "examples/pinched_hemisphere.yaml"),
    ("slit", "meshes/slit_annulus.geo", 2.5, "examples/slit_annulus.yaml"),
]

SQUARE_CASE = """# The case of the mutated square meshes (tests/fuzz/make_corpus.py): -mesh_file X.
mesh: {file: ../meshes/square.geo}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
bc: {pinned: boundary}
load: {pressure: 1.0e-4}
probe: center
probe_center: 0.5,0.5,0
"""

NUMBERS = ["1e308", "-1e308", "inf", "-inf", "nan", ".inf", "-.inf", ".nan", "-0", "1e-308",
           "4.9e-324", "1e999", "0x1p3", "1,5", "1e", "--1"]
WRONG_TYPES = ["[1, 2]", "{a: 1}", "abc", "~", '""', "true", "[[1, 2], [3]]", "[]", "{}",
               "'1.0'", "!!binary AAAA", "2001-12-14"]
BAD_GROUPS = ["nosuchgroup", "plaqu\u00e9", "\u677f", '""', "boundary boundary", "center,",
              ",", "*", "\U0001F600", "BOUNDARY", "boundary\u200b"]


def seeded(seed, name):
    return random.Random(zlib.crc32(("%d:%s" % (seed, name)).encode()))


class Corpus:
    def __init__(self, source, out, gmsh, seed):
        self.source, self.out, self.gmsh, self.seed = source, out, gmsh, seed
        self.inputs = []
        self.names = set()

    def rng(self, name):
        return seeded(self.seed, name)

    def path(self, *parts):
        p = os.path.join(self.out, *parts)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        return p

    def add(self, name, args, what, expect="any"):
        assert name not in self.names, name
        self.names.add(name)
        self.inputs.append({"name": name, "args": args, "expect": expect, "what": what})

    def write(self, rel, data):
        p = self.path(rel)
        with open(p, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode("utf-8", "surrogateescape"))
        return p


# ---------------------------------------------------------------------------------------------
# Case files.

def replace(text, span, new):
    return text[:span.start] + new + text[span.end:]


def is_number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def group_spans(sp):
    """Spans that name physical groups: the values of bc_*, load_force/moment, probe,
    reference_probe, and the section keys."""
    out = []
    for s in sp:
        p = [x for x in s.path if not isinstance(x, int)]
        if s.kind == "scalar" and not is_number(s.text):
            flat = "_".join(p)
            if (flat.startswith("bc_") or flat in ("load_force", "load_moment", "probe",
                                                   "reference_probe")):
                out.append(s)
        if s.kind == "key" and len(p) == 2 and p[0] == "section":
            out.append(s)
    return out


# Each example gets n mutations of each category (the first letters of their names), chosen at
# random among those case_mutations() makes.
CASE_CATEGORIES = [(("trunc", "garbage", "nul"), 1), (("tab", "dup", "unknown", "typo"), 1),
                   ("num", 2), (("type", "list"), 1), ("group", 1)]


def pick(muts, keep, n, rng):
    """The mutations named in keep, and n - len(keep) others at random."""
    kept = [m for m in muts if m[0] in keep]
    rest = [m for m in muts if m[0] not in keep]
    return kept + rng.sample(rest, max(0, min(len(rest), n - len(kept))))


def case_mutations(name, text, rng):
    """(suffix, new text or bytes, what) for one example."""
    sp = spans(text)
    nums = [s for s in sp if s.kind == "scalar" and is_number(s.text)]
    scalars = [s for s in sp if s.kind == "scalar"]
    seqs = [s for s in sp if s.kind == "seq"]
    keys = [s for s in sp if s.kind == "key"]
    lines = text.split("\n")
    out = []

    def flat(s):
        return "-" + "_".join(str(x) for x in s.path)

    # Truncated at two random offsets.
    for k in range(2):
        at = rng.randrange(1, len(text))
        out.append(("trunc%d" % k, text[:at], "truncated at byte %d of %d" % (at, len(text))))
    # Tabs: an indented line's indent, or after a key's colon, or before a top-level key.
    indented = [i for i, l in enumerate(lines) if l.startswith(" ") and l.strip() and
                not l.strip().startswith("#")]
    if indented:
        i = rng.choice(indented)
        t = lines[:]
        t[i] = "\t" + t[i].lstrip(" ")
        out.append(("tab_indent", "\n".join(t), "line %d indented with a tab" % (i + 1)))
    k = rng.choice(keys)
    colon = text.index(":", k.end)
    out.append(("tab_colon", text[:colon + 1] + "\t" + text[colon + 1:].lstrip(" "),
                "a tab after the colon of %s" % flat(k)))
    top = [i for i, l in enumerate(lines) if l and l[0].isalpha()]
    i = rng.choice(top)
    t = lines[:]
    t[i] = "\t" + t[i]
    out.append(("tab_top", "\n".join(t), "a tab before the top-level line %d" % (i + 1)))
    # Duplicate keys: a top-level line twice; a key twice inside a flow mapping, other value.
    i = rng.choice(top)
    t = lines[:]
    t.insert(i + 1, lines[i])
    out.append(("dup_line", "\n".join(t), "top-level line %d twice" % (i + 1)))
    flowkeys = [s for s in sp if s.kind == "key" and text.rfind("{", 0, s.start) >
                text.rfind("\n", 0, s.start)]
    if flowkeys:
        k = rng.choice(flowkeys)
        v = next((s for s in sp if s.kind == "scalar" and s.path == k.path), None)
        if v is not None:
            new = "%s, %s: %s" % (v.text, k.text, "7" if is_number(v.text) else "other")
            out.append(("dup_flow", replace(text, v, new),
                        "key %s twice in a flow mapping" % flat(k)))
    # Huge and non-finite numbers.
    for k, value in enumerate(rng.sample(NUMBERS, 4)):
        s = rng.choice(nums)
        out.append(("num%d" % k, replace(text, s, value), "%s: %s for %s" % (flat(s), value,
                    s.text)))
    # Wrong types.
    for k, value in enumerate(rng.sample(WRONG_TYPES, 3)):
        s = rng.choice(scalars)
        out.append(("type%d" % k, replace(text, s, value), "%s: %s for %s" % (flat(s), value,
                    s.text)))
    if seqs:
        s = rng.choice(seqs)
        items = [x for x in sp if x.kind == "scalar" and x.path[:-1] == s.path]
        choice = rng.randrange(3)
        if choice == 0:
            new, what = items[0].text, "a scalar for the list"
        elif choice == 1:
            new, what = "[%s]" % ", ".join(x.text for x in items[:-1]), "one item short"
        else:
            new, what = "[%s, 1]" % ", ".join(x.text for x in items), "one item more"
        out.append(("list", replace(text, s, new), "%s: %s" % (flat(s), what)))
    # Unknown groups (values that name groups, section names).
    gs = group_spans(sp)
    for k, value in enumerate(rng.sample(BAD_GROUPS, 2) if gs else []):
        s = rng.choice(gs)
        out.append(("group%d" % k, replace(text, s, value), "group %s (%s) renamed %s" %
                    (s.text, flat(s), value)))
    # Unknown option groups and misspelled keys.
    out.append(("unknown_group", text + "\nbogus: {x: 1, y: [1, 2]}\n",
                "an unknown top-level group"))
    k = rng.choice([k for k in keys if len(k.text) > 1])
    j = rng.randrange(len(k.text) - 1)
    typo = k.text[:j] + k.text[j + 1] + k.text[j] + k.text[j + 2:]
    if typo != k.text:
        out.append(("typo", replace(text, k, typo), "key %s misspelled %s" % (flat(k), typo)))
    # Garbage bytes.
    raw = text.encode()
    at = rng.randrange(len(raw))
    junk = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 8)))
    out.append(("garbage", raw[:at] + junk + raw[at:], "%d random bytes at byte %d" %
                (len(junk), at)))
    at = rng.randrange(len(raw))
    out.append(("nul", raw[:at] + b"\0" + raw[at:], "a NUL byte at byte %d" % at))
    return out


def special_cases():
    """Case files broken in ways that are not about one example (name, text or bytes, what)."""
    deep = "a: " + "{a: " * 2000 + "1" + "}" * 2000 + "\n"
    bomb = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):
        bomb.append("a%d: &a%d [%s]" % (i, i, ", ".join(["*a%d" % (i - 1)] * 10)))
    return [
        ("empty", b"", "an empty case file"),
        ("comments_only", "# nothing here\n", "only a comment"),
        ("null_doc", "~\n", "a null document"),
        ("scalar_doc", "hello\n", "a scalar document"),
        ("list_doc", "- mesh_file: x.msh\n- mesh_size: 1\n", "a list at the top"),
        ("two_docs", "mesh: {size: 0.5}\n---\nmesh: {size: 0.25}\n", "two YAML documents"),
        ("deep", deep, "mappings nested 2000 deep"),
        ("alias_bomb", "\n".join(bomb) + "\n", "aliases that expand to 1e9 scalars"),
        ("bom_crlf", b"\xef\xbb\xbf" + b"mesh: {file: ../meshes/square.geo, size: 0.5}\r\n"
         b"material: {E: 1, nu: 0.3, thickness: 0.01}\r\nbc: {clamped: boundary}\r\n"
         b"load: {pressure: 1e-6}\r\n", "a byte-order mark and CRLF line ends"),
        ("invalid_utf8", b"mesh: {file: ../meshes/\xff\xfe.geo}\n", "invalid UTF-8 in a value"),
        ("long_value", "mesh: {file: ../meshes/" + "x" * 6000 + ".geo}\n",
         "a 6000-character mesh path"),
        ("long_key", "k" * 3000 + ": 1\n", "a 3000-character key"),
        ("number_key", "1: 2\n3.5: {4: 5}\n", "number keys"),
        ("dash_key", "-mesh_size: 0.5\n", "a key that starts with '-'"),
        ("space_key", "mesh file: ../meshes/square.geo\n", "a key with a space"),
        ("mesh_dir", "mesh: {file: ../meshes}\n", "a folder as the mesh file"),
        ("mesh_devnull", "mesh: {file: /dev/null}\n", "/dev/null as the mesh file"),
        ("mesh_dir_geo", "mesh: {file: dir.geo}\n", "a folder named .geo as the mesh file"),
        ("mesh_dir_msh", "mesh: {file: dir.msh}\n", "a folder named .msh as the mesh file"),
        ("mesh_self", "mesh: {file: mesh_self.yaml}\n", "the case file as its own mesh"),
        ("anchor_ok", "m: &m {E: 1.092e6, nu: 0.3, thickness: 0.01}\nmaterial: *m\n",
         "an anchor and its alias"),
        ("merge_key", "base: &b {E: 1.092e6}\nmaterial: {<<: *b, nu: 0.3}\n", "a merge key"),
        ("tag_int", "mesh: {size: !!int 1}\n", "an explicit tag"),
        ("tag_unknown", "mesh: {size: !foo 1}\n", "an unknown local tag"),
        ("block_scalar", "mesh:\n  file: |\n    ../meshes/square.geo\n", "a literal block scalar"),
        ("unterminated_quote", "mesh: {file: \"../meshes/square.geo}\n", "an unterminated quote"),
        ("control_chars", "mesh: {file: \"\\x07\\x1b[31m\"}\n", "control characters in a path"),
        ("newline_value", "mesh: {file: \"a\\nthinshell: error: fake\"}\n",
         "a newline and a fake error line in a path"),
    ]


def add_cases(c):
    examples = sorted(f for f in os.listdir(os.path.join(c.source, "examples"))
                      if f.endswith(".yaml"))
    # The examples' relative mesh paths (../meshes/X.geo) resolve in DIR/meshes.
    os.makedirs(os.path.join(c.out, "meshes"), exist_ok=True)
    for f in os.listdir(os.path.join(c.source, "meshes")):
        shutil.copy(os.path.join(c.source, "meshes", f), os.path.join(c.out, "meshes", f))
    for f in examples:
        ex = f[:-5]
        text = fast_example(ex, open(os.path.join(c.source, "examples", f)).read())
        rng = c.rng(ex)
        muts = case_mutations(ex, text, rng)
        chosen = []
        for category, n in CASE_CATEGORIES:
            group = [m for m in muts if m[0].startswith(category)]
            chosen += rng.sample(group, min(n, len(group)))
        for suffix, data, what in chosen:
            name = "case_%s_%s" % (ex, suffix)
            p = c.write(os.path.join("cases", name + ".yaml"), data)
            c.add(name, [p], "examples/%s (coarse): %s" % (f, what))
    os.makedirs(os.path.join(c.out, "cases", "dir.geo"), exist_ok=True)
    os.makedirs(os.path.join(c.out, "cases", "dir.msh"), exist_ok=True)
    for suffix, data, what in special_cases():
        name = "case_special_" + suffix
        p = c.write(os.path.join("cases", name.replace("case_special_", "") + ".yaml"), data)
        c.add(name, [p], what)
    # Values on the command line, not in the file.
    good = c.write("cases/square_case.yaml", SQUARE_CASE)
    for k, (opt, value) in enumerate([
            ("-mesh_size", "1e308"), ("-mesh_size", "nan"), ("-mesh_size", "-0"),
            ("-material_E", "inf"), ("-material_thickness", "1e308"), ("-load_pressure", "nan"),
            ("-load_pressure", "1e308"), ("-load_steps", "1e308"), ("-load_steps", "-1"),
            ("-probe_center", "nan,nan,nan"), ("-probe_center", "1e308,0,0"),
            ("-material_nu", "-0"), ("-bc_pinned", "\u677f"), ("-output_resultants", "2")]):
        c.add("cmdline_%d_%s" % (k, opt.strip("-")), [good, "-mesh_size", "0.25", opt, value],
              "command line %s %s" % (opt, value))


# ---------------------------------------------------------------------------------------------
# Meshes.

def ascii_mutations(m, rng):
    """(suffix, text, what, expect) for one ASCII mesh (MshText, re-parsed for each)."""
    text = m.text()
    out = []

    def fresh():
        return MshText(text)

    # Coordinates of a node a triangle uses.
    for label, value, expect in [("nan", "nan", "error"), ("inf", "inf", "error"),
                                 ("neginf", "-inf", "error"), ("huge", "1e308", "error"),
                                 ("overflow", "1e999", "error"), ("negzero", "-0", "any"),
                                 ("word", "abc", "error"), ("hexfloat", "0x1p-2", "any")]:
        x = fresh()
        n = x.used_node(rng)
        xyz = x.coords(n)
        k = rng.randrange(3)
        xyz[k] = value
        x.set_coords(n, xyz)
        out.append(("coord_" + label, x.text(), "coordinate %d of node %d is %s" %
                    (k, n["tag"], value), expect))
    x = fresh()
    for n in x.nodes:
        x.set_coords(n, ["%.17g" % (float(v) * 1e300) for v in x.coords(n)])
    out.append(("scaled_1e300", x.text(), "every coordinate times 1e300", "any"))
    x = fresh()
    for n in x.nodes:
        x.set_coords(n, ["%.17g" % (float(v) * 1e-300) for v in x.coords(n)])
    out.append(("scaled_1e-300", x.text(), "every coordinate times 1e-300", "any"))
    x = fresh()
    n = x.used_node(rng)
    x.set_coords(n, x.coords(n)[:2])
    out.append(("coord_missing", x.text(), "node %d with two coordinates" % n["tag"], "error"))
    # Node tags: duplicate, missing, zero, negative, huge.
    x = fresh()
    a = x.used_node(rng)
    b = x.used_node(rng)
    while b is a:
        b = x.used_node(rng)
    x.set_node_tag(b, a["tag"])
    out.append(("tag_duplicate", x.text(), "nodes %d and %d both tagged %d" %
                (a["tag"], b["tag"], a["tag"]), "error"))
    x = fresh()
    n = x.used_node(rng)
    dropped = n["tag"]
    if x.v4:  # drop the tag and its coordinates, one fewer in the block and the header
        blk = next(b for b in x.blocks if b["section"] == "nodes" and
                   b["line"] < n["tag_line"] <= b["line"] + b["n"])
        hdr = x.lines[blk["line"]].split()
        hdr[3] = str(int(hdr[3]) - 1)
        x.lines[blk["line"]] = " ".join(hdr)
        h = x.lines[x.count_line("$Nodes")].split()
        h[1] = str(int(h[1]) - 1)
        x.lines[x.count_line("$Nodes")] = " ".join(h)
        del x.lines[n["coord_line"]]
        del x.lines[n["tag_line"]]
    else:
        x.lines[x.count_line("$Nodes")] = str(len(x.nodes) - 1)
        del x.lines[n["tag_line"]]
    out.append(("tag_missing", x.text(), "node %d, which triangles use, left out" % dropped,
                "error"))
    for label, tag in [("zero", 0), ("negative", -5), ("huge", 2 ** 64 - 1), ("sparse", 10 ** 12)]:
        x = fresh()
        n = x.used_node(rng)
        x.set_node_tag(n, tag)
        out.append(("tag_" + label, x.text(), "node %d (triangles use it) retagged %d" %
                    (n["tag"], tag), "error"))
    # Elements: other types and dimensions, missing and repeated nodes, duplicate tags.
    for label, ty, extra, expect in [("quad", 3, 1, "error"), ("tet", 4, 1, "any"),
                                     ("line", 1, -1, "any"), ("point", 15, -2, "any"),
                                     ("tri6", 9, 3, "error"), ("unknown", 999, 0, "any")]:
        x = fresh()
        e = rng.choice(x.triangles())
        nodes = list(e["nodes"])
        if extra > 0:
            nodes += [rng.choice([n["tag"] for n in x.nodes]) for _ in range(extra)]
        elif extra < 0:
            nodes = nodes[:extra]
        if x.v4:  # a block of its own for the new type: the element moves there
            blk = e["block"]
            hdr = x.lines[blk["line"]].split()
            hdr[3] = str(int(hdr[3]) - 1)
            x.lines[blk["line"]] = " ".join(hdr)
            line = " ".join(map(str, [e["tag"]] + nodes))
            del x.lines[e["line"]]
            dim = {3: 2, 4: 3, 1: 1, 15: 0, 9: 2, 999: 2}[ty]
            at = blk["line"] + blk["n"]
            x.lines[at:at] = ["%d %s %d 1" % (dim, hdr[1], ty), line]
            h = x.lines[x.count_line("$Elements")].split()
            h[0] = str(int(h[0]) + 1)
            x.lines[x.count_line("$Elements")] = " ".join(h)
        else:
            x.set_element(e, ty=ty, nodes=nodes)
        out.append(("elem_" + label, x.text(), "triangle %d made type %d with %d nodes" %
                    (e["tag"], ty, len(nodes)), expect))
    x = fresh()
    e = rng.choice(x.triangles())
    out_nodes = [e["nodes"][0], e["nodes"][0], e["nodes"][1]]
    x.set_element(e, nodes=out_nodes)
    out.append(("elem_repeated_node", x.text(), "triangle %d on nodes %s" % (e["tag"], out_nodes),
                "error"))
    x = fresh()
    e = rng.choice(x.triangles())
    x.set_element(e, nodes=[e["nodes"][0], e["nodes"][1], 987654])
    out.append(("elem_undefined_node", x.text(), "triangle %d uses node 987654, not defined" %
                e["tag"], "error"))
    x = fresh()
    e, f = rng.sample(x.triangles(), 2)
    x.set_element(f, tag=e["tag"])
    out.append(("elem_tag_duplicate", x.text(), "triangles %d and %d both tagged %d" %
                (e["tag"], f["tag"], e["tag"]), "error"))
    # Counts.
    for label, section, field, delta in [("nodes_plus", "$Nodes", 1, 1),
                                         ("nodes_minus", "$Nodes", 1, -1),
                                         ("nodes_huge", "$Nodes", 1, 10 ** 15),
                                         ("elems_plus", "$Elements", 1, 1),
                                         ("elems_minus", "$Elements", 1, -1),
                                         ("elems_huge", "$Elements", 1, 10 ** 15),
                                         ("blocks_plus", "$Nodes", 0, 1),
                                         ("eblocks_minus", "$Elements", 0, -1)]:
        x = fresh()
        i = x.count_line(section)
        h = x.lines[i].split()
        if not x.v4:
            if field == 0:
                continue
            field = 0
        h[field] = str(int(h[field]) + delta)
        x.lines[i] = " ".join(h)
        out.append(("count_" + label, x.text(), "the %s count %s by %d" %
                    (section, "raised" if delta > 0 else "lowered", abs(delta)), "error"))
    if fresh().v4:
        x = fresh()
        blk = rng.choice([b for b in x.blocks if b["section"] == "elements" and b["type"] == 2])
        hdr = x.lines[blk["line"]].split()
        hdr[3] = str(int(hdr[3]) + 3)
        x.lines[blk["line"]] = " ".join(hdr)
        out.append(("count_block", x.text(), "a triangle block claims 3 more", "error"))
        x = fresh()
        blk = rng.choice([b for b in x.blocks if b["section"] == "elements" and b["type"] == 2])
        hdr = x.lines[blk["line"]].split()
        hdr[1] = "999"
        x.lines[blk["line"]] = " ".join(hdr)
        out.append(("block_entity", x.text(), "a triangle block on entity 999, not defined",
                    "error"))
        x = fresh()
        blk = rng.choice([b for b in x.blocks if b["section"] == "elements" and b["type"] == 2])
        hdr = x.lines[blk["line"]].split()
        hdr[0] = "3"
        x.lines[blk["line"]] = " ".join(hdr)
        out.append(("block_dim3", x.text(), "a triangle block of dimension 3", "error"))
    # Sections.
    x = fresh()
    x.lines = [l for l in x.lines if l.strip() != "$EndNodes"]
    out.append(("no_endnodes", x.text(), "no $EndNodes", "error"))
    x = fresh()
    a = x.section["$Nodes"] - 1
    b = x.lines.index("$EndNodes")
    x.lines[a:b + 1] = []
    out.append(("no_nodes", x.text(), "no $Nodes section", "error"))
    x = fresh()
    a = x.section["$Elements"] - 1
    b = x.lines.index("$EndElements")
    x.lines[a:b + 1] = []
    out.append(("no_elements", x.text(), "no $Elements section", "error"))
    x = fresh()
    a = x.section["$Nodes"] - 1
    b = x.lines.index("$EndNodes")
    x.lines[b + 1:b + 1] = x.lines[a:b + 1]
    out.append(("nodes_twice", x.text(), "the $Nodes section twice", "any"))
    x = fresh()
    x.lines[2:2] = ["$Foo", "bar", "$EndFoo"]
    out.append(("unknown_section", x.text(), "an unknown section", "any"))
    for label, header, expect in [("v5", "5.0 0 8", "error"), ("v1", "1.0 0 8", "error"),
                                  ("v3", "3.0 0 8", "error"), ("size4", x.version + " 0 4", "any"),
                                  ("binflag", x.version + " 1 8", "error"),
                                  ("nan_version", "nan 0 8", "error")]:
        x = fresh()
        x.lines[1] = header
        out.append(("format_" + label, x.text(), "$MeshFormat '%s'" % header, expect))
    # Physical groups.
    r = fresh().names_range()
    if r:
        for label, name in [("unicode", "plaqu\u00e9_\u677f_\U0001F600"), ("long", "g" * 5000),
                            ("space", "a b"), ("quote", 'a"b'), ("noname", ""),
                            ("invalid_utf8", "\udcff")]:
            x = fresh()
            i = rng.randrange(*r)
            f = x.lines[i].split(" ", 2)
            x.lines[i] = '%s %s "%s"' % (f[0], f[1], name)
            out.append(("phys_" + label, x.text(), "physical group '%s' renamed" %
                        f[2].strip('"'), "any"))
        x = fresh()
        i = rng.randrange(*r)
        x.lines[i] = x.lines[i].rstrip('"')
        out.append(("phys_unterminated", x.text(), "a physical name without its closing quote",
                    "any"))
        x = fresh()
        n = int(x.lines[r[0] - 1])
        x.lines[r[0] - 1] = str(n + 2)
        x.lines[r[1]:r[1]] = ['1 4242 "empty_curve"', '2 4343 "empty_surface"']
        out.append(("phys_empty", x.text(), "two physical groups with no elements", "any"))
        x = fresh()
        names = [x.lines[i].split(" ", 2) for i in range(*r)]
        same = [(i, f) for i, f in zip(range(*r), names) if f[0] == names[-1][0]]
        i, f = same[0]
        x.lines[i] = '%s %s %s' % (f[0], f[1], names[-1][2]) if len(same) > 1 else x.lines[i]
        if len(same) > 1:
            out.append(("phys_same_name", x.text(), "two groups named %s" % names[-1][2], "any"))
        x = fresh()
        a = x.section["$PhysicalNames"] - 1
        b = x.lines.index("$EndPhysicalNames")
        x.lines[a:b + 1] = []
        out.append(("phys_none", x.text(), "no $PhysicalNames section", "any"))
    # Garbage, lines deleted and repeated, CRLF, truncation.
    body = text.encode()
    for k in range(3):
        g = bytearray(body)
        at = rng.randrange(len(g))
        for j in range(rng.randrange(1, 6)):
            if at + j < len(g):
                g[at + j] = rng.randrange(256)
        out.append(("garbage%d" % k, bytes(g), "random bytes at byte %d" % at, "any"))
    for k in range(2):
        x = fresh()
        i = rng.randrange(2, len(x.lines) - 1)
        deleted = x.lines.pop(i)
        out.append(("delete_line%d" % k, x.text(), "line %d (%s) deleted" % (i + 1, deleted[:30]),
                    "any"))
    x = fresh()
    i = rng.randrange(2, len(x.lines) - 1)
    x.lines.insert(i, x.lines[i])
    out.append(("repeat_line", x.text(), "line %d twice" % (i + 1), "any"))
    out.append(("crlf", text.replace("\n", "\r\n"), "CRLF line ends", "ok"))
    nodes_at = body.index(b"$Nodes")
    for k in range(4):
        at = rng.randrange(nodes_at, len(body) - 14)
        out.append(("trunc%d" % k, body[:at], "truncated at byte %d of %d" % (at, len(body)),
                    "error"))
    out.append(("header_only", body[:body.index(b"$EndMeshFormat") + 15], "only $MeshFormat",
                "error"))
    return out


def msh2_binary_mutations(m, rng):
    """(suffix, bytes, what, expect) for the binary 2.2 form of an ASCII 2.2 mesh."""
    out = [("plain", msh2_binary(m), "binary 2.2 written by make_corpus.py", "ok")]
    used = sorted({n for e in m.triangles() for n in e["nodes"]})
    for label, value in [("nan", float("nan")), ("inf", float("inf")), ("huge", 1e308)]:
        t = rng.choice(used)
        xyz = [float(v) for v in m.coords(m.node(t))]
        k = rng.randrange(3)
        xyz[k] = value
        out.append(("coord_" + label, msh2_binary(m, coord_override={t: tuple(xyz)}),
                    "coordinate %d of node %d is %r" % (k, t, value), "error"))
    a, b = rng.sample(used, 2)
    out.append(("tag_duplicate", msh2_binary(m, tag_override={b: a}),
                "nodes %d and %d both tagged %d" % (a, b, a), "error"))
    t = rng.choice(used)
    out.append(("tag_missing", msh2_binary(m, drop_nodes={t}), "node %d left out" % t, "error"))
    out.append(("count_nodes_huge", msh2_binary(m, node_count=2 ** 31 - 1),
                "$Nodes count 2^31-1", "error"))
    out.append(("count_nodes_negative", msh2_binary(m, node_count=-3), "$Nodes count -3",
                "error"))
    out.append(("count_elems_plus", msh2_binary(m, elem_count=len(m.elements) + 1),
                "$Elements count one more", "error"))

    def to_quad(elems):
        i = next(i for i, e in enumerate(elems) if e[1] == 2)
        tag, ty, tags, nodes = elems[i]
        return elems[:i] + [(tag, 3, tags, nodes + [nodes[0] + 1])] + elems[i + 1:]

    out.append(("elem_quad", msh2_binary(m, elem_edit=to_quad), "a triangle made a quadrangle",
                "error"))

    data = bytearray(msh2_binary(m))
    at = data.index(b"$Elements\n") + 10
    at = data.index(b"\n", at) + 1
    struct.pack_into("<i", data, at + 4, 2 ** 30)
    out.append(("block_count_huge", bytes(data), "the first element block claims 2^30",
                "error"))
    data = bytearray(msh2_binary(m))
    struct.pack_into("<i", data, at + 8, 2 ** 20)
    out.append(("block_ntags_huge", bytes(data), "the first element block has 2^20 tags",
                "error"))
    data = bytearray(msh2_binary(m))
    struct.pack_into("<i", data, at, -7)
    out.append(("block_type_negative", bytes(data), "the first element block of type -7",
                "error"))
    data = bytearray(msh2_binary(m))
    i = data.index(b"2.2 1 8\n") + 8
    data[i:i + 4] = struct.pack(">i", 1)
    out.append(("endianness", bytes(data), "the endianness word swapped", "any"))
    return out


def bytes_mutations(data, rng, start):
    """(suffix, bytes, what, expect): truncations, garbage and bit flips after byte start."""
    out = []
    for k in range(4):
        at = rng.randrange(start, len(data) - 1)
        out.append(("trunc%d" % k, data[:at], "truncated at byte %d of %d" % (at, len(data)),
                    "error"))
    for k in range(3):
        g = bytearray(data)
        at = rng.randrange(start, len(g))
        n = rng.randrange(1, 9)
        for j in range(n):
            if at + j < len(g):
                g[at + j] = rng.randrange(256)
        out.append(("garbage%d" % k, bytes(g), "%d random bytes at byte %d" % (n, at), "any"))
    g = bytearray(data)
    flips = []
    for _ in range(8):
        at = rng.randrange(start, len(g))
        g[at] ^= 1 << rng.randrange(8)
        flips.append(at)
    out.append(("bitflips", bytes(g), "8 bits flipped at %s" % flips, "any"))
    return out


def msh4_binary_mutations(data, rng):
    out = []
    b = Msh4Binary(data)
    used = sorted({n for e in b.triangles() for n in e["nodes"]})
    for label, value in [("nan", float("nan")), ("inf", float("-inf")), ("huge", -1e308)]:
        x = Msh4Binary(data)
        t = rng.choice(used)
        k = rng.randrange(3)
        x.set_coord(t, k, value)
        out.append(("coord_" + label, x.bytes(), "coordinate %d of node %d is %r" % (k, t, value),
                    "error"))
    x = Msh4Binary(data)
    a, c = rng.sample(used, 2)
    x.set_u64(x.tag_at[c], a)
    out.append(("tag_duplicate", x.bytes(), "nodes %d and %d both tagged %d" % (a, c, a),
                "error"))
    x = Msh4Binary(data)
    e = rng.choice(x.triangles())
    x.set_u64(e["at"] + 8, 2 ** 40)
    out.append(("elem_undefined_node", x.bytes(), "triangle %d uses node 2^40" % e["tag"],
                "error"))
    x = Msh4Binary(data)
    e = rng.choice(x.triangles())
    x.set_u64(e["at"] + 16, e["nodes"][0])
    out.append(("elem_repeated_node", x.bytes(), "triangle %d with a node twice" % e["tag"],
                "error"))
    for label, field, value, expect in [("nodes_huge", 1, 2 ** 62, "error"),
                                        ("blocks_huge", 0, 2 ** 40, "error"),
                                        ("maxtag_huge", 3, 2 ** 63, "any")]:
        x = Msh4Binary(data)
        x.set_u64(x.node_header + 8 * field, value)
        out.append(("count_" + label, x.bytes(), "$Nodes header field %d set to %d" %
                    (field, value), expect))
    x = Msh4Binary(data)
    e = rng.choice(x.triangles())
    x.set_u64(e["block_at"] + 12, 2 ** 50)
    out.append(("block_count_huge", x.bytes(), "a triangle block claims 2^50 elements",
                "error"))
    x = Msh4Binary(data)
    e = rng.choice(x.triangles())
    x.set_i32(e["block_at"] + 8, 4)
    out.append(("block_tet", x.bytes(), "a triangle block retyped as tetrahedra", "error"))
    x = Msh4Binary(data)
    e = rng.choice(x.triangles())
    x.set_i32(e["block_at"] + 8, 3)
    out.append(("block_quad", x.bytes(), "a triangle block retyped as quadrangles",
                "error"))
    return out


def gmsh_mesh(c, geo, size, fmt, binary, out):
    cmd = [c.gmsh, geo, "-2", "-clmax", str(size), "-clmin", "0", "-nt", "1",
           "-string", "Mesh.MeshSizeFromPoints=0;", "-format", fmt, "-o", out]
    if binary:
        cmd.append("-bin")
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if r.returncode != 0 or not os.path.exists(out):
        sys.exit("make_corpus.py: gmsh failed on %s:\n%s" % (geo, r.stdout.decode()[-2000:]))


def add_meshes(c):
    square_case = c.write("cases/square_case.yaml", SQUARE_CASE)
    sources = [("square", os.path.join(c.source, "tests/meshes/square_msh2.msh"),
                os.path.join(c.source, "tests/meshes/square_msh4.msh"),
                os.path.join(c.source, "tests/meshes/square_msh4_bin.msh"), square_case, True)]
    for name, geo, size, case in GEO_SOURCES:
        base = c.path("msh", "src", name)
        paths = {}
        for fmt, binary in [("msh22", False), ("msh4", False), ("msh4", True)]:
            p = "%s_%s%s.msh" % (base, fmt, "_bin" if binary else "")
            gmsh_mesh(c, os.path.join(c.source, geo), size, fmt, binary, p)
            paths[(fmt, binary)] = p
        ex = os.path.basename(case)[:-5]
        fast = c.write(os.path.join("cases", "base_%s.yaml" % ex),
                       fast_example(ex, open(os.path.join(c.source, case)).read()))
        sources.append((name, paths[("msh22", False)], paths[("msh4", False)],
                        paths[("msh4", True)], fast, False))
    for name, msh2, msh4, msh4_bin, case, full in sources:
        rng = c.rng(name)

        def add(label, data, what, expect, ext=".msh"):
            n = "mesh_%s_%s" % (name, label)
            p = c.write(os.path.join("msh", n + ext), data)
            c.add(n, [case, "-mesh_file", p], "%s: %s" % (name, what), expect)

        if full:  # the files the mutations start from, as they are
            for label, path in [("v2_plain", msh2), ("v4_plain", msh4), ("v4bin_plain", msh4_bin)]:
                add(label, open(path, "rb").read(), "unchanged (%s)" % os.path.basename(path), "ok")
        # The square mesh: every mutation in ASCII 4.1, the others a sample.
        for fmt, path, n in [("v2", msh2, 14 if full else 3), ("v4", msh4, None if full else 3)]:
            m = MshText(open(path).read())
            muts = ascii_mutations(m, rng)
            if n:
                muts = pick(muts, {"coord_nan", "tag_duplicate", "tag_missing", "elem_quad"}
                            if full else {"coord_nan"}, n, rng)
            for label, data, what, expect in muts:
                add("%s_%s" % (fmt, label), data, "%s ASCII, %s" % (fmt, what), expect)
        m2 = MshText(open(msh2).read())
        muts = msh2_binary_mutations(m2, rng)
        plain = muts[0][1]
        muts += bytes_mutations(plain, rng, plain.index(b"$EndMeshFormat"))
        muts = pick(muts, {"plain", "coord_nan", "tag_missing"} if full else set(),
                    8 if full else 1, rng)
        for label, data, what, expect in muts:
            add("v2bin_" + label, data, "v2 binary, " + what, expect)
        data = open(msh4_bin, "rb").read()
        muts = msh4_binary_mutations(data, rng)
        muts += bytes_mutations(data, rng, data.index(b"$EndMeshFormat"))
        muts = pick(muts, {"coord_nan", "tag_duplicate"} if full else {"coord_nan"},
                    10 if full else 1, rng)
        for label, data, what, expect in muts:
            add("v4bin_" + label, data, "v4 binary, " + what, expect)
    # Files that are hardly meshes.
    for label, data, what in [("empty", b"", "an empty .msh"),
                              ("format_only", b"$MeshFormat\n", "only the word $MeshFormat"),
                              ("zeros", b"$MeshFormat\n" + b"\0" * 4096, "NUL bytes"),
                              ("random", bytes(c.rng("random").randrange(256)
                                               for _ in range(4096)), "random bytes")]:
        n = "mesh_junk_" + label
        p = c.write(os.path.join("msh", n + ".msh"), data)
        c.add(n, [square_case, "-mesh_file", p], what, "error")


def add_geos(c):
    square_case = c.write("cases/square_case.yaml", SQUARE_CASE)
    geo = open(os.path.join(c.source, "meshes/square.geo")).read()
    rng = c.rng("geo")
    muts = []
    for k in range(3):
        at = rng.randrange(1, len(geo))
        muts.append(("trunc%d" % k, geo[:at], "square.geo truncated at byte %d" % at, "any"))
    at = rng.randrange(len(geo))
    muts += [
        ("garbage", geo[:at] + "\x00\xff@@" + geo[at:], "square.geo with garbage", "any"),
        ("empty", "", "an empty .geo", "error"),
        ("order2", geo + "\nMesh.ElementOrder = 2;\n", "second-order triangles", "error"),
        ("recombine", geo + "\nRecombine Surface{:};\n", "recombined into quadrangles", "error"),
        ("volume", geo + "\nExtrude {0, 0, 1} { Surface{:}; }\n", "extruded into a volume", "any"),
        ("nan_point", geo + "\nPoint(1000) = {0/0, 0, 0};\n", "a point at 0/0", "any"),
        ("huge_point", geo.replace("{1, 0, 0", "{1e308, 0, 0", 1), "a corner at 1e308", "any"),
        ("error_call", geo + "\nError(\"stop\");\n", "an Error() call", "any"),
        ("unicode_group", geo + "\nPhysical Surface(\"plaqu\u00e9 \u677f\") = {1};\n",
         "a unicode group name", "any"),
    ]
    for label, text, what, expect in muts:
        n = "geo_" + label
        p = c.write(os.path.join("geo", n + ".geo"), text)
        c.add(n, [square_case, "-mesh_file", p, "-mesh_size", "0.25"], what, expect)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--source", required=True, help="the repository")
    ap.add_argument("--out", required=True, help="the corpus folder (emptied first)")
    ap.add_argument("--gmsh", default="gmsh")
    ap.add_argument("--batches", type=int, default=24)
    ap.add_argument("--seed", type=int, default=27)
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    if os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(out)
    c = Corpus(os.path.abspath(a.source), out, a.gmsh, a.seed)
    add_cases(c)
    add_meshes(c)
    add_geos(c)
    # Batches of similar cost: round robin over the inputs in a seeded order.
    order = list(range(len(c.inputs)))
    random.Random(a.seed).shuffle(order)
    for k, i in enumerate(order):
        c.inputs[i]["batch"] = k % a.batches
    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump({"seed": a.seed, "batches": a.batches, "inputs": c.inputs}, f, indent=1,
                  ensure_ascii=True)
    print("make_corpus.py: %d inputs in %d batches in %s" % (len(c.inputs), a.batches, out))


if __name__ == "__main__":
    main()
