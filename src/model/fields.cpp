// The stress resultants of the model's triangles (Model::fields): membrane force, bending moment,
// face stresses and their von Mises values, per local triangle (docs/theory/resultants.md).
//
// The bending term gives each triangle's change of second fundamental form db = b - b_rest
// (kernels/midedge.hpp, edge basis), with the edge kinds of its energy (free and pinned edges:
// Free; clamped edges: Fixed against the clamp's ghost wing; symmetry planes: the mirrored flap):
//   morley   the edge-director b of its energy (vertex positions and edge angles);
//   midedge  the averaged mid-edge b of its energy;
//   hinge    the averaged mid-edge b of its hinge angles: the triangle curvature gathered from
//            its three hinges, K ~= (1/A) sum_e (theta_e - theta_rest_e)/2 |e| n_e n_e^T
//            (kernels/resultants.hpp). The moment then uses the material's nu, not the hinge
//            energy's effective nu = -1/3 (docs/theory/hinge_energies.md, Effective Poisson
//            ratio): where the hinge model's curvatures are right (deflections that do not
//            depend on nu), so are its moments;
//   none     db = 0 (no moment).
// Under -model_linear db is linearized about the rest state and the membrane strain is the small
// strain, and the tensors stay in the rest plane (kernels::Kinematics::Linear); with
// -model_membrane linear the strain is the small strain, pushed to the deformed surface.
#include "thinshell/kernels/resultants.hpp"
#include "thinshell/model/model.hpp"

namespace thinshell {

namespace {

// The fields, in the order fields() returns them.
struct FieldInfo {
  const char *name;
  FieldType type;
  bool probe;
};
constexpr FieldInfo kFields[] = {
    {"membrane_force", FieldType::Tensor, true}, {"moment", FieldType::Tensor, true},
    {"stress_top", FieldType::Tensor, false},    {"stress_bottom", FieldType::Tensor, false},
    {"von_mises_top", FieldType::Scalar, false}, {"von_mises_bottom", FieldType::Scalar, false}};

constexpr int values_per_triangle() {
  int n = 0;
  for (const auto &f : kFields)
    n += f.type == FieldType::Tensor ? 9 : f.type == FieldType::Vector ? 3 : 1;
  return n;
}
// -output_resultants' help says how many values a triangle writes.
static_assert(values_per_triangle() == OutputSettings::kResultantValuesPerTriangle,
              "OutputSettings::kResultantValuesPerTriangle is not what fields() writes");

} // namespace

std::vector<Field> Model::fields(const double *u) const {
  const LocalMesh &m = *mesh_;
  const std::size_t nt = m.tri.size();
  const kernels::Kinematics kin = settings_.linear ? kernels::Kinematics::Linear
                                  : settings_.membrane == MembraneModel::Linear
                                      ? kernels::Kinematics::SmallStrain
                                      : kernels::Kinematics::Finite;
  const bool membrane = settings_.membrane != MembraneModel::None;
  std::vector<Field> out;
  for (const auto &f : kFields)
    out.push_back({f.name, FieldCenter::Cell, f.type, {}, f.probe});
  for (auto &f : out)
    f.values.reserve(nt * static_cast<std::size_t>(f.components()));
  auto append = [](Field &f, const kernels::Mat3 &a) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        f.values.push_back(a(i, j));
  };
  std::vector<Eigen::Matrix2d> db;
  if (curvature_) curvature_->curvature_change(u, db);
  for (std::size_t t = 0; t < nt; ++t) {
    kernels::Vec9 X, uu;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) {
        X[3 * k + d] = m.x[m.tri[t][k]][d];
        uu[3 * k + d] = u[3 * m.tri[t][k] + d];
      }
    const Eigen::Matrix2d dbt = curvature_ ? db[t] : Eigen::Matrix2d(Eigen::Matrix2d::Zero());
    const kernels::Resultants r =
        kernels::triangle_resultants(kernels::membrane_rest(X), uu, dbt, material_.E, material_.nu,
                                     material_.thickness, kin, membrane);
    append(out[0], r.N);
    append(out[1], r.M);
    append(out[2], r.top);
    append(out[3], r.bottom);
    out[4].values.push_back(r.von_mises_top);
    out[5].values.push_back(r.von_mises_bottom);
  }
  return out;
}

} // namespace thinshell
