// Tests of the membrane kernels (St. Venant-Kirchhoff plane stress and its linear variant).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include <Eigen/Geometry>

#include "quad_fd.hpp"
#include "thinshell/kernels/membrane.hpp"

using namespace tk;
using thinshell::kernels::membrane_linear;
using thinshell::kernels::membrane_rest;
using thinshell::kernels::membrane_stvk;
using thinshell::kernels::MembraneRest;

namespace {

enum class Tri { Generic, Skinny };
enum class Disp { Large, Small, Tiny, RotatedSmall };
const char *tri_name(Tri t) {
  return t == Tri::Generic ? "generic" : "skinny";
}
const char *disp_name(Disp d) {
  static const char *n[] = {"large", "small 1e-6", "tiny 1e-10", "rotated+1e-6"};
  return n[int(d)];
}

struct Case {
  Vec9 X, u;
  double L, E, nu, t;
};

// Rest triangle: X0 = 0, X1 = (1,0,0), X2 = (a, b, 0) (b = 1e-3 when skinny), then a random
// rotation, scale 10^U(-6,6) and translation. Displacement: a random field of relative size
// 0.2 (Large), 1e-6, 1e-10 (no rotation: the regime where (F^T F - I)/2 cancels), or a finite
// rotation plus a 1e-6 field.
Case random_case(std::mt19937_64 &rng, Tri tri, Disp disp) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto u = [&](double a, double b) { return a + (b - a) * U(rng); };
  Eigen::Matrix3d P;
  P.col(0) << 0, 0, 0;
  P.col(1) << 1, 0, 0;
  P.col(2) << u(-0.5, 1.5), tri == Tri::Skinny ? 1e-3 : u(0.2, 1.5), 0;
  Case c;
  c.L = std::pow(10.0, u(-6, 6));
  c.E = std::pow(10.0, u(5, 11));
  c.nu = u(0.0, 0.49);
  c.t = c.L * std::pow(10.0, u(-4, -1));
  const Mat3 R = random_rotation(rng);
  const Vec3 tr(u(-1, 1), u(-1, 1), u(-1, 1));
  const double mag = disp == Disp::Large ? 0.2 : disp == Disp::Tiny ? 1e-10 : 1e-6;
  const Mat3 Q =
      disp == Disp::Large || disp == Disp::RotatedSmall ? random_rotation(rng) : Mat3::Identity();
  for (int i = 0; i < 3; ++i) {
    const Vec3 X = c.L * (R * P.col(i) + tr);
    c.X.segment<3>(3 * i) = X;
    const Vec3 d(u(-1, 1), u(-1, 1), u(-1, 1));
    c.u.segment<3>(3 * i) = (Q - Mat3::Identity()) * X + c.L * mag * d;
  }
  return c;
}

template <bool Linear> double kernel(const MembraneRest &r, const Case &c, Vec9 *g, Mat9 *H) {
  return Linear ? membrane_linear(r, c.u, c.E, c.nu, c.t, g, H)
                : membrane_stvk(r, c.u, c.E, c.nu, c.t, g, H);
}

// Tolerances on max|A - B| / max|B| against the quad references: round-off floors measured
// with 25-50x headroom. Measured floors: 1e-15..3e-14 on generic triangles; skinny ones
// (height 1e-3 of the base) lose about three digits in the rest data (the area of a sliver);
// with a finite rotation the StVK strain is a difference of O(1) terms (Hu and Hu^T Hu), so the
// energy and gradient floors are eps / strain (~1e-9 at a 1e-6 strain). The Hessian's scale is
// set by the material term and keeps the plain floor.
double tol(Tri tri, Disp d, bool linear, bool hessian) {
  double t = tri == Tri::Skinny ? 1e-10 : 1e-12;
  if (d == Disp::RotatedSmall && !linear && !hessian) t *= 1e5;
  return t;
}

template <bool Linear> void check_against_quad(int seed) {
  std::mt19937_64 rng(seed);
  for (Tri tri : {Tri::Generic, Tri::Skinny})
    for (Disp disp : {Disp::Large, Disp::Small, Disp::Tiny, Disp::RotatedSmall}) {
      double wg = 0, wh = 0, we = 0;
      for (int s = 0; s < 300; ++s) {
        const Case c = random_case(rng, tri, disp);
        const MembraneRest r = membrane_rest(c.X);
        Vec9 g;
        Mat9 H;
        const double W = kernel<Linear>(r, c, &g, &H);
        const QArr<9> Xq = to_quad<9>(c.X), uq = to_quad<9>(c.u);
        auto f = [&](const quad *uu) {
          QArr<9> x;
          for (int i = 0; i < 9; ++i)
            x[i] = Xq[i] + uu[i];
          return ref_membrane<quad>(Xq.data(), x.data(), c.E, c.nu, c.t, Linear);
        };
        const double Wq = double(f(uq.data()));
        const double ee = std::abs(W - Wq) / Wq,
                     eg = rel_err(g, fd_grad<9>(f, uq, 1e-14 * c.L, false));
        const double eh = rel_err(H, fd_hess<9>(f, uq, 1e-9 * c.L, false));
        we = std::max(we, ee);
        wg = std::max(wg, eg);
        wh = std::max(wh, eh);
        ASSERT_LT(ee, tol(tri, disp, Linear, false)) << tri_name(tri) << " " << disp_name(disp);
        ASSERT_LT(eg, tol(tri, disp, Linear, false)) << tri_name(tri) << " " << disp_name(disp);
        ASSERT_LT(eh, tol(tri, disp, Linear, true)) << tri_name(tri) << " " << disp_name(disp);
      }
      std::printf("  %-6s %-8s %-14s energy %.2e grad %.2e Hessian %.2e\n",
                  Linear ? "linear" : "StVK", tri_name(tri), disp_name(disp), we, wg, wh);
    }
}

} // namespace

TEST(Membrane, ZeroEnergyAndGradientAtRest) {
  std::mt19937_64 rng(30);
  for (int s = 0; s < 100; ++s) {
    Case c = random_case(rng, s % 2 ? Tri::Skinny : Tri::Generic, Disp::Small);
    c.u.setZero();
    const MembraneRest r = membrane_rest(c.X);
    Vec9 g;
    EXPECT_EQ(kernel<false>(r, c, &g, nullptr), 0.0);
    EXPECT_EQ(g, Vec9::Zero());
    EXPECT_EQ(kernel<true>(r, c, &g, nullptr), 0.0);
    EXPECT_EQ(g, Vec9::Zero());
    // The rest data: an orthonormal frame, the rest area, Dm_inv inverting the rest edges.
    EXPECT_LT((r.frame.transpose() * r.frame - Eigen::Matrix2d::Identity()).norm(), 1e-15);
    const Vec3 e1 = c.X.segment<3>(3) - c.X.segment<3>(0),
               e2 = c.X.segment<3>(6) - c.X.segment<3>(0);
    EXPECT_NEAR(r.area, 0.5 * e1.cross(e2).norm(), 1e-14 * r.area);
    Eigen::Matrix<double, 3, 2> DX;
    DX << e1, e2;
    EXPECT_LT((r.frame * r.frame.transpose() * DX * r.Dm_inv - r.frame).norm(), 1e-11);
  }
}

// At rest, K r = 0 for the 3 translations and the 3 infinitesimal rotations, while an in-plane
// stretch costs energy.
TEST(Membrane, RigidMotionsInHessianNullSpaceAtRest) {
  std::mt19937_64 rng(31);
  for (int s = 0; s < 200; ++s) {
    Case c = random_case(rng, s % 2 ? Tri::Skinny : Tri::Generic, Disp::Small);
    c.u.setZero();
    const MembraneRest r = membrane_rest(c.X);
    for (bool linear : {false, true}) {
      Mat9 K;
      linear ? kernel<true>(r, c, nullptr, &K) : kernel<false>(r, c, nullptr, &K);
      const double Ks = K.cwiseAbs().maxCoeff();
      const Vec3 ctr = (c.X.segment<3>(0) + c.X.segment<3>(3) + c.X.segment<3>(6)) / 3;
      for (int m = 0; m < 6; ++m) {
        Vec9 v;
        for (int i = 0; i < 3; ++i)
          v.segment<3>(3 * i) = m < 3 ? Vec3(Vec3::Unit(m))
                                      : Vec3(Vec3::Unit(m - 3).cross(c.X.segment<3>(3 * i) - ctr));
        ASSERT_LT((K * v).cwiseAbs().maxCoeff(), 1e-13 * Ks * v.cwiseAbs().maxCoeff()) << m;
      }
      // A uniaxial unit stretch along t1 (u = t1 (t1 . (X - c))): G = t1 t1^T in the frame, so
      // u^T K u = 2 W = t A (lambda + 2 mu).
      Vec9 st;
      for (int i = 0; i < 3; ++i)
        st.segment<3>(3 * i) = r.frame.col(0) * r.frame.col(0).dot(c.X.segment<3>(3 * i) - ctr);
      const double lambda = c.E * c.nu / (1 - c.nu * c.nu), mu = c.E / (2 * (1 + c.nu));
      const double expect = c.t * r.area * (lambda + 2 * mu);
      ASSERT_NEAR(st.dot(K * st), expect, 1e-10 * expect);
    }
  }
}

// StVK is invariant under finite rigid motions; the linear variant is not (so this can fail).
TEST(Membrane, FiniteRigidMotionHasZeroStVKEnergy) {
  std::mt19937_64 rng(32);
  double worst = 0;
  for (int s = 0; s < 200; ++s) {
    Case c = random_case(rng, Tri::Generic, Disp::Small);
    const Mat3 Q = Eigen::AngleAxisd(0.5 + s * 0.01, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    for (int i = 0; i < 3; ++i)
      c.u.segment<3>(3 * i) = (Q - Mat3::Identity()) * c.X.segment<3>(3 * i) + c.L * Vec3(1, -2, 3);
    const MembraneRest r = membrane_rest(c.X);
    Vec9 g;
    const double W = kernel<false>(r, c, &g, nullptr);
    // The rounded u is rigid to about eps |u| / L ~ 1e-15 in strain; the energy of a unit
    // strain is E t A and the force of a unit strain E t A |beta|.
    const double scale = c.E * c.t * r.area, beta = r.Dm_inv.cwiseAbs().maxCoeff();
    worst = std::max(worst, g.cwiseAbs().maxCoeff() / (scale * beta));
    EXPECT_LT(std::abs(W), 1e-26 * scale);
    EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-13 * scale * beta);
    EXPECT_GT(kernel<true>(r, c, nullptr, nullptr), 1e-3 * scale);
  }
  std::printf("  finite rigid motion: max |grad| / (E t A |beta|) = %.2e\n", worst);
}

TEST(Membrane, StVKMatchesQuadReference) {
  check_against_quad<false>(33);
}
TEST(Membrane, LinearMatchesQuadReference) {
  check_against_quad<true>(34);
}

// Independent forward-mode AD of the reference (metric-form) energies, at moderate strain.
TEST(Membrane, MatchesAutoDiff) {
  std::mt19937_64 rng(35);
  double worst = 0;
  for (bool linear : {false, true})
    for (int s = 0; s < 300; ++s) {
      const Case c = random_case(rng, Tri::Generic, Disp::Large);
      const MembraneRest r = membrane_rest(c.X);
      std::array<Jet2<9>, 9> Xj, xj;
      for (int i = 0; i < 9; ++i) {
        Xj[i] = Jet2<9>(c.X[i]);
        xj[i] = Jet2<9>(c.X[i]) + Jet2<9>::variable(c.u[i], i);
        xj[i].v = c.X[i] + c.u[i];
      }
      const Jet2<9> W = ref_membrane(Xj.data(), xj.data(), c.E, c.nu, c.t, linear);
      Vec9 g;
      Mat9 H;
      const double w = linear ? kernel<true>(r, c, &g, &H) : kernel<false>(r, c, &g, &H);
      ASSERT_NEAR(w, W.v, 1e-12 * W.v);
      const double e = std::max(rel_err(g, W.g), rel_err(H, W.H));
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-12) << (linear ? "linear" : "StVK");
    }
  std::printf("  membrane vs AD: max rel err %.2e\n", worst);
}

// u = eps v: StVK -> linear with relative differences O(eps) in energy, gradient and Hessian.
TEST(Membrane, SmallStrainLimitEqualsLinear) {
  std::mt19937_64 rng(36);
  for (int s = 0; s < 200; ++s) {
    const Case c0 = random_case(rng, s % 2 ? Tri::Skinny : Tri::Generic, Disp::Large);
    const MembraneRest r = membrane_rest(c0.X);
    Case c = c0;
    for (int i = 0; i < 3; ++i) // a displacement field without rotation, O(1) strain
      c.u.segment<3>(3 * i) = c0.L * Vec3(0.3 * i, 0.2 - 0.1 * i, 0.05 * i * i);
    const Vec9 v = c.u;
    auto diffs = [&](double eps) {
      c.u = eps * v;
      Vec9 g1, g2;
      Mat9 H1, H2;
      const double W1 = kernel<false>(r, c, &g1, &H1), W2 = kernel<true>(r, c, &g2, &H2);
      return std::array<double, 3>{std::abs(W1 - W2) / W2, rel_err(g1, g2), rel_err(H1, H2)};
    };
    for (double e : diffs(1e-10))
      ASSERT_LT(e, 1e-6);
    // ... and the limit is approached, not satisfied trivially:
    const auto big = diffs(1e-1);
    ASSERT_GT(std::max(big[0], std::max(big[1], big[2])), 1e-3);
  }
}

// Why the strain comes from Hu: the same stress from G = (F^T F - I)/2 in double at a 1e-10
// displacement misses the quad gradient by far more than the tolerance used above.
TEST(Membrane, AbsolutePositionStrainWouldFailTheSmallStrainCheck) {
  std::mt19937_64 rng(37);
  double worst_naive = 0, worst_kernel = 0;
  for (int s = 0; s < 50; ++s) {
    const Case c = random_case(rng, Tri::Generic, Disp::Tiny);
    const MembraneRest r = membrane_rest(c.X);
    Vec9 g;
    kernel<false>(r, c, &g, nullptr);
    // Naive: absolute positions, G = (F^T F - I)/2 with F from [x1-x0, x2-x0] Dm_inv.
    Eigen::Matrix<double, 3, 2> Dx;
    const Vec9 x = c.X + c.u;
    Dx << x.segment<3>(3) - x.segment<3>(0), x.segment<3>(6) - x.segment<3>(0);
    // Frame-embedded F: F = Dx Dm_inv (3x2) maps rest-frame coordinates to space.
    const Eigen::Matrix<double, 3, 2> F = Dx * r.Dm_inv;
    const Eigen::Matrix2d G = 0.5 * (F.transpose() * F - Eigen::Matrix2d::Identity());
    const double lambda = c.E * c.nu / (1 - c.nu * c.nu), mu = c.E / (2 * (1 + c.nu));
    const Eigen::Matrix2d S = lambda * G.trace() * Eigen::Matrix2d::Identity() + 2 * mu * G;
    const Eigen::Matrix<double, 3, 2> Pg = c.t * r.area * F * S * r.Dm_inv.transpose();
    Vec9 gn;
    gn << -(Pg.col(0) + Pg.col(1)), Pg.col(0), Pg.col(1);
    const QArr<9> Xq = to_quad<9>(c.X), uq = to_quad<9>(c.u);
    auto f = [&](const quad *uu) {
      QArr<9> xx;
      for (int i = 0; i < 9; ++i)
        xx[i] = Xq[i] + uu[i];
      return ref_membrane<quad>(Xq.data(), xx.data(), c.E, c.nu, c.t, false);
    };
    const Vec9 gq = fd_grad<9>(f, uq, 1e-14 * c.L, false);
    worst_naive = std::max(worst_naive, rel_err(gn, gq));
    worst_kernel = std::max(worst_kernel, rel_err(g, gq));
  }
  std::printf("  1e-10 displacement: gradient rel err Hu form %.2e, (F^T F - I)/2 form %.2e\n",
              worst_kernel, worst_naive);
  EXPECT_LT(worst_kernel, 1e-12);
  EXPECT_GT(worst_naive, 1e-6);
}
