// The near null space of the tangent stiffness: the six rigid-body modes of the shell (three
// translations, three rotations about the centroid), which algebraic multigrid needs to build
// coarse spaces for a vector problem. The edge rotations of the morley model do not change under
// a rigid motion (they are measured against the triangles' own normals): 0 in every mode.
#include "thinshell/assembly/assembler.hpp"

#include <array>

namespace thinshell {

PetscErrorCode Assembler::rigid_body_modes(std::vector<Vec> &modes) const {
  const LocalMesh &m = model_->mesh();
  PetscFunctionBeginUser;
  // Centroid of the owned vertices over all ranks.
  double c[4] = {0, 0, 0, static_cast<double>(m.num_owned)};
  for (int v = 0; v < m.num_owned; ++v)
    for (int d = 0; d < 3; ++d)
      c[d] += m.x[v][d];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, c, 4, MPI_DOUBLE, MPI_SUM, m.comm));
  for (int d = 0; d < 3; ++d)
    c[d] /= c[3];
  modes.assign(6, nullptr);
  for (int k = 0; k < 6; ++k) {
    PetscCall(create_vector(&modes[k]));
    PetscScalar *a;
    PetscCall(VecGetArray(modes[k], &a));
    for (int v = 0; v < m.num_owned; ++v) {
      const std::array<double, 3> x = {m.x[v][0] - c[0], m.x[v][1] - c[1], m.x[v][2] - c[2]};
      const PetscInt p = nodes_.plocal(v);
      if (k < 3) {
        a[p + k] = 1.0;
      } else {
        // e_r x x, r = k - 3
        const int r = k - 3, i = (r + 1) % 3, j = (r + 2) % 3;
        a[p + i] = -x[j];
        a[p + j] = x[i];
      }
    }
    PetscCall(VecRestoreArray(modes[k], &a));
  }
  // Orthonormal (modified Gram-Schmidt), as MatNullSpaceCreate wants them.
  for (int k = 0; k < 6; ++k) {
    for (int j = 0; j < k; ++j) {
      PetscScalar d;
      PetscCall(VecDot(modes[k], modes[j], &d));
      PetscCall(VecAXPY(modes[k], -d, modes[j]));
    }
    PetscReal n;
    PetscCall(VecNormalize(modes[k], &n));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::attach_near_null_space() {
  std::vector<Vec> modes;
  MatNullSpace nsp;
  PetscFunctionBeginUser;
  PetscCall(rigid_body_modes(modes));
  PetscCall(MatNullSpaceCreate(model_->mesh().comm, PETSC_FALSE,
                               static_cast<PetscInt>(modes.size()), modes.data(), &nsp));
  PetscCall(MatSetNearNullSpace(J_, nsp));
  if (P_) PetscCall(MatSetNearNullSpace(P_, nsp));
  PetscCall(MatNullSpaceDestroy(&nsp));
  for (Vec &v : modes)
    PetscCall(VecDestroy(&v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::field_splits(IS *u, IS *r) const {
  const LocalMesh &m = model_->mesh();
  PetscInt start;
  Vec probe;
  PetscFunctionBeginUser;
  PetscCall(create_vector(&probe));
  PetscCall(VecGetOwnershipRange(probe, &start, nullptr));
  PetscCall(VecDestroy(&probe));
  const PetscInt nu = 3 * nodes_.no, nr = nodes_.neo;
  PetscCall(ISCreateStride(m.comm, nu, start, 1, u));
  PetscCall(ISCreateStride(m.comm, nr, start + nu, 1, r));
  PetscCall(ISSetBlockSize(*u, 3));
  // The rigid-body modes restricted to the displacements (their edge entries are 0).
  std::vector<Vec> full, modes(6);
  PetscCall(rigid_body_modes(full));
  for (int k = 0; k < 6; ++k) {
    Vec sub;
    PetscCall(VecGetSubVector(full[k], *u, &sub));
    PetscCall(VecDuplicate(sub, &modes[k]));
    PetscCall(VecCopy(sub, modes[k]));
    PetscCall(VecRestoreSubVector(full[k], *u, &sub));
    PetscCall(VecDestroy(&full[k]));
  }
  MatNullSpace nsp;
  PetscCall(MatNullSpaceCreate(m.comm, PETSC_FALSE, 6, modes.data(), &nsp));
  PetscCall(PetscObjectCompose(reinterpret_cast<PetscObject>(*u), "nearnullspace",
                               reinterpret_cast<PetscObject>(nsp)));
  PetscCall(MatNullSpaceDestroy(&nsp));
  for (Vec &v : modes)
    PetscCall(VecDestroy(&v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
