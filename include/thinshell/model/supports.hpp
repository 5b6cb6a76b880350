// The supports of a case on one rank's mesh: the constrained dofs
// and their prescribed values, the support groups the reactions report, and the boundary edges
// that clamps and symmetry planes hold, which the bending terms turn into their boundary
// conditions (the hinge model's boundary hinges: src/model/boundary_hinges.cpp; the mid-edge
// models' Fixed and mirrored flaps: src/model/midedge_bending.cpp).
#pragma once

#include "thinshell/case/case.hpp"
#include "thinshell/mesh/local_mesh.hpp"

#include <map>
#include <string>
#include <vector>

namespace thinshell {

/// A physical group named by a -bc_* option, and the local dofs it holds (3 v + c; with edge
/// unknowns 3 num_local + e for the edges whose rotation it holds). A name given to several
/// options is one group holding the union; a dof two groups hold is in both.
struct SupportGroup {
  std::string name;
  std::vector<int> dofs;
};

/// A boundary edge (index into LocalMesh::boundary) that a clamp holds, and its support group.
struct ClampedEdge {
  int boundary, group;
};

/// A junction edge that a clamp holds, as one of its triangles sees it: local triangle t, its
/// edge k (opposite vertex k), the support group.
struct ClampedJoint {
  int t, k, group;
};

/// A boundary edge on a symmetry plane normal to `axis` at coordinate `plane`.
struct SymmetryEdge {
  int boundary, a, b, axis;
  double plane;
  int group;
};

class MeshSupports {
public:
  /// Every -bc_* group of the case: held vertex dofs, groups, clamped and symmetry edges (an
  /// unknown or empty group, or a symmetry group off its plane, is a user error). Collective.
  PetscErrorCode setup(const Case &c, const LocalMesh &mesh);
  /// Hold local dof d at `value` (at load factor 1) for support group `group`.
  void hold(int d, double value, int group);
  /// Sort out the groups' dofs and the constrained dofs; after every hold.
  void finish();

  const std::vector<int> &constrained_dofs() const { return fixed_dofs_; }
  const std::vector<double> &constrained_values() const { return fixed_values_; }
  const std::vector<SupportGroup> &groups() const { return groups_; }
  /// In -bc_clamped order, each group's boundary edges in boundary_edges_of order.
  const std::vector<ClampedEdge> &clamped() const { return clamped_; }
  /// In axis order, then -bc_symmetry_* order, then boundary_edges_of order.
  const std::vector<SymmetryEdge> &symmetry() const { return symmetry_; }
  /// The clamped junction edges, each of this rank's triangles at one.
  const std::vector<ClampedJoint> &clamped_joints() const { return clamped_joints_; }

private:
  int group(const std::string &name);

  const LocalMesh *mesh_ = nullptr;
  std::map<int, double> fixed_; ///< local dof -> prescribed value at lambda = 1
  std::vector<int> fixed_dofs_;
  std::vector<double> fixed_values_;
  std::vector<SupportGroup> groups_;
  std::vector<ClampedEdge> clamped_;
  std::vector<SymmetryEdge> symmetry_;
  std::vector<ClampedJoint> clamped_joints_;
};

/// The group called name and its local vertices; a user error naming `option` when the mesh has
/// no such group or the group no vertex on the triangles.
PetscErrorCode group_vertices(const LocalMesh &mesh, const std::string &name, const char *option,
                              std::vector<int> &vertices, const LocalGroup **g);

/// The boundary edges (indices into mesh.boundary) of group g: a curve's own edges, for other
/// groups the boundary edges with both ends in the group.
std::vector<int> boundary_edges_of(const LocalMesh &mesh, const LocalGroup &g);

} // namespace thinshell
