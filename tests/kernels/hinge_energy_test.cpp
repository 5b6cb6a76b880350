// Tests of the bending energies psi(theta) and of their chain rule onto the hinge stencil.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include "quad_fd.hpp"
#include "thinshell/kernels/hinge_energy.hpp"

using namespace tk;
using thinshell::kernels::hinge_bending;
using thinshell::kernels::hinge_psi;
using thinshell::kernels::HingeEnergy;
using thinshell::kernels::wrap_angle;

namespace {

constexpr HingeEnergy kKinds[] = {HingeEnergy::Shells, HingeEnergy::Willmore, HingeEnergy::Cloth};
const char *kind_name(HingeEnergy k) {
  return k == HingeEnergy::Shells ? "Shells" : k == HingeEnergy::Willmore ? "Willmore" : "Cloth";
}
bool skinny(Category c) {
  return c == Category::SkinnyWings || c == Category::SkinnyFlat || c == Category::SkinnyFolded;
}
// Round-off floors of the double closed form (see hinge_angle_test.cpp), with ~50x headroom.
double grad_tol(Category c) {
  return skinny(c) ? 1e-11 : 5e-14;
}
double hess_tol(Category c) {
  return skinny(c) ? 2e-11 : 1e-13;
}

// Scale of psi and its derivatives: the cloth form carries tan(theta_rest/2).
double psi_scale(double kw, double theta_rest) {
  return kw * (1.0 + 8.0 * std::abs(std::tan(0.5 * theta_rest)));
}

// A rest angle with |delta| < 2.5 and |theta_rest| < 2.5: away from the jump of Shells and Cloth
// at delta = +-pi, and from theta_rest = +-pi where the cloth form's tan(theta_rest/2) blows up
// (and its reference form a (cos(theta/2) - b theta) cancels).
double random_rest(std::mt19937_64 &rng, double theta) {
  std::uniform_real_distribution<double> U(-2.5, 2.5);
  for (;;) {
    const double tr = wrap_angle(theta - U(rng));
    if (std::abs(tr) < 2.5) return tr;
  }
}

} // namespace

TEST(HingePsi, WrapAngle) {
  EXPECT_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-15);
  EXPECT_NEAR(wrap_angle(2 * M_PI - 0.25), -0.25, 1e-15);
  EXPECT_NEAR(wrap_angle(-2 * M_PI + 0.25), 0.25, 1e-15);
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> U(-20.0, 20.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = U(rng), w = wrap_angle(a);
    ASSERT_GT(w, -M_PI);
    ASSERT_LE(w, M_PI);
    const double k = std::round((a - w) / (2 * M_PI));
    ASSERT_NEAR(a - w, 2 * M_PI * k, 1e-13);
  }
}

// psi against the quad reference forms (the paper's form for cloth), psi' against quad central
// differences of the reference psi, psi'' against quad second differences.
TEST(HingePsi, MatchesQuadReferenceAndDifferences) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (HingeEnergy k : kKinds)
    for (int i = 0; i < 5000; ++i) {
      const double tr = -2.5 + 5.0 * U(rng), kw = std::pow(10.0, -3.0 + 6.0 * U(rng));
      const double th = wrap_angle(tr + (M_PI - 1e-3) * (2.0 * U(rng) - 1.0));
      double p, dp, d2p;
      hinge_psi(k, th, tr, kw, &p, &dp, &d2p);
      auto f = [&](quad t) { return ref_psi<quad>(k, t, tr, kw); };
      const quad tq = th, h1 = 1e-12, h2 = 1e-7;
      const double fd1 = double((f(tq + h1) - f(tq - h1)) / (2 * h1));
      const double fd2 = double((f(tq + h2) - 2 * f(tq) + f(tq - h2)) / (h2 * h2));
      const double sc = psi_scale(kw, tr);
      ASSERT_NEAR(p, double(f(tq)), 1e-14 * sc) << kind_name(k) << " " << th << " " << tr;
      ASSERT_NEAR(dp, fd1, 1e-14 * sc) << kind_name(k);
      ASSERT_NEAR(dp, double(ref_dpsi<quad>(k, tq, tr, kw)), 1e-14 * sc) << kind_name(k);
      ASSERT_NEAR(d2p, fd2, 1e-12 * sc) << kind_name(k);
    }
}

// Minimum at theta_rest with psi = kw delta^2 + O(delta^3) for every form.
TEST(HingePsi, RestMinimumAndSmallAngleStiffness) {
  for (HingeEnergy k : kKinds)
    for (double tr : {0.0, 0.3, -1.2, 2.5}) {
      const double kw = 3.5;
      double p, dp, d2p;
      hinge_psi(k, tr, tr, kw, &p, &dp, &d2p);
      EXPECT_EQ(p, 0.0) << kind_name(k);
      EXPECT_EQ(dp, 0.0) << kind_name(k);
      EXPECT_NEAR(d2p, 2 * kw, 1e-14 * kw) << kind_name(k);
      for (double d : {1e-4, -1e-4, 1e-6}) {
        hinge_psi(k, tr + d, tr, kw, &p, &dp, &d2p);
        EXPECT_NEAR(p / (kw * d * d), 1.0, 20 * std::abs(d) * (1 + std::abs(std::tan(tr / 2))))
            << kind_name(k) << " " << tr;
        EXPECT_GT(p, 0.0);
      }
      // Away from the rest angle the energy is larger (a minimum, not a saddle).
      for (double d : {0.5, -0.5, 1.5, -1.5}) {
        hinge_psi(k, wrap_angle(tr + d), tr, kw, &p, nullptr, nullptr);
        EXPECT_GT(p, 0.0) << kind_name(k) << " " << tr << " " << d;
      }
    }
}

// Theta jumps from pi to -pi, the energy (of the wrapped delta) does not; nor its gradient,
// except for the kink of Shells and Cloth at delta = +-pi when theta_rest = 0.
TEST(HingeBending, EnergyContinuousThroughPi) {
  const double eps = 1e-9, kw = 2.0;
  auto make = [](double th) {
    Vec12 x;
    x << -1, 0.3, 0, 0, 0, 0, 0, 1, 0, 0.8 * std::cos(th), 0.6, -0.8 * std::sin(th);
    return x;
  };
  const Vec12 xp = make(M_PI - eps), xm = make(-M_PI + eps);
  ASSERT_GT(thinshell::kernels::hinge_angle(xp, nullptr, nullptr), 3.0);
  ASSERT_LT(thinshell::kernels::hinge_angle(xm, nullptr, nullptr), -3.0);
  for (HingeEnergy k : kKinds)
    for (double tr : {0.0, 0.4, -1.1}) {
      Vec12 gp, gm;
      const double pp = hinge_bending(k, xp, tr, kw, &gp, nullptr);
      const double pm = hinge_bending(k, xm, tr, kw, &gm, nullptr);
      EXPECT_NEAR(pp, pm, 1e-7 * kw) << kind_name(k) << " " << tr;
      Vec12 gth;
      thinshell::kernels::hinge_angle(xp, &gth, nullptr);
      const double gscale = kw * gth.cwiseAbs().maxCoeff(); // |psi'| is O(kw)
      if (tr != 0.0 || k == HingeEnergy::Willmore)
        EXPECT_LT((gp - gm).cwiseAbs().maxCoeff(), 1e-6 * gscale) << kind_name(k) << " " << tr;
      else // the kink: psi' changes sign
        EXPECT_GT((gp - gm).cwiseAbs().maxCoeff(), 1e-1 * gscale) << kind_name(k) << " " << tr;
    }
}

// hinge_bending against quad references: the gradient against central differences of
// psi(theta(x)), the Hessian against central differences of the reference gradient
// psi'(theta) grad theta (both in quad).
TEST(HingeBending, GradientAndHessianMatchQuadReferences) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::map<std::pair<int, Category>, std::pair<double, double>> worst;
  for (HingeEnergy k : kKinds)
    for (Category c : kAllCategories)
      for (int s = 0; s < 300; ++s) {
        const Hinge h = random_hinge(rng, c);
        const double tr = random_rest(rng, h.theta);
        const double kw = std::pow(10.0, -3.0 + 6.0 * U(rng));
        Vec12 g;
        Mat12 H;
        const double p = hinge_bending(k, h.x, tr, kw, &g, &H);
        const QArr<12> xq = to_quad<12>(h.x);
        auto e = [&](const quad *x) { return ref_psi<quad>(k, ref_theta<quad>(x), tr, kw); };
        auto gq = [&](const quad *x, quad *out) {
          ref_theta_grad<quad>(x, out);
          const quad d = ref_dpsi<quad>(k, ref_theta<quad>(x), tr, kw);
          for (int i = 0; i < 12; ++i)
            out[i] *= d;
        };
        const double fl = feature_length(h.x);
        // psi inherits the round-off of theta (about grad_tol), times |psi'| <= 2 pi psi_scale.
        ASSERT_NEAR(p, double(e(xq.data())), 2 * M_PI * grad_tol(c) * psi_scale(kw, tr));
        // The gradient psi' grad theta is measured against its natural scale psi_scale |grad
        // theta|: psi' = 2 kw delta itself has an absolute error of eps kw whatever delta is.
        Vec12 gth;
        thinshell::kernels::hinge_angle(h.x, &gth, nullptr);
        const double eg = (g - fd_grad<12>(e, xq, 1e-12 * fl, false)).cwiseAbs().maxCoeff() /
                          (psi_scale(kw, tr) * gth.cwiseAbs().maxCoeff());
        const double eh = rel_err(H, fd_jac<12, 12>(gq, xq, 1e-12 * fl));
        auto &w = worst[{int(k), c}];
        w = {std::max(w.first, eg), std::max(w.second, eh)};
        ASSERT_LT(eg, grad_tol(c)) << kind_name(k) << " " << name(c) << " " << s;
        ASSERT_LT(eh, hess_tol(c)) << kind_name(k) << " " << name(c) << " " << s;
      }
  for (const auto &[key, e] : worst)
    std::printf("  bending %-8s %-14s grad %.2e  Hessian %.2e\n", kind_name(HingeEnergy(key.first)),
                name(key.second), e.first, e.second);
}

// Independent forward-mode AD of psi(theta(x)) with the reference formulas, in double.
TEST(HingeBending, MatchesAutoDiff) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double worst = 0;
  for (HingeEnergy k : kKinds)
    for (Category c : {Category::Generic, Category::NearlyFlat, Category::NearlyFolded})
      for (int s = 0; s < 200; ++s) {
        const Hinge h = random_hinge(rng, c);
        const double tr = random_rest(rng, h.theta), kw = 1.7;
        std::array<Jet2<12>, 12> xj;
        for (int i = 0; i < 12; ++i)
          xj[i] = Jet2<12>::variable(h.x[i], i);
        const Jet2<12> p = ref_psi(k, ref_theta(xj.data()), tr, kw);
        Vec12 g;
        Mat12 H;
        const double e = hinge_bending(k, h.x, tr, kw, &g, &H);
        ASSERT_NEAR(e, p.v, 1e-13 * psi_scale(kw, tr));
        const double err = std::max(rel_err(g, p.g), rel_err(H, p.H));
        worst = std::max(worst, err);
        ASSERT_LT(err, 1e-12) << kind_name(k) << " " << name(c);
      }
  std::printf("  bending vs AD: max rel err %.2e\n", worst);
}

TEST(HingeBending, OptionalOutputsAndStiffness) {
  std::mt19937_64 rng(24);
  const Hinge h = random_hinge(rng, Category::Generic, false);
  for (HingeEnergy k : kKinds) {
    Vec12 g, g1;
    Mat12 H, H1;
    const double p = hinge_bending(k, h.x, 0.2, 3.0, &g, &H);
    EXPECT_EQ(hinge_bending(k, h.x, 0.2, 3.0, nullptr, nullptr), p);
    EXPECT_EQ(hinge_bending(k, h.x, 0.2, 3.0, &g1, nullptr), p);
    EXPECT_EQ(hinge_bending(k, h.x, 0.2, 3.0, nullptr, &H1), p);
    EXPECT_EQ(g1, g);
    EXPECT_EQ(H1, H);
    EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-15 * H.cwiseAbs().maxCoeff());
  }
  const double E = 2.1e11, nu = 0.3, t = 1e-3;
  const double D = thinshell::kernels::plate_rigidity(E, nu, t);
  EXPECT_NEAR(D, E * t * t * t / (12 * (1 - nu * nu)), 1e-15 * D);
  // Equilateral pair of unit edge length: A_e = 2 (sqrt(3)/4), k w = D/6 * 3 / A_e.
  const double Ae = std::sqrt(3.0) / 2;
  EXPECT_NEAR(thinshell::kernels::hinge_stiffness(D, 1.0, Ae), D / std::sqrt(3.0), 1e-15 * D);
  EXPECT_NEAR(thinshell::kernels::hinge_stiffness(D, 2.0, Ae), 4 * D / std::sqrt(3.0), 1e-14 * D);
}
