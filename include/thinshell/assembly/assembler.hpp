// Energy, gradient (Vec) and Hessian (MatMPIAIJ; block size 3 without edge unknowns, else 1) of a
// Model over all ranks, with exact preallocation from the stencil graph. The only layer that
// sees PETSc vectors and matrices of the whole problem.
//
// The Jacobian is assembled through a plan (src/assembly/jacobian_plan.hpp): the place of every
// element block in the local CSR value arrays is found once (on the first Jacobian) and replayed,
// rows owned by other ranks go to their owners in one message per neighbour, and nothing passes
// through MatSetValues or PETSc's stash.
//
// Dof layout: each rank owns the dofs of its owned vertices (3 each: x, y, z, in the order of
// their global numbers), followed, with edge unknowns, by those of its owned edges (1 each);
// ranks follow each other. Without edge unknowns, vertex g has dofs 3 g + c and the vectors and
// the matrix have block size 3. Constrained dofs (supports) are eliminated symmetrically: the
// energy and residual are evaluated with those dofs at their prescribed values, their residual
// rows are u_i - lambda u_bar_i, and their Jacobian rows and columns are those of the identity.
#pragma once

#include "thinshell/io/equilibrium.hpp"
#include "thinshell/model/model.hpp"

#include <petscis.h>
#include <petscmat.h>
#include <petscvec.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace thinshell {

class JacobianPlan;

class Assembler {
public:
  Assembler();
  ~Assembler();
  Assembler(const Assembler &) = delete;
  Assembler &operator=(const Assembler &) = delete;
  /// Layout, ghost scatter, local-to-global map and the preallocated matrix. Collective.
  PetscErrorCode setup(const Model &model);

  /// A vector of the global layout (displacement or residual), ghosted.
  PetscErrorCode create_vector(Vec *v) const;
  Mat matrix() const { return J_; }

  /// Total potential energy at u (constraints imposed at lambda). Collective.
  PetscErrorCode energy(Vec u, double lambda, double *E, EnergyParts *parts = nullptr);
  /// Residual F = dE/du (constrained rows: u_i - lambda u_bar_i). Collective.
  PetscErrorCode residual(Vec u, double lambda, Vec F);
  /// Jacobian dF/du into J (same pattern every time: no new nonzeros), and into the subdomain
  /// matrix if there is one. Collective.
  PetscErrorCode jacobian(Vec u, double lambda, Mat J);
  /// The displacement of every local vertex (owned and ghosts), constraints imposed. Collective.
  PetscErrorCode local_values(Vec u, double lambda, std::vector<double> &local);
  /// Set the constrained owned dofs of u to their values at lambda.
  PetscErrorCode impose_constraints(Vec u, double lambda) const;

  /// The load vector q = -dF/dlambda at (u, lambda): the external loads at load factor 1 and,
  /// for prescribed displacements, what their increase does to the other rows. Exact (loads are
  /// linear in lambda) without prescribed displacements, a central difference in lambda with
  /// them. Collective. (src/assembly/load_vector.cpp)
  PetscErrorCode load_vector(Vec u, double lambda, Vec q);
  /// D = dJ/ds along the linear path (s u0, s) at s = 0 (the geometric stiffness of the state
  /// u0 at load factor 1, for linear buckling), by the central difference
  /// (J(h u0, h) - J(-h u0, -h)) / 2h, constraints imposed at each end. D is a new matrix of
  /// the Jacobian's pattern (the caller destroys it); the Jacobian matrix is overwritten.
  /// Collective. (src/assembly/load_vector.cpp)
  PetscErrorCode path_jacobian_derivative(Vec u0, double h, Mat *D);
  /// m = 1 on the free dofs, 0 on the constrained ones (owned part). Collective.
  PetscErrorCode free_mask(Vec m) const;
  /// The reactions of every support group at the converged state (u, lambda): at each held dof
  /// the gradient of the internal energy less the applied loads there, plus the forces the
  /// supports apply at points that are no dofs (Model::support_point_forces); the loads' total
  /// force and moment. With u0 (the linear model's start state), those of the model linear about
  /// u0 (their derivatives along u - u0 by central differences). Collective.
  /// (src/assembly/reactions.cpp)
  PetscErrorCode reactions(Vec u, double lambda, Reactions &r, Vec u0 = nullptr);
  const Model &model() const { return *model_; }
  /// The six rigid-body modes (translations, rotations about the centroid of the rest shape) in
  /// the global layout, orthonormal; edge unknowns are 0 in each (src/assembly/
  /// near_null_space.cpp). The caller destroys them. Collective.
  PetscErrorCode rigid_body_modes(std::vector<Vec> &modes) const;
  /// Attach them to the matrix as its near null space (MatSetNearNullSpace), for algebraic
  /// multigrid (and to the subdomain matrix, when there is one). Collective.
  PetscErrorCode attach_near_null_space();
  /// With edge unknowns, the two fields of the global layout for PCFIELDSPLIT: the vertex
  /// displacements ("u", with the rigid-body modes composed on it as its near null space) and
  /// the edge rotations ("r"). The caller destroys them. Collective.
  PetscErrorCode field_splits(IS *u, IS *r) const;

  /// Domain decomposition (src/assembly/subdomains.cpp): the Jacobian also as a MATIS whose
  /// local matrix on each rank is the Hessian of the rank's own elements (its subdomain's
  /// Neumann matrix), for PCBDDC; from then on jacobian() fills it too. Collective.
  PetscErrorCode setup_subdomain_matrix();
  Mat subdomain_matrix() const { return P_; }
  /// The constrained dofs in the subdomain matrix's local numbering (the caller destroys it).
  PetscErrorCode subdomain_dirichlet(IS *is) const;
  /// The vertices some rank's elements touch without a triangle of that rank holding them (no
  /// membrane stiffness there), as PCBDDC's primal vertices, in the local numbering. Collective.
  PetscErrorCode subdomain_primal(IS *is);
  /// The fields of the subdomain matrix's local dofs: x, y, z of the vertices and (with edge
  /// unknowns) the edge rotations, so that PCBDDC averages each field apart. The caller destroys
  /// them.
  PetscErrorCode subdomain_fields(std::vector<IS> &fields) const;

  double assembly_seconds() const { return assembly_seconds_; }
  /// How many times the Jacobian's element positions were recorded: 1 after the first Jacobian,
  /// and again only if the model's sequence of element Hessians changed (0 before any).
  int jacobian_recordings() const;
  PetscInt global_dofs() const { return global_dofs_; }

  /// Where the dofs of a local node live. Nodes as in ElementSink: vertex v < nl (3 dofs), edge
  /// e as node nl + e (1 dof). Three numberings: the model's local state (ldof: vertices, owned
  /// then ghosts, then edges), the PETSc local form of the ghosted vectors (plocal: owned vertex
  /// dofs, owned edge dofs, then the ghosts' dofs) and global (gdof).
  struct NodeMap {
    int nl = 0, no = 0, nel = 0, neo = 0; ///< local/owned vertices, local/owned edge unknowns
    std::vector<PetscInt> vertex_gdof, edge_gdof; ///< global number of each node's first dof
    int width(int n) const { return n < nl ? 3 : 1; }
    bool owned(int n) const { return n < nl ? n < no : n - nl < neo; }
    int ldof(int n) const { return n < nl ? 3 * n : 3 * nl + (n - nl); }
    int owned_dofs() const { return 3 * no + neo; }
    int ghost_index(int n) const { return n < nl ? n - no : (nl - no) + (n - nl - neo); }
    PetscInt plocal(int n) const {
      if (n < nl) return n < no ? 3 * n : owned_dofs() + 3 * (n - no);
      const int e = n - nl;
      return e < neo ? 3 * no + e : owned_dofs() + 3 * (nl - no) + (e - neo);
    }
    PetscInt gdof(int n) const { return n < nl ? vertex_gdof[n] : edge_gdof[n - nl]; }
  };
  const NodeMap &nodes() const { return nodes_; }

private:
  PetscErrorCode gather_local(Vec u, double lambda);
  PetscErrorCode insert_pattern(const std::vector<std::vector<PetscInt>> &cols,
                                const std::function<int(PetscInt)> &col_width);
  /// PETSc local-form index of the model-local dof d.
  PetscInt petsc_local(int d) const { return perm_.empty() ? d : perm_[d]; }
  PetscErrorCode assemble_subdomains(double lambda);

  const Model *model_ = nullptr;
  Vec work_ = nullptr; ///< ghosted work vector
  Mat J_ = nullptr;
  Mat P_ = nullptr;                 ///< the subdomain matrix (MATIS), when set up
  std::vector<PetscInt> sub_dof_;   ///< model-local dof -> P_'s local index (-1: untouched)
  std::vector<PetscInt> sub_fixed_; ///< P_'s local indices of the constrained dofs
  std::vector<double> ulocal_, glocal_;
  std::vector<char> constrained_; ///< per local dof
  std::unique_ptr<JacobianPlan> plan_;
  NodeMap nodes_;
  std::vector<PetscInt> perm_; ///< model-local dof -> PETSc local-form index (empty: identity)
  PetscInt global_dofs_ = 0;
  double assembly_seconds_ = 0.0;
};

} // namespace thinshell
