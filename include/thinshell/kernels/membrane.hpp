// Membrane energy of one triangle: St. Venant-Kirchhoff in plane stress, and its small-strain
// (linear) variant. Energy, gradient (9) and Hessian (9 x 9) in closed form.
//
// Pure functions: no PETSc, no MPI, no mesh.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include "thinshell/kernels/common.hpp"

namespace thinshell::kernels {

// Rest data of one triangle, computed once from its rest positions.
struct MembraneRest {
  Eigen::Matrix<double, 3, 2> frame; // orthonormal basis [t1 t2] of the rest plane, t1 along X1-X0
  Eigen::Matrix2d Dm_inv;            // inverse of the rest edge matrix [X1-X0, X2-X0] in frame
  double area;                       // rest area A_rest
};

// X = rest positions [X0; X1; X2]. t1 = (X1-X0)/|X1-X0|, t2 = n x t1 with n the unit normal of
// (X1-X0) x (X2-X0), so (t1, t2, n) is right-handed. A zero-area triangle (rejected upstream by
// the mesh checks) gives inf/NaN, not a crash.
inline MembraneRest membrane_rest(const Vec9 &X) {
  const Vec3 e1 = X.segment<3>(3) - X.segment<3>(0);
  const Vec3 e2 = X.segment<3>(6) - X.segment<3>(0);
  const Vec3 N = e1.cross(e2);
  const double nN = N.norm(), l1 = e1.norm();
  MembraneRest r;
  const Vec3 t1 = e1 / l1;
  r.frame.col(0) = t1;
  r.frame.col(1) = (N / nN).cross(t1);
  Eigen::Matrix2d Dm;
  Dm << l1, t1.dot(e2), 0.0, r.frame.col(1).dot(e2);
  r.Dm_inv = Dm.inverse();
  r.area = 0.5 * nN;
  return r;
}

// Plane-stress Lame constants: lambda = E nu / (1 - nu^2), mu = E / (2 (1 + nu)).
inline void plane_stress_lame(double E, double nu, double *lambda, double *mu) {
  *lambda = E * nu / (1.0 - nu * nu);
  *mu = E / (2.0 * (1.0 + nu));
}

// The strain of the membrane formulation below, in the rest frame (2 x 2): Green-Lagrange G =
// (frame^T Hu + Hu^T frame + Hu^T Hu) / 2 (Linear = false) or the small strain without Hu^T Hu
// (Linear = true), Hu = [u1-u0, u2-u0] Dm_inv the displacement gradient (returned when not null).
// The gradients of the three linear shape functions in the rest frame of r, as columns
// beta_0, beta_1, beta_2 (they sum to zero).
inline Eigen::Matrix<double, 2, 3> shape_gradients(const MembraneRest &r) {
  Eigen::Matrix<double, 2, 3> B;
  B.col(1) = r.Dm_inv.row(0).transpose();
  B.col(2) = r.Dm_inv.row(1).transpose();
  B.col(0) = -(B.col(1) + B.col(2));
  return B;
}

template <bool Linear>
inline Eigen::Matrix2d membrane_strain(const MembraneRest &r, const Vec9 &u,
                                       Eigen::Matrix<double, 3, 2> *Hu_out = nullptr) {
  Eigen::Matrix<double, 3, 2> Du;
  Du.col(0) = u.segment<3>(3) - u.segment<3>(0);
  Du.col(1) = u.segment<3>(6) - u.segment<3>(0);
  const Eigen::Matrix<double, 3, 2> Hu = Du * r.Dm_inv;
  const Eigen::Matrix2d FtH = r.frame.transpose() * Hu;
  Eigen::Matrix2d G = 0.5 * (FtH + FtH.transpose());
  if constexpr (!Linear) G.noalias() += 0.5 * Hu.transpose() * Hu;
  if (Hu_out) *Hu_out = Hu;
  return G;
}

namespace detail {

// Shared body of membrane_stvk (Linear = false) and membrane_linear (Linear = true).
//
// Mathematics. u = [u0; u1; u2] the nodal displacements from the rest positions (so gradient and
// Hessian in u are those in the current positions x = X + u). Shape-function gradients in the
// rest frame: beta_1, beta_2 = rows of Dm_inv, beta_0 = -beta_1 - beta_2; Hu = sum_a u_a beta_a^T
// = [u1-u0, u2-u0] Dm_inv (3 x 2) and F = frame + Hu (3 x 2).
//   StVK:   G = (frame^T Hu + Hu^T frame + Hu^T Hu) / 2  (= (F^T F - I)/2 without its cancellation)
//   linear: G = (frame^T Hu + Hu^T frame) / 2, and F is replaced by frame below.
//   W = t A [ (lambda/2) tr(G)^2 + mu tr(G^2) ],  lambda = E nu/(1-nu^2),  mu = E/(2(1+nu))
//   S = lambda tr(G) I + 2 mu G  (second Piola-Kirchhoff, 2 x 2)
//   dW/du_a = t A F S beta_a
//   d2W/du_a du_b = t A [ (beta_a^T S beta_b) I3 + lambda c_a c_b^T + mu (beta_a . beta_b) F F^T
//                        + mu c_b c_a^T ],   c_a = F beta_a          (StVK)
//   and the same without the geometric term (beta_a^T S beta_b) I3 for the linear variant, whose
//   Hessian is constant. The Hessian is symmetric; at rest its null space holds the rigid
//   motions (and, with no bending, out-of-plane modes). S, F, c_a and the Gram matrices are
//   computed once and shared by the nine blocks.
// Cost, counted by hand (StVK): energy about 80 flops, with the gradient about 140, with the
// Hessian about 580 (no square roots or divisions; membrane_rest has 2 sqrt and the 2x2 inverse).
// Degenerate (zero-area) rest triangles: see membrane_rest.
template <bool Linear>
inline double membrane_energy(const MembraneRest &r, const Vec9 &u, double E, double nu, double t,
                              Vec9 *grad, Mat9 *hess) {
  Eigen::Matrix<double, 3, 2> Hu;
  const Eigen::Matrix2d G = membrane_strain<Linear>(r, u, &Hu);
  double lambda, mu;
  plane_stress_lame(E, nu, &lambda, &mu);
  const double tA = t * r.area;
  const double trG = G(0, 0) + G(1, 1);
  const double G2 = G(0, 0) * G(0, 0) + 2.0 * G(0, 1) * G(0, 1) + G(1, 1) * G(1, 1);
  const double W = tA * (0.5 * lambda * trG * trG + mu * G2);
  if (!grad && !hess) return W;

  const Eigen::Matrix2d S = lambda * trG * Eigen::Matrix2d::Identity() + 2.0 * mu * G;
  Eigen::Matrix<double, 3, 2> F = r.frame;
  if constexpr (!Linear) F += Hu;
  const Eigen::Matrix<double, 2, 3> B = shape_gradients(r);

  if (grad) {
    const Eigen::Matrix<double, 3, 3> P = tA * (F * S) * B; // column a = dW/du_a
    for (int a = 0; a < 3; ++a)
      grad->segment<3>(3 * a) = P.col(a);
  }
  if (hess) {
    const Mat3 C = F * B;                        // columns c_a = F beta_a
    const Mat3 BB = mu * tA * B.transpose() * B; // mu t A beta_a . beta_b
    const Mat3 FFt = F * F.transpose();
    const Mat3 Cl = (lambda * tA) * C, Cm = (mu * tA) * C;
    Mat3 BSB = Mat3::Zero();
    if constexpr (!Linear) BSB = tA * B.transpose() * S * B;
    for (int a = 0; a < 3; ++a) {
      for (int b = a; b < 3; ++b) {
        Mat3 K =
            Cl.col(a) * C.col(b).transpose() + Cm.col(b) * C.col(a).transpose() + BB(a, b) * FFt;
        if constexpr (!Linear) K.diagonal().array() += BSB(a, b);
        hess->block<3, 3>(3 * a, 3 * b) = K;
        if (b != a) hess->block<3, 3>(3 * b, 3 * a) = K.transpose();
      }
    }
  }
  return W;
}

// The membrane energy of a section with the general stiffness A (3 x 3, Voigt (11, 22, 12) with
// engineering shear, in the rest frame of r) and a prestress N0 (stress-like Voigt, rest frame;
// the thermal resultant N_T times the load factor):
//   W = A_rest [ e.A.e / 2 - e.N0 ],  e = (G11, G22, 2 G12),
//   S = tensor(A e - N0) (the membrane force per unit rest length, second Piola-Kirchhoff),
//   dW/du_a = A_rest F S beta_a,
//   d2W/du_a du_b = A_rest [ (beta_a^T S beta_b) I3 + E_a^T A E_b ],
//   E_a = de/du_a = [beta_a1 F1^T; beta_a2 F2^T; beta_a2 F1^T + beta_a1 F2^T] (F1, F2 the columns
//   of F). With A = t Q_iso and N0 = 0 this is membrane_energy's StVK (the same energy; the
//   arithmetic differs in round-off); Linear drops the geometric term and F is the frame.
template <bool Linear>
inline double membrane_section_energy(const MembraneRest &r, const Vec9 &u, const Mat3 &A,
                                      const Vec3 &N0, Vec9 *grad, Mat9 *hess) {
  Eigen::Matrix<double, 3, 2> Hu;
  const Eigen::Matrix2d G = membrane_strain<Linear>(r, u, &Hu);
  const Vec3 e(G(0, 0), G(1, 1), 2.0 * G(0, 1));
  const Vec3 Ae = A * e;
  const double W = r.area * (0.5 * e.dot(Ae) - e.dot(N0));
  if (!grad && !hess) return W;
  const Vec3 sv = Ae - N0;
  Eigen::Matrix2d S;
  S << sv[0], sv[2], sv[2], sv[1];
  Eigen::Matrix<double, 3, 2> F = r.frame;
  if constexpr (!Linear) F += Hu;
  const Eigen::Matrix<double, 2, 3> B = shape_gradients(r);
  if (grad) {
    const Eigen::Matrix<double, 3, 3> P = r.area * (F * S) * B;
    for (int a = 0; a < 3; ++a)
      grad->segment<3>(3 * a) = P.col(a);
  }
  if (hess) {
    Mat3 E[3];
    for (int a = 0; a < 3; ++a) {
      E[a].row(0) = B(0, a) * F.col(0).transpose();
      E[a].row(1) = B(1, a) * F.col(1).transpose();
      E[a].row(2) = B(1, a) * F.col(0).transpose() + B(0, a) * F.col(1).transpose();
    }
    Mat3 BSB = Mat3::Zero();
    if constexpr (!Linear) BSB = r.area * B.transpose() * S * B;
    for (int a = 0; a < 3; ++a) {
      const Mat3 AEa = r.area * (A * E[a]);
      for (int b = a; b < 3; ++b) {
        Mat3 K = E[b].transpose() * AEa;
        if constexpr (!Linear) K.diagonal().array() += BSB(a, b);
        hess->block<3, 3>(3 * b, 3 * a) = K;
        if (b != a) hess->block<3, 3>(3 * a, 3 * b) = K.transpose();
      }
    }
  }
  return W;
}

} // namespace detail

/// The membrane of a section (detail::membrane_section_energy): A its stiffness and N0 its
/// prestress in the rest frame of r; linear: the small strain. grad and hess may be null.
inline double membrane_section(const MembraneRest &r, const Vec9 &u, const Mat3 &A, const Vec3 &N0,
                               bool linear, Vec9 *grad, Mat9 *hess) {
  return linear ? detail::membrane_section_energy<true>(r, u, A, N0, grad, hess)
                : detail::membrane_section_energy<false>(r, u, A, N0, grad, hess);
}

// St. Venant-Kirchhoff plane-stress membrane of one triangle (mathematics in
// detail::membrane_energy). u = displacements [u0; u1; u2] from the rest positions r was built
// from; E Young's modulus, nu Poisson's ratio, t thickness. grad (9) and hess (9 x 9) may be null.
inline double membrane_stvk(const MembraneRest &r, const Vec9 &u, double E, double nu, double t,
                            Vec9 *grad, Mat9 *hess) {
  return detail::membrane_energy<false>(r, u, E, nu, t, grad, hess);
}

// Small-strain variant: G_lin = (frame^T Hu + Hu^T frame)/2, a quadratic energy with a constant
// Hessian (not rotation invariant for finite rotations). Same arguments as membrane_stvk.
inline double membrane_linear(const MembraneRest &r, const Vec9 &u, double E, double nu, double t,
                              Vec9 *grad, Mat9 *hess) {
  return detail::membrane_energy<true>(r, u, E, nu, t, grad, hess);
}

} // namespace thinshell::kernels
