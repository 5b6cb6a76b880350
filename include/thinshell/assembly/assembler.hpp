// Energy, gradient (Vec) and Hessian (MatMPIAIJ, block size 3) of a Model over all ranks, with
// exact preallocation from the stencil graph. The only layer that sees PETSc vectors and
// matrices of the whole problem.
//
// Dof layout: vertex with global number g has dofs 3 g + c (c = x, y, z); each rank owns the
// rows of its owned vertices. Constrained dofs (supports) are eliminated symmetrically: the
// energy and residual are evaluated with those dofs at their prescribed values, their residual
// rows are u_i - lambda u_bar_i, and their Jacobian rows and columns are those of the identity.
#pragma once

#include "thinshell/model/model.hpp"

#include <petscmat.h>
#include <petscvec.h>

namespace thinshell {

class Assembler {
public:
  ~Assembler();
  /// Layout, ghost scatter, local-to-global map and the preallocated matrix. Collective.
  PetscErrorCode setup(const Model &model);

  /// A vector of the global layout (displacement or residual), ghosted.
  PetscErrorCode create_vector(Vec *v) const;
  Mat matrix() const { return J_; }

  /// Total potential energy at u (constraints imposed at lambda). Collective.
  PetscErrorCode energy(Vec u, double lambda, double *E, EnergyParts *parts = nullptr);
  /// Residual F = dE/du (constrained rows: u_i - lambda u_bar_i). Collective.
  PetscErrorCode residual(Vec u, double lambda, Vec F);
  /// Jacobian dF/du into J (same pattern every time: no new nonzeros). Collective.
  PetscErrorCode jacobian(Vec u, double lambda, Mat J);
  /// The displacement of every local vertex (owned and ghosts), constraints imposed. Collective.
  PetscErrorCode local_values(Vec u, double lambda, std::vector<double> &local);
  /// Set the constrained owned dofs of u to their values at lambda.
  PetscErrorCode impose_constraints(Vec u, double lambda) const;

  double assembly_seconds() const { return assembly_seconds_; }
  PetscInt global_dofs() const { return 3 * model_->mesh().global_vertices; }

  /// The matrix layout seen from this rank: where each block of an owned block row lives in the
  /// local CSR arrays of the diagonal and off-diagonal parts. Public for the element sink.
  struct CsrLayout {
    std::vector<PetscInt> ia_d, ja_d, ia_o, ja_o; ///< CSR of the diagonal / off-diagonal parts
    std::vector<PetscInt> bcol; ///< per ghost vertex: compressed column of its x dof, or -1
  };

private:
  PetscErrorCode gather_local(Vec u, double lambda);
  PetscErrorCode insert_pattern(const std::vector<std::vector<PetscInt>> &cols);
  PetscErrorCode build_layout();

  const Model *model_ = nullptr;
  Vec work_ = nullptr; ///< ghosted work vector
  Mat J_ = nullptr;
  ISLocalToGlobalMapping l2g_ = nullptr;
  std::vector<double> ulocal_, glocal_;
  std::vector<char> constrained_; ///< per local dof
  CsrLayout layout_;
  double assembly_seconds_ = 0.0;
};

} // namespace thinshell
