// Parallel input of a thinshell mesh file (mesh_file.hpp; docs/guide/parallel_input.md).
//
// Every rank reads one slice of the triangles and one of the vertices; the triangles are
// partitioned by METIS on the dual graph gathered on rank 0 (the serial path's parts), or in
// parallel by PT-Scotch through PETSc's MatPartitioning; every rank then gathers
// its triangles and the ring of neighbours its stencils reach, with their vertices. From that
// sub-mesh it builds the same package as the serial path (mesh_package::pack_rank), numbered as
// the serial path numbers the whole mesh (vertex and edge owners, Morton orders with the whole
// mesh's bounding box, ties in global order): with the same partition the two paths give the
// same LocalMesh. No rank holds more than its share and a ring (with metis, rank 0 also the dual
// graph: 24 bytes a triangle).
#include "exchange.hpp"
#include "mesh_file.hpp"

#include <petscmat.h>

#include <algorithm>
#include <limits>

namespace thinshell {

namespace {

using namespace mesh_package;
using namespace mesh_exchange;

// PT-Scotch through MatPartitioning on the slice's rows of the dual graph (-mat_partitioning_*
// options apply).
PetscErrorCode partition_parallel(MPI_Comm comm, std::int64_t nt,
                                  const std::vector<std::int64_t> &ptr, const std::vector<int> &adj,
                                  std::vector<int> &part) {
  PetscFunctionBeginUser;
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const PetscInt n = static_cast<PetscInt>(ptr.size()) - 1;
  PetscInt *ia, *ja;
  PetscCall(PetscMalloc1(n + 1, &ia));
  PetscCall(PetscMalloc1(std::max<std::size_t>(adj.size(), 1), &ja));
  // Each row sorted and without repeats (two junction edges may join the same pair), as
  // MatMPIAdj takes it.
  ia[0] = 0;
  for (PetscInt i = 0; i < n; ++i) {
    PetscInt at = ia[i];
    for (std::int64_t k = ptr[i] - ptr[0]; k < ptr[i + 1] - ptr[0]; ++k)
      ja[at++] = adj[k];
    std::sort(ja + ia[i], ja + at);
    ia[i + 1] = static_cast<PetscInt>(std::unique(ja + ia[i], ja + at) - ja);
  }
  Mat graph;
  PetscCall(MatCreateMPIAdj(comm, n, static_cast<PetscInt>(nt), ia, ja, nullptr, &graph));
  MatPartitioning mp;
  PetscCall(MatPartitioningCreate(comm, &mp));
  PetscCall(MatPartitioningSetAdjacency(mp, graph));
  PetscCall(MatPartitioningSetNParts(mp, size));
  PetscCall(MatPartitioningSetType(mp, MATPARTITIONINGPTSCOTCH));
  PetscCall(MatPartitioningSetFromOptions(mp));
  IS is;
  PetscCall(MatPartitioningApply(mp, &is));
  const PetscInt *p;
  PetscCall(ISGetIndices(is, &p));
  part.assign(p, p + n);
  PetscCall(ISRestoreIndices(is, &p));
  PetscCall(ISDestroy(&is));
  PetscCall(MatPartitioningDestroy(&mp));
  PetscCall(MatDestroy(&graph));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// METIS on rank 0 of the dual graph gathered there (24 bytes a triangle: far less than the mesh),
// its parts scattered back: the serial path's partition, the same run after run.
PetscErrorCode partition_gathered(MPI_Comm comm, const std::vector<std::int64_t> &ptr,
                                  const std::vector<int> &adj, std::vector<int> &part) {
  PetscFunctionBeginUser;
  PetscMPIInt rank, size;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const int n = static_cast<int>(ptr.size()) - 1;
  std::vector<int> deg(n);
  for (int i = 0; i < n; ++i)
    deg[i] = static_cast<int>(ptr[i + 1] - ptr[i]);
  const int mine[2] = {n, static_cast<int>(adj.size())};
  std::vector<int> counts(2 * size), rows(size), rdis(size + 1, 0), ents(size), edis(size + 1, 0);
  PetscCallMPI(MPI_Gather(mine, 2, MPI_INT, counts.data(), 2, MPI_INT, 0, comm));
  int too_big = 0;
  if (rank == 0)
    for (int r = 0; r < size; ++r) {
      rows[r] = counts[2 * r];
      ents[r] = counts[2 * r + 1];
      rdis[r + 1] = rdis[r] + rows[r];
      too_big =
          too_big || static_cast<std::int64_t>(edis[r]) + ents[r] > std::numeric_limits<int>::max();
      edis[r + 1] = too_big ? 0 : edis[r] + ents[r];
    }
  PetscCallMPI(MPI_Bcast(&too_big, 1, MPI_INT, 0, comm));
  PetscCheck(!too_big, comm, PETSC_ERR_SUP,
             "-partition metis: the dual graph has more than 2^31 entries; use -partition "
             "ptscotch (parallel)");
  std::vector<int> all_deg(rank == 0 ? rdis[size] : 0), all_adj(rank == 0 ? edis[size] : 0);
  PetscCallMPI(MPI_Gatherv(deg.data(), n, MPI_INT, all_deg.data(), rows.data(), rdis.data(),
                           MPI_INT, 0, comm));
  PetscCallMPI(MPI_Gatherv(adj.data(), mine[1], MPI_INT, all_adj.data(), ents.data(), edis.data(),
                           MPI_INT, 0, comm));
  std::vector<int> all_part;
  std::string error;
  if (rank == 0) {
    std::vector<std::int64_t> xadj(all_deg.size() + 1, 0);
    for (std::size_t i = 0; i < all_deg.size(); ++i)
      xadj[i + 1] = xadj[i] + all_deg[i];
    std::vector<int>().swap(all_deg);
    try {
      all_part = mesh_file::metis_parts(xadj, all_adj, size);
    } catch (const std::exception &e) {
      error = e.what();
    }
  }
  PetscCall(raise_any(comm, error));
  part.resize(n);
  PetscCallMPI(MPI_Scatterv(all_part.data(), rows.data(), rdis.data(), MPI_INT, part.data(), n,
                            MPI_INT, 0, comm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// This rank's slices of the file.
struct Slices {
  mesh_file::Header head;
  std::int64_t t0 = 0, t1 = 0, v0 = 0, v1 = 0;
  std::vector<int> tri, tri_set, adj, vgroup;
  std::vector<std::uint64_t> tri_tag, node_tag;
  std::vector<std::int64_t> adj_ptr, vgroup_ptr;
  std::vector<double> x;
};

void read_slices(const std::string &path, int rank, int size, Slices &s) {
  mesh_file::Reader reader(path);
  s.head = reader.header();
  const mesh_file::Info &info = s.head.info;
  if (info.triangles <= 0 || info.vertices < 3 ||
      info.triangles > std::numeric_limits<int>::max() ||
      info.vertices > std::numeric_limits<int>::max())
    throw MeshError("the mesh file '" + path + "' is damaged: it has " +
                    std::to_string(info.triangles) + " triangles and " +
                    std::to_string(info.vertices) + " vertices");
  s.t0 = block_begin(info.triangles, size, rank);
  s.t1 = block_begin(info.triangles, size, rank + 1);
  s.v0 = block_begin(info.vertices, size, rank);
  s.v1 = block_begin(info.vertices, size, rank + 1);
  s.tri = reader.range<int>("tri", 3 * s.t0, 3 * s.t1);
  s.tri_tag = reader.range<std::uint64_t>("tri_tag", s.t0, s.t1);
  s.tri_set = reader.range<int>("tri_set", s.t0, s.t1);
  s.adj_ptr = reader.range<std::int64_t>("adj_ptr", s.t0, s.t1 + 1);
  s.adj = reader.range<int>("adj", s.adj_ptr.front(), s.adj_ptr.back());
  s.x = reader.range<double>("x", 3 * s.v0, 3 * s.v1);
  s.node_tag = reader.range<std::uint64_t>("node_tag", s.v0, s.v1);
  s.vgroup_ptr = reader.range<std::int64_t>("vgroup_ptr", s.v0, s.v1 + 1);
  s.vgroup = reader.range<int>("vgroup", s.vgroup_ptr.front(), s.vgroup_ptr.back());
  auto check = [&](const std::vector<int> &v, std::int64_t n, const char *what) {
    for (int i : v)
      if (i < 0 || i >= n)
        throw MeshError("the mesh file '" + path + "' is damaged: its " + what + " refer to " +
                        std::to_string(i) + ", outside 0 .. " + std::to_string(n - 1));
  };
  auto check_ptr = [&](const std::vector<std::int64_t> &ptr, const char *what) {
    for (std::size_t i = 1; i < ptr.size(); ++i)
      if (ptr[i] < ptr[i - 1])
        throw MeshError("the mesh file '" + path + "' is damaged: its " + what +
                        " offsets decrease at " + std::to_string(i - 1));
  };
  check_ptr(s.adj_ptr, "triangle neighbours'");
  check_ptr(s.vgroup_ptr, "vertex groups'");
  check(s.tri, info.vertices, "triangles");
  check(s.adj, info.triangles, "triangle neighbours");
  check(s.tri_set, static_cast<std::int64_t>(s.head.sets.size()), "surface sets");
  check(s.vgroup, static_cast<std::int64_t>(s.head.groups.size()), "vertex groups");
  for (const auto &g : s.head.groups)
    for (const auto &e : g.edges)
      check({e[0], e[1]}, info.vertices, "group edges");
}

// Give the memory of vectors back (the steps' inputs, once used: the peak is the last steps').
template <class... V> void release(V &...v) {
  ((V().swap(v)), ...);
}

struct TriRec {
  int t, v[3], set, part;
  std::uint64_t tag;
};
struct VertexRec {
  double x[3];
  std::uint64_t tag;
  int owner;
};
struct VertexClaim {
  int v, t, part;
};

} // namespace

PetscErrorCode load_mesh_file(MPI_Comm comm, const std::string &path, PartitionMethod method,
                              LocalMesh &local, bool flaps, bool edges) {
  PetscFunctionBeginUser;
  if (edges) flaps = true;
  PetscCall(start_local(comm, local));
  const int rank = local.rank, size = local.size;
  const MeshEvents *ev;
  PetscCall(mesh_events(&ev));

  // 1. This rank's slices (every rank reads: an error on one is raised on all).
  Slices s;
  {
    EventScope scope(ev->read);
    std::string error;
    try {
      read_slices(path, rank, size, s);
    } catch (const std::exception &e) {
      error = e.what();
    }
    PetscCall(raise_any(comm, error));
  }
  const mesh_file::Info &info = s.head.info;
  const std::int64_t nt = info.triangles, nv = info.vertices;
  const int nloc = static_cast<int>(s.t1 - s.t0);
  auto home = [&](std::int64_t v) { return block_owner(nv, size, v); };

  // 2. The partition of the slice's triangles.
  std::vector<int> part(nloc, 0);
  {
    EventScope scope(ev->partition);
    if (size > 1 && (method == PartitionMethod::Simple || nt < size)) {
      for (int i = 0; i < nloc; ++i)
        part[i] = static_cast<int>(((s.t0 + i) * size) / nt);
    } else if (size > 1 && method == PartitionMethod::Ptscotch) {
      PetscCall(partition_parallel(comm, nt, s.adj_ptr, s.adj, part));
    } else if (size > 1) {
      PetscCall(partition_gathered(comm, s.adj_ptr, s.adj, part));
    }
  }
  EventScope scope(ev->distribute);

  // 3. The parts of the slice's neighbours, from the ranks whose slices hold them.
  std::vector<int> nb_part, nb_dest(s.adj.size());
  for (std::size_t k = 0; k < s.adj.size(); ++k)
    nb_dest[k] = block_owner(nt, size, s.adj[k]);
  PetscCall(ask(
      comm, s.adj, nb_dest, [&](int t) { return part[t - s.t0]; }, nb_part));

  // 4. Every triangle to its part and to its neighbours' parts (the ring their stencils reach).
  std::vector<TriRec> sub_tris;
  {
    std::vector<std::vector<TriRec>> out(size), in;
    std::vector<int> dests;
    for (int i = 0; i < nloc; ++i) {
      const TriRec rec{static_cast<int>(s.t0 + i),
                       {s.tri[3 * i], s.tri[3 * i + 1], s.tri[3 * i + 2]},
                       s.tri_set[i],
                       part[i],
                       s.tri_tag[i]};
      dests.assign(1, part[i]);
      for (std::int64_t k = s.adj_ptr[i] - s.adj_ptr[0]; k < s.adj_ptr[i + 1] - s.adj_ptr[0]; ++k)
        dests.push_back(nb_part[k]);
      std::sort(dests.begin(), dests.end());
      dests.erase(std::unique(dests.begin(), dests.end()), dests.end());
      for (int d : dests)
        out[d].push_back(rec);
    }
    PetscCall(exchange(comm, out, in));
    for (const auto &v : in)
      sub_tris.insert(sub_tris.end(), v.begin(), v.end());
    std::sort(sub_tris.begin(), sub_tris.end(),
              [](const TriRec &a, const TriRec &b) { return a.t < b.t; });
  }

  // 5. Vertex owners: the part of the vertex's first triangle (as distribute_mesh), decided at
  // the vertex's home (the rank whose slice holds it).
  std::vector<int> first_tri(s.v1 - s.v0, std::numeric_limits<int>::max()), owner(s.v1 - s.v0, -1);
  {
    std::vector<std::vector<VertexClaim>> out(size), in;
    for (int i = 0; i < nloc; ++i)
      for (int k = 0; k < 3; ++k)
        out[home(s.tri[3 * i + k])].push_back(
            {s.tri[3 * i + k], static_cast<int>(s.t0 + i), part[i]});
    PetscCall(exchange(comm, out, in));
    for (const auto &v : in)
      for (const VertexClaim &c : v)
        if (c.t < first_tri[c.v - s.v0]) {
          first_tri[c.v - s.v0] = c.t;
          owner[c.v - s.v0] = c.part;
        }
  }

  // 6. The sub-mesh's vertices (sorted global indices) with their data and groups.
  std::vector<int> sub_v;
  for (const TriRec &t : sub_tris)
    sub_v.insert(sub_v.end(), t.v, t.v + 3);
  std::sort(sub_v.begin(), sub_v.end());
  sub_v.erase(std::unique(sub_v.begin(), sub_v.end()), sub_v.end());
  const int nsv = static_cast<int>(sub_v.size());
  std::vector<int> sv_home(nsv);
  for (int i = 0; i < nsv; ++i)
    sv_home[i] = home(sub_v[i]);
  std::vector<VertexRec> vrec;
  PetscCall(ask(
      comm, sub_v, sv_home,
      [&](int v) {
        const std::int64_t j = v - s.v0;
        return VertexRec{{s.x[3 * j], s.x[3 * j + 1], s.x[3 * j + 2]}, s.node_tag[j], owner[j]};
      },
      vrec));
  // Group memberships: (vertex, group) pairs sent from the homes to every rank holding the vertex.
  std::vector<std::vector<int>> sub_groups(nsv);
  {
    std::vector<std::vector<int>> req(size), got, ans(size), back;
    for (int i = 0; i < nsv; ++i)
      req[sv_home[i]].push_back(sub_v[i]);
    PetscCall(exchange(comm, req, got));
    for (int q = 0; q < size; ++q)
      for (int v : got[q]) {
        const std::int64_t j = v - s.v0;
        const std::int64_t b = s.vgroup_ptr[j] - s.vgroup_ptr[0],
                           e = s.vgroup_ptr[j + 1] - s.vgroup_ptr[0];
        ans[q].push_back(static_cast<int>(e - b));
        ans[q].insert(ans[q].end(), s.vgroup.begin() + b, s.vgroup.begin() + e);
      }
    PetscCall(exchange(comm, ans, back));
    std::vector<std::size_t> at(size, 0);
    for (int i = 0; i < nsv; ++i) {
      const auto &b = back[sv_home[i]];
      std::size_t &p = at[sv_home[i]];
      const int n = b[p++];
      sub_groups[i].assign(b.begin() + p, b.begin() + p + n);
      p += n;
    }
  }
  auto sub_index = [&](int v) {
    auto it = std::lower_bound(sub_v.begin(), sub_v.end(), v);
    return it != sub_v.end() && *it == v ? static_cast<int>(it - sub_v.begin()) : -1;
  };

  // 7. The whole mesh's bounding box, for the Morton orders.
  std::array<double, 3> lo{{1e300, 1e300, 1e300}}, hi{{-1e300, -1e300, -1e300}};
  for (std::size_t j = 0; 3 * j < s.x.size(); ++j)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], s.x[3 * j + d]);
      hi[d] = std::max(hi[d], s.x[3 * j + d]);
    }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, lo.data(), 3, MPI_DOUBLE, MPI_MIN, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, hi.data(), 3, MPI_DOUBLE, MPI_MAX, comm));
  const MortonOrder morton(lo, hi);
  release(s.tri, s.tri_set, s.adj, s.vgroup, s.tri_tag, s.node_tag, s.adj_ptr, s.vgroup_ptr, s.x,
          part, nb_part, nb_dest, first_tri, owner, sv_home);

  // 8. The sub-mesh, in global order of vertices and triangles (so that its topology's edges and
  // hinges come in the whole mesh's order).
  Packer pk;
  PetscInt cut = 0;
  {
    SurfaceMesh sub;
    sub.source = path;
    std::vector<int> sub_part, sub_set, vertex_owner(nsv);
    for (int i = 0; i < nsv; ++i) {
      sub.x.push_back({vrec[i].x[0], vrec[i].x[1], vrec[i].x[2]});
      sub.node_tag.push_back(vrec[i].tag);
      vertex_owner[i] = vrec[i].owner;
    }
    for (const TriRec &t : sub_tris) {
      sub.tri.push_back({sub_index(t.v[0]), sub_index(t.v[1]), sub_index(t.v[2])});
      sub.tri_tag.push_back(t.tag);
      sub_part.push_back(t.part);
      sub_set.push_back(t.set);
    }
    {
      std::vector<MeshGroup *> by_index;
      for (const auto &g : s.head.groups) {
        MeshGroup &m = sub.groups[g.name];
        m.name = g.name;
        m.dim = g.dim;
        for (const auto &e : g.edges) {
          const int a = sub_index(e[0]), b = sub_index(e[1]);
          if (a >= 0 && b >= 0) m.edges.push_back({a, b});
        }
        by_index.push_back(&m);
      }
      for (int i = 0; i < nsv; ++i)
        for (int g : sub_groups[i])
          by_index[g]->vertices.push_back(i);
      for (int t = 0; t < static_cast<int>(sub_tris.size()); ++t)
        for (const auto &name : s.head.sets[sub_set[t]])
          sub.groups[name].triangles.push_back(t);
    }
    release(sub_tris, vrec, sub_groups);
    Topology topo;
    std::string error;
    try {
      topo = build_topology(sub);
    } catch (const MeshError &e) { // a damaged file (the conversion checked the mesh)
      error = e.what();
    }
    PetscCall(raise_any(comm, error));
    build_hinges(sub, topo);

    // 9. Vertex numbers: contiguous per owner, along the Morton curve (ties in global order).
    std::vector<int> owned;
    for (int i = 0; i < nsv; ++i)
      if (vertex_owner[i] == rank) owned.push_back(i);
    std::vector<PetscInt> rank_begin(size + 1, 0), global_number(nsv, -1);
    PetscCall(rank_begins(comm, static_cast<PetscInt>(owned.size()), rank_begin));
    {
      const auto order =
          morton.order(static_cast<int>(owned.size()), [&](int j) { return sub.x[owned[j]]; });
      for (std::size_t j = 0; j < order.size(); ++j)
        global_number[owned[order[j]]] = rank_begin[rank] + static_cast<PetscInt>(j);
      std::vector<int> keys, dest;
      std::vector<PetscInt> got;
      for (int i = 0; i < nsv; ++i)
        if (vertex_owner[i] != rank) {
          keys.push_back(sub_v[i]);
          dest.push_back(vertex_owner[i]);
        }
      PetscCall(ask(
          comm, keys, dest, [&](int v) { return global_number[sub_index(v)]; }, got));
      for (std::size_t k = 0; k < keys.size(); ++k)
        global_number[sub_index(keys[k])] = got[k];
    }

    // 10. Edge unknowns: an edge belongs to the part of its first triangle; numbered like vertices.
    std::vector<int> edge_owner;
    std::vector<PetscInt> edge_number, edge_begin(size + 1, 0);
    if (edges) {
      const int ne = topo.num_edges();
      edge_owner.resize(ne);
      for (int e = 0; e < ne; ++e)
        edge_owner[e] = sub_part[topo.edge_tris[e][0]];
      edge_number.assign(ne, -1);
      std::vector<char> mine(ne, 0);
      for (int t = 0; t < sub.num_triangles(); ++t)
        if (sub_part[t] == rank)
          for (int e : topo.tri_edges[t])
            mine[e] = 1;
      std::vector<int> own_e, ghost_e;
      for (int e = 0; e < ne; ++e)
        if (mine[e]) (edge_owner[e] == rank ? own_e : ghost_e).push_back(e);
      PetscCall(rank_begins(comm, static_cast<PetscInt>(own_e.size()), edge_begin));
      const auto order = morton.order(static_cast<int>(own_e.size()), [&](int j) {
        return mean({sub.x[topo.edges[own_e[j]][0]], sub.x[topo.edges[own_e[j]][1]]});
      });
      for (std::size_t j = 0; j < order.size(); ++j)
        edge_number[own_e[order[j]]] = edge_begin[rank] + static_cast<PetscInt>(j);
      std::vector<std::array<int, 2>> keys;
      std::vector<int> dest;
      std::vector<PetscInt> got;
      for (int e : ghost_e) {
        keys.push_back({sub_v[topo.edges[e][0]], sub_v[topo.edges[e][1]]});
        dest.push_back(edge_owner[e]);
      }
      PetscCall(ask(
          comm, keys, dest,
          [&](const std::array<int, 2> &k) {
            const int e = topo.find_edge(sub_index(k[0]), sub_index(k[1]));
            return e >= 0 ? edge_number[e] : PetscInt(-1);
          },
          got));
      for (std::size_t k = 0; k < ghost_e.size(); ++k) {
        PetscCheck(got[k] >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB,
                   "mesh input: the owner of an edge does not hold it");
        edge_number[ghost_e[k]] = got[k];
      }
    }

    // 11. The package, as the serial path builds it, and its global names.
    const auto tri_order = morton.order(static_cast<int>(sub.tri.size()), [&](int t) {
      const auto &v = sub.tri[t];
      return mean({sub.x[v[0]], sub.x[v[1]], sub.x[v[2]]});
    });
    const auto hinge_order = morton.order(static_cast<int>(topo.hinges.size()), [&](int h) {
      return mean({sub.x[topo.hinges[h].v[0]], sub.x[topo.hinges[h].v[1]]});
    });
    pack_rank(sub, topo, sub_part, vertex_owner, global_number, rank_begin, edge_owner, edge_number,
              edge_begin, tri_order, hinge_order, sub_set, rank, flaps, pk);
    for (const Hinge &h : topo.hinges)
      cut += sub_part[h.t[0]] == rank && sub_part[h.t[1]] != rank;
  } // the sub-mesh and its topology freed before the package is unpacked
  unpack_rank(pk, local);
  release(pk.buf);
  for (auto &f : local.file_index)
    f = sub_v[f];
  for (const auto &g : s.head.groups)
    local.groups[g.name].global_vertices = static_cast<PetscInt>(g.vertices);
  local.surface_sets = s.head.sets;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &cut, 1, MPIU_INT, MPI_SUM, comm));
  Globals g{static_cast<PetscInt>(nv),
            static_cast<PetscInt>(nt),
            static_cast<PetscInt>(info.hinges),
            static_cast<PetscInt>(info.boundary),
            static_cast<PetscInt>(info.edges),
            cut,
            static_cast<PetscInt>(info.junctions),
            static_cast<int>(info.components),
            static_cast<int>(info.reoriented)};
  PetscCall(finish_local(comm, path, g, edges, local));
  local.partitioner = size == 1                                        ? "none"
                      : method == PartitionMethod::Simple || nt < size ? "simple blocks"
                      : method == PartitionMethod::Ptscotch
                          ? "PT-Scotch in parallel"
                          : "METIS on the graph gathered on rank 0";
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
