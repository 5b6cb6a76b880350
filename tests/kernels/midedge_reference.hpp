// Shared by the mid-edge kernel tests (midedge_test.cpp, morley_test.cpp): the edge-kind
// combinations, random stencils, and the reference energy of docs/theory/midedge.md from the
// three II_i.
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "kernel_reference.hpp"
#include "thinshell/kernels/midedge.hpp"

namespace tk {

using thinshell::kernels::EdgeKind;
using thinshell::kernels::MidedgeRest;
using thinshell::kernels::Vec18;
using Kinds = std::array<EdgeKind, 3>;

// All 27 combinations of Interior / Free / Fixed.
inline std::vector<Kinds> all_kinds() {
  const EdgeKind k[3] = {EdgeKind::Interior, EdgeKind::Free, EdgeKind::Fixed};
  std::vector<Kinds> v;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        v.push_back({k[a], k[b], k[c]});
  return v;
}
inline std::string kinds_name(const Kinds &k) {
  std::string s;
  for (EdgeKind e : k)
    s += e == EdgeKind::Interior ? 'I' : e == EdgeKind::Free ? 'F' : 'C';
  return s;
}

// W = (t^3 / 12) A_rest [(lambda / 2) tr(M)^2 + mu tr(M^2)], M = a_rest^-1 (b - b_rest), b from
// the three II_i, literally as in docs/theory/midedge.md ("Energy"), on any scalar type.
template <class T>
T ref_energy_of_II(const T II[3], const MidedgeRest &r, double E, double nu, double t) {
  T D[2][2] = {{II[0] + II[1] - T(r.b_rest(0, 0)), II[0] - T(r.b_rest(0, 1))},
               {II[0] - T(r.b_rest(1, 0)), II[0] + II[2] - T(r.b_rest(1, 1))}};
  T M[2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      M[a][b] = T(r.a_inv(a, 0)) * D[0][b] + T(r.a_inv(a, 1)) * D[1][b];
  const T tr = M[0][0] + M[1][1];
  const T tr2 = M[0][0] * M[0][0] + M[0][1] * M[1][0] + M[1][0] * M[0][1] + M[1][1] * M[1][1];
  const double lambda = E * nu / (1 - nu * nu), mu = E / (2 * (1 + nu));
  const double k = t * t * t * r.area / 12.0;
  return T(k) * (T(0.5 * lambda) * tr * tr + T(mu) * tr2);
}

enum class Shape { Generic, Flat, Folded, SkinnyTriangle, SkinnyFlaps };
constexpr Shape kShapes[] = {Shape::Generic, Shape::Flat, Shape::Folded, Shape::SkinnyTriangle,
                             Shape::SkinnyFlaps};
inline const char *shape_name(Shape s) {
  static const char *n[] = {"generic", "flat", "folded", "skinny-triangle", "skinny-flaps"};
  return n[int(s)];
}

// A random triangle with its three flaps (fold angles: generic in (-amax, amax), flat +-1e-4..
// 1e-12, folded +-(pi - 1e-1..1e-3)); skinny triangle: altitude from q2 ~ 1e-2 of the base;
// skinny flaps: flap altitudes ~ 1e-2 of the edge. Then a random rotation, translation and scale.
// feature: the smallest length feature relative to scale (to size finite-difference steps).
inline Vec18 random_stencil(std::mt19937_64 &rng, double scale, Shape shape, double amax = 2.5,
                            double *feature = nullptr) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto u = [&](double a, double b) { return a + (b - a) * U(rng); };
  auto sgn = [&] { return U(rng) < 0.5 ? -1.0 : 1.0; };
  Vec3 q[3] = {Vec3(0, 0, 0), Vec3(u(0.8, 1.2), u(-0.2, 0.2), 0),
               Vec3(u(-0.2, 1.0), u(0.5, 1.2), 0)};
  if (shape == Shape::SkinnyTriangle) q[2] = Vec3(u(0.2, 0.8), u(0.01, 0.03), 0);
  const Vec3 n(0, 0, 1);
  Vec18 x;
  for (int i = 0; i < 3; ++i)
    x.segment<3>(3 * i) = q[i];
  double feat = shape == Shape::SkinnyTriangle || shape == Shape::SkinnyFlaps ? 1e-2 : 1.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = q[(i + 1) % 3], b = q[(i + 2) % 3];
    const Vec3 t = (b - a).normalized();
    Vec3 w = n.cross(t); // in-plane normal of the edge, pointing away from q_i
    if (w.dot(q[i] - a) > 0) w = -w;
    double phi = u(-amax, amax);
    if (shape == Shape::Flat) phi = sgn() * std::pow(10.0, -u(4.0, 12.0));
    if (shape == Shape::Folded) {
      const double gap = std::pow(10.0, -u(1.0, 3.0));
      phi = sgn() * (M_PI - gap);
      feat = std::min(feat, gap);
    }
    const double d = (shape == Shape::SkinnyFlaps ? u(0.01, 0.03) : u(0.5, 1.2)) * (b - a).norm();
    x.segment<3>(9 + 3 * i) =
        a + u(0.1, 0.9) * (b - a) + d * (std::cos(phi) * w + std::sin(phi) * n);
  }
  const Mat3 R = random_rotation(rng);
  const Vec3 tr(u(-1, 1), u(-1, 1), u(-1, 1));
  for (int i = 0; i < 6; ++i)
    x.segment<3>(3 * i) = scale * (R * x.segment<3>(3 * i) + tr);
  if (feature) *feature = feat;
  return x;
}

// Equilateral triangle of side s centred at the origin, rotated by psi in the plane, with the
// point-symmetric flaps f_i = q_{i+1} + q_{i+2} - q_i (a regular mesh), lifted to z = p^T H p / 2.
inline Vec18 regular_patch(double s, double psi, const Eigen::Matrix2d &H) {
  Eigen::Vector2d p[6];
  for (int i = 0; i < 3; ++i) {
    const double a = psi + M_PI / 2 + 2 * M_PI * i / 3;
    p[i] = (s / std::sqrt(3.0)) * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  for (int i = 0; i < 3; ++i)
    p[3 + i] = p[(i + 1) % 3] + p[(i + 2) % 3] - p[i];
  Vec18 x;
  for (int i = 0; i < 6; ++i)
    x.segment<3>(3 * i) << p[i], 0.5 * p[i].dot(H * p[i]);
  return x;
}

} // namespace tk
