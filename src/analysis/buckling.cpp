// Linear buckling: the prebuckling state of the case's loads (one linear solve about the rest
// state), the geometric stiffness of that state, and the N smallest positive load factors of
//   (K0 + lambda K1) phi = 0,
// K0 the tangent stiffness at rest, K1 = dK/dlambda along the linear prebuckling path
// u = lambda u0: the stress (geometric) stiffness of the prebuckling state, with the load
// stiffness of follower loads and the (small) initial-displacement terms that are linear in the
// load. K1 is the central difference (K(h u0, h) - K(-h u0, -h)) / 2h, exact for the membrane
// (its Hessian is quadratic in u) and accurate to O(h^2) for bending, h |u0| = 1e-6 of the
// mesh's size.
//
// The eigenproblem is solved by SLEPc as the symmetric-definite -K1 phi = mu K0 phi, mu =
// 1 / lambda, largest mu first: its operator K0^-1 (-K1) is the shift-and-invert of the
// buckling pencil at lambda = 0, with K0 factored once by MUMPS (Cholesky). -eps_* and -st_*
// options override every default. Modes are normalized to a largest vertex displacement of 1,
// their sign fixed by a projection that does not depend on the partition.
#include "thinshell/analysis/analysis.hpp"

#include "thinshell/io/json.hpp"
#include "thinshell/solver/linear_solver.hpp"

#include <slepceps.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace thinshell {

namespace {

class BucklingAnalysis : public Analysis {
public:
  ~BucklingAnalysis() override;
  PetscErrorCode prepare() override;
  PetscErrorCode run(ResultWriter *writer, SolveOutcome &out, const RestartReader *restart,
                     const StepCallback &on_step) override;

private:
  const char *name() const override { return "buckling"; }
  PetscErrorCode normalize(Vec phi) const;

  StepRecord pre_;
  std::vector<double> factors_;
  std::vector<Vec> modes_;
  int converged_ = 0;
  std::string eps_text_;
};

BucklingAnalysis::~BucklingAnalysis() {
  for (Vec &v : modes_)
    VecDestroy(&v);
}

// Largest vertex displacement 1; sign: a fixed smooth weight field of the rest position, the
// same on any number of ranks.
PetscErrorCode BucklingAnalysis::normalize(Vec phi) const {
  const LocalMesh &m = model_->mesh();
  MPI_Comm comm = m.comm;
  const PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(phi, &a));
  double big = 0, proj = 0;
  for (int v = 0; v < m.num_owned; ++v) {
    const double *p = &a[3 * v];
    big = std::max(big, std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
    const auto &x = m.x[v];
    const double w = 1.0 + 0.37 * x[0] + 0.21 * x[1] + 0.13 * x[2];
    proj += w * (p[0] + 0.7 * p[1] + 0.5 * p[2]);
  }
  PetscCall(VecRestoreArrayRead(phi, &a));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &big, 1, MPI_DOUBLE, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &proj, 1, MPI_DOUBLE, MPI_SUM, comm));
  if (big > 0) PetscCall(VecScale(phi, (proj < 0 ? -1.0 : 1.0) / big));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode BucklingAnalysis::prepare() {
  MPI_Comm comm = model_->mesh().comm;
  KSP k = ksp();
  Mat J = assembler_->matrix(), K0 = nullptr, K1 = nullptr;
  Vec q;
  PetscFunctionBeginUser;
  // Prebuckling: K0 u0 = q, the linear response to the loads at load factor 1.
  PetscCall(VecZeroEntries(u_));
  PetscCall(assembler_->impose_constraints(u_, 0.0));
  PetscCall(factor_tangent(u_, 0.0));
  PetscCall(VecDuplicate(u_, &q));
  PetscCall(assembler_->load_vector(u_, 0.0, q));
  PetscReal qnorm;
  PetscCall(VecNorm(q, NORM_2, &qnorm));
  PetscCheck(qnorm > 0, comm, PETSC_ERR_USER_INPUT,
             "-analysis buckling: the case has no load (the load vector is zero), so there is no "
             "prebuckling state; give the loads whose buckling load factors you want");
  PetscCall(KSPSolve(k, q, u_));
  KSPConvergedReason kr;
  PetscCall(KSPGetConvergedReason(k, &kr));
  PetscCheck(kr > 0, comm, PETSC_ERR_NOT_CONVERGED,
             "-analysis buckling: the prebuckling solve failed (%s); check that the loads are "
             "finite and of a sensible size and that the supports hold the structure",
             KSPConvergedReasons[kr]);
  // Its record: the linear model's residual and energy (-q.u0 / 2).
  {
    Vec r;
    PetscReal rn;
    PetscScalar qu;
    PetscCall(VecDuplicate(u_, &r));
    PetscCall(MatMult(J, u_, r));
    PetscCall(VecAXPY(r, -1.0, q));
    PetscCall(VecNorm(r, NORM_2, &rn));
    PetscCall(VecDot(q, u_, &qu));
    PetscCall(VecDestroy(&r));
    NewtonResult nr;
    nr.converged = true;
    nr.iterations = 1;
    nr.residual_norm = rn;
    // Its reactions are those of the linear model about the rest state.
    Vec rest;
    PetscCall(VecDuplicate(u_, &rest));
    PetscCall(VecZeroEntries(rest));
    PetscCall(record_step(u_, 1.0, nr, pre_, rest));
    PetscCall(VecDestroy(&rest));
    pre_.energy = -0.5 * PetscRealPart(qu);
    pre_.increment = 1.0;
    PetscCall(stability(u_, 0.0, false, pre_));
  }
  PetscCall(MatDuplicate(J, MAT_COPY_VALUES, &K0));
  // K1 by central differences along the prebuckling path.
  {
    const LocalMesh &m = model_->mesh();
    double ext = 0;
    for (const auto &x : m.x)
      for (int d = 0; d < 3; ++d)
        ext = std::max(ext, std::abs(x[d]));
    PetscReal umax;
    PetscCall(VecNorm(u_, NORM_INFINITY, &umax));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ext, 1, MPI_DOUBLE, MPI_MAX, comm));
    PetscCheck(umax > 0, comm, PETSC_ERR_USER_INPUT,
               "-analysis buckling: the loads cause no displacement (every loaded dof is held)");
    const double h = 1e-6 * std::max(ext, 1e-300) / umax;
    PetscCall(assembler_->path_jacobian_derivative(u_, h, &K1));
    PetscCall(MatScale(K1, -1.0)); // -K1, the operator A of -K1 phi = mu K0 phi
  }
  PetscCall(MatSetOption(K1, MAT_SYMMETRIC, PETSC_TRUE));
  PetscCall(MatSetOption(K0, MAT_SYMMETRIC, PETSC_TRUE));

  EPS eps;
  ST st;
  KSP sk;
  PC spc;
  const int nev = case_->buckling.modes;
  PetscCall(EPSCreate(comm, &eps));
  PetscCall(EPSSetOperators(eps, K1, K0));
  PetscCall(EPSSetProblemType(eps, EPS_GHEP));
  PetscCall(EPSSetWhichEigenpairs(eps, EPS_LARGEST_REAL));
  PetscCall(EPSSetDimensions(eps, nev, PETSC_DEFAULT, PETSC_DEFAULT));
  PetscCall(EPSSetTolerances(eps, 1e-10, PETSC_DEFAULT));
  PetscCall(EPSGetST(eps, &st));
  PetscCall(STSetType(st, STSHIFT));
  PetscCall(STGetKSP(st, &sk));
  PetscCall(KSPSetType(sk, KSPPREONLY));
  PetscCall(KSPGetPC(sk, &spc));
  PetscCall(PCSetType(spc, PCCHOLESKY));
  PetscCall(PCFactorSetMatSolverType(spc, MATSOLVERMUMPS));
  PetscCall(EPSSetFromOptions(eps));
  {
    MatSolverType solver = nullptr;
    PCType pctype;
    const char *prefix;
    PetscCall(PCGetType(spc, &pctype));
    if (std::strcmp(pctype, PCCHOLESKY) == 0 || std::strcmp(pctype, PCLU) == 0)
      PetscCall(PCFactorGetMatSolverType(spc, &solver));
    PetscCall(PCGetOptionsPrefix(spc, &prefix));
    if (solver && std::strcmp(solver, MATSOLVERMUMPS) == 0)
      PetscCall(default_mumps_workspace(case_->petsc, prefix));
  }
  PetscCall(EPSSolve(eps));
  if (options_check_) PetscCall(options_check_(false));
  PetscInt nconv;
  PetscCall(EPSGetConverged(eps, &nconv));
  converged_ = static_cast<int>(nconv);
  struct Pair {
    double lambda;
    PetscInt index;
  };
  std::vector<Pair> positive;
  double least_negative = 0;
  for (PetscInt i = 0; i < nconv; ++i) {
    PetscScalar kr_, ki_;
    PetscCall(EPSGetEigenvalue(eps, i, &kr_, &ki_));
    const double mu = PetscRealPart(kr_);
    if (mu > 0)
      positive.push_back({1.0 / mu, i});
    else if (mu < 0 && (least_negative == 0 || 1.0 / mu > least_negative))
      least_negative = 1.0 / mu;
  }
  if (positive.empty()) {
    // The largest mu sit in the cluster at 0 when there is no compressive state: look at the
    // other end of the spectrum, which says whether the reversed loads would buckle it.
    PetscCall(EPSSetWhichEigenpairs(eps, EPS_SMALLEST_REAL));
    PetscCall(EPSSetDimensions(eps, 1, PETSC_DEFAULT, PETSC_DEFAULT));
    PetscCall(EPSSolve(eps));
    PetscInt n2;
    PetscCall(EPSGetConverged(eps, &n2));
    for (PetscInt i = 0; i < n2; ++i) {
      PetscScalar kr_, ki_;
      PetscCall(EPSGetEigenvalue(eps, i, &kr_, &ki_));
      const double mu = PetscRealPart(kr_);
      if (mu < 0 && (least_negative == 0 || 1.0 / mu > least_negative)) least_negative = 1.0 / mu;
    }
    nconv += n2;
  }
  std::sort(positive.begin(), positive.end(),
            [](const Pair &a, const Pair &b) { return a.lambda < b.lambda; });
  if (positive.size() > static_cast<std::size_t>(nev)) positive.resize(nev);
  {
    std::ostringstream why;
    if (least_negative != 0)
      why << "every load factor found is negative (the smallest in magnitude " << least_negative
          << "): the loads put nothing in compression; reversed, they would buckle it at "
          << -least_negative << " times the load";
    else
      why << "SLEPc converged no eigenvalue (" << nev
          << " requested); try more iterations or a larger subspace (-eps_max_it, -eps_ncv)";
    PetscCheck(!positive.empty(), comm, PETSC_ERR_USER_INPUT,
               "-analysis buckling: no positive buckling load factor: %s", why.str().c_str());
  }
  for (const Pair &p : positive) {
    Vec phi;
    PetscCall(VecDuplicate(u_, &phi));
    PetscCall(EPSGetEigenvector(eps, p.index, phi, nullptr));
    PetscCall(normalize(phi));
    modes_.push_back(phi);
    factors_.push_back(p.lambda);
  }
  {
    EPSType type;
    STType sttype;
    PetscCall(EPSGetType(eps, &type));
    PetscCall(STGetType(st, &sttype));
    eps_text_ = std::string("SLEPc ") + type + ", ST " + sttype +
                " (K0 factored), -K1 phi = mu K0 phi, mu = 1/lambda";
  }
  PetscCall(EPSDestroy(&eps));
  PetscCall(MatDestroy(&K0));
  PetscCall(MatDestroy(&K1));
  PetscCall(VecDestroy(&q));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode BucklingAnalysis::run(ResultWriter *writer, SolveOutcome &out,
                                     const RestartReader *restart, const StepCallback &on_step) {
  MPI_Comm comm = model_->mesh().comm;
  // The solve time of run(): writing the prebuckling state and the modes. The driver adds the
  // time of prepare(), which did the computation (before the output folder opened, so that a
  // case without compression is an error that writes nothing).
  const double t_start = MPI_Wtime();
  PetscFunctionBeginUser;
  out = SolveOutcome();
  PetscCheck(!restart, comm, PETSC_ERR_USER_INPUT,
             "-restart is for static runs; -analysis buckling has nothing to continue");
  PetscCall(PetscPrintf(comm,
                        "prebuckling state: load factor 1, linear solve, |F| %.3e, energy %.10g\n",
                        pre_.residual_norm, pre_.energy));
  PetscCall(save_step(pre_, u_, writer, out, {}));
  if (writer) PetscCall(writer->write_modes(factors_, modes_));
  std::string list;
  for (std::size_t i = 0; i < factors_.size(); ++i) {
    PetscCall(PetscPrintf(comm, "buckling mode %zu: load factor %.8g\n", i + 1, factors_[i]));
  }
  if (static_cast<int>(factors_.size()) < case_->buckling.modes)
    PetscCall(PetscPrintf(comm,
                          "buckling: %zu positive load factor(s) of the %d requested (%d "
                          "eigenvalue(s) converged)\n",
                          factors_.size(), case_->buckling.modes, converged_));
  out.sections.emplace_back(
      "buckling", json::object({{"load_factors", json::numbers(factors_)},
                                {"converged", json::integer(converged_)},
                                {"requested", json::integer(case_->buckling.modes)},
                                {"modes_written",
                                 json::integer(static_cast<long long>(writer ? modes_.size() : 0))},
                                {"eigensolver", json::string(eps_text_)}}));
  out.converged = true;
  out.solve_seconds = MPI_Wtime() - t_start;
  if (on_step) PetscCall(on_step(out));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

std::unique_ptr<Analysis> make_buckling() {
  return std::make_unique<BucklingAnalysis>();
}

} // namespace thinshell
