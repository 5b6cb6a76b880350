// Topology on known meshes: counts, Euler characteristic, hinge stencils, reorientation.
#include "mesh_test_util.hpp"

#include "thinshell/mesh/local_mesh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

namespace thinshell::test {
namespace {

TEST(Topology, SquareIsADisk) {
  const Loaded l = load(project_mesh("square.geo"));
  expect_valid_topology(l.mesh, l.topo);
  EXPECT_EQ(euler_characteristic(l.mesh, l.topo), 1);
  EXPECT_EQ(l.topo.num_components, 1);
  EXPECT_EQ(l.mesh.reoriented, 0);
  // h = 0.05 on sides of length 1: 20 boundary edges per side.
  EXPECT_EQ(l.topo.boundary.size(), 80u);
  EXPECT_EQ(l.topo.hinges.size(), static_cast<std::size_t>(l.topo.num_edges() - 80));
  expect_normals_along_z(l.mesh, normal(l.mesh, 0)[2]);
}

TEST(Topology, DiskIsADisk) {
  const Loaded l = load(project_mesh("disk.geo"));
  expect_valid_topology(l.mesh, l.topo);
  EXPECT_EQ(euler_characteristic(l.mesh, l.topo), 1);
  EXPECT_EQ(l.topo.num_components, 1);
  // Boundary edges: one per boundary vertex on a closed curve, all on the unit circle.
  const MeshGroup &b = l.mesh.groups.at("boundary");
  EXPECT_EQ(l.topo.boundary.size(), b.vertices.size());
  EXPECT_GT(l.topo.boundary.size(), 50u); // 2 pi / 0.1 = 63 edges
  for (const BoundaryEdge &e : l.topo.boundary)
    for (int v : {e.a, e.b})
      EXPECT_NEAR(std::hypot(l.mesh.x[v][0], l.mesh.x[v][1]), 1.0, 1e-9);
  expect_normals_along_z(l.mesh, normal(l.mesh, 0)[2]);
}

TEST(Topology, HandMadeGridCounts) {
  // 3 x 2 unit squares: V = 12, F = 12, E = 3*3 + 4*2 + 6 diagonals = 23, boundary 10.
  const Loaded l = load(test_mesh("unused_node.msh"));
  expect_valid_topology(l.mesh, l.topo);
  EXPECT_EQ(l.mesh.num_vertices(), 12);
  EXPECT_EQ(l.mesh.num_triangles(), 12);
  EXPECT_EQ(l.topo.num_edges(), 23);
  EXPECT_EQ(l.topo.boundary.size(), 10u);
  EXPECT_EQ(l.topo.hinges.size(), 13u);
  EXPECT_EQ(euler_characteristic(l.mesh, l.topo), 1);
}

TEST(Topology, FlippedTrianglesAreReoriented) {
  const std::string path = test_mesh("flipped.msh");
  // The file's own orientation: triangles 4, 7 and 12 are clockwise.
  const SurfaceMesh raw = read_mesh(path);
  const Loaded l = load(path);
  ASSERT_EQ(raw.num_triangles(), l.mesh.num_triangles());
  EXPECT_EQ(l.mesh.reoriented, 3);
  std::set<std::size_t> changed;
  for (int t = 0; t < raw.num_triangles(); ++t) {
    ASSERT_EQ(raw.tri_tag[t], l.mesh.tri_tag[t]);
    std::array<int, 3> rev{raw.tri[t][0], raw.tri[t][2], raw.tri[t][1]};
    if (!same_cycle(raw.tri[t], l.mesh.tri[t])) {
      EXPECT_TRUE(same_cycle(rev, l.mesh.tri[t])) << "not the same triangle";
      changed.insert(raw.tri_tag[t]);
    }
  }
  EXPECT_EQ(changed, (std::set<std::size_t>{4, 7, 12}));
  // Every interior edge is now run in opposite directions; all normals along +z like the seed.
  expect_valid_topology(l.mesh, l.topo);
  expect_normals_along_z(l.mesh, +1);
  EXPECT_EQ(l.topo.hinges.size(), 13u);
}

TEST(Topology, BuildTopologyOnUnorientedMeshThenOrient) {
  // The steps of load_surface one by one: orient() counts the flips and rebuilds the hinges.
  SurfaceMesh m = read_mesh(test_mesh("flipped.msh"));
  check_triangle_areas(m);
  Topology topo = build_topology(m);
  EXPECT_EQ(topo.num_edges(), 23);
  orient(m, topo);
  EXPECT_EQ(m.reoriented, 3);
  expect_valid_topology(m, topo);
  // Orienting again changes nothing.
  orient(m, topo);
  EXPECT_EQ(m.reoriented, 0);
}

TEST(Partition, SimpleIsContiguousBlocks) {
  const Loaded l = load(project_mesh("square.geo"));
  const int nt = l.mesh.num_triangles();
  const auto part = partition_triangles(l.mesh, l.topo, 3, PartitionMethod::Simple);
  ASSERT_EQ(static_cast<int>(part.size()), nt);
  EXPECT_TRUE(std::is_sorted(part.begin(), part.end()));
  EXPECT_EQ(part.front(), 0);
  EXPECT_EQ(part.back(), 2);
  std::map<int, int> count;
  for (int p : part)
    ++count[p];
  for (const auto &c : count)
    EXPECT_NEAR(c.second, nt / 3.0, 1.0);
}

TEST(Partition, MetisIsBalancedAndReproducible) {
  const Loaded l = load(project_mesh("square.geo"));
  const int nt = l.mesh.num_triangles();
  for (int np : {1, 2, 4}) {
    const auto part = partition_triangles(l.mesh, l.topo, np, PartitionMethod::Metis);
    ASSERT_EQ(static_cast<int>(part.size()), nt);
    std::map<int, int> count;
    for (int p : part) {
      ASSERT_GE(p, 0);
      ASSERT_LT(p, np);
      ++count[p];
    }
    EXPECT_EQ(static_cast<int>(count.size()), np);
    for (const auto &c : count)
      EXPECT_LE(c.second, 1.05 * nt / np + 1);
    EXPECT_EQ(part, partition_triangles(l.mesh, l.topo, np, PartitionMethod::Metis));
  }
}

} // namespace
} // namespace thinshell::test
