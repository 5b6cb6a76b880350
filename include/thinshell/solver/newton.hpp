// Newton's method at a fixed load factor: SNES newtonls with thinshell's defaults (the energy
// line search where every load has a potential, a direct solve), a stopping test that accepts a
// state only when its residual has passed the test in that solve, and a signal check. The
// linear model (-model_linear) is one linear solve (SNES ksponly) about the start state.
#pragma once

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/case/case.hpp"
#include "thinshell/solver/linear_solver.hpp"

#include <petscsnes.h>

#include <string>

namespace thinshell {

/// How one Newton solve ended.
struct NewtonResult {
  bool converged = false;
  SNESConvergedReason reason = SNES_CONVERGED_ITERATING;
  std::string reason_text; ///< PETSc's name of the reason, or "STAGNATED" (see Newton::solve)
  int iterations = 0;
  double residual_norm = 0; ///< |F| at the returned state
  double reference = 0;     ///< |F_ref|, the residual the relative tests are taken against
  bool abandoned = false;   ///< stopped by a signal (SIGINT, SIGTERM)
  /// Linear model: the linear solve itself failed (KSP reason <= 0); a smaller load would not
  /// help (the solve does not depend on the load's size). linear_iterations: that solve's.
  bool linear_solve_failed = false;
  int linear_iterations = 0;
  /// Linear model: the linear solve met its own test, but the residual recomputed from the
  /// solution, |F0 + J du|, did not meet the stopping test (sqrt(-snes_rtol) |F0|): a singular
  /// stiffness (a mechanism) or round-off in an ill-conditioned one (very thin shells), which a
  /// smaller load would not help either. linear_reason: the linear solver's reason.
  bool linear_residual_floor = false;
  std::string linear_reason;
};

class Newton {
public:
  /// Newton's default tolerances (-snes_atol, _rtol, _stol, _max_it, _max_funcs; the user's
  /// PETSc options override them). The residual's round-off floor on thin plates is set by the
  /// membrane forces (about eps E t |grad u|); rtol 1e-9 sits above it down to t/a = 1e-5, and
  /// stol ends the iteration once Newton's update is negligible against the displacement.
  static constexpr double kAtol = 1e-50, kRtol = 1e-9, kStol = 1e-10;
  static constexpr int kMaxIt = 50, kMaxFuncs = 10000;
  ~Newton();
  /// SNES with thinshell's defaults, then the user's PETSc options. Collective.
  PetscErrorCode setup(const Case &c, Model &model, Assembler &assembler,
                       const SolverScene &scene = SolverScene());

  /// Newton at load factor lambda from u (the start state, constraints imposed), in place.
  /// f_ref is the residual norm the relative tolerances refer to: the residual at the new load
  /// factor of the last converged state, before any predictor (0: the residual of u itself).
  /// The state is accepted (r.converged) only if, in this solve,
  ///   |F| <= max(atol, rtol |F_ref|)                         (also with 0 iterations), or
  ///   |du| <= stol |u| after at least one iteration, with |F| <= max(atol, sqrt(rtol) |F_ref|),
  ///   or |F| <= sqrt(rtol) |F_ref| no longer falling quadratically (by half) after at least two
  ///   iterations: the residual's round-off floor ("CONVERGED_ROUNDOFF");
  /// a negligible update with a residual that has not dropped is a failure ("STAGNATED"), as is
  /// any divergence, a non-finite residual or a signal. Collective.
  PetscErrorCode solve(Vec u, double lambda, double f_ref, NewtonResult &r);

  /// |F(u, lambda)| (constraints imposed at lambda on a copy of u). Collective.
  PetscErrorCode residual_norm(Vec u, double lambda, double *norm);
  /// The energy of the model that is solved: the total potential energy, or for the linear
  /// model its quadratic form about the start state of the last solve. Collective.
  PetscErrorCode energy(Vec u, double lambda, double *E);

  /// The options check to call after the first solve (and hand to the linear solver's
  /// eigensolves).
  void set_options_check(OptionsCheck f) {
    options_check_ = f;
    linear_.set_options_check(std::move(f));
  }
  SNES snes() const { return snes_; }
  KSP ksp() const;
  const LinearSolver &linear_solver() const { return linear_; }
  LinearSolver &linear_solver() { return linear_; }
  double rtol() const { return rtol_; }
  double atol() const { return atol_; }
  double stol() const { return stol_; }
  int max_it() const { return max_it_; }
  /// Wall time inside solves (assembly included).
  double seconds() const { return seconds_; }
  /// With -model_linear, the state the last solve was linear about (null before one, or for the
  /// nonlinear model).
  Vec linear_start() const { return case_ && case_->model.linear ? u0_ : nullptr; }

private:
  static PetscErrorCode form_function(SNES, Vec u, Vec F, void *ctx);
  static PetscErrorCode form_jacobian(SNES, Vec u, Mat J, Mat P, void *ctx);
  static PetscErrorCode form_objective(SNES, Vec u, PetscReal *E, void *ctx);
  static PetscErrorCode energy_line_search(SNESLineSearch ls, void *ctx);
  static PetscErrorCode converged_test(SNES snes, PetscInt it, PetscReal xnorm, PetscReal gnorm,
                                       PetscReal f, SNESConvergedReason *reason, void *ctx);

  OptionsCheck options_check_;
  const Case *case_ = nullptr;
  Model *model_ = nullptr;
  Assembler *assembler_ = nullptr;
  LinearSolver linear_;
  SNES snes_ = nullptr;
  Vec r_ = nullptr, work_ = nullptr;
  Vec u0_ = nullptr, f0_ = nullptr; ///< linear model: start state and its residual
  double e0_ = 0;                   ///< linear model: energy at the start state
  double lambda_ = 0, f_ref_ = 0;
  double rtol_ = 1e-9, atol_ = 1e-50, stol_ = 1e-10;
  int max_it_ = 50;
  bool abandoned_ = false, stagnated_ = false, roundoff_ = false, first_solve_ = true;
  double fnorm_prev_ = 0; ///< |F| of the previous iteration
  /// The update that led to the previous iterate, and the linear residual of its solve (-1: not
  /// known): what the round-off test needs to bound the nonlinear remainder of the last update.
  double snorm_prev_ = 0, rlin_prev_ = -1;
  double seconds_ = 0;
};

} // namespace thinshell
