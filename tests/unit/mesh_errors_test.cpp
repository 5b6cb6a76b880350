// Every bad-mesh error path: a MeshError whose message names the file and the tags at fault.
#include "mesh_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace thinshell::test {
namespace {

using ::testing::AllOf;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

// The message of the MeshError that loading `path` throws ("" and a failure when none).
std::string mesh_error(const std::string &path, const MeshReadOptions &opts = {}) {
  try {
    load(path, opts);
  } catch (const MeshError &e) {
    return e.what();
  } catch (const std::exception &e) {
    ADD_FAILURE() << "not a MeshError: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no MeshError for " << path;
  return "";
}

TEST(MeshErrors, MissingFile) {
  const std::string path = test_mesh("does_not_exist.msh");
  EXPECT_THAT(mesh_error(path), AllOf(HasSubstr("'" + path + "'"), HasSubstr("does not exist")));
}

TEST(MeshErrors, UnknownExtension) {
  // An existing file of another format is refused before gmsh sees it.
  const std::string path = std::string(THINSHELL_SOURCE_DIR) + "/CMakeLists.txt";
  EXPECT_THAT(mesh_error(path),
              AllOf(HasSubstr(path), HasSubstr("unknown format '.txt'"), HasSubstr(".msh")));
}

TEST(MeshErrors, NotAMesh) {
  const std::string path = test_mesh("not_a_mesh.msh");
  EXPECT_THAT(mesh_error(path), AllOf(HasSubstr(path), HasSubstr("not a gmsh mesh")));
}

TEST(MeshErrors, TruncatedMsh) {
  // Cut off in the middle of $Elements.
  const std::string path = test_mesh("truncated.msh");
  EXPECT_THAT(mesh_error(path), AllOf(HasSubstr("cannot read mesh '" + path + "'"),
                                      HasSubstr("truncated or corrupt")));
}

TEST(MeshErrors, GeoSyntaxError) {
  const std::string path = test_mesh("bad_syntax.geo");
  EXPECT_THAT(mesh_error(path),
              AllOf(HasSubstr(path), HasSubstr("line 3"), HasSubstr("syntax error")));
}

TEST(MeshErrors, NoTriangles) {
  for (const char *name : {"lines_only.msh", "no_surface.geo"}) {
    const std::string path = test_mesh(name);
    EXPECT_THAT(mesh_error(path), AllOf(HasSubstr("'" + path + "'"), HasSubstr("no triangles")));
  }
}

TEST(MeshErrors, Quadrilaterals) {
  const std::string path = test_mesh("quads.msh");
  EXPECT_THAT(mesh_error(path),
              AllOf(HasSubstr(path), HasSubstr("2 Quadrilateral"), HasSubstr("element tags 21, 22"),
                    HasSubstr("Recombine Surface"))); // how to mesh with triangles
}

TEST(MeshErrors, RecombinedGeo) {
  const std::string path = test_mesh("recombined.geo");
  EXPECT_THAT(mesh_error(path), AllOf(HasSubstr(path), HasSubstr("Quadrilateral"),
                                      ContainsRegex("element tags [0-9]+, [0-9]+"),
                                      HasSubstr("remove 'Recombine Surface'")));
}

TEST(MeshErrors, ZeroAreaTriangle) {
  // Element 33 has collinear nodes; 31, 32 and 34 are fine.
  const std::string path = test_mesh("zero_area.msh");
  EXPECT_THAT(mesh_error(path),
              AllOf(HasSubstr(path), HasSubstr("1 zero-area triangle"), HasSubstr("tag(s) 33;"),
                    Not(HasSubstr("31")), Not(HasSubstr("32")), Not(HasSubstr("34"))));
}

TEST(MeshErrors, EdgeOnThreeTrianglesIsAJunction) {
  // Three sheets on the edge between nodes 1 and 2: a junction, not an error; each triangle
  // keeps its own orientation (its own sheet), and the reference is the smallest tag (41).
  const Loaded l = load(test_mesh("three_triangles_on_edge.msh"));
  ASSERT_EQ(l.topo.junctions.size(), 1u);
  const Junction &j = l.topo.junctions[0];
  EXPECT_EQ(l.topo.edge_tris[j.edge][1], Topology::kJunction);
  ASSERT_EQ(j.tris.size(), 3u);
  EXPECT_EQ(l.mesh.tri_tag[j.tris[0]], 41u);
  std::set<std::size_t> tags;
  for (int t : j.tris)
    tags.insert(l.mesh.tri_tag[t]);
  EXPECT_EQ(tags, (std::set<std::size_t>{41, 42, 43}));
  const auto &e = l.topo.edges[j.edge];
  EXPECT_EQ(
      sorted_pair(static_cast<int>(l.mesh.node_tag[e[0]]), static_cast<int>(l.mesh.node_tag[e[1]])),
      sorted_pair(1, 2));
  EXPECT_EQ(l.topo.num_sheets, 3);
  EXPECT_EQ(l.topo.num_components, 1);
  EXPECT_TRUE(l.topo.hinges.empty()); // a junction edge is no hinge
}

TEST(MeshErrors, DuplicateTriangle) {
  // Element 43 is element 41 on the same nodes (reversed): a defect, never a junction.
  const std::string path = test_mesh("duplicate_triangle.msh");
  EXPECT_THAT(mesh_error(path), AllOf(HasSubstr(path), HasSubstr("1 duplicate triangle(s)"),
                                      HasSubstr("gmsh elements 41 and 43"), Not(HasSubstr("42"))));
}

TEST(MeshErrors, MoebiusStripIsNotOrientable) {
  // Triangles 51..66 around a strip glued with a half twist: some pair must clash.
  const std::string path = test_mesh("moebius.msh");
  EXPECT_THAT(mesh_error(path),
              AllOf(HasSubstr(path), HasSubstr("cannot be oriented"),
                    ContainsRegex("triangles (5[1-9]|6[0-6]) and (5[1-9]|6[0-6]) meet"),
                    ContainsRegex("between nodes ([1-9]|1[0-6]) and ([1-9]|1[0-6])")));
}

TEST(MeshErrors, ReadMeshAloneAlsoChecksTheHeader) {
  // read_mesh (without the topology checks) already refuses what is not a mesh.
  EXPECT_THROW(read_mesh(test_mesh("not_a_mesh.msh")), MeshError);
  EXPECT_THROW(read_mesh(test_mesh("quads.msh")), MeshError);
  // A zero-area triangle is a topology check: read_mesh alone reads the file.
  EXPECT_NO_THROW(read_mesh(test_mesh("zero_area.msh")));
}

} // namespace
} // namespace thinshell::test
