// The averaged mid-edge and edge-director ("morley") bending of a general section: a bending
// stiffness D, a thermal prestress moment and the membrane-bending coupling B of unsymmetric
// laminates (docs/theory/laminates.md), on the stencils and edge kinds of midedge.hpp.
#pragma once

#include "thinshell/kernels/midedge.hpp"

namespace thinshell::kernels {

// A section's bending in the triangle's rest frame (membrane_rest's frame, in which resultants.hpp
// writes the curvature change K = Dm^-T db Dm^-1): the bending stiffness D (3 x 3, Voigt with
// engineering twist 2 K12), the prestress moment M0 (stress-like Voigt: the thermal M_T times the
// load factor), and for an unsymmetric layup the membrane-bending coupling B with the triangle's
// membrane strain e (Green-Lagrange, or the small strain with linear_strain):
//   W = A_rest [ k.D.k / 2 - k.M0 + e.B.k ],  k = (K11, K22, 2 K12).
// W is quadratic in the II_i through k = sum_i (II_i - II_rest_i) w_i, w_i = Voigt(Dm^-T B_i
// Dm^-1):
//   g_i = A_rest w_i . (D k - M0 + B^T e),  Gm_ij = A_rest w_i . D w_j;
// the coupling adds, on the triangle's own vertices (the first 9 dofs), the membrane gradient
// of e.(B k) (membrane.hpp's F S beta_a with S = tensor(B k)), its geometric Hessian, and the
// cross terms A_rest (de/dq)^T B w_i dII_i^T and their transposes. With D = t^3/12 Q_iso, B = 0
// and M0 = 0 this is the isotropic energy (in other round-off).
struct BendingSection {
  Mat3 D = Mat3::Zero(), B = Mat3::Zero();
  Vec3 M0 = Vec3::Zero();
  bool coupled = false;       ///< B != 0: the coupling terms (then frame and u9 are read)
  bool linear_strain = false; ///< the coupling's strain is the small strain
};

namespace detail {

template <int L, int ND>
inline double midedge_section_energy(const double II[3], const Eigen::Matrix<double, L, 1> gl[3],
                                     const Eigen::Matrix<double, L, L> Hl[3], const MidedgeRest &r,
                                     const MembraneRest &frame, const Vec9 &u9,
                                     const std::array<EdgeKind, 3> &kinds, bool with_phi,
                                     const BendingSection &sec, Eigen::Matrix<double, ND, 1> *grad,
                                     Eigen::Matrix<double, ND, ND> *hess, Vec9 *fixed_grad) {
  const Eigen::Matrix2d &Di = frame.Dm_inv;
  Eigen::Matrix2d Bm[3];
  Bm[0].setOnes();
  Bm[1] << 1, 0, 0, 0;
  Bm[2] << 0, 0, 0, 1;
  Vec3 w[3];
  for (int i = 0; i < 3; ++i) {
    const Eigen::Matrix2d T = Di.transpose() * Bm[i] * Di;
    w[i] = Vec3(T(0, 0), T(1, 1), 2.0 * T(0, 1));
  }
  const Eigen::Matrix2d Kt = Di.transpose() * (midedge_b_of(II) - r.b_rest) * Di;
  const Vec3 k(Kt(0, 0), Kt(1, 1), 2.0 * Kt(0, 1));
  const Vec3 Dk = sec.D * k;
  Vec3 e = Vec3::Zero();
  Eigen::Matrix<double, 3, 2> Hu = Eigen::Matrix<double, 3, 2>::Zero();
  if (sec.coupled) {
    const Eigen::Matrix2d G = sec.linear_strain ? membrane_strain<true>(frame, u9, &Hu)
                                                : membrane_strain<false>(frame, u9, &Hu);
    e = Vec3(G(0, 0), G(1, 1), 2.0 * G(0, 1));
  }
  const Vec3 Bk = sec.B * k;
  BendingLaw law;
  law.W = r.area * (0.5 * k.dot(Dk) - k.dot(sec.M0) + e.dot(Bk));
  const bool want = grad || hess || fixed_grad;
  if (want) {
    const Vec3 m = Dk - sec.M0 + sec.B.transpose() * e;
    Vec3 Dw[3];
    for (int j = 0; j < 3; ++j)
      Dw[j] = r.area * (sec.D * w[j]);
    for (int i = 0; i < 3; ++i) {
      law.g[i] = r.area * w[i].dot(m);
      for (int j = 0; j < 3; ++j)
        law.Gm[i][j] = w[i].dot(Dw[j]);
    }
  }
  const double W = midedge_assemble<L, ND>(law, gl, Hl, kinds, with_phi, grad, hess, fixed_grad);
  if (!sec.coupled || (!grad && !hess)) return W;
  // The coupling on the triangle's vertices: e depends on q0, q1, q2 (dofs 0..8).
  Eigen::Matrix<double, 3, 2> F = frame.frame;
  if (!sec.linear_strain) F += Hu;
  Eigen::Matrix<double, 2, 3> Bt;
  Bt.col(1) = Di.row(0).transpose();
  Bt.col(2) = Di.row(1).transpose();
  Bt.col(0) = -(Bt.col(1) + Bt.col(2));
  Eigen::Matrix2d Sc;
  Sc << Bk[0], Bk[2], Bk[2], Bk[1];
  if (grad) {
    const Mat3 P = r.area * (F * Sc) * Bt;
    for (int a = 0; a < 3; ++a)
      grad->template segment<3>(3 * a) += P.col(a);
  }
  if (hess) {
    auto &H = *hess;
    if (!sec.linear_strain) {
      const Mat3 BSB = r.area * Bt.transpose() * Sc * Bt;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          H.template block<3, 3>(3 * a, 3 * b).diagonal().array() += BSB(a, b);
    }
    // Cross terms: c_i (over the 9 vertex dofs) = A_rest (de/dq)^T B w_i, times dII_i.
    int pos[3][13];
    for (int i = 0; i < 3; ++i) {
      const std::array<int, 4> mb = midedge_blocks(i);
      for (int a = 0; a < 4; ++a) {
        const bool drop = a == 3 && kinds[i] != EdgeKind::Interior && kinds[i] != EdgeKind::Joint;
        for (int d = 0; d < 3; ++d)
          pos[i][3 * a + d] = drop ? -1 : 3 * mb[a] + d;
      }
      pos[i][12] = with_phi && kinds[i] != EdgeKind::Fixed ? 18 + i : -1;
    }
    // Summed over the edges: C (9 x 3, column i = c_i) times DII (3 x ND, row i = dII_i), added
    // to the first 9 rows and, transposed, to the first 9 columns.
    Eigen::Matrix<double, 9, 3> C;
    Eigen::Matrix<double, 3, ND> DII = Eigen::Matrix<double, 3, ND>::Zero();
    for (int i = 0; i < 3; ++i) {
      const Vec3 Bw = r.area * (sec.B * w[i]);
      for (int a = 0; a < 3; ++a) {
        // E_a^T Bw, E_a = [b_a1 F1^T; b_a2 F2^T; b_a2 F1^T + b_a1 F2^T].
        C.col(i).template segment<3>(3 * a) = Bw[0] * Bt(0, a) * F.col(0) +
                                              Bw[1] * Bt(1, a) * F.col(1) +
                                              Bw[2] * (Bt(1, a) * F.col(0) + Bt(0, a) * F.col(1));
      }
      for (int a = 0; a < L; ++a)
        if (pos[i][a] >= 0) DII(i, pos[i][a]) = gl[i][a];
    }
    const Eigen::Matrix<double, 9, ND> M = C.lazyProduct(DII);
    H.template topRows<9>() += M;
    H.template leftCols<9>() += M.transpose();
  }
  return W;
}

} // namespace detail

// The bending of a section (BendingSection, detail::midedge_section_energy) with either model:
// with_phi the edge-director model (phi, s as morley_bending), else the averaged one (phi, s
// ignored). frame: membrane_rest of the triangle (q0, q1, q2); u9 its vertices' displacements
// (read only with the coupling). N = 18 or 21 dofs as the model's.
template <int ND>
inline double
midedge_bending_section(const Vec18 &x, const Eigen::Vector3d &phi, const std::array<double, 3> &s,
                        const MidedgeRest &r, const MembraneRest &frame, const Vec9 &u9,
                        const std::array<EdgeKind, 3> &kinds, const BendingSection &sec,
                        Eigen::Matrix<double, ND, 1> *grad, Eigen::Matrix<double, ND, ND> *hess,
                        Vec9 *fixed_grad = nullptr) {
  static_assert(ND == 18 || ND == 21, "the averaged (18) or edge-director (21) model");
  constexpr int L = ND == 21 ? 13 : 12;
  const bool need = grad || hess || fixed_grad;
  double II[3];
  Eigen::Matrix<double, L, 1> gl[3];
  Eigen::Matrix<double, L, L> Hl[3];
  for (int i = 0; i < 3; ++i)
    II[i] = detail::midedge_edge_II<L>(x, i, kinds[i], phi[i], s[i], need ? &gl[i] : nullptr,
                                       hess ? &Hl[i] : nullptr, r.theta0[i]);
  // (Hl is read only with the Hessian.)
  return detail::midedge_section_energy<L, ND>(II, gl, hess ? Hl : nullptr, r, frame, u9, kinds,
                                               ND == 21, sec, grad, hess, fixed_grad);
}

} // namespace thinshell::kernels
