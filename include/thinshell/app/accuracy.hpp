// Accuracy on demand (-accuracy tol): solve the case on finer and finer meshes of the .geo
// (adaptive by default: gmsh remeshes with a size field from the error estimate of the
// resultants; uniform with -accuracy_adapt false), estimate each probe's error and observed
// order from the last three solves (Richardson extrapolation with the meshes' measured size
// ratios), choose the next mesh from the target and that order, and stop at the first mesh
// where every probe's answer (the finest value, or the extrapolated one with its own error bar
// from two extrapolations) is within tol, with the finest mesh's output in the output folder
// and an "accuracy" section in its summary.json.
#pragma once

#include "thinshell/case/case.hpp"

#include <limits>
#include <string>
#include <vector>

namespace thinshell {

/// Richardson extrapolation of a quantity f (a vector: a probe's displacement, or one of its
/// components) from three meshes of sizes h, h/r, h/r^2.
struct Richardson {
  double order = std::numeric_limits<double>::quiet_NaN(); ///< observed p = ln(|d1|/|d2|)/ln r
  /// Estimated relative error of the finest value: |d2| / ((r^p - 1) |f_inf|), with p the
  /// observed order; where that order is off (not asymptotic) with min(p, expected) instead, the
  /// more pessimistic, and NaN where the differences do not shrink at all.
  double error = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> extrapolated; ///< f_inf = f3 + d2 / (r^p - 1) (f3 when not asymptotic)
  bool asymptotic = false;          ///< the checks passed: the estimate may be trusted
  /// The differences changed sign: error is the range of the three values (the larger
  /// difference over the finest value), a bound where the oscillation decays.
  bool oscillating = false;
  /// The differences shrink faster than twice the expected order: error is at least the last
  /// change |d2| / |f3| (a bound, not an extrapolation).
  bool bounded = false;
  std::string why; ///< why not asymptotic ("" when it is)
};

/// f1, f2, f3 from the coarsest to the finest mesh, r the refinement factor, expected the
/// model's order of convergence (a check on the observed one, not an assumption).
/// Asymptotic means: the differences d1 = f2 - f1, d2 = f3 - f2 point the same way (within 60
/// degrees; opposite signs mean the error changed sign) and the observed order lies within
/// [0.5, 2] times the expected one. A quantity that did not change to round-off is converged.
Richardson richardson(const std::vector<double> &f1, const std::vector<double> &f2,
                      const std::vector<double> &f3, double r, double expected);
/// The same for meshes whose sizes shrink by r1 from the first to the second and by r2 from the
/// second to the third (adaptive meshes: the measured ratios, not a nominal one): the order
/// solves |d1| / |d2| = (r1^p - 1) r2^p / (r2^p - 1), the error of f3 is |d2| / ((r2^p - 1)
/// |f_inf|).
Richardson richardson(const std::vector<double> &f1, const std::vector<double> &f2,
                      const std::vector<double> &f3, double r1, double r2, double expected);

/// The order in which the displacement at a point converges under the bending model (its
/// registry entry: 2 for every model; morley: Morley's element, O(h^2) in the deflection; hinge
/// and midedge on unstructured meshes, measured in docs/VERIFICATION.md).
double expected_order(const std::string &bending);

/// The accuracy loop for c (c.accuracy.active()); sets the exit status: 0 target reached, 1
/// out of reach (unknowns, memory) or a failed solve, 128 + signal when interrupted.
/// Collective.
PetscErrorCode run_accuracy(MPI_Comm comm, const Case &c, int &status);

} // namespace thinshell
