// What the reactions need from the Model: the applied loads as forces, and the forces that the
// supports apply at points that carry no dof (ghost wings and flaps of clamps, mirror images on
// symmetry planes).
#include "thinshell/model/model.hpp"

#include "thinshell/kernels/pressure.hpp"

#include <cmath>

namespace thinshell {

using kernels::Mat12;
using kernels::Vec12;
using kernels::Vec9;

void Model::load_forces(const double *u, double lambda, double *f, double *magnitude) const {
  const int nl = mesh_->num_local();
  double mag = 0.0;
  for (int v = 0; v < nl; ++v) {
    double n2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double fd = lambda * dead_force_[3 * v + d];
      f[3 * v + d] += fd;
      n2 += fd * fd;
    }
    mag += std::sqrt(n2);
  }
  if (pressure_ != 0.0) {
    // Both forms of the follower pressure: the forces p A n / 3 on the deformed triangles.
    for (const auto &tv : mesh_->tri) {
      Vec9 x, g;
      stencil_x(tv, u, x);
      kernels::pressure_force(x, lambda * pressure_, &g, nullptr);
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          f[3 * tv[k] + d] += g[3 * k + d];
      mag += 3.0 * g.head<3>().norm();
    }
  }
  // Follower moments: minus the gradient of their potential -M phi, term by term.
  std::vector<double> g;
  for (const auto &w : wings_) {
    if (w.kind != WingKind::Follow) continue;
    if (g.empty()) g.assign(num_local_dofs(), 0.0);
    for (int v : w.v)
      for (int d = 0; d < 3; ++d)
        g[3 * v + d] = 0.0;
    wing_term(w, u, lambda, g.data(), nullptr);
    // A vertex may appear once only in a stencil: read each back and clear it.
    for (int v : w.v) {
      double n2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        f[3 * v + d] -= g[3 * v + d];
        n2 += g[3 * v + d] * g[3 * v + d];
        g[3 * v + d] = 0.0;
      }
      mag += std::sqrt(n2);
    }
  }
  if (magnitude) *magnitude += mag;
}

void Model::support_point_forces(const double *u, std::vector<PointForce> &out) const {
  out.clear();
  // Mirror image m = R x + c of a point x (R: -1 on the plane's axis): the force g at m is the
  // mirror half's; the copy R g that the term folded into x is taken back.
  auto mirrored = [&](int group, int axis, const Eigen::Vector3d &xq, const Eigen::Vector3d &xm,
                      const Eigen::Vector3d &gm) {
    Eigen::Vector3d rg = gm;
    rg[axis] = -rg[axis];
    out.push_back({group, xm, gm, Eigen::Vector3d::Zero()});
    out.push_back({group, xq, -rg, Eigen::Vector3d::Zero()});
  };
  for (const auto &w : wings_) {
    if (w.kind == WingKind::Follow || w.group < 0) continue;
    Vec9 y;
    stencil_x(w.v, u, y);
    Vec12 x, g12;
    x.head<9>() = y;
    if (w.kind == WingKind::Fixed) {
      x.segment<3>(9) = Eigen::Vector3d(w.wing[0], w.wing[1], w.wing[2]);
    } else {
      x.segment<3>(9) = y.head<3>();
      x[9 + w.axis] = 2 * w.plane - y[w.axis];
    }
    kernels::hinge_bending(hinge_energy_, x, w.theta_rest, w.kw, &g12, nullptr);
    const Eigen::Vector3d x3 = x.segment<3>(9), g3 = g12.segment<3>(9);
    if (w.kind == WingKind::Fixed)
      out.push_back({w.group, x3, g3, Eigen::Vector3d::Zero()});
    else
      mirrored(w.group, w.axis, y.head<3>(), x3, g3);
  }
  const double E = material_.E, nu = material_.nu, t = material_.thickness;
  for (const auto &m : midedge_) {
    if (m.group[0] < 0 && m.group[1] < 0 && m.group[2] < 0) continue;
    kernels::Vec18 x;
    Eigen::Vector3d phi;
    midedge_stencil(m, u, x, phi);
    Vec9 fixed;
    Eigen::Vector3d gf[3], gphi = Eigen::Vector3d::Zero();
    if (edge_dofs_) {
      kernels::Vec21 g;
      kernels::morley_bending(x, phi, m.s, m.rest, m.kinds, E, nu, t, &g, nullptr, &fixed);
      for (int k = 0; k < 3; ++k)
        gf[k] = g.segment<3>(9 + 3 * k);
      gphi = g.tail<3>();
    } else {
      kernels::Vec18 g;
      kernels::midedge_bending(x, m.rest, m.kinds, E, nu, t, &g, nullptr, &fixed);
      for (int k = 0; k < 3; ++k)
        gf[k] = g.segment<3>(9 + 3 * k);
    }
    for (int k = 0; k < 3; ++k) {
      if (m.group[k] < 0) continue;
      const Eigen::Vector3d xf = x.segment<3>(9 + 3 * k);
      if (m.kinds[k] == kernels::EdgeKind::Fixed) {
        out.push_back({m.group[k], xf, fixed.segment<3>(3 * k), Eigen::Vector3d::Zero()});
      } else if (m.mirror[k] >= 0) {
        mirrored(m.group[k], m.mirror[k], x.segment<3>(3 * k), xf, gf[k]);
        if (edge_dofs_) {
          // Edge k runs from q_{k+1} to q_{k+2}; s_k = +1 when that is its first-to-second sense.
          const Eigen::Vector3d a = x.segment<3>(3 * ((k + 1) % 3)),
                                b = x.segment<3>(3 * ((k + 2) % 3));
          const Eigen::Vector3d te = m.s[k] * (b - a).normalized();
          out.push_back({m.group[k], a, Eigen::Vector3d::Zero(), gphi[k] * te});
        }
      }
    }
  }
}

} // namespace thinshell
