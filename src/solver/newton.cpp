#include "thinshell/solver/newton.hpp"

#include "thinshell/solver/interrupt.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

namespace thinshell {

Newton::~Newton() {
  SNESDestroy(&snes_);
  VecDestroy(&r_);
  VecDestroy(&work_);
  VecDestroy(&u0_);
  VecDestroy(&f0_);
}

KSP Newton::ksp() const {
  KSP k = nullptr;
  SNESGetKSP(snes_, &k);
  return k;
}

PetscErrorCode Newton::form_function(SNES, Vec u, Vec F, void *ctx) {
  auto *s = static_cast<Newton *>(ctx);
  PetscFunctionBeginUser;
  try {
    PetscCall(s->assembler_->residual(u, s->lambda_, F));
  } catch (const std::bad_alloc &) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "out of memory in the residual");
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Newton::form_jacobian(SNES, Vec u, Mat J, Mat P, void *ctx) {
  auto *s = static_cast<Newton *>(ctx);
  PetscFunctionBeginUser;
  try {
    // J is the assembler's matrix, or (-snes_mf_operator) a matrix-free operator with P ours.
    PetscCall(s->assembler_->jacobian(u, s->lambda_, J == s->assembler_->matrix() ? J : P));
  } catch (const std::bad_alloc &) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "out of memory in the Jacobian");
  }
  if (J != s->assembler_->matrix()) {
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Newton::form_objective(SNES, Vec u, PetscReal *E, void *ctx) {
  auto *s = static_cast<Newton *>(ctx);
  double e;
  PetscFunctionBeginUser;
  PetscCall(s->assembler_->energy(u, s->lambda_, &e));
  *E = e;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The stopping test (see Newton::solve), and a signal (SIGINT, SIGTERM) abandons the solve. The
// signal check is collective, so that every rank stops at the same iteration.
PetscErrorCode Newton::converged_test(SNES snes, PetscInt it, PetscReal xnorm, PetscReal snorm,
                                      PetscReal fnorm, SNESConvergedReason *reason, void *ctx) {
  auto *s = static_cast<Newton *>(ctx);
  int sig = 0;
  PetscFunctionBeginUser;
  *reason = SNES_CONVERGED_ITERATING;
  if (it == 0 && s->f_ref_ <= 0) s->f_ref_ = fnorm;
  const double ref = s->f_ref_;
  // The linear residual of the solve that gave this iterate (-1: not known), and whether its
  // update was taken in full.
  const double rlin = it > 0 ? s->linear_.last_residual() : -1;
  bool full_step = false;
  if (it > 0) {
    SNESLineSearch ls;
    PetscReal step;
    PetscCall(SNESGetLineSearch(snes, &ls));
    PetscCall(SNESLineSearchGetLambda(ls, &step));
    full_step = step == 1.0;
  }
  s->linear_.set_newton_target(std::max(s->atol_, s->rtol_ * ref));
  // A full Newton update leaves F(u + s) = r + N + e: r the linear solve's residual, N the
  // nonlinear remainder (quadratic in s: at most the previous update's, |F| + r at the previous
  // iterate, times the square of the updates' ratio), e the round-off of F. A residual ten times
  // what r and N can be is e: the round-off floor (known where the linear residual is: the
  // Eisenstat-Walker paths).
  bool unexplained = false;
  if (it >= 2 && rlin >= 0 && s->rlin_prev_ >= 0 && full_step && snorm < s->snorm_prev_) {
    const double ratio = snorm / s->snorm_prev_;
    unexplained = fnorm > 10 * (rlin + (s->fnorm_prev_ + s->rlin_prev_) * ratio * ratio);
  }
  PetscInt nfuncs, max_funcs;
  PetscCall(SNESGetNumberFunctionEvals(snes, &nfuncs));
  PetscCall(SNESGetTolerances(snes, nullptr, nullptr, nullptr, nullptr, &max_funcs));
  if (!std::isfinite(static_cast<double>(fnorm))) {
    *reason = SNES_DIVERGED_FNORM_NAN;
  } else if (fnorm <= s->atol_) {
    *reason = SNES_CONVERGED_FNORM_ABS;
  } else if (fnorm <= s->rtol_ * ref) {
    *reason = SNES_CONVERGED_FNORM_RELATIVE;
  } else if (unexplained && fnorm <= std::sqrt(s->rtol_) * ref) {
    // Far below the step's first residual and unexplained (above): the round-off floor, reached
    // now rather than found by two more iterations that no longer halve it.
    s->roundoff_ = true;
    *reason = SNES_CONVERGED_SNORM_RELATIVE;
  } else if (it >= 2 && fnorm <= std::sqrt(s->rtol_) * ref && fnorm > 0.5 * s->fnorm_prev_) {
    // Far below the step's first residual and no longer falling quadratically: after a linear
    // solve that leaves far less than this residual, the residual's round-off floor (set by the
    // membrane forces on thin shells) is reached; after a loose (Eisenstat-Walker) solve, which
    // converges only linearly, the next solve is accurate enough (LinearSolver::floor_test_rtol)
    // to decide.
    if (s->linear_.last_solve_accurate(fnorm)) {
      s->roundoff_ = true;
      *reason = SNES_CONVERGED_SNORM_RELATIVE;
    } else {
      s->linear_.tight_next();
    }
  } else if (it > 0 && snorm <= s->stol_ * xnorm) {
    // A negligible update: converged if the residual has dropped well below the step's first
    // residual (its round-off floor), a failure otherwise (the iterate is not an equilibrium).
    if (fnorm <= std::sqrt(s->rtol_) * ref) {
      *reason = SNES_CONVERGED_SNORM_RELATIVE;
    } else {
      s->stagnated_ = true;
      *reason = SNES_DIVERGED_LINE_SEARCH;
    }
  } else if (it >= s->max_it_) {
    *reason = SNES_DIVERGED_MAX_IT;
  } else if (max_funcs >= 0 && nfuncs >= max_funcs) {
    *reason = SNES_DIVERGED_FUNCTION_COUNT;
  }
  s->fnorm_prev_ = fnorm;
  s->snorm_prev_ = snorm;
  s->rlin_prev_ = rlin;
  PetscCall(interrupt_requested(PetscObjectComm(reinterpret_cast<PetscObject>(snes)), &sig));
  if (sig && *reason <= 0) {
    s->abandoned_ = true;
    *reason = SNES_DIVERGED_FUNCTION_COUNT; // any divergence: the state is not accepted
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Backtracking on the total potential energy (Armijo, quadratic interpolation), for loads with a
// potential. Close to the solution the energy decrease of a Newton step (about |F|^2) falls below
// the round-off of the energy itself; there the step is judged by the residual norm instead, so
// that Newton's last, quadratic steps are not refused (PETSc's bt then reports a failed line
// search at |F| ~ 1e-8 on large-rotation cases).
PetscErrorCode Newton::energy_line_search(SNESLineSearch ls, void *ctx) {
  auto *s = static_cast<Newton *>(ctx);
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
  if (have_g)
    PetscCall(VecCopy(G, F));
  else
    PetscCall(SNESComputeFunction(snes, X, F));
  PetscCall(SNESLineSearchSetLambda(ls, t));
  PetscCall(SNESLineSearchComputeNorms(ls));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Newton::setup(const Case &c, Model &model, Assembler &assembler,
                             const SolverScene &scene) {
  SNESLineSearch ls;
  PetscFunctionBeginUser;
  case_ = &c;
  model_ = &model;
  assembler_ = &assembler;
  MPI_Comm comm = model.mesh().comm;
  PetscCall(assembler.create_vector(&r_));
  PetscCall(assembler.create_vector(&work_));
  PetscCall(SNESCreate(comm, &snes_));
  PetscCall(SNESSetType(snes_, c.model.linear ? SNESKSPONLY : SNESNEWTONLS));
  PetscCall(SNESSetFunction(snes_, r_, form_function, this));
  PetscCall(SNESSetJacobian(snes_, assembler.matrix(), assembler.matrix(), form_jacobian, this));
  if (model.conservative()) PetscCall(SNESSetObjective(snes_, form_objective, this));
  PetscCall(SNESSetTolerances(snes_, kAtol, kRtol, kStol, kMaxIt, kMaxFuncs));
  PetscCall(linear_.set_defaults(ksp(), c, assembler, model.conservative(), scene));
  if (linear_.needs_subdomain_matrix()) {
    PetscCall(assembler.setup_subdomain_matrix());
    PetscCall(SNESSetJacobian(snes_, assembler.matrix(), assembler.subdomain_matrix(),
                              form_jacobian, this));
  }
  // Krylov tolerances tied to Newton's on the iterative path (Eisenstat-Walker); a linear solve
  // that ends early (a reused factorization, a loose Krylov tolerance) still gives a usable
  // update: Newton's own test decides what is converged.
  if (linear_.path() != "direct" && !c.model.linear && c.solver.path != SolverPath::Direct) {
    PC pc;
    PCType pctype;
    PetscCall(KSPGetPC(ksp(), &pc));
    PetscCall(PCGetType(pc, &pctype));
    // PETSc's tolerances (the first solve to 0.3, none tighter than 0.9 required) take large
    // rotations 4 times as many Newton iterations and cut steps back (the roll-up: 50 Newton
    // iterations without convergence in its first step); capped at 1e-2 they converge like
    // exact Newton, in 1-1.3 times its iterations and 0.6-0.85 times its solve time (the roll-up,
    // the cantilever, iterative and bddc). -snes_ksp_ew_* options override.
    if (linear_.split() ||
        (pctype && (std::strcmp(pctype, PCHYPRE) == 0 || std::strcmp(pctype, PCBDDC) == 0 ||
                    std::strcmp(pctype, PCFIELDSPLIT) == 0))) {
      PetscCall(SNESKSPSetUseEW(snes_, PETSC_TRUE));
      PetscCall(SNESKSPSetParametersEW(snes_, PETSC_DEFAULT, 1e-2, 1e-2, PETSC_DEFAULT,
                                       PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
    }
  }
  PetscCall(SNESSetMaxLinearSolveFailures(snes_, 1000));
  PetscCall(SNESSetFromOptions(snes_));
  PetscCall(linear_.finish(ksp(), assembler));
  PetscReal atol, rtol, stol;
  PetscInt maxit;
  PetscCall(SNESGetTolerances(snes_, &atol, &rtol, &stol, &maxit, nullptr));
  atol_ = atol;
  rtol_ = rtol;
  stol_ = stol;
  max_it_ = static_cast<int>(maxit);
  // With a potential, backtracking on the energy; the residual norm is a poor merit function on
  // thin shells (membrane forces dwarf bending forces), so without one take full Newton steps
  // and rely on load-step cutbacks. Set after SNESSetFromOptions (which installs its own
  // default), unless the user chose one with -snes_linesearch_type.
  const bool user_ls = c.petsc.given("-snes_linesearch_type");
  PetscCall(SNESGetLineSearch(snes_, &ls));
  if (!user_ls && model.conservative()) {
    PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHSHELL));
    PetscCall(SNESLineSearchShellSetUserFunc(ls, energy_line_search, this));
  } else if (!user_ls) {
    PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHBASIC));
  }
  PetscCall(SNESSetConvergenceTest(snes_, converged_test, this, nullptr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Newton::residual_norm(Vec u, double lambda, double *norm) {
  PetscReal n;
  PetscFunctionBeginUser;
  PetscCall(VecCopy(u, work_));
  PetscCall(assembler_->impose_constraints(work_, lambda));
  PetscCall(assembler_->residual(work_, lambda, r_));
  PetscCall(VecNorm(r_, NORM_2, &n));
  *norm = n;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Newton::energy(Vec u, double lambda, double *E) {
  PetscFunctionBeginUser;
  if (!case_->model.linear || !u0_) {
    PetscCall(assembler_->energy(u, lambda, E));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // E0 + F0.d + d.J d / 2, d = u - u0, J the Jacobian of the linear solve (at u0).
  PetscScalar fd, dJd;
  PetscCall(VecWAXPY(work_, -1.0, u0_, u));
  PetscCall(VecDot(f0_, work_, &fd));
  PetscCall(MatMult(assembler_->matrix(), work_, r_));
  PetscCall(VecDot(work_, r_, &dJd));
  *E = e0_ + PetscRealPart(fd) + 0.5 * PetscRealPart(dJd);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Newton::solve(Vec u, double lambda, double f_ref, NewtonResult &r) {
  PetscFunctionBeginUser;
  r = NewtonResult();
  lambda_ = lambda;
  f_ref_ = f_ref;
  abandoned_ = stagnated_ = roundoff_ = false;
  fnorm_prev_ = PETSC_MAX_REAL;
  snorm_prev_ = 0;
  rlin_prev_ = -1;
  const bool linear = case_->model.linear;
  if (linear) {
    // The linear model about the start state: keep it, its residual and energy, so that the
    // residual and energy reported are those of the linear model.
    if (!u0_) PetscCall(VecDuplicate(u, &u0_));
    if (!f0_) PetscCall(VecDuplicate(u, &f0_));
    PetscCall(VecCopy(u, u0_));
    PetscCall(assembler_->residual(u0_, lambda, f0_));
    PetscCall(assembler_->energy(u0_, lambda, &e0_));
  }
  linear_.refactor_next(); // a fresh factorization at the first iteration of every solve
  // Eisenstat-Walker (when on) sets the Krylov tolerance of each Newton solve: the KSP's own
  // comes back afterwards, for the solves outside Newton.
  PetscReal ksp_rtol, ksp_abstol, ksp_dtol;
  PetscInt ksp_maxit;
  PetscCall(KSPGetTolerances(ksp(), &ksp_rtol, &ksp_abstol, &ksp_dtol, &ksp_maxit));
  linear_.set_newton(snes_);
  const double t0 = MPI_Wtime();
  const PetscErrorCode solve_error = SNESSolve(snes_, nullptr, u);
  linear_.set_newton(nullptr);
  PetscCall(KSPSetTolerances(ksp(), ksp_rtol, ksp_abstol, ksp_dtol, ksp_maxit));
  PetscCall(solve_error);
  seconds_ += MPI_Wtime() - t0;
  // A misspelled PETSc option is an error, found once every option has been read (PETSc reads
  // some, e.g. -mat_mumps_*, only inside the first solve).
  if (first_solve_ && options_check_) PetscCall(options_check_(linear_.eigen_stability()));
  first_solve_ = false;
  PetscInt its;
  PetscReal fnorm;
  PetscCall(SNESGetConvergedReason(snes_, &r.reason));
  PetscCall(SNESGetIterationNumber(snes_, &its));
  r.iterations = static_cast<int>(its);
  r.abandoned = abandoned_;
  if (linear) {
    // ksponly reports the residual of the start state: the linear model's residual at the
    // solution is F0 + J (u - u0), whatever the linear solver's accuracy.
    KSPConvergedReason kr;
    PetscCall(KSPGetConvergedReason(ksp(), &kr));
    PetscCall(VecWAXPY(work_, -1.0, u0_, u));
    PetscCall(MatMultAdd(assembler_->matrix(), work_, f0_, r_));
    PetscCall(VecNorm(r_, NORM_2, &fnorm));
    r.residual_norm = fnorm;
    PetscReal f0norm;
    PetscCall(VecNorm(f0_, NORM_2, &f0norm));
    r.reference = f0norm;
    const bool small = fnorm <= atol_ || fnorm <= std::sqrt(rtol_) * f0norm;
    r.converged = kr > 0 && small && std::isfinite(static_cast<double>(fnorm)) && !abandoned_;
    r.linear_solve_failed = kr <= 0 && !abandoned_;
    r.linear_residual_floor = kr > 0 && !r.converged && !abandoned_;
    r.linear_reason = KSPConvergedReasons[kr];
    PetscInt kits;
    PetscCall(KSPGetIterationNumber(ksp(), &kits));
    r.linear_iterations = static_cast<int>(kits);
    r.reason_text = r.converged ? "CONVERGED_ITS"
                    : kr <= 0   ? KSPConvergedReasons[kr]
                                : "LINEAR_RESIDUAL_TOO_LARGE";
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(SNESGetFunctionNorm(snes_, &fnorm));
  r.residual_norm = fnorm;
  r.reference = f_ref_;
  // newtonls ends with CONVERGED_SNORM_RELATIVE when its line search fails on a short update,
  // without calling the test above: apply the test here, so that a state whose residual has not
  // dropped is never accepted.
  const double ref = f_ref_ > 0 ? f_ref_ : fnorm;
  bool ok = r.reason > 0 && std::isfinite(static_cast<double>(fnorm)) && !abandoned_;
  if (ok && r.reason == SNES_CONVERGED_SNORM_RELATIVE)
    ok = r.iterations >= 1 && (fnorm <= atol_ || fnorm <= std::sqrt(rtol_) * ref);
  if (ok && r.reason != SNES_CONVERGED_SNORM_RELATIVE) ok = fnorm <= atol_ || fnorm <= rtol_ * ref;
  // A line search that cannot improve on a residual far below the step's first one: the
  // round-off floor, reached before the test above could see it stall.
  if (r.reason == SNES_DIVERGED_LINE_SEARCH && !stagnated_ && !abandoned_ && r.iterations >= 1 &&
      std::isfinite(static_cast<double>(fnorm)) && fnorm <= std::sqrt(rtol_) * ref) {
    ok = true;
    roundoff_ = true;
    r.reason = SNES_CONVERGED_SNORM_RELATIVE;
  }
  if (!ok && r.reason > 0) stagnated_ = true;
  r.converged = ok;
  r.reason_text = stagnated_        ? "STAGNATED"
                  : roundoff_ && ok ? "CONVERGED_ROUNDOFF"
                                    : SNESConvergedReasons[r.reason];
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
