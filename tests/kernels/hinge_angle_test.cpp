// Tests of the hinge angle kernel: theta, gradient, closed-form Hessian
// (docs/theory/hinge_angle.md; the test plan is its section "How it is verified").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include "quad_fd.hpp"
#include "thinshell/kernels/hinge_angle.hpp"

using namespace tk;
using thinshell::kernels::hinge_angle;
using thinshell::kernels::wrap_angle;

namespace {

constexpr int kStencilsGrad = 2000; // per category
constexpr int kStencilsHess = 1000; // per category
constexpr int kStencilsHess2 = 40;  // per category (second differences of theta: 288 evals each)

// Tolerances on max|A - B| / max|B| of the double closed form against quad references: the
// round-off floors of evaluating the closed form in double (measured: about 1e-15 on reasonable
// stencils, 5e-13 with skinny wings, whose long nearly parallel edges cancel in N), with
// 40-100x headroom. A formula error is O(1) relative (a wrong K0 transpose is an O(1/l0^2) term,
// which dominates the Hessian of a short hinge).
bool skinny(Category c) {
  return c == Category::SkinnyWings || c == Category::SkinnyFlat || c == Category::SkinnyFolded;
}
double grad_tol(Category c) {
  return skinny(c) ? 1e-11 : 5e-14;
}
double hess_tol(Category c) {
  return skinny(c) ? 2e-11 : 1e-13;
}

void report(const char *what, const std::map<Category, double> &worst) {
  for (const auto &[c, e] : worst)
    std::printf("  %-50s %-14s max rel err %.2e\n", what, name(c), e);
}

} // namespace

// Double closed-form gradient against central differences of the quad reference theta.
TEST(HingeAngle, GradientMatchesQuadFiniteDifferences) {
  std::mt19937_64 rng(1);
  std::map<Category, double> worst;
  for (Category c : kAllCategories) {
    for (int s = 0; s < kStencilsGrad; ++s) {
      const Hinge h = random_hinge(rng, c);
      Vec12 g;
      hinge_angle(h.x, &g, nullptr);
      const quad step = 1e-12 * feature_length(h.x);
      const Vec12 gfd = fd_grad<12>(ref_theta<quad>, to_quad<12>(h.x), step, true);
      const double e = rel_err(g, gfd);
      worst[c] = std::max(worst[c], e);
      ASSERT_LT(e, grad_tol(c)) << name(c) << " stencil " << s << " theta " << h.theta;
    }
  }
  report("grad vs quad FD(theta)", worst);
}

// The quad literal gradient (used as the Hessian reference below) against quad differences of
// quad theta: both in quad, so they agree far below double precision.
TEST(HingeAngle, QuadReferenceGradientMatchesQuadFiniteDifferences) {
  std::mt19937_64 rng(2);
  for (Category c : kAllCategories) {
    for (int s = 0; s < 100; ++s) {
      const Hinge h = random_hinge(rng, c);
      const QArr<12> xq = to_quad<12>(h.x);
      QArr<12> gq;
      ref_theta_grad<quad>(xq.data(), gq.data());
      Vec12 g;
      for (int i = 0; i < 12; ++i)
        g[i] = double(gq[i]);
      const Vec12 gfd = fd_grad<12>(ref_theta<quad>, xq, 1e-14 * feature_length(h.x), true);
      ASSERT_LT(rel_err(g, gfd), 1e-15) << name(c);
    }
  }
}

// Double closed-form Hessian against central differences of the quad reference gradient.
TEST(HingeAngle, HessianMatchesQuadFiniteDifferencesOfGradient) {
  std::mt19937_64 rng(3);
  std::map<Category, double> worst;
  for (Category c : kAllCategories) {
    for (int s = 0; s < kStencilsHess; ++s) {
      const Hinge h = random_hinge(rng, c);
      Vec12 g;
      Mat12 H;
      hinge_angle(h.x, &g, &H);
      const Mat12 Hfd =
          fd_jac<12, 12>(ref_theta_grad<quad>, to_quad<12>(h.x), 1e-12 * feature_length(h.x));
      const double e = rel_err(H, Hfd);
      worst[c] = std::max(worst[c], e);
      ASSERT_LT(e, hess_tol(c)) << name(c) << " stencil " << s << " theta " << h.theta;
    }
  }
  report("Hessian vs quad FD(grad)", worst);
}

// Second differences of theta alone (no gradient formula involved).
TEST(HingeAngle, HessianMatchesQuadSecondDifferencesOfTheta) {
  std::mt19937_64 rng(4);
  std::map<Category, double> worst;
  for (Category c : kAllCategories) {
    for (int s = 0; s < kStencilsHess2; ++s) {
      const Hinge h = random_hinge(rng, c);
      Mat12 H;
      hinge_angle(h.x, nullptr, &H);
      const Mat12 Hfd =
          fd_hess<12>(ref_theta<quad>, to_quad<12>(h.x), 1e-8 * feature_length(h.x), true);
      const double e = rel_err(H, Hfd);
      worst[c] = std::max(worst[c], e);
      ASSERT_LT(e, hess_tol(c)) << name(c) << " stencil " << s;
    }
  }
  report("Hessian vs quad second differences(theta)", worst);
}

// Independent forward-mode AD (Jet2) of the reference theta in double.
TEST(HingeAngle, MatchesAutoDiff) {
  std::mt19937_64 rng(5);
  std::map<Category, double> worst;
  // Reasonable stencils only: on skinny and short-hinge ones the reference formula itself (a
  // determinant of long nearly parallel edges) loses digits in double; those are covered by the
  // quad references above.
  for (Category c : {Category::Generic, Category::NearlyFlat, Category::NearlyFolded}) {
    for (int s = 0; s < 300; ++s) {
      const Hinge h = random_hinge(rng, c);
      std::array<Jet2<12>, 12> xj;
      for (int i = 0; i < 12; ++i)
        xj[i] = Jet2<12>::variable(h.x[i], i);
      const Jet2<12> t = ref_theta(xj.data());
      Vec12 g;
      Mat12 H;
      const double theta = hinge_angle(h.x, &g, &H);
      EXPECT_NEAR(theta, t.v, 1e-14 * M_PI);
      const double e = std::max(rel_err(g, t.g), rel_err(H, t.H));
      worst[c] = std::max(worst[c], e);
      ASSERT_LT(e, 1e-12) << name(c) << " stencil " << s;
    }
  }
  report("grad and Hessian vs AD", worst);
}

TEST(HingeAngle, HessianIsSymmetric) {
  std::mt19937_64 rng(6);
  for (Category c : kAllCategories)
    for (int s = 0; s < 500; ++s) {
      Mat12 H;
      hinge_angle(random_hinge(rng, c).x, nullptr, &H);
      ASSERT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-15 * H.cwiseAbs().maxCoeff());
    }
}

// theta(R x + t) = theta(x), grad -> R grad, Hess -> R Hess R^T; the gradient and each block row
// of the Hessian sum to zero; and the infinitesimal rotation identities g . (w x x) = 0 and
// H (w x x) = w x g (the derivative of the first).
TEST(HingeAngle, TranslationAndRotationInvariance) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nd;
  std::map<Category, double> worst;
  for (Category c : kAllCategories) {
    const double tol = hess_tol(c);
    for (int s = 0; s < 500; ++s) {
      const Hinge h = random_hinge(rng, c);
      Vec12 g, g2;
      Mat12 H, H2;
      const double th = hinge_angle(h.x, &g, &H);
      const Mat3 R = random_rotation(rng);
      const Vec3 t = h.scale * Vec3(nd(rng), nd(rng), nd(rng));
      Vec12 y;
      Mat12 RR = Mat12::Zero();
      for (int i = 0; i < 4; ++i) {
        y.segment<3>(3 * i) = R * h.x.segment<3>(3 * i) + t;
        RR.block<3, 3>(3 * i, 3 * i) = R;
      }
      const double th2 = hinge_angle(y, &g2, &H2);
      // y is rounded to double: a perturbation of eps |y| per coordinate, amplified by the
      // ratio of the coordinates to the smallest feature (skinny wings, short hinge).
      const double kappa =
          std::max(h.x.cwiseAbs().maxCoeff(), y.cwiseAbs().maxCoeff()) / feature_length(h.x);
      const double e0 = std::abs(wrap_angle(th2 - th)), e1 = rel_err(g2, RR * g),
                   e2 = rel_err(H2, RR * H * RR.transpose());
      worst[c] = std::max(worst[c], std::max(e0, std::max(e1, e2)) / kappa);
      ASSERT_LT(e0, 1e-13 * kappa) << name(c);
      ASSERT_LT(e1, 1e-13 * kappa) << name(c);
      ASSERT_LT(e2, 1e-13 * kappa) << name(c);

      const double gs = g.cwiseAbs().maxCoeff(), Hs = H.cwiseAbs().maxCoeff();
      Vec3 gsum = Vec3::Zero();
      for (int i = 0; i < 4; ++i)
        gsum += g.segment<3>(3 * i);
      ASSERT_LT(gsum.cwiseAbs().maxCoeff(), 1e-13 * gs);
      for (int i = 0; i < 4; ++i) {
        Mat3 row = Mat3::Zero();
        for (int j = 0; j < 4; ++j)
          row += H.block<3, 3>(3 * i, 3 * j);
        ASSERT_LT(row.cwiseAbs().maxCoeff(), 1e-12 * Hs) << name(c);
      }
      const Vec3 w = Vec3(nd(rng), nd(rng), nd(rng)).normalized();
      const Vec3 ctr =
          0.25 * (h.x.segment<3>(0) + h.x.segment<3>(3) + h.x.segment<3>(6) + h.x.segment<3>(9));
      Vec12 r, wg;
      for (int i = 0; i < 4; ++i) {
        r.segment<3>(3 * i) = w.cross(Vec3(h.x.segment<3>(3 * i) - ctr));
        wg.segment<3>(3 * i) = w.cross(Vec3(g.segment<3>(3 * i)));
      }
      ASSERT_LT(std::abs(g.dot(r)), 1e-12 * gs * r.cwiseAbs().maxCoeff());
      ASSERT_LT((H * r - wg).cwiseAbs().maxCoeff(), tol * Hs * r.cwiseAbs().maxCoeff());
    }
  }
  report("rotated/translated copy, error / kappa", worst);
}

TEST(HingeAngle, SignConventionAndFlat) {
  auto make = [](Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    Vec12 x;
    x << a, b, c, d;
    return x;
  };
  // Normals point to +z when flat; x3 below the plane of T: a mountain fold seen from +z.
  const Vec3 x0(-1, 0.3, 0), x1(0, 0, 0), x2(0, 1, 0);
  const double m = hinge_angle(make(x0, x1, x2, Vec3(0.5, 0.5, -0.5)), nullptr, nullptr);
  EXPECT_NEAR(m, M_PI / 4, 1e-15);
  const double v = hinge_angle(make(x0, x1, x2, Vec3(0.5, 0.5, 0.5)), nullptr, nullptr);
  EXPECT_NEAR(v, -M_PI / 4, 1e-15);
  // Exactly flat (in a coordinate plane): exactly zero. Exactly folded: +pi, not -pi.
  EXPECT_EQ(hinge_angle(make(x0, x1, x2, Vec3(0.7, 0.2, 0)), nullptr, nullptr), 0.0);
  EXPECT_EQ(hinge_angle(make(x0, x1, x2, Vec3(-0.7, 0.2, 0)), nullptr, nullptr), M_PI);

  std::mt19937_64 rng(8);
  for (Category c : kAllCategories)
    for (int s = 0; s < 500; ++s) {
      const Hinge h = random_hinge(rng, c);
      Vec12 g;
      Mat12 H;
      const double th = hinge_angle(h.x, nullptr, nullptr);
      ASSERT_GT(th, -M_PI);
      ASSERT_LE(th, M_PI);
      ASSERT_LT(std::abs(wrap_angle(th - h.theta)), 1e-9) << name(c) << " " << h.theta;
      // Outputs do not depend on which of them were asked for.
      ASSERT_EQ(hinge_angle(h.x, &g, &H), th);
      Vec12 g1;
      hinge_angle(h.x, &g1, nullptr);
      ASSERT_EQ(g1, g);
      if (std::abs(th) > 1e-6 && std::abs(th) < M_PI - 1e-6) {
        const Vec3 a = h.x.segment<3>(3) - h.x.segment<3>(0),
                   b = h.x.segment<3>(6) - h.x.segment<3>(0),
                   d = h.x.segment<3>(9) - h.x.segment<3>(0);
        ASSERT_EQ(th > 0, a.dot(b.cross(d)) < 0) << name(c);
      }
      // The swap x0 <-> x3, x1 <-> x2 leaves theta unchanged.
      Vec12 sw;
      sw << h.x.segment<3>(9), h.x.segment<3>(6), h.x.segment<3>(3), h.x.segment<3>(0);
      ASSERT_LT(std::abs(wrap_angle(hinge_angle(sw, nullptr, nullptr) - th)), 1e-12);
    }
}
