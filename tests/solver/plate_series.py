#!/usr/bin/env python3
"""Kirchhoff square plates under a uniform load, by series: the exact moments that the moment
tests compare with (Timoshenko's tables give three digits).

    plate_series.py            prints the center deflection and moments (q = D = a = 1)

Square of side 1 centred at the origin, load q = 1, D = 1. Simply supported: Levy's single series
(Timoshenko & Woinowsky-Krieger section 30). Clamped: the simply supported plate plus the
deflections of symmetric edge moments on x = +-1/2 and y = +-1/2 (Levy series in cos(m pi x) and
cos(n pi y), m, n odd), whose amplitudes make the edge slopes vanish, projected on cos(m pi s)
(Timoshenko section 44, solved here as a linear system with N terms instead of by hand).
clamped_point_center: the clamped square under a central point load the same way (the simply
supported plate's Navier series and the edge moments for its slopes): 0.00561202 P a^2/D.
Checks: w_center = 0.00406235 (simply supported) and 0.00126532 (clamped) q a^4/D, the values of
docs/benchmarks.md section 1. Results with N = 100: simply supported M_x = M_y = 0.0478864 q a^2
at the center; clamped 0.0229051 q a^2 at the center and M_x = -0.0513337 q a^2 at the middle of
an edge (Timoshenko's table: 0.0479, 0.0231, -0.0513).
"""
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # tiny products; threads only thrash
import numpy as np  # noqa: E402


def _scaled(z, a):
    """sinh(z) / cosh(a) and cosh(z) / cosh(a) without overflow (|z| <= a)."""
    e = np.exp(-2 * a)
    return ((np.exp(z - a) - np.exp(-z - a)) / (1 + e), (np.exp(z - a) + np.exp(-z - a)) / (1 + e))


class SquarePlate:
    """w(x, y) and its second derivatives, (x, y) in [-1/2, 1/2]^2, q = D = 1."""

    def __init__(self, support, nu, N=100):
        if support not in ("simply_supported", "clamped"):
            raise ValueError(f"support {support!r}: simply_supported or clamped")
        self.nu = nu
        m = np.arange(1, 2 * N, 2).astype(float)
        self.m, self.al = m, m * np.pi / 2
        self.c = 4 * (-1) ** ((m - 1) / 2) / (np.pi ** 5 * m ** 5)
        self.b = np.zeros_like(m)
        if support == "clamped":
            self.b = self._edge_moments()

    def _G(self, t):
        """(T sinh T - al tanh al cosh T) / cosh al, T = m pi t, and its second derivative (t a
        number: one value per m; t an array: rows m, columns t)."""
        al = self.al if np.ndim(t) == 0 else self.al[:, None]
        T = (self.m * np.pi * t) if np.ndim(t) == 0 else np.pi * np.outer(self.m, t)
        s, k = _scaled(np.abs(T), al)
        s = s * np.sign(T)
        kt = al * np.tanh(al)
        mp2 = ((self.m * np.pi) ** 2) if np.ndim(t) == 0 else ((self.m * np.pi) ** 2)[:, None]
        return T * s - kt * k, mp2 * (2 * k + T * s - kt * k)

    def _edge_moments(self):
        m, al = self.m, self.al
        xg, wg = np.polynomial.legendre.leggauss(1000)
        xg, wg = 0.5 * xg, 0.5 * wg
        g = self._G(xg)[0]  # (n, quadrature points)
        I = 2 * (np.cos(np.pi * np.outer(m, xg)) * wg) @ g.T  # projections on cos(m pi x)
        sech2 = np.exp(-2 * al) * 4 / (1 + np.exp(-2 * al)) ** 2  # 1 / cosh^2
        diag = m * np.pi * (np.tanh(al) + al * sech2)
        rhs = -self.c * (m * np.pi / 2) * (al * sech2 - np.tanh(al))
        A = np.diag(diag) - (m * np.pi * (-1) ** ((m - 1) / 2))[None, :] * I
        return np.linalg.solve(A, rhs)

    def derivatives(self, x, y):
        """w, w_xx, w_yy at (x, y)."""
        mp, al, c, b = self.m * np.pi, self.al, self.c, self.b
        Y = mp * y
        sY, kY = _scaled(np.abs(Y), al)
        sY = sY * np.sign(Y)
        P, Q = (al * np.tanh(al) + 2) / 2, 0.5  # times 1 / cosh al, folded into sY, kY
        F = 1 - P * kY + Q * Y * sY
        Fyy = mp ** 2 * (-P * kY + Q * (2 * kY + Y * sY))
        cx, cy = np.cos(mp * x), np.cos(mp * y)
        gy, gyy = self._G(y)
        gx, gxx = self._G(x)
        w = np.sum(c * cx * F + b * cx * gy + b * cy * gx)
        wxx = np.sum(-c * mp ** 2 * cx * F - b * mp ** 2 * cx * gy + b * cy * gxx)
        wyy = np.sum(c * cx * Fyy + b * cx * gyy - b * mp ** 2 * cy * gx)
        return w, wxx, wyy

    def moments(self, x, y):
        """M_x, M_y (sagging positive: M = -D (w_,xx + nu w_,yy), ...)."""
        _, wxx, wyy = self.derivatives(x, y)
        return -(wxx + self.nu * wyy), -(wyy + self.nu * wxx)


def clamped_point_center(nu, N=100, terms=20000):
    """The clamped square's center deflection under a central point load P (times P a^2 / D): the
    simply supported plate's Navier series (terms odd m, n up to 2 terms) plus the edge moments
    of SquarePlate's system with the point load's edge slopes as its right-hand side. N = 50,
    100, 200 agree to 1e-11: 0.00561202 (Timoshenko's table: 0.0056)."""
    p = SquarePlate("simply_supported", nu, N=N)
    m, al = p.m, p.al
    n = np.arange(1, 2 * terms, 2).astype(float)
    sn = (-1.0) ** ((n - 1) / 2)
    # w_ss = sum 4 cos(m pi x) cos(n pi y) / (pi^4 (m^2 + n^2)^2); its slope at y = 1/2 per m.
    theta = np.array([np.sum(4 / (np.pi ** 4 * (mm * mm + n * n) ** 2) * (-n * np.pi * sn))
                      for mm in m])
    xg, wg = np.polynomial.legendre.leggauss(1000)
    xg, wg = 0.5 * xg, 0.5 * wg
    g = p._G(xg)[0]
    I = 2 * (np.cos(np.pi * np.outer(m, xg)) * wg) @ g.T
    sech2 = np.exp(-2 * al) * 4 / (1 + np.exp(-2 * al)) ** 2
    A = np.diag(m * np.pi * (np.tanh(al) + al * sech2)) - (
        m * np.pi * (-1) ** ((m - 1) / 2))[None, :] * I
    b = np.linalg.solve(A, -theta)
    w_ss = sum(np.sum(4 / (np.pi ** 4 * (mm * mm + n * n) ** 2)) for mm in n)
    return w_ss + 2 * np.sum(b * p._G(0.0)[0])


if __name__ == "__main__":
    for support in ("simply_supported", "clamped"):
        p = SquarePlate(support, 0.3)
        w = p.derivatives(0, 0)[0]
        mc = p.moments(0, 0)
        me = p.moments(0.5, 0)
        print(f"{support}: w_center {w:.8f} q a^4/D, center M_x {mc[0]:.7f} M_y {mc[1]:.7f}, "
              f"edge middle M_x {me[0]:.7f} M_y {me[1]:.7f} q a^2")
    print(f"clamped, central point load: w_center {clamped_point_center(0.3):.8f} P a^2/D")
