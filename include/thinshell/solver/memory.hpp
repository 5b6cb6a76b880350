// What a run needs in memory against what the machine has: checked before any assembly, and
// used by the linear-solver policy to choose between the direct and the iterative path.
#pragma once

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/case/case.hpp"

#include <petscksp.h>

namespace thinshell {

enum class FactorKind { None, Cholesky, LU };

/// What a run needs in memory (estimate, bytes per machine) against what it may use.
struct MemoryEstimate {
  double matrix_nonzeros = 0; ///< of the Jacobian, global
  double needed = 0;          ///< bytes on the most loaded machine
  double limit = 0;           ///< bytes that machine may use (MemAvailable or -memory_limit)
  bool direct = false;        ///< a direct factorization (LU or Cholesky) is counted
  FactorKind factor = FactorKind::None;
  /// needed / predicted_memory of the whole run: the share of the most loaded machine, so that
  /// a prediction for another size is predicted_memory(...) * machine_share.
  double machine_share = 1;
};

/// MemAvailable of /proc/meminfo in bytes, or a negative number when it cannot be read.
double mem_available();

/// Predicted memory of the whole run in bytes, over all ranks (fitted to peak RSS on this
/// machine: MUMPS LU about 640 n ln n bytes, Cholesky 0.65 of that, 17 % more in total on several
/// ranks; iterative: the matrix, a multigrid hierarchy of about three times its size and a few
/// dozen vectors; 60 MB per rank for PETSc, MPI and the libraries).
double predicted_memory(double unknowns, double nonzeros, int ranks, FactorKind factor);

/// The largest number of unknowns whose predicted memory, scaled like the estimate m of a mesh
/// of `unknowns` (its nonzeros per unknown, its machine share), fits m's limit; +inf when the
/// limit is not known (the accuracy loop's default -accuracy_max_unknowns).
double largest_fitting(const MemoryEstimate &m, PetscInt unknowns, int ranks);

/// The estimate for the assembler's matrix and the factor kind, on the machine with the least
/// room (ranks on one machine share its memory; its limit is MemAvailable of /proc/meminfo, or
/// -memory_limit). Collective.
PetscErrorCode estimate_memory(const Case &c, const Assembler &assembler, FactorKind factor,
                               MemoryEstimate *est);

/// The estimate for the PC of ksp (its factor kind: LU, Cholesky or none). Collective.
PetscErrorCode estimate_memory(const Case &c, const Assembler &assembler, KSP ksp,
                               MemoryEstimate *est);

/// The estimate for the PC of ksp, and a user error saying what to try when it would not fit.
/// Collective; before any assembly.
PetscErrorCode check_memory(const Case &c, const Assembler &assembler, KSP ksp,
                            MemoryEstimate *est = nullptr);

} // namespace thinshell
