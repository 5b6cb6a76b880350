// The guest membrane triangles of a rank (Model::guest_membrane_hessians): the other ranks'
// triangles whose three vertices one of this rank's stencils holds, that is the neighbour
// triangle across a hinge (its far vertex) or a mid-edge flap on the partition boundary. Not
// part of the energy: the subdomain matrices of domain decomposition add their membrane
// Hessians, so that no vertex of a subdomain lacks membrane stiffness (src/assembly/
// subdomains.cpp says why).
#include "thinshell/model/model.hpp"

#include <algorithm>
#include <utility>

namespace thinshell {

using kernels::Mat9;
using kernels::Vec9;

void Model::build_guest_membrane() const {
  guest_membrane_.clear();
  guests_built_ = true;
  if (membrane_.empty()) return;
  using Tri = std::array<int, 3>;
  auto key = [](Tri t) {
    std::sort(t.begin(), t.end());
    return t;
  };
  std::vector<Tri> owned;
  owned.reserve(membrane_.size());
  for (const auto &m : membrane_)
    owned.push_back(key(m.v));
  std::sort(owned.begin(), owned.end());
  std::vector<std::pair<Tri, Tri>> guests; // (key, triangle as the stencil orders it)
  auto visit = [&](const Tri &t) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0) return;
    const Tri k = key(t);
    if (!std::binary_search(owned.begin(), owned.end(), k)) guests.emplace_back(k, t);
  };
  for (const auto &h : hinges_) {
    visit({h.v[0], h.v[1], h.v[2]});
    visit({h.v[3], h.v[2], h.v[1]});
  }
  for (const auto &m : midedge_)
    for (int k = 0; k < 3; ++k)
      visit({m.v[(k + 1) % 3], m.v[(k + 2) % 3], m.v[3 + k]});
  std::sort(guests.begin(), guests.end());
  guests.erase(std::unique(guests.begin(), guests.end(),
                           [](const auto &x, const auto &y) { return x.first == y.first; }),
               guests.end());
  for (const auto &g : guests) {
    Vec9 X;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        X[3 * k + d] = mesh_->x[g.second[k]][d];
    guest_membrane_.push_back({g.second, kernels::membrane_rest(X)});
  }
}

void Model::guest_membrane_hessians(const double *u, ElementSink *hess) const {
  if (!guests_built_) build_guest_membrane();
  const double E = material_.E, nu = material_.nu, t = material_.thickness;
  const bool linear_membrane = settings_.membrane == MembraneModel::Linear;
  Vec9 uu;
  Mat9 K9;
  Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9;
  for (const auto &m : guest_membrane_) {
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        uu[3 * k + d] = u[3 * m.v[k] + d];
    if (linear_membrane)
      kernels::membrane_linear(m.rest, uu, E, nu, t, nullptr, &K9);
    else
      kernels::membrane_stvk(m.rest, uu, E, nu, t, nullptr, &K9);
    H9 = K9;
    hess->add(3, m.v.data(), H9.data());
  }
}

} // namespace thinshell
