// Quasi-static equilibrium: SNES Newton (objective = total potential energy where every load is
// conservative), load stepping with automatic cutback, a report per step on rank 0.
#pragma once

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/io/output.hpp"

#include <petscsnes.h>

namespace thinshell {

struct SolveOutcome {
  bool converged = false;
  std::string message;           ///< what failed and what to try ("" on success)
  std::vector<StepRecord> steps; ///< every load step tried that converged, and the last failure
  double solve_seconds = 0;      ///< wall time in SNESSolve (assembly included)
};

class StaticSolver {
public:
  ~StaticSolver();
  /// SNES with thinshell's defaults (newtonls, direct MUMPS solve), then the user's PETSc
  /// options. Collective.
  PetscErrorCode setup(const Case &c, Model &model, Assembler &assembler);
  /// Run the load steps from the rest state; each converged step is written by writer (may be
  /// null) and appended to out.steps. Collective.
  PetscErrorCode solve(ResultWriter *writer, SolveOutcome &out);
  Vec solution() const { return u_; }

private:
  static PetscErrorCode form_function(SNES, Vec u, Vec F, void *ctx);
  static PetscErrorCode form_jacobian(SNES, Vec u, Mat J, Mat P, void *ctx);
  static PetscErrorCode form_objective(SNES, Vec u, PetscReal *E, void *ctx);
  static PetscErrorCode energy_line_search(SNESLineSearch ls, void *ctx);
  PetscErrorCode record_step(double lambda, int iterations, bool converged, StepRecord &rec);

  const Case *case_ = nullptr;
  Model *model_ = nullptr;
  Assembler *assembler_ = nullptr;
  SNES snes_ = nullptr;
  Vec u_ = nullptr, r_ = nullptr;
  double lambda_ = 0.0;
};

} // namespace thinshell
