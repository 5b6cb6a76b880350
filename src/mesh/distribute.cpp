// Rank 0 reads, checks and partitions the mesh, then sends every rank only its part (the serial
// path; a thinshell mesh file is read in parallel: parallel_input.cpp). -mesh_convert writes one.
#include "mesh_file.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <numeric>
#include <thread>

namespace thinshell {

namespace {

using namespace mesh_package;

constexpr int kTagSize = 7001, kTagData = 7002;

// A barrier at which ranks other than 0 sleep instead of spinning. They wait here while rank 0
// alone reads, meshes and partitions; a busy MPI wait on a shared core slows it down (gmsh
// meshing 2.6e5 triangles: 9 s alone, 17 s next to a spinning process on a 2-core machine).
PetscErrorCode wait_for_rank_zero(MPI_Comm comm) {
  PetscMPIInt rank;
  MPI_Request req;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Ibarrier(comm, &req));
  if (rank == 0) {
    PetscCallMPI(MPI_Wait(&req, MPI_STATUS_IGNORE));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  for (int done = 0;;) {
    PetscCallMPI(MPI_Test(&req, &done, MPI_STATUS_IGNORE));
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode send_buffer(MPI_Comm comm, int dest, const std::vector<char> &buf) {
  PetscFunctionBeginUser;
  const std::uint64_t n = buf.size();
  PetscCallMPI(MPI_Send(&n, 1, MPI_UINT64_T, dest, kTagSize, comm));
  // Large-count safe: send in chunks below 2^31 bytes.
  const std::uint64_t chunk = 1u << 30;
  for (std::uint64_t off = 0; off < n; off += chunk) {
    const int len = static_cast<int>(std::min<std::uint64_t>(chunk, n - off));
    PetscCallMPI(MPI_Send(buf.data() + off, len, MPI_CHAR, dest, kTagData, comm));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode recv_buffer(MPI_Comm comm, std::vector<char> &buf) {
  PetscFunctionBeginUser;
  std::uint64_t n = 0;
  PetscCallMPI(MPI_Recv(&n, 1, MPI_UINT64_T, 0, kTagSize, comm, MPI_STATUS_IGNORE));
  buf.resize(n);
  const std::uint64_t chunk = 1u << 30;
  for (std::uint64_t off = 0; off < n; off += chunk) {
    const int len = static_cast<int>(std::min<std::uint64_t>(chunk, n - off));
    PetscCallMPI(MPI_Recv(buf.data() + off, len, MPI_CHAR, 0, kTagData, comm, MPI_STATUS_IGNORE));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

namespace mesh_package {

static bool mesh_events_registered = false;

PetscErrorCode mesh_events(const MeshEvents **events) {
  static MeshEvents ev;
  PetscFunctionBeginUser;
  if (!mesh_events_registered) {
    PetscClassId id;
    PetscCall(PetscClassIdRegister("thinshell mesh", &id));
    PetscCall(PetscLogEventRegister("MeshRead", id, &ev.read));
    PetscCall(PetscLogEventRegister("MeshCheck", id, &ev.check));
    PetscCall(PetscLogEventRegister("MeshPartition", id, &ev.partition));
    PetscCall(PetscLogEventRegister("MeshDistribute", id, &ev.distribute));
    PetscCall(PetscRegisterFinalize([]() -> PetscErrorCode {
      mesh_events_registered = false;
      return PETSC_SUCCESS;
    }));
    mesh_events_registered = true;
  }
  *events = &ev;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode start_local(MPI_Comm comm, LocalMesh &local) {
  PetscFunctionBeginUser;
  local = LocalMesh();
  local.comm = comm;
  PetscCallMPI(MPI_Comm_rank(comm, &local.rank));
  PetscCallMPI(MPI_Comm_size(comm, &local.size));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode finish_local(MPI_Comm comm, const std::string &source, const Globals &info,
                            bool edges, LocalMesh &local) {
  PetscFunctionBeginUser;
  const int size = local.size;
  local.source = source;
  local.global_junctions = info.junctions;
  local.global_vertices = info.vertices;
  local.global_triangles = info.triangles;
  local.global_hinges = info.hinges;
  local.global_boundary = info.boundary;
  local.global_edges = info.edges;
  local.edge_cut = info.edge_cut;
  local.components = info.components;
  local.reoriented = info.reoriented;
  const int mine3[3] = {local.num_owned, local.num_ghost(), static_cast<int>(local.tri.size())};
  std::vector<int> all(3 * size);
  PetscCallMPI(MPI_Allgather(mine3, 3, MPI_INT, all.data(), 3, MPI_INT, comm));
  for (int r = 0; r < size; ++r) {
    local.owned_per_rank.push_back(all[3 * r]);
    local.ghosts_per_rank.push_back(all[3 * r + 1]);
    local.triangles_per_rank.push_back(all[3 * r + 2]);
  }
  if (edges) {
    local.owned_edges_per_rank.resize(size);
    PetscCallMPI(MPI_Allgather(&local.num_owned_edges, 1, MPI_INT,
                               local.owned_edges_per_rank.data(), 1, MPI_INT, comm));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace mesh_package

PetscErrorCode LocalMesh::find_group(const std::string &name, const char *what,
                                     const LocalGroup **g) const {
  PetscFunctionBeginUser;
  auto it = groups.find(name);
  PetscCheck(it != groups.end(), comm, PETSC_ERR_USER_INPUT,
             "%s: the mesh '%s' has no physical group '%s'; its groups are: %s", what,
             source.c_str(), name.c_str(), group_names().c_str());
  *g = &it->second;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode distribute_mesh(MPI_Comm comm, const SurfaceMesh &mesh, const Topology &topo,
                               PartitionMethod method, LocalMesh &local, bool flaps, bool edges) {
  PetscFunctionBeginUser;
  if (edges) flaps = true;
  PetscCall(start_local(comm, local));
  const int rank = local.rank, size = local.size;
  const MeshEvents *ev;
  PetscCall(mesh_events(&ev));
  Globals info{};
  std::vector<char> mine;
  std::string source;
  std::vector<int> part, tri_set;
  std::vector<std::vector<std::string>> sets;
  if (rank == 0) {
    EventScope scope(ev->partition);
    part = partition_triangles(mesh, topo, size, method);
  }
  EventScope scope(ev->distribute);
  if (rank == 0) {
    source = mesh.source;
    const int nv = mesh.num_vertices();
    // A vertex belongs to the rank of its first triangle.
    std::vector<int> vertex_owner(nv, -1);
    for (int t = 0; t < mesh.num_triangles(); ++t)
      for (int v : mesh.tri[t])
        if (vertex_owner[v] < 0) vertex_owner[v] = part[t];
    // Vertices, edges, triangles and hinges numbered along a Morton curve (MortonOrder).
    const MortonOrder morton(mesh.x);
    auto edge_mid = [&](int e) {
      return mean({mesh.x[topo.edges[e][0]], mesh.x[topo.edges[e][1]]});
    };
    const std::vector<int> vertex_order = morton.order(nv, [&](int v) { return mesh.x[v]; });
    const std::vector<int> tri_order = morton.order(mesh.num_triangles(), [&](int t) {
      const auto &v = mesh.tri[t];
      return mean({mesh.x[v[0]], mesh.x[v[1]], mesh.x[v[2]]});
    });
    const std::vector<int> hinge_order =
        morton.order(static_cast<int>(topo.hinges.size()), [&](int h) {
          return mean({mesh.x[topo.hinges[h].v[0]], mesh.x[topo.hinges[h].v[1]]});
        });
    std::vector<PetscInt> rank_begin, global_number;
    number_by_owner(vertex_owner, vertex_order, size, rank_begin, global_number);
    // Edge unknowns: an edge belongs to the rank of its first triangle; contiguous numbers.
    std::vector<int> edge_owner;
    std::vector<PetscInt> edge_begin(size + 1, 0), edge_number;
    if (edges) {
      edge_owner.resize(topo.num_edges());
      for (int e = 0; e < topo.num_edges(); ++e)
        edge_owner[e] = part[topo.edge_tris[e][0]];
      number_by_owner(edge_owner, morton.order(topo.num_edges(), edge_mid), size, edge_begin,
                      edge_number);
    }
    // The surface groups of each triangle, as an index into the table of distinct sets.
    sets = mesh_file::surface_sets(mesh, tri_set);
    PetscInt cut = 0;
    for (const auto &h : topo.hinges)
      cut += part[h.t[0]] != part[h.t[1]];
    info.vertices = nv;
    info.triangles = mesh.num_triangles();
    info.hinges = static_cast<PetscInt>(topo.hinges.size());
    info.boundary = static_cast<PetscInt>(topo.boundary.size());
    info.edges = topo.num_edges();
    info.edge_cut = cut;
    info.components = topo.num_components;
    info.junctions = static_cast<PetscInt>(topo.junctions.size());
    info.reoriented = mesh.reoriented;
    PetscCall(wait_for_rank_zero(comm));
    for (int r = size - 1; r >= 0; --r) {
      Packer pk;
      pack_rank(mesh, topo, part, vertex_owner, global_number, rank_begin, edge_owner, edge_number,
                edge_begin, tri_order, hinge_order, tri_set, r, flaps, pk);
      if (r == 0)
        mine.swap(pk.buf);
      else
        PetscCall(send_buffer(comm, r, pk.buf));
    }
  } else {
    PetscCall(wait_for_rank_zero(comm));
    PetscCall(recv_buffer(comm, mine));
  }
  PetscCallMPI(MPI_Bcast(&info, sizeof info, MPI_BYTE, 0, comm));
  {
    std::uint64_t n = source.size();
    PetscCallMPI(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm));
    source.resize(n);
    PetscCallMPI(MPI_Bcast(source.data(), static_cast<int>(n), MPI_CHAR, 0, comm));
  }
  {
    // The table of surface sets, the same on every rank.
    Packer sp;
    if (rank == 0) {
      sp.put(std::vector<std::uint64_t>{sets.size()});
      for (const auto &s : sets) {
        sp.put(std::vector<std::uint64_t>{s.size()});
        for (const auto &n : s)
          sp.put(n);
      }
    }
    std::uint64_t n = sp.buf.size();
    PetscCallMPI(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm));
    sp.buf.resize(n);
    PetscCallMPI(MPI_Bcast(sp.buf.data(), static_cast<int>(n), MPI_CHAR, 0, comm));
    std::vector<std::uint64_t> count;
    sp.get(count);
    local.surface_sets.assign(count[0], {});
    for (auto &s : local.surface_sets) {
      std::vector<std::uint64_t> m;
      sp.get(m);
      s.resize(m[0]);
      for (auto &name : s)
        sp.get(name);
    }
  }
  Packer pk;
  pk.buf.swap(mine);
  unpack_rank(pk, local);
  PetscCall(finish_local(comm, source, info, edges, local));
  local.partitioner = size == 1 ? "none"
                      : method == PartitionMethod::Simple || info.triangles < size
                          ? "simple blocks"
                          : "METIS on rank 0";
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {

// Read and check a mesh on rank 0 (mesh and topo stay empty elsewhere); its error, if any, is
// raised on every rank. Collective.
PetscErrorCode read_on_rank_zero(MPI_Comm comm, const std::string &path,
                                 const MeshReadOptions &opts, SurfaceMesh &mesh, Topology &topo) {
  PetscFunctionBeginUser;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string error;
  const MeshEvents *ev;
  PetscCall(mesh_events(&ev));
  if (rank == 0) {
    try {
      {
        EventScope scope(ev->read);
        mesh = read_mesh(path, opts);
      }
      EventScope scope(ev->check);
      check_mesh(mesh, topo);
    } catch (const std::exception &e) {
      error = e.what();
    }
  }
  PetscCall(wait_for_rank_zero(comm));
  std::uint64_t n = error.size();
  PetscCallMPI(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm));
  error.resize(n);
  PetscCallMPI(MPI_Bcast(error.data(), static_cast<int>(n), MPI_CHAR, 0, comm));
  PetscCheck(error.empty(), comm, PETSC_ERR_USER_INPUT, "%s", error.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

PetscErrorCode load_local_mesh(MPI_Comm comm, const std::string &path, const MeshReadOptions &opts,
                               PartitionMethod method, LocalMesh &local, bool flaps, bool edges) {
  PetscFunctionBeginUser;
  if (mesh_file::is_mesh_file(path)) {
    PetscCall(load_mesh_file(comm, path, method, local, flaps, edges));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCheck(method != PartitionMethod::Ptscotch, comm, PETSC_ERR_USER_INPUT,
             "-partition ptscotch partitions a thinshell mesh file in parallel (a .h5 from "
             "-mesh_convert), but the mesh '%s' is read by rank 0: use metis or simple, or "
             "convert it",
             path.c_str());
  SurfaceMesh mesh;
  Topology topo;
  PetscCall(read_on_rank_zero(comm, path, opts, mesh, topo));
  PetscCall(distribute_mesh(comm, mesh, topo, method, local, flaps, edges));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode convert_mesh(MPI_Comm comm, const std::string &path, const MeshReadOptions &opts,
                            const std::string &out, MeshFileSummary *summary) {
  PetscFunctionBeginUser;
  PetscCheck(!mesh_file::is_mesh_file(path), comm, PETSC_ERR_USER_INPUT,
             "-mesh_convert: the mesh '%s' is already a thinshell mesh file; convert the .msh or "
             ".geo it came from",
             path.c_str());
  PetscCheck(mesh_file::is_mesh_file(out), comm, PETSC_ERR_USER_INPUT,
             "-mesh_convert '%s': a thinshell mesh file's name ends in .h5 (that is how "
             "-mesh_file recognises it)",
             out.c_str());
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  SurfaceMesh mesh;
  Topology topo;
  PetscCall(read_on_rank_zero(comm, path, opts, mesh, topo));
  std::string error;
  MeshFileSummary sum;
  if (rank == 0) {
    try {
      mesh_file::write(out, mesh, topo);
      sum = {mesh.num_vertices(), mesh.num_triangles(), topo.num_edges()};
    } catch (const std::exception &e) {
      error = e.what();
    }
  }
  std::uint64_t n = error.size();
  PetscCallMPI(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm));
  error.resize(n);
  PetscCallMPI(MPI_Bcast(error.data(), static_cast<int>(n), MPI_CHAR, 0, comm));
  PetscCheck(error.empty(), comm, PETSC_ERR_USER_INPUT, "%s", error.c_str());
  PetscCallMPI(MPI_Bcast(&sum, sizeof sum, MPI_BYTE, 0, comm));
  if (summary) *summary = sum;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode view_mesh(const LocalMesh &m, PetscViewer viewer) {
  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Mesh %s\n", m.source.c_str()));
  PetscCall(PetscViewerASCIIPrintf(
      viewer,
      "  vertices %" PetscInt_FMT ", triangles %" PetscInt_FMT ", edges %" PetscInt_FMT
      ", hinges %" PetscInt_FMT ", boundary edges %" PetscInt_FMT "\n",
      m.global_vertices, m.global_triangles, m.global_edges, m.global_hinges, m.global_boundary));
  if (m.global_junctions > 0)
    PetscCall(PetscViewerASCIIPrintf(viewer,
                                     "  junction edges %" PetscInt_FMT
                                     " (three or more triangles: rigid joints of sheets)\n",
                                     m.global_junctions));
  PetscCall(PetscViewerASCIIPrintf(
      viewer, "  Euler characteristic %" PetscInt_FMT ", components %d, triangles reoriented %d\n",
      m.global_vertices - m.global_edges + m.global_triangles, m.components, m.reoriented));
  PetscCall(PetscViewerASCIIPrintf(viewer, "  groups:%s\n", m.groups.empty() ? " none" : ""));
  for (const auto &kv : m.groups) {
    const char *dim = kv.second.dim == 0 ? "points" : kv.second.dim == 1 ? "curve" : "surface";
    PetscCall(PetscViewerASCIIPrintf(viewer, "    %-20s %-8s %" PetscInt_FMT " vertices\n",
                                     kv.first.c_str(), dim, kv.second.global_vertices));
  }
  PetscCall(PetscViewerASCIIPrintf(viewer,
                                   "  partition over %d rank(s) (%s), edge cut %" PetscInt_FMT "\n",
                                   m.size, m.partitioner.c_str(), m.edge_cut));
  for (int r = 0; r < m.size; ++r)
    PetscCall(PetscViewerASCIIPrintf(
        viewer, "    rank %d: %d triangles, %d owned vertices, %d ghosts\n", r,
        m.triangles_per_rank[r], m.owned_per_rank[r], m.ghosts_per_rank[r]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
