// Tests of the section kernels: classical lamination theory (laminate.hpp) against closed forms,
// the section membrane (membrane.hpp, membrane_section) and the section bending (midedge.hpp,
// midedge_bending_section) against the isotropic kernels where they coincide and against finite
// differences of their own energy everywhere (anisotropic, coupled, thermal, Joint edges).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "thinshell/kernels/laminate.hpp"
#include "thinshell/kernels/membrane.hpp"
#include "thinshell/kernels/midedge_section.hpp"

using namespace thinshell::kernels;

namespace {

double rel(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}
template <class M> double rel_norm(const M &a, const M &b) {
  return (a - b).norm() / std::max({a.norm(), b.norm(), 1e-300});
}

Mat3 iso_Q(double E, double nu) {
  Mat3 Q;
  Q << E / (1 - nu * nu), nu * E / (1 - nu * nu), 0, nu * E / (1 - nu * nu), E / (1 - nu * nu), 0,
      0, 0, E / (2 * (1 + nu));
  return Q;
}

PlyMaterial carbon() {
  PlyMaterial m;
  m.E1 = 140e9;
  m.E2 = 10e9;
  m.G12 = 5e9;
  m.nu12 = 0.3;
  m.alpha1 = -0.5e-6;
  m.alpha2 = 30e-6;
  return m;
}

TEST(Laminate, IsotropicLayer) {
  const double E = 2e11, nu = 0.3, t = 0.01, alpha = 1.2e-5;
  const SectionStiffness s = laminate_stiffness({{PlyMaterial::isotropic(E, nu, alpha), t, 0.3}});
  EXPECT_LT(rel_norm(s.A, Mat3(t * iso_Q(E, nu))), 1e-14);
  EXPECT_LT(s.B.norm(), 1e-14 * s.A.norm() * t);
  EXPECT_LT(rel_norm(s.D, Mat3(t * t * t / 12 * iso_Q(E, nu))), 1e-14);
  EXPECT_FALSE(s.coupled());
  // N_T = E alpha t / (1 - nu) per unit dT; the gradient's moment E alpha t^2 / (12 (1 - nu)).
  EXPECT_LT(rel(s.NT0[0], E * alpha * t / (1 - nu)), 1e-14);
  EXPECT_LT(rel(s.NT0[1], E * alpha * t / (1 - nu)), 1e-14);
  EXPECT_LT(std::abs(s.NT0[2]), 1e-6);
  EXPECT_LT(rel(s.MTg[0], E * alpha * t * t / (12 * (1 - nu))), 1e-14);
  EXPECT_LT(std::abs(s.MT0[0]), 1e-12 * std::abs(s.MTg[0]));
  EXPECT_LT(std::abs(s.NTg[0]), 1e-12 * std::abs(s.NT0[0]));
}

TEST(Laminate, RotatedStiffnessClosedForm) {
  const Mat3 Q = ply_stiffness(carbon());
  for (double deg : {0.0, 15.0, 30.0, 45.0, 60.0, 90.0, -37.0}) {
    const double th = deg * M_PI / 180, c = std::cos(th), s = std::sin(th);
    const Mat3 Qb = rotate_stiffness(Q, th);
    // Jones, Mechanics of Composite Materials, eq. 2.85.
    const double Q11 = Q(0, 0), Q22 = Q(1, 1), Q12 = Q(0, 1), Q66 = Q(2, 2);
    EXPECT_LT(rel(Qb(0, 0),
                  Q11 * c * c * c * c + 2 * (Q12 + 2 * Q66) * s * s * c * c + Q22 * s * s * s * s),
              1e-13);
    EXPECT_LT(rel(Qb(0, 1),
                  (Q11 + Q22 - 4 * Q66) * s * s * c * c + Q12 * (s * s * s * s + c * c * c * c)),
              1e-13);
    const double Q16 =
        (Q11 - Q12 - 2 * Q66) * s * c * c * c + (Q12 - Q22 + 2 * Q66) * s * s * s * c;
    EXPECT_LT(std::abs(Qb(0, 2) - Q16), 1e-13 * Q11);
    EXPECT_LT(rel_norm(rotate_stiffness(Qb, -th), Q), 1e-13);
    EXPECT_LT(rel_norm(Qb, Mat3(Qb.transpose())), 1e-14);
  }
}

TEST(Laminate, CrossPlyCoupling) {
  // [0/90], each ply t/2: B = (Q(90) - Q(0)) t^2 / 8, D = Q-average t^3 / 12.
  const double t = 2e-3;
  const SectionStiffness s =
      laminate_stiffness({{carbon(), t / 2, 0}, {carbon(), t / 2, M_PI / 2}});
  const Mat3 Q0 = ply_stiffness(carbon()), Q90 = rotate_stiffness(Q0, M_PI / 2);
  EXPECT_LT(rel_norm(s.B, Mat3((Q90 - Q0) * t * t / 8)), 1e-12);
  EXPECT_LT(rel_norm(s.A, Mat3((Q0 + Q90) * t / 2)), 1e-13);
  EXPECT_LT(rel_norm(s.D, Mat3((Q0 + Q90) * t * t * t / 24)), 1e-12);
  EXPECT_TRUE(s.coupled());
  // Symmetric [0/90/0]: no coupling; D11 = Q11 (t^3/12) (1 - 1/27) + Q22 t^3 / 12 / 27.
  const SectionStiffness c =
      laminate_stiffness({{carbon(), t / 3, 0}, {carbon(), t / 3, M_PI / 2}, {carbon(), t / 3, 0}});
  EXPECT_FALSE(c.coupled());
  EXPECT_LT(rel(c.D(0, 0), Q0(0, 0) * t * t * t / 12 * 26 / 27 + Q0(1, 1) * t * t * t / 12 / 27),
            1e-12);
}

TEST(Laminate, FailureIndex) {
  PlyMaterial m = carbon();
  m.Xt = 1500e6;
  m.Xc = 1200e6;
  m.Yt = 50e6;
  m.Yc = 250e6;
  m.S = 70e6;
  EXPECT_NEAR(failure_index(m, Vec3(750e6, 0, 0)), 0.5, 1e-14);
  EXPECT_NEAR(failure_index(m, Vec3(0, -125e6, 0)), 0.5, 1e-14);
  EXPECT_NEAR(failure_index(m, Vec3(0, 10e6, -35e6)), 0.5, 1e-14);
  m.f12 = -0.5;
  // Tsai-Wu on a uniaxial stress at the tensile strength: exactly 1.
  EXPECT_NEAR(failure_index(m, Vec3(m.Xt, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(failure_index(m, Vec3(-m.Xc, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(failure_index(m, Vec3(0, 0, m.S)), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(failure_index(carbon(), Vec3(1, 0, 0))));
}

// A random triangle (x0, x1, x2), not degenerate, scaled.
Vec9 random_triangle(std::mt19937 &g, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  Vec9 X;
  for (;;) {
    for (int i = 0; i < 9; ++i)
      X[i] = scale * u(g);
    const Vec3 a = X.segment<3>(3) - X.segment<3>(0), b = X.segment<3>(6) - X.segment<3>(0);
    if (a.cross(b).norm() > 0.2 * a.norm() * b.norm()) return X;
  }
}

Mat3 random_spd(std::mt19937 &g, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  Mat3 M;
  for (int i = 0; i < 9; ++i)
    M(i / 3, i % 3) = u(g);
  return scale * (M * M.transpose() + 0.5 * Mat3::Identity());
}

template <int N, class F>
Eigen::Matrix<double, N, 1> fd_gradient(F f, const Eigen::Matrix<double, N, 1> &x, double h) {
  Eigen::Matrix<double, N, 1> g;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> a = x, b = x;
    a[i] += h;
    b[i] -= h;
    g[i] = (f(a) - f(b)) / (2 * h);
  }
  return g;
}

TEST(SectionMembrane, IsotropicMatchesStVK) {
  std::mt19937 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec9 X = random_triangle(g, 1.0);
    const MembraneRest r = membrane_rest(X);
    Vec9 du;
    for (int i = 0; i < 9; ++i)
      du[i] = 0.2 * u(g);
    const double E = 3.0, nu = 0.25, t = 0.1;
    for (bool linear : {false, true}) {
      Vec9 g1, g2;
      Mat9 H1, H2;
      const double e1 = linear ? membrane_linear(r, du, E, nu, t, &g1, &H1)
                               : membrane_stvk(r, du, E, nu, t, &g1, &H1);
      const double e2 = membrane_section(r, du, t * iso_Q(E, nu), Vec3::Zero(), linear, &g2, &H2);
      EXPECT_LT(rel(e1, e2), 1e-12);
      EXPECT_LT(rel_norm(g1, g2), 1e-12);
      EXPECT_LT(rel_norm(H1, H2), 1e-12);
    }
  }
}

TEST(SectionMembrane, DerivativesAnisotropicPrestressed) {
  std::mt19937 g(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec9 X = random_triangle(g, 1.0);
    const MembraneRest r = membrane_rest(X);
    Vec9 du;
    for (int i = 0; i < 9; ++i)
      du[i] = 0.3 * u(g);
    const Mat3 A = random_spd(g, 2.0);
    const Vec3 N0(u(g), u(g), u(g));
    for (bool linear : {false, true}) {
      Vec9 gk;
      Mat9 Hk;
      membrane_section(r, du, A, N0, linear, &gk, &Hk);
      auto W = [&](const Vec9 &v) {
        return membrane_section(r, v, A, N0, linear, nullptr, nullptr);
      };
      EXPECT_LT(rel_norm(gk, fd_gradient<9>(W, du, 1e-6)), 1e-7);
      Mat9 Hfd;
      for (int i = 0; i < 9; ++i) {
        Vec9 a = du, b = du, ga, gb;
        a[i] += 1e-6;
        b[i] -= 1e-6;
        membrane_section(r, a, A, N0, linear, &ga, nullptr);
        membrane_section(r, b, A, N0, linear, &gb, nullptr);
        Hfd.col(i) = (ga - gb) / 2e-6;
      }
      EXPECT_LT(rel_norm(Hk, Hfd), 1e-7);
      EXPECT_LT(rel_norm(Hk, Mat9(Hk.transpose())), 1e-14);
    }
  }
  // Energy invariance: a rigid rotation leaves the (Green-Lagrange) energy as it was.
  const Vec9 X = random_triangle(g, 1.0);
  const MembraneRest r = membrane_rest(X);
  Vec9 du;
  for (int i = 0; i < 9; ++i)
    du[i] = 0.2 * u(g);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Vec9 rot;
  for (int a = 0; a < 3; ++a)
    rot.segment<3>(3 * a) = R * (X.segment<3>(3 * a) + du.segment<3>(3 * a)) - X.segment<3>(3 * a);
  const Mat3 A = random_spd(g, 1.0);
  EXPECT_LT(rel(membrane_section(r, du, A, Vec3(0.1, 0.2, 0.3), false, nullptr, nullptr),
                membrane_section(r, rot, A, Vec3(0.1, 0.2, 0.3), false, nullptr, nullptr)),
            1e-12);
}

// A triangle and its three flaps, generic, with edge kinds and the joint rest angles.
Vec18 random_stencil(std::mt19937 &g) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec9 T = random_triangle(g, 1.0);
  Vec18 x;
  x.head<9>() = T;
  const Vec3 n = (T.segment<3>(3) - T.segment<3>(0)).cross(T.segment<3>(6) - T.segment<3>(0));
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = T.segment<3>(3 * ((i + 1) % 3)), b = T.segment<3>(3 * ((i + 2) % 3));
    const Vec3 q = T.segment<3>(3 * i);
    x.segment<3>(9 + 3 * i) =
        a + b - q + 0.3 * u(g) * n.normalized() + 0.1 * Vec3(u(g), u(g), u(g));
  }
  return x;
}

TEST(SectionBending, IsotropicMatchesKernels) {
  std::mt19937 g(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const double E = 2.0, nu = 0.3, t = 0.05;
  const Mat3 D = t * t * t / 12 * iso_Q(E, nu);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec18 X = random_stencil(g);
    Vec18 x = X;
    for (int i = 0; i < 18; ++i)
      x[i] += 0.05 * u(g);
    const std::array<EdgeKind, 3> kinds = {EdgeKind::Interior,
                                           trial % 2 ? EdgeKind::Free : EdgeKind::Interior,
                                           trial % 3 ? EdgeKind::Fixed : EdgeKind::Interior};
    const MidedgeRest r = midedge_rest(X, kinds);
    const MembraneRest frame = membrane_rest(X.head<9>());
    BendingSection sec;
    sec.D = D;
    const Eigen::Vector3d phi(0.1 * u(g), 0.1 * u(g), 0.1 * u(g));
    const std::array<double, 3> s = {1, -1, 1};
    Vec21 g1, g2;
    Mat21 H1, H2;
    Vec9 f1, f2;
    const double e1 = morley_bending(x, phi, s, r, kinds, E, nu, t, &g1, &H1, &f1);
    const double e2 =
        midedge_bending_section<21>(x, phi, s, r, frame, Vec9::Zero(), kinds, sec, &g2, &H2, &f2);
    EXPECT_LT(rel(e1, e2), 1e-11);
    EXPECT_LT(rel_norm(g1, g2), 1e-11);
    EXPECT_LT(rel_norm(H1, H2), 1e-11);
    EXPECT_LT((f1 - f2).norm(), 1e-11 * std::max(1.0, f1.norm()));
    Vec18 g3, g4;
    Mat18 H3, H4;
    const double e3 = midedge_bending(x, r, kinds, E, nu, t, &g3, &H3);
    const double e4 =
        midedge_bending_section<18>(x, phi, s, r, frame, Vec9::Zero(), kinds, sec, &g4, &H4);
    EXPECT_LT(rel(e3, e4), 1e-11);
    EXPECT_LT(rel_norm(g3, g4), 1e-11);
    EXPECT_LT(rel_norm(H3, H4), 1e-11);
  }
}

// The section bending's gradient and Hessian against central differences of its own energy and
// gradient, with an anisotropic D, a coupling B, a thermal moment, Joint edges.
TEST(SectionBending, DerivativesCoupledThermalJoint) {
  std::mt19937 g(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec18 X = random_stencil(g);
    const std::array<EdgeKind, 3> kinds = {trial % 4 == 0 ? EdgeKind::Joint : EdgeKind::Interior,
                                           trial % 2 ? EdgeKind::Free : EdgeKind::Joint,
                                           trial % 3 ? EdgeKind::Fixed : EdgeKind::Interior};
    const MidedgeRest r = midedge_rest(X, kinds);
    const MembraneRest frame = membrane_rest(X.head<9>());
    BendingSection sec;
    sec.D = random_spd(g, 1e-3);
    Mat3 B;
    for (int i = 0; i < 9; ++i)
      B(i / 3, i % 3) = 1e-3 * u(g);
    sec.B = B;
    sec.M0 = Vec3(1e-3 * u(g), 1e-3 * u(g), 1e-3 * u(g));
    sec.coupled = true;
    sec.linear_strain = trial % 5 == 0;
    const std::array<double, 3> s = {1, -1, trial % 2 ? 1.0 : -1.0};
    Vec21 y;
    for (int i = 0; i < 18; ++i)
      y[i] = X[i] + 0.05 * u(g);
    for (int i = 0; i < 3; ++i)
      y[18 + i] = 0.2 * u(g);
    auto split = [&](const Vec21 &v, Vec18 &x, Eigen::Vector3d &phi, Vec9 &u9) {
      x = v.head<18>();
      phi = v.tail<3>();
      u9 = x.head<9>() - X.head<9>();
    };
    auto W = [&](const Vec21 &v) {
      Vec18 x;
      Eigen::Vector3d phi;
      Vec9 u9;
      split(v, x, phi, u9);
      return midedge_bending_section<21>(x, phi, s, r, frame, u9, kinds, sec, nullptr, nullptr);
    };
    auto G = [&](const Vec21 &v) {
      Vec18 x;
      Eigen::Vector3d phi;
      Vec9 u9;
      split(v, x, phi, u9);
      Vec21 gg;
      midedge_bending_section<21>(x, phi, s, r, frame, u9, kinds, sec, &gg, nullptr);
      return gg;
    };
    Vec18 x;
    Eigen::Vector3d phi;
    Vec9 u9;
    split(y, x, phi, u9);
    Vec21 gk;
    Mat21 Hk;
    midedge_bending_section<21>(x, phi, s, r, frame, u9, kinds, sec, &gk, &Hk);
    // The kernel drops the flaps of Free and Fixed edges and the angles of Fixed edges.
    Vec21 mask = Vec21::Ones();
    for (int i = 0; i < 3; ++i) {
      if (kinds[i] == EdgeKind::Free || kinds[i] == EdgeKind::Fixed)
        mask.segment<3>(9 + 3 * i).setZero();
      if (kinds[i] == EdgeKind::Fixed) mask[18 + i] = 0;
    }
    const Vec21 gfd = fd_gradient<21>(W, y, 1e-6).cwiseProduct(mask);
    EXPECT_LT(rel_norm(gk, gfd), 2e-6) << "trial " << trial;
    Mat21 Hfd;
    for (int i = 0; i < 21; ++i) {
      Vec21 a = y, b = y;
      a[i] += 1e-6;
      b[i] -= 1e-6;
      Hfd.col(i) = ((G(a) - G(b)) / 2e-6) * mask[i];
    }
    EXPECT_LT(rel_norm(Hk, Hfd), 2e-6) << "trial " << trial;
    EXPECT_LT(rel_norm(Hk, Mat21(Hk.transpose())), 1e-13);
  }
}

// A Joint edge at rest has II = 0 (its director is its triangle's normal there), and a rigid
// rotation of the whole stencil leaves the energy at zero.
TEST(SectionBending, JointAtRestAndRigid) {
  std::mt19937 g(13);
  const Vec18 X = random_stencil(g);
  const std::array<EdgeKind, 3> kinds = {EdgeKind::Joint, EdgeKind::Joint, EdgeKind::Free};
  const MidedgeRest r = midedge_rest(X, kinds);
  EXPECT_LT(r.b_rest.norm(), 1e-14);
  const std::array<double, 3> s = {1, 1, 1};
  EXPECT_LT(morley_bending(X, Eigen::Vector3d::Zero(), s, r, kinds, 1, 0.3, 0.1, nullptr, nullptr),
            1e-30);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.9, Vec3(0.3, -1, 2).normalized()).toRotationMatrix();
  Vec18 x;
  for (int a = 0; a < 6; ++a)
    x.segment<3>(3 * a) = R * X.segment<3>(3 * a);
  EXPECT_LT(morley_bending(x, Eigen::Vector3d::Zero(), s, r, kinds, 1, 0.3, 0.1, nullptr, nullptr),
            1e-24);
}

} // namespace
