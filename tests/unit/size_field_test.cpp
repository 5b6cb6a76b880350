// The size field of the adaptive meshes (src/mesh/size_field.cpp): nearest-sample lookup, the
// equidistribution of the error estimate (equal errors per triangle for the count asked) and
// the grading.
#include "thinshell/mesh/size_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace thinshell {
namespace {

TEST(SizeField, NearestSample) {
  std::vector<std::array<double, 3>> pts;
  std::vector<double> sizes;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 500; ++i) {
    pts.push_back({u(rng), u(rng), 0.1 * u(rng)});
    sizes.push_back(0.01 + u(rng));
  }
  const SizeField f(pts, sizes);
  for (int k = 0; k < 200; ++k) {
    const double x = 1.4 * u(rng) - 0.2, y = 1.4 * u(rng) - 0.2, z = u(rng) - 0.5;
    std::size_t best = 0;
    double bd = 1e300;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double d =
          std::pow(pts[i][0] - x, 2) + std::pow(pts[i][1] - y, 2) + std::pow(pts[i][2] - z, 2);
      if (d < bd) {
        bd = d;
        best = i;
      }
    }
    EXPECT_DOUBLE_EQ(f.at(x, y, z), sizes[best]);
  }
  SizeField g = f;
  g.set_scale(0.5);
  EXPECT_DOUBLE_EQ(g.at(0.3, 0.3, 0), 0.5 * f.at(0.3, 0.3, 0));
  EXPECT_DOUBLE_EQ(g.max(), 0.5 * f.max());
  EXPECT_THROW(SizeField({{0, 0, 0}}, {0.0}), std::invalid_argument);
}

// Triangles of one size with errors eta_T ~ h^2: the adapted sizes give the count asked (within
// the clamps) and equal errors: h'^2 eta_T / h^2 the same for every triangle.
TEST(SizeField, EquidistributesTheError) {
  std::vector<std::array<double, 3>> c;
  std::vector<double> area, eta;
  for (int i = 0; i < 100; ++i) {
    c.push_back({0.01 * i, 0, 0});
    area.push_back(1e-4);
    eta.push_back(1e-3 * (1 + 0.05 * i)); // within the clamps' range
  }
  const double want = 400;
  const SizeField f = adapted_size_field(c, area, eta, want);
  const double side = 2.0 / std::sqrt(std::sqrt(3.0)) * std::sqrt(1e-4);
  double count = 0, first = -1;
  for (int i = 0; i < 100; ++i) {
    const double h = f.at(c[i][0], 0, 0);
    count += (side / h) * (side / h);
    const double e_new = eta[i] * (h / side) * (h / side); // eta ~ h^2
    if (first < 0) first = e_new;
    EXPECT_NEAR(e_new / first, 1.0, 1e-9);
  }
  EXPECT_NEAR(count, want, 1e-6 * want);
}

// The grading: no size above a near sample's plus g times their distance; sizes only fall; a
// field that is graded already stays as it was.
TEST(SizeField, LimitsTheGradation) {
  std::vector<std::array<double, 3>> pts;
  std::vector<double> sizes;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 500; ++i) {
    pts.push_back({u(rng), u(rng), 0});
    sizes.push_back(i == 0 ? 1e-3 : 0.02 + 0.2 * u(rng));
  }
  SizeField f(pts, sizes);
  const double g = 0.3;
  f.limit_gradation(g);
  // Samples closer than a bucket (the box's side over sqrt(500 / 2): 0.063) are neighbours.
  int pairs = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double hi = f.at(pts[i][0], pts[i][1], 0);
    EXPECT_LE(hi, sizes[i] * (1 + 1e-12));
    for (std::size_t j = 0; j < pts.size(); ++j) {
      const double d = std::hypot(pts[i][0] - pts[j][0], pts[i][1] - pts[j][1]);
      if (d > 0.05 || i == j) continue;
      ++pairs;
      EXPECT_LE(hi, f.at(pts[j][0], pts[j][1], 0) + g * d + 1e-12);
    }
  }
  EXPECT_GT(pairs, 1000);
  EXPECT_NEAR(f.min(), 1e-3, 1e-15);
  // Uniform sizes: nothing to limit.
  SizeField uni(pts, std::vector<double>(pts.size(), 0.05));
  uni.limit_gradation(g);
  EXPECT_DOUBLE_EQ(uni.min(), 0.05);
  EXPECT_DOUBLE_EQ(uni.max(), 0.05);
}

} // namespace
} // namespace thinshell
