// Tests of the stress resultants (kernels/resultants.hpp): the membrane force against the
// membrane energy's own nodal forces (exact for any deformation of a triangle, which is always
// uniform), uniform tension, the moment on constant-curvature patches (regular and jittered
// meshes, all bending models' curvatures), the sign convention, the hinge-angle form of the
// curvature, the linearized second fundamental form, rigid rotations, face stresses, von Mises.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "kernel_reference.hpp"
#include "midedge_reference.hpp"
#include "thinshell/kernels/hinge_angle.hpp"
#include "thinshell/kernels/midedge.hpp"
#include "thinshell/kernels/resultants.hpp"

using namespace tk;
using thinshell::kernels::curvature_change;
using thinshell::kernels::EdgeKind;
using thinshell::kernels::Kinematics;
using thinshell::kernels::membrane_linear;
using thinshell::kernels::membrane_rest;
using thinshell::kernels::membrane_stvk;
using thinshell::kernels::MembraneRest;
using thinshell::kernels::midedge_rest;
using thinshell::kernels::midedge_second_form;
using thinshell::kernels::midedge_second_form_linearized;
using thinshell::kernels::morley_second_form;
using thinshell::kernels::Resultants;
using thinshell::kernels::triangle_resultants;
using thinshell::kernels::Vec18;
using thinshell::kernels::von_mises;

namespace {

const Kinds kInterior = {EdgeKind::Interior, EdgeKind::Interior, EdgeKind::Interior};

double rel(const Mat3 &a, const Mat3 &b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}

// A random triangle in 3D (generic shape, random rotation, scale L) and a random displacement of
// relative size mag after a finite rotation Q (mag large: a large strain).
struct Tri {
  Vec9 X, u;
  double L;
};
Tri random_triangle(std::mt19937_64 &rng, double mag, bool rotate) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto u = [&](double a, double b) { return a + (b - a) * U(rng); };
  Tri t;
  t.L = std::pow(10.0, u(-3, 3));
  const Mat3 R = random_rotation(rng), Q = rotate ? random_rotation(rng) : Mat3::Identity();
  const Vec3 P[3] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(u(-0.5, 1.5), u(0.2, 1.5), 0)};
  for (int i = 0; i < 3; ++i) {
    const Vec3 X = t.L * (R * P[i] + Vec3(u(-1, 1), u(-1, 1), u(-1, 1)));
    t.X.segment<3>(3 * i) = X;
    t.u.segment<3>(3 * i) =
        (Q - Mat3::Identity()) * X + t.L * mag * Vec3(u(-1, 1), u(-1, 1), u(-1, 1));
  }
  return t;
}

Mat3 embed(const Eigen::Matrix2d &A) {
  Mat3 B = Mat3::Zero();
  B.topLeftCorner<2, 2>() = A;
  return B;
}

// The Kirchhoff plate moment of the curvature change K = -H (w = p^T H p / 2 along n = +z).
Mat3 plate_moment(const Eigen::Matrix2d &H, double E, double nu, double t) {
  const double D = E * t * t * t / (12 * (1 - nu * nu));
  return embed(-D * ((1 - nu) * H + nu * H.trace() * Eigen::Matrix2d::Identity()));
}

} // namespace

// Every deformation of one triangle is uniform, so the membrane force N must give the nodal
// forces of the membrane energy (whose gradient the membrane tests check against finite
// differences): grad_a W = (1/2) N (n x e_a), n the deformed unit normal and e_a the deformed
// edge opposite vertex a, counter-clockwise (the traction N nu over the two half edges at a).
// This checks the Cauchy measure (force per deformed length) at finite strain and rotation.
TEST(Resultants, MembraneForceGivesTheEnergysNodalForces) {
  std::mt19937_64 rng(1201);
  double worst[2] = {0, 0};
  for (int rep = 0; rep < 400; ++rep) {
    const bool linear = rep % 2;
    const Tri c = random_triangle(rng, linear ? 1e-3 : 0.3, !linear);
    const double E = std::pow(10.0, 5 + 6 * (rep % 7) / 7.0), nu = 0.45 * (rep % 5) / 4.0,
                 t = 1e-2 * c.L;
    const MembraneRest r = membrane_rest(c.X);
    Vec9 g;
    if (linear)
      membrane_linear(r, c.u, E, nu, t, &g, nullptr);
    else
      membrane_stvk(r, c.u, E, nu, t, &g, nullptr);
    const Resultants res =
        triangle_resultants(r, c.u, Eigen::Matrix2d::Zero(), E, nu, t,
                            linear ? Kinematics::Linear : Kinematics::Finite, true);
    const Vec9 x = linear ? c.X : Vec9(c.X + c.u);
    const Vec3 n = (x.segment<3>(3) - x.segment<3>(0)).cross(x.segment<3>(6) - x.segment<3>(0));
    double err = 0, scale = 0;
    for (int a = 0; a < 3; ++a) {
      const Vec3 e = x.segment<3>(3 * ((a + 2) % 3)) - x.segment<3>(3 * ((a + 1) % 3));
      const Vec3 f = 0.5 * res.N * n.normalized().cross(e);
      err = std::max(err, (f - g.segment<3>(3 * a)).cwiseAbs().maxCoeff());
      scale = std::max(scale, g.segment<3>(3 * a).cwiseAbs().maxCoeff());
    }
    worst[linear] = std::max(worst[linear], err / scale);
    // Tangent to the deformed surface, and symmetric.
    EXPECT_LT((res.N * n.normalized()).norm(), 1e-12 * res.N.norm());
    EXPECT_EQ(res.N, res.N.transpose()); // exactly
    EXPECT_EQ(res.top, res.top.transpose());
  }
  std::printf("  grad W = N (n x e)/2: StVK (strain ~0.3, rotated) %.2e, linear %.2e\n", worst[0],
              worst[1]);
  EXPECT_LT(worst[0], 1e-12);
  EXPECT_LT(worst[1], 1e-12);
}

// Uniform uniaxial and biaxial tension of a plate in its plane, in closed form: small strain
// N = t E/(1-nu^2) [eps_x + nu eps_y, ...]; StVK with stretches l1, l2 along the axes:
// N_11 = t l1 S_11 / l2 (the second Piola-Kirchhoff force per rest length, pushed to the deformed
// width), S = E/(1-nu^2) [G11 + nu G22, ...], G_ii = (l_i^2 - 1)/2.
TEST(Resultants, UniformTensionExact) {
  const double E = 2.1e5, nu = 0.3, t = 0.02, C = E / (1 - nu * nu);
  const Vec3 P[3] = {Vec3(0.1, 0.2, 0), Vec3(1.3, 0.1, 0), Vec3(0.4, 1.1, 0)};
  const double l1 = 1.05, l2 = 0.97;
  Vec9 X, u;
  for (int i = 0; i < 3; ++i) {
    X.segment<3>(3 * i) = P[i];
    u.segment<3>(3 * i) = Vec3((l1 - 1) * P[i].x(), (l2 - 1) * P[i].y(), 0);
  }
  const MembraneRest r = membrane_rest(X);
  const Eigen::Matrix2d Z = Eigen::Matrix2d::Zero();
  // Small strain.
  const double ex = l1 - 1, ey = l2 - 1;
  const Mat3 Nlin = triangle_resultants(r, u, Z, E, nu, t, Kinematics::Linear, true).N;
  Mat3 want = Mat3::Zero();
  want(0, 0) = t * C * (ex + nu * ey);
  want(1, 1) = t * C * (ey + nu * ex);
  EXPECT_LT(rel(Nlin, want), 1e-13) << Nlin;
  // The small-strain membrane carries t S per rest length; F = diag(l1, l2) has no rotation.
  EXPECT_LT(rel(triangle_resultants(r, u, Z, E, nu, t, Kinematics::SmallStrain, true).N, want),
            1e-13);
  // Turned with the triangle: rotate the stretched state by Q.
  {
    std::mt19937_64 rng(1202);
    const Mat3 Q = random_rotation(rng);
    Vec9 uq;
    for (int i = 0; i < 3; ++i)
      uq.segment<3>(3 * i) = Q * (X.segment<3>(3 * i) + u.segment<3>(3 * i)) - X.segment<3>(3 * i);
    // The small strain of a rotated state is not the same strain (the model is not rotation
    // invariant), so compare only the direction: N is tangent to the rotated plane.
    const Mat3 Nq = triangle_resultants(r, uq, Z, E, nu, t, Kinematics::SmallStrain, true).N;
    EXPECT_LT((Nq * (Q * Vec3(0, 0, 1))).norm(), 1e-12 * Nq.norm());
  }
  // StVK.
  const double G1 = 0.5 * (l1 * l1 - 1), G2 = 0.5 * (l2 * l2 - 1);
  const double S1 = C * (G1 + nu * G2), S2 = C * (G2 + nu * G1);
  want.setZero();
  want(0, 0) = t * l1 * S1 / l2;
  want(1, 1) = t * l2 * S2 / l1;
  const Resultants res = triangle_resultants(r, u, Z, E, nu, t, Kinematics::Finite, true);
  EXPECT_LT(rel(res.N, want), 1e-13) << res.N;
  // No bending: the faces carry N / t, and no moment.
  EXPECT_EQ(res.M.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(rel(res.top, want / t), 1e-13);
  EXPECT_LT(rel(res.bottom, want / t), 1e-13);
  // Without a membrane energy there is no membrane force.
  EXPECT_EQ(triangle_resultants(r, u, Z, E, nu, t, Kinematics::Finite, false).N.norm(), 0.0);
}

// A rigid rotation of the deformed triangle rotates N and M (objectivity of the push-forward).
TEST(Resultants, RigidRotationRotatesTheTensors) {
  std::mt19937_64 rng(1203);
  for (int rep = 0; rep < 50; ++rep) {
    const Tri c = random_triangle(rng, 0.2, true);
    const MembraneRest r = membrane_rest(c.X);
    Eigen::Matrix2d db;
    db << 0.3, 0.1, 0.1, -0.2;
    db /= c.L;
    const Mat3 Q = random_rotation(rng);
    Vec9 u2;
    for (int i = 0; i < 3; ++i) {
      const Vec3 x = c.X.segment<3>(3 * i) + c.u.segment<3>(3 * i);
      u2.segment<3>(3 * i) = Q * x - c.X.segment<3>(3 * i);
    }
    const Resultants a =
        triangle_resultants(r, c.u, db, 1e6, 0.3, 0.01 * c.L, Kinematics::Finite, true);
    const Resultants b =
        triangle_resultants(r, u2, db, 1e6, 0.3, 0.01 * c.L, Kinematics::Finite, true);
    EXPECT_LT(rel(b.N, Q * a.N * Q.transpose()), 1e-12);
    EXPECT_LT(rel(b.M, Q * a.M * Q.transpose()), 1e-12);
    EXPECT_NEAR(b.von_mises_top, a.von_mises_top, 1e-12 * a.von_mises_top);
  }
}

// Constant curvature on the regular patch (point-symmetric flaps): the averaged mid-edge b
// (midedge model, and the hinge model's curvature) gives K = -H, so the moment is the Kirchhoff
// plate's D [(1 - nu) K + nu tr(K) I], to O(s |H|) (the patch test of midedge_test.cpp), in any
// rotation of the triangle and for any constant H (bending, twist, saddle).
TEST(Resultants, ConstantCurvatureMomentOnRegularPatch) {
  std::mt19937_64 rng(1204);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double E = 1e7, nu = 0.3, t = 0.01;
  double worst[3] = {0, 0, 0};
  const double ss[3] = {1e-1, 1e-2, 1e-3};
  for (int rep = 0; rep < 40; ++rep) {
    Eigen::Matrix2d H;
    H << U(rng), U(rng), 0, U(rng);
    H(1, 0) = H(0, 1);
    H *= 1e-2;
    const double psi = M_PI * U(rng);
    for (int is = 0; is < 3; ++is) {
      const Vec18 X = regular_patch(ss[is], psi, Eigen::Matrix2d::Zero()),
                  x = regular_patch(ss[is], psi, H);
      const Eigen::Matrix2d db =
          midedge_second_form(x, kInterior) - midedge_rest(X, kInterior).b_rest;
      const MembraneRest r = membrane_rest(X.head<9>());
      const Vec9 u = x.head<9>() - X.head<9>();
      const Mat3 want = plate_moment(H, E, nu, t);
      for (Kinematics kin : {Kinematics::Finite, Kinematics::Linear}) {
        const Resultants res = triangle_resultants(r, u, db, E, nu, t, kin, true);
        worst[is] = std::max(worst[is], rel(res.M, want));
      }
    }
  }
  std::printf("  constant curvature, regular patch: |M - M_plate| / |M_plate| s = 1e-1: %.2e, "
              "1e-2: %.2e, 1e-3: %.2e\n",
              worst[0], worst[1], worst[2]);
  // Measured 4.3e-4, 4.3e-5, 4.3e-6: first order in s |H| (here |H| ~ 1e-2).
  EXPECT_LT(worst[0], 2e-3);
  EXPECT_LT(worst[1], 2e-4);
  EXPECT_LT(worst[2], 2e-5);
}

// The sign convention: a plate (n = +z) pushed up in the middle, w = -k (x^2 + y^2) / 2 near the
// top of the bulge (what a pressure along +n does to a supported plate), has positive moments
// (Timoshenko's sagging-positive sign for a load along n), its top face (the one n points to,
// the convex side) in tension and its bottom face in compression, equally (no membrane force).
TEST(Resultants, SignConventionTopFaceInTensionUnderLoadAlongNormal) {
  const double E = 1e7, nu = 0.3, t = 0.01, k = 1e-3;
  const Eigen::Matrix2d H = -k * Eigen::Matrix2d::Identity();
  const Vec18 X = regular_patch(0.01, 0.4, Eigen::Matrix2d::Zero()),
              x = regular_patch(0.01, 0.4, H);
  const Eigen::Matrix2d db = midedge_second_form(x, kInterior) - midedge_rest(X, kInterior).b_rest;
  const Resultants res = triangle_resultants(membrane_rest(X.head<9>()), x.head<9>() - X.head<9>(),
                                             db, E, nu, t, Kinematics::Linear, true);
  const double D = E * t * t * t / (12 * (1 - nu * nu));
  EXPECT_NEAR(res.M(0, 0), D * (1 + nu) * k, 1e-3 * D * k);
  EXPECT_NEAR(res.M(1, 1), D * (1 + nu) * k, 1e-3 * D * k);
  EXPECT_GT(res.top(0, 0), 0.0);
  EXPECT_LT(res.bottom(0, 0), 0.0);
  EXPECT_LT(rel(res.top, -res.bottom), 1e-14);
  EXPECT_LT(rel(res.top, 6.0 / (t * t) * res.M), 1e-14);
  EXPECT_NEAR(res.von_mises_top, res.von_mises_bottom, 1e-14 * res.von_mises_top);
}

// The curvature of K = Dm^-T db Dm^-1 from the averaged mid-edge b is the triangle curvature
// gathered from its three hinge angles, (1/A) sum_e (theta_e - theta_rest_e)/2 |e| n_e n_e^T
// (n_e the in-plane unit normal of edge e), to first order in the angles: on random stencils,
// flat or folded at rest, with small changes of the fold angles.
TEST(Resultants, MidedgeCurvatureIsTheHingeAngleFormula) {
  std::mt19937_64 rng(1205);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst[2] = {0, 0};
  for (int rep = 0; rep < 200; ++rep) {
    const double amp = rep % 2 ? 0.2 : 0.0; // rest fold angles up to amp
    // Flat triangle, flaps folded by rest angles ~0.2, then every flap turned by ~1e-5 more.
    Vec18 X;
    X.head<9>() << 0, 0, 0, 1 + 0.2 * U(rng), 0.1 * U(rng), 0, 0.3 * U(rng), 0.9 + 0.2 * U(rng), 0;
    Vec18 x = X;
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = X.segment<3>(3 * ((i + 1) % 3)), b = X.segment<3>(3 * ((i + 2) % 3));
      const Vec3 q = X.segment<3>(3 * i), ax = (b - a).normalized();
      const Vec3 mid = 0.5 * (a + b);
      Vec3 w = Vec3(0, 0, 1).cross(ax);
      if (w.dot(q - mid) > 0) w = -w;
      const double rest = amp * U(rng), d = 1e-5 * U(rng);
      const Vec3 off = (0.3 * U(rng)) * (b - a);
      X.segment<3>(9 + 3 * i) = mid + off + Eigen::AngleAxisd(rest, ax) * w;
      x.segment<3>(9 + 3 * i) = mid + off + Eigen::AngleAxisd(rest + d, ax) * w;
    }
    const MembraneRest r = membrane_rest(X.head<9>());
    const Eigen::Matrix2d db =
        midedge_second_form(x, kInterior) - midedge_rest(X, kInterior).b_rest;
    const Eigen::Matrix2d K = curvature_change(r, db);
    Eigen::Matrix2d Kh = Eigen::Matrix2d::Zero();
    for (int i = 0; i < 3; ++i) {
      auto hinge = [&](const Vec18 &s) {
        Vec12 h;
        h << s.segment<3>(3 * i), s.segment<3>(3 * ((i + 1) % 3)), s.segment<3>(3 * ((i + 2) % 3)),
            s.segment<3>(9 + 3 * i);
        return thinshell::kernels::hinge_angle(h, nullptr, nullptr);
      };
      const Vec3 e = X.segment<3>(3 * ((i + 2) % 3)) - X.segment<3>(3 * ((i + 1) % 3));
      const Eigen::Vector2d e2 = r.frame.transpose() * e;
      const Eigen::Vector2d ne = Eigen::Vector2d(e2.y(), -e2.x()).normalized();
      Kh += (hinge(x) - hinge(X)) / 2 * e.norm() * ne * ne.transpose();
    }
    Kh /= r.area;
    worst[rep % 2] =
        std::max(worst[rep % 2], (K - Kh).cwiseAbs().maxCoeff() / Kh.cwiseAbs().maxCoeff());
  }
  std::printf("  averaged mid-edge K vs (1/A) sum dtheta/2 |e| n n^T: flat rest %.2e, rest folds "
              "up to 0.2: %.2e\n",
              worst[0], worst[1]);
  // Flat at rest: second order in the angle changes (1e-5). Folded at rest: the factor
  // cos(theta_rest / 2) of d sin(theta / 2), 1 - cos(0.1) = 5e-3 per edge.
  EXPECT_LT(worst[0], 1e-8);
  EXPECT_LT(worst[1], 2e-2);
}

// The linearized b (small-deflection theory) is the derivative of b at the rest stencil: both
// models, all edge kinds, curved rest stencils.
TEST(Resultants, LinearizedSecondFormIsTheDerivative) {
  std::mt19937_64 rng(1206);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const EdgeKind kk[3] = {EdgeKind::Interior, EdgeKind::Free, EdgeKind::Fixed};
  double worst = 0;
  for (int rep = 0; rep < 200; ++rep) {
    const Kinds kinds = {kk[rep % 3], kk[(rep / 3) % 3], kk[(rep / 9) % 3]};
    Vec18 X = regular_patch(1.0, U(rng), Eigen::Matrix2d::Zero());
    for (int i = 9; i < 18; ++i)
      X[i] += 0.2 * U(rng); // folded flaps
    Vec18 dx;
    for (int i = 0; i < 18; ++i)
      dx[i] = U(rng);
    for (int i = 0; i < 3; ++i)
      if (kinds[i] == EdgeKind::Fixed) dx.segment<3>(9 + 3 * i).setZero();
    const Eigen::Vector3d phi(U(rng), U(rng), U(rng));
    const std::array<double, 3> s = {1.0, -1.0, 1.0};
    for (bool with_phi : {false, true}) {
      const Eigen::Matrix2d lin = midedge_second_form_linearized(X, dx, phi, s, kinds, with_phi);
      const double h = 1e-6;
      auto b = [&](double e) {
        const Vec18 y = X + e * dx;
        return with_phi ? morley_second_form(y, e * phi, s, kinds) : midedge_second_form(y, kinds);
      };
      const Eigen::Matrix2d fd = (b(h) - b(-h)) / (2 * h);
      worst = std::max(worst,
                       (lin - fd).cwiseAbs().maxCoeff() / std::max(fd.cwiseAbs().maxCoeff(), 1e-3));
    }
  }
  std::printf("  linearized b vs central differences: %.2e\n", worst);
  EXPECT_LT(worst, 1e-8);
}

TEST(Resultants, VonMisesOfPlaneStressStates) {
  Mat3 s = Mat3::Zero();
  s(0, 0) = 3.0; // uniaxial
  EXPECT_DOUBLE_EQ(von_mises(s), 3.0);
  s(1, 1) = 3.0; // equibiaxial
  EXPECT_NEAR(von_mises(s), 3.0, 1e-14);
  s.setZero();
  s(0, 1) = s(1, 0) = 2.0; // pure shear
  EXPECT_NEAR(von_mises(s), 2.0 * std::sqrt(3.0), 1e-14);
  s.setZero();
  s(0, 0) = 2.0;
  s(1, 1) = -1.0;
  s(0, 1) = s(1, 0) = 0.5; // sqrt(s11^2 + s22^2 - s11 s22 + 3 s12^2)
  const double want = std::sqrt(4.0 + 1.0 + 2.0 + 0.75);
  EXPECT_NEAR(von_mises(s), want, 1e-14);
  std::mt19937_64 rng(1207); // the same in any frame
  const Mat3 Q = random_rotation(rng);
  EXPECT_NEAR(von_mises(Q * s * Q.transpose()), want, 1e-13);
}
