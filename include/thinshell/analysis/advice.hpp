// Model advice: where the scene (mesh, supports, loads, material and, after the solve, the
// solution) needs what the chosen model or setting lacks. Advice is data: a list of findings,
// each with a stable code, the reason (measured) and the remedy, printed once on rank 0 as
// "thinshell: warning: <message>; <remedy>" and stored in summary.json ("warnings").
//
// Two steps, so that the decisions can be tested without a mesh: measure_scene (the mesh layer,
// include/thinshell/mesh/scene.hpp) and measure_solution reduce the distributed mesh and state
// to a few numbers (collective), and advise_scene and advise_solution turn those numbers into
// findings (pure functions): the bending model's own rules (its registry entry), then the
// general ones of src/analysis/advice.cpp. Every criterion and threshold is stated at its
// constant (include/thinshell/model/finding.hpp, scene.hpp) and in docs/guide/advice.md.
#pragma once

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/case/case.hpp"
#include "thinshell/io/output.hpp"
#include "thinshell/mesh/scene.hpp"
#include "thinshell/model/finding.hpp"

#include <limits>
#include <string>
#include <vector>

namespace thinshell {

/// The pre-solve findings of a case on a scene (pure).
std::vector<Finding> advise_scene(const Case &c, const SceneGeometry &g);

/// What the post-solve checks need of a converged state.
struct SolutionMeasures {
  double max_deflection = 0; ///< max |u . n| at triangle vertices, n the rest normal
  double max_rotation = 0;   ///< max angle (radians) between a triangle's rest and current normals
  /// max |u . n| / t, t the triangle's section's thickness (0: not measured)
  double max_deflection_ratio = 0;
};

/// Measure the state u (the Assembler's global layout) at load factor lambda. Collective.
PetscErrorCode measure_solution(Assembler &assembler, Vec u, double lambda, SolutionMeasures &s);

/// The post-solve findings of a case on a solution (pure).
std::vector<Finding> advise_solution(const Case &c, const SolutionMeasures &s);

/// The findings of a load-control path from its converged steps (pure): a snap-through that
/// load control stepped over. Nothing under arc-length, for linear models, or without energies
/// (a follower load without a potential).
std::vector<Finding> advise_path(const Case &c, const std::vector<StepRecord> &steps);

/// The findings of one run: pre-solve, then post-solve; each printed once, as it is found.
class Advice {
public:
  /// Decide and print the new findings on the scene g (measure_scene). Collective on comm.
  PetscErrorCode before_solve(MPI_Comm comm, const Case &c, const SceneGeometry &g);
  /// From the last converged step of steps (none: nothing), whose state is u. Collective.
  PetscErrorCode after_solve(const Case &c, Assembler &assembler, Vec u,
                             const std::vector<StepRecord> &steps);
  const std::vector<Finding> &findings() const { return findings_; }
  /// The "warnings" section of summary.json: [{"code", "message", "remedy"}, ...].
  std::string json() const;

private:
  PetscErrorCode report(MPI_Comm comm, const std::vector<Finding> &found);
  std::vector<Finding> findings_;
};

} // namespace thinshell
