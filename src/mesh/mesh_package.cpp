// Packing and unpacking of one rank's part of the mesh (mesh_package.hpp).
#include "mesh_package.hpp"

#include <map>
#include <numeric>

namespace thinshell::mesh_package {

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

} // namespace thinshell::mesh_package
