// The bending models, chosen by name with -model_bending: one registry line each
// (src/model/bending_models.cpp), and each model in one file with its terms, its description,
// what the mesh layer must distribute for it, and its advice rules. docs/guide/architecture.md
// says how to add one.
#pragma once

#include "thinshell/case/case.hpp"
#include "thinshell/mesh/local_mesh.hpp"
#include "thinshell/mesh/scene.hpp"
#include "thinshell/model/finding.hpp"
#include "thinshell/model/sections.hpp"
#include "thinshell/model/supports.hpp"
#include "thinshell/model/term.hpp"

#include <memory>
#include <string>
#include <vector>

namespace thinshell {

/// What a bending model's factory builds from: the case, the rank's mesh, and its supports (a
/// model whose edges carry unknowns holds the rotations of clamped and symmetry edges there).
struct BendingSetup {
  const Case &c;
  const LocalMesh &mesh;
  MeshSupports &supports;
  const SectionMap &sections; ///< every triangle's section
};

/// What a bending model's factory builds: its terms in evaluation order (after the membrane),
/// and the one that gives the triangles' curvature change for the moments (null: none).
struct BendingTerms {
  std::vector<std::unique_ptr<Term>> terms;
  const BendingTerm *curvature = nullptr;
};

struct BendingModelInfo {
  const char *name;        ///< the value of -model_bending
  const char *description; ///< for -help
  bool flaps;              ///< needs each triangle's three neighbours (LocalMesh::tri_flap)
  bool edges;              ///< has one unknown per edge (LocalMesh's edges)
  /// The order of convergence of its deflections in h that -accuracy expects (a check of the
  /// observed order, never an assumption: docs/guide/accuracy.md).
  double order;
  /// Build the model's terms (null: no bending). Collective.
  PetscErrorCode (*make)(const BendingSetup &s, BendingTerms &out);
  /// The model's own advice on a scene, appended to out (null: none). Pure.
  void (*advise)(const Case &c, const SceneGeometry &g, std::vector<Finding> &out);
};

/// Every bending model, in the order -help lists them.
const std::vector<BendingModelInfo> &bending_models();
/// The model called name, or the last entry (none) when there is no such model (read_case has
/// checked the name against bending_model_choices()).
const BendingModelInfo &bending_model(const std::string &name);
/// The names and descriptions, for read_case.
std::vector<OptionChoice> bending_model_choices();

} // namespace thinshell
