// Richardson extrapolation of the accuracy loop (src/app/accuracy.cpp): the estimate and its
// asymptotic checks on sequences with known limits.
#include "thinshell/app/accuracy.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace thinshell {
namespace {

// f(h) = f_inf + C h^p exactly: the observed order is p, the extrapolation exact, and the
// estimated error of the finest value its true error.
TEST(Richardson, ExactPowerLaw) {
  const double f_inf = 1.5, C = 0.3, h = 0.25, r = 2;
  for (double p : {1.5, 2.0, 3.0}) {
    auto f = [&](double hh) { return std::vector<double>{f_inf + C * std::pow(hh, p)}; };
    const Richardson e = richardson(f(h), f(h / r), f(h / (r * r)), r, 2);
    EXPECT_NEAR(e.order, p, 1e-12);
    EXPECT_TRUE(e.asymptotic) << e.why;
    EXPECT_NEAR(e.extrapolated[0], f_inf, 1e-12);
    const double true_error = C * std::pow(h / (r * r), p) / f_inf;
    EXPECT_NEAR(e.error, true_error, 1e-12);
  }
}

TEST(Richardson, VectorAndRefineFactor) {
  const double r = 1.4;
  auto f = [&](double hh) { return std::vector<double>{1 + hh * hh, -2 - 2 * hh * hh, 0}; };
  const Richardson e = richardson(f(0.1), f(0.1 / r), f(0.1 / (r * r)), r, 2);
  EXPECT_NEAR(e.order, 2, 1e-9);
  EXPECT_TRUE(e.asymptotic);
  EXPECT_NEAR(e.extrapolated[1], -2, 1e-12);
}

TEST(Richardson, SignChangeIsNotAsymptotic) {
  const Richardson e = richardson({1.1}, {0.99}, {1.001}, 2, 2);
  EXPECT_FALSE(e.asymptotic);
  EXPECT_NE(e.why.find("changed sign"), std::string::npos);
}

// Order 0.5 where 2 is expected: refine further; the error estimate uses the observed (smaller)
// order, the pessimistic one.
TEST(Richardson, OrderFarFromExpected) {
  auto f = [](double hh) { return std::vector<double>{1 + 0.1 * std::sqrt(hh)}; };
  const Richardson e = richardson(f(0.1), f(0.05), f(0.025), 2, 2);
  EXPECT_NEAR(e.order, 0.5, 1e-12);
  EXPECT_FALSE(e.asymptotic);
  EXPECT_NE(e.why.find("far from the expected"), std::string::npos);
  EXPECT_GT(e.error, 0.01);
}

TEST(Richardson, UnchangedValueIsConverged) {
  const Richardson e = richardson({2.0}, {2.0}, {2.0}, 2, 2);
  EXPECT_TRUE(e.asymptotic);
  EXPECT_EQ(e.error, 0);
}

TEST(Richardson, GrowingDifferencesGiveNoEstimate) {
  const Richardson e = richardson({1.0}, {1.01}, {1.05}, 2, 2);
  EXPECT_FALSE(e.asymptotic);
  EXPECT_TRUE(std::isnan(e.error));
}

} // namespace
} // namespace thinshell

namespace thinshell {
namespace {

// Meshes whose sizes shrink by different ratios (adaptive meshes, gmsh's coarse meshes): with
// the measured ratios the order and the limit are exact; with a nominal ratio they are not.
TEST(RichardsonRatios, MeasuredRatiosRecoverOrderAndLimit) {
  const double f_inf = -2.5, C = 0.7, h1 = 0.2;
  for (double p : {1.0, 2.0, 2.7})
    for (double r1 : {1.3, 2.0}) {
      const double r2 = 3.1;
      const double h2 = h1 / r1, h3 = h2 / r2;
      auto f = [&](double h) { return std::vector<double>{f_inf + C * std::pow(h, p)}; };
      const Richardson e = richardson(f(h1), f(h2), f(h3), r1, r2, 2);
      EXPECT_NEAR(e.order, p, 1e-9) << "r1 " << r1;
      EXPECT_TRUE(e.asymptotic || p < 1.0 + 1e-12) << e.why;
      if (e.asymptotic) {
        EXPECT_NEAR(e.extrapolated[0], f_inf, 1e-9);
        EXPECT_NEAR(e.error, C * std::pow(h3, p) / std::abs(f_inf), 1e-9);
      }
      const Richardson nominal = richardson(f(h1), f(h2), f(h3), 2, 2);
      if (std::abs(r1 - 2) > 0.1) EXPECT_GT(std::abs(nominal.order - p), 0.1);
    }
}

// Differences of opposite signs: not asymptotic, an oscillation whose error bound is the range
// of the three values (the larger difference over the finest value).
TEST(RichardsonRatios, OscillationIsBoundedByTheRange) {
  const Richardson e = richardson({1.01}, {0.997}, {1.0005}, 2, 2);
  EXPECT_FALSE(e.asymptotic);
  EXPECT_TRUE(e.oscillating);
  EXPECT_NEAR(e.error, 0.013 / 1.0005, 1e-12);
  const Richardson m = richardson({1.1}, {1.05}, {1.025}, 2, 2);
  EXPECT_FALSE(m.oscillating);
}

} // namespace
} // namespace thinshell

namespace thinshell {
namespace {

// Differences that shrink far faster than the expected order: not asymptotic, but bounded by
// the last change.
TEST(RichardsonRatios, FasterThanExpectedIsBoundedByTheLastChange) {
  const Richardson e = richardson({1.01}, {1.0001}, {1.0000001}, 2, 2);
  EXPECT_FALSE(e.asymptotic);
  EXPECT_TRUE(e.bounded);
  EXPECT_GE(e.error, 0.99 * 0.0000999);
}

} // namespace
} // namespace thinshell
