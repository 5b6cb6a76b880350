// Tests of the follower pressure load on one triangle.
#include <gtest/gtest.h>

#include "kernel_reference.hpp"
#include "thinshell/kernels/pressure.hpp"

using namespace tk;
using thinshell::kernels::pressure_force;

namespace {
Vec9 random_triangle(std::mt19937_64 &rng, double &L) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  L = std::pow(10.0, 6.0 * U(rng));
  Vec9 x;
  for (int i = 0; i < 9; ++i)
    x[i] = L * U(rng);
  return x;
}
} // namespace

// f_i = p N / 6 on each vertex: the total is p area n, along the CCW normal.
TEST(Pressure, ForceIsLumpedNormalPressure) {
  Vec9 x;
  x << 0, 0, 0, 2, 0, 0, 0, 1, 0; // area 1, normal +z
  Vec9 f;
  pressure_force(x, 3.0, &f, nullptr);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR((f.segment<3>(3 * i) - Vec3(0, 0, 1.0)).norm(), 0.0, 1e-15);
  }
  std::mt19937_64 rng(40);
  for (int s = 0; s < 1000; ++s) {
    double L;
    x = random_triangle(rng, L);
    pressure_force(x, -2.5, &f, nullptr);
    std::array<double, 9> fr;
    ref_pressure(x.data(), -2.5, fr.data());
    for (int i = 0; i < 9; ++i)
      ASSERT_NEAR(f[i], fr[i], 1e-14 * f.cwiseAbs().maxCoeff());
  }
}

// dfdx against central differences of f (exact for a quadratic f up to round-off) and against
// forward-mode AD of the reference force.
TEST(Pressure, JacobianMatchesFiniteDifferencesAndAutoDiff) {
  std::mt19937_64 rng(41);
  double wfd = 0, wad = 0;
  for (int s = 0; s < 2000; ++s) {
    double L;
    const Vec9 x = random_triangle(rng, L);
    const double p = 1.7;
    Mat9 K, Kfd;
    Vec9 f;
    pressure_force(x, p, &f, &K);
    const double h = 1e-5 * L;
    for (int k = 0; k < 9; ++k) {
      Vec9 xp = x, xm = x, fp, fm;
      xp[k] += h;
      xm[k] -= h;
      pressure_force(xp, p, &fp, nullptr);
      pressure_force(xm, p, &fm, nullptr);
      Kfd.col(k) = (fp - fm) / (2 * h);
    }
    std::array<Jet2<9>, 9> xj, fj;
    for (int i = 0; i < 9; ++i)
      xj[i] = Jet2<9>::variable(x[i], i);
    ref_pressure(xj.data(), p, fj.data());
    Mat9 Kad;
    for (int i = 0; i < 9; ++i)
      Kad.row(i) = fj[i].g.transpose();
    wfd = std::max(wfd, rel_err(K, Kfd));
    wad = std::max(wad, rel_err(K, Kad));
    ASSERT_LT(rel_err(K, Kfd), 1e-9);
    ASSERT_LT(rel_err(K, Kad), 4e-15);
    Mat9 K2;
    Vec9 f2;
    pressure_force(x, p, nullptr, &K2);
    pressure_force(x, p, &f2, nullptr);
    ASSERT_EQ(K2, K);
    ASSERT_EQ(f2, f);
  }
  std::printf("  pressure dfdx: vs FD %.2e, vs AD %.2e\n", wfd, wad);
}
