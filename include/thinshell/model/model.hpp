// The energy terms a load case asks for, and nothing else: a list of terms (the membrane, the
// bending model's terms from the registry, the loads; include/thinshell/model/term.hpp) on one
// rank's part of the mesh, and the supports as constrained dofs. A Model works in local vertex
// numbering and knows nothing of PETSc matrices: element gradients and Hessians go to an
// ElementSink (the assembly layer).
#pragma once

#include "thinshell/case/case.hpp"
#include "thinshell/io/field.hpp"
#include "thinshell/mesh/local_mesh.hpp"
#include "thinshell/mesh/scene.hpp"
#include "thinshell/model/sections.hpp"
#include "thinshell/model/supports.hpp"
#include "thinshell/model/term.hpp"

#include <memory>
#include <string>
#include <vector>

namespace thinshell {

class MembraneTerm;

class Model {
public:
  Model();
  ~Model();
  Model(const Model &) = delete;
  Model &operator=(const Model &) = delete;

  /// Build the terms of the case on this rank's mesh and validate every group the case names
  /// (an unknown group is a user error listing the mesh's groups). Collective.
  PetscErrorCode setup(const Case &c, const LocalMesh &mesh);

  /// Energy of this rank's stencils at the state u (num_local_dofs(): 3 per local vertex, owned
  /// then ghosts, then one per local edge when the model has edge unknowns; constrained dofs must
  /// already hold their prescribed values: apply_constraints). Adds the gradient into grad (same
  /// layout; ghost entries belong to other ranks' rows) when not null, and every element Hessian
  /// into hess when not null. lambda scales the loads.
  /// Without loads (with_loads false): the internal energy only (membrane, bending, the supports'
  /// boundary terms), as the reactions need it.
  EnergyParts evaluate(const double *u, double lambda, double *grad, ElementSink *hess,
                       bool with_loads = true) const;

  /// The membrane Hessians at the state u (local) of the triangles this rank does not own whose
  /// three vertices one of its stencils holds (the neighbour triangle across a hinge or a
  /// mid-edge flap on the partition boundary), each once, into hess. Not part of the energy: the
  /// subdomain matrices of domain decomposition add them (src/assembly/subdomains.cpp), so that
  /// no vertex of a subdomain lacks membrane stiffness. None without a membrane model.
  void guest_membrane_hessians(const double *u, ElementSink *hess) const;

  /// Write the prescribed values (scaled by lambda) into the constrained dofs of u (local).
  void apply_constraints(double *u, double lambda) const;

  /// Visit the node list of every stencil (for preallocation; nodes as in ElementSink).
  void for_each_stencil(const StencilVisitor &f) const;
  /// True when the model has one unknown per edge (local dof 3 num_local + e of edge e).
  bool edge_dofs() const { return edge_dofs_; }
  /// Local state size: 3 per local vertex, plus one per local edge with edge unknowns.
  int num_local_dofs() const {
    return 3 * mesh_->num_local() + (edge_dofs_ ? mesh_->num_local_edges() : 0);
  }

  /// Local dofs (3 v + c) that are constrained, and their prescribed value at lambda = 1.
  const std::vector<int> &constrained_dofs() const { return supports_.constrained_dofs(); }
  const std::vector<double> &constrained_values() const { return supports_.constrained_values(); }
  /// True when every load has a potential: the energy is then an objective for the line search.
  /// A pressure has one (p times the enclosed volume) when the boundary is held or lies on
  /// symmetry planes; on a surface with a free boundary it is a follower load without one.
  bool conservative() const;
  /// The support groups as the reactions report them (MeshSupports).
  using SupportGroup = thinshell::SupportGroup;
  const std::vector<SupportGroup> &support_groups() const { return supports_.groups(); }
  /// The applied loads as forces at the state u (local, constraints imposed) and load factor
  /// lambda, added into f (3 per local vertex; each term's forces on the rank that owns it, so
  /// ghost entries are partial sums): dead forces, the pressure on the deformed triangles (p A n
  /// / 3 on each vertex: where the pressure has its volume potential, whose gradient differs
  /// from these forces only in held components), and the follower moments (minus the gradient
  /// of their potential). *magnitude (may be null) gains the sum of |force| over every term and
  /// vertex (a scale of the load that does not cancel).
  void load_forces(const double *u, double lambda, double *f, double *magnitude) const;
  /// The forces supports apply at points no dof carries (PointForce), at the state u (local,
  /// constraints imposed), in a fixed order. The reaction of a group is its dofs' gradient of
  /// the internal energy less the loads there, plus these forces of its (their sum balances what
  /// no dof of the half model sees).
  using PointForce = thinshell::PointForce;
  void support_point_forces(const double *u, double lambda, std::vector<PointForce> &out) const;

  /// Accept the state u (local) as converged: unwraps the end rotations of moment loads.
  void accept(const double *u);
  /// The stress resultants of this rank's triangles at the state u (local, as evaluate takes it,
  /// constraints applied), one value per triangle in mesh().tri order (FieldCenter::Cell):
  /// "membrane_force" and "moment" (3 x 3 tensors in the global frame, tangent to the surface;
  /// both reported by the probes), "stress_top", "stress_bottom" (the stresses at the faces
  /// +t/2 n and -t/2 n) and "von_mises_top", "von_mises_bottom". Measures and sign conventions:
  /// docs/theory/resultants.md; how each bending model gives its curvature: src/model/fields.cpp.
  /// With sections (SectionMap::plain() false) also "membrane_strain" and "curvature_change"
  /// (3 x 3, the rest plane); with laminates per ply k "ply_stress_bottom_k", "ply_stress_top_k"
  /// (its stresses s11, s22, s12 in its axes at its faces) and "failure_index" (the largest of
  /// the plies'). lambda: the load factor (the temperature scales with it).
  std::vector<Field> fields(const double *u, double lambda) const;
  /// The fields fields() returns, without values (names, centers, types): the same on every
  /// rank.
  std::vector<Field> raw_layout() const;
  /// The fields recovered from them (src/assembly/recovery.cpp, written beside them): the nodal
  /// "<name>_nodal" of membrane_force, moment, stress_top and stress_bottom and the von Mises
  /// values of the nodal stresses, and the cell field "error_estimate" (the energy norm of the
  /// recovered minus the raw resultants per triangle).
  static std::vector<Field> recovered_layout();
  /// Every field a step writes (raw_layout, then recovered_layout): -output_fields' names.
  std::vector<Field> field_layout() const;
  /// The section's compliance of local triangle t in its rest frame (kernels/recovery.hpp's
  /// section_compliance): the error estimate's energy norm. The reference stays valid until the
  /// next call (isotropic sections: one matrix per section, computed once).
  const Eigen::Matrix<double, 6, 6> &compliance(int t) const;
  /// Every triangle's section.
  const SectionMap &sections() const { return sections_; }
  const LocalMesh &mesh() const { return *mesh_; }
  /// The boundary edges (indices into mesh().boundary) of group g: a curve's own edges, for
  /// other groups the boundary edges with both ends in the group.
  std::vector<int> boundary_edges_of(const LocalGroup &g) const {
    return thinshell::boundary_edges_of(*mesh_, g);
  }
  /// What the supports hold, for the scene's measures (measure_scene).
  SceneSupports scene_supports() const;

private:
  const LocalMesh *mesh_ = nullptr;
  ModelSettings settings_;
  MeshSupports supports_;
  SectionMap sections_;
  mutable std::vector<Eigen::Matrix<double, 6, 6>> section_compliance_; ///< compliance()'s
  mutable Eigen::Matrix<double, 6, 6> compliance_scratch_;
  bool edge_dofs_ = false;
  std::vector<std::unique_ptr<Term>> terms_; ///< in evaluation order
  const MembraneTerm *membrane_ = nullptr;   ///< the membrane among terms_, or null
  const BendingTerm *curvature_ = nullptr;   ///< the source of the moments' curvature, or null
};

} // namespace thinshell
