#include "thinshell/solver/bordered.hpp"

#include <cmath>

namespace thinshell {

BorderedSolver::~BorderedSolver() {
  KSPDestroy(&ksp_);
  MatDestroy(&B_);
  for (Vec *v : {&X_, &R_, &xu_, &yu_, &b0_, &q0_})
    VecDestroy(v);
}

PetscErrorCode BorderedSolver::setup(Vec like) {
  PetscFunctionBeginUser;
  if (ksp_) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscObjectGetComm(reinterpret_cast<PetscObject>(like), &comm_));
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank_));
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  last_rank_ = size - 1;
  PetscInt n_global;
  PetscCall(VecGetLocalSize(like, &n_local_));
  PetscCall(VecGetSize(like, &n_global));
  const PetscInt m = n_local_ + (rank_ == last_rank_ ? 1 : 0);
  PetscCall(VecCreateMPI(comm_, m, n_global + 1, &X_));
  PetscCall(VecDuplicate(X_, &R_));
  PetscCall(VecCreateMPIWithArray(comm_, 1, n_local_, n_global, nullptr, &xu_));
  PetscCall(VecCreateMPIWithArray(comm_, 1, n_local_, n_global, nullptr, &yu_));
  PetscCall(VecDuplicate(like, &b0_));
  PetscCall(VecDuplicate(like, &q0_));
  PetscCall(MatCreateShell(comm_, m, m, n_global + 1, n_global + 1, this, &B_));
  PetscCall(MatShellSetOperation(B_, MATOP_MULT, reinterpret_cast<void (*)(void)>(mult)));
  PetscCall(KSPCreate(comm_, &ksp_));
  PetscCall(KSPSetOperators(ksp_, B_, B_));
  PetscCall(KSPSetType(ksp_, KSPGMRES));
  PetscCall(KSPSetPCSide(ksp_, PC_RIGHT));
  PetscCall(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
  PC pc;
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, this));
  PetscCall(PCShellSetApply(pc, apply));
  PetscCall(PCShellSetName(pc, "block elimination with the reused factorization"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

template <class Op> PetscErrorCode BorderedSolver::on_parts(Vec x, Vec y, Op &&op) {
  const PetscScalar *xa;
  PetscScalar *ya;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(x, &xa));
  PetscCall(VecGetArray(y, &ya));
  double xl = rank_ == last_rank_ ? PetscRealPart(xa[n_local_]) : 0.0;
  PetscCallMPI(MPI_Bcast(&xl, 1, MPI_DOUBLE, last_rank_, comm_));
  PetscCall(VecPlaceArray(xu_, xa));
  PetscCall(VecPlaceArray(yu_, ya));
  double yl = 0;
  PetscCall(op(xl, &yl));
  PetscCall(VecResetArray(xu_));
  PetscCall(VecResetArray(yu_));
  if (rank_ == last_rank_) ya[n_local_] = yl;
  PetscCall(VecRestoreArrayRead(x, &xa));
  PetscCall(VecRestoreArray(y, &ya));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode BorderedSolver::mult(Mat B, Vec x, Vec y) {
  BorderedSolver *s;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(B, &s));
  PetscCall(s->on_parts(x, y, [s](double xl, double *yl) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(MatMult(s->K_, s->xu_, s->yu_)); // K x_u - q x_l
    PetscCall(VecAXPY(s->yu_, -xl, s->q_));
    PetscScalar d;
    PetscCall(VecDot(s->xu_, s->cu_, &d)); // c_u.x_u + c_l x_l
    *yl = PetscRealPart(d) + s->cl_ * xl;
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode BorderedSolver::apply(PC pc, Vec x, Vec y) {
  BorderedSolver *s;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &s));
  PetscCall(s->on_parts(x, y, [s](double xl, double *yl) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(PCApply(s->pc0_, s->xu_, s->yu_)); // z_u' = K0^-1 x_u
    PetscScalar d;
    PetscCall(VecDot(s->yu_, s->cu_, &d));
    *yl = (xl - PetscRealPart(d)) / s->schur_; // z_l
    PetscCall(VecAXPY(s->yu_, *yl, s->b0_));   // z_u = z_u' + z_l b0
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode BorderedSolver::solve(KSP factored, long factor_id, Vec q, Vec c_u, double c_l,
                                     Vec r_u, double r_l, Vec du, double *dl, Result *res) {
  PetscFunctionBeginUser;
  *res = Result();
  PetscCall(setup(du));
  // The factor stays as it is: PCApply would otherwise factor the changed operator anew.
  PetscCall(KSPSetReusePreconditioner(factored, PETSC_TRUE));
  PetscCall(KSPGetOperators(factored, &K_, nullptr));
  PetscCall(KSPGetPC(factored, &pc0_));
  q_ = q;
  cu_ = c_u;
  cl_ = c_l;
  PetscBool same = PETSC_FALSE;
  if (factor_id == b0_factor_) PetscCall(VecEqual(q, q0_, &same));
  if (!same) {
    PetscCall(PCApply(pc0_, q, b0_));
    PetscCall(VecCopy(q, q0_));
    b0_factor_ = factor_id;
  }
  PetscScalar d;
  PetscCall(VecDot(b0_, c_u, &d));
  schur_ = c_l + PetscRealPart(d);
  // Both terms are dimensionless (c_u.b0 and c_l): zero but for round-off, the elimination is
  // undefined.
  if (!(std::abs(schur_) > 1e-14 * (std::abs(c_l) + std::abs(PetscRealPart(d))))) {
    res->singular = true;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscReal rtol, abstol, dtol;
  PetscInt maxits;
  PetscCall(KSPGetTolerances(factored, &rtol, &abstol, &dtol, &maxits));
  PetscCall(KSPSetTolerances(ksp_, rtol, abstol, dtol, maxits));
  // R = (r_u, r_l): R's n-vector part in yu_.
  PetscCall(on_parts(X_, R_, [&](double, double *yl) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(VecCopy(r_u, yu_));
    *yl = r_l;
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscCall(VecZeroEntries(X_));
  PetscCall(KSPSolve(ksp_, R_, X_));
  PetscInt its;
  PetscCall(KSPGetIterationNumber(ksp_, &its));
  PetscCall(KSPGetConvergedReason(ksp_, &res->reason));
  res->iterations = static_cast<int>(its);
  res->converged = res->reason > 0;
  // (du, dl) = X: X's n-vector part in xu_ (R, no longer needed, as the output).
  PetscCall(on_parts(X_, R_, [&](double xl, double *yl) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(VecCopy(xu_, du));
    *dl = xl;
    *yl = 0;
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
