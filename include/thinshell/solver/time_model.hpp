// The solve-time model -solver auto chooses its path by: the predicted seconds of the linear
// solves on the direct path (MUMPS Cholesky with factor reuse) and on the iterative one (the
// field split for edge unknowns, BoomerAMG otherwise), from the problem's size, its unknowns'
// kind, its geometry (flat, or curved with a radius over thickness) and the ranks.
//
// Fitted to the measurements of docs/SCALING.md (2 ranks, this 2-core machine; the constants and
// exponents are written beside each formula in time_model.cpp): auto compares the two predictions
// of one case, so it is their ratio that matters, and the ratio depends on the machine far less
// than either time (both paths are bound by memory bandwidth here).
#pragma once

namespace thinshell {

/// Newton solves a load step the model assumes for a nonlinear model (the plates measured: 2-3).
constexpr int kNewtonSolves = 3;

/// What the model needs of a case.
struct SolveTimeInput {
  double unknowns = 0;
  int ranks = 1;
  bool edge_dofs = false; ///< edge unknowns (morley): the field split; else BoomerAMG
  bool flat = false;      ///< a flat rest surface
  double slenderness = 0; ///< curved: the curvature radius over the thinnest section's thickness
  /// A linear model: one solve a step, to 1e-10; else kNewtonSolves a step (Newton's, to
  /// Eisenstat-Walker's tolerance on the iterative path).
  bool linear = false;
  int steps = 1; ///< load steps
};

/// The model's answer, in seconds of this machine (the ratio is what auto compares).
struct SolveTimePrediction {
  double direct = 0;     ///< factorizations (one a step, reused) and the solves on them
  double iterative = 0;  ///< preconditioner setups and Krylov iterations
  double iterations = 0; ///< Krylov iterations a solve
};

SolveTimePrediction predict_solve_time(const SolveTimeInput &in);

/// The iterative path is chosen where its predicted time is below this fraction of the direct
/// path's: the model's scatter about the measurements is some 25 % on shells, and the direct path
/// also gives the inertia.
constexpr double kIterativeMargin = 0.8;

/// Where the direct path is predicted to take less than this (seconds), auto keeps it whatever
/// the iterative path's prediction: its answer is exact to round-off (the iterative one to the
/// Krylov tolerance, 1e-10 of the residual: a few 1e-9 of the answer), it gives the inertia, and
/// the iterative path could save at most about a second.
constexpr double kDirectSeconds = 2.0;

} // namespace thinshell
