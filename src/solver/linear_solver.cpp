// The linear-solver policy (include/thinshell/solver/linear_solver.hpp): the path and its
// defaults, the reuse of a factorization or preconditioner setup across Newton iterations, and
// the Eisenstat-Walker tolerances of Newton's solves. The stability eigensolves on the tangent
// are in stability_eigen.cpp.
#include "thinshell/solver/linear_solver.hpp"

#include "thinshell/io/json.hpp"
#include "thinshell/solver/memory.hpp"
#include "thinshell/solver/split_preconditioner.hpp"
#include "thinshell/solver/time_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

// PETSc's Eisenstat-Walker tolerance: the pre- and post-solve SNESGetKSP installs on its KSP
// (src/snes/interface/snes.c; exported, declared only in PETSc's private snesimpl.h, which
// Debian does not ship). thinshell's own hooks take their place and call them.
extern "C" PetscErrorCode KSPPreSolve_SNESEW(KSP, Vec, Vec, SNES);
extern "C" PetscErrorCode KSPPostSolve_SNESEW(KSP, Vec, Vec, SNES);

namespace thinshell {

namespace {

// Set a PETSc option as thinshell's default unless the user gave it (a PETSc option that the
// policy defaults must be one of PetscChoices::names()). It counts as used: thinshell's own
// default is no misspelling, even when the solve that would read it never runs (a residual
// that is not finite stops Newton before its first linear solve).
PetscErrorCode default_option(const PetscChoices &user, const char *name, const char *value) {
  PetscFunctionBeginUser;
  // Only for options the case layer records: of any other the user's value would be lost.
  const auto &recorded = PetscChoices::names();
  PetscCheck(std::any_of(recorded.begin(), recorded.end(),
                         [&](const char *n) { return std::strcmp(n, name) == 0; }),
             PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "a default for %s, which PetscChoices::names() does not record", name);
  if (!user.given(name)) {
    PetscBool set;
    PetscCall(PetscOptionsSetValue(nullptr, name, value));
    PetscCall(PetscOptionsHasName(nullptr, nullptr, name, &set)); // marks it used
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::string fmt_g(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

} // namespace

PetscErrorCode default_mumps_workspace(const PetscChoices &user, const char *prefix) {
  const std::string name = std::string("-") + (prefix ? prefix : "") + "mat_mumps_icntl_14";
  PetscFunctionBeginUser;
  PetscCall(default_option(user, name.c_str(), "50"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LinearSolver::set_defaults(KSP ksp, const Case &c, const Assembler &assembler,
                                          bool symmetric, const SolverScene &scene) {
  PC pc;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  symmetric_ = symmetric;
  linear_ = c.model.linear;
  user_ = c.petsc;
  stability_iterative_ = c.stability.iterative == StabilitySettings::Iterative::On ||
                         (c.stability.iterative == StabilitySettings::Iterative::Auto &&
                          c.steps.control == LoadControl::ArcLength);
  stability_modes_ = c.stability.modes;
  reuse_max_its_ = c.solver.reuse_max_its;
  PetscCallMPI(MPI_Comm_size(assembler.model().mesh().comm, &size));
  const double n = static_cast<double>(assembler.global_dofs());
  // A flat plate whose unknowns are the vertices' displacements (the hinge model): its bending
  // is a discrete biharmonic, on which BoomerAMG's W-cycle converges in iterations that grow
  // slowly with the mesh. Under transverse loads and load control it cannot lose stability without
  // the energy showing it (advice: snap-through), so it needs no inertia.
  const bool vertex_plate = scene.plate && !assembler.model().edge_dofs();
  const bool transverse_plate = scene.plate && scene.transverse &&
                                c.analysis == AnalysisKind::Static &&
                                c.steps.control == LoadControl::Load;
  // The path.
  bddc_ = c.solver.path == SolverPath::Bddc || user_.value("-pc_type") == PCBDDC;
  if (c.solver.path == SolverPath::Direct) {
    direct_ = true;
    reason_ = "-solver direct";
  } else if (c.solver.path == SolverPath::Bddc) {
    direct_ = false;
    reason_ = "-solver bddc";
  } else if (c.solver.path == SolverPath::Iterative) {
    direct_ = false;
    reason_ = "-solver iterative";
  } else {
    MemoryEstimate est;
    PetscCall(
        estimate_memory(c, assembler, symmetric ? FactorKind::Cholesky : FactorKind::LU, &est));
    const bool fits = est.limit <= 0 || est.needed <= 0.8 * est.limit;
    std::ostringstream why;
    why << "auto: " << fmt_g(n) << " unknowns on " << size
        << " rank(s); a direct factor would need "
        << "about " << fmt_g(est.needed / 1e9) << " GB of the " << fmt_g(est.limit / 1e9)
        << " GB available (" << (fits ? "within" : "more than") << " 80 %)";
    // The stability report of a nonlinear analysis (and a buckling analysis) counts the
    // tangent's negative eigenvalues: the direct path has them from its factor's inertia; a
    // plate under transverse loads cannot lose stability unseen (advice: snap-through) and
    // needs none.
    const bool wants_inertia =
        c.analysis != AnalysisKind::Static || (!c.model.linear && !transverse_plate);
    if (c.solver.direct_max_unknowns >= 0) {
      const double bound = c.solver.direct_max_unknowns;
      const bool within = bound <= 0 || n <= bound;
      direct_ = fits && within;
      if (bound > 0)
        why << ", " << (within ? "within" : "above") << " -solver_direct_max_unknowns "
            << fmt_g(bound);
    } else {
      SolveTimeInput in;
      in.unknowns = n;
      in.ranks = size;
      in.edge_dofs = assembler.model().edge_dofs();
      in.flat = scene.plate;
      in.slenderness = scene.slenderness;
      in.linear = c.model.linear;
      // Arc-length's -load_steps is a bound, not the count: its steps are not known ahead, and
      // the prediction is a step's (the ratio, which decides, is the same).
      const bool arclength = c.steps.control == LoadControl::ArcLength;
      in.steps = arclength ? 1 : c.steps.steps;
      const SolveTimePrediction t = predict_solve_time(in);
      const bool faster = t.iterative < kIterativeMargin * t.direct;
      // quick: the whole run's direct time (arc-length: up to its bound on steps).
      const bool quick = t.direct * (arclength ? c.steps.steps : 1) < kDirectSeconds;
      direct_ = fits && (wants_inertia || quick || !faster);
      why << "; predicted solve time" << (arclength ? " a step" : "") << " direct "
          << fmt_g(t.direct) << " s, iterative " << fmt_g(t.iterative) << " s ("
          << fmt_g(t.iterations) << " its a solve";
      if (!scene.plate) why << ", R/t " << fmt_g(scene.slenderness);
      why << ")";
      if (fits && quick && faster && !wants_inertia)
        why << "; the direct path predicted under " << fmt_g(kDirectSeconds)
            << " s, exact to round-off and with the inertia";
      if (fits && wants_inertia && faster)
        why << "; the direct path's inertia is the stability report of this nonlinear analysis "
               "(-solver iterative: the tangent's lowest eigenvalues instead)";
    }
    why << ": " << (direct_ ? "direct" : "iterative");
    reason_ = why.str();
  }
  PetscCall(KSPGetPC(ksp, &pc));
  // A Krylov method the user names (-ksp_type) keeps PETSc's norm, preconditioning side and
  // tolerances, not those of the factor reuse's GMRES (CG has no right preconditioning).
  const bool user_ksp = user_.given("-ksp_type");
  if (direct_) {
    reuse_ = c.solver.factor_reuse && !c.model.linear;
    PetscCall(KSPSetType(ksp, reuse_ ? KSPGMRES : KSPPREONLY));
    if (reuse_ && !user_ksp) {
      PetscCall(KSPSetTolerances(ksp, 1e-10, 1e-50, PETSC_DEFAULT, 30));
      PetscCall(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
      PetscCall(KSPSetPCSide(ksp, PC_RIGHT));
    }
    PetscCall(PCSetType(pc, symmetric ? PCCHOLESKY : PCLU));
    PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  } else {
    reuse_ = c.solver.pc_reuse && !c.model.linear;
    // Arc-length follows the path through limit points, where the tangent is singular and then
    // indefinite: CG stops there (DIVERGED_INDEFINITE_MAT, the hinged roof at its upper limit
    // point); MINRES solves symmetric indefinite systems at CG's cost per iteration.
    // PCBDDC on an indefinite tangent is an indefinite preconditioner, which MINRES cannot take
    // (DIVERGED_INDEFINITE_MAT at its first iteration past the roof's limit point): GMRES there.
    const bool arclength = c.steps.control == LoadControl::ArcLength;
    const bool bddc_path = c.solver.path == SolverPath::Bddc;
    const bool minres = symmetric && arclength && !bddc_path;
    const bool gmres = !symmetric || (arclength && bddc_path);
    PetscCall(KSPSetType(ksp, gmres ? KSPGMRES : minres ? KSPMINRES : KSPCG));
    if (gmres && symmetric) PetscCall(KSPGMRESSetRestart(ksp, 100));
    // BoomerAMG as thinshell sets it up (Chebyshev smoothing, below) needs up to 5000
    // iterations on shells; 1000 otherwise.
    const bool own_amg = c.solver.path != SolverPath::Bddc && !user_.user_solver();
    // No divergence test: CG's true residual may rise by up to the square root of the
    // condition number before it falls, which on the plate's fourth-order bending grows as
    // 1/h^2: at 4e6 unknowns it rose past PETSc's 1e5 |b| within 2 iterations
    // (DIVERGED_DTOL, a useless first Newton update); the iteration limit bounds the work.
    PetscCall(
        KSPSetTolerances(ksp, c.model.linear ? 1e-10 : 1e-8, 1e-50, 1e50, own_amg ? 5000 : 1000));
    if (c.solver.path == SolverPath::Bddc) {
      // One subdomain per rank.
      PetscCall(PCSetType(pc, PCBDDC));
      // Tested on the true residual: on thin shells (Scordelis-Lo, t/R = 1e-4, 1.3e5 unknowns)
      // the preconditioned norm converged while the residual had not (a failed Newton step).
      // MINRES (PETSc 3.18) has the preconditioned norm only; arc-length's corrector tests the
      // residual itself.
    } else if (own_amg && assembler.model().edge_dofs()) {
      // Edge unknowns (morley): a field split, algebraic multigrid (GAMG, the
      // rigid-body modes as its near null space) on the displacements and symmetric SOR on the
      // edge rotations, applied symmetric-multiplicatively (a symmetric preconditioner for CG
      // and MINRES). BoomerAMG on all unknowns coarsens the rotations as if they were
      // displacements: on Scordelis-Lo (t/R 1e-2) 385-975 CG iterations from 1.2e4 to 1.3e5
      // unknowns, against 43-96 to 2e5 with the split; on the pinched hemisphere 1312 against
      // 136 at 7e4, 8x faster (docs/SCALING.md, The default model's preconditioner).
      // thinshell's own sweep (split_preconditioner.hpp) unless the user names PCFieldSplit's
      // composition: the same iterations without PCFieldSplit's copy of A's rows (0.37 GB a
      // rank at 1e6 unknowns).
      split_ = !user_.given("-pc_fieldsplit_type");
      PetscCall(PCSetType(pc, split_ ? PCSHELL : PCFIELDSPLIT));
      // GAMG keeps the data of each level's Galerkin product for a later product with the same
      // prolongator, which its setup never makes (it rebuilds the hierarchy on a new operator
      // unless -pc_gamg_reuse_interpolation): freed, 0.45 GB a rank at 1e6 unknowns.
      if (!user_.given("-fieldsplit_u_pc_gamg_reuse_interpolation"))
        PetscCall(default_option(user_, "-mat_product_clear", "true"));
      PetscCall(default_option(user_, "-fieldsplit_u_pc_type", "gamg"));
      // Chebyshev smoothing up to 1.2 times GAMG's estimate of the largest eigenvalue (PETSc:
      // 1.1): with the loaded cantilever's tangent the default bound left the smoother
      // divergent and the preconditioner indefinite (CG: DIVERGED_INDEFINITE_PC, Newton failed
      // at its second step); 1-3 % more iterations on the shells.
      PetscCall(
          default_option(user_, "-fieldsplit_u_mg_levels_ksp_chebyshev_esteig", "0,0.1,0,1.2"));
      // The smoothers' bound from their own estimate on each level's operator, not from the
      // one GAMG makes for smoothing its prolongators: on the stressed tangent of a clamped
      // plate in large deflection (-load_pressure 30, h 0.03) the latter was low, the smoother
      // diverged and the preconditioner was indefinite (CG: DIVERGED_INDEFINITE_PC at the third
      // Newton solve, and Newton failed at every cutback where the direct path took 7 iterations).
      PetscCall(default_option(user_, "-fieldsplit_u_pc_gamg_use_sa_esteig", "false"));
      // Couplings below 0.05 of the strongest dropped from the aggregation graph: on thin shells
      // the membrane couplings dominate and the aggregates then follow them (Scordelis-Lo at 5e4
      // unknowns, t/R 1e-3: 323 iterations instead of 724; t/R 1e-4: 2220, where without it CG
      // stopped at 5000; the hemisphere at 2.7e5: 103 instead of 308, 0.55x the time).
      PetscCall(default_option(user_, "-fieldsplit_u_pc_gamg_threshold", "0.05"));
      PetscCall(default_option(user_, "-fieldsplit_r_pc_type", "sor"));
      PetscCall(default_option(user_, "-fieldsplit_r_pc_sor_local_symmetric", "true"));
    } else {
      PetscCall(PCSetType(pc, PCHYPRE));
      PetscCall(PCHYPRESetType(pc, "boomeramg"));
      // Chebyshev smoothing instead of hypre's hybrid symmetric Gauss-Seidel: a V-cycle cost
      // 25 matrix-vector products with the latter; with Chebyshev the CG takes more iterations
      // (10-50 % on shells), and the solves are 1.1-2.5x faster (docs/SCALING.md: the clamped
      // plate at 1e6 unknowns 100 -> 39 s of solve, Scordelis-Lo 2.1x, the pinched hemisphere
      // 1.1-1.2x). Shells need many: the morley hemisphere at 4e4 unknowns 1001 (655 with
      // Gauss-Seidel), so up to 5000 iterations.
      if (own_amg)
        PetscCall(default_option(user_, "-pc_hypre_boomeramg_relax_type_all", "Chebyshev"));
      // W-cycles on the flat plate's biharmonic: 9-12 CG iterations a Newton step from 1e5 to 1e6
      // unknowns (V-cycles: 17 to 41), 0.65-0.85x the solve time. Not on shells, where they cost
      // 1.4-4 times the V-cycle's time (docs/SCALING.md, BoomerAMG's smoother).
      if (own_amg && vertex_plate)
        PetscCall(default_option(user_, "-pc_hypre_boomeramg_cycle_type", "W"));
    }
    // The true residual: bddc's for the reason above, multigrid's (either) on the nonlinear
    // model because Newton's solves end at Eisenstat-Walker's tolerance, relative to
    // Newton's residual: the true residual, not CG's preconditioned one. On the clamped plate
    // (hinge, 1e5 unknowns) a preconditioned reduction to 1e-8 took 41 iterations for the same
    // Newton step as 26 to a true 1e-2 (the membrane part of the residual weighs little in the
    // preconditioned norm); with EW's default tolerances on the preconditioned norm the first
    // step left a residual 255 times |F0| and Newton took 12 iterations.
    // The linear model's one solve too: its answer is tested on the true residual (sqrt of
    // -snes_rtol), which the preconditioned norm does not bound. Scordelis-Lo at 4e6 unknowns
    // (the split): the preconditioned residual down 1e-10 in 156 iterations left a true one of
    // 5.4e-5 |F0|, above the test (3.2e-5), and the run failed; on the true residual 253
    // iterations, probe within 3.3e-5 of the reference.
    if (!user_ksp && !minres) {
      PetscCall(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
      if (gmres) PetscCall(KSPSetPCSide(ksp, PC_RIGHT));
    }
  }
  if (bddc_) { // -solver bddc or -pc_type bddc: the subdomain problems factored by MUMPS
    PetscCall(
        default_option(user_, "-pc_bddc_dirichlet_pc_factor_mat_solver_type", MATSOLVERMUMPS));
    PetscCall(default_option(user_, "-pc_bddc_neumann_pc_factor_mat_solver_type", MATSOLVERMUMPS));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LinearSolver::pre_solve(KSP ksp, Vec b, Vec x, void *ctx) {
  auto *s = static_cast<LinearSolver *>(ctx);
  PetscFunctionBeginUser;
  if (s->resolving_) { // post_solve's repeat on a fresh setup: the same tolerances
    ++s->factorizations_;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (s->newton_) {
    PetscBool ew = PETSC_FALSE;
    PetscCall(SNESKSPGetUseEW(s->newton_, &ew));
    if (ew) {
      PetscCall(KSPPreSolve_SNESEW(ksp, b, x, s->newton_));
      PetscReal rtol;
      PetscCall(KSPGetTolerances(ksp, &rtol, nullptr, nullptr, nullptr));
      if (s->tight_next_ && rtol > floor_test_rtol)
        PetscCall(
            KSPSetTolerances(ksp, floor_test_rtol, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
      // Kelley's safeguard (Iterative Methods for Linear and Nonlinear Equations, 1995, 6.2):
      // a linear residual below half of Newton's target cannot change whether Newton converges.
      // On the true residual only, the norm Newton's target is in. Not for the solve the
      // round-off test asks for (tight_next): where the floor is near the target, half the target
      // is no less than the residual that solve must leave far below (the cantilever's steps 3
      // and 5 went on 18 iterations to the negligible update).
      KSPNormType norm;
      PetscCall(KSPGetNormType(ksp, &norm));
      if (norm == KSP_NORM_UNPRECONDITIONED && s->newton_target_ > 0) {
        PetscReal abstol;
        PetscCall(KSPGetTolerances(ksp, &rtol, &abstol, nullptr, nullptr));
        if (s->base_abstol_ < 0) s->base_abstol_ = abstol; // the KSP's own, before any raise
        const double want = s->tight_next_
                                ? s->base_abstol_
                                : std::max(s->base_abstol_, kelley_fraction * s->newton_target_);
        if (abstol != want)
          PetscCall(KSPSetTolerances(ksp, rtol, want, PETSC_DEFAULT, PETSC_DEFAULT));
      }
    }
    s->tight_next_ = false;
  }
  if (s->user_lag_ && !s->reuse_next_) { // -snes_lag_preconditioner: SNES decides
    PetscBool r;
    PetscCall(KSPGetReusePreconditioner(ksp, &r));
    s->reused_ = r;
  } else {
    PetscCall(KSPSetReusePreconditioner(ksp, s->reuse_next_ ? PETSC_TRUE : PETSC_FALSE));
    s->reused_ = s->reuse_next_;
  }
  if (!s->reused_) ++s->factorizations_;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// A solve that took more than reuse_max_its iterations (or failed) with a reused factorization:
// the next solve factors afresh. On the iterative and bddc paths: a failed solve, or one with a
// reused setup that reduced the residual less than 2/3 as fast per iteration as the last solve
// right after a setup.
PetscErrorCode LinearSolver::post_solve(KSP ksp, Vec b, Vec x, void *ctx) {
  auto *s = static_cast<LinearSolver *>(ctx);
  PetscInt its;
  KSPConvergedReason r;
  PetscFunctionBeginUser;
  if (s->resolving_) PetscFunctionReturn(PETSC_SUCCESS);
  // A solve that failed on a reused setup (or factorization) is repeated at once on a fresh one:
  // Newton would otherwise take the failed solve's update. The split's sweep with the blocks of
  // an earlier tangent is indefinite where the tangent stiffened much since (a plate in large
  // deflection: CG stopped after 2 iterations, DIVERGED_INDEFINITE_PC, and Newton diverged).
  PetscCall(KSPGetConvergedReason(ksp, &r));
  if (r < 0 && s->reused_ && !s->user_lag_) {
    PetscCall(KSPGetIterationNumber(ksp, &its));
    ++s->solves_;
    s->krylov_its_ += its;
    ++s->repeated_;
    PetscCall(KSPSetReusePreconditioner(ksp, PETSC_FALSE));
    s->resolving_ = true;
    const PetscErrorCode e = KSPSolve(ksp, b, x);
    s->resolving_ = false;
    PetscCall(e);
    s->reused_ = false;
  }
  if (s->newton_) {
    PetscBool ew = PETSC_FALSE;
    PetscCall(SNESKSPGetUseEW(s->newton_, &ew));
    PetscCall(KSPPostSolve_SNESEW(ksp, b, x, s->newton_));
    PetscReal rtol, rnorm;
    KSPNormType norm;
    PetscCall(KSPGetTolerances(ksp, &rtol, nullptr, nullptr, nullptr));
    PetscCall(KSPGetNormType(ksp, &norm));
    PetscCall(KSPGetResidualNorm(ksp, &rnorm));
    s->last_rtol_ = ew ? rtol : 0;
    s->last_residual_ = ew && norm == KSP_NORM_UNPRECONDITIONED ? rnorm : -1;
  }
  PetscCall(KSPGetIterationNumber(ksp, &its));
  PetscCall(KSPGetConvergedReason(ksp, &r));
  ++s->solves_;
  s->krylov_its_ += its;
  if (!s->rate_reuse_) {
    s->reuse_next_ = s->reuse_ && r > 0 && its <= s->reuse_max_its_;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  const PetscReal *h = nullptr;
  PetscInt nh = 0;
  PetscCall(KSPGetResidualHistory(ksp, &h, &nh));
  double rate = 0; // decades per iteration
  if (its > 0 && nh >= 2 && h[0] > 0 && h[nh - 1] > 0)
    rate = std::log10(h[0] / h[nh - 1]) / static_cast<double>(its);
  else if (its == 0)
    rate = PETSC_MAX_REAL; // nothing to solve: no evidence against the setup
  if (!s->reused_ || !s->fresh_rate_known_) {
    s->fresh_rate_ = rate;
    s->fresh_rate_known_ = true;
    s->reuse_next_ = r > 0;
  } else {
    s->reuse_next_ = r > 0 && rate >= s->fresh_rate_ / SolverSettings::kPcReuseSlowdown;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LinearSolver::finish(KSP ksp, Assembler &assembler) {
  PC pc;
  PCType pctype;
  KSPType ksptype;
  MatSolverType solver = nullptr;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(PetscObjectComm(reinterpret_cast<PetscObject>(ksp)), &size));
  PetscCall(KSPGetType(ksp, &ksptype));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCGetType(pc, &pctype));
  const bool lu = pctype && std::strcmp(pctype, PCLU) == 0;
  const bool cholesky = pctype && std::strcmp(pctype, PCCHOLESKY) == 0;
  if (lu || cholesky) PetscCall(PCFactorGetMatSolverType(pc, &solver));
  const bool mumps = solver && std::strcmp(solver, MATSOLVERMUMPS) == 0;
  const bool factored = lu || cholesky;
  factorization_ = factored;
  path_ = user_.user_solver() ? "user" : direct_ ? "direct" : bddc_ ? "bddc" : "iterative";
  if (path_ == "user") reason_ = "PETSc options (-ksp_type, -pc_type) chose the solver";
  // Factor reuse needs a Krylov method around the factorization ...
  factor_reuse_ = reuse_ && factored && std::strcmp(ksptype, KSPPREONLY) != 0;
  reuse_next_ = false;
  // ... and so does preconditioner reuse on the iterative and bddc paths (thinshell's choice).
  rate_reuse_ = reuse_ && !factored && (path_ == "iterative" || path_ == "bddc");
  // The user's -snes_lag_preconditioner decides instead.
  const bool lag = user_.given("-snes_lag_preconditioner");
  user_lag_ = lag;
  if (lag) factor_reuse_ = rate_reuse_ = false;
  reuse_ = factor_reuse_ || rate_reuse_;
  if (rate_reuse_) PetscCall(KSPSetResidualHistory(ksp, nullptr, PETSC_DECIDE, PETSC_TRUE));
  PetscCall(KSPSetPreSolve(ksp, pre_solve, this));
  PetscCall(KSPSetPostSolve(ksp, post_solve, this));
  // Multigrid needs the rigid-body modes.
  PetscBool amg;
  PetscCall(PetscObjectTypeCompareAny(reinterpret_cast<PetscObject>(pc), &amg, PCGAMG, PCHYPRE,
                                      PCML, ""));
  PetscBool bddc;
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCBDDC, &bddc));
  if (amg || bddc) PetscCall(assembler.attach_near_null_space());
  PetscBool split, shell;
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCFIELDSPLIT, &split));
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCSHELL, &shell));
  split_ = split_ && shell && !user_.user_solver();
  if ((split || split_) && assembler.model().edge_dofs()) {
    // The displacements ("u", near null space the rigid-body modes) and the edge rotations
    // ("r"), for -fieldsplit_u_* and -fieldsplit_r_* options: thinshell's sweep, or
    // -pc_type fieldsplit (or -pc_fieldsplit_type) PETSc's.
    IS u, r;
    PetscCall(assembler.field_splits(&u, &r));
    if (split_) {
      PetscCall(split_preconditioner_set(pc, u, r));
    } else {
      PetscCall(PCFieldSplitSetIS(pc, "u", u));
      PetscCall(PCFieldSplitSetIS(pc, "r", r));
    }
    PetscCall(ISDestroy(&u));
    PetscCall(ISDestroy(&r));
  }
  if (bddc) {
    PetscCheck(assembler.subdomain_matrix(), PetscObjectComm(reinterpret_cast<PetscObject>(ksp)),
               PETSC_ERR_USER_INPUT, "-pc_type bddc needs the subdomain matrix (-solver bddc)");
    IS is;
    PetscCall(assembler.subdomain_dirichlet(&is));
    PetscCall(PCBDDCSetDirichletBoundariesLocal(pc, is));
    PetscCall(ISDestroy(&is));
    PetscCall(assembler.subdomain_primal(&is));
    PetscCall(PCBDDCSetPrimalVerticesLocalIS(pc, is));
    PetscCall(ISDestroy(&is));
    std::vector<IS> fields;
    PetscCall(assembler.subdomain_fields(fields));
    PetscCall(PCBDDCSetDofsSplittingLocal(pc, static_cast<PetscInt>(fields.size()), fields.data()));
    for (IS &f : fields)
      PetscCall(ISDestroy(&f));
  }
  if (mumps) PetscCall(default_mumps_workspace(user_, nullptr));
  inertia_ = cholesky && mumps;
  if (inertia_ && size > 1) {
    // MUMPS computes the inertia of its root front only without ScaLAPACK.
    PetscCall(default_option(user_, "-mat_mumps_icntl_13", "1"));
    const bool set = user_.given("-mat_mumps_icntl_13");
    if (set && std::atoi(user_.value("-mat_mumps_icntl_13").c_str()) != 1) {
      inertia_ = false;
      inertia_note_ = "-mat_mumps_icntl_13 is not 1 (MUMPS gives the inertia in parallel only "
                      "without ScaLAPACK on the root front)";
    }
  }
  // Without inertia: the lowest eigenvalues by LOBPCG or Jacobi-Davidson with the path's
  // preconditioner.
  eigen_stability_ = !inertia_ && !factored && symmetric_ && !linear_ && stability_iterative_;
  if (inertia_) {
    inertia_note_.clear();
  } else if (inertia_note_.empty() || inertia_note_ == "the linear solver is not set up") {
    inertia_note_ = factored ? std::string("the factorization (") + pctype + " through " +
                                   (solver ? solver : "petsc") +
                                   ") gives no inertia; MUMPS Cholesky does (-solver direct, or "
                                   "-pc_type cholesky -pc_factor_mat_solver_type mumps)"
                             : std::string("the iterative solver (-ksp_type ") + ksptype +
                                   " -pc_type " + pctype +
                                   ") has no factorization to count negative pivots of; "
                                   "-solver direct has" +
                                   (eigen_stability_ || !symmetric_ || linear_
                                        ? std::string()
                                        : std::string(", or -stability_iterative true (the "
                                                      "lowest eigenvalues by an eigensolver)"));
  }
  description_ = factored ? std::string("direct: ") + (solver ? solver : "petsc") + " " +
                                (cholesky ? "Cholesky (LDL^T)" : "LU") +
                                (factor_reuse_ ? std::string(", reused under ") + ksptype : "")
                          : std::string("iterative: ") + ksptype + " + " +
                                (split_ ? "fieldsplit" : pctype) +
                                (rate_reuse_ ? ", setup reused within a load step" : "");
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LinearSolver::release_setup(KSP ksp) {
  PC pc;
  PetscFunctionBeginUser;
  if (!split_ || eigen_stability_) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(KSPGetPC(ksp, &pc));
  if (is_split_preconditioner(pc)) PetscCall(split_preconditioner_release(pc));
  reuse_next_ = false;
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::string LinearSolver::summary_json() const {
  return json::object({{"path", json::string(path_)},
                       {"reason", json::string(reason_)},
                       {"description", json::string(description_)},
                       {"factor_reuse", json::boolean(factor_reuse_)},
                       {"pc_reuse", json::boolean(rate_reuse_)},
                       {"solves", json::integer(solves_)},
                       {"setups", json::integer(factorizations_)},
                       {"krylov_iterations", json::integer(krylov_its_)},
                       {"repeated_solves", json::integer(repeated_)}});
}

} // namespace thinshell
