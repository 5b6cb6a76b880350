// Small helpers the accuracy loop (accuracy.cpp) and its Richardson extrapolation
// (richardson.cpp) share.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace thinshell::loop_math {

/// The Euclidean norm of a probe's quantity (a displacement vector or one value).
inline double norm(const std::vector<double> &v) {
  double s = 0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s);
}

/// One number in a printf format, for messages ("%.2e" -> "1.23e-04").
inline std::string fmt(const char *f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

} // namespace thinshell::loop_math
