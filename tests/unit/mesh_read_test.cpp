// Reading meshes: .msh formats and encodings, .geo with a target size, unused nodes, groups.
#include "mesh_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numeric>

namespace thinshell::test {
namespace {

using ::testing::ElementsAre;

std::vector<std::string> group_keys(const SurfaceMesh &m) {
  std::vector<std::string> k;
  for (const auto &g : m.groups)
    k.push_back(g.first);
  return k;
}

TEST(MeshRead, FormatsAndEncodingsGiveTheSameMesh) {
  // One mesh of square.geo saved by gmsh as 2.2 ASCII, 2.2 binary, 4.1 ASCII, 4.1 binary.
  const Loaded ref = load(test_mesh("square_msh2.msh"));
  expect_valid_topology(ref.mesh, ref.topo);
  EXPECT_EQ(euler_characteristic(ref.mesh, ref.topo), 1);
  EXPECT_EQ(ref.topo.boundary.size(), 16u);
  const Loaded msh4 = load(test_mesh("square_msh4.msh"));
  for (const char *name : {"square_msh2_bin.msh", "square_msh4.msh", "square_msh4_bin.msh"}) {
    SCOPED_TRACE(name);
    const Loaded l = load(test_mesh(name));
    EXPECT_EQ(l.mesh.node_tag, ref.mesh.node_tag);
    // gmsh numbers elements differently in formats 2 and 4 (points and lines come first in 2).
    if (std::string(name).rfind("square_msh2", 0) == 0)
      EXPECT_EQ(l.mesh.tri_tag, ref.mesh.tri_tag);
    else
      EXPECT_EQ(l.mesh.tri_tag, msh4.mesh.tri_tag);
    EXPECT_EQ(l.mesh.tri, ref.mesh.tri);
    ASSERT_EQ(l.mesh.x.size(), ref.mesh.x.size());
    for (std::size_t v = 0; v < l.mesh.x.size(); ++v)
      for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(l.mesh.x[v][d], ref.mesh.x[v][d], 1e-14);
    EXPECT_EQ(l.topo.edges, ref.topo.edges);
    EXPECT_EQ(l.topo.hinges.size(), ref.topo.hinges.size());
    EXPECT_EQ(l.topo.boundary.size(), ref.topo.boundary.size());
    EXPECT_EQ(group_keys(l.mesh), group_keys(ref.mesh));
    for (const auto &g : ref.mesh.groups) {
      const MeshGroup &h = l.mesh.groups.at(g.first);
      EXPECT_EQ(h.dim, g.second.dim) << g.first;
      EXPECT_EQ(h.vertices, g.second.vertices) << g.first;
      EXPECT_EQ(h.edges, g.second.edges) << g.first;
      EXPECT_EQ(h.triangles, g.second.triangles) << g.first;
    }
  }
}

TEST(MeshRead, UnusedNodesAreIgnored) {
  // The file defines node 100, which no triangle uses.
  const Loaded l = load(test_mesh("unused_node.msh"));
  EXPECT_EQ(l.mesh.num_vertices(), 12);
  std::vector<std::size_t> tags(12);
  std::iota(tags.begin(), tags.end(), 1);
  EXPECT_EQ(l.mesh.node_tag, tags);
  for (const auto &x : l.mesh.x)
    EXPECT_NE(x[2], 7.0);
  // Vertices are in node tag order: node k of the 4 x 3 grid is at ((k-1) % 4, (k-1) / 4).
  for (int v = 0; v < 12; ++v) {
    EXPECT_EQ(l.mesh.x[v][0], v % 4);
    EXPECT_EQ(l.mesh.x[v][1], v / 4);
  }
  EXPECT_EQ(l.mesh.source, test_mesh("unused_node.msh"));
}

TEST(MeshRead, GeoMeshSizeSetsTheResolution) {
  const Loaded coarse = load(project_mesh("square.geo"), MeshReadOptions{0.1});
  const Loaded def = load(project_mesh("square.geo")); // h = 0.05 in the .geo
  const Loaded fine = load(project_mesh("square.geo"), MeshReadOptions{0.025});
  expect_valid_topology(fine.mesh, fine.topo);
  // Triangle counts grow like 1/h^2 (a little slower: the boundary).
  EXPECT_GT(def.mesh.num_triangles(), 2.5 * coarse.mesh.num_triangles());
  EXPECT_GT(fine.mesh.num_triangles(), 2.5 * def.mesh.num_triangles());
  EXPECT_LT(fine.mesh.num_triangles(), 5 * def.mesh.num_triangles());
  EXPECT_EQ(coarse.mesh.groups.at("left").edges.size(), 10u);
  EXPECT_EQ(def.mesh.groups.at("left").edges.size(), 20u);
  EXPECT_EQ(fine.mesh.groups.at("left").edges.size(), 40u);
  EXPECT_EQ(fine.topo.boundary.size(), 160u);
}

TEST(MeshRead, SquareGroups) {
  const Loaded l = load(project_mesh("square.geo"));
  const SurfaceMesh &m = l.mesh;
  EXPECT_THAT(group_keys(m),
              ElementsAre("bottom", "boundary", "center", "left", "plate", "right", "top"));
  EXPECT_EQ(m.group_names(), "bottom, boundary, center, left, plate, right, top");

  // Sides: 21 vertices and 20 edges each, on their line.
  struct Side {
    const char *name;
    int coord;
    double value;
  };
  std::set<int> side_vertices;
  std::set<std::array<int, 2>> side_edges;
  for (const Side &s :
       {Side{"left", 0, 0.0}, Side{"right", 0, 1.0}, Side{"bottom", 1, 0.0}, Side{"top", 1, 1.0}}) {
    SCOPED_TRACE(s.name);
    const MeshGroup &g = m.groups.at(s.name);
    EXPECT_EQ(g.name, s.name);
    EXPECT_EQ(g.dim, 1);
    EXPECT_EQ(g.vertices.size(), 21u);
    EXPECT_EQ(g.edges.size(), 20u);
    EXPECT_TRUE(g.triangles.empty());
    EXPECT_TRUE(std::is_sorted(g.vertices.begin(), g.vertices.end()));
    for (int v : g.vertices)
      EXPECT_NEAR(m.x[v][s.coord], s.value, 1e-12);
    for (const auto &e : g.edges) {
      EXPECT_GE(l.topo.find_edge(e[0], e[1]), 0) << "a group edge is not a mesh edge";
      EXPECT_TRUE(std::binary_search(g.vertices.begin(), g.vertices.end(), e[0]));
      EXPECT_TRUE(std::binary_search(g.vertices.begin(), g.vertices.end(), e[1]));
    }
    side_vertices.insert(g.vertices.begin(), g.vertices.end());
    side_edges.insert(g.edges.begin(), g.edges.end());
  }
  EXPECT_EQ(side_vertices.size(), 80u); // corners are shared

  // boundary = union of the sides = the topological boundary.
  const MeshGroup &b = m.groups.at("boundary");
  EXPECT_EQ(b.dim, 1);
  EXPECT_EQ(std::set<int>(b.vertices.begin(), b.vertices.end()), side_vertices);
  using EdgeSet = std::set<std::array<int, 2>>;
  EXPECT_EQ(EdgeSet(b.edges.begin(), b.edges.end()), side_edges);
  std::set<std::array<int, 2>> topo_boundary;
  for (const BoundaryEdge &e : l.topo.boundary)
    topo_boundary.insert(sorted_pair(e.a, e.b));
  EXPECT_EQ(topo_boundary, side_edges);

  const MeshGroup &c = m.groups.at("center");
  EXPECT_EQ(c.dim, 0);
  ASSERT_EQ(c.vertices.size(), 1u);
  EXPECT_NEAR(m.x[c.vertices[0]][0], 0.5, 1e-14);
  EXPECT_NEAR(m.x[c.vertices[0]][1], 0.5, 1e-14);
  EXPECT_TRUE(c.edges.empty());

  const MeshGroup &p = m.groups.at("plate");
  EXPECT_EQ(p.dim, 2);
  EXPECT_EQ(static_cast<int>(p.vertices.size()), m.num_vertices());
  EXPECT_EQ(static_cast<int>(p.triangles.size()), m.num_triangles());
  EXPECT_TRUE(p.edges.empty());
}

TEST(MeshRead, DiskGroups) {
  const Loaded l = load(project_mesh("disk.geo"));
  EXPECT_THAT(group_keys(l.mesh), ElementsAre("boundary", "center", "plate"));
  const MeshGroup &b = l.mesh.groups.at("boundary");
  EXPECT_EQ(b.edges.size(), b.vertices.size()); // a closed curve
  for (int v : b.vertices)
    EXPECT_NEAR(std::hypot(l.mesh.x[v][0], l.mesh.x[v][1]), 1, 1e-9);
  const MeshGroup &c = l.mesh.groups.at("center");
  ASSERT_EQ(c.vertices.size(), 1u);
  EXPECT_NEAR(std::hypot(l.mesh.x[c.vertices[0]][0], l.mesh.x[c.vertices[0]][1]), 0, 1e-14);
}

TEST(MeshRead, HandMadeFilesNameOnlyThePlate) {
  // Hand-made files name only the surface "plate".
  const Loaded l = load(test_mesh("flipped.msh"));
  EXPECT_THAT(group_keys(l.mesh), ElementsAre("plate"));
}

} // namespace
} // namespace thinshell::test
