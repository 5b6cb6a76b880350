// Richardson extrapolation over three meshes (thinshell/app/accuracy.hpp): the observed order
// from the measured ratios of the meshes' sizes, the extrapolated value, the estimated error of
// the finest value, and the checks that say whether to trust them.
#include "thinshell/app/accuracy.hpp"

#include "loop_math.hpp"

#include "thinshell/model/bending.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace thinshell {

namespace {

using loop_math::fmt;
using loop_math::norm;

/// Differences below this fraction of the value are round-off: the quantity has converged.
constexpr double kRoundOff = 1e-12;

} // namespace

double expected_order(const std::string &bending) {
  return bending_model(bending).order;
}

Richardson richardson(const std::vector<double> &f1, const std::vector<double> &f2,
                      const std::vector<double> &f3, double r, double expected) {
  return richardson(f1, f2, f3, r, r, expected);
}

Richardson richardson(const std::vector<double> &f1, const std::vector<double> &f2,
                      const std::vector<double> &f3, double r1, double r2, double expected) {
  Richardson out;
  out.extrapolated = f3;
  std::vector<double> d1(f3.size()), d2(f3.size());
  double dot = 0;
  for (std::size_t i = 0; i < f3.size(); ++i) {
    d1[i] = f2[i] - f1[i];
    d2[i] = f3[i] - f2[i];
    dot += d1[i] * d2[i];
  }
  const double n1 = norm(d1), n2 = norm(d2), n3 = norm(f3);
  if (n2 <= kRoundOff * n3) {
    // Nothing changed from the last mesh to the finest: converged to round-off (a value that
    // does not depend on the mesh, e.g. a held point).
    out.error = n3 > 0 ? n2 / n3 : 0;
    out.asymptotic = true;
    return out;
  }
  if (n1 <= kRoundOff * n3) {
    out.why = "the value moved only on the finest mesh";
    return out;
  }
  // f_i = f + C h_i^p: |d1| / |d2| = (r1^p - 1) r2^p / (r2^p - 1), increasing in p from
  // ln r1 / ln r2 at p = 0 (r1 = r2 = r: r^p, p = ln(|d1|/|d2|) / ln r).
  const double q = n1 / n2;
  auto g = [&](double p) {
    return (std::pow(r1, p) - 1) * std::pow(r2, p) / (std::pow(r2, p) - 1);
  };
  if (std::abs(r1 - r2) <= 1e-12 * r2) {
    out.order = std::log(q) / std::log(r2);
  } else if (!(q > std::log(r1) / std::log(r2))) {
    out.order = 0; // the differences do not shrink as any positive order would
  } else {
    double lo = 1e-9, hi = 1;
    while (g(hi) < q && hi < 64)
      hi *= 2;
    for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (g(mid) < q ? lo : hi) = mid;
    }
    out.order = 0.5 * (lo + hi);
  }
  const bool monotone = dot > 0.5 * n1 * n2;
  const bool order_ok = out.order >= 0.5 * expected && out.order <= 2 * expected;
  if (!monotone) {
    out.why = "the error changed sign (the differences of the last three meshes point apart)";
    // Oscillating convergence: the error of the finest value is bounded by the range of the
    // last three (the larger difference, over the finest value), the usual bound in solution
    // verification (half the range, e.g. ASME V&V 20; the whole range here).
    out.oscillating = true;
    out.error = n3 > 0 ? std::max(n1, n2) / n3 : std::numeric_limits<double>::quiet_NaN();
    return out;
  } else if (!order_ok) {
    out.why = "observed order " + fmt("%.2f", out.order) + " far from the expected " +
              fmt("%g", expected);
  }
  out.asymptotic = monotone && order_ok;
  // Where the order is off, the estimate takes the smaller of the observed and the expected
  // order (the larger remaining error); differences that do not shrink give no estimate.
  const double p = out.asymptotic ? out.order : std::min(out.order, expected);
  if (!(p > 0)) return out;
  const double qq = std::pow(r2, p) - 1;
  std::vector<double> inf(f3.size());
  for (std::size_t i = 0; i < f3.size(); ++i)
    inf[i] = f3[i] + d2[i] / qq;
  const double ninf = norm(inf);
  out.error = ninf > 0 ? n2 / (qq * ninf) : std::numeric_limits<double>::quiet_NaN();
  if (out.asymptotic) out.extrapolated = inf;
  // Differences shrinking faster than twice the expected order: not trusted as an order, but
  // bounded: the error of the finest value is taken as at least its last change (|d2|, beyond
  // the expected order's |d2| / (r2^p - 1)).
  if (monotone && out.order > 2 * expected && n3 > 0) {
    out.bounded = true;
    out.error = std::max(out.error, n2 / n3);
  }
  return out;
}

} // namespace thinshell
