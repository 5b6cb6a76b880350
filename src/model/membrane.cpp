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

MembraneTerm::MembraneTerm(const LocalMesh &mesh, const Material &material, bool linear)
    : mesh_(mesh), material_(material), linear_(linear) {
  tri_.reserve(mesh.tri.size());
  for (const auto &t : mesh.tri)
    tri_.push_back({t, kernels::membrane_rest(rest_stencil<3>(mesh, t))});
}

double MembraneTerm::element(const Triangle &m, const double *u, Vec9 *g, Mat9 *K) const {
  Vec9 uu;
  for (int k = 0; k < 3; ++k)
    for (int d = 0; d < 3; ++d)
      uu[3 * k + d] = u[3 * m.v[k] + d];
  const double E = material_.E, nu = material_.nu, t = material_.thickness;
  return linear_ ? kernels::membrane_linear(m.rest, uu, E, nu, t, g, K)
                 : kernels::membrane_stvk(m.rest, uu, E, nu, t, g, K);
}

void MembraneTerm::evaluate(const double *u, double, const Scatter &out, double &energy) const {
  Vec9 g9;
  Mat9 K9;
  Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9;
  for (const auto &m : tri_) {
    energy +=
        element(m, u, out.wants_gradient() ? &g9 : nullptr, out.wants_hessian() ? &K9 : nullptr);
    if (out.wants_hessian()) H9 = K9;
    out.add(3, m.v.data(), g9.data(), H9.data());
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
    element(m, u, nullptr, &K9);
    H9 = K9;
    hess->add(3, m.v.data(), H9.data());
  }
}

} // namespace thinshell
