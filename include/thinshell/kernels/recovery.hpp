// Superconvergent patch recovery (Zienkiewicz & Zhu 1992) of per-triangle constant fields, and the
// energy norm of a resultant difference (docs/theory/recovery.md). Kernel layer: no PETSc, no MPI,
// no mesh; the patch sums are added up across ranks by the assembly layer
// (src/assembly/recovery.cpp).
//
// A vertex's patch is the triangles of one region (a surface group) around it. Each triangle
// gives one sample, its constant value at its centroid; the recovered field on the patch is the
// linear polynomial p(xi) = a + b1 xi1 + b2 xi2 fitted to the samples by least squares, with xi
// the centroid's coordinates in the tangent frame at the vertex (its origin at the vertex, so
// the vertex's value is a). The fit is a sum over the patch's triangles of
//   G += phi phi^T,  R += phi f^T,  phi = (1, xi1 / s, xi2 / s),
// with s a length of the patch (the square root of its mean triangle area) that keeps G of
// order one on any mesh size; sums add up across ranks in any order.
#pragma once

#include "thinshell/kernels/common.hpp"

#include <Eigen/LU>
#include <cmath>

namespace thinshell::kernels {

/// A unit tangent frame (t1, t2) at a vertex of unit normal n, the same on every rank for the
/// same n: t1 is n x the coordinate axis least aligned with n.
inline void tangent_frame(const Vec3 &n, Vec3 &t1, Vec3 &t2) {
  int k = 0;
  for (int d = 1; d < 3; ++d)
    if (std::abs(n[d]) < std::abs(n[k])) k = d;
  Vec3 e = Vec3::Zero();
  e[k] = 1;
  t1 = n.cross(e).normalized();
  t2 = n.cross(t1);
}

/// The fit's basis at a point of tangent coordinates xi (scaled by s).
inline Eigen::Vector3d patch_basis(const Vec3 &x, const Vec3 &origin, const Vec3 &t1,
                                   const Vec3 &t2, double s) {
  const Vec3 d = x - origin;
  return {1.0, t1.dot(d) / s, t2.dot(d) / s};
}

/// Whether the 3 x 3 Gram matrix of a patch determines a linear fit well: at least three samples
/// far enough from one line. The product of its eigenvalues over the cube of their mean
/// (det G / (tr G / 3)^3, about 0.2 for an interior vertex's patch, 0.03 for a boundary vertex's
/// half patch) bounds the smallest over the largest from below; below 1e-4 the fit would
/// amplify round-off (the order of the sums over the ranks) by 1e4 or more.
inline bool patch_fit_ok(const Eigen::Matrix3d &G) {
  if (!(G(0, 0) >= 3.0 - 1e-12)) return false; // G(0, 0) counts the samples
  const double tr = G.trace() / 3.0;
  return G.determinant() > 1e-4 * tr * tr * tr;
}

/// The Voigt vector (n11, n22, n12, m11, m22, m12) of a membrane force and a moment (3 x 3
/// tensors in the ambient frame, on the triangle's tangent plane) in the triangle's rest frame F
/// (3 x 2, its columns t1, t2): F^T N F and F^T M F.
inline Eigen::Matrix<double, 6, 1> resultant_voigt(const Mat3 &N, const Mat3 &M,
                                                   const Eigen::Matrix<double, 3, 2> &F) {
  const Eigen::Matrix2d n = F.transpose() * N * F, m = F.transpose() * M * F;
  Eigen::Matrix<double, 6, 1> v;
  v << n(0, 0), n(1, 1), 0.5 * (n(0, 1) + n(1, 0)), m(0, 0), m(1, 1), 0.5 * (m(0, 1) + m(1, 0));
  return v;
}

/// The strain energy density norm v . C v of a resultant difference v (resultant_voigt), with C
/// the inverse of the section's [A B; B D] in the triangle's rest frame (engineering shear:
/// strains (e11, e22, 2 e12)).
inline double resultant_energy_density(const Eigen::Matrix<double, 6, 1> &v,
                                       const Eigen::Matrix<double, 6, 6> &C) {
  return v.dot(C * v);
}

/// The compliance C of resultant_energy_density for the stiffness [A B; B D] (3 x 3 blocks in
/// the triangle's rest frame); a section without membrane or bending stiffness (a block of
/// zeros) gets a zero block of compliance for it.
inline Eigen::Matrix<double, 6, 6> section_compliance(const Mat3 &A, const Mat3 &B, const Mat3 &D) {
  Eigen::Matrix<double, 6, 6> K;
  K << A, B, B, D;
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  const bool has_a = A.norm() > 0, has_d = D.norm() > 0;
  if (has_a && has_d) return K.inverse();
  if (has_a) C.topLeftCorner<3, 3>() = A.inverse();
  if (has_d) C.bottomRightCorner<3, 3>() = D.inverse();
  return C;
}

/// An isotropic layer's A (membrane) and D (bending) in any frame: E t / (1 - nu^2) and
/// E t^3 / (12 (1 - nu^2)) times [[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]].
inline Mat3 isotropic_stiffness(double E, double nu, double scale) {
  Mat3 Q;
  Q << 1, nu, 0, nu, 1, 0, 0, 0, 0.5 * (1 - nu);
  return scale * E / (1 - nu * nu) * Q;
}

} // namespace thinshell::kernels
