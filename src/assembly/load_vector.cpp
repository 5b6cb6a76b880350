// The load vector, the free-dof mask and the Jacobian's derivative along a linear path (for
// continuation, stability and buckling).
#include "thinshell/assembly/assembler.hpp"

#include <algorithm>
#include <cmath>

namespace thinshell {

PetscErrorCode Assembler::load_vector(Vec u, double lambda, Vec q) {
  Vec r;
  PetscFunctionBeginUser;
  const auto &vals = model_->constrained_values();
  const bool prescribed = std::any_of(vals.begin(), vals.end(), [](double v) { return v != 0; });
  PetscCall(VecDuplicate(q, &r));
  if (!prescribed) {
    // F(u, lambda) = F_int(u) - lambda f (follower loads too: linear in lambda), so
    // q = F(u, lambda) - F(u, lambda + 1), exactly.
    PetscCall(residual(u, lambda, r));
    PetscCall(residual(u, lambda + 1.0, q));
    PetscCall(VecAYPX(q, -1.0, r));
  } else {
    // The prescribed displacements enter the free rows through the internal forces: central
    // difference in lambda (the constraints are imposed at lambda +- h on the copies).
    const double h = 1e-6 * std::max(1.0, std::abs(lambda));
    PetscCall(residual(u, lambda - h, r));
    PetscCall(residual(u, lambda + h, q));
    PetscCall(VecAXPY(q, -1.0, r));
    PetscCall(VecScale(q, -0.5 / h));
  }
  PetscCall(VecDestroy(&r));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::free_mask(Vec m) const {
  PetscScalar *a;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(VecSet(m, 1.0));
  PetscCall(VecGetLocalSize(m, &n));
  PetscCall(VecGetArray(m, &a));
  for (int d : model_->constrained_dofs()) {
    const PetscInt p = petsc_local(d);
    if (p < n) a[p] = 0.0;
  }
  PetscCall(VecRestoreArray(m, &a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::path_jacobian_derivative(Vec u0, double h, Mat *D) {
  Vec w;
  PetscFunctionBeginUser;
  PetscCall(VecDuplicate(u0, &w));
  PetscCall(VecAXPBY(w, h, 0.0, u0));
  PetscCall(impose_constraints(w, h));
  PetscCall(jacobian(w, h, J_));
  PetscCall(MatDuplicate(J_, MAT_COPY_VALUES, D));
  PetscCall(VecScale(w, -1.0));
  PetscCall(impose_constraints(w, -h));
  PetscCall(jacobian(w, -h, J_));
  PetscCall(MatAXPY(*D, -1.0, J_, SAME_NONZERO_PATTERN));
  PetscCall(MatScale(*D, 0.5 / h));
  PetscCall(VecDestroy(&w));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
