// The assembled Hessian against finite differences of the assembled residual, and the residual
// against finite differences of the energy, on a small curved shell with every energy term,
// support and load switched on; exact preallocation; symmetry. The Jacobian's assembly plan
// (recorded positions, off-rank rows sent by the assembler) against a straightforward reference
// assembly through MatSetValues, and its replay. Runs on 1 and 2 ranks.
#include "problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace thinshell;

namespace {

using thinshell::testing::build;
using thinshell::testing::Problem;

double edge_mid(const Problem &p, int e, int d) {
  return 0.5 * (p.mesh.x[p.mesh.edge_vertex[e][0]][d] + p.mesh.x[p.mesh.edge_vertex[e][1]][d]);
}

// A smooth random-looking displacement of size `amp`, identical on any number of ranks (a
// function of the rest position), with the constraints imposed at lambda.
void make_state(Problem &p, double amp, double lambda, Vec u) {
  PetscScalar *a;
  VecGetArray(u, &a);
  for (int v = 0; v < p.mesh.num_owned; ++v) {
    const auto &x = p.mesh.x[v];
    for (int d = 0; d < 3; ++d)
      a[3 * v + d] = amp * std::sin(1.3 * x[0] + 2.1 * x[1] + 0.7 * x[2] + 1.7 * d + 0.3);
  }
  // Edge rotations (edge unknowns only), after the owned vertices' dofs: a function of the
  // edge's midpoint (the same on any number of ranks up to the edge's orientation sign).
  for (int e = 0; e < p.mesh.num_owned_edges; ++e)
    a[3 * p.mesh.num_owned + e] = amp * std::sin(2.3 * edge_mid(p, e, 0) - 1.1 * edge_mid(p, e, 1) +
                                                 0.4 * edge_mid(p, e, 2) + 0.2);
  VecRestoreArray(u, &a);
  p.assembler.impose_constraints(u, lambda);
}

// Direction v: smooth, zero on constrained dofs when free_only.
void make_direction(Problem &p, bool free_only, Vec v) {
  PetscScalar *a;
  VecGetArray(v, &a);
  for (int k = 0; k < p.mesh.num_owned; ++k) {
    const auto &x = p.mesh.x[k];
    for (int d = 0; d < 3; ++d)
      a[3 * k + d] = std::cos(3.1 * x[0] - 1.7 * x[1] + 2.3 * x[2] + d);
  }
  for (int e = 0; e < p.mesh.num_owned_edges; ++e)
    a[3 * p.mesh.num_owned + e] =
        std::cos(1.9 * edge_mid(p, e, 0) + 2.7 * edge_mid(p, e, 1) - 0.8 * edge_mid(p, e, 2));
  if (free_only)
    for (int dof : p.model.constrained_dofs()) {
      const int nl3 = 3 * p.mesh.num_local();
      if (dof < 3 * p.mesh.num_owned)
        a[dof] = 0.0; // an owned vertex's dof
      else if (dof >= nl3 && dof - nl3 < p.mesh.num_owned_edges)
        a[3 * p.mesh.num_owned + (dof - nl3)] = 0.0; // an owned edge's rotation
    }
  VecRestoreArray(v, &a);
}

double rel_diff(Vec a, Vec b) {
  Vec d;
  PetscReal nd, nb;
  VecDuplicate(a, &d);
  VecWAXPY(d, -1.0, a, b);
  VecNorm(d, NORM_INFINITY, &nd);
  VecNorm(b, NORM_INFINITY, &nb);
  VecDestroy(&d);
  return nd / nb;
}

const std::string kMesh = "-mesh_file " THINSHELL_SOURCE_DIR "/meshes/cylinder_patch.geo ";
const std::string kAllTerms =
    kMesh +
    "-model_bending hinge -material_E 1e4 -material_nu 0.3 -material_thickness 0.05 "
    "-bc_clamped arc0 -bc_symmetry_x side0 -bc_displace arc1 -bc_displace_arc1 0.01,0.02,-0.03 "
    "-load_traction 0.1,0.2,-1 -load_force crown -load_force_crown 0,0,-1 "
    "-load_moment side1 -load_moment_side1 0.3 ";

// J v against (F(u + h v) - F(u - h v)) / 2h.
double jacobian_error(Problem &p, double lambda) {
  Vec u, v, up, um, Fp, Fm, Jv, fd;
  p.assembler.create_vector(&u);
  VecDuplicate(u, &v);
  VecDuplicate(u, &up);
  VecDuplicate(u, &um);
  VecDuplicate(u, &Fp);
  VecDuplicate(u, &Fm);
  VecDuplicate(u, &Jv);
  VecDuplicate(u, &fd);
  make_state(p, 0.05, lambda, u);
  make_direction(p, false, v);
  const double h = 1e-6;
  VecWAXPY(up, h, v, u);
  VecWAXPY(um, -h, v, u);
  p.assembler.residual(up, lambda, Fp);
  p.assembler.residual(um, lambda, Fm);
  VecWAXPY(fd, -1.0, Fm, Fp);
  VecScale(fd, 0.5 / h);
  Mat J = p.assembler.matrix();
  p.assembler.jacobian(u, lambda, J);
  MatMult(J, v, Jv);
  const double err = rel_diff(Jv, fd);
  for (Vec *w : {&u, &v, &up, &um, &Fp, &Fm, &Jv, &fd})
    VecDestroy(w);
  return err;
}

} // namespace

TEST(Jacobian, AllTermsShellsStVK) {
  Problem p;
  build(p, kAllTerms + "-load_pressure 5");
  EXPECT_FALSE(p.model.conservative());
  const double err = jacobian_error(p, 0.7);
  PetscPrintf(PETSC_COMM_WORLD, "    relative error of J v: %.2e\n", err);
  EXPECT_LT(err, 1e-6);
}

TEST(Jacobian, AllTermsWillmoreLinearMembrane) {
  Problem p;
  build(p, kAllTerms + "-load_pressure 5 -model_hinge_energy willmore -model_membrane linear");
  EXPECT_LT(jacobian_error(p, 0.4), 1e-6);
}

TEST(Jacobian, AllTermsCloth) {
  Problem p;
  build(p, kAllTerms + "-model_hinge_energy cloth");
  EXPECT_LT(jacobian_error(p, 1.0), 1e-6);
}

// The mid-edge models (triangle + flaps; morley: + one rotation per edge): clamped, free and
// symmetry edges (a mirrored flap), displaced supports, pressure.
const std::string kMidedgeSupports =
    kMesh +
    "-material_E 1e4 -material_nu 0.3 -material_thickness 0.05 "
    "-bc_clamped arc0 -bc_symmetry_x side0 -bc_displace arc1 -bc_displace_arc1 0.01,0.02,-0.03 "
    "-load_traction 0.1,0.2,-1 -load_force crown -load_force_crown 0,0,-1 ";
const std::string kMidedge = kMidedgeSupports + "-model_bending midedge ";
const std::string kMorley = kMidedgeSupports + "-model_bending morley ";

TEST(Jacobian, MidedgeBending) {
  Problem p;
  build(p, kMidedge + "-load_pressure 5");
  const double err = jacobian_error(p, 0.7);
  PetscPrintf(PETSC_COMM_WORLD, "    midedge: relative error of J v: %.2e\n", err);
  EXPECT_LT(err, 1e-6);
}

TEST(Jacobian, MorleyBending) {
  Problem p;
  build(p, kMorley + "-load_pressure 5");
  ASSERT_TRUE(p.mesh.has_edges());
  // Edge unknowns are in the layout: 3 per vertex plus 1 per edge.
  EXPECT_EQ(p.assembler.global_dofs(), 3 * p.mesh.global_vertices + p.mesh.global_edges);
  const double err = jacobian_error(p, 0.7);
  PetscPrintf(PETSC_COMM_WORLD, "    morley: relative error of J v: %.2e\n", err);
  EXPECT_LT(err, 1e-6);
}

// After a Jacobian: no mallocs, and every preallocated nonzero used (exact, not an upper bound).
void expect_exact_preallocation(const std::string &options) {
  Problem p;
  build(p, options);
  jacobian_error(p, 0.5);
  MatInfo info;
  MatGetInfo(p.assembler.matrix(), MAT_GLOBAL_SUM, &info);
  EXPECT_EQ(info.mallocs, 0.0);
  EXPECT_EQ(info.nz_unneeded, 0.0);
}

TEST(Jacobian, MorleyExactPreallocation) {
  expect_exact_preallocation(kMorley + "-load_pressure 5");
}

TEST(Jacobian, ExactPreallocationNoMallocs) {
  expect_exact_preallocation(kAllTerms + "-load_pressure 5");
}

TEST(Jacobian, SymmetricWhenConservative) {
  Problem p;
  build(p, kAllTerms);
  ASSERT_TRUE(p.model.conservative());
  Vec u;
  p.assembler.create_vector(&u);
  make_state(p, 0.05, 0.8, u);
  Mat J = p.assembler.matrix();
  p.assembler.jacobian(u, 0.8, J);
  PetscBool sym = PETSC_FALSE;
  MatIsSymmetric(J, 1e-9, &sym);
  EXPECT_TRUE(sym);
  VecDestroy(&u);
}

// Held boundary and a symmetry plane: the pressure has a potential.
const std::string kHeldPressure =
    kMesh + "-model_bending hinge -material_E 1e4 -material_nu 0.3 -material_thickness 0.05 "
            "-bc_clamped arc0,side1 -bc_pinned arc1 -bc_symmetry_x side0 -load_pressure 5 "
            "-load_traction 0.1,0.2,-1 ";

TEST(Jacobian, PressureWithPotential) {
  Problem p;
  build(p, kHeldPressure);
  EXPECT_TRUE(p.model.conservative());
  EXPECT_LT(jacobian_error(p, 0.9), 1e-6);
}

class GradientTest : public ::testing::TestWithParam<std::string> {};

// F . v against (E(u + h v) - E(u - h v)) / 2h, v zero on constrained dofs.
TEST_P(GradientTest, ResidualIsEnergyGradient) {
  Problem p;
  build(p, GetParam());
  ASSERT_TRUE(p.model.conservative());
  Vec u, v, up, um, F;
  p.assembler.create_vector(&u);
  VecDuplicate(u, &v);
  VecDuplicate(u, &up);
  VecDuplicate(u, &um);
  VecDuplicate(u, &F);
  const double lambda = 0.6;
  make_state(p, 0.05, lambda, u);
  make_direction(p, true, v);
  const double h = 1e-5;
  VecWAXPY(up, h, v, u);
  VecWAXPY(um, -h, v, u);
  double Ep, Em;
  p.assembler.energy(up, lambda, &Ep);
  p.assembler.energy(um, lambda, &Em);
  p.assembler.residual(u, lambda, F);
  PetscScalar Fv;
  VecDot(F, v, &Fv);
  const double fd = (Ep - Em) / (2 * h);
  EXPECT_NEAR(Fv, fd, 1e-6 * std::abs(fd));
  for (Vec *w : {&u, &v, &up, &um, &F})
    VecDestroy(w);
}

INSTANTIATE_TEST_SUITE_P(Cases, GradientTest,
                         ::testing::Values(kAllTerms, kHeldPressure, kMidedge, kMorley));

// ---------------------------------------------------------------------------------------------
// The assembly plan against a reference assembly.

// The straightforward assembly the plan must reproduce: every element Hessian through
// MatSetValues(ADD_VALUES) (rows of other ranks through PETSc's stash), the rows and columns of
// constrained dofs dropped (negative indices, which MatSetValues ignores), then the identity on
// the diagonal of the constrained owned dofs.
class ReferenceSink : public ElementSink {
public:
  ReferenceSink(const Assembler::NodeMap &nodes, const std::vector<char> &fixed, Mat R)
      : N_(nodes), fixed_(fixed), R_(R) {}
  void add(int n, const int *v, const double *H) override {
    std::vector<PetscInt> idx;
    for (int a = 0; a < n; ++a)
      for (int c = 0; c < N_.width(v[a]); ++c)
        idx.push_back(fixed_[N_.ldof(v[a]) + c] ? -1 : N_.gdof(v[a]) + c);
    const PetscInt m = static_cast<PetscInt>(idx.size());
    if (MatSetValues(R_, m, idx.data(), m, idx.data(), H, ADD_VALUES)) ok_ = false;
    ++calls_;
  }
  bool ok_ = true;
  long calls_ = 0;

private:
  const Assembler::NodeMap &N_;
  const std::vector<char> &fixed_;
  Mat R_;
};

// The reference Jacobian of p at u (a new matrix).
Mat reference_jacobian(Problem &p, Vec u, double lambda) {
  const Assembler::NodeMap &N = p.assembler.nodes();
  std::vector<char> fixed(p.model.num_local_dofs(), 0);
  for (int d : p.model.constrained_dofs())
    fixed[d] = 1;
  std::vector<double> local;
  EXPECT_EQ(p.assembler.local_values(u, lambda, local), 0);
  Mat R;
  MatCreateAIJ(PETSC_COMM_WORLD, N.owned_dofs(), N.owned_dofs(), PETSC_DETERMINE, PETSC_DETERMINE,
               200, nullptr, 200, nullptr, &R);
  MatSetOption(R, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE);
  ReferenceSink sink(N, fixed, R);
  p.model.evaluate(local.data(), lambda, nullptr, &sink);
  EXPECT_TRUE(sink.ok_);
  for (int d : p.model.constrained_dofs()) {
    const int n = d < 3 * N.nl ? d / 3 : N.nl + (d - 3 * N.nl);
    if (N.owned(n))
      MatSetValue(R, N.gdof(n) + (d - N.ldof(n)), N.gdof(n) + (d - N.ldof(n)), 1.0, ADD_VALUES);
  }
  MatAssemblyBegin(R, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(R, MAT_FINAL_ASSEMBLY);
  return R;
}

// |A - B| / |B| in the Frobenius norm (over all ranks).
double rel_matrix_diff(Mat A, Mat B) {
  Mat D;
  PetscReal nd, nb;
  MatDuplicate(B, MAT_COPY_VALUES, &D);
  MatAXPY(D, -1.0, A, DIFFERENT_NONZERO_PATTERN);
  MatNorm(D, NORM_FROBENIUS, &nd);
  MatNorm(B, NORM_FROBENIUS, &nb);
  MatDestroy(&D);
  return nd / nb;
}

// Clamped, pinned and symmetry supports with a prescribed displacement; the pressure is a
// follower load on the free side1 (no potential: an unsymmetric Jacobian) unless side1 is held.
const std::string kPlanSupports =
    kMesh + "-mesh_size 0.1 -material_E 1e4 -material_nu 0.3 -material_thickness 0.05 "
            "-bc_clamped arc0 -bc_pinned arc1 -bc_symmetry_x side0 "
            "-load_traction 0.1,0.2,-1 -load_pressure 5 ";

struct PlanCase {
  std::string name, options;
  bool conservative;
};

std::ostream &operator<<(std::ostream &os, const PlanCase &c) {
  return os << c.name;
}

class AssemblyPlanTest : public ::testing::TestWithParam<PlanCase> {};

TEST_P(AssemblyPlanTest, MatchesReferenceAssembly) {
  Problem p;
  build(p, GetParam().options);
  ASSERT_EQ(p.model.conservative(), GetParam().conservative);
  Vec u;
  p.assembler.create_vector(&u);
  make_state(p, 0.05, 0.7, u);
  Mat J = p.assembler.matrix();
  ASSERT_EQ(p.assembler.jacobian(u, 0.7, J), 0);
  Mat R = reference_jacobian(p, u, 0.7);
  const double err = rel_matrix_diff(J, R);
  PetscPrintf(PETSC_COMM_WORLD, "    %s: |J - J_ref| / |J_ref| = %.2e\n", GetParam().name.c_str(),
              err);
  EXPECT_LT(err, 1e-14);
  PetscBool assembled = PETSC_FALSE;
  MatAssembled(J, &assembled);
  EXPECT_TRUE(assembled);
  if (!GetParam().conservative) {
    PetscBool sym = PETSC_TRUE;
    MatIsSymmetric(R, 1e-10, &sym);
    EXPECT_FALSE(sym); // the case is really unsymmetric
  }
  MatDestroy(&R);
  VecDestroy(&u);
}

// The positions are recorded once: later Jacobians replay them, at any state, and give the same
// matrix as a first Jacobian would, to the last bit.
TEST_P(AssemblyPlanTest, ReplayIsStable) {
  Problem p;
  build(p, GetParam().options);
  Vec u, w;
  p.assembler.create_vector(&u);
  p.assembler.create_vector(&w);
  make_state(p, 0.05, 0.7, u);
  make_state(p, 0.02, 0.3, w);
  Mat J = p.assembler.matrix(), first;
  EXPECT_EQ(p.assembler.jacobian_recordings(), 0);
  ASSERT_EQ(p.assembler.jacobian(u, 0.7, J), 0);
  MatDuplicate(J, MAT_COPY_VALUES, &first);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(p.assembler.jacobian(w, 0.3, J), 0);
    ASSERT_EQ(p.assembler.jacobian(u, 0.7, J), 0);
    EXPECT_EQ(rel_matrix_diff(J, first), 0.0) << "replay " << k;
  }
  EXPECT_EQ(p.assembler.jacobian_recordings(), 1);
  Mat R = reference_jacobian(p, w, 0.3);
  ASSERT_EQ(p.assembler.jacobian(w, 0.3, J), 0);
  EXPECT_LT(rel_matrix_diff(J, R), 1e-14);
  MatInfo info;
  MatGetInfo(J, MAT_GLOBAL_SUM, &info);
  EXPECT_EQ(info.mallocs, 0.0);
  MatDestroy(&R);
  MatDestroy(&first);
  VecDestroy(&u);
  VecDestroy(&w);
}

INSTANTIATE_TEST_SUITE_P(
    Models, AssemblyPlanTest,
    ::testing::Values(
        PlanCase{"hinge_follower", kPlanSupports, false},
        PlanCase{"hinge_held", kPlanSupports + "-bc_clamped arc0,side1", true},
        PlanCase{"hinge_simple_partition", kPlanSupports + "-partition simple", false},
        PlanCase{"midedge_follower", kPlanSupports + "-model_bending midedge", false},
        PlanCase{"midedge_held", kPlanSupports + "-model_bending midedge -bc_clamped arc0,side1",
                 true},
        PlanCase{"morley_follower", kPlanSupports + "-model_bending morley", false},
        PlanCase{"morley_held", kPlanSupports + "-model_bending morley -bc_clamped arc0,side1",
                 true},
        PlanCase{"morley_simple_partition",
                 kPlanSupports + "-model_bending morley -partition simple", false}),
    [](const ::testing::TestParamInfo<PlanCase> &info) { return info.param.name; });

// When the model's sequence of element Hessians changes (here: the same model set up again
// without its pressure), the replay notices and records again, on every rank.
TEST(AssemblyPlan, RecordsAgainWhenTheElementsChange) {
  Problem p;
  build(p, kPlanSupports);
  Vec u;
  p.assembler.create_vector(&u);
  make_state(p, 0.05, 0.7, u);
  Mat J = p.assembler.matrix();
  ASSERT_EQ(p.assembler.jacobian(u, 0.7, J), 0);
  ASSERT_EQ(p.assembler.jacobian(u, 0.7, J), 0);
  EXPECT_EQ(p.assembler.jacobian_recordings(), 1);
  ASSERT_EQ(PetscOptionsClear(nullptr), 0);
  ASSERT_EQ(PetscOptionsInsertString(nullptr, (kPlanSupports + "-load_pressure 0").c_str()), 0);
  Case c2;
  ASSERT_EQ(read_case(PETSC_COMM_WORLD, "", 0, nullptr, bending_model_choices(), c2), 0);
  ASSERT_EQ(p.model.setup(c2, p.mesh), 0); // the same supports: the same constrained dofs
  ASSERT_EQ(p.assembler.jacobian(u, 0.7, J), 0);
  EXPECT_EQ(p.assembler.jacobian_recordings(), 2);
  Mat R = reference_jacobian(p, u, 0.7);
  EXPECT_LT(rel_matrix_diff(J, R), 1e-14);
  ASSERT_EQ(p.assembler.jacobian(u, 0.7, J), 0);
  EXPECT_EQ(p.assembler.jacobian_recordings(), 2);
  EXPECT_LT(rel_matrix_diff(J, R), 1e-14);
  MatDestroy(&R);
  VecDestroy(&u);
}
