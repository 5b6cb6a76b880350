// One run of a load case on one mesh: load the mesh, set up the model and the analysis, solve,
// write the output folder. The program's single run (app.cpp) and every mesh of the accuracy
// loop (accuracy.cpp) go through it.
#pragma once

#include "thinshell/case/case.hpp"
#include "thinshell/io/output.hpp"
#include "thinshell/mesh/size_field.hpp"
#include "thinshell/solver/memory.hpp"

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace thinshell {

struct RunRequest {
  double mesh_size = -1;  ///< element size for the .geo (< 0: the case's -mesh_size)
  std::string output_dir; ///< "" : the case's -output
  bool report = true;     ///< print the reactions, the reference comparison and the results line
  /// When the memory estimate exceeds the limit, return with RunResult::memory_exceeded set
  /// (nothing written) instead of a user error.
  bool soft_memory = false;
  /// Mesh the .geo with this size field (rank 0's; the accuracy loop's adaptive meshes).
  const SizeField *size_field = nullptr;
  /// Split a .msh's triangles uniformly this many times (the accuracy loop on a .msh).
  int refine = 0;
  /// Gather the last converged step's error estimate per triangle to rank 0
  /// (RunResult::triangles).
  bool gather_estimate = false;
  /// With gather_estimate: weigh each triangle's estimate by the dual problem of this probe's
  /// displacement component (goal-oriented: sqrt(eta_T(u) eta_T(z))); null: the energy norm's.
  const Probe *goal = nullptr;
  int goal_component = 2;
};

/// What one run produced, for the caller to report or to compare across meshes.
struct RunResult {
  bool converged = false;       ///< every load step converged (and the run was not interrupted)
  int status = 0;               ///< the exit status a single run has: 0, 1 (failed), 128 + signal
  int interrupted = 0;          ///< the signal that stopped it, or 0
  std::string message;          ///< why it failed ("" on success)
  bool memory_exceeded = false; ///< soft_memory: the estimate did not fit, nothing was solved
  double mesh_size = 0;         ///< the element size asked of the .geo
  bool flat = true;             ///< the rest surface is flat (SceneGeometry::flat)
  PetscInt unknowns = 0;
  MemoryEstimate memory;             ///< the prediction for this mesh (before assembly)
  double seconds = 0;                ///< wall time of the whole run (meshing to the last file)
  double peak_rss_gb = 0;            ///< peak resident memory of the largest rank so far (VmHWM)
  std::vector<ProbeResult> probes;   ///< at the last converged step (empty: none converged)
  std::vector<std::string> warnings; ///< codes of the model advice given
  /// What summary.json holds (the steps without their fields), so that the caller can rewrite
  /// it with further sections after moving the solution files.
  SummaryInfo summary;
  std::vector<StepRecord> steps;
  int steps_written = 0;
  PetscInt triangles_total = 0; ///< triangles of the mesh (all ranks)
  double area = 0;              ///< its rest area
  /// The error estimate of the last converged step: total and relative (NaN: none).
  double error_estimate = std::numeric_limits<double>::quiet_NaN();
  double error_estimate_relative = std::numeric_limits<double>::quiet_NaN();
  bool goal_oriented = false; ///< the gathered estimate is weighed by the goal's dual
  /// gather_estimate: every triangle's, on rank 0 (empty elsewhere).
  std::vector<TriangleSample> triangles; ///< value: the error estimate
};

/// The reference quantity r (its field and component) of probe p; false where p does not report
/// the field.
bool probe_quantity(const Reference &r, const ProbeResult &p, double &v);

/// Run the case c once as `request` says. A failed or interrupted solve is not an error: it
/// comes back in result.status and message. Collective.
PetscErrorCode run_once(MPI_Comm comm, const Case &c, const RunRequest &request, RunResult &result);

} // namespace thinshell
