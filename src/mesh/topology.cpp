#include "thinshell/mesh/surface_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>

namespace thinshell {

namespace {

std::string tag_list(const std::vector<std::size_t> &tags, std::size_t max_shown = 8) {
  std::ostringstream s;
  for (std::size_t i = 0; i < tags.size() && i < max_shown; ++i)
    s << (i ? ", " : "") << tags[i];
  if (tags.size() > max_shown) s << ", ... (" << tags.size() << " in all)";
  return s.str();
}

// Position k of directed edge a->b in triangle t (edge from t[k] to t[(k+1)%3]), or -1.
int directed_position(const std::array<int, 3> &t, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b) return k;
  return -1;
}

} // namespace

int Topology::find_edge(int a, int b, const std::vector<std::vector<int>> *vertex_edges) const {
  if (a > b) std::swap(a, b);
  if (vertex_edges) {
    for (int e : (*vertex_edges)[a])
      if (edges[e][0] == a && edges[e][1] == b) return e;
    return -1;
  }
  const std::array<int, 2> key{a, b};
  auto it = std::lower_bound(edges.begin(), edges.end(), key);
  return (it != edges.end() && *it == key) ? static_cast<int>(it - edges.begin()) : -1;
}

void check_triangle_areas(const SurfaceMesh &mesh) {
  std::vector<std::size_t> bad;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const auto &v = mesh.tri[t];
    const auto &p = mesh.x[v[0]], &q = mesh.x[v[1]], &r = mesh.x[v[2]];
    const double e1[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double e2[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    const double e3[3] = {r[0] - q[0], r[1] - q[1], r[2] - q[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    const double area2 = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    auto sq = [](const double *e) { return e[0] * e[0] + e[1] * e[1] + e[2] * e[2]; };
    const double lmax2 = std::max({sq(e1), sq(e2), sq(e3)});
    // Relative test: a sliver of aspect ratio 1e6 still passes; a collapsed triangle does not.
    if (!(area2 > 1e-12 * lmax2) || v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
      bad.push_back(mesh.tri_tag[t]);
  }
  if (!bad.empty())
    throw MeshError("mesh '" + mesh.source + "': " + std::to_string(bad.size()) +
                    " zero-area triangle(s), gmsh element tag(s) " + tag_list(bad) +
                    "; every triangle needs three distinct, non-collinear nodes");
}

Topology build_topology(const SurfaceMesh &mesh) {
  Topology topo;
  const int nt = mesh.num_triangles();
  struct HalfEdge {
    int a, b, t, k; // sorted vertex pair, triangle, position of the opposite vertex
  };
  std::vector<HalfEdge> he;
  he.reserve(3 * static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      int a = mesh.tri[t][(k + 1) % 3], b = mesh.tri[t][(k + 2) % 3];
      if (a > b) std::swap(a, b);
      he.push_back({a, b, t, k});
    }
  std::sort(he.begin(), he.end(), [](const HalfEdge &l, const HalfEdge &r) {
    return l.a != r.a ? l.a < r.a : (l.b != r.b ? l.b < r.b : l.t < r.t);
  });
  topo.tri_edges.assign(nt, {-1, -1, -1});
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    while (j < he.size() && he[j].a == he[i].a && he[j].b == he[i].b)
      ++j;
    const int e = static_cast<int>(topo.edges.size());
    topo.edges.push_back({he[i].a, he[i].b});
    topo.junction_of.push_back(-1);
    if (j - i > 2) {
      // Three or more sheets at the edge: a junction, its reference the smallest gmsh tag.
      Junction jn;
      jn.edge = e;
      for (std::size_t k = i; k < j; ++k)
        jn.tris.push_back(he[k].t);
      std::sort(jn.tris.begin(), jn.tris.end(),
                [&](int x, int y) { return mesh.tri_tag[x] < mesh.tri_tag[y]; });
      topo.junction_of.back() = static_cast<int>(topo.junctions.size());
      topo.edge_tris.push_back({jn.tris[0], Topology::kJunction});
      topo.junctions.push_back(std::move(jn));
    } else {
      topo.edge_tris.push_back({he[i].t, j - i > 1 ? he[i + 1].t : -1});
    }
    for (std::size_t k = i; k < j; ++k)
      topo.tri_edges[he[k].t][he[k].k] = e;
    i = j;
  }
  // Duplicate triangles (the same three nodes): a meshing defect, never a junction.
  {
    std::vector<std::pair<std::array<int, 3>, int>> keys(nt);
    for (int t = 0; t < nt; ++t) {
      std::array<int, 3> k = mesh.tri[t];
      std::sort(k.begin(), k.end());
      keys[t] = {k, t};
    }
    std::sort(keys.begin(), keys.end());
    std::vector<std::string> dup;
    for (int t = 1; t < nt; ++t)
      if (keys[t].first == keys[t - 1].first)
        dup.push_back(std::to_string(mesh.tri_tag[keys[t - 1].second]) + " and " +
                      std::to_string(mesh.tri_tag[keys[t].second]));
    if (!dup.empty()) {
      std::string msg = "mesh '" + mesh.source + "': " + std::to_string(dup.size()) +
                        " duplicate triangle(s) (two triangles on the same three nodes): gmsh "
                        "elements ";
      for (std::size_t k = 0; k < dup.size() && k < 4; ++k)
        msg += (k ? "; " : "") + dup[k];
      msg += "; remove the copies (a surface meshed twice, or a physical surface listed twice in "
             "the .geo)";
      throw MeshError(msg);
    }
  }
  return topo;
}

void orient(SurfaceMesh &mesh, Topology &topo) {
  const int nt = mesh.num_triangles();
  std::vector<char> seen(nt, 0);
  mesh.reoriented = 0;
  topo.num_components = 0;
  topo.num_sheets = 0;
  std::queue<int> queue;
  for (int seed = 0; seed < nt; ++seed) {
    if (seen[seed]) continue;
    ++topo.num_sheets;
    seen[seed] = 1;
    queue.push(seed);
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop();
      for (int k = 0; k < 3; ++k) {
        const int e = topo.tri_edges[t][k];
        if (topo.edge_tris[e][1] == Topology::kJunction) continue; // sheets keep their own
        const int s = topo.edge_tris[e][0] == t ? topo.edge_tris[e][1] : topo.edge_tris[e][0];
        if (s < 0) continue;
        // t runs the edge a->b; a consistent neighbour runs it b->a.
        const int a = mesh.tri[t][(k + 1) % 3], b = mesh.tri[t][(k + 2) % 3];
        const bool same_direction = directed_position(mesh.tri[s], a, b) >= 0;
        if (!seen[s]) {
          if (same_direction) {
            std::swap(mesh.tri[s][1], mesh.tri[s][2]);
            std::swap(topo.tri_edges[s][1], topo.tri_edges[s][2]);
            ++mesh.reoriented;
          }
          seen[s] = 1;
          queue.push(s);
        } else if (same_direction) {
          throw MeshError("mesh '" + mesh.source +
                          "': the surface cannot be oriented consistently (like a Moebius strip): "
                          "triangles " +
                          std::to_string(mesh.tri_tag[t]) + " and " +
                          std::to_string(mesh.tri_tag[s]) + " meet at the edge between nodes " +
                          std::to_string(mesh.node_tag[a]) + " and " +
                          std::to_string(mesh.node_tag[b]) +
                          " with opposite orientations whatever the flips; thinshell needs an "
                          "orientable surface");
        }
      }
    }
  }
  // Components: connected through every edge, junctions too.
  std::vector<int> comp(nt, -1);
  for (int seed = 0; seed < nt; ++seed) {
    if (comp[seed] >= 0) continue;
    comp[seed] = topo.num_components;
    queue.push(seed);
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop();
      for (int k = 0; k < 3; ++k) {
        const int e = topo.tri_edges[t][k];
        std::vector<int> next;
        if (topo.edge_tris[e][1] == Topology::kJunction)
          next = topo.junctions[topo.junction_of[e]].tris;
        else
          next = {topo.edge_tris[e][0], topo.edge_tris[e][1]};
        for (int s : next)
          if (s >= 0 && comp[s] < 0) {
            comp[s] = topo.num_components;
            queue.push(s);
          }
      }
    }
    ++topo.num_components;
  }
  build_hinges(mesh, topo);
}

void build_hinges(const SurfaceMesh &mesh, Topology &topo) {
  topo.hinges.clear();
  topo.boundary.clear();
  for (int e = 0; e < topo.num_edges(); ++e) {
    const int t = topo.edge_tris[e][0], s = topo.edge_tris[e][1];
    const int p = topo.edges[e][0], q = topo.edges[e][1];
    int k = directed_position(mesh.tri[t], p, q);
    int x1 = p, x2 = q;
    if (k < 0) {
      k = directed_position(mesh.tri[t], q, p);
      x1 = q;
      x2 = p;
    }
    const int x0 = mesh.tri[t][(k + 2) % 3];
    if (s == Topology::kJunction) continue; // a joint: the bending model's own stencils
    if (s < 0) {
      topo.boundary.push_back({x1, x2, x0, t, e});
      continue;
    }
    const int ks = directed_position(mesh.tri[s], x2, x1);
    const int x3 = mesh.tri[s][(ks + 2) % 3];
    topo.hinges.push_back({{x0, x1, x2, x3}, {t, s}, e});
  }
}

} // namespace thinshell

namespace thinshell {
void check_mesh(SurfaceMesh &mesh, Topology &topo) {
  check_triangle_areas(mesh);
  topo = build_topology(mesh);
  orient(mesh, topo);
}

void load_surface(const std::string &path, const MeshReadOptions &opts, SurfaceMesh &mesh,
                  Topology &topo) {
  mesh = read_mesh(path, opts);
  check_mesh(mesh, topo);
}
} // namespace thinshell
