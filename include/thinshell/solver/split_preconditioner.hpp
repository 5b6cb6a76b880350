// The default model's preconditioner on the iterative path: a symmetric block Gauss-Seidel sweep
// over the displacements (u) and the edge rotations (r),
//
//   y_u  = B_u^-1 x_u,
//   y_r  = B_r^-1 (x - A y)_r,
//   y_u += B_u^-1 (x - A y)_u,
//
// with B_u algebraic multigrid on A_uu (options -fieldsplit_u_*, near null space the rigid-body
// modes composed on the u index set as "nearnullspace") and B_r symmetric SOR on A_rr
// (-fieldsplit_r_*). It is PCFieldSplit's symmetric_multiplicative composition, except that the
// residuals come from the whole operator's product: PCFieldSplit keeps a copy of the rows of A
// for each field (about one more A), this keeps only the diagonal blocks. One extra product
// with A a sweep; 1.48 against 1.86 GB a rank on the plate at 1e6 unknowns (docs/SCALING.md).
#pragma once

#include "thinshell/petsc_compat.hpp"

#include <petscksp.h>

namespace thinshell {

/// Make pc (of the operator pc's KSP sets) the split sweep over the index sets u and r (which
/// partition the rows; each rank's part of each contiguous). The sub-solvers take their options
/// under pc's prefix followed by fieldsplit_u_ and fieldsplit_r_ (KSPPREONLY by default).
PetscErrorCode split_preconditioner_set(PC pc, IS u, IS r);

/// Free the sweep's setup (the diagonal blocks, the sub-solvers' hierarchies); the next setup, or
/// the next application, rebuilds it from pc's operators.
PetscErrorCode split_preconditioner_release(PC pc);

/// pc is a split sweep that split_preconditioner_set made.
bool is_split_preconditioner(PC pc);

} // namespace thinshell
