// The part of the mesh one MPI rank holds: its triangles, hinges and boundary edges, its owned
// vertices (contiguous global numbers, as PETSc ownership ranges) and the ghost vertices its
// stencils need.
#pragma once

#include "thinshell/mesh/surface_mesh.hpp"

#include "thinshell/petsc_compat.hpp"

#include <petscviewer.h>

namespace thinshell {

/// Metis: METIS k-way on the triangle dual graph, on rank 0 (for a thinshell mesh file the graph
/// alone is gathered there); Ptscotch: PT-Scotch in parallel (thinshell mesh files only; not
/// reproducible run to run with Debian's Scotch); Simple: contiguous blocks of triangles.
enum class PartitionMethod { Metis, Simple, Ptscotch };

/// A physical group as one rank sees it.
struct LocalGroup {
  std::string name;
  int dim = 0;
  std::vector<int> vertices;             ///< local vertex ids (owned and ghost) in the group
  std::vector<std::array<int, 2>> edges; ///< curves: edges this rank owns (local vertex ids)
  std::vector<int> triangles;            ///< surfaces: local triangle ids
  /// Curves: (local triangle, its edge k) of every local triangle at a junction edge of the curve.
  std::vector<std::array<int, 2>> junction_edges;
  PetscInt global_vertices = 0; ///< vertex count of the whole group
};

/// Boundary edge a -> b (counter-clockwise in its triangle t), opposite vertex c; local ids.
struct LocalBoundaryEdge {
  int a, b, c, t;
};

struct LocalMesh {
  MPI_Comm comm = MPI_COMM_NULL;
  std::string source;
  int rank = 0, size = 1;

  // Global counts.
  PetscInt global_vertices = 0, global_triangles = 0, global_hinges = 0, global_boundary = 0;
  PetscInt global_edges = 0, edge_cut = 0, global_junctions = 0;
  int components = 0, reoriented = 0;
  std::string partitioner; ///< how the triangles were partitioned (-mesh_view says it)

  // Local vertices: owned first (global numbers owned_begin .. owned_begin + num_owned - 1, in
  // increasing order), then ghosts.
  PetscInt owned_begin = 0;
  int num_owned = 0;
  std::vector<PetscInt> global;         ///< global number of each local vertex
  std::vector<std::array<double, 3>> x; ///< rest coordinates
  std::vector<std::size_t> node_tag;    ///< gmsh node tag
  std::vector<PetscInt> file_index;     ///< index in gmsh node order (increasing node tag) of
                                        ///< the vertices triangles use: the output order

  std::vector<std::array<int, 3>> tri; ///< triangles this rank owns (local vertex ids)
  std::vector<std::size_t> tri_tag;    ///< their gmsh element tags
  /// With flaps: per local triangle, the vertex across its edge k (the edge opposite vertex k),
  /// or -1 on the boundary; all -1 when the mesh was distributed without flaps.
  std::vector<std::array<int, 3>> tri_flap;
  /// With flaps: per local triangle edge, 0 on an ordinary edge, 1 on a junction edge (edges of
  /// three or more triangles; the flap is the far vertex of the junction's reference triangle),
  /// 2 on a junction edge whose reference triangle this is (no flap).
  std::vector<std::array<signed char, 3>> tri_joint;
  /// The surface groups (physical surfaces) each triangle belongs to, as an index into
  /// surface_sets, which is the same on every rank (each set sorted by name): per local
  /// triangle, and per local hinge its two triangles'.
  std::vector<int> tri_surface;
  std::vector<std::array<int, 2>> hinge_surface;
  std::vector<std::vector<std::string>> surface_sets;
  std::vector<std::array<int, 4>> hinge;   ///< hinges this rank owns: x0, x1, x2, x3
  std::vector<LocalBoundaryEdge> boundary; ///< boundary edges this rank owns
  std::map<std::string, LocalGroup> groups;

  // Edges as unknowns (only when distributed with edges, for the edge-director bending model):
  // the edges of this rank's triangles, owned first (global numbers edge_begin ..
  // edge_begin + num_owned_edges - 1, in increasing order), then ghosts. An edge belongs to the
  // rank of its first triangle; global edge numbers are contiguous per rank.
  PetscInt edge_begin = 0;
  int num_owned_edges = 0;
  std::vector<PetscInt> edge_global;           ///< global number of each local edge
  std::vector<std::array<int, 2>> edge_vertex; ///< its two local vertices
  std::vector<std::array<int, 3>> tri_edge;    ///< per local triangle, the local edge opposite
                                               ///< vertex k (empty without edges)
  std::vector<int> owned_edges_per_rank;       ///< on every rank (empty without edges)

  std::vector<int> owned_per_rank, ghosts_per_rank, triangles_per_rank; ///< on every rank

  int num_local() const { return static_cast<int>(global.size()); }
  int num_ghost() const { return num_local() - num_owned; }
  bool has_edges() const { return !owned_edges_per_rank.empty(); }
  int num_local_edges() const { return static_cast<int>(edge_global.size()); }
  /// The group called name, or a PETSc user error that names it (with `what`, e.g. the option)
  /// and lists the groups the mesh has.
  PetscErrorCode find_group(const std::string &name, const char *what, const LocalGroup **g) const;
  std::string group_names() const { return join_group_names(groups); }
};

/// Owner rank of every triangle: METIS k-way on the triangle dual graph, or contiguous blocks.
std::vector<int> partition_triangles(const SurfaceMesh &mesh, const Topology &topo, int nparts,
                                     PartitionMethod method);

/// Read (on rank 0), check, partition and distribute a mesh; a thinshell mesh file (.h5) is read
/// in parallel instead (load_mesh_file). Collective. A mesh error on rank 0
/// becomes a PETSc user error on every rank, with the same message.
/// With flaps, every triangle's three flap vertices are distributed too (ghosts where needed),
/// for bending models whose stencil is a triangle and its neighbours. With edges (implies flaps),
/// the edges of every triangle are distributed as well, with owners and global numbers (edge
/// unknowns).
PetscErrorCode load_local_mesh(MPI_Comm comm, const std::string &path, const MeshReadOptions &opts,
                               PartitionMethod method, LocalMesh &local, bool flaps = false,
                               bool edges = false);

/// Read a thinshell mesh file (-mesh_convert's .h5) in parallel: every rank reads a share, the
/// triangles are partitioned (METIS on the dual graph gathered on rank 0, PT-Scotch in parallel,
/// or contiguous blocks), and every rank gathers its part. With the same partition, the same
/// LocalMesh as load_local_mesh on the mesh it was converted from. load_local_mesh calls it for a
/// .h5 path. Collective.
PetscErrorCode load_mesh_file(MPI_Comm comm, const std::string &path, PartitionMethod method,
                              LocalMesh &local, bool flaps = false, bool edges = false);

/// What -mesh_convert wrote.
struct MeshFileSummary {
  long long vertices = 0, triangles = 0, edges = 0;
};

/// Read and check the mesh at path on rank 0 and write it as a thinshell mesh file `out` (.h5)
/// for parallel input. Collective.
PetscErrorCode convert_mesh(MPI_Comm comm, const std::string &path, const MeshReadOptions &opts,
                            const std::string &out, MeshFileSummary *summary = nullptr);

/// Distribute a mesh held by rank 0 (mesh and topo are ignored on other ranks). Collective.
PetscErrorCode distribute_mesh(MPI_Comm comm, const SurfaceMesh &mesh, const Topology &topo,
                               PartitionMethod method, LocalMesh &local, bool flaps = false,
                               bool edges = false);

/// Print the statistics of -mesh_view (on rank 0). Collective.
PetscErrorCode view_mesh(const LocalMesh &local, PetscViewer viewer);

} // namespace thinshell
