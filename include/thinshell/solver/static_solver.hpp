// Quasi-static equilibrium: SNES Newton (objective = total potential energy where every load is
// conservative), load stepping with automatic cutback, a report per step on rank 0.
#pragma once

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/io/output.hpp"

#include <petscsnes.h>

#include <functional>

namespace thinshell {

struct SolveOutcome {
  bool converged = false;
  std::string message;           ///< what failed and what to try ("" on success)
  std::vector<StepRecord> steps; ///< every load step tried that converged, and the last failure
  double solve_seconds = 0;      ///< wall time in SNESSolve (assembly included)
  int interrupted = 0;           ///< the signal (SIGINT, SIGTERM) that stopped the run, or 0
  int restarted_steps = 0;       ///< steps taken over from -restart (the first of out.steps)
};

/// What a run needs in memory (estimate, bytes per machine) against what it may use.
struct MemoryEstimate {
  double matrix_nonzeros = 0; ///< of the Jacobian, global
  double needed = 0;          ///< bytes on the most loaded machine
  double limit = 0;           ///< bytes that machine may use (MemAvailable or -memory_limit)
  bool direct = false;        ///< a direct factorization (LU or Cholesky) is counted
};

class StaticSolver {
public:
  ~StaticSolver();
  /// SNES with thinshell's defaults (newtonls, direct MUMPS solve), then the user's PETSc
  /// options. Collective.
  PetscErrorCode setup(const Case &c, Model &model, Assembler &assembler);
  /// Estimate the memory of the run from the preallocated Jacobian and, for a direct solver,
  /// its factor (calibrated on MUMPS LU: 0.76 GB at 1e5 unknowns, 8.9 GB at 1e6 on one rank,
  /// growing like n log n), and compare it with MemAvailable of each machine (or -memory_limit):
  /// a run that would not fit is a user error saying what to try. Collective; before any
  /// assembly.
  PetscErrorCode check_memory(MemoryEstimate *est = nullptr);
  /// Run the load steps from the rest state; each converged step is written by writer (may be
  /// null) and appended to out.steps. Collective.
  /// With restart (may be null), first take over its steps (each rewritten through writer) and
  /// continue the load schedule from its last load factor. Stops after the current step when a
  /// SIGINT or SIGTERM arrives (out.interrupted; a step in progress is abandoned). on_step (may
  /// be empty) runs after each converged step is saved: the driver rewrites summary.json there.
  PetscErrorCode solve(ResultWriter *writer, SolveOutcome &out,
                       const RestartReader *restart = nullptr,
                       const std::function<PetscErrorCode(const SolveOutcome &)> &on_step = {});
  Vec solution() const { return u_; }

private:
  static PetscErrorCode form_function(SNES, Vec u, Vec F, void *ctx);
  static PetscErrorCode form_jacobian(SNES, Vec u, Mat J, Mat P, void *ctx);
  static PetscErrorCode form_objective(SNES, Vec u, PetscReal *E, void *ctx);
  static PetscErrorCode energy_line_search(SNESLineSearch ls, void *ctx);
  static PetscErrorCode converged_test(SNES snes, PetscInt it, PetscReal xnorm, PetscReal gnorm,
                                       PetscReal f, SNESConvergedReason *reason, void *ctx);
  PetscErrorCode take_over(const RestartReader &restart, ResultWriter *writer, SolveOutcome &out);
  PetscErrorCode record_step(double lambda, int iterations, bool converged, StepRecord &rec);

  const Case *case_ = nullptr;
  Model *model_ = nullptr;
  Assembler *assembler_ = nullptr;
  SNES snes_ = nullptr;
  Vec u_ = nullptr, r_ = nullptr;
  Vec u_last_ = nullptr;    ///< the converged state before the current one (secant predictor)
  double lambda_last_ = -1; ///< its load factor (< 0: none)
  double lambda_ = 0.0;
  bool abandoned_ = false; ///< the current SNESSolve was stopped by a signal
};

} // namespace thinshell
