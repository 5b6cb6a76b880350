// The patch recovery (src/assembly/recovery.cpp) on 1 and 2 ranks: a field that is linear in
// space, sampled as each triangle's value at its centroid, is recovered exactly at every vertex
// (interior vertices by their own fits, boundary vertices by their neighbours' fits: the property
// that makes the recovery second order up to the boundary), whatever the partition; a constant
// field gives a zero error estimate; where two surface groups meet, each triangle's corner keeps
// its own group's value.
//
// Every test does its collective calls first and asserts after.
#include "thinshell/assembly/recovery.hpp"
#include "thinshell/kernels/recovery.hpp"
#include "thinshell/mesh/local_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace thinshell {
namespace {

double linear(const std::array<double, 3> &x, int c) {
  return 1.0 + c + (0.3 + c) * x[0] - (1.7 - 0.5 * c) * x[1] + 0.2 * c * x[2];
}

/// The centroid values of the linear field, as a tensor (9 components) and a scalar field.
void sample(const LocalMesh &m, Field &tensor, Field &scalar) {
  tensor = {"t", FieldCenter::Cell, FieldType::Tensor, {}, false};
  scalar = {"s", FieldCenter::Cell, FieldType::Scalar, {}, false};
  for (const auto &t : m.tri) {
    std::array<double, 3> c{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        c[d] += m.x[t[k]][d] / 3.0;
    // A symmetric tensor: component (i, j) and (j, i) the same function.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        tensor.values.push_back(linear(c, std::min(i, j) * 3 + std::max(i, j)));
    scalar.values.push_back(linear(c, 7));
  }
}

bool corner_of_square(const std::array<double, 3> &x) {
  auto edge = [](double v) { return std::abs(v) < 1e-12 || std::abs(v - 1) < 1e-12; };
  return edge(x[0]) && edge(x[1]);
}

class RecoveryTest : public ::testing::TestWithParam<const char *> {};

TEST_P(RecoveryTest, LinearFieldIsRecoveredExactlyAtEveryVertex) {
  const std::string path = std::string(THINSHELL_SOURCE_DIR) + "/" + GetParam();
  LocalMesh m;
  ASSERT_EQ(
      load_local_mesh(PETSC_COMM_WORLD, path, MeshReadOptions{0.1}, PartitionMethod::Metis, m), 0);
  Field tensor, scalar;
  sample(m, tensor, scalar);
  std::vector<CornerField> corners;
  std::vector<Field> nodal;
  const PetscErrorCode ierr = recover_fields(m, {&tensor, &scalar}, 1, corners, nodal);
  ASSERT_EQ(ierr, 0);
  ASSERT_EQ(corners.size(), 1u);
  ASSERT_EQ(nodal.size(), 2u);
  EXPECT_EQ(nodal[0].name, "t_nodal");
  EXPECT_EQ(nodal[0].center, FieldCenter::Node);
  ASSERT_EQ(nodal[0].values.size(), 9u * m.num_owned);
  ASSERT_EQ(nodal[1].values.size(), 1u * m.num_owned);
  int checked = 0;
  for (int v = 0; v < m.num_owned; ++v) {
    // A square's corner has a patch of one or two triangles whose other vertices lie on the
    // boundary too: no fit reaches it (it gets its patch's mean), so it is not checked.
    if (corner_of_square(m.x[v])) continue;
    ++checked;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(nodal[0].values[9 * v + 3 * i + j],
                    linear(m.x[v], std::min(i, j) * 3 + std::max(i, j)), 1e-10)
            << "vertex " << m.global[v] << " at (" << m.x[v][0] << ", " << m.x[v][1] << ")";
    EXPECT_NEAR(nodal[1].values[v], linear(m.x[v], 7), 1e-10);
  }
  EXPECT_GT(checked, 0);
  // The corner values of every triangle: the same function at its vertices.
  for (std::size_t t = 0; t < m.tri.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (corner_of_square(m.x[m.tri[t][k]])) continue;
      EXPECT_NEAR(corners[0].values[(3 * t + k) * 9 + 4], linear(m.x[m.tri[t][k]], 4), 1e-10);
    }
}

TEST_P(RecoveryTest, ConstantFieldHasZeroErrorEstimate) {
  const std::string path = std::string(THINSHELL_SOURCE_DIR) + "/" + GetParam();
  LocalMesh m;
  ASSERT_EQ(
      load_local_mesh(PETSC_COMM_WORLD, path, MeshReadOptions{0.1}, PartitionMethod::Metis, m), 0);
  Field N{"membrane_force", FieldCenter::Cell, FieldType::Tensor, {}, false};
  Field M{"moment", FieldCenter::Cell, FieldType::Tensor, {}, false};
  for (std::size_t t = 0; t < m.tri.size(); ++t)
    for (int c = 0; c < 9; ++c) {
      N.values.push_back(c == 0 ? 2.0 : c == 4 ? -1.0 : 0.0);
      M.values.push_back(c == 1 || c == 3 ? 0.5 : c == 0 ? 1.0 : 0.0);
    }
  std::vector<CornerField> corners;
  std::vector<Field> nodal;
  ASSERT_EQ(recover_fields(m, {&N, &M}, 2, corners, nodal), 0);
  const Eigen::Matrix<double, 6, 6> C = kernels::section_compliance(
      kernels::isotropic_stiffness(1.0, 0.3, 0.1), kernels::Mat3::Zero(),
      kernels::isotropic_stiffness(1.0, 0.3, 1e-3 / 12));
  ErrorEstimate est;
  ASSERT_EQ(estimate_error(
                m, N, M, corners[0], corners[1],
                [&](int) -> const Eigen::Matrix<double, 6, 6> & { return C; }, est),
            0);
  EXPECT_LT(est.total, 1e-12 * est.norm);
  EXPECT_GT(est.norm, 0);
  for (double e : est.eta)
    EXPECT_LT(e, 1e-12 * est.norm);
}

INSTANTIATE_TEST_SUITE_P(Meshes, RecoveryTest,
                         ::testing::Values("meshes/square.geo", "meshes/disk.geo"),
                         [](const auto &info) {
                           return std::string(info.param).find("disk") != std::string::npos
                                      ? std::string("disk")
                                      : std::string("square");
                         });

// Two surface groups (meshes/stepped_strip.geo: a strip in two parts): a field that jumps at the
// groups' line is recovered on each side from that side's triangles only, so each triangle's
// corners on the line keep its own side's value.
TEST(RecoveryGroups, EachGroupKeepsItsOwnValueOnTheLine) {
  const std::string path = std::string(THINSHELL_SOURCE_DIR) + "/meshes/stepped_strip.geo";
  LocalMesh m;
  ASSERT_EQ(
      load_local_mesh(PETSC_COMM_WORLD, path, MeshReadOptions{0.1}, PartitionMethod::Metis, m), 0);
  Field f{"s", FieldCenter::Cell, FieldType::Scalar, {}, false};
  for (std::size_t t = 0; t < m.tri.size(); ++t)
    f.values.push_back(m.tri_surface[t] == 0 ? 1.0 : 5.0);
  std::vector<CornerField> corners;
  std::vector<Field> nodal;
  ASSERT_EQ(recover_fields(m, {&f}, 1, corners, nodal), 0);
  int sets = static_cast<int>(m.surface_sets.size());
  EXPECT_GE(sets, 2);
  for (std::size_t t = 0; t < m.tri.size(); ++t)
    for (int k = 0; k < 3; ++k)
      EXPECT_DOUBLE_EQ(corners[0].values[3 * t + k], f.values[t]);
}

} // namespace
} // namespace thinshell
