// Independent references for the kernel tests and benchmarks (tests/bench only, never used by
// the library): a dense second-order forward-mode AD scalar (Jet2), reference formulas templated
// on the scalar type (double, __float128, Jet2), and random stencils in every category of
// docs/theory/hinge_angle.md, "How it is verified".
//
// The reference formulas deliberately differ from the kernels: theta uses the determinant form
// atan2(-l0 det[x1-x0, x2-x0, x3-x0], N . N~), the membrane strain uses the metric form
// (Dx^T Dx - DX^T DX)/2 (fine in __float128, cancels in double at small strain), the cloth energy
// uses the paper's a (cos(theta/2) - b theta) form.
#pragma once

#include <quadmath.h>

#include <array>
#include <cmath>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "thinshell/kernels/common.hpp"
#include "thinshell/kernels/hinge_energy.hpp"

namespace tk {

using thinshell::kernels::Mat12;
using thinshell::kernels::Mat3;
using thinshell::kernels::Mat9;
using thinshell::kernels::Vec12;
using thinshell::kernels::Vec3;
using thinshell::kernels::Vec9;
using quad = __float128;

// Math for all scalar types: std for double, libquadmath for __float128 (declared before the
// templates so that unqualified calls in them find these overloads), ADL for Jet2.
using std::atan2;
using std::cos;
using std::sin;
using std::sqrt;
using std::tan;
inline quad sqrt(quad a) {
  return sqrtq(a);
}
inline quad atan2(quad y, quad x) {
  return atan2q(y, x);
}
inline quad sin(quad a) {
  return sinq(a);
}
inline quad cos(quad a) {
  return cosq(a);
}
inline quad tan(quad a) {
  return tanq(a);
}
template <class T> inline T pi_v() {
  return T(M_PI);
}
template <> inline quad pi_v<quad>() {
  return M_PIq;
}

// ---------------------------------------------------------------------------------------------
// Jet2<N>: value, gradient and full (dense) Hessian, propagated forward through every operation.
template <int N> struct Jet2 {
  using V = Eigen::Matrix<double, N, 1>;
  using M = Eigen::Matrix<double, N, N>;
  double v = 0;
  V g = V::Zero();
  M H = M::Zero();
  Jet2() = default;
  Jet2(double c) : v(c) {} // NOLINT: constants convert implicitly
  static Jet2 variable(double val, int i) {
    Jet2 r(val);
    r.g[i] = 1.0;
    return r;
  }
};
// f(a) with f' = d1, f'' = d2.
template <int N> inline Jet2<N> chain1(const Jet2<N> &a, double f, double d1, double d2) {
  Jet2<N> r;
  r.v = f;
  r.g = d1 * a.g;
  r.H = d1 * a.H;
  r.H.noalias() += d2 * a.g * a.g.transpose();
  return r;
}
template <int N> inline Jet2<N> operator+(const Jet2<N> &a, const Jet2<N> &b) {
  Jet2<N> r;
  r.v = a.v + b.v;
  r.g = a.g + b.g;
  r.H = a.H + b.H;
  return r;
}
template <int N> inline Jet2<N> operator-(const Jet2<N> &a, const Jet2<N> &b) {
  Jet2<N> r;
  r.v = a.v - b.v;
  r.g = a.g - b.g;
  r.H = a.H - b.H;
  return r;
}
template <int N> inline Jet2<N> operator-(const Jet2<N> &a) {
  Jet2<N> r;
  r.v = -a.v;
  r.g = -a.g;
  r.H = -a.H;
  return r;
}
template <int N> inline Jet2<N> operator*(const Jet2<N> &a, const Jet2<N> &b) {
  Jet2<N> r;
  r.v = a.v * b.v;
  r.g = a.v * b.g + b.v * a.g;
  r.H = a.v * b.H + b.v * a.H;
  r.H.noalias() += a.g * b.g.transpose();
  r.H.noalias() += b.g * a.g.transpose();
  return r;
}
template <int N> inline Jet2<N> operator*(double c, const Jet2<N> &a) {
  Jet2<N> r;
  r.v = c * a.v;
  r.g = c * a.g;
  r.H = c * a.H;
  return r;
}
template <int N> inline Jet2<N> operator*(const Jet2<N> &a, double c) {
  return c * a;
}
template <int N> inline Jet2<N> inv(const Jet2<N> &a) {
  const double i = 1.0 / a.v;
  return chain1(a, i, -i * i, 2.0 * i * i * i);
}
template <int N> inline Jet2<N> operator/(const Jet2<N> &a, const Jet2<N> &b) {
  return a * inv(b);
}
template <int N> inline Jet2<N> operator/(const Jet2<N> &a, double c) {
  return (1.0 / c) * a;
}
template <int N> inline Jet2<N> operator/(double c, const Jet2<N> &b) {
  return c * inv(b);
}
template <int N> inline Jet2<N> &operator+=(Jet2<N> &a, const Jet2<N> &b) {
  return a = a + b;
}
template <int N> inline Jet2<N> &operator-=(Jet2<N> &a, const Jet2<N> &b) {
  return a = a - b;
}
template <int N> inline Jet2<N> sqrt(const Jet2<N> &a) {
  const double s = std::sqrt(a.v);
  return chain1(a, s, 0.5 / s, -0.25 / (s * a.v));
}
template <int N> inline Jet2<N> sin(const Jet2<N> &a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return chain1(a, s, c, -s);
}
template <int N> inline Jet2<N> cos(const Jet2<N> &a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return chain1(a, c, -s, -c);
}
// atan2(y, x): d/dy = x/r2, d/dx = -y/r2; second derivatives -2xy/r2^2 (yy), 2xy/r2^2 (xx),
// (y^2 - x^2)/r2^2 (xy).
template <int N> inline Jet2<N> atan2(const Jet2<N> &y, const Jet2<N> &x) {
  const double r2 = x.v * x.v + y.v * y.v, i4 = 1.0 / (r2 * r2);
  const double fy = x.v / r2, fx = -y.v / r2;
  const double fyy = -2.0 * x.v * y.v * i4, fxx = -fyy, fxy = (y.v * y.v - x.v * x.v) * i4;
  Jet2<N> r;
  r.v = std::atan2(y.v, x.v);
  r.g = fy * y.g + fx * x.g;
  r.H = fy * y.H + fx * x.H;
  r.H.noalias() += fyy * y.g * y.g.transpose();
  r.H.noalias() += fxx * x.g * x.g.transpose();
  r.H.noalias() += fxy * (y.g * x.g.transpose() + x.g * y.g.transpose());
  return r;
}
inline double value_of(double a) {
  return a;
}
inline quad value_of(quad a) {
  return a;
} // compare quads as quads
template <int N> inline double value_of(const Jet2<N> &a) {
  return a.v;
}

// ---------------------------------------------------------------------------------------------
// Reference formulas on plain arrays of any scalar type.
template <class T> struct V3 { T x, y, z; };
template <class T> inline V3<T> sub(const V3<T> &a, const V3<T> &b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T> inline V3<T> crs(const V3<T> &a, const V3<T> &b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> inline T dot(const V3<T> &a, const V3<T> &b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T> inline V3<T> vtx(const T *x, int i) {
  return {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
}

// theta = atan2(-l0 det[x1-x0, x2-x0, x3-x0], N . N~), in (-pi, pi] up to the sign of zero.
template <class T> inline T ref_theta(const T *x) {
  const V3<T> x0 = vtx(x, 0), x1 = vtx(x, 1), x2 = vtx(x, 2), x3 = vtx(x, 3);
  const V3<T> a = sub(x1, x0), b = sub(x2, x0), c = sub(x3, x0), e0 = sub(x2, x1);
  const T det = dot(a, crs(b, c));
  const V3<T> N = crs(a, b), Nt = crs(sub(x2, x3), sub(x1, x3));
  const T l0 = sqrt(dot(e0, e0));
  return atan2(-(l0 * det), dot(N, Nt));
}

// Gradient of theta, the literal formula of docs/theory/hinge_angle.md "Gradient" (a_i with unit
// normals).
template <class T> inline void ref_theta_grad(const T *x, T *g) {
  const V3<T> x0 = vtx(x, 0), x1 = vtx(x, 1), x2 = vtx(x, 2), x3 = vtx(x, 3);
  const V3<T> e0 = sub(x2, x1);
  const V3<T> N = crs(sub(x1, x0), sub(x2, x0)), Nt = crs(sub(x2, x3), sub(x1, x3));
  const T l0 = sqrt(dot(e0, e0)), nN = sqrt(dot(N, N)), nNt = sqrt(dot(Nt, Nt));
  const T a0 = -l0 / nN, a1 = -dot(e0, sub(x0, x2)) / (l0 * nN),
          a2 = dot(e0, sub(x0, x1)) / (l0 * nN);
  const T t3 = -l0 / nNt, t1 = -dot(e0, sub(x3, x2)) / (l0 * nNt),
          t2 = dot(e0, sub(x3, x1)) / (l0 * nNt);
  const T n[3] = {N.x / nN, N.y / nN, N.z / nN}, nt[3] = {Nt.x / nNt, Nt.y / nNt, Nt.z / nNt};
  for (int k = 0; k < 3; ++k) {
    g[k] = a0 * n[k];
    g[3 + k] = a1 * n[k] + t1 * nt[k];
    g[6 + k] = a2 * n[k] + t2 * nt[k];
    g[9 + k] = t3 * nt[k];
  }
}

template <class T> inline T ref_wrap(T d) {
  const T p = pi_v<T>();
  while (value_of(d) > value_of(p))
    d = d - T(2) * p;
  while (value_of(d) <= -value_of(p))
    d = d + T(2) * p;
  return d;
}

// psi(theta): Shells kw delta^2, Willmore 4 kw sin^2(delta/2), Cloth: the paper's
// a (cos(theta'/2) - b theta') + const with theta' = theta_rest + delta, a = -8 kw /
// cos(theta_rest/2), b = -sin(theta_rest/2)/2, const so that psi(theta_rest) = 0.
template <class T>
inline T ref_psi(thinshell::kernels::HingeEnergy kind, T theta, double theta_rest, double kw) {
  using thinshell::kernels::HingeEnergy;
  const T d = ref_wrap(theta - T(theta_rest));
  switch (kind) {
  case HingeEnergy::Shells:
    return T(kw) * d * d;
  case HingeEnergy::Willmore: {
    const T s = sin(T(0.5) * d);
    return T(4.0 * kw) * s * s;
  }
  case HingeEnergy::Cloth: {
    const T tr = T(theta_rest);
    const T a = T(-8.0 * kw) / cos(T(0.5) * tr), b = -sin(T(0.5) * tr) / T(2);
    const T th = tr + d;
    return a * (cos(T(0.5) * th) - b * th) - a * (cos(T(0.5) * tr) - b * tr);
  }
  }
  return T(0);
}

// d psi / d theta of ref_psi, differentiated by hand from the forms above (the cloth one from
// the paper's a (cos(theta/2) - b theta)).
template <class T>
inline T ref_dpsi(thinshell::kernels::HingeEnergy kind, T theta, double theta_rest, double kw) {
  using thinshell::kernels::HingeEnergy;
  const T d = ref_wrap(theta - T(theta_rest));
  switch (kind) {
  case HingeEnergy::Shells:
    return T(2.0 * kw) * d;
  case HingeEnergy::Willmore:
    return T(4.0 * kw) * sin(T(0.5) * d) * cos(T(0.5) * d);
  case HingeEnergy::Cloth: {
    const T tr = T(theta_rest);
    const T a = T(-8.0 * kw) / cos(T(0.5) * tr), b = -sin(T(0.5) * tr) / T(2);
    return a * (-sin(T(0.5) * (tr + d)) / T(2) - b);
  }
  }
  return T(0);
}

// St. Venant-Kirchhoff (or linear) membrane energy from rest positions X and current
// positions x through the metric form: Em = (Dx^T Dx - DX^T DX)/2 on the rest edges DX, Dx
// (linear: Em = sym(DX^T Du)), pulled back to an orthonormal rest frame by a Gram-Schmidt
// factor DX = Q R: G = R^-T Em R^-1 (symmetric, so tr(G^2) is a sum of squares).
template <class T>
inline T ref_membrane(const T *X, const T *x, double E, double nu, double t, bool linear) {
  const V3<T> X0 = vtx(X, 0), x0 = vtx(x, 0);
  const V3<T> D[2] = {sub(vtx(X, 1), X0), sub(vtx(X, 2), X0)};
  const V3<T> d[2] = {sub(vtx(x, 1), x0), sub(vtx(x, 2), x0)};
  T Em[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      if (linear) {
        const V3<T> ui = sub(d[i], D[i]), uj = sub(d[j], D[j]);
        Em[i][j] = T(0.5) * (dot(D[i], uj) + dot(ui, D[j]));
      } else {
        Em[i][j] = T(0.5) * (dot(d[i], d[j]) - dot(D[i], D[j]));
      }
    }
  // R = [[r00, r01], [0, r11]] with DX = Q R.
  const T r00 = sqrt(dot(D[0], D[0]));
  const T r01 = dot(D[0], D[1]) / r00;
  const V3<T> w = {D[1].x - r01 * D[0].x / r00, D[1].y - r01 * D[0].y / r00,
                   D[1].z - r01 * D[0].z / r00};
  const T r11 = sqrt(dot(w, w));
  // Ri = R^-1 = [[1/r00, -r01/(r00 r11)], [0, 1/r11]]; G = Ri^T Em Ri.
  const T Ri[2][2] = {{T(1) / r00, -r01 / (r00 * r11)}, {T(0), T(1) / r11}};
  T ER[2][2], G[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      ER[i][j] = Em[i][0] * Ri[0][j] + Em[i][1] * Ri[1][j];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      G[i][j] = Ri[0][i] * ER[0][j] + Ri[1][i] * ER[1][j];
  const T tr = G[0][0] + G[1][1];
  const T tr2 = G[0][0] * G[0][0] + T(2) * G[0][1] * G[0][1] + G[1][1] * G[1][1];
  const T area = T(0.5) * r00 * r11;
  const T lambda = T(E * nu / (1 - nu * nu)), mu = T(E / (2 * (1 + nu)));
  return T(t) * area * (T(0.5) * lambda * tr * tr + mu * tr2);
}

// Pressure force f_i = p N / 6.
template <class T> inline void ref_pressure(const T *x, double p, T *f) {
  const V3<T> x0 = vtx(x, 0);
  const V3<T> N = crs(sub(vtx(x, 1), x0), sub(vtx(x, 2), x0));
  for (int i = 0; i < 3; ++i) {
    f[3 * i] = T(p / 6) * N.x;
    f[3 * i + 1] = T(p / 6) * N.y;
    f[3 * i + 2] = T(p / 6) * N.z;
  }
}

// ---------------------------------------------------------------------------------------------
// Random stencils (docs/theory/hinge_angle.md, "How it is verified").
enum class Category {
  Generic,
  NearlyFlat,
  NearlyFolded,
  SkinnyWings,
  ShortHinge,
  SkinnyFlat,
  SkinnyFolded
};
inline const char *name(Category c) {
  static const char *n[] = {"Generic",    "NearlyFlat", "NearlyFolded", "SkinnyWings",
                            "ShortHinge", "SkinnyFlat", "SkinnyFolded"};
  return n[int(c)];
}
constexpr Category kAllCategories[] = {
    Category::Generic,    Category::NearlyFlat, Category::NearlyFolded, Category::SkinnyWings,
    Category::ShortHinge, Category::SkinnyFlat, Category::SkinnyFolded};

struct Hinge {
  Vec12 x;
  double theta; // the constructed angle (before the rigid motion and scaling)
  double scale;
};

inline Mat3 random_rotation(std::mt19937_64 &rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// Canonical hinge: x1 = 0, x2 = (0, L, 0), x0 = (-h0, y0, 0) and x3 = (h3 cos th, y3, -h3 sin th)
// (so th > 0 is a mountain fold seen from +z, where both normals point when flat); then a
// random rotation, a scale 10^U(-6, 6) (unless scaled = false) and a translation of the order
// of the stencil.
inline Hinge random_hinge(std::mt19937_64 &rng, Category cat, bool scaled = true) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto u = [&](double a, double b) { return a + (b - a) * U(rng); };
  auto sgn = [&] { return U(rng) < 0.5 ? -1.0 : 1.0; };
  double L = 1.0, h0 = u(0.3, 1.5), h3 = u(0.3, 1.5), y0 = u(-0.3, 1.3), y3 = u(-0.3, 1.3);
  double th = u(-M_PI + 0.05, M_PI - 0.05);
  const double flats[] = {0.0, 1e-12, 1e-8};
  auto flat = [&] { return sgn() * flats[std::uniform_int_distribution<int>(0, 2)(rng)]; };
  auto folded = [&] { return sgn() * (M_PI - std::pow(10.0, -u(2.0, 8.0))); };
  auto skinny = [&] {
    const int w = std::uniform_int_distribution<int>(0, 2)(rng); // x0, x3 or both
    if (w != 1) h0 = 1e-3;
    if (w != 0) h3 = 1e-3;
  };
  switch (cat) {
  case Category::Generic:
    break;
  case Category::NearlyFlat:
    th = flat();
    break;
  case Category::NearlyFolded:
    th = folded();
    break;
  case Category::SkinnyWings:
    skinny();
    break;
  case Category::ShortHinge:
    L = 1e-3;
    y0 = u(-0.5, 0.5);
    y3 = u(-0.5, 0.5);
    break;
  case Category::SkinnyFlat:
    skinny();
    th = flat();
    break;
  case Category::SkinnyFolded:
    skinny();
    th = folded();
    break;
  }
  Eigen::Matrix<double, 3, 4> P;
  P.col(0) << -h0, y0, 0.0;
  P.col(1) << 0.0, 0.0, 0.0;
  P.col(2) << 0.0, L, 0.0;
  P.col(3) << h3 * std::cos(th), y3, -h3 * std::sin(th);
  Hinge h;
  h.theta = th;
  h.scale = scaled ? std::pow(10.0, u(-6.0, 6.0)) : 1.0;
  const Mat3 R = random_rotation(rng);
  const Vec3 t(u(-1, 1), u(-1, 1), u(-1, 1));
  for (int i = 0; i < 4; ++i)
    h.x.segment<3>(3 * i) = h.scale * (R * P.col(i) + t);
  return h;
}

// Smallest length feature of a hinge: min(l0, h0, h~0).
inline double feature_length(const Vec12 &x) {
  const Vec3 x0 = x.segment<3>(0), x1 = x.segment<3>(3), x2 = x.segment<3>(6), x3 = x.segment<3>(9);
  const double l0 = (x2 - x1).norm();
  const double A = (x1 - x0).cross(x2 - x0).norm(), At = (x2 - x3).cross(x1 - x3).norm();
  return std::min(l0, std::min(A, At) / l0);
}

// max|A - B| / max|B|
template <class A, class B> inline double rel_err(const A &a, const B &b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

} // namespace tk
