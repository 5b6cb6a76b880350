#include "thinshell/solver/linear_solver.hpp"

#include "thinshell/io/json.hpp"
#include "thinshell/solver/memory.hpp"

#include <slepceps.h>

#include <algorithm>
#include <cmath>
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

// Option `name` equals `value`.
bool option_is(const char *name, const char *value) {
  char buf[64] = "";
  PetscBool set = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, name, buf, sizeof buf, &set);
  return set && std::strcmp(buf, value) == 0;
}

// Set an option unless the user did.
PetscErrorCode default_option(const char *name, const char *value) {
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, name, &set));
  if (!set) PetscCall(PetscOptionsSetValue(nullptr, name, value));
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool user_chose_solver() {
  PetscBool k = PETSC_FALSE, p = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, "-ksp_type", &k);
  PetscOptionsHasName(nullptr, nullptr, "-pc_type", &p);
  return k || p;
}

std::string fmt_g(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

} // namespace

PetscErrorCode default_mumps_workspace(const char *prefix) {
  const std::string name = std::string("-") + (prefix ? prefix : "") + "mat_mumps_icntl_14";
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, name.c_str(), &set));
  if (!set) PetscCall(PetscOptionsSetValue(nullptr, name.c_str(), "50"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LinearSolver::set_defaults(KSP ksp, const Case &c, const Assembler &assembler,
                                          bool symmetric, const SolverScene &scene) {
  PC pc;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  symmetric_ = symmetric;
  linear_ = c.model.linear;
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
  const bool vertex_plate = scene.plate && !bending_model_info(c.model.bending).edges;
  const bool transverse_plate = vertex_plate && scene.transverse &&
                                c.analysis == AnalysisKind::Static &&
                                c.steps.control == LoadControl::Load;
  // The path.
  bddc_ = c.solver.path == SolverPath::Bddc || option_is("-pc_type", PCBDDC);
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
    // The direct path costs 1-11 times less than the iterative one on shells and with edge
    // unknowns, whatever the thickness, and gives the inertia (the stability report): auto
    // bounds it by memory only, unless -solver_direct_max_unknowns says otherwise; on a
    // transversely loaded hinge plate the iterative path (W-cycles) is faster from about 1e5
    // unknowns (docs/SCALING.md: 0.9x at 3e5, 0.6-0.7x at 1e6, on 2 ranks), so the bound is 2e5
    // there unless given.
    const bool user_bound = c.solver.direct_max_unknowns >= 0;
    const double bound = user_bound         ? c.solver.direct_max_unknowns
                         : transverse_plate ? plate_direct_max_unknowns
                                            : 0;
    const bool bounded = bound > 0;
    const bool within = !bounded || n <= bound;
    const bool fits = est.limit <= 0 || est.needed <= 0.8 * est.limit;
    direct_ = fits && within;
    std::ostringstream why;
    why << "auto: " << fmt_g(n) << " unknowns on " << size
        << " rank(s); a direct factor would need "
        << "about " << fmt_g(est.needed / 1e9) << " GB of the " << fmt_g(est.limit / 1e9)
        << " GB available (" << (fits ? "within" : "more than") << " 80 %)";
    if (bounded && user_bound)
      why << ", " << (within ? "within" : "above") << " -solver_direct_max_unknowns "
          << fmt_g(bound);
    else if (bounded)
      why << ", " << (within ? "within" : "above") << " the " << fmt_g(bound)
          << " of a flat plate with vertex unknowns under transverse loads (the iterative path "
             "faster beyond; -solver_direct_max_unknowns)";
    why << ": " << (direct_ ? "direct" : "iterative");
    reason_ = why.str();
  }
  PetscCall(KSPGetPC(ksp, &pc));
  // A Krylov method the user names (-ksp_type) keeps PETSc's norm, preconditioning side and
  // tolerances, not those of the factor reuse's GMRES (CG has no right preconditioning).
  PetscBool user_ksp = PETSC_FALSE;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, "-ksp_type", &user_ksp));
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
    const bool own_amg = c.solver.path != SolverPath::Bddc && !user_chose_solver();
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
      if (!user_ksp && !minres) {
        PetscCall(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
        if (gmres) PetscCall(KSPSetPCSide(ksp, PC_RIGHT));
      }
    } else {
      PetscCall(PCSetType(pc, PCHYPRE));
      PetscCall(PCHYPRESetType(pc, "boomeramg"));
      // Chebyshev smoothing instead of hypre's hybrid symmetric Gauss-Seidel: a V-cycle cost
      // 25 matrix-vector products with the latter; with Chebyshev the CG takes more iterations
      // (10-50 % on shells), and the solves are 1.1-2.5x faster (docs/SCALING.md: the clamped
      // plate at 1e6 unknowns 100 -> 39 s of solve, Scordelis-Lo 2.1x, the pinched hemisphere
      // 1.1-1.2x). Shells need many: the morley hemisphere at 4e4 unknowns 1001 (655 with
      // Gauss-Seidel), so up to 5000 iterations.
      if (own_amg) PetscCall(default_option("-pc_hypre_boomeramg_relax_type_all", "Chebyshev"));
      // W-cycles on the flat plate's biharmonic: 9-12 CG iterations a Newton step from 1e5 to 1e6
      // unknowns (V-cycles: 17 to 41), 0.65-0.85x the solve time. Not on shells, where they cost
      // 1.4-4 times the V-cycle's time (docs/SCALING.md, BoomerAMG's smoother).
      if (own_amg && vertex_plate) PetscCall(default_option("-pc_hypre_boomeramg_cycle_type", "W"));
      // Newton's solves end at Eisenstat-Walker's tolerance, relative to Newton's residual: the
      // true residual, not CG's preconditioned one. On the clamped plate (hinge, 1e5 unknowns)
      // a preconditioned reduction to 1e-8 took 41 iterations for the same Newton step as 26
      // to a true 1e-2 (the membrane part of the residual weighs little in the preconditioned
      // norm); with EW's default tolerances on the preconditioned norm the first step left a
      // residual 255 times |F0| and Newton took 12 iterations.
      if (!c.model.linear && !user_ksp && !minres) {
        PetscCall(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
        if (gmres) PetscCall(KSPSetPCSide(ksp, PC_RIGHT));
      }
    }
  }
  if (bddc_) { // -solver bddc or -pc_type bddc: the subdomain problems factored by MUMPS
    PetscCall(default_option("-pc_bddc_dirichlet_pc_factor_mat_solver_type", MATSOLVERMUMPS));
    PetscCall(default_option("-pc_bddc_neumann_pc_factor_mat_solver_type", MATSOLVERMUMPS));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LinearSolver::pre_solve(KSP ksp, Vec b, Vec x, void *ctx) {
  auto *s = static_cast<LinearSolver *>(ctx);
  PetscFunctionBeginUser;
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
    s->reuse_next_ = r > 0 && rate >= s->fresh_rate_ / 1.5;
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
  path_ = user_chose_solver() ? "user" : direct_ ? "direct" : bddc_ ? "bddc" : "iterative";
  if (path_ == "user") reason_ = "PETSc options (-ksp_type, -pc_type) chose the solver";
  // Factor reuse needs a Krylov method around the factorization ...
  factor_reuse_ = reuse_ && factored && std::strcmp(ksptype, KSPPREONLY) != 0;
  reuse_next_ = false;
  // ... and so does preconditioner reuse on the iterative and bddc paths (thinshell's choice).
  rate_reuse_ = reuse_ && !factored && (path_ == "iterative" || path_ == "bddc");
  // The user's -snes_lag_preconditioner decides instead.
  PetscBool lag = PETSC_FALSE;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, "-snes_lag_preconditioner", &lag));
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
  if (mumps) PetscCall(default_mumps_workspace(nullptr));
  inertia_ = cholesky && mumps;
  if (inertia_ && size > 1) {
    // MUMPS computes the inertia of its root front only without ScaLAPACK.
    PetscBool set;
    PetscCall(PetscOptionsHasName(nullptr, nullptr, "-mat_mumps_icntl_13", &set));
    if (!set) PetscCall(PetscOptionsSetValue(nullptr, "-mat_mumps_icntl_13", "1"));
    PetscInt v = 1;
    if (set) PetscCall(PetscOptionsGetInt(nullptr, nullptr, "-mat_mumps_icntl_13", &v, nullptr));
    if (v != 1) {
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
                          : std::string("iterative: ") + ksptype + " + " + pctype +
                                (rate_reuse_ ? ", setup reused within a load step" : "");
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
                       {"krylov_iterations", json::integer(krylov_its_)}});
}

PetscErrorCode LinearSolver::negative_eigenvalues(KSP ksp, PetscInt *negative) const {
  PC pc;
  Mat F;
  PetscFunctionBeginUser;
  PetscCheck(inertia_, PetscObjectComm(reinterpret_cast<PetscObject>(ksp)), PETSC_ERR_ORDER,
             "LinearSolver: no inertia (%s)", inertia_note_.c_str());
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCFactorGetMatrix(pc, &F));
  PetscCall(MatGetInertia(F, negative, nullptr, nullptr)); // zero pivots need ICNTL(24)
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {

// The operator of lowest_eigenvalues: y = A x + (shift - 1) (1 - m) x, m the free mask: A with
// its constrained (identity) rows and columns moved to the eigenvalue `shift`, above the part of
// the spectrum the eigensolver looks for.
struct ShiftedOperator {
  Mat A;
  Vec fixed; // 1 - m
  Vec work;
  double shift;
  PC pc;     // the path's preconditioner (of A), or its factorization
  Mat shell; // the matrix-free operator on this context
};

// y = A x + (shift - 1) (1 - m) x.
PetscErrorCode shifted_mult(Mat S, Vec x, Vec y) {
  ShiftedOperator *op;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(S, &op));
  PetscCall(MatMult(op->A, x, y));
  PetscCall(VecPointwiseMult(op->work, op->fixed, x));
  PetscCall(VecAXPY(y, op->shift - 1.0, op->work));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The path's preconditioner (or factorization) of the shifted operator: ksp's PC on the free
// dofs, 1/shift on the constrained ones (where A is the identity, and its PC nearly so).
PetscErrorCode apply_shifted_pc(const ShiftedOperator &op, Vec x, Vec y) {
  PetscFunctionBeginUser;
  PetscCall(PCApply(op.pc, x, y));
  PetscCall(VecPointwiseMult(op.work, op.fixed, y));
  PetscCall(VecAXPY(y, -1.0, op.work));
  PetscCall(VecPointwiseMult(op.work, op.fixed, x));
  PetscCall(VecAXPY(y, 1.0 / op.shift, op.work));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// As the preconditioner of lowest_eigenvalues' eigensolver (a PCSHELL) ...
PetscErrorCode shifted_pc_apply(PC pc, Vec x, Vec y) {
  ShiftedOperator *op;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &op));
  PetscCall(apply_shifted_pc(*op, x, y));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// ... and as the operator of eigenvalue_nearest_zero (a MATSHELL: the factored inverse).
PetscErrorCode inverse_mult(Mat T, Vec x, Vec y) {
  ShiftedOperator *op;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(T, &op));
  PetscCall(apply_shifted_pc(*op, x, y));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The shifted operator's pieces for A, ksp's preconditioner and the free mask, and op->shell, a
// symmetric matrix-free operator whose product is `mult`. Free with destroy_shifted.
PetscErrorCode make_shifted(Mat A, KSP ksp, Vec free_mask, PetscErrorCode (*mult)(Mat, Vec, Vec),
                            ShiftedOperator *op) {
  PetscInt m, M;
  PetscFunctionBeginUser;
  op->A = A;
  PetscCall(KSPGetPC(ksp, &op->pc));
  PetscCall(VecDuplicate(free_mask, &op->fixed));
  PetscCall(VecDuplicate(free_mask, &op->work));
  PetscCall(MatGetDiagonal(A, op->work));
  PetscCall(VecPointwiseMult(op->work, op->work, free_mask));
  PetscReal dmax;
  PetscCall(VecNorm(op->work, NORM_INFINITY, &dmax));
  op->shift = dmax > 0 ? 2.0 * dmax : 1.0;
  PetscCall(VecSet(op->fixed, 1.0));
  PetscCall(VecAXPY(op->fixed, -1.0, free_mask));
  PetscCall(VecGetLocalSize(free_mask, &m));
  PetscCall(VecGetSize(free_mask, &M));
  PetscCall(MatCreateShell(PetscObjectComm(reinterpret_cast<PetscObject>(ksp)), m, m, M, M, op,
                           &op->shell));
  PetscCall(MatShellSetOperation(op->shell, MATOP_MULT, reinterpret_cast<void (*)(void)>(mult)));
  PetscCall(MatSetOption(op->shell, MAT_SYMMETRIC, PETSC_TRUE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode destroy_shifted(ShiftedOperator *op) {
  PetscFunctionBeginUser;
  PetscCall(MatDestroy(&op->shell));
  PetscCall(VecDestroy(&op->fixed));
  PetscCall(VecDestroy(&op->work));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// A symmetric eigenproblem on the operator T: `nev` eigenvalues of the kind `which` by `type`.
PetscErrorCode create_hep(MPI_Comm comm, Mat T, EPSType type, EPSWhich which, PetscInt nev,
                          double tol, PetscInt max_it, EPS *eps) {
  PetscFunctionBeginUser;
  PetscCall(EPSCreate(comm, eps));
  PetscCall(EPSSetOperators(*eps, T, nullptr));
  PetscCall(EPSSetProblemType(*eps, EPS_HEP));
  PetscCall(EPSSetType(*eps, type));
  PetscCall(EPSSetWhichEigenpairs(*eps, which));
  PetscCall(EPSSetDimensions(*eps, nev, PETSC_DEFAULT, PETSC_DEFAULT));
  PetscCall(EPSSetTolerances(*eps, tol, max_it));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

// Lanczos (SLEPc's Krylov-Schur) on the inverse: the largest eigenvalue in magnitude of A^-1
// (ksp's factorization) on the free dofs is 1 / the eigenvalue of A nearest zero; reported as
// the Rayleigh quotient of its eigenvector with A. Inverse
// iteration, used before, converges at the rate |mu_1 / mu_2|: on the clamped plate (h = 0.05,
// the two lowest eigenvalues 6 % apart) its 12 iterations stopped 21 % above the eigenvalue
// (0.191 against 0.158, Jacobi-Davidson and LOBPCG agreeing to 1e-11). Warm-started from the
// last call (the tangent changes little from one step to the next).
PetscErrorCode LinearSolver::eigenvalue_nearest_zero(KSP ksp, Mat A, Vec free_mask, Vec *warm,
                                                     double *mu) const {
  MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(ksp));
  ShiftedOperator op;
  PetscFunctionBeginUser;
  PetscCall(make_shifted(A, ksp, free_mask, inverse_mult, &op));
  EPS eps;
  // A basis of 6 and 1e-6 on the eigenvector (the Rayleigh quotient with A below is accurate to
  // about its square): 6 solves with the factorization where SLEPc's defaults (a basis of 16,
  // 1e-8) took 16, the same eigenvalues to 1.3e-9 and the same limit points (the hinged roof's
  // 39 steps: 896 against 1286 solves in all; the plate, Scordelis-Lo, the pinched hemisphere:
  // 6-7 against 16-17). At 1e6 unknowns a solve costs about 0.8 s.
  PetscCall(create_hep(comm, op.shell, EPSKRYLOVSCHUR, EPS_LARGEST_MAGNITUDE, 1, 1e-6, 200, &eps));
  PetscCall(EPSSetDimensions(eps, 1, 6, PETSC_DEFAULT));
  if (*warm) PetscCall(EPSSetInitialSpace(eps, 1, warm));
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));
  PetscErrorCode ierr = EPSSolve(eps);
  PetscCall(PetscPopErrorHandler());
  PetscInt nconv = 0;
  if (ierr == PETSC_SUCCESS) PetscCall(EPSGetConverged(eps, &nconv));
  *mu = std::nan("");
  if (nconv > 0) {
    PetscScalar t;
    if (!*warm) PetscCall(VecDuplicate(free_mask, warm));
    PetscCall(EPSGetEigenpair(eps, 0, &t, nullptr, *warm, nullptr));
    // The Rayleigh quotient with A itself: the factorization may be of an earlier Newton
    // iterate (factor reuse), A is the tangent at the last one.
    PetscCall(VecPointwiseMult(*warm, *warm, free_mask));
    PetscCall(MatMult(A, *warm, op.work));
    PetscScalar xax, xx;
    PetscCall(VecDot(*warm, op.work, &xax));
    PetscCall(VecDot(*warm, *warm, &xx));
    if (PetscRealPart(xx) > 0) *mu = PetscRealPart(xax) / PetscRealPart(xx);
  }
  PetscCall(EPSDestroy(&eps));
  PetscCall(destroy_shifted(&op));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// LOBPCG (Knyazev) minimizes the Rayleigh quotient over a block, Jacobi-Davidson (SLEPc's
// EPSJD) grows a search space from corrections; both are preconditioned here by a few MINRES
// iterations with the path's own preconditioner. Measured (docs/SCALING.md, "Stability without
// a factorization"): LOBPCG is the cheaper on shells but broke down on the clamped plate (LAPACK
// sygvd: a Gram matrix not positive definite), Jacobi-Davidson converged everywhere it was
// tried: LOBPCG first, Jacobi-Davidson after a breakdown or an unconverged LOBPCG. The shift of
// the constrained dofs: twice the largest diagonal entry of A on the free dofs, above every
// eigenvalue of interest (the lowest few of a stiffness matrix are orders of magnitude below its
// diagonal).
PetscErrorCode LinearSolver::lowest_eigenvalues(KSP ksp, Mat A, Vec free_mask,
                                                std::vector<Vec> *warm,
                                                LowestEigenvalues *out) const {
  MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(ksp));
  ShiftedOperator op;
  PetscInt M;
  PetscFunctionBeginUser;
  *out = LowestEigenvalues();
  PetscCall(make_shifted(A, ksp, free_mask, shifted_mult, &op));
  PetscCall(VecGetSize(free_mask, &M));
  const PetscInt nev = std::min<PetscInt>(stability_modes_, M);
  // LOBPCG first (the cheaper on shells: the hinged roof at h = 8 in 232 s against more than 8
  // minutes for 12 of its 39 steps with Jacobi-Davidson), Jacobi-Davidson when it breaks down
  // or does not converge (LAPACK sygvd on the clamped plate: a Gram matrix not positive
  // definite). A breakdown inside SLEPc is a failed attempt, not a failed run: caught.
  const EPSType methods[] = {EPSLOBPCG, EPSJD};
  const std::vector<Vec> start(*warm);
  std::vector<Vec> best;
  out->iterations = 0;
  for (EPSType method : methods) {
    EPS eps;
    ST st;
    KSP sk;
    PC spc;
    // Relative to |lambda|: the sign of each eigenvalue is certain (|error| <= |residual|), its
    // value accurate to about the square of the tolerance.
    PetscCall(create_hep(comm, op.shell, method, EPS_SMALLEST_REAL, nev, 1e-3, 500, &eps));
    PetscCall(EPSGetST(eps, &st));
    PetscCall(STSetType(st, STPRECOND));
    // The preconditioner (LOBPCG) or the correction equation (Jacobi-Davidson): up to 30 MINRES
    // iterations (any sign of the tangent) with the path's preconditioner, to 1e-2; one V-cycle
    // alone is too weak where the Newton solves need hundreds of iterations (LOBPCG on the roof:
    // unconverged after 500 iterations).
    PetscCall(STGetKSP(st, &sk));
    PetscCall(KSPSetType(sk, KSPMINRES));
    PetscCall(KSPSetTolerances(sk, 1e-2, 1e-50, PETSC_DEFAULT, 30));
    PetscCall(KSPGetPC(sk, &spc));
    PetscCall(PCSetType(spc, PCSHELL));
    PetscCall(PCShellSetContext(spc, &op));
    PetscCall(PCShellSetApply(spc, shifted_pc_apply));
    if (!start.empty()) {
      std::vector<Vec> v(start);
      PetscCall(EPSSetInitialSpace(eps, static_cast<PetscInt>(v.size()), v.data()));
    }
    PetscCall(EPSSetOptionsPrefix(eps, "stability_"));
    PetscCall(EPSSetFromOptions(eps));
    if (!eigen_options_checked_) PetscCall(check_unused_options(comm, true));
    eigen_options_checked_ = true;
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));
    const PetscErrorCode ierr = EPSSolve(eps);
    PetscCall(PetscPopErrorHandler());
    PetscInt nconv = 0, its = 0;
    if (ierr == PETSC_SUCCESS) {
      PetscCall(EPSGetConverged(eps, &nconv));
      PetscCall(EPSGetIterationNumber(eps, &its));
    }
    out->iterations += static_cast<int>(its);
    nconv = std::min(nconv, nev);
    if (nconv > static_cast<PetscInt>(best.size())) { // the better attempt's eigenpairs
      for (Vec &v : best)
        PetscCall(VecDestroy(&v));
      best.clear();
      out->values.clear();
      for (PetscInt i = 0; i < nconv; ++i) {
        PetscScalar kr;
        Vec x;
        PetscCall(VecDuplicate(free_mask, &x));
        PetscCall(EPSGetEigenpair(eps, i, &kr, nullptr, x, nullptr));
        out->values.push_back(PetscRealPart(kr));
        best.push_back(x);
      }
    }
    PetscCall(EPSDestroy(&eps));
    if (nconv >= nev) break;
  }
  out->converged = static_cast<PetscInt>(out->values.size()) >= nev;
  if (!best.empty()) {
    for (Vec &v : *warm)
      PetscCall(VecDestroy(&v));
    *warm = best;
  }
  std::sort(out->values.begin(), out->values.end());
  PetscCall(destroy_shifted(&op));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
