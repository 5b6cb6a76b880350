// The mesh errors the fuzz corpus (tests/fuzz) found: each was a crash, a hang, a PETSc
// traceback, a mesh silently read wrong or a misleading message. Each test writes a copy of
// tests/meshes/square_msh4.msh (or .geo) broken one way into a temporary folder.
#include "mesh_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace thinshell::test {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string read_text(const std::string &path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// square_msh4.msh with `from` replaced by `to` (once), written as NAME in a temporary folder.
std::string broken_square(const std::string &name, const std::string &from, const std::string &to) {
  std::string text = read_text(test_mesh("square_msh4.msh"));
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string mesh_error(const std::string &path, const MeshReadOptions &opts = {}) {
  try {
    load(path, opts);
  } catch (const MeshError &e) {
    return e.what();
  }
  ADD_FAILURE() << "no MeshError for " << path;
  return "";
}

TEST(MeshFuzz, NanCoordinate) {
  // It was a zero-area triangle, with no word of the coordinate.
  const std::string path = broken_square("fuzz_nan.msh", "\n0.5 0.5 0\n", "\nnan 0.5 0\n");
  EXPECT_THAT(mesh_error(path), AllOf(HasSubstr(path), HasSubstr("not a finite number"),
                                      HasSubstr("gmsh node 5 at (nan, 0.5, 0)")));
}

TEST(MeshFuzz, NodeCountOneShort) {
  // gmsh corrupted its heap on it (an abort, or a hang in malloc).
  const std::string path = broken_square("fuzz_count.msh", "10 45 1 45", "10 44 1 45");
  EXPECT_THAT(mesh_error(path),
              AllOf(HasSubstr("cannot read mesh '" + path + "'"), HasSubstr("nodes are left"),
                    HasSubstr("at line"), HasSubstr("truncated or corrupt")));
}

TEST(MeshFuzz, SixNodeTriangleAmongTriangles) {
  // gmsh's API reports a family by its first element's type: the 6-node triangle was dropped.
  std::string path = broken_square("fuzz_tri6.msh", "6 89 1 89", "7 90 1 90");
  std::string text = read_text(path);
  text.replace(text.find("$EndElements"), 12, "2 1 9 1\n90 1 2 3 4 5 6\n$EndElements");
  std::ofstream(path, std::ios::binary) << text;
  EXPECT_THAT(mesh_error(path),
              AllOf(HasSubstr("not 3-node triangles"), HasSubstr("Triangle 6 (element tags 90)")));
}

TEST(MeshFuzz, TriangleTagTwice) {
  // It was a PETSc traceback from the output ("triangle tag is owned twice").
  const std::string path = broken_square("fuzz_tag.msh", "\n19 ", "\n18 ");
  EXPECT_THAT(mesh_error(path),
              AllOf(HasSubstr(path), HasSubstr("used more than once"), HasSubstr("the first 18")));
}

TEST(MeshFuzz, GeoTooFineOrTooLarge) {
  // gmsh meshed until killed.
  MeshReadOptions opts;
  opts.mesh_size = 1e-300;
  EXPECT_THAT(mesh_error(project_mesh("square.geo"), opts),
              AllOf(HasSubstr("-mesh_size 1e-300"), HasSubstr("give a size above 1e-08")));
  std::string geo = read_text(project_mesh("square.geo"));
  geo.replace(geo.find("{1, 0, 0"), 8, "{1e308, 0, 0");
  const std::string path = ::testing::TempDir() + "fuzz_huge.geo";
  std::ofstream(path) << geo;
  EXPECT_THAT(mesh_error(path), AllOf(HasSubstr(path), HasSubstr("beyond +-1e+150")));
}

} // namespace
} // namespace thinshell::test
