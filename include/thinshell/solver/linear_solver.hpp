// The linear-solver policy: which path solves with the tangent stiffness (-solver auto, direct,
// iterative), thinshell's defaults for it (before the user's PETSc options, which override
// them), the reuse of a factorization across Newton iterations, and what can be asked of the
// factorization afterwards: the inertia (negative eigenvalues) and the eigenvalue nearest zero.
//
// Direct: MUMPS, Cholesky (LDL^T, indefinite allowed) where the Jacobian is symmetric, LU
// otherwise; with factor reuse (-solver_factor_reuse, default on) the KSP is GMRES preconditioned
// by the last factorization, refactored at the first iteration of every solve and after any
// solve that took more than -solver_reuse_max_its iterations (or failed).
// Iterative: CG (GMRES when unsymmetric) with algebraic multigrid (hypre BoomerAMG, Chebyshev
// smoothing; the six rigid-body modes as the matrix's near null space), Krylov tolerances tied to
// Newton's (Eisenstat-Walker); with -solver_pc_reuse (default on) the hierarchy of the first
// Newton iteration of a load step is kept while the solves reduce the residual at least 2/3 as
// fast per iteration as the solve right after a setup (and converge), set up afresh when not.
// The bddc path reuses its setup the same way. With arc-length (past a limit point the tangent
// is indefinite, where CG stops) the iterative path solves with MINRES and bddc with GMRES.
// Without inertia the stability comes from the tangent's lowest eigenvalues by LOBPCG or
// Jacobi-Davidson with the path's preconditioner (lowest_eigenvalues).
// Bddc: CG (GMRES when unsymmetric) with balancing domain decomposition by constraints (PCBDDC,
// one subdomain per rank, on the subdomain matrix the assembler builds from each rank's own
// elements; the subdomain problems factored by MUMPS), Krylov tolerances as the iterative path.
// On a flat plate with vertex unknowns only (the hinge model) BoomerAMG runs W-cycles: its
// iterations grow slowly with the mesh there (9-12 a Newton step from 1e5 to 1e6 unknowns, 20
// at 4e6; V-cycles 17-41 to 1e6).
// Auto: the direct path where its predicted memory fits the machine and the solve-time model
// (time_model.hpp, fitted to docs/SCALING.md) does not predict the iterative path to be faster
// by a margin (kIterativeMargin), or where the stability report needs the inertia the direct
// path gives (a nonlinear analysis that is not a transversely loaded plate); the iterative
// path beyond. -solver_direct_max_unknowns N replaces the time model by a bound on the size.
// The reason, with both predictions, is printed and kept in summary.json.
#pragma once

#include "thinshell/petsc_compat.hpp"

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/case/case.hpp"

#include <petscsnes.h>

#include <functional>
#include <string>
#include <vector>

namespace thinshell {

/// MUMPS's workspace relaxation, ICNTL(14), 50 % unless the options set it (MUMPS's default,
/// 20-35 %, is exceeded by the delayed pivots of a symmetric indefinite factorization: INFOG(1)
/// = -9 on a 2-rank buckling run). For the factorizations whose options have this prefix (null:
/// none); only where MUMPS does factor (an option nobody reads would be reported as unused).
/// `user`: what the user gave (the case's record; an option given is left alone).
PetscErrorCode default_mumps_workspace(const PetscChoices &user, const char *prefix);

/// The check that every option given has been read (a typo is an error), which the driver hands
/// down (app.cpp): called once every option has been read, after the first solve or
/// eigensolve. `stability_later`: the stability check's SLEPc options are read only at its
/// first step.
using OptionsCheck = std::function<PetscErrorCode(bool stability_later)>;

/// What the solver policy knows of the scene, measured above it (the analysis layer); the
/// defaults assume nothing.
struct SolverScene {
  bool plate = false; ///< the rest surface is flat
  bool transverse =
      false;              ///< a plate whose loads and prescribed displacements are all normal to it
  double slenderness = 0; ///< curved: curvature radius over the thinnest section (0: flat)
};

class LinearSolver {
public:
  /// The options check to call once the eigensolver of lowest_eigenvalues has read its options.
  void set_options_check(OptionsCheck f) { options_check_ = std::move(f); }
  /// Choose the path and set its defaults on ksp, before KSPSetFromOptions. Collective.
  PetscErrorCode set_defaults(KSP ksp, const Case &c, const Assembler &assembler, bool symmetric,
                              const SolverScene &scene = SolverScene());
  /// After KSPSetFromOptions (collective): what the chosen solver needs (the near null space for
  /// multigrid; MUMPS in parallel: ICNTL(13) = 1 for the inertia, unless the user set it), the
  /// reuse hooks, and the description of the choice.
  PetscErrorCode finish(KSP ksp, Assembler &assembler);
  /// The chosen path preconditions with PCBDDC: the KSP's preconditioning matrix must be the
  /// assembler's subdomain matrix (set up before finish).
  bool needs_subdomain_matrix() const { return bddc_; }
  /// The path's preconditioner is thinshell's field split (split_preconditioner.hpp).
  bool split() const { return split_; }
  /// Free the iterative path's preconditioner setup (thinshell's field split: its blocks and
  /// hierarchy) between load steps, which each start with a fresh one: the step's recording (the
  /// recovered resultants, the output) then runs without it. Not where the stability check
  /// needs it (eigen_stability). Nothing on the other paths.
  PetscErrorCode release_setup(KSP ksp);
  /// The next solve factors afresh (when the path has a factorization to reuse).
  void refactor_next() { reuse_next_ = false; }
  /// The solves that follow are Newton's, inside SNESSolve of `snes` (null: no longer): their
  /// Krylov tolerance is then Eisenstat-Walker's, when snes uses it. The reuse hooks replace
  /// the KSP's pre- and post-solve, which is where SNES computes that tolerance, so they call
  /// it; outside Newton (arc-length's solves, the eigensolvers) the KSP keeps its own tolerance.
  void set_newton(SNES snes) {
    newton_ = snes;
    tight_next_ = false;
    last_residual_ = -1;
    last_rtol_ = 0;
    newton_target_ = 0;
    base_abstol_ = -1;
  }
  /// The residual norm Newton's test asks for (its absolute target): with Eisenstat-Walker on the
  /// true residual, no Newton solve is asked for a linear residual below half of it (Kelley's
  /// safeguard against oversolving: the solve after which Newton converges ends where it no
  /// longer changes the outcome, instead of at the quadratic forcing term's far smaller one).
  void set_newton_target(double target) { newton_target_ = target; }
  /// That half (Kelley's; a tenth took the 1e6 plate's last solve 46 instead of 39 CG
  /// iterations, and saved the 1e5 plate one Newton iteration where the residual's round-off
  /// was 0.7 of the target).
  static constexpr double kelley_fraction = 0.5;
  /// The Krylov tolerance that makes a Newton solve accurate enough to tell the round-off floor
  /// when its linear residual is not known (a preconditioned norm): after it, a residual that has
  /// not fallen by half is at its floor; after a looser (Eisenstat-Walker) solve it may only be
  /// converging linearly.
  static constexpr double floor_test_rtol = 1e-3;
  /// The next Newton solve ends at most at floor_test_rtol.
  void tight_next() { tight_next_ = true; }
  /// The last Newton solve's linear residual in the true norm; -1 when not known (a
  /// preconditioned norm, or no Eisenstat-Walker).
  double last_residual() const { return last_residual_; }
  /// The last Newton solve cannot explain a residual `fnorm` after it that has stopped falling:
  /// always so without Eisenstat-Walker; with it, when that solve's linear residual (true norm)
  /// was at most a tenth of fnorm (the stall is then round-off, or the nonlinearity), or, with
  /// the norm unknown, its tolerance at most floor_test_rtol.
  bool last_solve_accurate(double fnorm) const {
    if (last_residual_ >= 0) return last_residual_ <= 0.1 * fnorm;
    return last_rtol_ <= floor_test_rtol;
  }
  /// ksp's factorization is of its current matrix (factored outside a solve): the next solves
  /// may use it.
  void factored() {
    reuse_next_ = true;
    fresh_rate_known_ = false;
    ++factorizations_;
  }

  /// The direct path reuses its factorization under a Krylov method (-solver_factor_reuse):
  /// a caller may then precondition its own Krylov solve with ksp's factor (arc-length's
  /// bordered system), asking factor_reusable() first and telling solved() after.
  bool factor_reuse() const { return factor_reuse_ && factorization_; }
  /// ksp's factorization may precondition the next solve (the last solve's reuse rule allowed
  /// it); false: factor afresh first.
  bool factor_reusable() const { return reuse_next_; }
  /// A solve preconditioned by ksp's factorization outside ksp (`reused`: not factored for
  /// it), counted like ksp's own; `keep`: the next may reuse the factor (the caller's rule).
  void solved(int its, bool reused, bool keep) {
    ++solves_;
    krylov_its_ += its;
    reused_ = reused;
    reuse_next_ = keep;
  }
  /// Factorizations (and preconditioner setups) so far: a factor's identity.
  long factorizations() const { return factorizations_; }

  /// True when the factorization gives the inertia (MUMPS Cholesky).
  bool inertia_available() const { return inertia_; }
  /// True when, without inertia (the iterative and bddc paths), the stability along the path
  /// comes from the lowest eigenvalues of the tangent (lowest_eigenvalues): a symmetric tangent,
  /// a nonlinear model, and -stability_iterative (default on).
  bool eigen_stability() const { return eigen_stability_; }
  /// How many of the lowest eigenvalues those are (-stability_modes).
  int stability_modes() const { return stability_modes_; }
  /// Why the inertia is not available ("" when it is).
  const std::string &inertia_note() const { return inertia_note_; }
  /// Human-readable choice ("direct: MUMPS Cholesky (LDL^T)", ...).
  const std::string &description() const { return description_; }
  /// The path ("direct", "iterative", "bddc", or "user" when PETSc options chose the solver) and
  /// why.
  const std::string &path() const { return path_; }
  /// The preconditioner is a factorization (LU or Cholesky), whichever path chose it.
  bool factorization() const { return factorization_; }
  const std::string &reason() const { return reason_; }
  /// summary.json's "solver" section.
  std::string summary_json() const;

  /// Negative eigenvalues of the matrix last factored by ksp (its constrained rows are identity
  /// rows: positive). Collective; only when inertia_available().
  PetscErrorCode negative_eigenvalues(KSP ksp, PetscInt *negative) const;
  /// The eigenvalue of A nearest zero on the dofs where `free_mask` is 1 (an invariant subspace:
  /// the constrained rows and columns of A are those of the identity), by Lanczos on A^-1 with
  /// ksp's factorization of A (a few solves; NaN if it does not converge). `warm` (created on
  /// first use) carries the eigenvector from one call to the next. Collective.
  PetscErrorCode eigenvalue_nearest_zero(KSP ksp, Mat A, Vec free_mask, Vec *warm,
                                         double *mu) const;

  /// Result of lowest_eigenvalues.
  struct LowestEigenvalues {
    std::vector<double> values; ///< ascending; those the eigensolver converged
    int iterations = 0;
    bool converged = false; ///< all stability_modes() converged
  };
  /// The stability_modes() lowest eigenvalues of A on the dofs where `free_mask` is 1 (A's
  /// constrained rows and columns are those of the identity: they are shifted above the
  /// spectrum) by LOBPCG or Jacobi-Davidson (SLEPc), preconditioned by ksp's preconditioner (set up
  /// for A or for a nearby tangent). `warm` (created on first use) carries the eigenvectors from
  /// one call to the next. Collective.
  PetscErrorCode lowest_eigenvalues(KSP ksp, Mat A, Vec free_mask, std::vector<Vec> *warm,
                                    LowestEigenvalues *out) const;

private:
  static PetscErrorCode pre_solve(KSP ksp, Vec b, Vec x, void *ctx);
  static PetscErrorCode post_solve(KSP ksp, Vec b, Vec x, void *ctx);

  PetscChoices user_; ///< what the user gave of PETSc's options (the case's record)
  OptionsCheck options_check_;
  bool inertia_ = false;
  std::string inertia_note_ = "the linear solver is not set up";
  std::string description_, path_, reason_;
  // reuse_: some reuse is on (set_defaults: the one the path asks for; finish: factor_reuse_ ||
  // rate_reuse_, what the solver the options made can do).
  bool direct_ = false, bddc_ = false, symmetric_ = true, reuse_ = false, reuse_next_ = false;
  bool split_ = false;         // thinshell's field split sweep (edge unknowns, iterative path)
  bool factor_reuse_ = false;  // a factorization reused under a Krylov method (direct path)
  bool factorization_ = false; // the PC is LU or Cholesky
  bool eigen_stability_ = false, stability_iterative_ = true, linear_ = false;
  int stability_modes_ = 3;
  mutable bool eigen_options_checked_ = false; // the SLEPc options checked at the first use
  int reuse_max_its_ = 5;
  // Preconditioner reuse on the iterative and bddc paths: judged by the convergence rate
  // (decades of residual reduction per Krylov iteration) against that of the last solve right
  // after a setup (fresh_rate_; unknown when the setup happened outside a solve).
  bool rate_reuse_ = false, reused_ = false, fresh_rate_known_ = false;
  bool user_lag_ = false; // -snes_lag_preconditioner given: SNES's lagging replaces the reuse
  SNES newton_ = nullptr; // inside Newton's SNESSolve (set_newton)
  bool tight_next_ = false;
  // The last Newton solve: its linear residual in the true norm (-1: not known or exact) and
  // its Krylov tolerance (0 without Eisenstat-Walker); Newton's absolute target.
  double last_residual_ = -1, last_rtol_ = 0, newton_target_ = 0;
  double base_abstol_ = -1; // the KSP's absolute tolerance when the Newton solve began
  double fresh_rate_ = 0;
  long factorizations_ = 0, solves_ = 0, krylov_its_ = 0;
  long repeated_ = 0;      // failed solves on a reused setup, repeated on a fresh one
  bool resolving_ = false; // post_solve is repeating a failed solve (the hooks stand aside)
};

} // namespace thinshell
