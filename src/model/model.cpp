// The Model: the terms a case asks for, built in their evaluation order, and the one loop that
// evaluates them (include/thinshell/model/model.hpp).
#include "thinshell/model/model.hpp"

#include "terms.hpp"
#include "thinshell/model/bending.hpp"

#include <algorithm>
#include <cmath>

namespace thinshell {

Model::Model() = default;
Model::~Model() = default;

PetscErrorCode Model::setup(const Case &c, const LocalMesh &mesh) {
  PetscFunctionBeginUser;
  mesh_ = &mesh;
  settings_ = c.model;
  terms_.clear();
  membrane_ = nullptr;
  curvature_ = nullptr;
  const BendingModelInfo &bending = bending_model(c.model.bending);
  edge_dofs_ = bending.edges;
  PetscCall(supports_.setup(c, mesh));
  PetscCall(sections_.setup(c, mesh));
  if (c.model.membrane != MembraneModel::None) {
    auto m = std::make_unique<MembraneTerm>(
        mesh, sections_, c.model.membrane == MembraneModel::Linear, c.model.linear);
    membrane_ = m.get();
    terms_.push_back(std::move(m));
  }
  if (bending.make) {
    BendingTerms b;
    PetscCall(bending.make(BendingSetup{c, mesh, supports_, sections_}, b));
    curvature_ = b.curvature;
    for (auto &t : b.terms)
      terms_.push_back(std::move(t));
  }
  supports_.finish();
  PetscCall(make_loads(c, mesh, supports_, terms_));
  // -output_fields names fields this model has.
  const std::vector<Field> layout = field_layout();
  for (const std::string &name : c.output.fields) {
    if (name == "none") continue;
    if (std::none_of(layout.begin(), layout.end(),
                     [&](const Field &f) { return f.name == name; })) {
      std::string known;
      for (const Field &f : layout)
        known += (known.empty() ? "" : ", ") + f.name;
      SETERRQ(mesh.comm, PETSC_ERR_USER_INPUT,
              "option -output_fields: this model has no field '%s'; its fields are: %s (or all, "
              "or none)",
              name.c_str(), known.c_str());
    }
  }
  PetscCheck(c.output.fields.size() <= 1 ||
                 std::find(c.output.fields.begin(), c.output.fields.end(), "none") ==
                     c.output.fields.end(),
             mesh.comm, PETSC_ERR_USER_INPUT,
             "option -output_fields: 'none' cannot be combined with field names");
  PetscFunctionReturn(PETSC_SUCCESS);
}

EnergyParts Model::evaluate(const double *u, double lambda, double *grad, ElementSink *hess,
                            bool with_loads) const {
  EnergyParts parts;
  const Scatter out(mesh_->num_local(), grad, hess);
  for (const auto &t : terms_) {
    const Term::Part p = t->part();
    if (p == Term::Part::Loads && !with_loads) continue;
    double &energy = p == Term::Part::Membrane  ? parts.membrane
                     : p == Term::Part::Bending ? parts.bending
                                                : parts.loads;
    t->evaluate(u, lambda, out, energy);
  }
  return parts;
}

void Model::for_each_stencil(const StencilVisitor &f) const {
  for (const auto &t : terms_)
    t->for_each_stencil(f);
}

bool Model::conservative() const {
  for (const auto &t : terms_)
    if (!t->conservative()) return false;
  return true;
}

void Model::apply_constraints(double *u, double lambda) const {
  const auto &dofs = supports_.constrained_dofs();
  const auto &values = supports_.constrained_values();
  for (std::size_t i = 0; i < dofs.size(); ++i)
    u[dofs[i]] = lambda * values[i];
}

void Model::load_forces(const double *u, double lambda, double *f, double *magnitude) const {
  double mag = 0.0;
  for (const auto &t : terms_)
    t->load_forces(u, lambda, f, mag);
  if (magnitude) *magnitude += mag;
}

void Model::support_point_forces(const double *u, double lambda,
                                 std::vector<PointForce> &out) const {
  out.clear();
  for (const auto &t : terms_)
    t->support_point_forces(u, lambda, out);
}

void Model::accept(const double *u) {
  for (auto &t : terms_)
    t->accept(u);
}

void Model::guest_membrane_hessians(const double *u, ElementSink *hess) const {
  if (!membrane_) return;
  std::vector<std::array<int, 3>> neighbours;
  for (const auto &t : terms_)
    t->stencil_triangles(neighbours);
  membrane_->guest_hessians(u, hess, neighbours);
}

SceneSupports Model::scene_supports() const {
  const LocalMesh &m = *mesh_;
  SceneSupports s;
  s.held.assign(m.num_local(), 0u);
  for (int d : supports_.constrained_dofs())
    if (d < 3 * m.num_local()) s.held[d / 3] |= 1u << (d % 3); // not the edge rotations
  s.edge.assign(m.boundary.size(), SceneSupports::kNone);
  for (const ClampedEdge &ce : supports_.clamped())
    s.edge[ce.boundary] = SceneSupports::kClamped;
  for (const SymmetryEdge &se : supports_.symmetry())
    if (s.edge[se.boundary] == SceneSupports::kNone) s.edge[se.boundary] = SceneSupports::kSymmetry;
  return s;
}

} // namespace thinshell
