// Finite differences in __float128 (tests only). Inputs are double stencils, converted exactly;
// steps and differences are taken in quad precision, so the truncation and round-off floors are
// far below double's epsilon (docs/theory/hinge_angle.md, "How it is verified").
#pragma once

#include <array>

#include <Eigen/Core>

#include "kernel_reference.hpp"

namespace tk {

template <int N> using QArr = std::array<quad, N>;
template <int N> inline QArr<N> to_quad(const Eigen::Matrix<double, N, 1> &x) {
  QArr<N> q;
  for (int i = 0; i < N; ++i)
    q[i] = x[i];
  return q;
}

// Central differences of a scalar f(const quad *): g_k = (f(x + h e_k) - f(x - h e_k)) / 2h.
// wrap: differences taken modulo 2 pi (for theta, which jumps at +-pi).
template <int N, class F>
inline Eigen::Matrix<double, N, 1> fd_grad(F f, const QArr<N> &x, quad h, bool wrap) {
  Eigen::Matrix<double, N, 1> g;
  for (int k = 0; k < N; ++k) {
    QArr<N> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    quad d = f(xp.data()) - f(xm.data());
    if (wrap) d = ref_wrap(d);
    g[k] = double(d / (2 * h));
  }
  return g;
}

// Central differences of a vector function gfun(const quad *, quad *out) (column k = d/dx_k).
template <int N, int M, class G>
inline Eigen::Matrix<double, M, N> fd_jac(G gfun, const QArr<N> &x, quad h) {
  Eigen::Matrix<double, M, N> J;
  for (int k = 0; k < N; ++k) {
    QArr<N> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    QArr<M> gp, gm;
    gfun(xp.data(), gp.data());
    gfun(xm.data(), gm.data());
    for (int i = 0; i < M; ++i)
      J(i, k) = double((gp[i] - gm[i]) / (2 * h));
  }
  return J;
}

// Second differences of a scalar f alone:
// H_ij = [f(x+h_i+h_j) - f(x+h_i-h_j) - f(x-h_i+h_j) + f(x-h_i-h_j)] / 4h^2 (i = j included).
// wrap: every value is taken relative to f(x) modulo 2 pi.
template <int N, class F>
inline Eigen::Matrix<double, N, N> fd_hess(F f, const QArr<N> &x, quad h, bool wrap) {
  const quad f0 = f(x.data());
  auto fv = [&](int i, int si, int j, int sj) {
    QArr<N> y = x;
    y[i] += si * h;
    y[j] += sj * h;
    quad d = f(y.data()) - f0;
    return wrap ? ref_wrap(d) : d;
  };
  Eigen::Matrix<double, N, N> H;
  for (int i = 0; i < N; ++i)
    for (int j = i; j < N; ++j) {
      const quad v = fv(i, 1, j, 1) - fv(i, 1, j, -1) - fv(i, -1, j, 1) + fv(i, -1, j, -1);
      H(i, j) = H(j, i) = double(v / (4 * h * h));
    }
  return H;
}

} // namespace tk
