#!/usr/bin/env python3
"""Writes the small hand-made gmsh meshes (format 2.2, ASCII) of the unit tests.

The files are committed; this script documents how they were made. Run it from this folder:
    python3 make_test_meshes.py
The gmsh-written files (square_*.msh) come from meshes/square.geo, see the bottom of this file.
"""
import math


def write_msh2(path, nodes, elements, names=(), comment=None, truncate_at=None):
    """nodes: {tag: (x, y, z)}; elements: [(tag, type, physical, elementary, [node tags])];
    names: [(dim, physical tag, name)]."""
    lines = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat"]
    if names:
        lines += ["$PhysicalNames", str(len(names))]
        lines += ['%d %d "%s"' % n for n in names]
        lines += ["$EndPhysicalNames"]
    lines += ["$Nodes", str(len(nodes))]
    lines += ["%d %.17g %.17g %.17g" % (t, *x) for t, x in sorted(nodes.items())]
    lines += ["$EndNodes", "$Elements", str(len(elements))]
    lines += ["%d %d 2 %d %d %s" % (t, ty, ph, el, " ".join(map(str, ns)))
              for t, ty, ph, el, ns in elements]
    lines += ["$EndElements"]
    if comment:
        lines += ["$Comments", comment, "$EndComments"]
    text = "\n".join(lines) + "\n"
    if truncate_at:
        text = text[: text.index(truncate_at)]
    with open(path, "w") as f:
        f.write(text)


def grid(nx, ny, flipped=(), first_tag=1):
    """Unit squares [0,nx] x [0,ny], each split into two counter-clockwise triangles; the
    triangles whose element tags are in `flipped` are written clockwise."""
    nodes = {}
    for j in range(ny + 1):
        for i in range(nx + 1):
            nodes[1 + i + j * (nx + 1)] = (float(i), float(j), 0.0)
    tris = []
    tag = first_tag
    for j in range(ny):
        for i in range(nx):
            a = 1 + i + j * (nx + 1)
            b, c, d = a + 1, a + nx + 2, a + nx + 1
            for t in ([a, b, c], [a, c, d]):
                if tag in flipped:
                    t = [t[0], t[2], t[1]]
                tris.append((tag, 2, 1, 1, t))
                tag += 1
    return nodes, tris


PLATE = [(2, 1, "plate")]

# 3 x 2 squares, 12 triangles; element tags 4, 7 and 12 clockwise (tag 1, the seed, is not).
nodes, tris = grid(3, 2, flipped={4, 7, 12})
write_msh2("flipped.msh", nodes, tris, PLATE)

# The same grid with every triangle counter-clockwise and an extra node 100 no element uses.
nodes, tris = grid(3, 2)
nodes[100] = (7.0, 7.0, 7.0)
write_msh2("unused_node.msh", nodes, tris, PLATE)

# Only line elements (the boundary of a unit square): no triangles.
nodes = {1: (0, 0, 0), 2: (1, 0, 0), 3: (1, 1, 0), 4: (0, 1, 0)}
lines = [(10 + k, 1, 1, 1, [k + 1, (k + 1) % 4 + 1]) for k in range(4)]
write_msh2("lines_only.msh", nodes, lines, [(1, 1, "boundary")])

# Two quadrilaterals (a recombined mesh), element tags 21 and 22.
nodes = {1: (0, 0, 0), 2: (1, 0, 0), 3: (2, 0, 0), 4: (0, 1, 0), 5: (1, 1, 0), 6: (2, 1, 0)}
quads = [(21, 3, 1, 1, [1, 2, 5, 4]), (22, 3, 1, 1, [2, 3, 6, 5])]
write_msh2("quads.msh", nodes, quads, PLATE)

# Four triangles; element 33 has collinear nodes 2, 5, 3 (node 5 on the segment 2-3).
nodes = {1: (0, 0, 0), 2: (1, 0, 0), 3: (1, 1, 0), 4: (0, 1, 0), 5: (1, 0.5, 0)}
tris = [(31, 2, 1, 1, [1, 2, 5]), (32, 2, 1, 1, [1, 5, 3]), (33, 2, 1, 1, [2, 5, 3]),
        (34, 2, 1, 1, [1, 3, 4])]
write_msh2("zero_area.msh", nodes, tris, PLATE)

# Three triangles (41, 42, 43) on the edge between nodes 1 and 2, like the pages of a book.
nodes = {1: (0, 0, 0), 2: (0, 0, 1), 3: (1, 0, 0.5), 4: (-0.5, 0.8, 0.5), 5: (-0.5, -0.8, 0.5)}
tris = [(41, 2, 1, 1, [1, 2, 3]), (42, 2, 1, 1, [2, 1, 4]), (43, 2, 1, 1, [1, 2, 5])]
write_msh2("three_triangles_on_edge.msh", nodes, tris, PLATE)

# A Moebius strip: 8 quads around the circle, each two triangles, glued with a half twist.
n = 8
nodes = {}
for i in range(n):
    u = 2 * math.pi * i / n
    for s, v in ((0, -0.3), (1, 0.3)):
        r = 1 + v * math.cos(u / 2)
        nodes[1 + 2 * i + s] = (r * math.cos(u), r * math.sin(u), v * math.sin(u / 2))
tris = []
for i in range(n):
    a, b = 1 + 2 * i, 2 + 2 * i  # bottom, top at u_i
    if i + 1 < n:
        c, d = a + 2, b + 2  # bottom, top at u_{i+1}
    else:
        c, d = 2, 1  # the twist: bottom at u = 2 pi is the top at u = 0
    tris.append((51 + 2 * i, 2, 1, 1, [a, c, d]))
    tris.append((52 + 2 * i, 2, 1, 1, [a, d, b]))
write_msh2("moebius.msh", nodes, tris, PLATE)

# A mesh cut off in the middle of its element list.
nodes, tris = grid(3, 2)
write_msh2("truncated.msh", nodes, tris, PLATE, truncate_at="7 2 2 1 1")

# A file with a .msh name that is not a mesh.
with open("not_a_mesh.msh", "w") as f:
    f.write("solid cube\n  facet normal 0 0 1\n  endfacet\nendsolid cube\n")

# gmsh-written copies of meshes/square.geo with h = 0.25 (-clscale 5): one mesh, formats 2 and 4, ASCII and binary:
#   gmsh -2 ../../meshes/square.geo -clscale 5 -format msh22 -o square_msh2.msh
#   gmsh -2 ../../meshes/square.geo -clscale 5 -format msh22 -bin -o square_msh2_bin.msh
#   gmsh -2 ../../meshes/square.geo -clscale 5 -format msh41 -o square_msh4.msh
#   gmsh -2 ../../meshes/square.geo -clscale 5 -format msh41 -bin -o square_msh4_bin.msh

# A coarse gmsh-written Scordelis-Lo quarter roof (a curved .msh: -accuracy splits its facets):
#   gmsh -2 ../../meshes/scordelis_lo_quarter.geo -clscale 3 -format msh41 -o scordelis_quarter_coarse.msh
