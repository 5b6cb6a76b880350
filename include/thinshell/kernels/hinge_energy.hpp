// Bending energies per hinge, psi(theta), and their chain rule onto the 12 stencil coordinates.
//
// Notation and derivations: docs/theory/hinge_energies.md (stencil: docs/theory/hinge_angle.md).
// Pure functions: no PETSc, no MPI, no mesh.
#pragma once

#include <cmath>

#include "thinshell/kernels/common.hpp"
#include "thinshell/kernels/hinge_angle.hpp"

namespace thinshell::kernels {

// a wrapped into (-pi, pi] (std::remainder is exact, so wrapping adds no round-off).
inline double wrap_angle(double a) {
  double r = std::remainder(a, 2.0 * M_PI);
  if (r <= -M_PI) r += 2.0 * M_PI;
  return r;
}

// Plate bending rigidity D = E t^3 / (12 (1 - nu^2)).
inline double plate_rigidity(double E, double nu, double t) {
  return E * t * t * t / (12.0 * (1.0 - nu * nu));
}

// Plate-consistent hinge stiffness k w with k = D/6 and w = 3 |e_rest|^2 / A_e, A_e the sum of
// the two rest triangle areas (docs/theory/hinge_energies.md, "Stiffness and weight"): k w =
// D |e_rest|^2 / (2 A_e). This gives the plate's stiffness on an equilateral mesh where Poisson's
// ratio does not matter; the hinge model cannot represent nu (effective nu = -1/3:
// docs/theory/hinge_energies.md, Effective Poisson ratio) and is mesh-anisotropic elsewhere.
inline double hinge_stiffness(double D, double edge_length_rest, double area_rest) {
  return D / 6.0 * 3.0 * edge_length_rest * edge_length_rest / area_rest;
}

enum class HingeEnergy { Shells, Willmore, Cloth };

// psi(theta) of one hinge and its first two derivatives with respect to theta. kw = k w (see
// hinge_stiffness), delta = wrap_angle(theta - theta_rest) in (-pi, pi]. Each form has its
// minimum psi = 0 at delta = 0 with psi''(0) = 2 kw, i.e. psi = kw delta^2 + O(delta^3):
//
//   Shells   (discrete shells):   psi = kw delta^2
//                                 psi' = 2 kw delta,  psi'' = 2 kw.
//            Continuous everywhere (psi = kw pi^2 at delta = +-pi), with a kink of psi' there.
//   Willmore (discrete Willmore, the paper's a sin^2(theta/2) about the rest angle):
//                                 psi = 4 kw sin^2(delta/2) = 2 kw (1 - cos delta)
//                                 psi' = 2 kw sin delta,  psi'' = 2 kw cos delta.
//            Smooth and 2 pi periodic; it softens at large |delta| and is concave past pi/2.
//   Cloth    (the paper's clothing model a (cos(theta/2) - b theta), Bridson et al. 2003
//            forces ~ sin(theta/2) - sin(theta_rest/2)), with a = -8 kw / cos(theta_rest/2),
//            b = -sin(theta_rest/2)/2 (minimum at theta_rest, psi'' = 2 kw there) and a
//            constant that makes psi(theta_rest) = 0. Written in delta (theta = theta_rest +
//            delta) with tau = tan(theta_rest/2):
//                                 psi = 8 kw [ 1 - cos(delta/2) + tau (sin(delta/2) - delta/2) ]
//                                 psi' = 4 kw [ sin(delta/2) + tau (cos(delta/2) - 1) ]
//                                 psi'' = 2 kw [ cos(delta/2) - tau sin(delta/2) ].
//            For theta_rest = 0 this is 8 kw (1 - cos(delta/2)), continuous at delta = +-pi. For
//            theta_rest != 0 the model is not 2 pi periodic: psi jumps by 8 kw tau (2 - pi) at
//            delta = +-pi (the far side of the rest angle; theta = +-pi itself is smooth), and
//            tau blows up as theta_rest -> +-pi (a rest fold cannot be modelled).
//
// Any of psi, dpsi, d2psi may be null.
inline void hinge_psi(HingeEnergy kind, double theta, double theta_rest, double kw, double *psi,
                      double *dpsi, double *d2psi) {
  const double delta = wrap_angle(theta - theta_rest);
  double p = 0, dp = 0, d2p = 0;
  switch (kind) {
  case HingeEnergy::Shells:
    p = kw * delta * delta;
    dp = 2.0 * kw * delta;
    d2p = 2.0 * kw;
    break;
  case HingeEnergy::Willmore: {
    const double sh = std::sin(0.5 * delta);
    p = 4.0 * kw * sh * sh;
    dp = 2.0 * kw * std::sin(delta);
    d2p = 2.0 * kw * std::cos(delta);
    break;
  }
  case HingeEnergy::Cloth: {
    const double tau = std::tan(0.5 * theta_rest);
    const double sh = std::sin(0.5 * delta), ch = std::cos(0.5 * delta);
    // 1 - cos(delta/2) = 2 sin^2(delta/4) avoids cancellation at small delta.
    const double s4 = std::sin(0.25 * delta);
    p = 8.0 * kw * (2.0 * s4 * s4 + tau * (sh - 0.5 * delta));
    dp = 4.0 * kw * (sh - tau * 2.0 * s4 * s4);
    d2p = 2.0 * kw * (ch - tau * sh);
    break;
  }
  }
  if (psi) *psi = p;
  if (dpsi) *dpsi = dp;
  if (d2psi) *d2psi = d2p;
}

// Energy psi(theta(x)) of one hinge, and its gradient (12) and Hessian (12 x 12, symmetric) with
// respect to x = [x0; x1; x2; x3] (docs/theory/hinge_energies.md, "Derivatives"):
//   grad psi = psi' grad theta,   Hess psi = psi' Hess theta + psi'' grad theta grad theta^T.
// This is the exact Hessian, not a PSD projection (it is indefinite when psi' Hess theta
// dominates). grad and hess may be null. Degenerate stencils: see hinge_angle.
inline double hinge_bending(HingeEnergy kind, const Vec12 &x, double theta_rest, double kw,
                            Vec12 *grad, Mat12 *hess) {
  if (!grad && !hess) {
    double p;
    hinge_psi(kind, hinge_angle(x, nullptr, nullptr), theta_rest, kw, &p, nullptr, nullptr);
    return p;
  }
  Vec12 g;
  const double theta = hinge_angle(x, &g, hess);
  double p, dp, d2p;
  hinge_psi(kind, theta, theta_rest, kw, &p, &dp, &d2p);
  if (hess) {
    *hess *= dp;
    hess->noalias() += d2p * g * g.transpose();
  }
  if (grad) *grad = dp * g;
  return p;
}

} // namespace thinshell::kernels
