// Averaged mid-edge ("midedge") bending energy of one triangle and its three flaps: energy,
// gradient (18) and Hessian (18 x 18) in closed form, built on the hinge-angle kernel.
//
// Notation and derivation: docs/theory/midedge.md (Grinspun et al. 2006; Weischedel 2012;
// Chen et al. 2018 / libshell's averaged "MidedgeAngleSin" formulation). Pure functions: no
// PETSc, no MPI, no mesh, no globals.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "thinshell/kernels/common.hpp"
#include "thinshell/kernels/hinge_angle.hpp"
#include "thinshell/kernels/hinge_energy.hpp"
#include "thinshell/kernels/membrane.hpp"

namespace thinshell::kernels {

using Vec18 = Eigen::Matrix<double, 18, 1>;
using Mat18 = Eigen::Matrix<double, 18, 18>;

// Kind of each of the triangle's three edges.
//   Interior: a real neighbour across the edge; alpha_i = theta_i / 2 (averaged director).
//   Free:     no neighbour, zero moment (free or pinned / simply supported edge): m_i = n, so
//             II_i = 0; the flap f_i is ignored and its dofs get zero derivatives.
//   Fixed:    clamped edge: f_i is a ghost wing held at its given (clamp) position; alpha_i =
//             theta_i (the whole angle to the clamp director, NOT halved); f_i's derivatives are
//             dropped (zero rows/columns), the other dofs see the full chain rule.
//   Joint:    an edge where three or more sheets meet (edge-director model only): f_i is the far
//             vertex of the joint's reference triangle (moving), alpha_i = wrap(theta_i -
//             theta0_i) + s_i phi_i with theta0_i its rest angle (MidedgeRest::theta0): the
//             director keeps its rest angle to the reference triangle and turns with the joint's
//             rotation phi (the reference triangle itself sees the edge as Free, alpha = s phi).
// Symmetry (mirror) edges are NOT implemented here: the mirror ghost moves with q_i, which the
// caller can express by placing f_i = reflection of q_i and chaining d f_i / d q_i itself, or
// a later kernel can add it.
enum class EdgeKind { Interior, Free, Fixed, Joint };

// Rest data of one triangle, computed once from its rest stencil.
struct MidedgeRest {
  Eigen::Matrix2d a_inv;  // inverse of the rest first fundamental form in the edge basis
  Eigen::Matrix2d b_rest; // rest second fundamental form (same model and edge kinds)
  double area;            // rest area A_rest
  std::array<double, 3> theta0{{0, 0, 0}}; // Joint edges: the rest angle to the reference triangle
};

// DOF ordering: x = [q0; q1; q2; f0; f1; f2] (18 doubles). (q0, q1, q2) is the triangle,
// counter-clockwise about its normal N = (q1-q0) x (q2-q0); edge i = (q_{i+1}, q_{i+2}) is
// opposite q_i (indices mod 3) and f_i is the opposite vertex of the neighbour across it.
//
// Mathematics (docs/theory/midedge.md, "The discrete second fundamental form", "Edge kinds and
// the models", "Energy", "Derivatives"):
//
//   Edge i as a hinge stencil of hinge_angle: x0 = q_i, x1 = q_{i+1}, x2 = q_{i+2}, x3 = f_i
//   (T = the triangle itself, T~ = (f_i, q_{i+2}, q_{i+1}) the neighbour), theta_i its angle
//   (> 0 mountain seen from the side n points to).
//   h_i = |N| / l_i, l_i = |q_{i+2} - q_{i+1}|, the altitude of the triangle from q_i.
//   II_i = 2 (mid_i - q_i) . m_i = 2 h_i sin(alpha_i),   alpha_i = c_i theta_i,
//          c_i = 1/2 (Interior), 1 (Fixed); II_i = 0 (Free).
//   In the edge basis e1 = q1 - q0, e2 = q2 - q0:
//     b = [[II_0 + II_1, II_0], [II_0, II_0 + II_2]] = sum_i II_i B_i,
//         B_0 = [[1,1],[1,1]], B_1 = [[1,0],[0,0]], B_2 = [[0,0],[0,1]],
//     a = [[e1.e1, e1.e2], [e1.e2, e2.e2]].
//   Sign convention (checked by the patch test in tests/kernels/midedge_test.cpp): for the
//   triangle and its point-symmetric flaps on z = p^T H p / 2 with n pointing to +z,
//   b = -E^T H E + O(h^3 |H|^2), E = [e1 e2] (b is negative on a surface curving toward n).
//   Energy:  W = k [ (lambda/2) tr(M)^2 + mu tr(M^2) ],  M = a_rest^-1 (b - b_rest),
//            k = t^3 A_rest / 12, lambda = E nu / (1 - nu^2), mu = E / (2 (1 + nu)).
//   W depends on x only through the three II_i, and is quadratic in them:
//     g_i  = dW/dII_i = k [ lambda tr(M) tr(C_i) + 2 mu <a^-1 D a^-1, B_i> ],
//     G_ij = d2W/dII_i dII_j = k [ lambda tr(C_i) tr(C_j) + 2 mu tr(C_i C_j) ],
//     C_i = a_rest^-1 B_i, D = b - b_rest, <,> the Frobenius product.
//     grad W = sum_i g_i grad II_i,  Hess W = sum_ij G_ij grad II_i grad II_j^T
//                                              + sum_i g_i Hess II_i.
//   Per edge (12 local dofs of its hinge stencil, da = c dtheta, d2a = c d2theta):
//     d II  = 2 sin(a) dh + 2 h cos(a) da
//     d2 II = 2 sin(a) d2h + 2 cos(a) (dh da^T + da dh^T) + 2 h cos(a) d2a - 2 h sin(a) da da^T
//   with dtheta, d2theta the hinge kernel's closed forms. The altitude h = |N| w, w = 1/l:
//     d|N| = n . dN, dN = sum_j e_j x dx_j (triangle's ccw edges e_0 = x2-x1, e_1 = x0-x2,
//       e_2 = x1-x0 opposite x_j), so grad_j |N| = n x e_j;
//     d2|N| = J_N^T (I - n n^T) J_N / |N| + n . d2N, with J_N's block j = [e_j]_x and
//       n . d2N[dx, dx] = 2 n . ((dx1-dx0) x (dx2-dx0)), i.e. blocks (j, j+1) = S,
//       (j+1, j) = -S, S = -[n]_x, diagonal blocks 0;
//     grad l = (0, -t, t), Hess l = (I - t t^T)/l on the (x1, x2) blocks with signs (+ -; - +),
//       t = (x2 - x1)/l; grad w = -grad l / l^2, Hess w = -Hess l / l^2 + 2 grad l grad l^T / l^3;
//     grad h = w grad|N| + |N| grad w,
//     Hess h = w Hess|N| + |N| Hess w + grad|N| grad w^T + grad w grad|N|^T.
//   On a Fixed edge the f_i rows/columns of grad II_i, Hess II_i are dropped when scattering.
//
// II_i is smooth in theta_i except at theta_i = +-pi (fully folded hinge), where hinge_angle jumps
// by 2 pi and sin(theta/2) changes sign: a folded flap is outside the model's range. Degenerate
// input (zero area or zero-length edge) returns inf/NaN, it does not crash.
namespace detail {

// Global vertex blocks of edge i's hinge stencil (x0, x1, x2, x3) = (q_i, q_{i+1}, q_{i+2}, f_i).
inline std::array<int, 4> midedge_blocks(int i) {
  return {i, (i + 1) % 3, (i + 2) % 3, 3 + i};
}

// Altitude h of the triangle (x0, x1, x2) from x0 onto the line of edge x1 x2, with its gradient
// and Hessian over the 9 dofs [x0; x1; x2] (either may be null). With d = x0 - x1, e = x2 - x1,
// l = |e|, t = e / l, r = d - (d.t) t the perpendicular, h = |r|, m = r / h, s = d.t / l (foot of
// the altitude along the edge) and R = I - m m^T - t t^T (the projector on the normal):
//   dh/dd = m, dh/de = -s m,
//   d2h/dd2 = R / h, d2h/dd de = -t m^T / l - s R / h,
//   d2h/de2 = -(h / l^2) m m^T + (s / l) (m t^T + t m^T) + s^2 R / h,
// mapped to the vertices by x0 = d, x2 = e, x1 = -(d + e).
inline double midedge_altitude(const Vec3 &x0, const Vec3 &x1, const Vec3 &x2, Vec9 *grad,
                               Mat9 *hess) {
  const Vec3 d = x0 - x1, e = x2 - x1;
  const double l2 = e.squaredNorm(), l = std::sqrt(l2);
  const Vec3 t = e / l;
  const double dt = d.dot(t);
  const Vec3 r = d - dt * t;
  const double h = r.norm();
  if (!grad && !hess) return h;
  const Vec3 m = r / h;
  const double s = dt / l;
  if (grad) *grad << m, (s - 1.0) * m, -s * m;
  if (!hess) return h;
  const Mat3 mm = m * m.transpose(), tm = t * m.transpose();
  const Mat3 R = Mat3::Identity() - mm - t * t.transpose();
  const Mat3 Hdd = R / h;
  const Mat3 Hde = -tm / l - (s / h) * R;
  const Mat3 Hee = (-h / l2) * mm + (s / l) * (tm + tm.transpose()) + (s * s / h) * R;
  const Mat3 H01 = -Hdd - Hde, H12 = -Hde - Hee;
  Mat9 &H = *hess;
  H.block<3, 3>(0, 0) = Hdd;
  H.block<3, 3>(0, 3) = H01;
  H.block<3, 3>(0, 6) = Hde;
  H.block<3, 3>(3, 0) = H01.transpose();
  H.block<3, 3>(3, 3) = Hdd + Hde + Hde.transpose() + Hee;
  H.block<3, 3>(3, 6) = H12;
  H.block<3, 3>(6, 0) = Hde.transpose();
  H.block<3, 3>(6, 3) = H12.transpose();
  H.block<3, 3>(6, 6) = Hee;
  return h;
}

inline Vec12 midedge_stencil(const Vec18 &x, int i) {
  const std::array<int, 4> m = midedge_blocks(i);
  Vec12 s;
  for (int a = 0; a < 4; ++a)
    s.segment<3>(3 * a) = x.segment<3>(3 * m[a]);
  return s;
}

// II_i of one edge and, if asked, its local gradient and Hessian over the 12 dofs of its hinge
// stencil followed, for the edge-director model (with_phi), by the edge angle phi_i (13 dofs).
// alpha_i = c theta_i + s phi_i with c = 1/2 (Interior), 1 (Fixed), 0 (Free: no hinge angle and
// no flap); without phi (averaged model) a Free edge has II_i = 0. On a Fixed edge the edge angle
// does not enter (the clamp's director is fixed): its derivatives are zero.
template <int N>
inline double midedge_edge_II(const Vec18 &x, int i, EdgeKind kind, double phi, double s,
                              Eigen::Matrix<double, N, 1> *grad, Eigen::Matrix<double, N, N> *hess,
                              double theta0 = 0.0) {
  static_assert(N == 12 || N == 13, "12 stencil dofs, plus the edge angle");
  constexpr bool with_phi = N == 13;
  if (!with_phi) phi = 0.0;
  if (kind == EdgeKind::Fixed) phi = 0.0;
  if (kind == EdgeKind::Free && !with_phi) {
    if (grad) grad->setZero();
    if (hess) hess->setZero();
    return 0.0;
  }
  const bool need = grad || hess;
  const double c = kind == EdgeKind::Interior                           ? 0.5
                   : kind == EdgeKind::Fixed || kind == EdgeKind::Joint ? 1.0
                                                                        : 0.0;
  const double sp = with_phi && kind != EdgeKind::Fixed ? s : 0.0; // d alpha / d phi
  const Vec12 st = midedge_stencil(x, i);
  Vec12 gth = Vec12::Zero();
  Mat12 Hth;
  Vec9 gh;
  Mat9 Hh;
  const double theta =
      c != 0.0 ? hinge_angle(st, need ? &gth : nullptr, hess ? &Hth : nullptr) : 0.0;
  const double h = midedge_altitude(st.segment<3>(0), st.segment<3>(3), st.segment<3>(6),
                                    need ? &gh : nullptr, hess ? &Hh : nullptr);
  const double a =
      kind == EdgeKind::Joint ? wrap_angle(theta - theta0) + sp * phi : c * theta + sp * phi;
  const double sa = std::sin(a), ca = std::cos(a);
  if (!need) return 2.0 * h * sa;
  Eigen::Matrix<double, N, 1> dh = Eigen::Matrix<double, N, 1>::Zero(), da;
  dh.template head<9>() = gh;
  da.template head<12>() = c * gth;
  if (with_phi) da[N - 1] = sp;
  if (grad) *grad = (2.0 * sa) * dh + (2.0 * h * ca) * da;
  if (hess) {
    // -2 h sa da da^T + 2 ca (dh da^T + da dh^T) = da z^T + z da^T, z = 2 ca dh - h sa da.
    auto &H = *hess;
    const Eigen::Matrix<double, N, 1> z = (2.0 * ca) * dh - (h * sa) * da;
    H.noalias() = da.lazyProduct(z.transpose()) + z.lazyProduct(da.transpose());
    if (c != 0.0) H.template topLeftCorner<12, 12>() += (2.0 * h * ca * c) * Hth;
    H.template topLeftCorner<9, 9>() += (2.0 * sa) * Hh;
  }
  return 2.0 * h * sa;
}

inline Eigen::Matrix2d midedge_b_of(const double II[3]) {
  Eigen::Matrix2d b;
  b << II[0] + II[1], II[0], II[0], II[0] + II[2];
  return b;
}

// The energy's dependence on the three II_i: W, g_i = dW/dII_i, Gm_ij = d2W/dII_i dII_j (W is
// quadratic in them).
struct BendingLaw {
  double W = 0, g[3] = {0, 0, 0}, Gm[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
};

// The isotropic law of the formula above; g and Gm only when asked (grad, hess).
inline void midedge_iso_law(const double II[3], const MidedgeRest &r, double E, double nu, double t,
                            bool grad, bool hess, BendingLaw &law) {
  const double lambda = E * nu / (1.0 - nu * nu), mu = E / (2.0 * (1.0 + nu));
  const double k = t * t * t * r.area / 12.0;
  const Eigen::Matrix2d &Ai = r.a_inv;
  const Eigen::Matrix2d D = midedge_b_of(II) - r.b_rest;
  const Eigen::Matrix2d M = Ai * D;
  const double trM = M.trace();
  law.W = k * (0.5 * lambda * trM * trM + mu * (M * M).trace());
  if (!grad && !hess) return;
  // C_i = a^-1 B_i: B_0 = ones, B_1 = e_00, B_2 = e_11.
  Eigen::Matrix2d C[3];
  C[0].col(0) = Ai.col(0) + Ai.col(1);
  C[0].col(1) = C[0].col(0);
  C[1].setZero();
  C[1].col(0) = Ai.col(0);
  C[2].setZero();
  C[2].col(1) = Ai.col(1);
  const Eigen::Matrix2d G = M * Ai; // a^-1 D a^-1 (symmetric)
  const double GB[3] = {G.sum(), G(0, 0), G(1, 1)};
  double trC[3];
  for (int i = 0; i < 3; ++i) {
    trC[i] = C[i].trace();
    law.g[i] = k * (lambda * trM * trC[i] + 2.0 * mu * GB[i]);
  }
  if (!hess) return;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      law.Gm[i][j] = k * (lambda * trC[i] * trC[j] + 2.0 * mu * (C[i] * C[j]).trace());
}

// Scatter of either model's energy onto its dofs, from the law (W, g, Gm) and the three II_i's
// local derivatives (L = 12 without edge angles, 13 with them; ND = 18 or 21 total dofs, the edge
// angles last). Returns W.
template <int L, int ND>
inline double midedge_assemble(const BendingLaw &law, const Eigen::Matrix<double, L, 1> gl[3],
                               const Eigen::Matrix<double, L, L> Hl[3],
                               const std::array<EdgeKind, 3> &kinds, bool with_phi,
                               Eigen::Matrix<double, ND, 1> *grad,
                               Eigen::Matrix<double, ND, ND> *hess, Vec9 *fixed_grad) {
  const double W = law.W;
  if (!grad && !hess) return W;
  const double *g = law.g;
  // Global positions of each edge's local dofs (-1: dropped, the ghost of a Fixed edge or the
  // flap of a Free one).
  int pos[3][13];
  for (int i = 0; i < 3; ++i) {
    const std::array<int, 4> m = midedge_blocks(i);
    for (int a = 0; a < 4; ++a) {
      const bool drop = a == 3 && kinds[i] != EdgeKind::Interior && kinds[i] != EdgeKind::Joint;
      for (int d = 0; d < 3; ++d)
        pos[i][3 * a + d] = drop ? -1 : 3 * m[a] + d;
    }
    pos[i][12] = with_phi && kinds[i] != EdgeKind::Fixed ? 18 + i : -1;
  }
  using VecN = Eigen::Matrix<double, ND, 1>;
  VecN dII[3];
  for (int i = 0; i < 3; ++i) {
    dII[i].setZero();
    for (int a = 0; a < L; ++a)
      if (pos[i][a] >= 0) dII[i][pos[i][a]] = gl[i][a];
  }
  if (grad) *grad = g[0] * dII[0] + g[1] * dII[1] + g[2] * dII[2];
  if (fixed_grad) {
    // dW/df_i of a Fixed edge's ghost flap, which is no dof: only II_i depends on it.
    fixed_grad->setZero();
    for (int i = 0; i < 3; ++i)
      if (kinds[i] == EdgeKind::Fixed)
        fixed_grad->segment<3>(3 * i) = g[i] * gl[i].template segment<3>(9);
  }
  if (!hess) return W;

  // Gauss-Newton part U Gm U^T, U = [grad II_0, grad II_1, grad II_2] (ND x 3).
  Eigen::Matrix<double, ND, 3> U;
  Eigen::Matrix3d Gm;
  for (int i = 0; i < 3; ++i) {
    U.col(i) = dII[i];
    for (int j = 0; j < 3; ++j)
      Gm(i, j) = law.Gm[i][j];
  }
  const Eigen::Matrix<double, ND, 3> UG = U * Gm;
  auto &H = *hess;
  H.noalias() = UG.lazyProduct(U.transpose());
  for (int i = 0; i < 3; ++i) {
    if (kinds[i] == EdgeKind::Free && !with_phi) continue;
    for (int a = 0; a < L; ++a) {
      if (pos[i][a] < 0) continue;
      for (int b = 0; b < L; ++b)
        if (pos[i][b] >= 0) H(pos[i][a], pos[i][b]) += g[i] * Hl[i](a, b);
    }
  }
  // Exact symmetry (the altitude Hessian's diagonal blocks are symmetric only to round-off).
  for (int c = 0; c < ND; ++c)
    for (int rr = c + 1; rr < ND; ++rr)
      H(rr, c) = H(c, rr);
  return W;
}

// The energy of either model from its three II_i and their local derivatives, isotropic.
template <int L, int ND>
inline double midedge_energy_of(const double II[3], const Eigen::Matrix<double, L, 1> gl[3],
                                const Eigen::Matrix<double, L, L> Hl[3], const MidedgeRest &r,
                                const std::array<EdgeKind, 3> &kinds, bool with_phi, double E,
                                double nu, double t, Eigen::Matrix<double, ND, 1> *grad,
                                Eigen::Matrix<double, ND, ND> *hess, Vec9 *fixed_grad) {
  BendingLaw law;
  midedge_iso_law(II, r, E, nu, t, grad || fixed_grad, hess, law);
  return midedge_assemble<L, ND>(law, gl, Hl, kinds, with_phi, grad, hess, fixed_grad);
}

} // namespace detail

// No joint edges: every rest angle theta0 zero.
inline const std::array<double, 3> &no_joints() {
  static const std::array<double, 3> z{{0, 0, 0}};
  return z;
}

// The averaged mid-edge second fundamental form b of the stencil x (edge basis, see above);
// theta0: the rest angles of Joint edges (MidedgeRest::theta0).
inline Eigen::Matrix2d midedge_second_form(const Vec18 &x, const std::array<EdgeKind, 3> &kinds,
                                           const std::array<double, 3> &theta0 = no_joints()) {
  double II[3];
  for (int i = 0; i < 3; ++i)
    II[i] = detail::midedge_edge_II<12>(x, i, kinds[i], 0.0, 0.0, nullptr, nullptr, theta0[i]);
  return detail::midedge_b_of(II);
}

// Rest data from the rest stencil X_rest (same ordering and edge kinds as the energy; the rest
// positions of Fixed ghosts define the clamp's rest angle, Free flaps are ignored). The rest
// state of the edge-director model has every edge angle at 0, so it shares this rest data.
inline MidedgeRest midedge_rest(const Vec18 &X_rest, const std::array<EdgeKind, 3> &kinds) {
  const Vec3 e1 = X_rest.segment<3>(3) - X_rest.segment<3>(0);
  const Vec3 e2 = X_rest.segment<3>(6) - X_rest.segment<3>(0);
  Eigen::Matrix2d a;
  a << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  MidedgeRest r;
  r.a_inv = a.inverse();
  for (int i = 0; i < 3; ++i)
    if (kinds[i] == EdgeKind::Joint)
      r.theta0[i] = hinge_angle(detail::midedge_stencil(X_rest, i), nullptr, nullptr);
  r.b_rest = midedge_second_form(X_rest, kinds, r.theta0);
  r.area = 0.5 * e1.cross(e2).norm();
  return r;
}

// Bending energy W of one triangle (formula above), gradient (18) and Hessian (18 x 18,
// symmetric); either output may be null and that work is skipped. E Young's modulus, nu Poisson
// ratio, t thickness. Rows/columns of Free and Fixed flaps are exactly zero. fixed_grad (may be
// null; needs grad or hess) receives dW/df_k of each Fixed edge's ghost flap f_k, which is no
// dof (3 per edge k, zero on the others): the force the clamp takes there (the reactions).
inline double midedge_bending(const Vec18 &x, const MidedgeRest &r,
                              const std::array<EdgeKind, 3> &kinds, double E, double nu, double t,
                              Vec18 *grad, Mat18 *hess, Vec9 *fixed_grad = nullptr) {
  const bool need = grad || hess;
  double II[3];
  Vec12 gl[3];
  Mat12 Hl[3];
  for (int i = 0; i < 3; ++i)
    II[i] = detail::midedge_edge_II<12>(x, i, kinds[i], 0.0, 0.0, need ? &gl[i] : nullptr,
                                        hess ? &Hl[i] : nullptr);
  return detail::midedge_energy_of<12, 18>(II, gl, Hl, r, kinds, false, E, nu, t, grad, hess,
                                           fixed_grad);
}

// ---------------------------------------------------------------------------------------------
// Edge-director ("morley") model: the same energy with one unknown per edge, the angle phi_i of
// the mid-edge director about edge i relative to the averaged director (docs/theory/midedge.md,
// Edge rotation unknowns).
//
// DOF ordering: x = [q0; q1; q2; f0; f1; f2] as above and phi = (phi0, phi1, phi2), the 21 dofs
// of the gradient and Hessian being [x; phi]. s_i = +1 or -1 says on which side of edge i the
// triangle lies: the two triangles of an edge must pass opposite signs, so that they see the same
// director. alpha_i = theta_i / 2 + s_i phi_i (Interior), s_i phi_i (Free: the flap is ignored
// and phi_i is free, zero moment), theta_i (Fixed: the clamp's director, phi_i ignored with zero
// derivatives). II_i = 2 h_i sin(alpha_i), and the energy is midedge_bending's with these II_i;
// at phi = 0 it equals midedge_bending except on Free edges (II_i = 0 in both at phi = 0).
// In the flat, small-deflection limit this is Morley's plate element: constant curvature is
// reproduced exactly on any mesh (the edge angles take up the difference between the averaged and
// the exact mid-edge normal).
using Vec21 = Eigen::Matrix<double, 21, 1>;
using Mat21 = Eigen::Matrix<double, 21, 21>;

inline double morley_bending(const Vec18 &x, const Eigen::Vector3d &phi,
                             const std::array<double, 3> &s, const MidedgeRest &r,
                             const std::array<EdgeKind, 3> &kinds, double E, double nu, double t,
                             Vec21 *grad, Mat21 *hess, Vec9 *fixed_grad = nullptr) {
  using Vec13 = Eigen::Matrix<double, 13, 1>;
  using Mat13 = Eigen::Matrix<double, 13, 13>;
  const bool need = grad || hess;
  double II[3];
  Vec13 gl[3];
  Mat13 Hl[3];
  for (int i = 0; i < 3; ++i)
    II[i] = detail::midedge_edge_II<13>(x, i, kinds[i], phi[i], s[i], need ? &gl[i] : nullptr,
                                        hess ? &Hl[i] : nullptr, r.theta0[i]);
  return detail::midedge_energy_of<13, 21>(II, gl, Hl, r, kinds, true, E, nu, t, grad, hess,
                                           fixed_grad);
}

// The edge-director model's second fundamental form (edge basis).
inline Eigen::Matrix2d morley_second_form(const Vec18 &x, const Eigen::Vector3d &phi,
                                          const std::array<double, 3> &s,
                                          const std::array<EdgeKind, 3> &kinds,
                                          const std::array<double, 3> &theta0 = no_joints()) {
  double II[3];
  for (int i = 0; i < 3; ++i)
    II[i] = detail::midedge_edge_II<13>(x, i, kinds[i], phi[i], s[i], nullptr, nullptr, theta0[i]);
  return detail::midedge_b_of(II);
}

// The change of either model's second fundamental form (edge basis) linearized about the rest
// stencil X, for small-deflection theory (-model_linear):
//   db = sum_i dII_i B_i,   dII_i = grad II_i(X, phi = 0) . (dx of edge i's hinge stencil, phi_i),
// dx the displacement of the stencil from X in the same ordering (a Fixed ghost does not move, so
// its block of dx is zero; a mirror flap moves with its vertex's mirror image). With with_phi the
// edge-director model (phi the edge angles, s their sides), otherwise the averaged one (phi and s
// ignored). Equals b(X + dx, phi) - b(X, 0) to first order in (dx, phi).
inline Eigen::Matrix2d
midedge_second_form_linearized(const Vec18 &X, const Vec18 &dx, const Eigen::Vector3d &phi,
                               const std::array<double, 3> &s, const std::array<EdgeKind, 3> &kinds,
                               bool with_phi, const std::array<double, 3> &theta0 = no_joints()) {
  double dII[3];
  for (int i = 0; i < 3; ++i) {
    const Vec12 d = detail::midedge_stencil(dx, i);
    if (with_phi) {
      Eigen::Matrix<double, 13, 1> g;
      detail::midedge_edge_II<13>(X, i, kinds[i], 0.0, s[i], &g, nullptr, theta0[i]);
      dII[i] = g.head<12>().dot(d) + g[12] * phi[i];
    } else {
      Vec12 g;
      detail::midedge_edge_II<12>(X, i, kinds[i], 0.0, 0.0, &g, nullptr, theta0[i]);
      dII[i] = g.dot(d);
    }
  }
  return detail::midedge_b_of(dII);
}

} // namespace thinshell::kernels
