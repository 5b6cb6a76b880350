// Membrane stretching over the rank's triangles (kernels/membrane.hpp: St. Venant-Kirchhoff in
// plane stress with the strain from the displacement gradient, or the linear small-strain
// membrane), and the guest triangles of domain decomposition: the other ranks' triangles whose
// three vertices one of this rank's stencils holds (the neighbour triangle across a hinge, or a
// mid-edge flap on the partition boundary). The guests are not part of the energy: the subdomain
// matrices add their membrane Hessians, so that no vertex of a subdomain lacks membrane
// stiffness (src/assembly/subdomains.cpp says why).
#include "terms.hpp"

#include <algorithm>
#include <utility>

namespace thinshell {

using kernels::Mat9;
using kernels::Vec9;

MembraneTerm::MembraneTerm(const LocalMesh &mesh, const SectionMap &sections, bool linear,
                           bool linear_model)
    : mesh_(mesh), sections_(sections), linear_(linear), linear_model_(linear_model) {
  tri_.reserve(mesh.tri.size());
  for (const auto &t : mesh.tri)
    tri_.push_back({t, kernels::membrane_rest(rest_stencil<3>(mesh, t))});
}

// An isotropic section without a temperature: the isotropic kernels; any other, the section's A
// and thermal prestress in the triangle's rest frame (t: its local triangle; guests have none).
double MembraneTerm::element(const Triangle &m, int s, int t, const double *u, double lambda,
                             Vec9 *g, Mat9 *K) const {
  Vec9 uu;
  for (int k = 0; k < 3; ++k)
    for (int d = 0; d < 3; ++d)
      uu[3 * k + d] = u[3 * m.v[k] + d];
  const SectionData &sec = sections_.sections()[s];
  if (sec.isotropic && !sec.thermal()) {
    const double E = sec.E, nu = sec.nu, th = sec.thickness;
    return linear_ ? kernels::membrane_linear(m.rest, uu, E, nu, th, g, K)
                   : kernels::membrane_stvk(m.rest, uu, E, nu, th, g, K);
  }
  const kernels::SectionStiffness st = t >= 0 ? sections_.rest_frame(t) : sec.stiffness;
  const kernels::Vec3 N0 = lambda * (sec.dT0 * st.NT0 + sec.dTg * st.NTg);
  if (linear_model_ && sec.thermal()) {
    // Small-deflection theory: the thermal prestress is the load it exerts at rest, constant
    // (the load vector of linear thermal stress analysis), W = W_el(u) + g_T . u, with no
    // stiffness of its own (its geometric stiffness is of second order): the Hessian the linear
    // solve uses, and what the reactions' linearization of the gradient sees.
    double W = kernels::membrane_section(m.rest, uu, st.A, kernels::Vec3::Zero(), linear_, g, K);
    Vec9 gT;
    kernels::membrane_section(m.rest, Vec9::Zero(), kernels::Mat3::Zero(), N0, linear_, &gT,
                              nullptr);
    W += gT.dot(uu);
    if (g) *g += gT;
    return W;
  }
  return kernels::membrane_section(m.rest, uu, st.A, N0, linear_, g, K);
}

void MembraneTerm::evaluate(const double *u, double lambda, const Scatter &out,
                            double &energy) const {
  Vec9 g9;
  Mat9 K9;
  Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9;
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const Triangle &m = tri_[t];
    const int ti = static_cast<int>(t);
    energy += element(m, sections_.of_triangle(ti), ti, u, lambda,
                      out.wants_gradient() ? &g9 : nullptr, out.wants_hessian() ? &K9 : nullptr);
    if (out.wants_hessian()) H9 = K9;
    out.add(3, m.v.data(), g9.data(), H9.data());
  }
}

void MembraneTerm::load_forces(const double * /*u*/, double lambda, double * /*f*/,
                               double &magnitude) const {
  // The thermal element forces at rest: the gradient of -A_rest e.N0 alone (A = 0).
  Vec9 g;
  const Vec9 zero = Vec9::Zero();
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const int ti = static_cast<int>(t);
    const SectionData &sec = sections_.section(ti);
    if (!sec.thermal()) continue;
    const kernels::SectionStiffness st = sections_.rest_frame(ti);
    const kernels::Vec3 N0 = lambda * (sec.dT0 * st.NT0 + sec.dTg * st.NTg);
    kernels::membrane_section(tri_[t].rest, zero, kernels::Mat3::Zero(), N0, linear_, &g, nullptr);
    for (int k = 0; k < 3; ++k)
      magnitude += g.segment<3>(3 * k).norm();
  }
}

void MembraneTerm::for_each_stencil(const StencilVisitor &f) const {
  for (const auto &m : tri_)
    f(3, m.v.data());
}

void MembraneTerm::guest_hessians(const double *u, ElementSink *hess,
                                  const std::vector<std::array<int, 3>> &neighbours) const {
  using Tri = std::array<int, 3>;
  if (!guests_built_) {
    guests_built_ = true;
    auto key = [](Tri t) {
      std::sort(t.begin(), t.end());
      return t;
    };
    std::vector<Tri> owned;
    owned.reserve(tri_.size());
    for (const auto &m : tri_)
      owned.push_back(key(m.v));
    std::sort(owned.begin(), owned.end());
    std::vector<std::pair<Tri, Tri>> guests; // (key, triangle as the stencil orders it)
    for (const Tri &t : neighbours) {
      if (t[0] < 0 || t[1] < 0 || t[2] < 0) continue;
      const Tri k = key(t);
      if (!std::binary_search(owned.begin(), owned.end(), k)) guests.emplace_back(k, t);
    }
    std::sort(guests.begin(), guests.end());
    guests.erase(std::unique(guests.begin(), guests.end(),
                             [](const auto &x, const auto &y) { return x.first == y.first; }),
                 guests.end());
    for (const auto &g : guests)
      guests_.push_back({g.second, kernels::membrane_rest(rest_stencil<3>(mesh_, g.second))});
  }
  Mat9 K9;
  Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9;
  for (const auto &m : guests_) {
    // Another rank's triangle: its section is not known here; the default section's membrane
    // (a preconditioner's, not the energy's).
    element(m, 0, -1, u, 1.0, nullptr, &K9);
    H9 = K9;
    hess->add(3, m.v.data(), H9.data());
  }
}

} // namespace thinshell
