// What can be asked of the tangent stiffness about stability (LinearSolver, the solver layer):
// the inertia of its factorization (negative eigenvalues), the eigenvalue nearest zero (Lanczos on
// the factored inverse), and without a factorization the lowest eigenvalues (LOBPCG or
// Jacobi-Davidson with the path's preconditioner, SLEPc). The constrained rows and columns of
// the tangent are those of the identity: each solve shifts them out of the way.
#include "thinshell/solver/linear_solver.hpp"

#include <slepceps.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace thinshell {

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
    if (!eigen_options_checked_ && options_check_) PetscCall(options_check_(false));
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
