// Classical lamination theory: the stiffness of a shell section (a homogeneous layer or a stack of
// plies) as the A, B, D matrices and the thermal resultants, in Voigt notation, and the plies'
// stresses and failure index. docs/theory/laminates.md has the theory and the references.
//
// Pure functions: no PETSc, no MPI, no mesh.
//
// Conventions.
//   - Voigt vectors in an in-plane frame (x1, x2): strains (e11, e22, g12 = 2 e12) with the
//     engineering shear, stresses and resultants (s11, s22, s12). A 2 x 2 symmetric tensor T has
//     the strain-like Voigt form (T11, T22, 2 T12) and the stress-like form (T11, T22, T12).
//   - zeta runs through the thickness along the surface's normal n, from -t/2 (bottom) to t/2
//     (top); plies are listed bottom to top. The strain at zeta is e(zeta) = e0 + zeta k, e0 the
//     membrane strain and k the curvature change (K = Dm^-T db Dm^-1 of resultants.hpp: k = -w,ab
//     for a plate deflecting along n), so that
//         N = A e0 + B k - N_T,   M = B e0 + D k - M_T,
//         A = sum_k Qbar_k (z_k+1 - z_k), B = sum_k Qbar_k (z_k+1^2 - z_k^2) / 2,
//         D = sum_k Qbar_k (z_k+1^3 - z_k^3) / 3,
//     and the energy per unit area is e0.A.e0/2 + e0.B.k + k.D.k/2 - e0.N_T - k.M_T.
//   - A ply's angle theta is the angle of its fibre axis 1 from the section's x1 axis, about n
//     (counter-clockwise seen from the top). Qbar = Ts(theta)^-1 Q Te(theta), Ts and Te the
//     rotations of stress-like and strain-like Voigt vectors from (x1, x2) to the ply axes.
//   - Temperature: a change dT(zeta) = dT0 + dTg zeta / t (dTg = top minus bottom) from the
//     stress-free state; a ply's free thermal strain is alpha dT in its axes (alpha1, alpha2, 0),
//     abar in the section's, and N_T = integral Qbar abar dT dzeta, M_T = integral Qbar abar dT
//     zeta dzeta.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "thinshell/kernels/common.hpp"

namespace thinshell::kernels {

/// A ply's material: orthotropic (E1, E2, G12, nu12, alpha1, alpha2) in its axes, or isotropic
/// (E1 = E2 = E, nu12 = nu, G12 = E / (2 (1 + nu)), alpha1 = alpha2). Strengths for the failure
/// index: tension and compression along 1 (Xt, Xc) and 2 (Yt, Yc), in-plane shear S (0: not
/// given); f12 the normalized Tsai-Wu interaction (F12 = f12 sqrt(F11 F22); NaN: none, the maximum
/// stress criterion is used).
struct PlyMaterial {
  double E1 = 1, E2 = 1, G12 = 1.0 / 2.6, nu12 = 0.3, alpha1 = 0, alpha2 = 0;
  double Xt = 0, Xc = 0, Yt = 0, Yc = 0, S = 0;
  double f12 = std::numeric_limits<double>::quiet_NaN();
  static PlyMaterial isotropic(double E, double nu, double alpha) {
    PlyMaterial m;
    m.E1 = m.E2 = E;
    m.nu12 = nu;
    m.G12 = E / (2.0 * (1.0 + nu));
    m.alpha1 = m.alpha2 = alpha;
    return m;
  }
  bool has_strengths() const { return Xt > 0 && Xc > 0 && Yt > 0 && Yc > 0 && S > 0; }
};

/// One ply of a section: its material, thickness and angle (radians).
struct Ply {
  PlyMaterial material;
  double thickness = 0, angle = 0;
};

/// The reduced stiffness Q of a ply in its axes (plane stress), Voigt (11, 22, 12).
inline Mat3 ply_stiffness(const PlyMaterial &m) {
  const double nu21 = m.nu12 * m.E2 / m.E1;
  const double den = 1.0 - m.nu12 * nu21;
  Mat3 Q = Mat3::Zero();
  Q(0, 0) = m.E1 / den;
  Q(1, 1) = m.E2 / den;
  Q(0, 1) = Q(1, 0) = m.nu12 * m.E2 / den;
  Q(2, 2) = m.G12;
  return Q;
}

/// The rotation of a stress-like Voigt vector from a frame to the frame turned by theta about n.
inline Mat3 stress_rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 T;
  T << c * c, s * s, 2 * c * s, s * s, c * c, -2 * c * s, -c * s, c * s, c * c - s * s;
  return T;
}

/// The rotation of a strain-like Voigt vector (engineering shear) likewise.
inline Mat3 strain_rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 T;
  T << c * c, s * s, c * s, s * s, c * c, -c * s, -2 * c * s, 2 * c * s, c * c - s * s;
  return T;
}

/// A stiffness Q given in the frame turned by theta, seen in the original frame:
/// Qbar = Ts(theta)^-1 Q Te(theta) = Ts(-theta) Q Te(theta).
inline Mat3 rotate_stiffness(const Mat3 &Q, double theta) {
  return stress_rotation(-theta) * Q * strain_rotation(theta);
}

/// A stress-like Voigt vector given in the frame turned by theta, seen in the original frame.
inline Vec3 rotate_stress(const Vec3 &s, double theta) {
  return stress_rotation(-theta) * s;
}

/// The stiffness and thermal resultants of a section in its own frame (x1 along its material
/// orientation). N_T and M_T are per unit temperature change: T0 for a uniform change, Tg for a
/// gradient (top minus bottom); the section's resultants are dT0 N_T0 + dTg N_Tg (and M_T).
struct SectionStiffness {
  Mat3 A = Mat3::Zero(), B = Mat3::Zero(), D = Mat3::Zero();
  Vec3 NT0 = Vec3::Zero(), NTg = Vec3::Zero(), MT0 = Vec3::Zero(), MTg = Vec3::Zero();
  double thickness = 0;
  /// B = 0 (a symmetric layup or a homogeneous layer): no membrane-bending coupling.
  bool coupled() const { return B.cwiseAbs().maxCoeff() > 1e-14 * (A.norm() * thickness); }
};

/// Classical lamination theory for the plies (bottom to top): A, B, D, the thermal resultants.
inline SectionStiffness laminate_stiffness(const std::vector<Ply> &plies) {
  SectionStiffness s;
  double t = 0;
  for (const Ply &p : plies)
    t += p.thickness;
  s.thickness = t;
  double z0 = -0.5 * t;
  for (const Ply &p : plies) {
    const double z1 = z0 + p.thickness;
    const Mat3 Qb = rotate_stiffness(ply_stiffness(p.material), p.angle);
    const double d1 = z1 - z0, d2 = (z1 * z1 - z0 * z0) / 2, d3 = (z1 * z1 * z1 - z0 * z0 * z0) / 3;
    s.A += d1 * Qb;
    s.B += d2 * Qb;
    s.D += d3 * Qb;
    // The ply's free thermal strain per unit temperature in the section's frame: the strain-like
    // rotation of (alpha1, alpha2, 0) from the ply axes back.
    const Vec3 a = strain_rotation(-p.angle) * Vec3(p.material.alpha1, p.material.alpha2, 0.0);
    const Vec3 Qa = Qb * a;
    // dT(zeta) = dT0 + dTg zeta / t: integrals of Qa dT and Qa dT zeta over the ply.
    s.NT0 += d1 * Qa;
    s.MT0 += d2 * Qa;
    if (t > 0) {
      s.NTg += (d2 / t) * Qa;
      s.MTg += (d3 / t) * Qa;
    }
    z0 = z1;
  }
  return s;
}

/// The section's stiffness seen in another frame (the triangle's rest frame), whose x1 axis the
/// section's x1 axis makes the angle psi with (about n).
/// (The rotations computed once: the energy terms call this per triangle and evaluation.)
inline SectionStiffness rotate_section(const SectionStiffness &s, double psi) {
  const Mat3 Ts = stress_rotation(-psi), Te = strain_rotation(psi);
  SectionStiffness r;
  r.thickness = s.thickness;
  r.A = Ts * s.A * Te;
  r.B = Ts * s.B * Te;
  r.D = Ts * s.D * Te;
  r.NT0 = Ts * s.NT0;
  r.NTg = Ts * s.NTg;
  r.MT0 = Ts * s.MT0;
  r.MTg = Ts * s.MTg;
  return r;
}

/// A 2 x 2 symmetric tensor as a strain-like Voigt vector (T11, T22, 2 T12).
inline Vec3 strain_voigt(const Eigen::Matrix2d &T) {
  return {T(0, 0), T(1, 1), 2.0 * T(0, 1)};
}
/// A stress-like Voigt vector (s11, s22, s12) as a 2 x 2 symmetric tensor.
inline Eigen::Matrix2d stress_tensor(const Vec3 &s) {
  Eigen::Matrix2d T;
  T << s[0], s[2], s[2], s[1];
  return T;
}

/// The stress of a ply at zeta (section frame strains e0, k and temperature dT there), in the
/// ply's axes (s11, s22, s12).
inline Vec3 ply_stress(const Ply &p, const Vec3 &e0, const Vec3 &k, double zeta, double dT) {
  const Vec3 e = strain_rotation(p.angle) * (e0 + zeta * k); // ply axes
  const Vec3 a(p.material.alpha1, p.material.alpha2, 0.0);
  return ply_stiffness(p.material) * (e - dT * a);
}

/// The failure index of a ply stress (ply axes): Tsai-Wu where the interaction f12 is given,
/// the maximum stress criterion otherwise (1 at failure); NaN without strengths.
inline double failure_index(const PlyMaterial &m, const Vec3 &s) {
  if (!m.has_strengths()) return std::numeric_limits<double>::quiet_NaN();
  if (std::isfinite(m.f12)) {
    const double F1 = 1 / m.Xt - 1 / m.Xc, F2 = 1 / m.Yt - 1 / m.Yc;
    const double F11 = 1 / (m.Xt * m.Xc), F22 = 1 / (m.Yt * m.Yc), F66 = 1 / (m.S * m.S);
    const double F12 = m.f12 * std::sqrt(F11 * F22);
    return F1 * s[0] + F2 * s[1] + F11 * s[0] * s[0] + F22 * s[1] * s[1] + F66 * s[2] * s[2] +
           2 * F12 * s[0] * s[1];
  }
  const double f1 = s[0] >= 0 ? s[0] / m.Xt : -s[0] / m.Xc;
  const double f2 = s[1] >= 0 ? s[1] / m.Yt : -s[1] / m.Yc;
  return std::max({f1, f2, std::abs(s[2]) / m.S});
}

} // namespace thinshell::kernels
