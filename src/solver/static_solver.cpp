#include "thinshell/solver/static_solver.hpp"

#include <cmath>
#include <sstream>

namespace thinshell {

StaticSolver::~StaticSolver() {
  SNESDestroy(&snes_);
  VecDestroy(&u_);
  VecDestroy(&r_);
}

PetscErrorCode StaticSolver::form_function(SNES, Vec u, Vec F, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  PetscFunctionBeginUser;
  PetscCall(s->assembler_->residual(u, s->lambda_, F));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::form_jacobian(SNES, Vec u, Mat J, Mat P, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  PetscFunctionBeginUser;
  PetscCall(s->assembler_->jacobian(u, s->lambda_, P));
  if (J != P) {
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::form_objective(SNES, Vec u, PetscReal *E, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  double e;
  PetscFunctionBeginUser;
  PetscCall(s->assembler_->energy(u, s->lambda_, &e));
  *E = e;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Backtracking on the total potential energy (Armijo, quadratic interpolation), for loads with a
// potential. Close to the solution the energy decrease of a Newton step (about |F|^2) falls below
// the round-off of the energy itself; there the step is judged by the residual norm instead, so
// that Newton's last, quadratic steps are not refused (PETSc's bt then reports a failed line
// search at |F| ~ 1e-8 on large-rotation cases).
PetscErrorCode StaticSolver::energy_line_search(SNESLineSearch ls, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  SNES snes;
  Vec X, F, Y, W, G;
  PetscReal fnorm, gnorm = 0;
  PetscScalar FY;
  PetscFunctionBeginUser;
  PetscCall(SNESLineSearchGetSNES(ls, &snes));
  PetscCall(SNESLineSearchGetVecs(ls, &X, &F, &Y, &W, &G));
  PetscCall(SNESLineSearchGetNorms(ls, nullptr, &fnorm, nullptr));
  double E0, E1;
  PetscCall(s->assembler_->energy(X, s->lambda_, &E0));
  PetscCall(VecDot(F, Y, &FY));
  const double slope = -PetscRealPart(FY); // dE/dt along X - t Y at t = 0
  const double eps = PETSC_MACHINE_EPSILON;
  double t = 1.0;
  bool accepted = false, have_g = false;
  for (int it = 0; it < 30 && !accepted; ++it) {
    PetscCall(VecWAXPY(W, -t, Y, X));
    PetscCall(s->assembler_->energy(W, s->lambda_, &E1));
    if (std::isfinite(E1)) {
      const double noise = 1e3 * eps * std::max(std::abs(E0), std::abs(E1));
      if (E1 <= E0 + 1e-4 * t * std::min(slope, 0.0) && E1 - E0 < -noise) {
        accepted = true;
      } else if (std::abs(E1 - E0) <= noise) {
        // The energy cannot tell: accept if the residual drops.
        PetscCall(SNESComputeFunction(snes, W, G));
        PetscCall(VecNorm(G, NORM_2, &gnorm));
        have_g = true;
        accepted = std::isfinite(gnorm) && gnorm < fnorm;
      }
    }
    if (accepted) break;
    // Quadratic model E(t) = E0 + slope t + c t^2 through E1, clamped to [0.1 t, 0.5 t].
    double tn = 0.5 * t;
    if (std::isfinite(E1) && slope < 0) {
      const double denom = 2.0 * (E1 - E0 - slope * t);
      if (denom > 0) tn = std::min(0.5 * t, std::max(0.1 * t, -slope * t * t / denom));
    }
    t = tn;
    have_g = false;
    if (t < 1e-10) break;
  }
  if (!accepted) {
    PetscCall(SNESLineSearchSetReason(ls, SNES_LINESEARCH_FAILED_REDUCT));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(VecCopy(W, X));
  if (have_g) PetscCall(VecCopy(G, F));
  else PetscCall(SNESComputeFunction(snes, X, F));
  PetscCall(SNESLineSearchSetLambda(ls, t));
  PetscCall(SNESLineSearchComputeNorms(ls));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::setup(const Case &c, Model &model, Assembler &assembler) {
  KSP ksp;
  PC pc;
  SNESLineSearch ls;
  PetscFunctionBeginUser;
  case_ = &c;
  model_ = &model;
  assembler_ = &assembler;
  MPI_Comm comm = model.mesh().comm;
  PetscCall(assembler.create_vector(&u_));
  PetscCall(assembler.create_vector(&r_));
  PetscCall(SNESCreate(comm, &snes_));
  PetscCall(SNESSetType(snes_, c.model.linear ? SNESKSPONLY : SNESNEWTONLS));
  PetscCall(SNESSetFunction(snes_, r_, form_function, this));
  PetscCall(SNESSetJacobian(snes_, assembler.matrix(), assembler.matrix(), form_jacobian, this));
  if (model.conservative()) PetscCall(SNESSetObjective(snes_, form_objective, this));
  // Defaults. The residual's round-off floor on thin plates is set by the membrane forces
  // (about eps E t |grad u|); rtol 1e-9 sits above it down to t/a = 1e-5, and stol ends the
  // iteration once Newton's update is negligible against the displacement.
  PetscCall(SNESSetTolerances(snes_, 1e-50, 1e-9, 1e-10, 50, 10000));
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscCall(SNESSetFromOptions(snes_));
  // With a potential, backtracking on the energy; the residual norm is a poor merit function on
  // thin shells (membrane forces dwarf bending forces), so without one take full Newton steps
  // and rely on load-step cutbacks. Set after SNESSetFromOptions (which installs its own
  // default), unless the user chose one with -snes_linesearch_type.
  PetscBool user_ls;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, "-snes_linesearch_type", &user_ls));
  PetscCall(SNESGetLineSearch(snes_, &ls));
  if (!user_ls && model.conservative()) {
    PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHSHELL));
    PetscCall(SNESLineSearchShellSetUserFunc(ls, energy_line_search, this));
  } else if (!user_ls) {
    PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHBASIC));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::record_step(double lambda, int iterations, bool converged,
                                         StepRecord &rec) {
  PetscFunctionBeginUser;
  rec = StepRecord();
  rec.load_factor = lambda;
  rec.newton_iterations = iterations;
  rec.converged = converged;
  double e;
  PetscCall(assembler_->energy(u_, lambda, &e));
  rec.energy = model_->conservative() ? e : std::nan("");
  std::vector<double> local;
  PetscCall(assembler_->local_values(u_, lambda, local));
  for (const auto &p : case_->output.probes) {
    ProbeResult pr{p.name, p.point, {0, 0, 0}};
    double dist;
    PetscCall(probe_displacement(model_->mesh(), local.data(), p.point, pr.displacement, &dist));
    pr.distance = dist;
    rec.probes.push_back(pr);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::solve(ResultWriter *writer, SolveOutcome &out) {
  MPI_Comm comm = model_->mesh().comm;
  Vec u_prev;
  PetscFunctionBeginUser;
  out = SolveOutcome();
  PetscCall(VecDuplicate(u_, &u_prev));
  const int nsteps = case_->steps.steps;
  double done = 0.0;
  bool first_solve = true;
  for (int k = 1; k <= nsteps; ++k) {
    const double target = static_cast<double>(k) / nsteps;
    double inc = target - done;
    int cutbacks = 0;
    while (done < target - 1e-14) {
      const double lam = std::min(target, done + inc);
      lambda_ = lam;
      PetscCall(VecCopy(u_, u_prev));
      PetscCall(assembler_->impose_constraints(u_, lam));
      const double t0 = MPI_Wtime();
      PetscCall(SNESSolve(snes_, nullptr, u_));
      out.solve_seconds += MPI_Wtime() - t0;
      // A misspelled PETSc option is an error, found once every option has been read.
      if (first_solve) PetscCall(check_unused_options(comm, true));
      first_solve = false;
      SNESConvergedReason reason;
      PetscInt its;
      PetscReal fnorm;
      PetscCall(SNESGetConvergedReason(snes_, &reason));
      PetscCall(SNESGetIterationNumber(snes_, &its));
      PetscCall(SNESGetFunctionNorm(snes_, &fnorm));
      const bool ok = reason > 0 && std::isfinite(fnorm);
      if (ok) {
        std::vector<double> local;
        PetscCall(assembler_->local_values(u_, lam, local));
        model_->accept(local.data());
        StepRecord rec;
        PetscCall(record_step(lam, static_cast<int>(its), true, rec));
        PetscCall(PetscPrintf(comm,
                              "step %d/%d  load factor %-10.6g  converged (%s) in %d Newton "
                              "iteration(s), |F| %.3e, energy %.10g\n",
                              k, nsteps, lam, SNESConvergedReasons[reason], static_cast<int>(its),
                              static_cast<double>(fnorm), rec.energy));
        out.steps.push_back(rec);
        if (writer) PetscCall(writer->write_step(rec, u_));
        done = lam;
        continue;
      }
      PetscCall(VecCopy(u_prev, u_));
      PetscCall(PetscPrintf(comm,
                            "step %d/%d  load factor %-10.6g  FAILED (%s) after %d Newton "
                            "iteration(s), |F| %.3e\n",
                            k, nsteps, lam, SNESConvergedReasons[reason], static_cast<int>(its),
                            static_cast<double>(fnorm)));
      if (cutbacks >= case_->steps.max_cutbacks) {
        std::ostringstream msg;
        msg << "Newton failed (" << SNESConvergedReasons[reason] << ") at load factor " << lam
            << " after " << cutbacks << " cutback(s) from load factor " << done
            << "; try more load steps (-load_steps), more cutbacks (-load_max_cutbacks), another "
               "line search (-snes_linesearch_type l2 or cp) or more iterations (-snes_max_it)";
        out.message = msg.str();
        StepRecord rec;
        rec.load_factor = lam;
        rec.newton_iterations = static_cast<int>(its);
        rec.converged = false;
        rec.energy = std::nan("");
        out.steps.push_back(rec);
        out.converged = false;
        PetscCall(VecDestroy(&u_prev));
        PetscFunctionReturn(PETSC_SUCCESS);
      }
      ++cutbacks;
      inc *= 0.5;
      PetscCall(PetscPrintf(comm, "  cutback %d: load increment halved to %g\n", cutbacks, inc));
    }
  }
  out.converged = true;
  PetscCall(VecDestroy(&u_prev));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
