"""Mutations of gmsh .msh files for make_corpus.py: formats 2.2 and 4.1, ASCII and binary.

ASCII files are edited line by line (MshText finds the node, element and physical-name lines of
either format); binary 2.2 files are written from a parsed ASCII 2.2 file (so that the semantic
mutations exist in binary too); binary 4.1 files are edited in place (locate() finds the header
counts, node coordinates and element records). Every mutation is a function of the file and a
random.Random, so the corpus is the same on every run.
"""
import struct

# Nodes per element of the gmsh types used here.
NODES_OF_TYPE = {1: 2, 2: 3, 3: 4, 4: 4, 5: 8, 6: 6, 7: 5, 8: 3, 9: 6, 10: 9, 11: 10, 15: 1,
                 16: 8, 20: 9, 21: 10}
DIM_OF_TYPE = {1: 1, 2: 2, 3: 2, 4: 3, 5: 3, 6: 3, 7: 3, 8: 1, 9: 2, 10: 2, 11: 3, 15: 0, 16: 2,
               20: 2, 21: 2}


class MshText:
    """An ASCII .msh (2.2 or 4.1) as lines, with the positions of what the mutations touch."""

    def __init__(self, text):
        self.lines = text.split("\n")
        self.version = self.lines[1].split()[0]
        self.v4 = self.version.startswith("4")
        self.nodes = []      # {"tag", "tag_line", "coord_line"}
        self.elements = []   # {"tag", "type", "line", "nodes", "dim", "block"}
        self.blocks = []     # msh4 node/element block headers: {"section", "line", "n"}
        self.section = {}    # "$Nodes" -> index of the line after it
        for i, l in enumerate(self.lines):
            if l.startswith("$") and not l.startswith("$End"):
                self.section[l.strip()] = i + 1
        self._parse_nodes()
        self._parse_elements()

    def _parse_nodes(self):
        i = self.section["$Nodes"]
        if not self.v4:
            n = int(self.lines[i])
            for k in range(n):
                ln = i + 1 + k
                self.nodes.append({"tag": int(self.lines[ln].split()[0]), "tag_line": ln,
                                   "coord_line": ln})
            return
        nb = int(self.lines[i].split()[0])
        ln = i + 1
        for _ in range(nb):
            dim, ent, par, n = map(int, self.lines[ln].split())
            self.blocks.append({"section": "nodes", "line": ln, "n": n, "dim": dim})
            for k in range(n):
                self.nodes.append({"tag": int(self.lines[ln + 1 + k]), "tag_line": ln + 1 + k,
                                   "coord_line": ln + 1 + n + k})
            ln += 1 + 2 * n

    def _parse_elements(self):
        i = self.section["$Elements"]
        if not self.v4:
            n = int(self.lines[i])
            for k in range(n):
                ln = i + 1 + k
                f = list(map(int, self.lines[ln].split()))
                ntags = f[2]
                self.elements.append({"tag": f[0], "type": f[1], "line": ln,
                                      "nodes": f[3 + ntags:], "dim": DIM_OF_TYPE.get(f[1]),
                                      "block": None})
            return
        nb = int(self.lines[i].split()[0])
        ln = i + 1
        for _ in range(nb):
            dim, ent, ty, n = map(int, self.lines[ln].split())
            b = {"section": "elements", "line": ln, "n": n, "dim": dim, "type": ty}
            self.blocks.append(b)
            for k in range(n):
                f = list(map(int, self.lines[ln + 1 + k].split()))
                self.elements.append({"tag": f[0], "type": ty, "line": ln + 1 + k,
                                      "nodes": f[1:], "dim": dim, "block": b})
            ln += 1 + n

    def text(self):
        return "\n".join(self.lines)

    # Helpers for the mutations.
    def triangles(self):
        return [e for e in self.elements if e["type"] == 2]

    def node(self, tag):
        return next(n for n in self.nodes if n["tag"] == tag)

    def used_node(self, rng):
        """A node some triangle uses."""
        return self.node(rng.choice(rng.choice(self.triangles())["nodes"]))

    def coords(self, node):
        f = self.lines[node["coord_line"]].split()
        return f[1:4] if not self.v4 else f[0:3]

    def set_coords(self, node, xyz):
        xyz = " ".join(xyz)
        if self.v4:
            self.lines[node["coord_line"]] = xyz
        else:
            self.lines[node["coord_line"]] = "%d %s" % (node["tag"], xyz)

    def set_node_tag(self, node, tag):
        if self.v4:
            self.lines[node["tag_line"]] = str(tag)
        else:
            self.lines[node["tag_line"]] = " ".join([str(tag)] + self.coords(node))

    def set_element(self, e, ty=None, nodes=None, tag=None):
        """Rewrite an element's line (msh2: type and nodes on the line; msh4: the block's type
        stays, only tag and nodes change)."""
        f = self.lines[e["line"]].split()
        ty = e["type"] if ty is None else ty
        nodes = e["nodes"] if nodes is None else nodes
        tag = e["tag"] if tag is None else tag
        if self.v4:
            self.lines[e["line"]] = " ".join(map(str, [tag] + list(nodes)))
        else:
            ntags = int(f[2])
            self.lines[e["line"]] = " ".join([str(tag), str(ty)] + f[2:3 + ntags] +
                                             [str(n) for n in nodes])

    def count_line(self, section):
        return self.section[section]

    def names_range(self):
        """Line range of the $PhysicalNames entries, or None."""
        if "$PhysicalNames" not in self.section:
            return None
        i = self.section["$PhysicalNames"]
        return i + 1, i + 1 + int(self.lines[i])


# Binary 2.2, written from a parsed ASCII 2.2 file.
def msh2_binary(msh, coord_override=None, tag_override=None, drop_nodes=(), node_count=None,
                elem_count=None, elem_edit=None):
    """The binary 2.2 form of an ASCII 2.2 MshText. coord_override {node tag: (x, y, z) floats},
    tag_override {node tag: new tag}, drop_nodes: tags left out; node_count / elem_count: the
    counts written in the headers (default: the true ones); elem_edit(list of (tag, type, tags,
    nodes)) -> the element list to write."""
    assert not msh.v4
    out = [b"$MeshFormat\n2.2 1 8\n", struct.pack("<i", 1), b"\n$EndMeshFormat\n"]
    rng = msh.names_range()
    if rng:
        out.append(("\n".join(["$PhysicalNames"] + msh.lines[rng[0] - 1:rng[1]] +
                              ["$EndPhysicalNames"]) + "\n").encode())
    nodes = []
    for n in msh.nodes:
        if n["tag"] in drop_nodes:
            continue
        xyz = tuple(float(c) for c in msh.coords(n))
        if coord_override and n["tag"] in coord_override:
            xyz = coord_override[n["tag"]]
        tag = tag_override.get(n["tag"], n["tag"]) if tag_override else n["tag"]
        nodes.append(struct.pack("<i3d", tag, *xyz))
    out.append(b"$Nodes\n%d\n" % (len(nodes) if node_count is None else node_count))
    out += nodes
    out.append(b"\n$EndNodes\n")
    elems = []
    for e in msh.elements:
        f = list(map(int, msh.lines[e["line"]].split()))
        elems.append((f[0], f[1], f[3:3 + f[2]], f[3 + f[2]:]))
    if elem_edit:
        elems = elem_edit(elems)
    out.append(b"$Elements\n%d\n" % (len(elems) if elem_count is None else elem_count))
    # Consecutive elements of one type and tag count form a block.
    i = 0
    while i < len(elems):
        j = i
        while (j < len(elems) and elems[j][1] == elems[i][1] and
               len(elems[j][2]) == len(elems[i][2]) and len(elems[j][3]) == len(elems[i][3])):
            j += 1
        out.append(struct.pack("<3i", elems[i][1], j - i, len(elems[i][2])))
        for tag, ty, tags, nodes in elems[i:j]:
            out.append(struct.pack("<%di" % (1 + len(tags) + len(nodes)), tag, *tags, *nodes))
        i = j
    out.append(b"\n$EndElements\n")
    return b"".join(out)


# Binary 4.1, edited in place.
class Msh4Binary:
    """Offsets in a binary 4.1 file (data size 8): the $Nodes and $Elements header counts, each
    node's tag and coordinates, each element's record."""

    def __init__(self, data):
        self.data = bytearray(data)
        self.node_header = data.index(b"$Nodes\n") + 7
        self.elem_header = data.index(b"$Elements\n") + 10
        self.coord_at = {}   # node tag -> offset of its x
        self.tag_at = {}     # node tag -> offset of its tag
        self.elements = []   # {"tag", "type", "at" (offset of the tag), "nodes", "block_at"}
        nb, _, _, _ = struct.unpack_from("<4Q", data, self.node_header)
        p = self.node_header + 32
        for _ in range(nb):
            dim, ent, par, n = struct.unpack_from("<3iQ", data, p)
            p += 20
            tags = struct.unpack_from("<%dQ" % n, data, p)
            for k, t in enumerate(tags):
                self.tag_at[t] = p + 8 * k
            p += 8 * n
            width = 3 + (dim if par else 0)
            for k, t in enumerate(tags):
                self.coord_at[t] = p + 8 * width * k
            p += 8 * width * n
        nb, _, _, _ = struct.unpack_from("<4Q", data, self.elem_header)
        p = self.elem_header + 32
        for _ in range(nb):
            dim, ent, ty, n = struct.unpack_from("<3iQ", data, p)
            block_at = p
            p += 20
            nn = NODES_OF_TYPE[ty]
            for _ in range(n):
                rec = struct.unpack_from("<%dQ" % (1 + nn), data, p)
                self.elements.append({"tag": rec[0], "type": ty, "at": p, "nodes": rec[1:],
                                      "block_at": block_at})
                p += 8 * (1 + nn)

    def triangles(self):
        return [e for e in self.elements if e["type"] == 2]

    def set_coord(self, tag, k, value):
        struct.pack_into("<d", self.data, self.coord_at[tag] + 8 * k, value)

    def set_u64(self, offset, value):
        struct.pack_into("<Q", self.data, offset, value)

    def set_i32(self, offset, value):
        struct.pack_into("<i", self.data, offset, value)

    def bytes(self):
        return bytes(self.data)
