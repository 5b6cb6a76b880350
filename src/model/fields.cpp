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
#include "thinshell/kernels/laminate.hpp"
#include "thinshell/kernels/recovery.hpp"
#include "thinshell/kernels/resultants.hpp"
#include "thinshell/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

std::vector<Field> Model::recovered_layout() {
  std::vector<Field> out;
  for (const char *n : {"membrane_force", "moment", "stress_top", "stress_bottom"})
    out.push_back({std::string(n) + "_nodal", FieldCenter::Node, FieldType::Tensor, {}, false});
  for (const char *n : {"von_mises_top_nodal", "von_mises_bottom_nodal"})
    out.push_back({n, FieldCenter::Node, FieldType::Scalar, {}, false});
  out.push_back({"error_estimate", FieldCenter::Cell, FieldType::Scalar, {}, false});
  return out;
}

std::vector<Field> Model::field_layout() const {
  std::vector<Field> out = raw_layout();
  for (auto &f : recovered_layout())
    out.push_back(std::move(f));
  return out;
}

const Eigen::Matrix<double, 6, 6> &Model::compliance(int t) const {
  const bool membrane = settings_.membrane != MembraneModel::None;
  if (sections_.plain()) {
    if (section_compliance_.empty())
      for (const SectionData &sec : sections_.sections()) {
        const kernels::Mat3 A = membrane
                                    ? kernels::isotropic_stiffness(sec.E, sec.nu, sec.thickness)
                                    : kernels::Mat3(kernels::Mat3::Zero());
        const double t3 = sec.thickness * sec.thickness * sec.thickness / 12.0;
        section_compliance_.push_back(kernels::section_compliance(
            A, kernels::Mat3::Zero(), kernels::isotropic_stiffness(sec.E, sec.nu, t3)));
      }
    return section_compliance_[sections_.of_triangle(t)];
  }
  const kernels::SectionStiffness st = sections_.rest_frame(t);
  compliance_scratch_ =
      membrane ? kernels::section_compliance(st.A, st.B, st.D)
               : kernels::section_compliance(kernels::Mat3::Zero(), kernels::Mat3::Zero(), st.D);
  return compliance_scratch_;
}

std::vector<Field> Model::raw_layout() const {
  std::vector<Field> out;
  for (const auto &f : kFields)
    out.push_back({f.name, FieldCenter::Cell, f.type, {}, f.probe});
  // Sections: the strain and curvature change; laminates: the plies' stresses, failure index.
  const bool plain = sections_.plain();
  const int plies = sections_.any_laminate() ? sections_.max_plies() : 0;
  if (!plain) {
    out.push_back({"membrane_strain", FieldCenter::Cell, FieldType::Tensor, {}, true});
    out.push_back({"curvature_change", FieldCenter::Cell, FieldType::Tensor, {}, true});
  }
  for (int k = 0; k < plies; ++k) {
    out.push_back({"ply_stress_bottom_" + std::to_string(k + 1),
                   FieldCenter::Cell,
                   FieldType::Vector,
                   {},
                   true});
    out.push_back({"ply_stress_top_" + std::to_string(k + 1),
                   FieldCenter::Cell,
                   FieldType::Vector,
                   {},
                   true});
  }
  bool strengths = false;
  for (const auto &d : sections_.sections())
    for (const auto &p : d.plies)
      strengths = strengths || (d.triangles > 0 && p.material.has_strengths());
  const bool index = plies > 0 && strengths;
  if (index) out.push_back({"failure_index", FieldCenter::Cell, FieldType::Scalar, {}, true});
  // Several sections: each triangle's thickness (the face stresses are N/t +- 6 M/t^2 with it).
  const bool thickness = sections_.sections().size() > 1;
  if (thickness) out.push_back({"thickness", FieldCenter::Cell, FieldType::Scalar, {}, false});
  return out;
}

std::vector<Field> Model::fields(const double *u, double lambda) const {
  const LocalMesh &m = *mesh_;
  const std::size_t nt = m.tri.size();
  const kernels::Kinematics kin = settings_.linear ? kernels::Kinematics::Linear
                                  : settings_.membrane == MembraneModel::Linear
                                      ? kernels::Kinematics::SmallStrain
                                      : kernels::Kinematics::Finite;
  const bool membrane = settings_.membrane != MembraneModel::None;
  std::vector<Field> out = raw_layout();
  const bool plain = sections_.plain();
  const int plies = sections_.any_laminate() ? sections_.max_plies() : 0;
  const bool index =
      std::any_of(out.begin(), out.end(), [](const Field &f) { return f.name == "failure_index"; });
  const bool thickness =
      std::any_of(out.begin(), out.end(), [](const Field &f) { return f.name == "thickness"; });
  for (auto &f : out)
    f.values.reserve(nt * static_cast<std::size_t>(f.components()));
  auto append = [](Field &f, const kernels::Mat3 &a) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        f.values.push_back(a(i, j));
  };
  // The fields every triangle has (kFields' order).
  auto append_common = [&](const kernels::Resultants &r) {
    append(out[0], r.N);
    append(out[1], r.M);
    append(out[2], r.top);
    append(out[3], r.bottom);
    out[4].values.push_back(r.von_mises_top);
    out[5].values.push_back(r.von_mises_bottom);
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
    const int ti = static_cast<int>(t);
    const SectionData &sec = sections_.section(ti);
    if (plain) {
      append_common(kernels::triangle_resultants(kernels::membrane_rest(X), uu, dbt, sec.E, sec.nu,
                                                 sec.thickness, kin, membrane));
      if (thickness) out.back().values.push_back(sec.thickness);
      continue;
    }
    const kernels::SectionStiffness st = sections_.rest_frame(ti);
    const kernels::Vec3 NT = lambda * (sec.dT0 * st.NT0 + sec.dTg * st.NTg);
    const kernels::Vec3 MT = lambda * (sec.dT0 * st.MT0 + sec.dTg * st.MTg);
    const kernels::SectionResultants r = kernels::triangle_resultants_section(
        kernels::membrane_rest(X), uu, dbt, st.A, st.B, st.D, NT, MT, sec.thickness, kin, membrane);
    append_common(r);
    append(out[6], r.strain);
    append(out[7], r.curvature);
    if (thickness) out.back().values.push_back(sec.thickness);
    if (plies == 0) continue;
    // The strains in the section's material frame, then each ply's faces in its axes.
    const double psi = sections_.angle(ti);
    const kernels::Vec3 e0 = kernels::strain_rotation(psi) * r.e0;
    const kernels::Vec3 kk = kernels::strain_rotation(psi) * r.k;
    double fi = 0; // plies without strengths: 0
    double z = -0.5 * sec.thickness;
    for (int k = 0; k < plies; ++k) {
      Field &bottom = out[8 + 2 * k], &top = out[9 + 2 * k];
      if (k >= static_cast<int>(sec.plies.size())) { // a section of fewer plies: 0
        for (int c = 0; c < 3; ++c) {
          bottom.values.push_back(0.0);
          top.values.push_back(0.0);
        }
        continue;
      }
      const kernels::Ply &p = sec.plies[k];
      const double z1 = z + p.thickness;
      for (const double zz : {z, z1}) {
        const double dT = lambda * (sec.dT0 + sec.dTg * zz / sec.thickness);
        const kernels::Vec3 sp = kernels::ply_stress(p, e0, kk, zz, dT);
        Field &f = zz == z ? bottom : top;
        for (int c = 0; c < 3; ++c)
          f.values.push_back(sp[c]);
        const double f_ply = kernels::failure_index(p.material, sp);
        if (std::isfinite(f_ply)) fi = std::max(fi, f_ply);
      }
      z = z1;
    }
    if (index) out[8 + 2 * plies].values.push_back(fi);
  }
  return out;
}

} // namespace thinshell
