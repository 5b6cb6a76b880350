// The closest point of a triangle to a point in space (Ericson, Real-Time Collision Detection,
// 5.1.5), with its barycentric coordinates. A pure function: no PETSc, no MPI, no mesh.
#pragma once

#include <array>

namespace thinshell {

struct ClosestPoint {
  std::array<double, 3> bary; ///< barycentric coordinates of the closest point (sum 1, all >= 0)
  double distance2;           ///< squared distance from the point to the triangle
};

/// Closest point of triangle (a, b, c) to p. The Voronoi regions of the vertices and edges are
/// tested first, so a point exactly at a vertex gets that vertex's coordinates exactly (1, 0, 0)
/// and a point on an edge gets a zero weight on the opposite vertex.
///   vertex regions: d1 = ab.ap, d2 = ac.ap (a), d3 = ab.bp, d4 = ac.bp (b), d5 = ab.cp,
///   d6 = ac.cp (c); edge regions by the signs of the scaled barycentric coordinates
///   vc = d1 d4 - d3 d2 (ab), vb = d5 d2 - d1 d6 (ac), va = d3 d6 - d5 d4 (bc); else the face,
///   with v = vb / (va + vb + vc), w = vc / (va + vb + vc): q = a + v ab + w ac.
inline ClosestPoint closest_point_on_triangle(const std::array<double, 3> &p,
                                              const std::array<double, 3> &a,
                                              const std::array<double, 3> &b,
                                              const std::array<double, 3> &c) {
  using V = std::array<double, 3>;
  auto sub = [](const V &x, const V &y) { return V{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; };
  auto dot = [](const V &x, const V &y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  auto result = [&](double u, double v, double w) {
    V q;
    for (int i = 0; i < 3; ++i)
      q[i] = u * a[i] + v * b[i] + w * c[i];
    const V d = sub(p, q);
    return ClosestPoint{{u, v, w}, dot(d, d)};
  };
  const V ab = sub(b, a), ac = sub(c, a);
  const V ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return result(1, 0, 0);
  const V bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return result(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return result(1 - v, v, 0);
  }
  const V cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return result(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return result(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return result(0, 1 - w, w);
  }
  const double denom = 1 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return result(1 - v - w, v, w);
}

} // namespace thinshell
