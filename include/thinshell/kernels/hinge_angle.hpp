// The hinge (dihedral) angle of a 4-vertex stencil: value, gradient and closed-form Hessian.
//
// Notation and derivations: docs/theory/hinge_angle.md (Tamstorf & Grinspun 2013, "Discrete
// bending forces and their Jacobians"). Pure function: no PETSc, no MPI, no mesh, no globals.
#pragma once

#include <cmath>

#include "thinshell/kernels/common.hpp"

namespace thinshell::kernels {

// DOF ordering: x = [x0; x1; x2; x3] (12 doubles), docs/theory/hinge_angle.md "Stencil".
// T = (x0, x1, x2) and T~ = (x3, x2, x1) are both counter-clockwise about their normals
// N = (x1-x0) x (x2-x0), N~ = (x2-x3) x (x1-x3); they share the hinge edge e0 = x2 - x1.
//
// Returns theta in (-pi, pi]: 0 flat, > 0 for a mountain fold seen from the side the normals
// point to, sign(theta) = -sign det[x1-x0, x2-x0, x3-x0]. On a consistently oriented mesh the
// swap (x0 <-> x3, x1 <-> x2) leaves theta unchanged. theta jumps by 2 pi at +-pi; its
// gradient and Hessian do not.
//
// grad (12) and hess (12 x 12, symmetric) are d theta/dx and d^2 theta/dx^2; either may be null
// and that work is skipped. Degenerate input (a zero-area triangle or a zero-length hinge) is
// rejected upstream by the mesh checks: here it does not crash but returns inf/NaN.
//
// Mathematics (docs/theory/hinge_angle.md, "The angle", "Gradient", "Hessian"):
//
//   theta = atan2( (N x N~) . e0 / l0 ,  N . N~ )            (= atan2(|N||N~| sin, |N||N~| cos);
//                                                             one sqrt, no acos, accurate to
//                                                             eps absolute near 0 and +-pi)
//   grad_i theta = a_i n + a~_i n~, with, per triangle, the CCW edges e_i opposite vertex i
//     T : e0 = x2-x1, e1 = x0-x2, e2 = x1-x0;    a_i  = -(e0 . e_i) / (l0 |N|)
//     T~: E3 = x1-x2, E1 = x2-x3, E2 = x3-x1;    a~_i = -(E3 . E_i) / (l0 |N~|)
//     (a0 = -1/h0, a1 = cos alpha2 / h1, a2 = cos alpha1 / h2, and the same in T~; each
//     triangle's a_i sum to zero).
//   Hessian, compact form: with b_i = m_i / h_i = (e_i x N) / |N|^2 (m_i the outward unit normal
//   of edge e_i in the plane of T; b0 + b1 + b2 = 0) and D_i = b_i n^T,
//     triangle part of H_ij = a_i b_j n^T + a_j n b_i^T = a_i D_j + a_j D_i^T
//   for i, j in T (and likewise with a~, b~, n~ for i, j in T~), plus the coupling
//     K0 = N0 + N~0 = (sin theta / l0^2) (w w^T - v v^T)
//        = (1 / l0^2) sin theta [ cos theta (n n^T - q q^T) + sin theta (n q^T + q n^T) ],
//   q = (e0/l0) x n, so that n~ = cos theta n + sin theta q. (w, v are the unit bisectors of
//   n +- n~; the second form equals the first but needs no normalization of n +- n~, which is
//   singular for flat and folded hinges.) K0 enters as -K0 in H11 and H22, +K0 in H12 and H21;
//   H03 = H30 = 0.
//
// Cost, counted by hand from this code (+ - * / sqrt one flop each, atan2 one call): theta 56
// flops (1 sqrt, 1 division, atan2); theta + gradient about 135 (3 sqrt, 3 divisions); theta +
// gradient + Hessian about 670 (the same 3 sqrt and 3 divisions), cf. docs/theory/hinge_angle.md
// "Cost".
inline double hinge_angle(const Vec12 &x, Vec12 *grad, Mat12 *hess) {
  const Vec3 x0 = x.segment<3>(0), x1 = x.segment<3>(3), x2 = x.segment<3>(6), x3 = x.segment<3>(9);
  // N = e2 x e0 and N~ = e0 x E1 (the same vectors as (x1-x0) x (x2-x0), (x2-x3) x (x1-x3)):
  // crossing with the hinge edge avoids the cancellation of two nearly parallel long edges
  // when the hinge is short.
  const Vec3 e0 = x2 - x1, e2 = x1 - x0, E1 = x2 - x3;
  const Vec3 N = e2.cross(e0);
  const Vec3 Nt = e0.cross(E1);
  const double l0 = e0.norm(), il0 = 1.0 / l0;
  const double ys = N.cross(Nt).dot(e0) * il0; // |N||N~| sin theta
  const double xc = N.dot(Nt);                 // |N||N~| cos theta
  double theta = std::atan2(ys, xc);
  if (theta <= -M_PI) theta = M_PI; // atan2(-0, x<0) = -pi; the range is (-pi, pi]
  if (!grad && !hess) return theta;

  const double nN = N.norm(), nNt = Nt.norm();
  const double inN = 1.0 / nN, inNt = 1.0 / nNt;
  const Vec3 n = N * inN, nt = Nt * inNt;
  // CCW edges of T (e0, e1, e2) and T~ (E3 = -e0, E1, E2); the hinge edge is shared.
  const Vec3 e1 = x0 - x2, E2 = x3 - x1;
  const double s = il0 * inN, st = il0 * inNt;
  const double a0 = -l0 * inN, a1 = -e0.dot(e1) * s, a2 = -e0.dot(e2) * s;
  const double at3 = -l0 * inNt, at1 = e0.dot(E1) * st, at2 = e0.dot(E2) * st;

  if (grad) {
    grad->segment<3>(0) = a0 * n;
    grad->segment<3>(3) = a1 * n + at1 * nt;
    grad->segment<3>(6) = a2 * n + at2 * nt;
    grad->segment<3>(9) = at3 * nt;
  }
  if (!hess) return theta;

  Mat12 &H = *hess;
  // Triangle T: b_i = (e_i x N) / |N|^2 = e_i x n / |N|, D_i = b_i n^T.
  const Vec3 b1 = e1.cross(n) * inN, b2 = e2.cross(n) * inN;
  const Vec3 b0 = -(b1 + b2);
  const Mat3 D0 = b0 * n.transpose(), D1 = b1 * n.transpose(), D2 = b2 * n.transpose();
  // Triangle T~ (E3 = -e0 opposite x3).
  const Vec3 bt1 = E1.cross(nt) * inNt, bt2 = E2.cross(nt) * inNt;
  const Vec3 bt3 = -(bt1 + bt2);
  const Mat3 Dt3 = bt3 * nt.transpose(), Dt1 = bt1 * nt.transpose(), Dt2 = bt2 * nt.transpose();

  // Coupling K0 (symmetric): sin/cos from the same quantities as theta.
  const double r = inN * inNt;
  const double sn = ys * r, cs = xc * r;
  const Vec3 q = e0.cross(n) * il0;
  const double il2 = il0 * il0;
  const double kc = sn * cs * il2, ks = sn * sn * il2;
  const Vec3 nq = ks * q;
  const Mat3 K0 =
      kc * (n * n.transpose() - q * q.transpose()) + n * nq.transpose() + nq * n.transpose();

  const Mat3 H00 = a0 * (D0 + D0.transpose());
  const Mat3 H01 = a0 * D1 + a1 * D0.transpose();
  const Mat3 H02 = a0 * D2 + a2 * D0.transpose();
  const Mat3 H33 = at3 * (Dt3 + Dt3.transpose());
  const Mat3 H31 = at3 * Dt1 + at1 * Dt3.transpose();
  const Mat3 H32 = at3 * Dt2 + at2 * Dt3.transpose();
  const Mat3 H11 = a1 * (D1 + D1.transpose()) + at1 * (Dt1 + Dt1.transpose()) - K0;
  const Mat3 H22 = a2 * (D2 + D2.transpose()) + at2 * (Dt2 + Dt2.transpose()) - K0;
  const Mat3 H12 = a1 * D2 + a2 * D1.transpose() + at1 * Dt2 + at2 * Dt1.transpose() + K0;

  H.block<3, 3>(0, 0) = H00;
  H.block<3, 3>(0, 3) = H01;
  H.block<3, 3>(0, 6) = H02;
  H.block<3, 3>(0, 9).setZero();
  H.block<3, 3>(3, 0) = H01.transpose();
  H.block<3, 3>(3, 3) = H11;
  H.block<3, 3>(3, 6) = H12;
  H.block<3, 3>(3, 9) = H31.transpose();
  H.block<3, 3>(6, 0) = H02.transpose();
  H.block<3, 3>(6, 3) = H12.transpose();
  H.block<3, 3>(6, 6) = H22;
  H.block<3, 3>(6, 9) = H32.transpose();
  H.block<3, 3>(9, 0).setZero();
  H.block<3, 3>(9, 3) = H31;
  H.block<3, 3>(9, 6) = H32;
  H.block<3, 3>(9, 9) = H33;
  return theta;
}

} // namespace thinshell::kernels
