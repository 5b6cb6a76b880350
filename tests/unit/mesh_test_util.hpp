// Helpers shared by the mesh unit tests: file paths and topology invariants.
#pragma once

#include "thinshell/mesh/surface_mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace thinshell::test {

/// A file of tests/meshes.
inline std::string test_mesh(const std::string &name) {
  return std::string(THINSHELL_TEST_MESHES) + "/" + name;
}

/// A file of the project's meshes/ folder.
inline std::string project_mesh(const std::string &name) {
  return std::string(THINSHELL_SOURCE_DIR) + "/meshes/" + name;
}

struct Loaded {
  SurfaceMesh mesh;
  Topology topo;
};

/// read_mesh and every check, as the program does it.
inline Loaded load(const std::string &path, const MeshReadOptions &opts = {}) {
  Loaded l;
  load_surface(path, opts, l.mesh, l.topo);
  return l;
}

/// True when b is a cyclic rotation of a (same triangle, same orientation).
inline bool same_cycle(const std::array<int, 3> &a, const std::array<int, 3> &b) {
  for (int r = 0; r < 3; ++r)
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return true;
  return false;
}

inline std::array<int, 2> sorted_pair(int a, int b) {
  return {std::min(a, b), std::max(a, b)};
}

/// Unnormalized normal (x1 - x0) x (x2 - x0) of triangle t.
inline std::array<double, 3> normal(const SurfaceMesh &m, int t) {
  const auto &p = m.x[m.tri[t][0]], &q = m.x[m.tri[t][1]], &r = m.x[m.tri[t][2]];
  const double a[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  const double b[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Every invariant of Topology on an oriented mesh: edges, adjacency, hinges (the stencils of
/// docs/theory/hinge_angle.md), boundary edges, consistent orientation, 3 F = 2 H + B.
inline void expect_valid_topology(const SurfaceMesh &m, const Topology &topo) {
  const int nt = m.num_triangles(), ne = topo.num_edges();
  ASSERT_EQ(static_cast<int>(topo.edge_tris.size()), ne);
  ASSERT_EQ(static_cast<int>(topo.tri_edges.size()), nt);
  EXPECT_TRUE(std::is_sorted(topo.edges.begin(), topo.edges.end()));
  EXPECT_EQ(std::adjacent_find(topo.edges.begin(), topo.edges.end()), topo.edges.end());

  int interior = 0, boundary = 0;
  for (int e = 0; e < ne; ++e) {
    const auto &v = topo.edges[e];
    EXPECT_LT(v[0], v[1]);
    EXPECT_EQ(topo.find_edge(v[1], v[0]), e);
    const auto &et = topo.edge_tris[e];
    ASSERT_GE(et[0], 0);
    (et[1] >= 0 ? interior : boundary)++;
    if (et[1] < 0) continue;
    // The two triangles run the edge in opposite directions (consistent orientation).
    int dir[2] = {0, 0};
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 3; ++k) {
        const int a = m.tri[et[s]][k], b = m.tri[et[s]][(k + 1) % 3];
        if (a == v[0] && b == v[1]) dir[s] = +1;
        if (a == v[1] && b == v[0]) dir[s] = -1;
      }
    EXPECT_NE(dir[0], 0);
    EXPECT_EQ(dir[0], -dir[1]) << "edge " << e << " is run the same way by its two triangles";
  }
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int e = topo.tri_edges[t][k];
      ASSERT_GE(e, 0);
      // Edge k is opposite vertex k.
      EXPECT_EQ(topo.edges[e], sorted_pair(m.tri[t][(k + 1) % 3], m.tri[t][(k + 2) % 3]));
      EXPECT_TRUE(topo.edge_tris[e][0] == t || topo.edge_tris[e][1] == t);
    }

  // Hinges: one per interior edge, T = (x0, x1, x2) and T~ = (x3, x2, x1) as stored.
  EXPECT_EQ(static_cast<int>(topo.hinges.size()), interior);
  std::set<int> hinge_edges;
  for (const Hinge &h : topo.hinges) {
    const auto &x = h.v;
    EXPECT_TRUE(hinge_edges.insert(h.edge).second) << "two hinges on edge " << h.edge;
    ASSERT_GE(h.edge, 0);
    ASSERT_LT(h.edge, ne);
    EXPECT_EQ(topo.edges[h.edge], sorted_pair(x[1], x[2]));
    EXPECT_NE(x[0], x[3]);
    EXPECT_NE(h.t[0], h.t[1]);
    const auto &et = topo.edge_tris[h.edge];
    EXPECT_TRUE((et[0] == h.t[0] && et[1] == h.t[1]) || (et[0] == h.t[1] && et[1] == h.t[0]));
    EXPECT_TRUE(same_cycle({x[0], x[1], x[2]}, m.tri[h.t[0]]))
        << "T = (x0, x1, x2) is not triangle " << h.t[0] << " in its stored orientation";
    EXPECT_TRUE(same_cycle({x[3], x[2], x[1]}, m.tri[h.t[1]]))
        << "T~ = (x3, x2, x1) is not triangle " << h.t[1] << " in its stored orientation";
  }

  // Boundary edges: a -> b counter-clockwise in t, c opposite.
  EXPECT_EQ(static_cast<int>(topo.boundary.size()), boundary);
  std::set<int> boundary_edges;
  for (const BoundaryEdge &b : topo.boundary) {
    EXPECT_TRUE(boundary_edges.insert(b.edge).second);
    EXPECT_EQ(topo.edges[b.edge], sorted_pair(b.a, b.b));
    EXPECT_EQ(topo.edge_tris[b.edge][0], b.t);
    EXPECT_EQ(topo.edge_tris[b.edge][1], -1);
    EXPECT_TRUE(same_cycle({b.a, b.b, b.c}, m.tri[b.t]));
  }
  EXPECT_EQ(3 * nt, 2 * interior + boundary);
}

/// Every triangle's normal along +z (sign > 0) or -z (sign < 0): a flat mesh in z = 0.
inline void expect_normals_along_z(const SurfaceMesh &m, double sign) {
  for (int t = 0; t < m.num_triangles(); ++t) {
    const auto n = normal(m, t);
    EXPECT_GT(sign * n[2], 0) << "triangle tag " << m.tri_tag[t];
    EXPECT_NEAR(n[0], 0, 1e-12);
    EXPECT_NEAR(n[1], 0, 1e-12);
  }
}

inline int euler_characteristic(const SurfaceMesh &m, const Topology &topo) {
  return m.num_vertices() - topo.num_edges() + m.num_triangles();
}

} // namespace thinshell::test
