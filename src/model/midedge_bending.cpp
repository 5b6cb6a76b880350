// The mid-edge bending models (docs/theory/midedge.md): the Kirchhoff-Love energy with the
// material's nu on the second fundamental form of each triangle and its three flaps
// (kernels/midedge.hpp).
//   morley   (the default) mid-edge directors with one rotation unknown per edge (Morley's plate
//            element in the flat linear limit): right on any mesh;
//   midedge  the averaged mid-edge normals, no extra unknowns: exact on regular meshes only.
// The supports are the triangles' edge kinds: a clamped edge's flap is a fixed ghost wing (the
// point reflection of the opposite vertex through the edge midpoint), a symmetry plane's flap is
// the mirror image of the opposite vertex (moving with it); the edge rotations of both are held
// at 0. The hinge model uses these triangles for its moments only (hinge_bending.cpp).
#include "terms.hpp"

#include "thinshell/kernels/midedge_section.hpp"
#include "thinshell/model/bending.hpp"

#include <map>
#include <set>

namespace thinshell {

namespace {

class MidedgeBending : public BendingTerm {
public:
  MidedgeBending(const Case &c, const LocalMesh &mesh, const SectionMap &sections,
                 bool edge_unknowns)
      : mesh_(mesh), sections_(sections), linear_(c.model.linear),
        linear_strain_(c.model.linear || c.model.membrane == MembraneModel::Linear),
        edges_(edge_unknowns) {}

  PetscErrorCode setup(MeshSupports &supports);

  void evaluate(const double *u, double lambda, const Scatter &out, double &energy) const override {
    for (std::size_t t = 0; t < tri_.size(); ++t)
      energy += element(tri_[t], static_cast<int>(t), u, lambda, out);
  }

  void for_each_stencil(const StencilVisitor &f) const override {
    const int nl = mesh_.num_local();
    for (const auto &m : tri_) {
      int v[9], n = 0;
      for (int k : m.v)
        if (k >= 0) v[n++] = k;
      for (int k : m.e)
        if (k >= 0) v[n++] = nl + k;
      f(n, v);
    }
  }

  void stencil_triangles(std::vector<std::array<int, 3>> &out) const override {
    for (const auto &m : tri_)
      for (int k = 0; k < 3; ++k)
        out.push_back({m.v[(k + 1) % 3], m.v[(k + 2) % 3], m.v[3 + k]});
  }

  void support_point_forces(const double *u, double lambda,
                            std::vector<PointForce> &out) const override;
  void load_forces(const double *u, double lambda, double *f, double &magnitude) const override;

  void curvature_change(const double *u, std::vector<Eigen::Matrix2d> &db) const override {
    db.resize(tri_.size());
    for (std::size_t t = 0; t < tri_.size(); ++t)
      db[t] = bending_change(tri_[t], u);
  }

private:
  // One triangle with its flaps; flap k is -1 on a free edge, a fixed ghost wing (rest position
  // in `ghost`) on a clamped one, and the mirror image of q_k (moving with it) on a symmetry
  // plane. With edge unknowns (morley), e[k] is the local edge of edge k where its rotation is
  // an unknown of this term (-1 on clamped and symmetry edges, where it is 0).
  struct Triangle {
    std::array<int, 6> v; ///< q0, q1, q2, f0, f1, f2 (local ids; -1 where no flap dof)
    std::array<kernels::EdgeKind, 3> kinds;
    std::array<std::array<double, 3>, 3> ghost;
    std::array<int, 3> mirror;   ///< per edge: axis normal to its symmetry plane, or -1
    std::array<double, 3> plane; ///< that plane's coordinate
    std::array<int, 3> e;        ///< local edge with a rotation unknown, or -1
    std::array<double, 3> s;     ///< side of edge k the triangle lies on (+1 / -1)
    std::array<int, 3> group;    ///< support group of a clamped or mirrored edge k, or -1
    kernels::MidedgeRest rest;
  };

  /// The current stencil of a triangle (u null: the rest stencil) and its edge angles.
  void stencil(const Triangle &m, const double *u, kernels::Vec18 &x, Eigen::Vector3d &phi) const;
  /// The energy of local triangle t at (x, phi) and its derivatives over its 18 (averaged) or 21
  /// (edge-director) dofs: the isotropic kernels for an isotropic section without a
  /// temperature, else its section's (kernels/midedge.hpp, BendingSection).
  template <int N>
  double energy(const Triangle &m, int t, const kernels::Vec18 &x, const Eigen::Vector3d &phi,
                const double *u, double lambda, Eigen::Matrix<double, N, 1> *g,
                Eigen::Matrix<double, N, N> *H, kernels::Vec9 *fixed) const;
  /// The gradient at rest of the thermal moment's energy -A_rest k.M0 alone over the stencil
  /// (fixed: its flaps' components on Fixed edges), M0 in the rest frame `frame`.
  template <int N>
  void thermal_at_rest(const Triangle &m, const kernels::MembraneRest &frame,
                       const kernels::Vec3 &M0, Eigen::Matrix<double, N, 1> &g,
                       kernels::Vec9 *fixed) const;
  double element(const Triangle &m, int t, const double *u, double lambda,
                 const Scatter &out) const;
  template <int N>
  void scatter(const Triangle &m, Eigen::Matrix<double, N, 1> &g, Eigen::Matrix<double, N, N> &H,
               const Scatter &out) const;
  /// b - b_rest of one triangle at u (linearized under -model_linear).
  Eigen::Matrix2d bending_change(const Triangle &m, const double *u) const;

  const LocalMesh &mesh_;
  const SectionMap &sections_;
  bool linear_, linear_strain_, edges_;
  std::vector<Triangle> tri_;
};

PetscErrorCode MidedgeBending::setup(MeshSupports &supports) {
  const LocalMesh &m = mesh_;
  PetscFunctionBeginUser;
  PetscCheck(m.tri_flap.size() == m.tri.size(), m.comm, PETSC_ERR_PLIB,
             "the mesh was distributed without flaps");
  PetscCheck(!edges_ || m.has_edges(), m.comm, PETSC_ERR_PLIB,
             "-model_bending morley: the mesh was distributed without edges");
  // Clamped and symmetry boundary edges: (triangle, local edge) pairs.
  std::map<std::pair<int, int>, int> clamped;                    // -> support group
  std::map<std::pair<int, int>, std::array<double, 3>> mirrored; // -> (axis, plane, group)
  auto tri_edge_of = [&](const LocalBoundaryEdge &be) {
    for (int k = 0; k < 3; ++k)
      if (m.tri[be.t][k] == be.c) return std::make_pair(be.t, k);
    return std::make_pair(be.t, -1);
  };
  for (const ClampedEdge &ce : supports.clamped())
    clamped.emplace(tri_edge_of(m.boundary[ce.boundary]), ce.group);
  for (const ClampedJoint &cj : supports.clamped_joints())
    clamped.emplace(std::make_pair(cj.t, cj.k), cj.group);
  // Junctions need the edge rotation: the joint's rotation that every sheet follows.
  PetscCheck(edges_ || m.global_junctions == 0, m.comm, PETSC_ERR_USER_INPUT,
             "mesh '%s' has %lld junction edge(s) (edges of three or more triangles), which the "
             "averaged mid-edge model cannot join rigidly: use -model_bending morley",
             m.source.c_str(), static_cast<long long>(m.global_junctions));
  {
    std::map<std::array<int, 2>, std::array<double, 3>> sym;
    for (const auto &se : supports.symmetry())
      sym[{std::min(se.a, se.b), std::max(se.a, se.b)}] = {static_cast<double>(se.axis), se.plane,
                                                           static_cast<double>(se.group)};
    for (const auto &be : m.boundary) {
      auto it = sym.find({std::min(be.a, be.b), std::max(be.a, be.b)});
      if (it != sym.end()) mirrored[tri_edge_of(be)] = it->second;
    }
  }
  const int nl = m.num_local();
  tri_.clear();
  tri_.reserve(m.tri.size());
  for (int t = 0; t < static_cast<int>(m.tri.size()); ++t) {
    Triangle term{};
    kernels::Vec18 X;
    for (int k = 0; k < 3; ++k) {
      term.v[k] = m.tri[t][k];
      for (int d = 0; d < 3; ++d)
        X[3 * k + d] = m.x[m.tri[t][k]][d];
    }
    for (int k = 0; k < 3; ++k) {
      const int f = m.tri_flap[t][k];
      const int qa = m.tri[t][(k + 1) % 3], qb = m.tri[t][(k + 2) % 3];
      const Eigen::Vector3d qk = vec(m.x[m.tri[t][k]]), a = vec(m.x[qa]), b = vec(m.x[qb]);
      Eigen::Vector3d pos = qk;
      term.mirror[k] = -1;
      term.v[3 + k] = -1;
      term.e[k] = edges_ ? m.tri_edge[t][k] : -1;
      term.s[k] = m.file_index[qa] < m.file_index[qb] ? 1.0 : -1.0;
      term.group[k] = -1;
      auto mit = mirrored.find({t, k});
      auto cit = clamped.find({t, k});
      const int joint = m.tri_joint.empty() ? 0 : m.tri_joint[t][k];
      if (cit != clamped.end() && joint != 0) {
        // A clamped junction: every sheet's director fixed, as at a clamped boundary edge.
        term.kinds[k] = kernels::EdgeKind::Fixed;
        term.group[k] = cit->second;
        pos = a + b - qk;
        if (edges_) supports.hold(3 * nl + term.e[k], 0.0, cit->second);
        term.e[k] = -1;
      } else if (joint == 1) {
        // A junction: the director keeps its rest angle to the reference triangle, whose far
        // vertex is the flap, and turns with the joint's rotation.
        term.kinds[k] = kernels::EdgeKind::Joint;
        term.v[3 + k] = f;
        pos = vec(m.x[f]);
      } else if (joint == 2) {
        // The junction's reference triangle: its director turns from its own normal.
        term.kinds[k] = kernels::EdgeKind::Free;
      } else if (f >= 0) {
        term.kinds[k] = kernels::EdgeKind::Interior;
        term.v[3 + k] = f;
        pos = vec(m.x[f]);
      } else if (cit != clamped.end()) {
        // The clamp's director: a fixed ghost wing, the point reflection of q_k through the
        // edge midpoint (the flat continuation of the rest triangle).
        term.kinds[k] = kernels::EdgeKind::Fixed;
        term.group[k] = cit->second;
        pos = a + b - qk;
        if (edges_) supports.hold(3 * nl + term.e[k], 0.0, cit->second);
        term.e[k] = -1;
      } else if (mit != mirrored.end()) {
        // Symmetry plane: the flap is the mirror image of q_k and moves with it; the director
        // then lies in the plane (alpha = theta / 2), and the edge rotation is 0.
        term.kinds[k] = kernels::EdgeKind::Interior;
        term.mirror[k] = static_cast<int>(mit->second[0]);
        term.plane[k] = mit->second[1];
        term.group[k] = static_cast<int>(mit->second[2]);
        pos[term.mirror[k]] = 2 * term.plane[k] - qk[term.mirror[k]];
        if (edges_) supports.hold(3 * nl + term.e[k], 0.0, term.group[k]);
        term.e[k] = -1;
      } else {
        term.kinds[k] = kernels::EdgeKind::Free;
      }
      term.ghost[k] = {pos[0], pos[1], pos[2]};
      X.segment<3>(9 + 3 * k) = pos;
    }
    term.rest = kernels::midedge_rest(X, term.kinds);
    tri_.push_back(term);
  }
  supports.finish();
  PetscFunctionReturn(PETSC_SUCCESS);
}

void MidedgeBending::stencil(const Triangle &m, const double *u, kernels::Vec18 &x,
                             Eigen::Vector3d &phi) const {
  const int nl = mesh_.num_local();
  for (int k = 0; k < 6; ++k) {
    const int v = m.v[k];
    for (int d = 0; d < 3; ++d)
      x[3 * k + d] = v >= 0 ? mesh_.x[v][d] + (u ? u[3 * v + d] : 0.0) : m.ghost[k - 3][d];
  }
  for (int k = 0; k < 3; ++k)
    if (m.mirror[k] >= 0) {
      x.segment<3>(9 + 3 * k) = x.segment<3>(3 * k);
      x[9 + 3 * k + m.mirror[k]] = 2 * m.plane[k] - x[3 * k + m.mirror[k]];
    }
  for (int k = 0; k < 3; ++k)
    phi[k] = u && edges_ && m.e[k] >= 0 ? u[3 * nl + m.e[k]] : 0.0;
}

template <int N>
double MidedgeBending::energy(const Triangle &m, int t, const kernels::Vec18 &x,
                              const Eigen::Vector3d &phi, const double *u, double lambda,
                              Eigen::Matrix<double, N, 1> *g, Eigen::Matrix<double, N, N> *H,
                              kernels::Vec9 *fixed) const {
  const SectionData &sec = sections_.section(t);
  if (sec.isotropic && !sec.thermal()) {
    const double E = sec.E, nu = sec.nu, th = sec.thickness;
    if constexpr (N == 21)
      return kernels::morley_bending(x, phi, m.s, m.rest, m.kinds, E, nu, th, g, H, fixed);
    else
      return kernels::midedge_bending(x, m.rest, m.kinds, E, nu, th, g, H, fixed);
  }
  const kernels::SectionStiffness st = sections_.rest_frame(t);
  kernels::BendingSection bs;
  bs.D = st.D;
  bs.B = st.B;
  bs.M0 = lambda * (sec.dT0 * st.MT0 + sec.dTg * st.MTg);
  bs.coupled = st.coupled();
  bs.linear_strain = linear_strain_;
  kernels::Vec9 X9, u9 = kernels::Vec9::Zero();
  for (int k = 0; k < 3; ++k)
    for (int d = 0; d < 3; ++d) {
      X9[3 * k + d] = mesh_.x[m.v[k]][d];
      if (u) u9[3 * k + d] = u[3 * m.v[k] + d];
    }
  const kernels::MembraneRest frame = kernels::membrane_rest(X9);
  if (linear_ && sec.thermal()) {
    // Small-deflection theory: the thermal moment is the load it exerts at rest, constant (the
    // load vector of linear thermal stress analysis), W = W_el(u) + g_T . (x - x_rest, phi),
    // with no stiffness of its own: the Hessian the linear solve uses, and what the reactions'
    // linearization of the gradient sees.
    const kernels::Vec3 M0 = bs.M0;
    bs.M0.setZero();
    double W = kernels::midedge_bending_section<N>(x, phi, m.s, m.rest, frame, u9, m.kinds, bs, g,
                                                   H, fixed);
    Eigen::Matrix<double, N, 1> gT;
    kernels::Vec9 fT;
    thermal_at_rest<N>(m, frame, M0, gT, fixed ? &fT : nullptr);
    kernels::Vec18 xr;
    Eigen::Vector3d phir;
    stencil(m, nullptr, xr, phir);
    Eigen::Matrix<double, N, 1> dx;
    dx.template head<18>() = x - xr;
    if constexpr (N == 21) dx.template tail<3>() = phi;
    W += gT.dot(dx);
    if (g) *g += gT;
    if (fixed) *fixed += fT;
    return W;
  }
  return kernels::midedge_bending_section<N>(x, phi, m.s, m.rest, frame, u9, m.kinds, bs, g, H,
                                             fixed);
}

template <int N>
void MidedgeBending::thermal_at_rest(const Triangle &m, const kernels::MembraneRest &frame,
                                     const kernels::Vec3 &M0, Eigen::Matrix<double, N, 1> &g,
                                     kernels::Vec9 *fixed) const {
  // The gradient at rest of -A_rest k.M0 alone (D = B = 0).
  kernels::BendingSection bs;
  bs.D.setZero();
  bs.B.setZero();
  bs.M0 = M0;
  bs.coupled = false;
  bs.linear_strain = linear_strain_;
  kernels::Vec18 x;
  Eigen::Vector3d phi;
  stencil(m, nullptr, x, phi);
  kernels::midedge_bending_section<N>(x, phi, m.s, m.rest, frame, kernels::Vec9::Zero(), m.kinds,
                                      bs, &g, nullptr, fixed);
}

void MidedgeBending::load_forces(const double * /*u*/, double lambda, double * /*f*/,
                                 double &magnitude) const {
  // The thermal element forces at rest, on the stencil's vertices (the edge angles' components
  // are moments).
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const Triangle &m = tri_[t];
    const int ti = static_cast<int>(t);
    const SectionData &sec = sections_.section(ti);
    if (!sec.thermal()) continue;
    const kernels::SectionStiffness st = sections_.rest_frame(ti);
    const kernels::Vec3 M0 = lambda * (sec.dT0 * st.MT0 + sec.dTg * st.MTg);
    if (M0.norm() == 0) continue;
    kernels::Vec9 X9;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        X9[3 * k + d] = mesh_.x[m.v[k]][d];
    const kernels::MembraneRest frame = kernels::membrane_rest(X9);
    auto add = [&](const auto &g) {
      for (int k = 0; k < 6; ++k)
        magnitude += g.template segment<3>(3 * k).norm();
    };
    if (edges_) {
      kernels::Vec21 g;
      thermal_at_rest<21>(m, frame, M0, g, nullptr);
      add(g);
    } else {
      kernels::Vec18 g;
      thermal_at_rest<18>(m, frame, M0, g, nullptr);
      add(g);
    }
  }
}

double MidedgeBending::element(const Triangle &m, int t, const double *u, double lambda,
                               const Scatter &out) const {
  kernels::Vec18 x;
  Eigen::Vector3d phi;
  stencil(m, u, x, phi);
  const bool grad = out.wants_gradient(), hess = out.wants_hessian();
  if (edges_) {
    kernels::Vec21 g;
    kernels::Mat21 H;
    const double e =
        energy<21>(m, t, x, phi, u, lambda, grad ? &g : nullptr, hess ? &H : nullptr, nullptr);
    scatter<21>(m, g, H, out);
    return e;
  }
  kernels::Vec18 g;
  kernels::Mat18 H;
  const double e =
      energy<18>(m, t, x, phi, u, lambda, grad ? &g : nullptr, hess ? &H : nullptr, nullptr);
  scatter<18>(m, g, H, out);
  return e;
}

// One triangle's gradient and Hessian (N = 18: the stencil's vertices; 21: and the three edge
// angles) onto its nodes: the vertices with dofs, then (N = 21) the edges with rotation unknowns.
template <int N>
void MidedgeBending::scatter(const Triangle &m, Eigen::Matrix<double, N, 1> &g,
                             Eigen::Matrix<double, N, N> &H, const Scatter &out) const {
  const bool grad = out.wants_gradient(), hess = out.wants_hessian();
  if (!grad && !hess) return;
  // A mirror flap f_k = R q_k + c (R = diag with -1 on the plane's axis): fold its derivatives
  // into q_k's, g_q += R g_f and H -> T^T H T.
  for (int k = 0; k < 3; ++k) {
    if (m.mirror[k] < 0) continue;
    const int q = 3 * k, f = 9 + 3 * k, ax = m.mirror[k];
    if (grad) {
      g[f + ax] = -g[f + ax];
      g.template segment<3>(q) += g.template segment<3>(f);
      g.template segment<3>(f).setZero();
    }
    if (hess) {
      H.row(f + ax) *= -1.0;
      H.col(f + ax) *= -1.0;
      H.template block<3, N>(q, 0) += H.template block<3, N>(f, 0);
      H.template block<N, 3>(0, q) += H.template block<N, 3>(0, f);
      H.template block<3, N>(f, 0).setZero();
      H.template block<N, 3>(0, f).setZero();
    }
  }
  const int nl = mesh_.num_local();
  int nodes[9], n = 0, idx[N], w = 0;
  for (int k = 0; k < 6; ++k)
    if (m.v[k] >= 0) {
      nodes[n++] = m.v[k];
      for (int i = 0; i < 3; ++i)
        idx[w++] = 3 * k + i;
    }
  if (N == 21)
    for (int k = 0; k < 3; ++k)
      if (m.e[k] >= 0) {
        nodes[n++] = nl + m.e[k];
        idx[w++] = 18 + k;
      }
  double gc[N], Hc[N * N];
  if (grad)
    for (int i = 0; i < w; ++i)
      gc[i] = g[idx[i]];
  if (hess)
    for (int i = 0; i < w; ++i)
      for (int j = 0; j < w; ++j)
        Hc[i * w + j] = H(idx[i], idx[j]);
  out.add(n, nodes, gc, Hc);
}

Eigen::Matrix2d MidedgeBending::bending_change(const Triangle &m, const double *u) const {
  kernels::Vec18 x;
  Eigen::Vector3d phi;
  stencil(m, u, x, phi);
  if (linear_) {
    kernels::Vec18 X;
    Eigen::Vector3d phi0;
    stencil(m, nullptr, X, phi0);
    return kernels::midedge_second_form_linearized(X, x - X, phi, m.s, m.kinds, edges_,
                                                   m.rest.theta0);
  }
  const Eigen::Matrix2d b = edges_
                                ? kernels::morley_second_form(x, phi, m.s, m.kinds, m.rest.theta0)
                                : kernels::midedge_second_form(x, m.kinds, m.rest.theta0);
  return b - m.rest.b_rest;
}

void MidedgeBending::support_point_forces(const double *u, double lambda,
                                          std::vector<PointForce> &out) const {
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const Triangle &m = tri_[t];
    if (m.group[0] < 0 && m.group[1] < 0 && m.group[2] < 0) continue;
    kernels::Vec18 x;
    Eigen::Vector3d phi;
    stencil(m, u, x, phi);
    kernels::Vec9 fixed;
    Eigen::Vector3d gf[3], gphi = Eigen::Vector3d::Zero();
    if (edges_) {
      kernels::Vec21 g;
      energy<21>(m, static_cast<int>(t), x, phi, u, lambda, &g, nullptr, &fixed);
      for (int k = 0; k < 3; ++k)
        gf[k] = g.segment<3>(9 + 3 * k);
      gphi = g.tail<3>();
    } else {
      kernels::Vec18 g;
      energy<18>(m, static_cast<int>(t), x, phi, u, lambda, &g, nullptr, &fixed);
      for (int k = 0; k < 3; ++k)
        gf[k] = g.segment<3>(9 + 3 * k);
    }
    for (int k = 0; k < 3; ++k) {
      if (m.group[k] < 0) continue;
      const Eigen::Vector3d xf = x.segment<3>(9 + 3 * k);
      if (m.kinds[k] == kernels::EdgeKind::Fixed) {
        out.push_back({m.group[k], xf, fixed.segment<3>(3 * k), Eigen::Vector3d::Zero()});
      } else if (m.mirror[k] >= 0) {
        // The mirror image's force is the mirror half's; the copy R g that the term folded into
        // q_k is taken back.
        Eigen::Vector3d rg = gf[k];
        rg[m.mirror[k]] = -rg[m.mirror[k]];
        out.push_back({m.group[k], xf, gf[k], Eigen::Vector3d::Zero()});
        out.push_back({m.group[k], x.segment<3>(3 * k), -rg, Eigen::Vector3d::Zero()});
        if (edges_) {
          // Edge k runs from q_{k+1} to q_{k+2}; s_k = +1 when that is its first-to-second sense.
          const Eigen::Vector3d a = x.segment<3>(3 * ((k + 1) % 3)),
                                b = x.segment<3>(3 * ((k + 2) % 3));
          const Eigen::Vector3d te = m.s[k] * (b - a).normalized();
          out.push_back({m.group[k], a, Eigen::Vector3d::Zero(), gphi[k] * te});
        }
      }
    }
  }
}

// Where the averaged mid-edge normals are wrong: mirror-image neighbours and slivers.
void advise_midedge(const Case &, const SceneGeometry &g, std::vector<Finding> &out) {
  using namespace advice;
  // Alternating diagonals: the averaged mid-edge normal is exact where neighbours are
  // point-symmetric about their edge, not across mirror images; the structured squares with
  // alternating diagonals came out 23-40 % off (with the diagonals one way, within 1.5 %).
  // Mirror-image neighbours: 65 % of the interior edges with alternating diagonals, at most
  // 6.5 % on the unstructured meshes of the examples.
  if (g.hinges > 0 && g.mirror_only > kMirrorFraction * g.hinges)
    out.push_back({"structured_mesh",
                   format_text("%.0f %% of the interior edges join mirror-image triangles that are "
                               "not point-symmetric about the edge (alternating diagonals), where "
                               "the averaged mid-edge normals are wrong: 23 to 40 %% off on such "
                               "squares, at any refinement",
                               100.0 * g.mirror_only / g.hinges),
                   "use -model_bending morley (right on any mesh), or a mesh with the diagonals "
                   "one way"});
  if (g.slivers > 0) out.push_back(sliver_finding(g, "averaged mid-edge"));
}

// The factory of the midedge (no edge unknowns) and morley (edge unknowns) models.
template <bool EdgeUnknowns> PetscErrorCode make_model(const BendingSetup &s, BendingTerms &out) {
  std::unique_ptr<BendingTerm> t;
  PetscFunctionBeginUser;
  PetscCall(make_midedge(s, EdgeUnknowns, &t));
  out.curvature = t.get();
  out.terms.push_back(std::move(t));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

PetscErrorCode make_midedge(const BendingSetup &s, bool edge_unknowns,
                            std::unique_ptr<BendingTerm> *out) {
  PetscFunctionBeginUser;
  auto t = std::make_unique<MidedgeBending>(s.c, s.mesh, s.sections, edge_unknowns);
  PetscCall(t->setup(s.supports));
  *out = std::move(t);
  PetscFunctionReturn(PETSC_SUCCESS);
}

BendingModelInfo midedge_bending_model() {
  return {"midedge",
          "averaged mid-edge normals, Kirchhoff-Love energy with nu (no extra unknowns; exact on "
          "regular meshes, wrong on alternating diagonals)",
          true,
          false,
          2.0, // on unstructured meshes (docs/VERIFICATION.md)
          make_model<false>,
          advise_midedge};
}

BendingModelInfo morley_bending_model() {
  // Unaffected by slivers and by the mesh's structure (docs/VERIFICATION.md): no rules of its own.
  return {"morley",
          "the default: mid-edge directors with one rotation per edge, Kirchhoff-Love energy with "
          "nu (right on any mesh; about 2.5 times the hinge model's cost)",
          true,
          true,
          2.0, // Morley's element
          make_model<true>,
          nullptr};
}

} // namespace thinshell
