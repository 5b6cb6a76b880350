// The serial surface mesh read from gmsh on rank 0, its topology and its checks.
// No PETSc and no MPI here: errors are thrown as MeshError, whose text names the file and the
// gmsh element or node tags at fault.
#pragma once

#include "thinshell/mesh/size_field.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace thinshell {

/// "a, b, c": the names of a map of groups, for error messages.
template <class Map> std::string join_group_names(const Map &groups) {
  if (groups.empty()) return "(none: the mesh has no physical groups)";
  std::string s;
  for (const auto &g : groups)
    s += (s.empty() ? "" : ", ") + g.first;
  return s;
}

/// A user-facing input error of the mesh layer (bad file, bad mesh).
class MeshError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A named gmsh physical group, restricted to the vertices that triangles use.
struct MeshGroup {
  std::string name;
  int dim = 0;                           ///< 0 point, 1 curve, 2 surface
  std::vector<int> vertices;             ///< sorted vertex indices
  std::vector<std::array<int, 2>> edges; ///< curves only: mesh edges (vertex pairs)
  std::vector<int> triangles;            ///< surfaces only: triangle indices
};

/// Vertices, triangles and named groups, with vertices compacted to those triangles use.
struct SurfaceMesh {
  std::string source;                      ///< file the mesh came from
  std::vector<std::array<double, 3>> x;    ///< rest coordinates
  std::vector<std::size_t> node_tag;       ///< gmsh node tag of each vertex
  std::vector<std::array<int, 3>> tri;     ///< vertex indices, consistently oriented
  std::vector<std::size_t> tri_tag;        ///< gmsh element tag of each triangle
  std::map<std::string, MeshGroup> groups; ///< by physical name
  int reoriented = 0;                      ///< triangles flipped by orient()

  int num_vertices() const { return static_cast<int>(x.size()); }
  int num_triangles() const { return static_cast<int>(tri.size()); }
  /// "a, b, c" list of the group names, for error messages.
  std::string group_names() const { return join_group_names(groups); }
};

/// Hinge stencil of docs/theory/hinge_angle.md: T = (x0, x1, x2) and T~ = (x3, x2, x1), hinge
/// edge x1-x2.
struct Hinge {
  std::array<int, 4> v; ///< x0, x1, x2, x3 (vertex indices)
  std::array<int, 2> t; ///< T, T~ (triangle indices)
  int edge;             ///< edge index
};

/// Boundary edge a -> b in the counter-clockwise order of its one triangle, opposite vertex c.
struct BoundaryEdge {
  int a, b, c;
  int t;
  int edge;
};

/// An edge where three or more triangles meet (sheets joined at an edge: a T, I or cruciform
/// section, a stiffener on a skin): a rigid joint.
struct Junction {
  int edge;              ///< edge index
  std::vector<int> tris; ///< its triangles; the first, of the smallest gmsh tag, is the reference
};

/// Edges and adjacency of a triangle mesh whose sheets are each consistently oriented.
struct Topology {
  /// edge_tris[e][1] of a junction edge (its triangles: junctions[junction_of[e]]).
  static constexpr int kJunction = -2;
  std::vector<std::array<int, 2>> edges; ///< vertex pairs, first < second
  /// The one or two triangles of an edge (-1: none, a boundary edge); a junction edge: its
  /// reference triangle and kJunction.
  std::vector<std::array<int, 2>> edge_tris;
  std::vector<std::array<int, 3>> tri_edges; ///< edge i of a triangle is opposite its vertex i
  std::vector<Hinge> hinges;                 ///< interior edges
  std::vector<BoundaryEdge> boundary;        ///< boundary edges
  std::vector<Junction> junctions;           ///< edges of three or more triangles
  std::vector<int> junction_of;              ///< per edge: index into junctions, or -1
  int num_components = 0;                    ///< connected components (through edges)
  int num_sheets = 0;                        ///< components through two-triangle edges only

  int num_edges() const { return static_cast<int>(edges.size()); }
  /// Index of edge (a, b), or -1.
  int find_edge(int a, int b, const std::vector<std::vector<int>> *vertex_edges = nullptr) const;
};

/// Options for reading a mesh.
struct MeshReadOptions {
  double mesh_size = 0.0; ///< target element size for .geo files (0: as in the .geo)
  /// A .geo meshed with this size field instead (adaptive refinement; mesh_size then bounds it
  /// from above where positive). Only the rank that reads the mesh needs it.
  const SizeField *size_field = nullptr;
  /// A .msh split uniformly this many times (gmsh's refine: every triangle into four, the new
  /// vertices at the edges' midpoints, the groups kept). A .msh has no geometry to remesh: the
  /// surface stays the file's facets. Ignored for a .geo.
  int refine = 0;
  /// The memory the reading rank may use, bytes (0: unchecked): a .geo whose uniform mesh at
  /// mesh_size gmsh could not make in it is an error before it is meshed.
  double memory_bytes = 0;
};

/// The largest side of a .geo's bounding box (0 where gmsh cannot tell): the accuracy loop's
/// scale for its first mesh. Does not mesh.
double geometry_extent(const std::string &path);

/// Read a .msh (formats 2 and 4, ASCII or binary) or a .geo (meshed in-process) through the gmsh
/// API; check it and orient it consistently. Throws MeshError.
SurfaceMesh read_mesh(const std::string &path, const MeshReadOptions &opts = {});

/// Build edges and adjacency, the junctions (edges of three or more triangles) among them;
/// throws MeshError on duplicate triangles (two with the same three nodes).
Topology build_topology(const SurfaceMesh &mesh);

/// Orient every sheet (connected through two-triangle edges) consistently, flipping triangles
/// against the first one of their sheet, then rebuild hinges. Sheets meeting at a junction keep
/// their own orientations. Throws MeshError when a sheet is not orientable.
void orient(SurfaceMesh &mesh, Topology &topo);

/// Throw MeshError for zero-area triangles (naming their gmsh tags).
void check_triangle_areas(const SurfaceMesh &mesh);

/// Hinges and boundary edges from edges and adjacency of an oriented mesh.
void build_hinges(const SurfaceMesh &mesh, Topology &topo);

} // namespace thinshell

namespace thinshell {
/// The checks after read_mesh: triangle areas, manifold edges, orientation; hinges built.
/// Throws MeshError.
void check_mesh(SurfaceMesh &mesh, Topology &topo);

/// read_mesh, then check_mesh.
void load_surface(const std::string &path, const MeshReadOptions &opts, SurfaceMesh &mesh,
                  Topology &topo);
} // namespace thinshell
