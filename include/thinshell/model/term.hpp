// The interface of an energy term: one family of stencils (membrane triangles, bending hinges,
// mid-edge triangles, the supports' boundary hinges, loads) with its rest data, evaluated into
// an energy, a gradient and element Hessians. A term works on one rank's part of the mesh, in
// local numbering, and knows nothing of PETSc matrices: its element derivatives go through a
// Scatter (the one place where element gradients meet the local state and element Hessians
// meet the assembly layer's ElementSink). docs/guide/architecture.md says where a new term goes.
#pragma once

#include <Eigen/Core>

#include <array>
#include <functional>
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

/// Where a term's element derivatives go: the gradient in the model's local state layout (3 per
/// local vertex, then one per local edge) and the element Hessians into an ElementSink; either
/// may be null, and then a term skips that work (wants_gradient, wants_hessian).
class Scatter {
public:
  Scatter(int num_local_vertices, double *grad, ElementSink *hess)
      : nl_(num_local_vertices), grad_(grad), hess_(hess) {}
  bool wants_gradient() const { return grad_ != nullptr; }
  bool wants_hessian() const { return hess_ != nullptr; }
  /// One element over n nodes (as ElementSink's): its gradient g over the nodes' dofs in order
  /// (read only when the gradient is wanted) and its Hessian H, row-major over the same dofs
  /// (read only when the Hessian is wanted).
  void add(int n, const int *nodes, const double *g, const double *H) const {
    if (grad_) {
      int k = 0;
      for (int a = 0; a < n; ++a) {
        if (nodes[a] < nl_) {
          for (int d = 0; d < 3; ++d)
            grad_[3 * nodes[a] + d] += g[k + d];
          k += 3;
        } else {
          grad_[3 * nl_ + (nodes[a] - nl_)] += g[k++];
        }
      }
    }
    if (hess_) hess_->add(n, nodes, H);
  }
  /// A gradient entry of local dof d (a load vector's share), when the gradient is wanted.
  void add_gradient(int d, double v) const {
    if (grad_) grad_[d] += v;
  }

private:
  int nl_;
  double *grad_;
  ElementSink *hess_;
};

/// Visits the node list of one stencil (n nodes, as ElementSink's).
using StencilVisitor = std::function<void(int n, const int *nodes)>;

/// A force that a support applies at a point no dof carries: the fixed ghost wing of a clamped
/// boundary hinge or the clamp's flap of a mid-edge term, the mirror image of a vertex across
/// a symmetry plane (with the copy of its force folded into the vertex taken back). group
/// indexes the model's support groups; x is the point at the state u. With edge unknowns, an
/// edge rotation held on a symmetry plane adds an entry with f = 0 and edge_moment = m_e t_e:
/// m_e the term's dE/dphi_e, t_e the unit edge from its first vertex (in gmsh node order) to its
/// second, the sense of phi (zero on clamped edges, where the clamp's director ignores phi).
struct PointForce {
  int group;
  Eigen::Vector3d x, f, edge_moment;
};

/// One energy term of a Model. The state u is the model's local state (constrained dofs at
/// their prescribed values), lambda the load factor.
class Term {
public:
  /// Which part of the energy the term's energy counts in.
  enum class Part { Membrane, Bending, Loads };
  virtual ~Term() = default;
  virtual Part part() const = 0;
  /// Add the energy of every stencil at (u, lambda) to `energy` (stencil by stencil) and its
  /// derivatives to `out`.
  virtual void evaluate(const double *u, double lambda, const Scatter &out,
                        double &energy) const = 0;
  /// Visit the node list of every element the term hands to Scatter::add.
  virtual void for_each_stencil(const StencilVisitor &f) const = 0;
  /// A load term: the applied loads at (u, lambda) as forces added into f (3 per local vertex),
  /// and the sum of |force| over the term's element forces into magnitude. A term with a
  /// thermal prestress adds no force (the prestress is internal) but the magnitude of its
  /// thermal element forces at rest, the loads a temperature is equivalent to: the scale of the
  /// equilibrium check of a case loaded by a temperature only.
  virtual void load_forces(const double * /*u*/, double /*lambda*/, double * /*f*/,
                           double & /*magnitude*/) const {}
  /// A term that holds supports at points that are no dofs: those forces at u, appended.
  virtual void support_point_forces(const double * /*u*/, double /*lambda*/,
                                    std::vector<PointForce> & /*out*/) const {}
  /// Accept u as converged (terms with a state of their own: the unwrapped end rotations).
  virtual void accept(const double * /*u*/) {}
  /// Whether the term has a potential (a follower load may not): the total energy is then an
  /// objective for the line search.
  virtual bool conservative() const { return true; }
  /// The triangles (local vertices) whose three vertices some stencil of the term holds, each
  /// possibly several times (domain decomposition adds their membrane: guest triangles).
  virtual void stencil_triangles(std::vector<std::array<int, 3>> & /*out*/) const {}
};

/// A bending term also gives each local triangle's change of second fundamental form, for the
/// moments (src/model/fields.cpp).
class BendingTerm : public Term {
public:
  Part part() const override { return Part::Bending; }
  /// b - b_rest of every local triangle at u (mesh().tri order; the edge basis of
  /// kernels/midedge.hpp), linearized about the rest state under -model_linear.
  virtual void curvature_change(const double *u, std::vector<Eigen::Matrix2d> &db) const = 0;
};

} // namespace thinshell
