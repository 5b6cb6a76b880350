// Rank 0 reads, checks and partitions the mesh, then sends every rank only its part.
#include "thinshell/mesh/local_mesh.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <map>
#include <numeric>
#include <thread>
#include <type_traits>

namespace thinshell {

namespace {

// A flat byte buffer of vectors of trivially copyable values.
class Packer {
public:
  template <class T> void put(const std::vector<T> &v) {
    static_assert(std::is_trivially_copyable<T>::value, "POD only");
    const std::uint64_t n = v.size();
    raw(&n, sizeof n);
    raw(v.data(), n * sizeof(T));
  }
  void put(const std::string &s) { put(std::vector<char>(s.begin(), s.end())); }
  template <class T> void get(std::vector<T> &v) {
    std::uint64_t n;
    std::memcpy(&n, &buf[pos], sizeof n);
    pos += sizeof n;
    v.resize(n);
    if (n) std::memcpy(static_cast<void *>(v.data()), &buf[pos], n * sizeof(T));
    pos += n * sizeof(T);
  }
  void get(std::string &s) {
    std::vector<char> c;
    get(c);
    s.assign(c.begin(), c.end());
  }
  std::vector<char> buf;
  std::size_t pos = 0;

private:
  void raw(const void *p, std::size_t n) {
    const char *c = static_cast<const char *>(p);
    buf.insert(buf.end(), c, c + n);
  }
};

constexpr int kTagSize = 7001, kTagData = 7002;

// -log_view events of the mesh pipeline: MeshRead and MeshCheck on rank 0, MeshPartition on
// rank 0, MeshDistribute (numbering, packing, sending, unpacking) on every rank.
struct MeshEvents {
  PetscLogEvent read, check, partition, distribute;
};

bool mesh_events_registered = false;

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

// An event that ends when the scope does, also when an exception leaves it.
class EventScope {
public:
  explicit EventScope(PetscLogEvent e) : e_(e) { (void)PetscLogEventBegin(e_, 0, 0, 0, 0); }
  ~EventScope() { (void)PetscLogEventEnd(e_, 0, 0, 0, 0); }
  EventScope(const EventScope &) = delete;
  EventScope &operator=(const EventScope &) = delete;

private:
  PetscLogEvent e_;
};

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

struct GlobalInfo {
  PetscInt counts[6]; // vertices, triangles, hinges, boundary, edges, edge_cut
  PetscInt junctions;
  int components, reoriented;
};

// Contiguous global numbers by owner rank: the items of rank r get begin[r] .. begin[r + 1] - 1,
// in the given order of the items.
void number_by_owner(const std::vector<int> &owner, const std::vector<int> &order, int size,
                     std::vector<PetscInt> &begin, std::vector<PetscInt> &number) {
  begin.assign(size + 1, 0);
  for (int o : owner)
    ++begin[o + 1];
  for (int r = 0; r < size; ++r)
    begin[r + 1] += begin[r];
  std::vector<PetscInt> next(begin.begin(), begin.end() - 1);
  number.resize(owner.size());
  for (int i : order)
    number[i] = next[owner[i]]++;
}

// A spatially local order of items (vertices, edges, triangles, hinges) given a point of each:
// along a Morton (Z-order) curve of the mesh's bounding box, 21 bits per coordinate. gmsh numbers
// nodes and elements in the order it meshes them, so that the vertices of one triangle may lie
// far apart in memory; numbered along the curve, the rows an element adds to are close in the
// matrix and the vectors (the Jacobian assembly is bound by those cache misses: bench_assembly's
// hinge case took 2.3 times its kernels in gmsh's order, 1.7 times in this one).
class MortonOrder {
public:
  explicit MortonOrder(const std::vector<std::array<double, 3>> &x) {
    for (int d = 0; d < 3; ++d) {
      lo_[d] = 1e300;
      double hi = -1e300;
      for (const auto &p : x) {
        lo_[d] = std::min(lo_[d], p[d]);
        hi = std::max(hi, p[d]);
      }
      scale_[d] = hi > lo_[d] ? 2097151.0 / (hi - lo_[d]) : 0.0;
    }
  }
  std::uint64_t key(const std::array<double, 3> &p) const {
    std::uint64_t k = 0;
    for (int d = 0; d < 3; ++d) {
      const double f = std::min(2097151.0, std::max(0.0, (p[d] - lo_[d]) * scale_[d]));
      const auto i = static_cast<std::uint64_t>(f);
      for (int b = 0; b < 21; ++b)
        k |= ((i >> b) & 1u) << (3 * b + d);
    }
    return k;
  }
  /// The permutation of 0 .. n-1 sorting the points point(i) along the curve (stable: ties keep
  /// their order, so that the result is deterministic).
  template <class Point> std::vector<int> order(int n, Point point) const {
    std::vector<std::pair<std::uint64_t, int>> k(n);
    for (int i = 0; i < n; ++i)
      k[i] = {key(point(i)), i};
    std::sort(k.begin(), k.end());
    std::vector<int> o(n);
    for (int i = 0; i < n; ++i)
      o[i] = k[i].second;
    return o;
  }

private:
  double lo_[3], scale_[3];
};

std::array<double, 3> mean(std::initializer_list<std::array<double, 3>> ps) {
  std::array<double, 3> m{{0, 0, 0}};
  for (const auto &p : ps)
    for (int d = 0; d < 3; ++d)
      m[d] += p[d] / static_cast<double>(ps.size());
  return m;
}

// Build the package of rank r. vertex_owner and global_number are over all vertices.
void pack_rank(const SurfaceMesh &mesh, const Topology &topo, const std::vector<int> &part,
               const std::vector<int> &vertex_owner, const std::vector<PetscInt> &global_number,
               const std::vector<PetscInt> &rank_begin, const std::vector<int> &edge_owner,
               const std::vector<PetscInt> &edge_number, const std::vector<PetscInt> &edge_begin,
               const std::vector<int> &tri_order, const std::vector<int> &hinge_order,
               const std::vector<int> &tri_set, int r, bool flaps, Packer &pk) {
  const int nv = mesh.num_vertices();
  // Triangles and hinges in the spatial order (the element loops walk the memory in order).
  std::vector<int> tris, hinges, bnd;
  for (int t : tri_order)
    if (part[t] == r) tris.push_back(t);
  for (int h : hinge_order)
    if (part[topo.hinges[h].t[0]] == r) hinges.push_back(h);
  for (int b = 0; b < static_cast<int>(topo.boundary.size()); ++b)
    if (part[topo.boundary[b].t] == r) bnd.push_back(b);
  std::vector<int> tri_local(mesh.num_triangles(), -1);
  for (std::size_t i = 0; i < tris.size(); ++i)
    tri_local[tris[i]] = static_cast<int>(i);

  // Local vertices: owned in global order, then ghosts in global order. local_of is dense over
  // all vertices (-1: not needed here, -2: needed, >= 0: local id): O(1) lookups, where sorting
  // and binary searches over every stencil vertex took seconds at 1e6 triangles.
  std::vector<int> local_of(nv, -1), owned, ghosts;
  auto need = [&](int v) {
    if (local_of[v] != -1) return;
    local_of[v] = -2;
    (vertex_owner[v] == r ? owned : ghosts).push_back(v);
  };
  for (int t : tris)
    for (int v : mesh.tri[t])
      need(v);
  for (int h : hinges)
    for (int v : topo.hinges[h].v)
      need(v);
  // Flaps: the vertex across each edge of a local triangle (stencils of triangle-based bending);
  // at a junction the reference triangle's far vertex (none for the reference itself).
  std::vector<std::array<int, 3>> flap(tris.size(), {-1, -1, -1});
  std::vector<std::array<signed char, 3>> joint(tris.size(), {0, 0, 0});
  if (flaps)
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const int t = tris[i];
      for (int k = 0; k < 3; ++k) {
        const auto &et = topo.edge_tris[topo.tri_edges[t][k]];
        int other = et[0] == t ? et[1] : et[0];
        if (et[1] == Topology::kJunction) {
          joint[i][k] = et[0] == t ? 2 : 1;
          other = et[0] == t ? -1 : et[0];
        }
        if (other < 0) continue;
        for (int v : mesh.tri[other])
          if (v != mesh.tri[t][(k + 1) % 3] && v != mesh.tri[t][(k + 2) % 3]) flap[i][k] = v;
        need(flap[i][k]);
      }
    }
  auto by_global = [&](int a, int b) { return global_number[a] < global_number[b]; };
  std::sort(owned.begin(), owned.end(), by_global);
  std::sort(ghosts.begin(), ghosts.end(), by_global);
  std::vector<int> local_vertices(owned);
  local_vertices.insert(local_vertices.end(), ghosts.begin(), ghosts.end());
  for (std::size_t i = 0; i < local_vertices.size(); ++i)
    local_of[local_vertices[i]] = static_cast<int>(i);
  auto lid = [&](int v) { return local_of[v] >= 0 ? local_of[v] : -1; };

  std::vector<PetscInt> gnum;
  std::vector<std::array<double, 3>> x;
  std::vector<std::size_t> tags;
  std::vector<PetscInt> findex;
  for (int v : local_vertices) {
    findex.push_back(v);
    gnum.push_back(global_number[v]);
    x.push_back(mesh.x[v]);
    tags.push_back(mesh.node_tag[v]);
  }
  std::vector<std::array<int, 3>> ltri;
  std::vector<std::size_t> ltag;
  for (int t : tris) {
    ltri.push_back({lid(mesh.tri[t][0]), lid(mesh.tri[t][1]), lid(mesh.tri[t][2])});
    ltag.push_back(mesh.tri_tag[t]);
  }
  std::vector<std::array<int, 3>> lflap;
  for (const auto &f : flap)
    lflap.push_back(
        {f[0] < 0 ? -1 : lid(f[0]), f[1] < 0 ? -1 : lid(f[1]), f[2] < 0 ? -1 : lid(f[2])});
  std::vector<std::array<int, 4>> lh;
  for (int h : hinges) {
    const auto &v = topo.hinges[h].v;
    lh.push_back({lid(v[0]), lid(v[1]), lid(v[2]), lid(v[3])});
  }
  std::vector<LocalBoundaryEdge> lb;
  for (int b : bnd) {
    const auto &e = topo.boundary[b];
    lb.push_back({lid(e.a), lid(e.b), lid(e.c), tri_local[e.t]});
  }
  pk.put(std::vector<PetscInt>{rank_begin[r], static_cast<PetscInt>(owned.size())});
  pk.put(gnum);
  pk.put(x);
  pk.put(tags);
  pk.put(findex);
  pk.put(ltri);
  pk.put(ltag);
  pk.put(lflap);
  pk.put(joint);
  std::vector<int> tset, hset;
  for (int t : tris)
    tset.push_back(tri_set[t]);
  std::vector<std::array<int, 2>> lhset;
  for (int h : hinges)
    lhset.push_back({tri_set[topo.hinges[h].t[0]], tri_set[topo.hinges[h].t[1]]});
  pk.put(tset);
  pk.put(lhset);
  pk.put(lh);
  pk.put(lb);

  // Edges of the local triangles (edge unknowns): owned in global order, then ghosts.
  std::vector<int> ledges, lghost;
  std::vector<std::array<int, 3>> tedge;
  std::vector<PetscInt> egnum;
  std::vector<std::array<int, 2>> evert;
  if (!edge_owner.empty()) {
    std::vector<int> eid_local(edge_owner.size(), -1); // dense, like local_of
    for (int t : tris)
      for (int k = 0; k < 3; ++k) {
        const int e = topo.tri_edges[t][k];
        if (eid_local[e] != -1) continue;
        eid_local[e] = -2;
        (edge_owner[e] == r ? ledges : lghost).push_back(e);
      }
    auto by_number = [&](int a, int b) { return edge_number[a] < edge_number[b]; };
    std::sort(ledges.begin(), ledges.end(), by_number);
    std::sort(lghost.begin(), lghost.end(), by_number);
    const int nown = static_cast<int>(ledges.size());
    ledges.insert(ledges.end(), lghost.begin(), lghost.end());
    for (std::size_t i = 0; i < ledges.size(); ++i) {
      eid_local[ledges[i]] = static_cast<int>(i);
      egnum.push_back(edge_number[ledges[i]]);
      evert.push_back({lid(topo.edges[ledges[i]][0]), lid(topo.edges[ledges[i]][1])});
    }
    for (int t : tris)
      tedge.push_back({eid_local[topo.tri_edges[t][0]], eid_local[topo.tri_edges[t][1]],
                       eid_local[topo.tri_edges[t][2]]});
    pk.put(std::vector<PetscInt>{edge_begin[r], nown});
  } else {
    pk.put(std::vector<PetscInt>{0, 0});
  }
  pk.put(egnum);
  pk.put(evert);
  pk.put(tedge);

  // Groups.
  pk.put(std::vector<std::uint64_t>{mesh.groups.size()});
  for (const auto &kv : mesh.groups) {
    const MeshGroup &g = kv.second;
    std::vector<int> gv, gt;
    std::vector<std::array<int, 2>> ge;
    for (int v : g.vertices) {
      const int l = lid(v);
      if (l >= 0) gv.push_back(l);
    }
    for (const auto &e : g.edges) {
      // An edge belongs to the rank of its first triangle.
      const int eid = topo.find_edge(e[0], e[1]);
      if (eid >= 0 && part[topo.edge_tris[eid][0]] == r) ge.push_back({lid(e[0]), lid(e[1])});
    }
    for (int t : g.triangles) {
      if (part[t] != r) continue;
      gt.push_back(tri_local[t]);
    }
    // Curves: the local triangles at the curve's junction edges, with their edge's position.
    std::vector<std::array<int, 2>> gj;
    for (const auto &e : g.edges) {
      const int eid = topo.find_edge(e[0], e[1]);
      if (eid < 0 || topo.junction_of[eid] < 0) continue;
      for (int t : topo.junctions[topo.junction_of[eid]].tris)
        if (part[t] == r)
          for (int k = 0; k < 3; ++k)
            if (topo.tri_edges[t][k] == eid) gj.push_back({tri_local[t], k});
    }
    pk.put(g.name);
    pk.put(std::vector<PetscInt>{g.dim, static_cast<PetscInt>(g.vertices.size())});
    pk.put(gv);
    pk.put(ge);
    pk.put(gt);
    pk.put(gj);
  }
}

void unpack_rank(Packer &pk, LocalMesh &local) {
  std::vector<PetscInt> head;
  pk.get(head);
  local.owned_begin = head[0];
  local.num_owned = static_cast<int>(head[1]);
  pk.get(local.global);
  pk.get(local.x);
  pk.get(local.node_tag);
  pk.get(local.file_index);
  pk.get(local.tri);
  pk.get(local.tri_tag);
  pk.get(local.tri_flap);
  pk.get(local.tri_joint);
  pk.get(local.tri_surface);
  pk.get(local.hinge_surface);
  pk.get(local.hinge);
  pk.get(local.boundary);
  std::vector<PetscInt> ehead;
  pk.get(ehead);
  local.edge_begin = ehead[0];
  local.num_owned_edges = static_cast<int>(ehead[1]);
  pk.get(local.edge_global);
  pk.get(local.edge_vertex);
  pk.get(local.tri_edge);
  std::vector<std::uint64_t> ng;
  pk.get(ng);
  local.groups.clear();
  for (std::uint64_t i = 0; i < ng[0]; ++i) {
    LocalGroup g;
    std::vector<PetscInt> dims;
    pk.get(g.name);
    pk.get(dims);
    g.dim = static_cast<int>(dims[0]);
    g.global_vertices = dims[1];
    pk.get(g.vertices);
    pk.get(g.edges);
    pk.get(g.triangles);
    pk.get(g.junction_edges);
    local.groups[g.name] = std::move(g);
  }
}

} // namespace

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
  PetscMPIInt rank, size;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  local = LocalMesh();
  local.comm = comm;
  local.rank = rank;
  local.size = size;
  const MeshEvents *ev;
  PetscCall(mesh_events(&ev));
  GlobalInfo info{};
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
    {
      std::vector<std::vector<std::string>> of(mesh.num_triangles());
      for (const auto &kv : mesh.groups)
        if (kv.second.dim == 2)
          for (int t : kv.second.triangles)
            of[t].push_back(kv.first); // groups are visited in name order: each set sorted
      std::map<std::vector<std::string>, int> index;
      tri_set.resize(mesh.num_triangles());
      for (int t = 0; t < mesh.num_triangles(); ++t) {
        auto it = index.find(of[t]);
        if (it == index.end()) {
          it = index.emplace(of[t], static_cast<int>(sets.size())).first;
          sets.push_back(of[t]);
        }
        tri_set[t] = it->second;
      }
    }
    PetscInt cut = 0;
    for (const auto &h : topo.hinges)
      cut += part[h.t[0]] != part[h.t[1]];
    info.counts[0] = nv;
    info.counts[1] = mesh.num_triangles();
    info.counts[2] = static_cast<PetscInt>(topo.hinges.size());
    info.counts[3] = static_cast<PetscInt>(topo.boundary.size());
    info.counts[4] = topo.num_edges();
    info.counts[5] = cut;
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
  local.source = source;
  local.global_junctions = info.junctions;
  local.global_vertices = info.counts[0];
  local.global_triangles = info.counts[1];
  local.global_hinges = info.counts[2];
  local.global_boundary = info.counts[3];
  local.global_edges = info.counts[4];
  local.edge_cut = info.counts[5];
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

PetscErrorCode load_local_mesh(MPI_Comm comm, const std::string &path, const MeshReadOptions &opts,
                               PartitionMethod method, LocalMesh &local, bool flaps, bool edges) {
  PetscFunctionBeginUser;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  SurfaceMesh mesh;
  Topology topo;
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
  PetscCall(distribute_mesh(comm, mesh, topo, method, local, flaps, edges));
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
  PetscCall(PetscViewerASCIIPrintf(
      viewer, "  partition over %d rank(s), edge cut %" PetscInt_FMT "\n", m.size, m.edge_cut));
  for (int r = 0; r < m.size; ++r)
    PetscCall(PetscViewerASCIIPrintf(
        viewer, "    rank %d: %d triangles, %d owned vertices, %d ghosts\n", r,
        m.triangles_per_rank[r], m.owned_per_rank[r], m.ghosts_per_rank[r]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
