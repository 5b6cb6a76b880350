// Model advice, the measurements: measure_scene on the stock meshes (curvature radius, right
// angles, neighbour symmetry, slivers, free and pinned boundary), the same on 1 and 2 ranks.
#include "thinshell/analysis/advice.hpp"
#include "thinshell/model/bending.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace thinshell;

namespace {

const std::string kSource = THINSHELL_SOURCE_DIR;

// The scene of a case given as options (the options database is cleared first).
SceneGeometry scene(const std::string &options) {
  SceneGeometry g;
  Case c;
  LocalMesh mesh;
  Model model;
  EXPECT_EQ(PetscOptionsClear(nullptr), 0);
  EXPECT_EQ(PetscOptionsInsertString(nullptr, options.c_str()), 0);
  EXPECT_EQ(read_case(PETSC_COMM_WORLD, "", 0, nullptr, bending_model_choices(), c), 0);
  const BendingModelInfo &bm = bending_model(c.model.bending);
  EXPECT_EQ(load_local_mesh(PETSC_COMM_WORLD, c.mesh.file, {c.mesh.size}, PartitionMethod::Metis,
                            mesh, bm.flaps, bm.edges),
            0);
  EXPECT_EQ(model.setup(c, mesh), 0);
  EXPECT_EQ(measure_scene(mesh, model.scene_supports(), g), 0);
  PetscOptionsClear(nullptr);
  return g;
}

std::string mesh(const std::string &file, double size = 0) {
  return "-mesh_file " + kSource + "/" + file +
         (size > 0 ? " -mesh_size " + std::to_string(size) : "") + " ";
}

TEST(AdviceScene, ClampedSquareIsFlatUnstructuredAndHeld) {
  const SceneGeometry g = scene(mesh("meshes/square.geo", 1.0 / 32) + "-bc_clamped boundary");
  EXPECT_TRUE(g.flat);
  EXPECT_TRUE(std::isinf(g.radius));
  EXPECT_NEAR(g.span, 1.0, 1e-12);
  EXPECT_NEAR(g.area, 1.0, 1e-12);
  EXPECT_NEAR(g.normal[2] * g.normal[2], 1.0, 1e-12);
  EXPECT_LT(g.right, 0.01 * g.triangles);
  EXPECT_LT(g.mirror_only, 0.1 * g.hinges);
  EXPECT_EQ(g.slivers, 0);
  EXPECT_LT(g.worst_aspect, 3.0);
  EXPECT_NEAR(g.boundary_length, 4.0, 1e-12);
  EXPECT_EQ(g.free_length, 0.0);
  EXPECT_EQ(g.pinned_turning, 0.0);
  EXPECT_NEAR(g.mean_boundary_edge, 1.0 / 32, 1e-12);
  EXPECT_GT(g.free_vertex_dofs, 0);
}

TEST(AdviceScene, FreeEdgesAndThePinnedDisk) {
  // A cantilever plate: three sides free.
  SceneGeometry g = scene(mesh("meshes/square.geo", 0.1) + "-bc_clamped left");
  EXPECT_NEAR(g.free_length, 3.0, 1e-12);
  // u_z alone held on the top edge (normal z): held; u_x alone on the bottom: free.
  g = scene(mesh("meshes/square.geo", 0.1) + "-bc_clamped left -bc_fix_z top -bc_fix_x bottom");
  EXPECT_NEAR(g.free_length, 2.0, 1e-12);
  // The pinned disk's boundary polygon turns by 2 pi in its plane, without a corner.
  g = scene(mesh("meshes/disk.geo", 0.1) + "-bc_pinned boundary");
  EXPECT_NEAR(g.pinned_turning, 2 * M_PI, 1e-9);
  EXPECT_EQ(g.free_length, 0.0);
  // A pinned square: its corners are not a curved edge.
  g = scene(mesh("meshes/square.geo", 0.1) + "-bc_pinned boundary");
  EXPECT_LT(g.pinned_turning, 1e-12);
  // Everything pinned: nothing to solve.
  g = scene(mesh("meshes/square.geo", 0.1) + "-bc_pinned plate");
  EXPECT_EQ(g.free_vertex_dofs, 0);
}

TEST(AdviceScene, StructuredMeshesFromAnglesAndSymmetry) {
  // Diagonals one way: right-angled, every neighbour point-symmetric.
  SceneGeometry g = scene(mesh("meshes/square_structured.geo") + "-bc_clamped boundary");
  EXPECT_EQ(g.right, g.triangles);
  EXPECT_EQ(g.point_sym, g.hinges);
  EXPECT_EQ(g.mirror_only, 0);
  // Alternating: the grid lines (two thirds of the interior edges) join mirror images.
  g = scene(mesh("tests/meshes/square_alternating.geo") + "-bc_clamped boundary");
  EXPECT_EQ(g.right, g.triangles);
  EXPECT_GT(g.mirror_only, 0.6 * g.hinges);
  EXPECT_LT(g.mirror_only, 0.7 * g.hinges);
}

TEST(AdviceScene, Slivers) {
  const SceneGeometry g =
      scene(mesh("meshes/square_sliver.geo", 1.0 / 16) + "-bc_clamped boundary");
  EXPECT_GT(g.slivers, 10);
  EXPECT_GT(g.worst_aspect, 100.0);
  EXPECT_GT(g.worst_tag, 0);
}

TEST(AdviceScene, CurvatureRadius) {
  // Cylinders: R from the edges along the generators (R = 25, 1).
  SceneGeometry g =
      scene(mesh("meshes/scordelis_lo_quarter.geo", 1) +
            "-bc_fix_x diaphragm -bc_fix_z diaphragm -bc_symmetry_y midspan -bc_symmetry_x crown");
  EXPECT_FALSE(g.flat);
  EXPECT_NEAR(g.radius, 25.0, 0.15 * 25.0);
  EXPECT_NEAR(g.free_length, 25.0, 1e-9); // the straight free edge
  EXPECT_LT(g.pinned_turning, 0.05);      // the diaphragm arc is a geodesic
  g = scene(mesh("meshes/cylinder_patch.geo", 0.08) + "-bc_clamped arc0");
  EXPECT_NEAR(g.radius, 1.0, 0.15);
  // A sphere (R = 10): up to 1.5 R (the triangles' normals sit at their circumcentres).
  g = scene(mesh("meshes/hemisphere_quarter.geo", 0.5) + "-bc_symmetry_x sym_x");
  EXPECT_GT(g.radius, 0.9 * 10);
  EXPECT_LT(g.radius, 1.6 * 10);
}

} // namespace
