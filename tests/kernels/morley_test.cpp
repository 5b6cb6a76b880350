// Tests of the edge-director ("morley") bending kernel (midedge.hpp, morley_bending): the closed
// form gradient and Hessian (21 dofs: 18 coordinates and the 3 edge angles) against a Jet2<21>
// forward-AD reference, __float128 finite differences of a reference energy and double finite
// differences of the kernel itself, over random stencils (generic, nearly flat, nearly folded,
// skinny triangle, skinny flaps; scales 1e-3..1e3), every combination of edge kinds, random
// signs s_i and edge angles phi_i; exact zeros of the dropped dofs; agreement with
// midedge_bending at phi = 0; zero energy at rest; rigid-motion invariance; and the patch test on
// a jittered irregular mesh (constant curvature reproduced after minimising over the edge angles,
// which the averaged midedge model does not do on that mesh).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "midedge_reference.hpp"
#include "quad_fd.hpp"
#include "thinshell/kernels/hinge_angle.hpp"
#include "thinshell/kernels/midedge.hpp"

using namespace tk;
using thinshell::kernels::EdgeKind;
using thinshell::kernels::Mat18;
using thinshell::kernels::Mat21;
using thinshell::kernels::midedge_bending;
using thinshell::kernels::midedge_rest;
using thinshell::kernels::midedge_second_form;
using thinshell::kernels::MidedgeRest;
using thinshell::kernels::morley_bending;
using thinshell::kernels::morley_second_form;
using thinshell::kernels::Vec18;
using thinshell::kernels::Vec21;

namespace {

using Signs = std::array<double, 3>;

// Reference energy on any scalar type, literally as in docs/theory/midedge.md: y = [x (18);
// phi (3)], theta by the determinant form of kernel_reference.hpp, h = |N| / l, II = 2 h
// sin(alpha) with alpha = theta / 2 + s phi (Interior), s phi (Free), theta (Fixed); W by
// ref_energy_of_II.
template <class T>
T ref_morley(const T *y, const Signs &sg, const MidedgeRest &r, const Kinds &kinds, double E,
             double nu, double t) {
  T II[3];
  for (int i = 0; i < 3; ++i) {
    const int blk[4] = {i, (i + 1) % 3, (i + 2) % 3, 3 + i};
    T s[12];
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d)
        s[3 * a + d] = y[3 * blk[a] + d];
    const V3<T> x0 = vtx(s, 0), x1 = vtx(s, 1), x2 = vtx(s, 2);
    const V3<T> N = crs(sub(x1, x0), sub(x2, x0)), e = sub(x2, x1);
    const T h = sqrt(dot(N, N)) / sqrt(dot(e, e));
    T alpha;
    if (kinds[i] == EdgeKind::Interior)
      alpha = T(0.5) * ref_theta(s) + T(sg[i]) * y[18 + i];
    else if (kinds[i] == EdgeKind::Free)
      alpha = T(sg[i]) * y[18 + i];
    else
      alpha = ref_theta(s);
    II[i] = T(2) * h * sin(alpha);
  }
  return ref_energy_of_II(II, r, E, nu, t);
}

// Mask of the dofs the kernel differentiates: 0 for the flaps of Free and Fixed edges and for the
// edge angles of Fixed edges.
Vec21 dof_mask(const Kinds &k) {
  Vec21 m = Vec21::Ones();
  for (int i = 0; i < 3; ++i) {
    if (k[i] != EdgeKind::Interior) m.segment<3>(9 + 3 * i).setZero();
    if (k[i] == EdgeKind::Fixed) m[18 + i] = 0.0;
  }
  return m;
}

struct Case {
  Vec18 x;
  Eigen::Vector3d phi;
  Signs s;
  MidedgeRest r;
  Kinds k;
  double E, nu, t, scale, feature;
};

Case random_case(std::mt19937_64 &rng, const Kinds &k, Shape shape) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Case c;
  c.k = k;
  c.scale = std::pow(10.0, -3.0 + 6.0 * U(rng));
  c.x = random_stencil(rng, c.scale, shape, 2.5, &c.feature);
  for (int i = 0; i < 3; ++i) {
    c.phi[i] = -0.5 + U(rng);
    c.s[i] = U(rng) < 0.5 ? -1.0 : 1.0;
  }
  c.r = midedge_rest(random_stencil(rng, c.scale, Shape::Generic, 1.0), k);
  c.E = std::pow(10.0, 3.0 * U(rng));
  c.nu = 0.49 * U(rng);
  c.t = c.scale * (0.01 + 0.1 * U(rng));
  return c;
}

Vec21 pack(const Case &c) {
  Vec21 y;
  y << c.x, c.phi;
  return y;
}

Jet2<21> jet_energy(const Case &c) {
  const Vec21 y = pack(c);
  Jet2<21> yj[21];
  for (int i = 0; i < 21; ++i)
    yj[i] = Jet2<21>::variable(y[i], i);
  return ref_morley(yj, c.s, c.r, c.k, c.E, c.nu, c.t);
}

// The rows and columns the kernel must leave exactly zero.
void expect_masked_zero(const Vec21 &g, const Mat21 &H, const Kinds &k, const std::string &what) {
  const Vec21 m = dof_mask(k);
  for (int j = 0; j < 21; ++j) {
    if (m[j] != 0.0) continue;
    ASSERT_EQ(g[j], 0.0) << what << " dof " << j;
    ASSERT_EQ(H.row(j).cwiseAbs().maxCoeff(), 0.0) << what << " row " << j;
    ASSERT_EQ(H.col(j).cwiseAbs().maxCoeff(), 0.0) << what << " col " << j;
  }
}

} // namespace

// Closed form against forward AD (Jet2<21>) of the independent reference energy, every kind
// combination and shape; dropped dofs exactly zero; energy-only and gradient-only calls agree.
TEST(Morley, MatchesJetReference) {
  std::mt19937_64 rng(801);
  double worst_e = 0, worst_g = 0, worst_h = 0;
  for (const Kinds &k : all_kinds())
    for (Shape sh : kShapes)
      for (int rep = 0; rep < 2; ++rep) {
        const Case c = random_case(rng, k, sh);
        Vec21 g;
        Mat21 H;
        const double W = morley_bending(c.x, c.phi, c.s, c.r, k, c.E, c.nu, c.t, &g, &H);
        const Jet2<21> J = jet_energy(c);
        const Vec21 m = dof_mask(k);
        const Vec21 gj = J.g.cwiseProduct(m);
        const Mat21 Hj = J.H.cwiseProduct(m * m.transpose());
        const double ee = std::abs(W - J.v) / std::abs(J.v), eg = rel_err(g, gj),
                     eh = rel_err(H, Hj);
        worst_e = std::max(worst_e, ee);
        worst_g = std::max(worst_g, eg);
        worst_h = std::max(worst_h, eh);
        const std::string what = kinds_name(k) + " " + shape_name(sh);
        ASSERT_LT(ee, 1e-12) << what;
        ASSERT_LT(eg, 1e-12) << what;
        ASSERT_LT(eh, 1e-12) << what;
        expect_masked_zero(g, H, k, what);
        ASSERT_EQ((H - H.transpose()).cwiseAbs().maxCoeff(), 0.0) << what;
        Vec21 g2;
        ASSERT_EQ(morley_bending(c.x, c.phi, c.s, c.r, k, c.E, c.nu, c.t, nullptr, nullptr), W);
        ASSERT_EQ(morley_bending(c.x, c.phi, c.s, c.r, k, c.E, c.nu, c.t, &g2, nullptr), W);
        ASSERT_EQ((g2 - g).cwiseAbs().maxCoeff(), 0.0) << what;
      }
  std::printf("  vs Jet2<21>: worst rel err energy %.2e gradient %.2e Hessian %.2e\n", worst_e,
              worst_g, worst_h);
}

// Gradient against __float128 central differences of the reference energy, Hessian against
// __float128 second differences of it. The edge angles are differenced as lengths psi = scale *
// phi so that one step suits all 21 dofs (truncation ~ (step / feature)^2, far below double eps).
TEST(Morley, MatchesQuadFiniteDifferences) {
  std::mt19937_64 rng(802);
  double worst_g = 0, worst_h = 0;
  const std::vector<Kinds> ks = all_kinds();
  for (size_t ik = 0; ik < ks.size(); ++ik) {
    const Kinds &k = ks[ik];
    const Shape sh = kShapes[ik % 5];
    const Case c = random_case(rng, k, sh);
    Vec21 g;
    Mat21 H;
    morley_bending(c.x, c.phi, c.s, c.r, k, c.E, c.nu, c.t, &g, &H);
    const quad L = c.scale;
    auto f = [&](const quad *q) {
      quad y[21];
      for (int j = 0; j < 21; ++j)
        y[j] = j < 18 ? q[j] : q[j] / L;
      return ref_morley(y, c.s, c.r, k, c.E, c.nu, c.t);
    };
    Vec21 y = pack(c);
    y.tail<3>() *= c.scale;
    const QArr<21> yq = to_quad<21>(y);
    const double hx = c.scale * c.feature;
    Vec21 D = Vec21::Ones(); // d psi / d phi on the edge angles
    D.tail<3>().setConstant(c.scale);
    const Vec21 m = dof_mask(k);
    const Vec21 gf = fd_grad<21>(f, yq, quad(1e-10) * hx, false).cwiseProduct(D).cwiseProduct(m);
    const Mat21 Hf = fd_hess<21>(f, yq, quad(1e-8) * hx, false)
                         .cwiseProduct(D * D.transpose())
                         .cwiseProduct(m * m.transpose());
    const double eg = rel_err(g, gf), eh = rel_err(H, Hf);
    worst_g = std::max(worst_g, eg);
    worst_h = std::max(worst_h, eh);
    EXPECT_LT(eg, 1e-11) << kinds_name(k) << " " << shape_name(sh);
    EXPECT_LT(eh, 1e-11) << kinds_name(k) << " " << shape_name(sh);
  }
  std::printf("  vs quad FD: worst rel err gradient %.2e Hessian %.2e\n", worst_g, worst_h);
}

// The kernel alone: gradient vs double central differences of its energy, Hessian vs double
// central differences of its gradient (coordinate step 1e-5 of the smallest feature, edge-angle
// step 1e-5: truncation ~1e-10, round-off ~1e-11 / feature).
TEST(Morley, MatchesDoubleFiniteDifferencesOfItself) {
  std::mt19937_64 rng(803);
  double worst_g = 0, worst_h = 0;
  for (const Kinds &k : all_kinds())
    for (Shape sh : kShapes) {
      const Case c = random_case(rng, k, sh);
      Vec21 g;
      Mat21 H;
      morley_bending(c.x, c.phi, c.s, c.r, k, c.E, c.nu, c.t, &g, &H);
      const Vec21 m = dof_mask(k);
      Vec21 gf;
      Mat21 Hf;
      for (int j = 0; j < 21; ++j) {
        const double h = j < 18 ? 1e-5 * c.scale * c.feature : 1e-5;
        Vec18 xp = c.x, xm = c.x;
        Eigen::Vector3d pp = c.phi, pm = c.phi;
        if (j < 18) {
          xp[j] += h;
          xm[j] -= h;
        } else {
          pp[j - 18] += h;
          pm[j - 18] -= h;
        }
        Vec21 gp, gm;
        const double Wp = morley_bending(xp, pp, c.s, c.r, k, c.E, c.nu, c.t, &gp, nullptr);
        const double Wm = morley_bending(xm, pm, c.s, c.r, k, c.E, c.nu, c.t, &gm, nullptr);
        gf[j] = m[j] * (Wp - Wm) / (2 * h);
        Hf.col(j) = m[j] * (gp - gm) / (2 * h);
      }
      const double eg = rel_err(g, gf), eh = rel_err(H, Hf);
      worst_g = std::max(worst_g, eg);
      worst_h = std::max(worst_h, eh);
      EXPECT_LT(eg, 1e-6) << kinds_name(k) << " " << shape_name(sh);
      EXPECT_LT(eh, 1e-6) << kinds_name(k) << " " << shape_name(sh);
    }
  std::printf("  vs double FD: worst rel err gradient %.2e Hessian %.2e\n", worst_g, worst_h);
}

// At phi = 0 the edge-director energy, its coordinate gradient and its 18 x 18 coordinate Hessian
// are midedge_bending's (Free edges included: there II_i = 2 h sin(s phi) and its coordinate
// derivatives vanish at phi = 0).
TEST(Morley, EqualsMidedgeAtZeroEdgeAngles) {
  std::mt19937_64 rng(804);
  double worst_e = 0, worst_g = 0, worst_h = 0;
  for (const Kinds &k : all_kinds())
    for (Shape sh : kShapes) {
      Case c = random_case(rng, k, sh);
      c.phi.setZero();
      Vec21 g;
      Mat21 H;
      Vec18 g18;
      Mat18 H18;
      const double W = morley_bending(c.x, c.phi, c.s, c.r, k, c.E, c.nu, c.t, &g, &H);
      const double W18 = midedge_bending(c.x, c.r, k, c.E, c.nu, c.t, &g18, &H18);
      if (W18 == 0.0) { // all Free: no bending at phi = 0
        ASSERT_EQ(W, 0.0);
        ASSERT_EQ(g.head<18>().cwiseAbs().maxCoeff(), 0.0);
        ASSERT_EQ((H.topLeftCorner<18, 18>().cwiseAbs().maxCoeff()), 0.0);
        continue;
      }
      const double ee = std::abs(W - W18) / std::abs(W18);
      const double eg = rel_err(Vec18(g.head<18>()), g18);
      const double eh = rel_err(Mat18(H.topLeftCorner<18, 18>()), H18);
      worst_e = std::max(worst_e, ee);
      worst_g = std::max(worst_g, eg);
      worst_h = std::max(worst_h, eh);
      EXPECT_LT(ee, 1e-14) << kinds_name(k) << " " << shape_name(sh);
      EXPECT_LT(eg, 1e-14) << kinds_name(k) << " " << shape_name(sh);
      EXPECT_LT(eh, 1e-14) << kinds_name(k) << " " << shape_name(sh);
      EXPECT_EQ(morley_second_form(c.x, c.phi, c.s, k), midedge_second_form(c.x, k));
    }
  std::printf("  morley(phi = 0) vs midedge: worst rel diff energy %.2e gradient %.2e Hessian "
              "%.2e\n",
              worst_e, worst_g, worst_h);
}

// At rest (x = rest stencil, phi = 0): zero energy and gradient, exactly symmetric positive
// semi-definite Hessian.
TEST(Morley, ZeroAtRest) {
  std::mt19937_64 rng(805);
  for (const Kinds &k : all_kinds())
    for (Shape sh : kShapes) {
      const double scale = std::pow(10.0, -3.0 + 6.0 * std::uniform_real_distribution<>()(rng));
      const Vec18 X = random_stencil(rng, scale, sh);
      const MidedgeRest r = midedge_rest(X, k);
      const Signs s = {1.0, -1.0, 1.0};
      Vec21 g;
      Mat21 H;
      const double W =
          morley_bending(X, Eigen::Vector3d::Zero(), s, r, k, 1e3, 0.3, 0.01 * scale, &g, &H);
      EXPECT_EQ(W, 0.0) << kinds_name(k) << " " << shape_name(sh);
      EXPECT_EQ(g.cwiseAbs().maxCoeff(), 0.0) << kinds_name(k) << " " << shape_name(sh);
      EXPECT_EQ((H - H.transpose()).cwiseAbs().maxCoeff(), 0.0);
      const Eigen::SelfAdjointEigenSolver<Mat21> es(H);
      EXPECT_GE(es.eigenvalues().minCoeff(), -1e-12 * es.eigenvalues().cwiseAbs().maxCoeff())
          << kinds_name(k) << " " << shape_name(sh);
    }
}

// Rotating and translating the whole stencil (edge angles are relative to the averaged director,
// hence unchanged) leaves W invariant; the coordinate gradient and Hessian rotate with it, the
// edge-angle parts are invariant. The coordinate gradient is orthogonal to infinitesimal rigid
// motions when no Fixed ghost is dropped.
TEST(Morley, RigidMotionInvariance) {
  std::mt19937_64 rng(806);
  for (const Kinds &k : all_kinds())
    for (Shape sh : {Shape::Generic, Shape::Flat, Shape::SkinnyTriangle}) {
      const Case c = random_case(rng, k, sh);
      const Mat3 R = random_rotation(rng);
      const Vec3 tr = c.scale * Vec3(0.3, -0.7, 1.1);
      Vec18 y;
      for (int i = 0; i < 6; ++i)
        y.segment<3>(3 * i) = R * c.x.segment<3>(3 * i) + tr;
      Vec21 gx, gy;
      Mat21 Hx, Hy;
      const double Wx = morley_bending(c.x, c.phi, c.s, c.r, k, c.E, c.nu, c.t, &gx, &Hx);
      const double Wy = morley_bending(y, c.phi, c.s, c.r, k, c.E, c.nu, c.t, &gy, &Hy);
      const std::string what = kinds_name(k) + " " + shape_name(sh);
      EXPECT_NEAR(Wy, Wx, 1e-12 * std::abs(Wx)) << what;
      Mat21 Rb = Mat21::Identity();
      for (int i = 0; i < 6; ++i)
        Rb.block<3, 3>(3 * i, 3 * i) = R;
      const double tol = sh == Shape::SkinnyTriangle ? 1e-9 : 1e-11;
      EXPECT_LT(rel_err(gy, Vec21(Rb * gx)), tol) << what;
      EXPECT_LT(rel_err(Hy, Mat21(Rb * Hx * Rb.transpose())), tol) << what;
      bool fixed = false;
      for (EdgeKind e : k)
        fixed |= e == EdgeKind::Fixed;
      if (!fixed) {
        Vec3 sum = Vec3::Zero(), mom = Vec3::Zero();
        for (int i = 0; i < 6; ++i) {
          sum += gx.segment<3>(3 * i);
          mom += c.x.segment<3>(3 * i).cross(gx.segment<3>(3 * i));
        }
        const double gn = gx.head<18>().norm();
        EXPECT_LT(sum.norm(), tol * gn) << what;
        EXPECT_LT(mom.norm(), tol * gn * c.scale) << what;
      }
    }
}

// ---------------------------------------------------------------------------------------------
// Patch test on a planar triangle mesh.
namespace {

// An n x n grid of squares on [-1/2, 1/2]^2 split into ccw triangles, diagonals alternating in a
// checkerboard (or all the same way), interior vertices moved by up to jitter * h in a random
// direction. Per triangle: the flap (the neighbour's opposite vertex, -1 on the boundary), the
// global edge of each local edge i = (q_{i+1}, q_{i+2}) and the sign s_i = +1 if the triangle runs
// edge i from the lower vertex index to the higher, -1 otherwise.
struct PatchMesh {
  double h;
  std::vector<Eigen::Vector2d> p;
  std::vector<bool> boundary_vertex;
  std::vector<std::array<int, 3>> tri, flap, edge;
  std::vector<Signs> sign;
  std::vector<std::array<int, 2>> edge_vertices;
  std::vector<int> edge_triangles; // 1 (boundary) or 2
};

PatchMesh grid_mesh(int n, double jitter, bool alternate, unsigned seed) {
  PatchMesh m;
  m.h = 1.0 / n;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto vid = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      Eigen::Vector2d p(i * m.h - 0.5, j * m.h - 0.5);
      const bool b = i == 0 || j == 0 || i == n || j == n;
      if (!b && jitter > 0) {
        const double r = jitter * m.h * U(rng), a = 2 * M_PI * U(rng);
        p += r * Eigen::Vector2d(std::cos(a), std::sin(a));
      }
      m.p.push_back(p);
      m.boundary_vertex.push_back(b);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = vid(i, j), b = vid(i + 1, j), c = vid(i, j + 1), d = vid(i + 1, j + 1);
      if (!alternate || (i + j) % 2 == 0) {
        m.tri.push_back({a, b, d});
        m.tri.push_back({a, d, c});
      } else {
        m.tri.push_back({a, b, c});
        m.tri.push_back({b, d, c});
      }
    }
  std::map<std::pair<int, int>, int> id;
  std::vector<std::vector<std::pair<int, int>>> users; // (triangle, local edge) per edge
  m.flap.resize(m.tri.size());
  m.edge.resize(m.tri.size());
  m.sign.resize(m.tri.size());
  for (size_t t = 0; t < m.tri.size(); ++t)
    for (int i = 0; i < 3; ++i) {
      const int u = m.tri[t][(i + 1) % 3], v = m.tri[t][(i + 2) % 3];
      const std::pair<int, int> key(std::min(u, v), std::max(u, v));
      auto it = id.find(key);
      if (it == id.end()) {
        it = id.emplace(key, int(m.edge_vertices.size())).first;
        m.edge_vertices.push_back({key.first, key.second});
        users.emplace_back();
      }
      m.edge[t][i] = it->second;
      m.sign[t][i] = u < v ? 1.0 : -1.0;
      users[it->second].emplace_back(int(t), i);
    }
  for (size_t t = 0; t < m.tri.size(); ++t)
    m.flap[t] = {-1, -1, -1};
  for (const auto &us : users) {
    m.edge_triangles.push_back(int(us.size()));
    if (us.size() == 2) {
      const auto [t0, i0] = us[0];
      const auto [t1, i1] = us[1];
      m.flap[t0][i0] = m.tri[t1][i1];
      m.flap[t1][i1] = m.tri[t0][i0];
    }
  }
  return m;
}

// How the boundary edges are held (all vertices are prescribed in every case):
//   Clamped:   Fixed edges whose ghost wing lies in the exact tangent plane at the edge midpoint
//              (the clamp director is the exact normal there; flat ghost in the rest stencil).
//   FreeExact: Free edges with the edge angle prescribed so that the director is the exact normal.
//   FreeOpen:  Free edges with the edge angle unknown too (natural condition: zero moment M_nn).
enum class Boundary { Clamped, FreeExact, FreeOpen };

// The surface z = p^T H p / 2 over the mesh.
struct Patch {
  const PatchMesh &m;
  Eigen::Matrix2d H;
  Boundary bc;
  std::vector<Vec3> X, X0; // current and rest (flat) vertex positions
  Vec3 lift(const Eigen::Vector2d &p, bool flat) const {
    return Vec3(p.x(), p.y(), flat ? 0.0 : 0.5 * p.dot(H * p));
  }
  Patch(const PatchMesh &mesh, const Eigen::Matrix2d &Hc, Boundary b) : m(mesh), H(Hc), bc(b) {
    for (const auto &p : m.p) {
      X.push_back(lift(p, false));
      X0.push_back(lift(p, true));
    }
  }
  Kinds kinds(int t) const {
    Kinds k;
    for (int i = 0; i < 3; ++i)
      k[i] = m.flap[t][i] >= 0         ? EdgeKind::Interior
             : bc == Boundary::Clamped ? EdgeKind::Fixed
                                       : EdgeKind::Free;
    return k;
  }
  // The exact unit normal (-grad z, 1) / |.| at p (flat: e_z).
  Vec3 normal(const Eigen::Vector2d &p, bool flat) const {
    if (flat) return Vec3(0, 0, 1);
    const Eigen::Vector2d g = H * p;
    return Vec3(-g.x(), -g.y(), 1.0).normalized();
  }
  // Stencil of triangle t; a boundary edge gets a ghost wing in the exact tangent plane at its
  // midpoint, pointing away from the triangle (for a quadratic surface the chord is perpendicular
  // to the exact normal at its midpoint, so that plane contains the edge).
  Vec18 stencil(int t, bool flat) const {
    const std::vector<Vec3> &P = flat ? X0 : X;
    Vec18 x;
    for (int j = 0; j < 3; ++j)
      x.segment<3>(3 * j) = P[m.tri[t][j]];
    for (int i = 0; i < 3; ++i) {
      if (m.flap[t][i] >= 0) {
        x.segment<3>(9 + 3 * i) = P[m.flap[t][i]];
        continue;
      }
      const Vec3 a = P[m.tri[t][(i + 1) % 3]], b = P[m.tri[t][(i + 2) % 3]];
      const Vec3 mid = 0.5 * (a + b);
      const Vec3 nrm =
          normal(0.5 * (m.p[m.tri[t][(i + 1) % 3]] + m.p[m.tri[t][(i + 2) % 3]]), flat);
      Vec3 w = nrm.cross(b - a).normalized();
      if (w.dot(P[m.tri[t][i]] - mid) > 0) w = -w;
      x.segment<3>(9 + 3 * i) = mid + 0.7 * (b - a).norm() * w;
    }
    return x;
  }
  // The Free boundary edge angle that makes edge i's director the exact normal: II_i = 2 (mid_i -
  // q_i) . m_i = 2 h_i sin(s_i phi_i).
  double exact_free_phi(int t, int i) const {
    const Vec3 q = X[m.tri[t][i]], a = X[m.tri[t][(i + 1) % 3]], b = X[m.tri[t][(i + 2) % 3]];
    const Vec3 mid = 0.5 * (a + b);
    const Vec3 nrm = normal(0.5 * (m.p[m.tri[t][(i + 1) % 3]] + m.p[m.tri[t][(i + 2) % 3]]), false);
    const double h = (a - q).cross(b - q).norm() / (b - a).norm();
    return m.sign[t][i] * std::asin((mid - q).dot(nrm) / h);
  }
  // The exact second fundamental form -E^T H E in the edge basis, E = [p1 - p0, p2 - p0] the
  // triangle's edges projected to the xy plane (= its rest edges: x and y are not deformed).
  Eigen::Matrix2d exact_b(int t) const {
    Eigen::Matrix2d E;
    E.col(0) = m.p[m.tri[t][1]] - m.p[m.tri[t][0]];
    E.col(1) = m.p[m.tri[t][2]] - m.p[m.tri[t][0]];
    return -E.transpose() * H * E;
  }
  // Error of b on triangle t, max |b - b_exact| / (|H|_2 l_max^2), l_max its longest edge.
  double b_error(int t, const Eigen::Matrix2d &b) const {
    double l = 0;
    for (int i = 0; i < 3; ++i)
      l = std::max(l, (m.p[m.tri[t][(i + 1) % 3]] - m.p[m.tri[t][i]]).norm());
    const double Hn =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(H).eigenvalues().cwiseAbs().maxCoeff();
    return (b - exact_b(t)).cwiseAbs().maxCoeff() / (Hn * l * l);
  }
};

struct MorleyPatchResult {
  double b_err;       // max over triangles of Patch::b_error
  double grad0, grad; // |phi-gradient| before and after Newton
  double equilibrium; // max |dW/dz| at interior vertices / max element |dW_T/dz|
  int newton_its;
};

// Minimise the total edge-director energy over the unknown edge angles (all vertices prescribed)
// by Newton on the dense phi-phi system, then measure b and the vertex equilibrium.
MorleyPatchResult morley_patch(const Patch &P) {
  const PatchMesh &m = P.m;
  const int nt = int(m.tri.size()), ne = int(m.edge_vertices.size());
  const double E = 1.0, nu = 0.3, th = 1.0;
  std::vector<MidedgeRest> rest(nt);
  for (int t = 0; t < nt; ++t)
    rest[t] = midedge_rest(P.stencil(t, true), P.kinds(t));
  std::vector<double> phi(ne, 0.0);
  std::vector<int> unknown(ne, -1);
  int nu_ = 0;
  for (int e = 0; e < ne; ++e)
    if (m.edge_triangles[e] == 2 || P.bc == Boundary::FreeOpen) unknown[e] = nu_++;
  if (P.bc == Boundary::FreeExact)
    for (int t = 0; t < nt; ++t)
      for (int i = 0; i < 3; ++i)
        if (m.flap[t][i] < 0) phi[m.edge[t][i]] = P.exact_free_phi(t, i);
  std::vector<Vec18> xs(nt);
  for (int t = 0; t < nt; ++t)
    xs[t] = P.stencil(t, false);
  auto local_phi = [&](int t) {
    return Eigen::Vector3d(phi[m.edge[t][0]], phi[m.edge[t][1]], phi[m.edge[t][2]]);
  };
  MorleyPatchResult res{};
  for (int it = 0; it <= 4; ++it) {
    Eigen::VectorXd G = Eigen::VectorXd::Zero(nu_);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nu_, nu_);
    for (int t = 0; t < nt; ++t) {
      Vec21 g;
      Mat21 H;
      morley_bending(xs[t], local_phi(t), m.sign[t], rest[t], P.kinds(t), E, nu, th, &g, &H);
      for (int a = 0; a < 3; ++a) {
        const int ua = unknown[m.edge[t][a]];
        if (ua < 0) continue;
        G[ua] += g[18 + a];
        for (int b = 0; b < 3; ++b) {
          const int ub = unknown[m.edge[t][b]];
          if (ub >= 0) K(ua, ub) += H(18 + a, 18 + b);
        }
      }
    }
    if (it == 0) res.grad0 = G.norm();
    res.grad = G.norm();
    res.newton_its = it;
    if (it == 4 || G.norm() <= 1e-15 * res.grad0) break;
    const Eigen::VectorXd d = K.ldlt().solve(-G);
    for (int e = 0; e < ne; ++e)
      if (unknown[e] >= 0) phi[e] += d[unknown[e]];
  }
  // b on every triangle, and dW/dz of the total energy at the vertices.
  std::vector<double> gz(m.p.size(), 0.0);
  double gz_elem = 0;
  for (int t = 0; t < nt; ++t) {
    const Kinds k = P.kinds(t);
    res.b_err =
        std::max(res.b_err, P.b_error(t, morley_second_form(xs[t], local_phi(t), m.sign[t], k)));
    Vec21 g;
    morley_bending(xs[t], local_phi(t), m.sign[t], rest[t], k, E, nu, th, &g, nullptr);
    for (int j = 0; j < 6; ++j) {
      const int v = j < 3 ? m.tri[t][j] : m.flap[t][j - 3];
      if (v < 0 || (j >= 3 && k[j - 3] != EdgeKind::Interior)) continue;
      gz[v] += g[3 * j + 2];
      gz_elem = std::max(gz_elem, std::abs(g[3 * j + 2]));
    }
  }
  // FreeExact: the prescribed boundary edge angles are relative to the triangle's own normal, so
  // moving a vertex of a boundary triangle turns that director with it (a reaction); only
  // vertices of triangles without a boundary edge are then in equilibrium.
  std::vector<bool> excluded(m.p.size(), false);
  for (int t = 0; t < nt; ++t)
    for (int i = 0; i < 3; ++i)
      if (m.flap[t][i] < 0 && P.bc != Boundary::Clamped)
        for (int j = 0; j < 3; ++j)
          excluded[m.tri[t][j]] = true;
  double gz_max = 0;
  for (size_t v = 0; v < m.p.size(); ++v)
    if (!m.boundary_vertex[v] && !excluded[v]) gz_max = std::max(gz_max, std::abs(gz[v]));
  res.equilibrium = gz_max / gz_elem;
  return res;
}

// The averaged midedge b on every triangle (boundary edges clamped to the exact tangent plane, so
// only the interior edges' averaged directors are tested).
double midedge_patch(const PatchMesh &m, const Eigen::Matrix2d &H) {
  const Patch P(m, H, Boundary::Clamped);
  double err = 0;
  for (int t = 0; t < int(m.tri.size()); ++t)
    err = std::max(err, P.b_error(t, midedge_second_form(P.stencil(t, false), P.kinds(t))));
  return err;
}

Eigen::Matrix2d patch_H(double amplitude) {
  Eigen::Matrix2d H;
  H << 1.0, 0.6, 0.6, -0.8; // indefinite, with a twist term
  return amplitude * H;
}

} // namespace

// The mesh is valid: ccw triangles, every interior edge shared by two triangles with opposite
// signs (so that they see the same director).
TEST(MorleyPatch, JitteredMeshIsConsistent) {
  const PatchMesh m = grid_mesh(6, 0.25, true, 901);
  for (size_t t = 0; t < m.tri.size(); ++t) {
    const Eigen::Vector2d a = m.p[m.tri[t][1]] - m.p[m.tri[t][0]],
                          b = m.p[m.tri[t][2]] - m.p[m.tri[t][0]];
    EXPECT_GT(a.x() * b.y() - a.y() * b.x(), 0.0) << "triangle " << t;
  }
  std::vector<double> sum(m.edge_vertices.size(), 0.0);
  for (size_t t = 0; t < m.tri.size(); ++t)
    for (int i = 0; i < 3; ++i)
      sum[m.edge[t][i]] += m.sign[t][i];
  for (size_t e = 0; e < sum.size(); ++e)
    EXPECT_EQ(std::abs(sum[e]), m.edge_triangles[e] == 2 ? 0.0 : 1.0) << "edge " << e;
}

// The key check: on the jittered mesh, after minimising over the edge angles, every triangle's
// edge-director b is the exact constant curvature -E^T H E. The deviation is the geometric
// nonlinearity, not a consistency error: b of the surface z = x^T H x / 2 differs from its
// Hessian by factors 1 + O(|grad z|^2), so the relative deviation shrinks like |H|^2 (tested with
// two amplitudes) down to round-off; a consistency error would not shrink at all. The
// constant-moment field is in equilibrium: dW/dz at interior vertices vanishes to the same order
// relative to an element's gradient.
TEST(MorleyPatch, EdgeDirectorReproducesConstantCurvatureOnJitteredMesh) {
  const PatchMesh m = grid_mesh(6, 0.25, true, 901);
  double err[2], eq[2];
  const double amp[2] = {1e-4, 1e-6};
  for (int a = 0; a < 2; ++a)
    for (Boundary bc : {Boundary::Clamped, Boundary::FreeExact}) {
      const MorleyPatchResult r = morley_patch(Patch(m, patch_H(amp[a]), bc));
      std::printf("  morley jittered |H| ~ %.0e, %s boundary: b err %.2e, equilibrium %.2e, "
                  "|grad_phi| %.1e -> %.1e in %d Newton steps\n",
                  amp[a], bc == Boundary::Clamped ? "clamped" : "free (exact phi)", r.b_err,
                  r.equilibrium, r.grad0, r.grad, r.newton_its);
      EXPECT_LT(r.grad, 1e-12 * r.grad0);
      if (bc == Boundary::Clamped) {
        err[a] = r.b_err;
        eq[a] = r.equilibrium;
      } else {
        EXPECT_LT(r.b_err, 1e3 * amp[a]);
        EXPECT_LT(r.equilibrium, 1e3 * amp[a]);
      }
    }
  EXPECT_LT(err[0], 1e-5);
  EXPECT_LT(eq[0], 1e-5);
  // Quadratic in |H|: 100x smaller amplitude, 1e4x smaller deviation (within a factor 4).
  EXPECT_GT(err[0] / err[1], 2.5e3);
  EXPECT_LT(err[0] / err[1], 4e4);
  EXPECT_LT(err[1], 1e-7);
  EXPECT_LT(eq[1], 1e-7);
}

// Free boundary edges whose edge angles are left free impose the natural condition of zero moment
// across the boundary, which constant curvature violates: b is then wrong (why the patch test
// prescribes the boundary slopes).
TEST(MorleyPatch, OpenFreeBoundaryImposesZeroMoment) {
  const PatchMesh m = grid_mesh(6, 0.25, true, 901);
  const MorleyPatchResult r = morley_patch(Patch(m, patch_H(1e-4), Boundary::FreeOpen));
  std::printf("  morley jittered, boundary edge angles free: b err %.2e\n", r.b_err);
  EXPECT_GT(r.b_err, 1e-2);
}

// The averaged model has no edge unknowns: its b is exact (to O(|H| h)) only where neighbouring
// triangles are point-symmetric about their shared edge (a regular grid with all diagonals the
// same way). It fails on the jittered mesh, and also on the regular criss-cross (alternating)
// grid, whose neighbours across the grid lines are mirror images, whenever H has a twist term.
TEST(MorleyPatch, AveragedMidedgeFailsOnJitteredMesh) {
  const Eigen::Matrix2d H = patch_H(1e-4);
  const double jit = midedge_patch(grid_mesh(6, 0.25, true, 901), H);
  const double reg = midedge_patch(grid_mesh(6, 0.0, false, 901), H);
  const double reg_alt = midedge_patch(grid_mesh(6, 0.0, true, 901), H);
  const PatchMesh mr = grid_mesh(6, 0.0, false, 901);
  const double morley_reg = morley_patch(Patch(mr, H, Boundary::Clamped)).b_err;
  std::printf("  midedge |H| ~ 1e-4: jittered b err %.2e, regular (uniform diagonals) %.2e, "
              "regular alternating diagonals %.2e; morley regular %.2e\n",
              jit, reg, reg_alt, morley_reg);
  EXPECT_GT(jit, 1e-2);
  EXPECT_LT(reg, 1e-5);
  EXPECT_GT(reg_alt, 1e-2);
  EXPECT_LT(morley_reg, 1e-5);
}
