// Model advice as data: a finding is a stable code, the reason (measured) and the remedy. The
// rules that find them live beside what they judge: each bending model's own in its file (the
// registry, include/thinshell/model/bending.hpp), the general ones in src/analysis/advice.cpp.
// Every threshold of a rule is a constant below, with its reason at the rule.
#pragma once

#include "thinshell/case/case.hpp"
#include "thinshell/mesh/scene.hpp"

#include <string>
#include <vector>

namespace thinshell {

struct Finding {
  std::string code;    ///< stable short code, e.g. "hinge_nu_curved" (tests check it)
  std::string message; ///< why: what in the scene, with the measured numbers
  std::string remedy;  ///< what to use instead
};

/// The thresholds of the rules (the reasons are at each rule).
namespace advice {
/// The hinge model is warned off a mesh with more than this fraction of right-angled triangles.
constexpr double kRightFraction = 0.3;
/// The averaged mid-edge model is warned off a mesh where more than this fraction of the interior
/// edges join mirror images that are not point-symmetric (alternating diagonals).
constexpr double kMirrorFraction = 0.2;
/// Thin-shell theory: t at most this fraction of the span and of the curvature radius.
constexpr double kThickRatio = 0.1;
/// Boundary layer: the mean boundary edge length at most this fraction of sqrt(R t).
constexpr double kBoundaryLayerRatio = 0.5;
/// An in-plane load or displacement: its in-plane part above this fraction of its size.
constexpr double kInPlaneFraction = 1e-3;
/// A free boundary counts when its length is above this fraction of the boundary's.
constexpr double kFreeFraction = 1e-3;
/// A pinned edge counts as curved when its smooth turning exceeds this (radians).
constexpr double kCurvedEdgeTurning = 0.1;
/// Small-deflection theory (-model_linear): the limits ModelSettings states.
constexpr double kDeflectionRatio = ModelSettings::kLinearMaxDeflection;
constexpr double kMaxRotation = ModelSettings::kLinearMaxRotation;
/// Snap-through under load control: the energy falling over one step by more than this factor
/// times the most the loads can work along a stable path between its two states.
constexpr double kSnapExcess = 1.1;
} // namespace advice

/// printf into a string.
std::string format_text(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/// The loads and prescribed displacements of a flat scene that have a part in its plane
/// (g.normal), as a list of their options ("" when all are normal to it). Pure.
std::string in_plane_loads(const Case &c, const SceneGeometry &g);

/// A bending model whose bending locks on slivers (model: its name in the message).
Finding sliver_finding(const SceneGeometry &g, const char *model);

} // namespace thinshell
