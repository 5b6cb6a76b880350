// The near null space that the iterative path hands to algebraic multigrid (src/assembly/
// near_null_space.cpp): on a free, unloaded curved shell every one of the six rigid-body modes
// is a zero-energy mode of the tangent stiffness at rest, K m = 0 up to round-off, for every
// bending model (the morley edge rotations are 0 in every mode); and the modes are orthonormal
// and span six dimensions. Both checks fail if a mode is wrong (a sign, a missing component, a
// wrong centroid, a nonzero edge entry), since each of those gives K m of the order of |K| |m|.
// Runs on 1 and 2 ranks.
#include "problem.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace thinshell;

namespace {

using thinshell::testing::build;
using thinshell::testing::Problem;

class NearNullSpace : public ::testing::TestWithParam<const char *> {};

TEST_P(NearNullSpace, RigidBodyModesAreZeroEnergyModesOfAFreeShell) {
  Problem p;
  // A cylindrical patch (curved, so that rotations couple bending and membrane), no support, no
  // load, a thickness at which bending and membrane stiffness are both significant.
  build(p, std::string("-mesh_file " THINSHELL_SOURCE_DIR "/meshes/cylinder_patch.geo "
                       "-material_E 1e4 -material_nu 0.3 -material_thickness 0.05 "
                       "-model_bending ") +
               GetParam());
  ASSERT_TRUE(p.model.constrained_dofs().empty());
  Vec u, Km;
  ASSERT_EQ(p.assembler.create_vector(&u), 0);
  VecDuplicate(u, &Km);
  VecSet(u, 0.0);
  Mat K = p.assembler.matrix();
  ASSERT_EQ(p.assembler.jacobian(u, 0.0, K), 0);
  PetscReal normK;
  MatNorm(K, NORM_INFINITY, &normK);
  ASSERT_GT(normK, 0.0);

  std::vector<Vec> modes;
  ASSERT_EQ(p.assembler.rigid_body_modes(modes), 0);
  ASSERT_EQ(modes.size(), 6u);
  for (size_t k = 0; k < modes.size(); ++k) {
    PetscReal nm, nKm;
    VecNorm(modes[k], NORM_INFINITY, &nm);
    MatMult(K, modes[k], Km);
    VecNorm(Km, NORM_INFINITY, &nKm);
    EXPECT_LT(nKm, 1e-10 * normK * nm) << "mode " << k;
    for (size_t j = 0; j <= k; ++j) {
      PetscScalar d;
      VecDot(modes[k], modes[j], &d);
      EXPECT_NEAR(d, j == k ? 1.0 : 0.0, 1e-12) << "modes " << k << ", " << j;
    }
  }
  // The matrix the iterative path builds carries them.
  ASSERT_EQ(p.assembler.attach_near_null_space(), 0);
  MatNullSpace nsp = nullptr;
  MatGetNearNullSpace(K, &nsp);
  ASSERT_NE(nsp, nullptr);
  PetscBool has_const;
  PetscInt n;
  const Vec *vecs;
  MatNullSpaceGetVecs(nsp, &has_const, &n, &vecs);
  EXPECT_EQ(n, 6);

  // A displacement that is not rigid (a bending of the patch) is not in the null space: the
  // check above can fail.
  PetscScalar *a;
  VecGetArray(u, &a);
  for (int v = 0; v < p.mesh.num_owned; ++v)
    a[3 * v + 2] = p.mesh.x[v][0] * p.mesh.x[v][0];
  VecRestoreArray(u, &a);
  PetscReal nu, nKu;
  VecNorm(u, NORM_INFINITY, &nu);
  MatMult(K, u, Km);
  VecNorm(Km, NORM_INFINITY, &nKu);
  EXPECT_GT(nKu, 1e-6 * normK * nu);

  for (Vec &m : modes)
    VecDestroy(&m);
  VecDestroy(&u);
  VecDestroy(&Km);
}

INSTANTIATE_TEST_SUITE_P(Models, NearNullSpace, ::testing::Values("hinge", "midedge", "morley"));

} // namespace
