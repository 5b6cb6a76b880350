// The scene's geometric measures: what the rest surface and its supports look like, reduced to a
// few numbers the same on every rank (span, area, curvature radius, flatness, right-angled and
// sliver triangles, neighbour symmetry, free and pinned boundary). The model advice
// (src/analysis/advice.cpp) and the bending models' own rules turn them into warnings; the
// linear-solver policy reads whether the scene is a flat plate. Each measure's definition is at
// its member and constant below.
#pragma once

#include "thinshell/mesh/local_mesh.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace thinshell {

/// The thresholds of the measures.
namespace scene {
/// A triangle is right-angled when one of its angles is within this of 90 degrees.
constexpr double kRightAngleTolDeg = 1.0;
/// Neighbour symmetry across an interior edge, with its two wings in the edge's frame (position
/// along the edge s, distance from it d): point-symmetric about the edge's midpoint when
/// s0 + s3 = |e| and d0 = d3, mirror-symmetric about the edge when s0 = s3 and d0 = d3, each to
/// this fraction of |e|.
constexpr double kSymmetryTol = 1e-3;
/// A sliver: longest edge over smallest altitude above this (a smallest angle below about 2 deg).
constexpr double kSliverAspect = 30.0;
/// Flat: |area-weighted mean normal| above this (normals within about 1 degree of each other).
constexpr double kFlatness = 0.9998;
/// A pinned edge is curved when its smooth turning (geodesic, summed over vertices turning by
/// less than kCornerAngle, i.e. without the corners) exceeds this (radians).
constexpr double kCornerAngle = 0.5;
/// Curved: the shallow-shell parameter span^2 / (R t) above this, from where the curvature
/// changes a plate's response.
constexpr double kCurvedParameter = 1.0;
} // namespace scene

/// What the rest surface and the supports look like (the same on every rank).
struct SceneGeometry {
  double span = 0;               ///< largest side of the bounding box
  double area = 0;               ///< rest area
  double mean_edge = 0;          ///< mean edge length
  double mean_boundary_edge = 0; ///< mean boundary edge length (0: closed surface)
  /// Curvature radius: 1 / the area-weighted 90th percentile of the interior edges' curvature
  /// across them (dihedral angle over the mean of the wings' distances from the edge: R on a
  /// cylinder, 1.5 R on a sphere); infinity when flat.
  double radius = std::numeric_limits<double>::infinity();
  bool flat = true;                        ///< all normals within about a degree (kFlatness)
  std::array<double, 3> normal{{0, 0, 1}}; ///< the mean unit normal (meaningful when flat)
  long long triangles = 0;                 ///< all triangles
  long long right = 0;                     ///< right-angled triangles
  long long hinges = 0;                    ///< interior edges
  long long point_sym = 0;        ///< interior edges whose triangles are point-symmetric about it
  long long mirror_only = 0;      ///< mirror images about it, not point-symmetric
  long long slivers = 0;          ///< triangles with aspect above kSliverAspect
  double worst_aspect = 0;        ///< largest longest-edge / smallest-altitude
  long long worst_tag = -1;       ///< gmsh element tag of that triangle
  double boundary_length = 0;     ///< all boundary edges
  double free_length = 0;         ///< boundary edges whose normal displacement is not held
  double pinned_turning = 0;      ///< smooth turning of the pinned (rotation-free) held edges
  long long free_vertex_dofs = 0; ///< vertex displacement dofs not held by a support
  /// The thinnest and thickest section with triangles (0: not measured; the case's
  /// -material_thickness then).
  double t_min = 0, t_max = 0;

  /// The shallow-shell parameter span^2 / (R t) of a shell of thickness t (0 when flat).
  double shallow_parameter(double t) const {
    return std::isfinite(radius) ? span * span / (radius * t) : 0.0;
  }
  /// Curved for a shell of thickness t (scene::kCurvedParameter).
  bool curved(double t) const { return shallow_parameter(t) > scene::kCurvedParameter; }
};

/// What the supports hold, as the measures need it: per local vertex the displacement components
/// held (bits x, y, z), and per boundary edge of LocalMesh::boundary whether a clamp or a
/// symmetry plane holds its rotation.
struct SceneSupports {
  enum EdgeHold { kNone = -1, kClamped = 2, kSymmetry = 3 };
  std::vector<unsigned> held;
  std::vector<int> edge;
};

/// Measure the rest surface and its supports. Collective.
PetscErrorCode measure_scene(const LocalMesh &mesh, const SceneSupports &supports,
                             SceneGeometry &g);

} // namespace thinshell
