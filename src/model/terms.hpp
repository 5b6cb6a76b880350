// The term families of the model layer (private): each file builds its terms from the case and
// the rank's mesh, owns their stencils and rest data, and evaluates them through the Term
// interface (include/thinshell/model/term.hpp).
//   membrane.cpp         membrane triangles (and the guest triangles of domain decomposition)
//   hinge_bending.cpp    the hinge model: one term per interior edge
//   boundary_hinges.cpp  the hinge model's supports: boundary hinges of clamps, symmetry planes
//   midedge_bending.cpp  the mid-edge models (midedge, morley): a triangle and its flaps
//   loads.cpp            end moments, dead loads, pressure
// The bending models are chosen by name from the registry (src/model/bending_models.cpp).
#pragma once

#include "thinshell/case/case.hpp"
#include "thinshell/kernels/hinge_energy.hpp"
#include "thinshell/kernels/membrane.hpp"
#include "thinshell/mesh/local_mesh.hpp"
#include "thinshell/model/bending.hpp"
#include "thinshell/model/sections.hpp"
#include "thinshell/model/supports.hpp"
#include "thinshell/model/term.hpp"

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <vector>

namespace thinshell {

inline Eigen::Vector3d vec(const std::array<double, 3> &a) {
  return {a[0], a[1], a[2]};
}

inline double triangle_area(const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                            const Eigen::Vector3d &c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

/// The rest coordinates of local vertices v[0..N-1] as one stencil vector.
template <int N>
Eigen::Matrix<double, 3 * N, 1> rest_stencil(const LocalMesh &m, const std::array<int, N> &v) {
  Eigen::Matrix<double, 3 * N, 1> X;
  for (int k = 0; k < N; ++k)
    for (int d = 0; d < 3; ++d)
      X[3 * k + d] = m.x[v[k]][d];
  return X;
}

/// The current coordinates (rest plus u) of local vertices v[0..N-1] as one stencil vector.
template <int N>
Eigen::Matrix<double, 3 * N, 1> current_stencil(const LocalMesh &m, const std::array<int, N> &v,
                                                const double *u) {
  Eigen::Matrix<double, 3 * N, 1> x;
  for (int k = 0; k < N; ++k)
    for (int d = 0; d < 3; ++d)
      x[3 * k + d] = m.x[v[k]][d] + u[3 * v[k] + d];
  return x;
}

/// Membrane stretching over every local triangle (St. Venant-Kirchhoff or linear).
class MembraneTerm : public Term {
public:
  /// linear: the small strain (-model_membrane linear); linear_model: -model_linear, under
  /// which a thermal prestress is a load only (no stiffness of its own).
  MembraneTerm(const LocalMesh &mesh, const SectionMap &sections, bool linear, bool linear_model);
  Part part() const override { return Part::Membrane; }
  void evaluate(const double *u, double lambda, const Scatter &out, double &energy) const override;
  void for_each_stencil(const StencilVisitor &f) const override;
  void load_forces(const double *u, double lambda, double *f, double &magnitude) const override;
  /// The membrane Hessians at u of the triangles `neighbours` (each possibly several times, in
  /// any orientation) that are not this rank's, each once, into hess (Model::
  /// guest_membrane_hessians). Built at the first call.
  void guest_hessians(const double *u, ElementSink *hess,
                      const std::vector<std::array<int, 3>> &neighbours) const;

private:
  struct Triangle {
    std::array<int, 3> v;
    kernels::MembraneRest rest;
  };
  /// One triangle's energy at u (section s; guests: the default section) and load factor lambda.
  double element(const Triangle &m, int s, int t, const double *u, double lambda, kernels::Vec9 *g,
                 kernels::Mat9 *K) const;
  const LocalMesh &mesh_;
  const SectionMap &sections_;
  bool linear_, linear_model_;
  std::vector<Triangle> tri_;
  mutable std::vector<Triangle> guests_;
  mutable bool guests_built_ = false;
};

/// The kernel's form of -model_hinge_energy.
kernels::HingeEnergy hinge_energy_kind(HingeEnergyKind k);

/// The mid-edge triangles of every local triangle (src/model/midedge_bending.cpp): the bending
/// of the midedge model (edge_unknowns false) or of the morley model (true), or, for the hinge
/// model, the source of its moments only. Collective.
PetscErrorCode make_midedge(const BendingSetup &s, bool edge_unknowns,
                            std::unique_ptr<BendingTerm> *out);

/// The hinge model's supports (clamps and symmetry planes as boundary hinges).
std::unique_ptr<Term> make_boundary_hinges(const Case &c, const LocalMesh &mesh,
                                           const MeshSupports &supports,
                                           const SectionMap &sections);

/// The loads of the case, in evaluation order: end moments, dead loads (traction and forces),
/// pressure; each only when the case has it. Collective (user errors name the option).
PetscErrorCode make_loads(const Case &c, const LocalMesh &mesh, const MeshSupports &supports,
                          std::vector<std::unique_ptr<Term>> &terms);

} // namespace thinshell
