// Model advice: where the scene (mesh, supports, loads, material and, after the solve, the
// solution) needs what the chosen model or setting lacks. Advice is data: a list of findings,
// each with a stable code, the reason (measured) and the remedy, printed once on rank 0 as
// "thinshell: warning: <message>; <remedy>" and stored in summary.json ("warnings").
//
// Two steps, so that the decisions can be tested without a mesh: measure_scene and
// measure_solution reduce the distributed mesh and state to a few numbers (collective), and
// advise_scene and advise_solution turn those numbers into findings (pure functions). Every
// criterion and threshold is stated at its constant below and in README.md ("Model advice").
#pragma once

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/case/case.hpp"
#include "thinshell/io/output.hpp"

#include <limits>
#include <string>
#include <vector>

namespace thinshell {

struct Finding {
  std::string code;    ///< stable short code, e.g. "hinge_nu_curved" (tests check it)
  std::string message; ///< why: what in the scene, with the measured numbers
  std::string remedy;  ///< what to use instead
};

/// Thresholds of the checks (the reasons are at each check in src/analysis/advice.cpp).
namespace advice {
/// A triangle is right-angled when one of its angles is within this of 90 degrees.
constexpr double kRightAngleTolDeg = 1.0;
/// The hinge model is warned off a mesh with more than this fraction of right-angled triangles.
constexpr double kRightFraction = 0.3;
/// Neighbour symmetry across an interior edge, with its two wings in the edge's frame (position
/// along the edge s, distance from it d): point-symmetric about the edge's midpoint when
/// s0 + s3 = |e| and d0 = d3, mirror-symmetric about the edge when s0 = s3 and d0 = d3, each to
/// this fraction of |e|.
constexpr double kSymmetryTol = 1e-3;
/// The averaged mid-edge model is warned off a mesh where more than this fraction of the interior
/// edges join mirror images that are not point-symmetric (alternating diagonals).
constexpr double kMirrorFraction = 0.2;
/// A sliver: longest edge over smallest altitude above this (a smallest angle below about 2 deg).
constexpr double kSliverAspect = 30.0;
/// Thin-shell theory: t at most this fraction of the span and of the curvature radius.
constexpr double kThickRatio = 0.1;
/// Curved: the shallow-shell parameter span^2 / (R t) above this.
constexpr double kCurvedParameter = 1.0;
/// Boundary layer: the mean boundary edge length at most this fraction of sqrt(R t).
constexpr double kBoundaryLayerRatio = 0.5;
/// Flat: |area-weighted mean normal| above this (normals within about 1 degree of each other).
constexpr double kFlatness = 0.9998;
/// An in-plane load or displacement: its in-plane part above this fraction of its size.
constexpr double kInPlaneFraction = 1e-3;
/// A free boundary counts when its length is above this fraction of the boundary's.
constexpr double kFreeFraction = 1e-3;
/// A pinned edge is curved when its smooth turning (geodesic, summed over vertices turning by
/// less than kCornerAngle, i.e. without the corners) exceeds this (radians).
constexpr double kCurvedEdgeTurning = 0.1;
constexpr double kCornerAngle = 0.5;
/// Small-deflection theory (-model_linear): |w| at most this fraction of t, and the normals'
/// rotation at most kMaxRotation radians.
constexpr double kDeflectionRatio = 0.1;
constexpr double kMaxRotation = 0.05;
/// Snap-through under load control: the energy falling over one step by more than this factor
/// times the most the loads can work along a stable path between its two states.
constexpr double kSnapExcess = 1.1;
} // namespace advice

/// What the pre-solve checks need to know of the rest surface and the supports (the same on
/// every rank).
struct SceneGeometry {
  double span = 0;               ///< largest side of the bounding box
  double area = 0;               ///< rest area
  double mean_edge = 0;          ///< mean edge length
  double mean_boundary_edge = 0; ///< mean boundary edge length (0: closed surface)
  /// Curvature radius: 1 / the area-weighted 90th percentile of the interior edges' curvature
  /// across them (dihedral angle over the mean of the wings' distances from the edge: R on a
  /// cylinder, 1.5 R on a sphere); infinity when flat.
  double radius = std::numeric_limits<double>::infinity();
  bool flat = true;               ///< all normals within about a degree (kFlatness)
  Vec3 normal{0, 0, 1};           ///< the mean unit normal (meaningful when flat)
  long long triangles = 0;        ///< all triangles
  long long right = 0;            ///< right-angled triangles
  long long hinges = 0;           ///< interior edges
  long long point_sym = 0;        ///< interior edges whose triangles are point-symmetric about it
  long long mirror_only = 0;      ///< mirror images about it, not point-symmetric
  long long slivers = 0;          ///< triangles with aspect above kSliverAspect
  double worst_aspect = 0;        ///< largest longest-edge / smallest-altitude
  long long worst_tag = -1;       ///< gmsh element tag of that triangle
  double boundary_length = 0;     ///< all boundary edges
  double free_length = 0;         ///< boundary edges whose normal displacement is not held
  double pinned_turning = 0;      ///< smooth turning of the pinned (rotation-free) held edges
  long long free_vertex_dofs = 0; ///< vertex displacement dofs not held by a support
};

/// Measure the rest surface and supports of the model's mesh. Collective.
PetscErrorCode measure_scene(const Case &c, const Model &model, SceneGeometry &g);

/// The loads and prescribed displacements of a flat scene that have a part in its plane
/// (g.normal), as a list of their options ("" when all are normal to it). Pure.
std::string in_plane_loads(const Case &c, const SceneGeometry &g);

/// The pre-solve findings of a case on a scene (pure).
std::vector<Finding> advise_scene(const Case &c, const SceneGeometry &g);

/// What the post-solve checks need of a converged state.
struct SolutionMeasures {
  double max_deflection = 0; ///< max |u . n| at triangle vertices, n the rest normal
  double max_rotation = 0;   ///< max angle (radians) between a triangle's rest and current normals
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
