// Tests of the averaged mid-edge bending kernel (midedge.hpp): closed-form gradient and Hessian
// against a Jet2<18> forward-AD reference, __float128 finite differences of a reference energy
// and double finite differences of the kernel itself, for every combination of edge kinds; the
// patch test of the second fundamental form; zero energy at rest; rigid-motion invariance; and
// the small-strain plate limit with the material's Poisson ratio.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <random>

#include <Eigen/Eigenvalues>

#include "midedge_reference.hpp"
#include "quad_fd.hpp"
#include "thinshell/kernels/midedge.hpp"

using namespace tk;
using thinshell::kernels::EdgeKind;
using thinshell::kernels::Mat18;
using thinshell::kernels::midedge_bending;
using thinshell::kernels::midedge_rest;
using thinshell::kernels::midedge_second_form;
using thinshell::kernels::MidedgeRest;
using thinshell::kernels::Vec18;

namespace {

bool all_free(const Kinds &k) {
  return k[0] == EdgeKind::Free && k[1] == EdgeKind::Free && k[2] == EdgeKind::Free;
}

// Reference energy on any scalar type: theta by the determinant form of kernel_reference.hpp,
// h = |N| / l, II = 2 h sin(c theta), b, M, W literally as in docs/theory/midedge.md.
template <class T>
T ref_midedge(const T *x, const MidedgeRest &r, const Kinds &kinds, double E, double nu, double t) {
  T II[3];
  for (int i = 0; i < 3; ++i) {
    if (kinds[i] == EdgeKind::Free) {
      II[i] = T(0);
      continue;
    }
    const int blk[4] = {i, (i + 1) % 3, (i + 2) % 3, 3 + i};
    T s[12];
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d)
        s[3 * a + d] = x[3 * blk[a] + d];
    const T theta = ref_theta(s);
    const V3<T> x0 = vtx(s, 0), x1 = vtx(s, 1), x2 = vtx(s, 2);
    const V3<T> N = crs(sub(x1, x0), sub(x2, x0)), e = sub(x2, x1);
    const T h = sqrt(dot(N, N)) / sqrt(dot(e, e));
    const double c = kinds[i] == EdgeKind::Interior ? 0.5 : 1.0;
    II[i] = T(2) * h * sin(T(c) * theta);
  }
  return ref_energy_of_II(II, r, E, nu, t);
}

// Mask of the dofs the kernel differentiates: 0 for the flaps of Free and Fixed edges.
Vec18 dof_mask(const Kinds &k) {
  Vec18 m = Vec18::Ones();
  for (int i = 0; i < 3; ++i)
    if (k[i] != EdgeKind::Interior) m.segment<3>(9 + 3 * i).setZero();
  return m;
}

// Jet2<18> evaluation of the reference energy: value, gradient, Hessian.
Jet2<18> jet_energy(const Vec18 &x, const MidedgeRest &r, const Kinds &k, double E, double nu,
                    double t) {
  Jet2<18> xj[18];
  for (int i = 0; i < 18; ++i)
    xj[i] = Jet2<18>::variable(x[i], i);
  return ref_midedge(xj, r, k, E, nu, t);
}

struct Case {
  Vec18 x;
  MidedgeRest r;
  Kinds k;
  double E, nu, t, scale;
};

Case random_case(std::mt19937_64 &rng, const Kinds &k, bool flat = false) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Case c;
  c.k = k;
  c.scale = std::pow(10.0, -3.0 + 6.0 * U(rng));
  c.x = random_stencil(rng, c.scale, flat ? Shape::Flat : Shape::Generic, 2.5);
  c.r = midedge_rest(random_stencil(rng, c.scale, Shape::Generic, 1.0), k);
  c.E = std::pow(10.0, 3.0 * U(rng));
  c.nu = 0.49 * U(rng);
  c.t = c.scale * (0.01 + 0.1 * U(rng));
  return c;
}

} // namespace

// Closed form against forward AD (Jet2<18>) of the independent reference energy.
TEST(Midedge, MatchesJetReference) {
  std::mt19937_64 rng(701);
  double worst_e = 0, worst_g = 0, worst_h = 0;
  for (const Kinds &k : all_kinds())
    for (int rep = 0; rep < 8; ++rep) {
      const Case c = random_case(rng, k, rep == 7);
      Vec18 g;
      Mat18 H;
      const double W = midedge_bending(c.x, c.r, k, c.E, c.nu, c.t, &g, &H);
      const Jet2<18> J = jet_energy(c.x, c.r, k, c.E, c.nu, c.t);
      const Vec18 m = dof_mask(k);
      if (all_free(k)) { // no bending at all
        ASSERT_EQ(W, 0.0);
        ASSERT_EQ(g.cwiseAbs().maxCoeff(), 0.0);
        ASSERT_EQ(H.cwiseAbs().maxCoeff(), 0.0);
        continue;
      }
      const Vec18 gj = J.g.cwiseProduct(m);
      const Mat18 Hj = J.H.cwiseProduct(m * m.transpose());
      const double ee = std::abs(W - J.v) / std::abs(J.v), eg = rel_err(g, gj), eh = rel_err(H, Hj);
      worst_e = std::max(worst_e, ee);
      worst_g = std::max(worst_g, eg);
      worst_h = std::max(worst_h, eh);
      ASSERT_LT(ee, 1e-10) << kinds_name(k) << " rep " << rep;
      ASSERT_LT(eg, 1e-10) << kinds_name(k) << " rep " << rep;
      ASSERT_LT(eh, 1e-10) << kinds_name(k) << " rep " << rep;
      // Masked dofs exactly zero.
      ASSERT_EQ(g.cwiseProduct(Vec18::Ones() - m).cwiseAbs().maxCoeff(), 0.0);
      // Energy-only and gradient-only calls agree with the full call.
      Vec18 g2;
      ASSERT_EQ(midedge_bending(c.x, c.r, k, c.E, c.nu, c.t, nullptr, nullptr), W);
      ASSERT_EQ(midedge_bending(c.x, c.r, k, c.E, c.nu, c.t, &g2, nullptr), W);
      ASSERT_EQ((g2 - g).cwiseAbs().maxCoeff(), 0.0);
    }
  std::printf("  vs Jet2<18>: worst rel err energy %.2e gradient %.2e Hessian %.2e\n", worst_e,
              worst_g, worst_h);
}

// Gradient against __float128 central differences of the reference energy, Hessian against
// __float128 second differences of it (truncation ~ (h/L)^2, far below double eps).
TEST(Midedge, MatchesQuadFiniteDifferences) {
  std::mt19937_64 rng(702);
  double worst_g = 0, worst_h = 0;
  const std::vector<Kinds> ks = all_kinds();
  for (size_t ik = 0; ik < ks.size(); ++ik)
    for (int rep = 0; rep < 2; ++rep) {
      const Kinds &k = ks[ik];
      if (all_free(k)) continue;
      const Case c = random_case(rng, k);
      Vec18 g;
      Mat18 H;
      midedge_bending(c.x, c.r, k, c.E, c.nu, c.t, &g, &H);
      auto f = [&](const quad *q) { return ref_midedge(q, c.r, k, c.E, c.nu, c.t); };
      const QArr<18> xq = to_quad<18>(c.x);
      const Vec18 m = dof_mask(k);
      const Vec18 gf = fd_grad<18>(f, xq, quad(1e-10) * c.scale, false).cwiseProduct(m);
      const Mat18 Hf =
          fd_hess<18>(f, xq, quad(1e-8) * c.scale, false).cwiseProduct(m * m.transpose());
      const double eg = rel_err(g, gf), eh = rel_err(H, Hf);
      worst_g = std::max(worst_g, eg);
      worst_h = std::max(worst_h, eh);
      ASSERT_LT(eg, 1e-11) << kinds_name(k);
      ASSERT_LT(eh, 1e-11) << kinds_name(k);
    }
  std::printf("  vs quad FD: worst rel err gradient %.2e Hessian %.2e\n", worst_g, worst_h);
}

// The kernel alone: gradient vs double central differences of its energy, Hessian vs double
// central differences of its gradient (step 1e-5 L: truncation ~1e-10, round-off ~1e-11).
TEST(Midedge, MatchesDoubleFiniteDifferencesOfItself) {
  std::mt19937_64 rng(703);
  double worst_g = 0, worst_h = 0;
  for (const Kinds &k : all_kinds()) {
    if (all_free(k)) continue;
    const Case c = random_case(rng, k);
    Vec18 g;
    Mat18 H;
    midedge_bending(c.x, c.r, k, c.E, c.nu, c.t, &g, &H);
    const Vec18 m = dof_mask(k);
    const double h = 1e-5 * c.scale;
    Vec18 gf;
    Mat18 Hf;
    for (int j = 0; j < 18; ++j) {
      Vec18 xp = c.x, xm = c.x;
      xp[j] += h;
      xm[j] -= h;
      Vec18 gp, gm;
      const double Wp = midedge_bending(xp, c.r, k, c.E, c.nu, c.t, &gp, nullptr);
      const double Wm = midedge_bending(xm, c.r, k, c.E, c.nu, c.t, &gm, nullptr);
      gf[j] = m[j] * (Wp - Wm) / (2 * h);
      Hf.col(j) = m[j] * (gp - gm) / (2 * h);
    }
    const double eg = rel_err(g, gf), eh = rel_err(H, Hf);
    worst_g = std::max(worst_g, eg);
    worst_h = std::max(worst_h, eh);
    EXPECT_LT(eg, 1e-7) << kinds_name(k);
    EXPECT_LT(eh, 1e-7) << kinds_name(k);
  }
  std::printf("  vs double FD: worst rel err gradient %.2e Hessian %.2e\n", worst_g, worst_h);
}

TEST(Midedge, ZeroAtRestSymmetricHessian) {
  std::mt19937_64 rng(704);
  for (const Kinds &k : all_kinds())
    for (int rep = 0; rep < 4; ++rep) {
      const Vec18 X = random_stencil(rng, std::pow(10.0, rep - 2.0), Shape::Generic, 2.0);
      const MidedgeRest r = midedge_rest(X, k);
      Vec18 g;
      Mat18 H;
      EXPECT_EQ(midedge_bending(X, r, k, 1e3, 0.3, 0.01 * std::pow(10.0, rep - 2.0), &g, &H), 0.0);
      EXPECT_EQ(g.cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((H - H.transpose()).cwiseAbs().maxCoeff(), 0.0);
      // At rest the Hessian is positive semi-definite (W is a sum of squares of b - b_rest).
      const Eigen::SelfAdjointEigenSolver<Mat18> es(H);
      EXPECT_GE(es.eigenvalues().minCoeff(), -1e-12 * es.eigenvalues().cwiseAbs().maxCoeff());
      // Deformed: symmetric to round-off.
      const Case c = random_case(rng, k);
      midedge_bending(c.x, c.r, k, c.E, c.nu, c.t, &g, &H);
      EXPECT_EQ((H - H.transpose()).cwiseAbs().maxCoeff(), 0.0);
    }
}

TEST(Midedge, RigidMotionInvariance) {
  std::mt19937_64 rng(705);
  for (const Kinds &k : all_kinds()) {
    if (all_free(k)) continue;
    const Case c = random_case(rng, k);
    const Mat3 R = random_rotation(rng);
    const Vec3 tr = c.scale * Vec3(0.3, -0.7, 1.1);
    Vec18 y;
    for (int i = 0; i < 6; ++i)
      y.segment<3>(3 * i) = R * c.x.segment<3>(3 * i) + tr;
    Vec18 gx, gy;
    Mat18 Hx, Hy;
    const double Wx = midedge_bending(c.x, c.r, k, c.E, c.nu, c.t, &gx, &Hx);
    const double Wy = midedge_bending(y, c.r, k, c.E, c.nu, c.t, &gy, &Hy);
    EXPECT_NEAR(Wy, Wx, 1e-12 * std::abs(Wx));
    Eigen::Matrix<double, 18, 18> Rb = Eigen::Matrix<double, 18, 18>::Zero();
    for (int i = 0; i < 6; ++i)
      Rb.block<3, 3>(3 * i, 3 * i) = R;
    EXPECT_LT(rel_err(gy, Vec18(Rb * gx)), 1e-11);
    EXPECT_LT(rel_err(Hy, Mat18(Rb * Hx * Rb.transpose())), 1e-11);
    // The gradient is orthogonal to infinitesimal rigid motions of the differentiated dofs
    // (translations and rotations move the Fixed ghosts too, so test Interior/Free only).
    bool fixed = false;
    for (EdgeKind e : k)
      fixed |= e == EdgeKind::Fixed;
    if (!fixed) {
      Vec3 sum = Vec3::Zero(), mom = Vec3::Zero();
      for (int i = 0; i < 6; ++i) {
        sum += gx.segment<3>(3 * i);
        mom += c.x.segment<3>(3 * i).cross(gx.segment<3>(3 * i));
      }
      EXPECT_LT(sum.norm(), 1e-11 * gx.norm());
      EXPECT_LT(mom.norm(), 1e-11 * gx.norm() * c.scale);
    }
  }
}

using tk::regular_patch;

// Patch test of the second fundamental form: on the regular patch of z = p^T H p / 2, with the
// normal pointing to +z, b = -E^T H E (E the edge basis [e1 e2] in the plane) up to O(s |H|)
// relative; this fixes the sign and index convention b = [[II0+II1, II0], [II0, II0+II2]].
TEST(Midedge, PatchTestSecondFundamentalForm) {
  std::mt19937_64 rng(706);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Kinds k = {EdgeKind::Interior, EdgeKind::Interior, EdgeKind::Interior};
  double worst[3] = {0, 0, 0};
  const double ss[3] = {1e-1, 1e-2, 1e-3};
  for (int rep = 0; rep < 50; ++rep) {
    Eigen::Matrix2d H;
    H << U(rng), U(rng), 0, U(rng);
    H(1, 0) = H(0, 1);
    const double psi = M_PI * U(rng);
    for (int is = 0; is < 3; ++is) {
      const Vec18 x = regular_patch(ss[is], psi, H);
      Eigen::Matrix<double, 2, 2> Em;
      Em.col(0) = x.segment<2>(3) - x.segment<2>(0);
      Em.col(1) = x.segment<2>(6) - x.segment<2>(0);
      const Eigen::Matrix2d bex = -Em.transpose() * H * Em;
      const Eigen::Matrix2d b = midedge_second_form(x, k);
      const double e = (b - bex).cwiseAbs().maxCoeff() / (ss[is] * ss[is] * H.norm());
      worst[is] = std::max(worst[is], e);
    }
  }
  std::printf("  patch test |b + E^T H E| / (s^2 |H|): s = 1e-1: %.2e, 1e-2: %.2e, 1e-3: %.2e\n",
              worst[0], worst[1], worst[2]);
  EXPECT_LT(worst[0], 2e-2);
  EXPECT_LT(worst[1], 2e-3);
  EXPECT_LT(worst[2], 2e-4);
}

// Small-strain plate limit: a flat regular patch bent into a cylinder z = k x^2 / 2 (any axis
// direction) and a sphere z = k (x^2 + y^2) / 2; energy per rest area against the Kirchhoff-Love
// density (D/2) [(tr K)^2 - 2 (1 - nu) det K], D = E t^3 / (12 (1 - nu^2)): cylinder D k^2 / 2,
// sphere D k^2 (1 + nu). The sphere/cylinder ratio 2 (1 + nu) is the material's Poisson ratio
// (the hinge model gives 4/3 whatever nu).
TEST(Midedge, PlateLimitCarriesPoissonRatio) {
  const Kinds k = {EdgeKind::Interior, EdgeKind::Interior, EdgeKind::Interior};
  const double E = 2e5, t = 0.01, s = 0.05, kappa = 0.2; // k s = 1e-2
  for (double nu : {0.0, 0.3}) {
    const double D = E * t * t * t / (12 * (1 - nu * nu));
    for (double psi : {0.0, 0.3, 1.1}) {
      const Eigen::Matrix2d Z = Eigen::Matrix2d::Zero();
      const MidedgeRest r = midedge_rest(regular_patch(s, psi, Z), k);
      // Cylinder with axis at angle phi to the triangle.
      for (double phi : {0.0, 0.7, 2.0}) {
        const Eigen::Vector2d d(std::cos(phi), std::sin(phi));
        const Eigen::Matrix2d Hc = kappa * d * d.transpose();
        const double w =
            midedge_bending(regular_patch(s, psi, Hc), r, k, E, nu, t, nullptr, nullptr) / r.area;
        const double ex = 0.5 * D * kappa * kappa;
        EXPECT_NEAR(w / ex, 1.0, 0.02) << "cylinder nu " << nu << " psi " << psi << " phi " << phi;
        if (psi == 0.3 && phi == 0.7)
          std::printf("  nu %.1f cylinder: W/A = %.6e, D k^2/2 = %.6e, rel err %.2e\n", nu, w, ex,
                      w / ex - 1);
      }
      const Eigen::Matrix2d Hs = kappa * Eigen::Matrix2d::Identity();
      const double w =
          midedge_bending(regular_patch(s, psi, Hs), r, k, E, nu, t, nullptr, nullptr) / r.area;
      const double ex = D * kappa * kappa * (1 + nu);
      EXPECT_NEAR(w / ex, 1.0, 0.02) << "sphere nu " << nu << " psi " << psi;
      if (psi == 0.3)
        std::printf("  nu %.1f sphere:   W/A = %.6e, D k^2 (1+nu) = %.6e, rel err %.2e\n", nu, w,
                    ex, w / ex - 1);
    }
  }
}

// Clamped edge: flat triangle, one Fixed edge whose ghost wing is the flat rest continuation;
// rotating the triangle about that edge by a small angle beta changes alpha by beta (not beta/2),
// so II of that edge is 2 h sin(beta) (for the Interior kind it would be 2 h sin(beta / 2)).
TEST(Midedge, FixedEdgeIsNotHalved) {
  const Eigen::Matrix2d Z = Eigen::Matrix2d::Zero();
  Vec18 x = regular_patch(1.0, 0.0, Z);
  // Rotate q0 about edge 0 (the line through q1, q2) by beta.
  const double beta = 0.1;
  const Vec3 a = x.segment<3>(3), b = x.segment<3>(6);
  const Vec3 ax = (b - a).normalized();
  const Mat3 R = Eigen::AngleAxisd(beta, ax).toRotationMatrix();
  Vec18 y = x;
  y.segment<3>(0) = a + R * (x.segment<3>(0) - a);
  const double h = std::sqrt(3.0) / 2;
  const Kinds kc = {EdgeKind::Fixed, EdgeKind::Free, EdgeKind::Free};
  const Kinds ki = {EdgeKind::Interior, EdgeKind::Free, EdgeKind::Free};
  const double II_c = midedge_second_form(y, kc)(0, 1), II_i = midedge_second_form(y, ki)(0, 1);
  EXPECT_NEAR(std::abs(II_c), 2 * h * std::sin(beta), 1e-14);
  EXPECT_NEAR(std::abs(II_i), 2 * h * std::sin(beta / 2), 1e-14);
}
