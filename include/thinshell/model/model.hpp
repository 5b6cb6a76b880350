// The energy terms a load case asks for, and nothing else: membrane triangles, bending hinges,
// boundary hinges of clamps and symmetry planes, loads; and the supports as constrained dofs.
// A Model works on one rank's part of the mesh, in local vertex numbering, and knows nothing of
// PETSc matrices: element gradients and Hessians go to an ElementSink (the assembly layer).
#pragma once

#include <Eigen/Geometry>

#include "thinshell/case/case.hpp"
#include "thinshell/io/field.hpp"
#include "thinshell/kernels/hinge_energy.hpp"
#include "thinshell/kernels/membrane.hpp"
#include "thinshell/kernels/midedge.hpp"
#include "thinshell/mesh/local_mesh.hpp"

#include <array>
#include <string>
#include <vector>

namespace thinshell {

/// Receives one element's Hessian over n local nodes: a node is a vertex v (0 <= v <
/// num_local vertices, 3 dofs x, y, z) or an edge e, numbered num_local + e (1 dof, its rotation;
/// edge-director bending only). The Hessian is row-major over the nodes' dofs in the order given.
class ElementSink {
public:
  virtual ~ElementSink() = default;
  virtual void add(int n, const int *nodes, const double *hessian) = 0;
};

/// What one evaluation returns besides the arrays.
struct EnergyParts {
  double membrane = 0, bending = 0, loads = 0; ///< loads: minus the work of the dead loads
  double total() const { return membrane + bending + loads; }
};

class Model {
public:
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
  template <class F> void for_each_stencil(F &&f) const;
  /// True when the model has one unknown per edge (local dof 3 num_local + e of edge e).
  bool edge_dofs() const { return edge_dofs_; }
  /// Local state size: 3 per local vertex, plus one per local edge with edge unknowns.
  int num_local_dofs() const {
    return 3 * mesh_->num_local() + (edge_dofs_ ? mesh_->num_local_edges() : 0);
  }

  /// Local dofs (3 v + c) that are constrained, and their prescribed value at lambda = 1.
  const std::vector<int> &constrained_dofs() const { return fixed_dofs_; }
  const std::vector<double> &constrained_values() const { return fixed_values_; }
  /// True when every load has a potential: the energy is then an objective for the line search.
  /// A pressure has one (p times the enclosed volume) when the boundary is held or lies on
  /// symmetry planes; on a surface with a free boundary it is a follower load without one.
  bool conservative() const { return pressure_ == 0.0 || pressure_volume_; }
  /// A support group as the reactions report it: a physical group named by a -bc_* option, and
  /// the local dofs it holds (3 v + c; with edge unknowns 3 num_local + e for the edges whose
  /// rotation it holds). A name given to several options is one group holding the union; a dof
  /// two groups hold is in both.
  struct SupportGroup {
    std::string name;
    std::vector<int> dofs;
  };
  const std::vector<SupportGroup> &support_groups() const { return support_groups_; }
  /// The applied loads as forces at the state u (local, constraints imposed) and load factor
  /// lambda, added into f (3 per local vertex; each term's forces on the rank that owns it, so
  /// ghost entries are partial sums): dead forces, the pressure on the deformed triangles (p A n
  /// / 3 on each vertex: where the pressure has its volume potential, whose gradient differs
  /// from these forces only in held components), and the follower moments (minus the gradient
  /// of their potential). *magnitude (may be null) gains the sum of |force| over every term and
  /// vertex (a scale of the load that does not cancel). (src/model/reactions.cpp)
  void load_forces(const double *u, double lambda, double *f, double *magnitude) const;
  /// A force that a support applies at a point no dof carries: the fixed ghost wing of a clamped
  /// boundary hinge or the clamp's flap of a mid-edge term, the mirror image of a vertex across
  /// a symmetry plane (with the copy of its force folded into the vertex taken back). group
  /// indexes support_groups(); x is the point at the state u. With edge unknowns, an edge
  /// rotation held on a symmetry plane adds an entry with f = 0 and edge_moment = m_e t_e: m_e
  /// the term's dE/dphi_e, t_e the unit edge from its first vertex (in gmsh node order) to its
  /// second, the sense of phi (zero on clamped edges, where the clamp's director ignores phi).
  /// (src/model/reactions.cpp)
  struct PointForce {
    int group;
    Eigen::Vector3d x, f, edge_moment;
  };
  /// Every such force at the state u (local, constraints imposed), in a fixed order. The
  /// reaction of a group is its dofs' gradient of the internal energy less the loads there, plus
  /// these forces of its (their sum balances what no dof of the half model sees).
  void support_point_forces(const double *u, std::vector<PointForce> &out) const;

  /// Accept the state u (local) as converged: unwraps the end rotations of moment loads.
  void accept(const double *u);
  /// The stress resultants of this rank's triangles at the state u (local, as evaluate takes it,
  /// constraints applied), one value per triangle in mesh().tri order (FieldCenter::Cell):
  /// "membrane_force" and "moment" (3 x 3 tensors in the global frame, tangent to the surface;
  /// both reported by the probes), "stress_top", "stress_bottom" (the stresses at the faces
  /// +t/2 n and -t/2 n) and "von_mises_top", "von_mises_bottom". Measures and sign conventions:
  /// kernels/resultants.hpp; how each bending model gives its curvature: src/model/fields.cpp.
  std::vector<Field> fields(const double *u) const;
  const LocalMesh &mesh() const { return *mesh_; }
  /// The boundary edges (indices into mesh().boundary) of group g: a curve's own edges, for
  /// other groups the boundary edges with both ends in the group.
  std::vector<int> boundary_edges_of(const LocalGroup &g) const;

private:
  struct HingeTerm {
    std::array<int, 4> v;
    double theta_rest, kw;
  };
  // A boundary hinge: the triangle (x0, x1, x2) = (c, a, b) and a ghost wing x3 that is fixed
  // (clamp), the mirror of x0 (symmetry plane), or x1 + d with d fixed (moment load).
  enum class WingKind { Fixed, Mirror, Follow };
  struct WingTerm {
    std::array<int, 3> v;
    WingKind kind;
    std::array<double, 3> wing; ///< Fixed: rest position; Follow: the offset d
    int axis;                   ///< Mirror: the axis normal to the plane
    int group;                  ///< Fixed, Mirror: index into support_groups_
    double plane;               ///< Mirror: the plane's coordinate
    double theta_rest, kw;      ///< bending term (kw = 0 for a pure moment)
    double moment;              ///< Follow: moment at load factor 1
    double angle_ref;           ///< Follow: unwrapped angle at the last accepted state
  };
  // Mid-edge bending of one triangle with its flaps; flap k is -1 on a free edge, a fixed ghost
  // wing (rest position in `ghost`) on a clamped one, and the mirror image of q_k (moving with
  // it) on a symmetry plane. With edge unknowns (morley), e[k] is the local edge of edge k where
  // its rotation is an unknown of this term (-1 on clamped and symmetry edges, where it is 0).
  struct MidedgeTerm {
    std::array<int, 6> v; ///< q0, q1, q2, f0, f1, f2 (local ids; -1 where no flap dof)
    std::array<kernels::EdgeKind, 3> kinds;
    std::array<std::array<double, 3>, 3> ghost;
    std::array<int, 3> mirror;   ///< per edge: axis normal to its symmetry plane, or -1
    std::array<double, 3> plane; ///< that plane's coordinate
    std::array<int, 3> e;        ///< local edge with a rotation unknown, or -1
    std::array<double, 3> s;     ///< side of edge k the triangle lies on (+1 / -1)
    std::array<int, 3> group;    ///< support group of a clamped or mirrored edge k, or -1
    kernels::MidedgeRest rest;
  };
  // An edge on a symmetry plane (local vertices), for the pressure's volume potential.
  struct SymmetryEdge {
    int a, b, axis;
    double plane;
    int group;
  };
  struct MembraneTerm {
    std::array<int, 3> v;
    kernels::MembraneRest rest;
  };

  void stencil_x(const std::array<int, 3> &v, const double *u, kernels::Vec9 &x) const;
  /// The current stencil of a mid-edge term (u null: the rest stencil) and its edge angles.
  void midedge_stencil(const MidedgeTerm &m, const double *u, kernels::Vec18 &x,
                       Eigen::Vector3d &phi) const;
  /// b - b_rest of one mid-edge term at u (linearized under -model_linear).
  Eigen::Matrix2d bending_change(const MidedgeTerm &m, const double *u) const;
  double wing_term(const WingTerm &w, const double *u, double lambda, double *grad,
                   ElementSink *hess) const;
  PetscErrorCode add_supports(const Case &c);
  PetscErrorCode add_loads(const Case &c);
  PetscErrorCode setup_pressure(const Case &c);
  PetscErrorCode group_vertices(const std::string &name, const char *option,
                                std::vector<int> &vertices, const LocalGroup **g) const;

  const LocalMesh *mesh_ = nullptr;
  Material material_;
  ModelSettings settings_;
  kernels::HingeEnergy hinge_energy_ = kernels::HingeEnergy::Shells;
  std::vector<MembraneTerm> membrane_;
  /// See guest_membrane_hessians: built at its first call (only the bddc path needs them).
  mutable std::vector<MembraneTerm> guest_membrane_;
  mutable bool guests_built_ = false;
  void build_guest_membrane() const;
  std::vector<HingeTerm> hinges_;
  std::vector<WingTerm> wings_;
  std::vector<MidedgeTerm> midedge_;
  /// The hinge model's triangles with the same flaps and edge kinds, for its curvature field only
  /// (no energy): the averaged mid-edge second fundamental form of its hinge angles.
  std::vector<MidedgeTerm> curvature_;
  std::vector<SymmetryEdge> symmetry_edges_;
  bool edge_dofs_ = false;
  PetscErrorCode add_midedge(const Case &c, std::vector<MidedgeTerm> &terms);
  double midedge_term(const MidedgeTerm &m, const double *u, double *grad, ElementSink *hess) const;
  int support_group(const std::string &name);
  template <int N>
  void midedge_scatter(const MidedgeTerm &m, Eigen::Matrix<double, N, 1> &g,
                       Eigen::Matrix<double, N, N> &H, double *grad, ElementSink *hess) const;
  // Dead loads: force per local dof at load factor 1 (only on rows this rank adds).
  std::vector<double> dead_force_;
  double pressure_ = 0.0;        ///< follower pressure (0 when it became a dead load)
  bool pressure_volume_ = false; ///< pressure through its volume potential
  std::array<double, 3> volume_origin_{0, 0, 0};
  std::vector<int> fixed_dofs_;
  std::vector<double> fixed_values_;
  std::vector<SupportGroup> support_groups_;
};

template <class F> void Model::for_each_stencil(F &&f) const {
  for (const auto &m : membrane_)
    f(3, m.v.data());
  for (const auto &h : hinges_)
    f(4, h.v.data());
  for (const auto &w : wings_)
    f(3, w.v.data());
  const int nl = mesh_->num_local();
  for (const auto &m : midedge_) {
    int v[9], n = 0;
    for (int k : m.v)
      if (k >= 0) v[n++] = k;
    for (int k : m.e)
      if (k >= 0) v[n++] = nl + k;
    f(n, v);
  }
  if (pressure_ != 0.0)
    for (const auto &t : mesh_->tri)
      f(3, t.data());
}

} // namespace thinshell
