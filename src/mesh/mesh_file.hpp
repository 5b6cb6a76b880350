// The thinshell mesh file (docs/guide/parallel_input.md): a checked, oriented mesh in HDF5 that
// every rank reads a share of, for parallel input (mesh/parallel_input.cpp). Written once by
// -mesh_convert from a .msh or .geo; read by slices. Internal to the mesh layer.
//
// Layout (all datasets one-dimensional, so that a slice is a range):
//   format      char    "thinshell mesh 1"
//   source      char    the mesh it was converted from
//   info        int64   [vertices, triangles, edges, hinges, boundary edges, junction edges,
//                        components, triangles reoriented]
//   x           double  3 per vertex (vertices in the serial reader's order)
//   node_tag    uint64  per vertex
//   tri         int32   3 per triangle (vertex indices, consistently oriented)
//   tri_tag     uint64  per triangle
//   tri_set     int32   per triangle: its surface groups, an index into the tables' sets
//   adj_ptr     int64   triangles + 1: the triangle dual graph (partition_triangles' graph, in
//   adj         int32   its order: METIS then gives the serial path's parts), the neighbours
//   vgroup_ptr  int64   vertices + 1: the groups (indices in name order) of each vertex
//   vgroup      int32
//   tables      char    (mesh_package::Packer) the surface sets, then per group its name,
//                       dimension, vertex count and (curves) its edges as vertex pairs
#pragma once

#include "mesh_package.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace thinshell::mesh_file {

inline constexpr const char *kFormat = "thinshell mesh 1";

/// Counts of the whole mesh, as stored in `info`.
struct Info {
  std::int64_t vertices = 0, triangles = 0, edges = 0, hinges = 0, boundary = 0, junctions = 0,
               components = 0, reoriented = 0;
};

/// A group as stored in the tables.
struct GroupInfo {
  std::string name;
  int dim = 0;
  std::int64_t vertices = 0;             ///< vertex count of the whole group
  std::vector<std::array<int, 2>> edges; ///< curves: mesh edges (global vertex pairs)
};

/// The small part of the file every rank reads whole.
struct Header {
  std::string source;
  Info info;
  std::vector<std::vector<std::string>> sets; ///< surface sets (each sorted by name)
  std::vector<GroupInfo> groups;              ///< in name order
};

/// Is `path` a thinshell mesh file (by its .h5 extension)?
bool is_mesh_file(const std::string &path);

/// The surface groups of every triangle as an index into the table of distinct sets (in the
/// order of first appearance over the triangles; each set sorted by name).
std::vector<std::vector<std::string>> surface_sets(const SurfaceMesh &mesh,
                                                   std::vector<int> &tri_set);

/// The triangle dual graph: neighbours through an interior edge, or at a junction, in the order
/// of the triangle's edges (METIS's input on the serial path; a junction may repeat a pair).
void dual_graph(const SurfaceMesh &mesh, const Topology &topo, std::vector<std::int64_t> &ptr,
                std::vector<int> &adj);

/// METIS k-way parts of a graph (CSR), the serial path's settings (seed 1). Throws on failure.
std::vector<int> metis_parts(const std::vector<std::int64_t> &ptr, const std::vector<int> &adj,
                             int nparts);

/// Write a checked mesh (check_mesh) to `path`. Throws MeshError naming the file.
void write(const std::string &path, const SurfaceMesh &mesh, const Topology &topo);

/// A mesh file open for reading slices. Throws MeshError naming the file and what is wrong.
class Reader {
public:
  explicit Reader(const std::string &path);
  ~Reader();
  Reader(const Reader &) = delete;
  Reader &operator=(const Reader &) = delete;
  const Header &header() const { return header_; }
  /// Values begin .. end - 1 of a dataset.
  template <class T> std::vector<T> range(const char *name, std::int64_t begin, std::int64_t end);

private:
  void read_tables(mesh_package::Packer &pk);
  std::string path_;
  long long file_ = -1;
  Header header_;
};

} // namespace thinshell::mesh_file
