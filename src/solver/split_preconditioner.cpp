#include "thinshell/solver/split_preconditioner.hpp"

#include <cstring>

namespace thinshell {
namespace {

constexpr const char *kName = "thinshell split";

struct Split {
  IS u = nullptr, r = nullptr;
  Mat Auu = nullptr, Arr = nullptr; // the diagonal blocks of the preconditioning matrix
  KSP ku = nullptr, kr = nullptr;
  Vec t = nullptr, wu = nullptr, wr = nullptr; // work: a residual, a correction per field
};

PetscErrorCode get(PC pc, Split **s) {
  void *ctx = nullptr;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &ctx));
  *s = static_cast<Split *>(ctx);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode setup(PC pc) {
  Split *s = nullptr;
  Mat P;
  PetscFunctionBeginUser;
  PetscCall(get(pc, &s));
  PetscCall(PCGetOperators(pc, nullptr, &P));
  const MatReuse reuse = s->Auu ? MAT_REUSE_MATRIX : MAT_INITIAL_MATRIX;
  PetscCall(MatCreateSubMatrix(P, s->u, s->u, reuse, &s->Auu));
  PetscCall(MatCreateSubMatrix(P, s->r, s->r, reuse, &s->Arr));
  if (reuse == MAT_INITIAL_MATRIX) {
    PetscObject nsp = nullptr;
    PetscCall(PetscObjectQuery(reinterpret_cast<PetscObject>(s->u), "nearnullspace", &nsp));
    if (nsp) PetscCall(MatSetNearNullSpace(s->Auu, reinterpret_cast<MatNullSpace>(nsp)));
  }
  if (!s->t) {
    PetscCall(MatCreateVecs(P, nullptr, &s->t));
    PetscCall(MatCreateVecs(s->Auu, nullptr, &s->wu));
    PetscCall(MatCreateVecs(s->Arr, nullptr, &s->wr));
  }
  PetscCall(KSPSetOperators(s->ku, s->Auu, s->Auu));
  PetscCall(KSPSetOperators(s->kr, s->Arr, s->Arr));
  PetscCall(KSPSetUp(s->ku));
  PetscCall(KSPSetUp(s->kr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// y_f += B_f^-1 x_f.
PetscErrorCode solve_add(PC pc, KSP k, IS f, Vec x, Vec y, Vec w) {
  Vec xf, yf;
  PetscFunctionBeginUser;
  PetscCall(VecGetSubVector(x, f, &xf));
  PetscCall(KSPSolve(k, xf, w));
  PetscCall(KSPCheckSolve(k, pc, w));
  PetscCall(VecRestoreSubVector(x, f, &xf));
  PetscCall(VecGetSubVector(y, f, &yf));
  PetscCall(VecAXPY(yf, 1.0, w));
  PetscCall(VecRestoreSubVector(y, f, &yf));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode apply(PC pc, Vec x, Vec y) {
  Split *s = nullptr;
  Mat A;
  PetscFunctionBeginUser;
  PetscCall(get(pc, &s));
  if (!s->Auu) PetscCall(setup(pc)); // released since the last setup
  PetscCall(PCGetOperators(pc, &A, nullptr));
  PetscCall(VecSet(y, 0.0));
  PetscCall(solve_add(pc, s->ku, s->u, x, y, s->wu));
  PetscCall(MatMult(A, y, s->t)); // t = x - A y
  PetscCall(VecAYPX(s->t, -1.0, x));
  PetscCall(solve_add(pc, s->kr, s->r, s->t, y, s->wr));
  PetscCall(MatMult(A, y, s->t));
  PetscCall(VecAYPX(s->t, -1.0, x));
  PetscCall(solve_add(pc, s->ku, s->u, s->t, y, s->wu));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode view(PC pc, PetscViewer v) {
  Split *s = nullptr;
  PetscBool ascii;
  PetscInt nu, nr;
  PetscFunctionBeginUser;
  PetscCall(get(pc, &s));
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(v), PETSCVIEWERASCII, &ascii));
  if (!ascii) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(ISGetSize(s->u, &nu));
  PetscCall(ISGetSize(s->r, &nr));
  PetscCall(PetscViewerASCIIPrintf(
      v,
      "field split, symmetric block Gauss-Seidel (u, r, u), residuals from the operator: "
      "displacements u (%" PetscInt_FMT " rows), edge rotations r (%" PetscInt_FMT " rows)\n",
      nu, nr));
  PetscCall(PetscViewerASCIIPushTab(v));
  PetscCall(PetscViewerASCIIPrintf(v, "split u:\n"));
  PetscCall(KSPView(s->ku, v));
  PetscCall(PetscViewerASCIIPrintf(v, "split r:\n"));
  PetscCall(KSPView(s->kr, v));
  PetscCall(PetscViewerASCIIPopTab(v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The setup: the sub-solvers and the diagonal blocks.
PetscErrorCode free_setup(Split *s) {
  PetscFunctionBeginUser;
  PetscCall(KSPDestroy(&s->ku));
  PetscCall(KSPDestroy(&s->kr));
  PetscCall(MatDestroy(&s->Auu));
  PetscCall(MatDestroy(&s->Arr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode destroy(PC pc) {
  Split *s = nullptr;
  PetscFunctionBeginUser;
  PetscCall(get(pc, &s));
  if (!s) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(free_setup(s));
  PetscCall(VecDestroy(&s->t));
  PetscCall(VecDestroy(&s->wu));
  PetscCall(VecDestroy(&s->wr));
  PetscCall(ISDestroy(&s->u));
  PetscCall(ISDestroy(&s->r));
  delete s;
  PetscCall(PCShellSetContext(pc, nullptr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode sub_solver(PC pc, const char *field, KSP *k) {
  const char *prefix = nullptr;
  PetscFunctionBeginUser;
  PetscCall(KSPCreate(PetscObjectComm(reinterpret_cast<PetscObject>(pc)), k));
  PetscCall(PetscObjectIncrementTabLevel(reinterpret_cast<PetscObject>(*k),
                                         reinterpret_cast<PetscObject>(pc), 1));
  PetscCall(KSPSetType(*k, KSPPREONLY));
  PetscCall(PCGetOptionsPrefix(pc, &prefix));
  PetscCall(KSPSetOptionsPrefix(*k, prefix));
  PetscCall(KSPAppendOptionsPrefix(*k, field));
  PetscCall(KSPSetFromOptions(*k));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The two sub-solvers, configured from the options.
PetscErrorCode sub_solvers(PC pc, Split *s) {
  PetscFunctionBeginUser;
  PetscCall(sub_solver(pc, "fieldsplit_u_", &s->ku));
  PetscCall(sub_solver(pc, "fieldsplit_r_", &s->kr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

PetscErrorCode split_preconditioner_set(PC pc, IS u, IS r) {
  PetscFunctionBeginUser;
  PetscCall(PCSetType(pc, PCSHELL));
  auto *s = new Split;
  PetscCall(PetscObjectReference(reinterpret_cast<PetscObject>(u)));
  PetscCall(PetscObjectReference(reinterpret_cast<PetscObject>(r)));
  s->u = u;
  s->r = r;
  PetscCall(PCShellSetContext(pc, s));
  PetscCall(PCShellSetName(pc, kName));
  PetscCall(PCShellSetSetUp(pc, setup));
  PetscCall(PCShellSetApply(pc, apply));
  PetscCall(PCShellSetView(pc, view));
  PetscCall(PCShellSetDestroy(pc, destroy));
  PetscCall(sub_solvers(pc, s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode split_preconditioner_release(PC pc) {
  Split *s = nullptr;
  PetscFunctionBeginUser;
  PetscCall(get(pc, &s));
  if (!s) PetscFunctionReturn(PETSC_SUCCESS);
  // New sub-solvers (KSPReset leaves GAMG's level solvers holding the old levels' sizes).
  PetscCall(free_setup(s));
  PetscCall(sub_solvers(pc, s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool is_split_preconditioner(PC pc) {
  PetscBool shell = PETSC_FALSE;
  if (PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCSHELL, &shell) || !shell)
    return false;
  const char *name = nullptr;
  if (PCShellGetName(pc, &name) || !name) return false;
  return std::strcmp(name, kName) == 0;
}

} // namespace thinshell
