#include "thinshell/model/model.hpp"

#include "thinshell/kernels/pressure.hpp"
#include "thinshell/kernels/volume.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace thinshell {

using kernels::Mat12;
using kernels::Mat9;
using kernels::Vec12;
using kernels::Vec9;

namespace {

Eigen::Vector3d vec(const std::array<double, 3> &a) {
  return {a[0], a[1], a[2]};
}

// Sign between the hinge angle against the flat continuation and the rotation of a boundary
// triangle about its edge a -> b (right-hand rule).
constexpr double kMomentSign = -1.0;

double triangle_area(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

} // namespace

void Model::stencil_x(const std::array<int, 3> &v, const double *u, Vec9 &x) const {
  for (int k = 0; k < 3; ++k)
    for (int d = 0; d < 3; ++d)
      x[3 * k + d] = mesh_->x[v[k]][d] + u[3 * v[k] + d];
}

PetscErrorCode Model::group_vertices(const std::string &name, const char *option,
                                     std::vector<int> &vertices, const LocalGroup **g) const {
  PetscFunctionBeginUser;
  PetscCall(mesh_->find_group(name, option, g));
  PetscCheck((*g)->global_vertices > 0, mesh_->comm, PETSC_ERR_USER_INPUT,
             "%s: physical group '%s' of mesh '%s' has no vertex on the triangles", option,
             name.c_str(), mesh_->source.c_str());
  vertices = (*g)->vertices;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Boundary edges (indices into mesh.boundary) that belong to group g: for a curve its edges, for
// other groups the boundary edges with both ends in the group.
std::vector<int> Model::boundary_edges_of(const LocalGroup &g) const {
  std::vector<int> out;
  if (g.dim == 1) {
    std::set<std::array<int, 2>> edges;
    for (const auto &e : g.edges)
      edges.insert({std::min(e[0], e[1]), std::max(e[0], e[1])});
    for (int b = 0; b < static_cast<int>(mesh_->boundary.size()); ++b) {
      const auto &be = mesh_->boundary[b];
      if (edges.count({std::min(be.a, be.b), std::max(be.a, be.b)})) out.push_back(b);
    }
  } else {
    std::vector<char> in(mesh_->num_local(), 0);
    for (int v : g.vertices)
      in[v] = 1;
    for (int b = 0; b < static_cast<int>(mesh_->boundary.size()); ++b)
      if (in[mesh_->boundary[b].a] && in[mesh_->boundary[b].b]) out.push_back(b);
  }
  return out;
}

PetscErrorCode Model::setup(const Case &c, const LocalMesh &mesh) {
  PetscFunctionBeginUser;
  mesh_ = &mesh;
  material_ = c.material;
  settings_ = c.model;
  hinge_energy_ = c.model.hinge_energy == HingeEnergyKind::Shells ? kernels::HingeEnergy::Shells
                  : c.model.hinge_energy == HingeEnergyKind::Willmore
                      ? kernels::HingeEnergy::Willmore
                      : kernels::HingeEnergy::Cloth;
  membrane_.clear();
  hinges_.clear();
  wings_.clear();
  symmetry_edges_.clear();
  edge_dofs_ = c.model.bending == BendingModel::Morley;
  PetscCheck(!edge_dofs_ || mesh.has_edges(), mesh.comm, PETSC_ERR_PLIB,
             "-model_bending morley: the mesh was distributed without edges");
  if (c.model.membrane != MembraneModel::None) {
    membrane_.reserve(mesh.tri.size());
    for (const auto &t : mesh.tri) {
      Vec9 X;
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          X[3 * k + d] = mesh.x[t[k]][d];
      membrane_.push_back({t, kernels::membrane_rest(X)});
    }
  }
  if (c.model.bending == BendingModel::Hinge) {
    const double D = kernels::plate_rigidity(material_.E, material_.nu, material_.thickness);
    hinges_.reserve(mesh.hinge.size());
    for (const auto &h : mesh.hinge) {
      Vec12 X;
      for (int k = 0; k < 4; ++k)
        for (int d = 0; d < 3; ++d)
          X[3 * k + d] = mesh.x[h[k]][d];
      const Eigen::Vector3d x0 = X.segment<3>(0), x1 = X.segment<3>(3), x2 = X.segment<3>(6),
                            x3 = X.segment<3>(9);
      const double area = triangle_area(x0, x1, x2) + triangle_area(x3, x2, x1);
      hinges_.push_back({h, kernels::hinge_angle(X, nullptr, nullptr),
                         kernels::hinge_stiffness(D, (x2 - x1).norm(), area)});
    }
  }
  PetscCall(add_supports(c));
  midedge_.clear();
  curvature_.clear();
  if (c.model.bending == BendingModel::Midedge || c.model.bending == BendingModel::Morley)
    PetscCall(add_midedge(c, midedge_));
  else if (c.model.bending == BendingModel::Hinge)
    PetscCall(add_midedge(c, curvature_));
  PetscCall(add_loads(c));
  guest_membrane_.clear();
  guests_built_ = false;
  PetscFunctionReturn(PETSC_SUCCESS);
}

int Model::support_group(const std::string &name) {
  for (std::size_t k = 0; k < support_groups_.size(); ++k)
    if (support_groups_[k].name == name) return static_cast<int>(k);
  support_groups_.push_back({name, {}});
  return static_cast<int>(support_groups_.size()) - 1;
}

PetscErrorCode Model::add_supports(const Case &c) {
  const LocalMesh &m = *mesh_;
  std::map<int, double> fixed; // local dof -> prescribed value at lambda = 1
  const double D = kernels::plate_rigidity(material_.E, material_.nu, material_.thickness);
  // The hinge model's clamps and symmetry planes are boundary hinges; the mid-edge model handles
  // its clamped edges in its own triangle terms (add_midedge).
  const bool bending = c.model.bending == BendingModel::Hinge;
  // Each dof a group holds is the group's too (for its reaction).
  int group = -1;
  auto fix = [&](const std::vector<int> &verts, int comp, double value) {
    for (int v : verts) {
      fixed[3 * v + comp] = value;
      support_groups_[group].dofs.push_back(3 * v + comp);
    }
  };
  auto boundary_stencil = [&](int b, Eigen::Vector3d &xc, Eigen::Vector3d &xa,
                              Eigen::Vector3d &xb) {
    const auto &be = m.boundary[b];
    xc = vec(m.x[be.c]);
    xa = vec(m.x[be.a]);
    xb = vec(m.x[be.b]);
  };
  PetscFunctionBeginUser;
  support_groups_.clear();
  std::vector<int> verts;
  const LocalGroup *g;
  for (const auto &name : c.bc.clamped) {
    PetscCall(group_vertices(name, "option -bc_clamped", verts, &g));
    group = support_group(name);
    for (int d = 0; d < 3; ++d)
      fix(verts, d, 0.0);
    if (!bending) continue;
    for (int b : boundary_edges_of(*g)) {
      Eigen::Vector3d xc, xa, xb;
      boundary_stencil(b, xc, xa, xb);
      // Ghost wing: the point reflection of x0 through the edge midpoint, held fixed; weighted
      // with the one boundary triangle's area.
      const Eigen::Vector3d w = xa + xb - xc;
      WingTerm t{};
      t.v = {m.boundary[b].c, m.boundary[b].a, m.boundary[b].b};
      t.kind = WingKind::Fixed;
      t.group = group;
      t.wing = {w[0], w[1], w[2]};
      t.theta_rest = 0.0;
      t.kw = kernels::hinge_stiffness(D, (xb - xa).norm(), triangle_area(xc, xa, xb));
      wings_.push_back(t);
    }
  }
  for (const auto &name : c.bc.pinned) {
    PetscCall(group_vertices(name, "option -bc_pinned", verts, &g));
    group = support_group(name);
    for (int d = 0; d < 3; ++d)
      fix(verts, d, 0.0);
  }
  const char *axis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    const std::string fixopt = std::string("option -bc_fix_") + axis[d];
    for (const auto &name : c.bc.fix[d]) {
      PetscCall(group_vertices(name, fixopt.c_str(), verts, &g));
      group = support_group(name);
      fix(verts, d, 0.0);
    }
    const std::string symopt = std::string("option -bc_symmetry_") + axis[d];
    for (const auto &name : c.bc.symmetry[d]) {
      PetscCall(group_vertices(name, symopt.c_str(), verts, &g));
      group = support_group(name);
      // The group must lie in one plane normal to the axis.
      double lo = PETSC_MAX_REAL, hi = PETSC_MIN_REAL, ext = 0;
      for (int v : verts) {
        lo = std::min(lo, m.x[v][d]);
        hi = std::max(hi, m.x[v][d]);
      }
      for (const auto &x : m.x)
        for (int k = 0; k < 3; ++k)
          ext = std::max(ext, std::abs(x[k]));
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &lo, 1, MPI_DOUBLE, MPI_MIN, m.comm));
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &hi, 1, MPI_DOUBLE, MPI_MAX, m.comm));
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ext, 1, MPI_DOUBLE, MPI_MAX, m.comm));
      PetscCheck(hi - lo <= 1e-8 * std::max(ext, 1.0), m.comm, PETSC_ERR_USER_INPUT,
                 "%s: group '%s' does not lie in a plane %s = const (its %s ranges over [%g, %g])",
                 symopt.c_str(), name.c_str(), axis[d], axis[d], lo, hi);
      const double plane = 0.5 * (lo + hi);
      fix(verts, d, 0.0);
      for (int b : boundary_edges_of(*g))
        symmetry_edges_.push_back({m.boundary[b].a, m.boundary[b].b, d, plane, group});
      if (!bending) continue;
      for (int b : boundary_edges_of(*g)) {
        Eigen::Vector3d xc, xa, xb;
        boundary_stencil(b, xc, xa, xb);
        Eigen::Vector3d w = xc;
        w[d] = 2 * plane - xc[d];
        WingTerm t{};
        t.v = {m.boundary[b].c, m.boundary[b].a, m.boundary[b].b};
        t.kind = WingKind::Mirror;
        t.group = group;
        t.axis = d;
        t.plane = plane;
        Vec12 X;
        X << xc, xa, xb, w;
        t.theta_rest = kernels::hinge_angle(X, nullptr, nullptr);
        // Half of the full hinge across the plane: the other half is the mirror model's.
        t.kw = 0.5 * kernels::hinge_stiffness(D, (xb - xa).norm(), 2 * triangle_area(xc, xa, xb));
        wings_.push_back(t);
      }
    }
  }
  for (const auto &gd : c.bc.displace) {
    const std::string opt = "option -bc_displace (group " + gd.first + ")";
    PetscCall(group_vertices(gd.first, opt.c_str(), verts, &g));
    group = support_group(gd.first);
    for (int d = 0; d < 3; ++d)
      fix(verts, d, gd.second[d]);
  }
  for (auto &sg : support_groups_) {
    std::sort(sg.dofs.begin(), sg.dofs.end());
    sg.dofs.erase(std::unique(sg.dofs.begin(), sg.dofs.end()), sg.dofs.end());
  }
  fixed_dofs_.clear();
  fixed_values_.clear();
  for (const auto &kv : fixed) {
    fixed_dofs_.push_back(kv.first);
    fixed_values_.push_back(kv.second);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Pressure: in the linear model a dead load on the rest normals; otherwise a follower load, which
// has the potential -p V (V the volume of the cones from an origin on every symmetry plane) when
// every boundary edge is held or lies on a symmetry plane.
PetscErrorCode Model::setup_pressure(const Case &c) {
  const LocalMesh &m = *mesh_;
  PetscFunctionBeginUser;
  pressure_ = 0.0;
  pressure_volume_ = false;
  if (c.load.pressure == 0.0) PetscFunctionReturn(PETSC_SUCCESS);
  if (c.model.linear) {
    for (const auto &t : m.tri) {
      Vec9 X, f;
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          X[3 * k + d] = m.x[t[k]][d];
      kernels::pressure_force(X, c.load.pressure, &f, nullptr);
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          dead_force_[3 * t[k] + d] += f[3 * k + d];
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  pressure_ = c.load.pressure;
  std::vector<char> held(m.num_local(), 1);
  {
    std::vector<int> count(m.num_local(), 0);
    for (int d : fixed_dofs_)
      if (d < 3 * m.num_local()) ++count[d / 3]; // not the edge rotations
    for (int v = 0; v < m.num_local(); ++v)
      held[v] = count[v] == 3;
  }
  std::set<std::array<int, 2>> mirror_edges;
  for (const auto &se : symmetry_edges_) {
    mirror_edges.insert({std::min(se.a, se.b), std::max(se.a, se.b)});
    volume_origin_[se.axis] = se.plane;
  }
  int closed = 1;
  for (const auto &be : m.boundary)
    if (!(held[be.a] && held[be.b]) &&
        !mirror_edges.count({std::min(be.a, be.b), std::max(be.a, be.b)}))
      closed = 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &closed, 1, MPI_INT, MPI_MIN, m.comm));
  // Symmetry planes of different ranks: the same planes (supports are global), so the origin
  // agrees; take the max over ranks for ranks that have no symmetry edge.
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, volume_origin_.data(), 3, MPI_DOUBLE, MPI_MAX, m.comm));
  pressure_volume_ = closed != 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Model::add_loads(const Case &c) {
  const LocalMesh &m = *mesh_;
  PetscFunctionBeginUser;
  dead_force_.assign(3 * m.num_local(), 0.0);
  PetscCall(setup_pressure(c));
  const auto &g = c.load.traction;
  if (g[0] != 0 || g[1] != 0 || g[2] != 0) {
    for (const auto &t : m.tri) {
      const double a = triangle_area(vec(m.x[t[0]]), vec(m.x[t[1]]), vec(m.x[t[2]]));
      for (int v : t)
        for (int d = 0; d < 3; ++d)
          dead_force_[3 * v + d] += g[d] * a / 3.0;
    }
  }
  for (const auto &gf : c.load.force) {
    const LocalGroup *grp;
    std::vector<int> verts;
    const std::string opt = "option -load_force (group " + gf.first + ")";
    PetscCall(group_vertices(gf.first, opt.c_str(), verts, &grp));
    const Vec3 &F = gf.second;
    if (grp->dim == 0) {
      for (int v : verts)
        if (v < m.num_owned)
          for (int d = 0; d < 3; ++d)
            dead_force_[3 * v + d] += F[d] / grp->global_vertices;
    } else if (grp->dim == 1) {
      double length = 0;
      for (const auto &e : grp->edges)
        length += (vec(m.x[e[0]]) - vec(m.x[e[1]])).norm();
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &length, 1, MPI_DOUBLE, MPI_SUM, m.comm));
      for (const auto &e : grp->edges) {
        const double share = (vec(m.x[e[0]]) - vec(m.x[e[1]])).norm() / length / 2.0;
        for (int v : e)
          for (int d = 0; d < 3; ++d)
            dead_force_[3 * v + d] += F[d] * share;
      }
    } else {
      double area = 0;
      for (int t : grp->triangles) {
        const auto &tv = m.tri[t];
        area += triangle_area(vec(m.x[tv[0]]), vec(m.x[tv[1]]), vec(m.x[tv[2]]));
      }
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &area, 1, MPI_DOUBLE, MPI_SUM, m.comm));
      for (int t : grp->triangles) {
        const auto &tv = m.tri[t];
        const double share =
            triangle_area(vec(m.x[tv[0]]), vec(m.x[tv[1]]), vec(m.x[tv[2]])) / area / 3.0;
        for (int v : tv)
          for (int d = 0; d < 3; ++d)
            dead_force_[3 * v + d] += F[d] * share;
      }
    }
  }
  for (const auto &gm : c.load.moment) {
    const LocalGroup *grp;
    std::vector<int> verts;
    const std::string opt = "option -load_moment (group " + gm.first + ")";
    PetscCall(group_vertices(gm.first, opt.c_str(), verts, &grp));
    PetscCheck(grp->dim == 1, m.comm, PETSC_ERR_USER_INPUT,
               "%s: a moment needs a boundary curve, but '%s' is a %s group", opt.c_str(),
               gm.first.c_str(), grp->dim == 0 ? "point" : "surface");
    const std::vector<int> edges = boundary_edges_of(*grp);
    long missing = static_cast<long>(grp->edges.size()) - static_cast<long>(edges.size());
    double length = 0;
    for (int b : edges)
      length += (vec(m.x[m.boundary[b].a]) - vec(m.x[m.boundary[b].b])).norm();
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &missing, 1, MPI_LONG, MPI_SUM, m.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &length, 1, MPI_DOUBLE, MPI_SUM, m.comm));
    PetscCheck(missing == 0, m.comm, PETSC_ERR_USER_INPUT,
               "%s: %ld edge(s) of curve '%s' are not on the boundary of the surface; a moment "
               "acts on a free boundary curve",
               opt.c_str(), missing, gm.first.c_str());
    for (int b : edges) {
      const auto &be = m.boundary[b];
      const Eigen::Vector3d xc = vec(m.x[be.c]), xa = vec(m.x[be.a]), xb = vec(m.x[be.b]);
      // Wing x3 = x1 + d, d the part of xb - xc normal to the edge (in the rest plane, pointing
      // away from the triangle): the flat continuation at rest. The moment's work-conjugate
      // rotation is about d x n_wing, which is the edge's direction only for d normal to the
      // edge; d = xb - xc itself tilts it by atan(d.e / |d x e|) towards the edge's in-plane
      // normal, a torque of about 0.6 M on the strip's tip that twisted the roll-up sideways.
      const Eigen::Vector3d e = (xb - xa).normalized();
      const Eigen::Vector3d d = (xb - xc) - (xb - xc).dot(e) * e;
      WingTerm t{};
      t.v = {be.c, be.a, be.b};
      t.kind = WingKind::Follow;
      t.group = -1;
      t.wing = {d[0], d[1], d[2]};
      t.kw = 0.0;
      t.moment = gm.second * (xb - xa).norm() / length;
      t.angle_ref = 0.0;
      wings_.push_back(t);
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Model::add_midedge(const Case &c, std::vector<MidedgeTerm> &terms) {
  const LocalMesh &m = *mesh_;
  PetscFunctionBeginUser;
  PetscCheck(m.tri_flap.size() == m.tri.size(), m.comm, PETSC_ERR_PLIB,
             "the mesh was distributed without flaps");
  // Clamped and symmetry boundary edges: (triangle, local edge) pairs.
  std::map<std::pair<int, int>, int> clamped;                    // -> support group
  std::map<std::pair<int, int>, std::array<double, 3>> mirrored; // -> (axis, plane, group)
  auto tri_edge_of = [&](const LocalBoundaryEdge &be) {
    for (int k = 0; k < 3; ++k)
      if (m.tri[be.t][k] == be.c) return std::make_pair(be.t, k);
    return std::make_pair(be.t, -1);
  };
  for (const auto &name : c.bc.clamped) {
    const LocalGroup *g;
    PetscCall(m.find_group(name, "option -bc_clamped", &g));
    const int group = support_group(name);
    for (int b : boundary_edges_of(*g))
      clamped.emplace(tri_edge_of(m.boundary[b]), group);
  }
  {
    std::map<std::array<int, 2>, std::array<double, 3>> sym;
    for (const auto &se : symmetry_edges_)
      sym[{std::min(se.a, se.b), std::max(se.a, se.b)}] = {static_cast<double>(se.axis), se.plane,
                                                           static_cast<double>(se.group)};
    for (const auto &be : m.boundary) {
      auto it = sym.find({std::min(be.a, be.b), std::max(be.a, be.b)});
      if (it != sym.end()) mirrored[tri_edge_of(be)] = it->second;
    }
  }
  const int nl = m.num_local();
  std::map<int, std::set<int>> fixed_edges; // local edges whose rotation is held at 0 -> groups
  terms.reserve(m.tri.size());
  for (int t = 0; t < static_cast<int>(m.tri.size()); ++t) {
    MidedgeTerm term{};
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
      term.e[k] = edge_dofs_ ? m.tri_edge[t][k] : -1;
      term.s[k] = m.file_index[qa] < m.file_index[qb] ? 1.0 : -1.0;
      term.group[k] = -1;
      auto mit = mirrored.find({t, k});
      auto cit = clamped.find({t, k});
      if (f >= 0) {
        term.kinds[k] = kernels::EdgeKind::Interior;
        term.v[3 + k] = f;
        pos = vec(m.x[f]);
      } else if (cit != clamped.end()) {
        // The clamp's director: a fixed ghost wing, the point reflection of q_k through the
        // edge midpoint (the flat continuation of the rest triangle).
        term.kinds[k] = kernels::EdgeKind::Fixed;
        term.group[k] = cit->second;
        pos = a + b - qk;
        if (edge_dofs_) fixed_edges[term.e[k]].insert(cit->second);
        term.e[k] = -1;
      } else if (mit != mirrored.end()) {
        // Symmetry plane: the flap is the mirror image of q_k and moves with it; the director
        // then lies in the plane (alpha = theta / 2), and the edge rotation is 0.
        term.kinds[k] = kernels::EdgeKind::Interior;
        term.mirror[k] = static_cast<int>(mit->second[0]);
        term.plane[k] = mit->second[1];
        term.group[k] = static_cast<int>(mit->second[2]);
        pos[term.mirror[k]] = 2 * term.plane[k] - qk[term.mirror[k]];
        if (edge_dofs_) fixed_edges[term.e[k]].insert(term.group[k]);
        term.e[k] = -1;
      } else {
        term.kinds[k] = kernels::EdgeKind::Free;
      }
      term.ghost[k] = {pos[0], pos[1], pos[2]};
      X.segment<3>(9 + 3 * k) = pos;
    }
    term.rest = kernels::midedge_rest(X, term.kinds);
    terms.push_back(term);
  }
  for (const auto &fe : fixed_edges) {
    fixed_dofs_.push_back(3 * nl + fe.first);
    fixed_values_.push_back(0.0);
    for (int grp : fe.second)
      support_groups_[grp].dofs.push_back(3 * nl + fe.first);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

void Model::midedge_stencil(const MidedgeTerm &m, const double *u, kernels::Vec18 &x,
                            Eigen::Vector3d &phi) const {
  const int nl = mesh_->num_local();
  for (int k = 0; k < 6; ++k) {
    const int v = m.v[k];
    for (int d = 0; d < 3; ++d)
      x[3 * k + d] = v >= 0 ? mesh_->x[v][d] + (u ? u[3 * v + d] : 0.0) : m.ghost[k - 3][d];
  }
  for (int k = 0; k < 3; ++k)
    if (m.mirror[k] >= 0) {
      x.segment<3>(9 + 3 * k) = x.segment<3>(3 * k);
      x[9 + 3 * k + m.mirror[k]] = 2 * m.plane[k] - x[3 * k + m.mirror[k]];
    }
  for (int k = 0; k < 3; ++k)
    phi[k] = u && edge_dofs_ && m.e[k] >= 0 ? u[3 * nl + m.e[k]] : 0.0;
}

double Model::midedge_term(const MidedgeTerm &m, const double *u, double *grad,
                           ElementSink *hess) const {
  kernels::Vec18 x;
  Eigen::Vector3d phi;
  midedge_stencil(m, u, x, phi);
  const double E = material_.E, nu = material_.nu, t = material_.thickness;
  if (edge_dofs_) {
    kernels::Vec21 g;
    kernels::Mat21 H;
    const double e = kernels::morley_bending(x, phi, m.s, m.rest, m.kinds, E, nu, t,
                                             grad ? &g : nullptr, hess ? &H : nullptr);
    midedge_scatter<21>(m, g, H, grad, hess);
    return e;
  }
  kernels::Vec18 g;
  kernels::Mat18 H;
  const double e = kernels::midedge_bending(x, m.rest, m.kinds, E, nu, t, grad ? &g : nullptr,
                                            hess ? &H : nullptr);
  midedge_scatter<18>(m, g, H, grad, hess);
  return e;
}

// One mid-edge term's gradient and Hessian (N = 18: the stencil's vertices; 21: and the three
// edge angles) into grad and hess (each skipped when null, g and H then unset).
template <int N>
void Model::midedge_scatter(const MidedgeTerm &m, Eigen::Matrix<double, N, 1> &g,
                            Eigen::Matrix<double, N, N> &H, double *grad, ElementSink *hess) const {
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
  // Scatter to nodes: the vertices with dofs, then (N = 21) the edges with rotation unknowns.
  const int nl = mesh_->num_local();
  int pos[9], nodes[9], width[9], n = 0;
  for (int k = 0; k < 6; ++k)
    if (m.v[k] >= 0) {
      pos[n] = 3 * k;
      width[n] = 3;
      nodes[n++] = m.v[k];
    }
  const int nv = n;
  if (N == 21)
    for (int k = 0; k < 3; ++k)
      if (m.e[k] >= 0) {
        pos[n] = 18 + k;
        width[n] = 1;
        nodes[n++] = nl + m.e[k];
      }
  if (grad) {
    for (int a = 0; a < nv; ++a)
      for (int d = 0; d < 3; ++d)
        grad[3 * nodes[a] + d] += g[pos[a] + d];
    for (int a = nv; a < n; ++a)
      grad[3 * nl + (nodes[a] - nl)] += g[pos[a]];
  }
  if (hess) {
    int idx[N], w = 0;
    for (int a = 0; a < n; ++a)
      for (int i = 0; i < width[a]; ++i)
        idx[w++] = pos[a] + i;
    double buf[N * N];
    for (int i = 0; i < w; ++i)
      for (int j = 0; j < w; ++j)
        buf[i * w + j] = H(idx[i], idx[j]);
    hess->add(n, nodes, buf);
  }
}

void Model::apply_constraints(double *u, double lambda) const {
  for (std::size_t i = 0; i < fixed_dofs_.size(); ++i)
    u[fixed_dofs_[i]] = lambda * fixed_values_[i];
}

// One boundary hinge: x3 is derived from (x0, x1, x2), so the 12-dof hinge reduces to 9 dofs
// through x = J y + const: g9 = J^T g12, H9 = J^T H12 J.
double Model::wing_term(const WingTerm &w, const double *u, double lambda, double *grad,
                        ElementSink *hess) const {
  Vec9 y;
  stencil_x(w.v, u, y);
  Vec12 x;
  x.head<9>() = y;
  Eigen::Matrix<double, 12, 9> J = Eigen::Matrix<double, 12, 9>::Zero();
  J.topRows<9>().setIdentity();
  switch (w.kind) {
  case WingKind::Fixed:
    x.segment<3>(9) = vec(w.wing);
    break;
  case WingKind::Mirror:
    x.segment<3>(9) = y.head<3>();
    x[9 + w.axis] = 2 * w.plane - y[w.axis];
    J.block<3, 3>(9, 0).setIdentity();
    J(9 + w.axis, w.axis) = -1.0;
    break;
  case WingKind::Follow:
    x.segment<3>(9) = y.segment<3>(3) + vec(w.wing);
    J.block<3, 3>(9, 3).setIdentity();
    break;
  }
  Vec12 g12;
  Mat12 H12;
  double e = 0.0;
  if (w.kind == WingKind::Follow) {
    // Potential of the moment: -M phi, phi = the rotation of the boundary triangle about its
    // edge since the rest state, unwrapped from the last accepted state (so it may exceed pi:
    // roll-up to a full circle). phi = kMomentSign * theta against the flat continuation x3 =
    // x1 + d; kMomentSign makes M > 0 turn the normal by the right-hand rule about a -> b.
    const double theta = kernels::hinge_angle(x, grad ? &g12 : nullptr, hess ? &H12 : nullptr);
    const double phi = w.angle_ref + kernels::wrap_angle(kMomentSign * theta - w.angle_ref);
    const double M = lambda * w.moment;
    e = -M * phi;
    g12 *= -M * kMomentSign;
    H12 *= -M * kMomentSign;
  } else {
    e = kernels::hinge_bending(hinge_energy_, x, w.theta_rest, w.kw, grad ? &g12 : nullptr,
                               hess ? &H12 : nullptr);
  }
  if (grad) {
    const Vec9 g9 = J.transpose() * g12;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        grad[3 * w.v[k] + d] += g9[3 * k + d];
  }
  if (hess) {
    const Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9 = J.transpose() * H12 * J;
    hess->add(3, w.v.data(), H9.data());
  }
  return e;
}

EnergyParts Model::evaluate(const double *u, double lambda, double *grad, ElementSink *hess,
                            bool with_loads) const {
  EnergyParts parts;
  const double E = material_.E, nu = material_.nu, t = material_.thickness;
  const bool linear_membrane = settings_.membrane == MembraneModel::Linear;
  Vec9 g9, uu;
  Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9;
  Mat9 K9;
  for (const auto &m : membrane_) {
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        uu[3 * k + d] = u[3 * m.v[k] + d];
    Vec9 *gp = grad ? &g9 : nullptr;
    Mat9 *hp = hess ? &K9 : nullptr;
    parts.membrane += linear_membrane ? kernels::membrane_linear(m.rest, uu, E, nu, t, gp, hp)
                                      : kernels::membrane_stvk(m.rest, uu, E, nu, t, gp, hp);
    if (grad)
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          grad[3 * m.v[k] + d] += g9[3 * k + d];
    if (hess) {
      H9 = K9;
      hess->add(3, m.v.data(), H9.data());
    }
  }
  Vec12 x, g12;
  Mat12 H12;
  Eigen::Matrix<double, 12, 12, Eigen::RowMajor> H12r;
  for (const auto &h : hinges_) {
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 3; ++d)
        x[3 * k + d] = mesh_->x[h.v[k]][d] + u[3 * h.v[k] + d];
    parts.bending += kernels::hinge_bending(hinge_energy_, x, h.theta_rest, h.kw,
                                            grad ? &g12 : nullptr, hess ? &H12 : nullptr);
    if (grad)
      for (int k = 0; k < 4; ++k)
        for (int d = 0; d < 3; ++d)
          grad[3 * h.v[k] + d] += g12[3 * k + d];
    if (hess) {
      H12r = H12;
      hess->add(4, h.v.data(), H12r.data());
    }
  }
  for (const auto &m : midedge_)
    parts.bending += midedge_term(m, u, grad, hess);
  for (const auto &w : wings_) {
    if (w.kind == WingKind::Follow && !with_loads) continue;
    const double e = wing_term(w, u, lambda, grad, hess);
    (w.kind == WingKind::Follow ? parts.loads : parts.bending) += e;
  }
  if (!with_loads) return parts;
  // Dead loads: potential -f . u.
  const int n = 3 * mesh_->num_local();
  for (int i = 0; i < n; ++i) {
    if (dead_force_[i] == 0.0) continue;
    parts.loads -= lambda * dead_force_[i] * u[i];
    if (grad) grad[i] -= lambda * dead_force_[i];
  }
  if (pressure_ != 0.0 && pressure_volume_) {
    // Potential -p (V - V_rest).
    for (const auto &tv : mesh_->tri) {
      Vec9 xp, Xp;
      stencil_x(tv, u, xp);
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d) {
          xp[3 * k + d] -= volume_origin_[d];
          Xp[3 * k + d] = mesh_->x[tv[k]][d] - volume_origin_[d];
        }
      const double V = kernels::cone_volume(xp, grad ? &g9 : nullptr, hess ? &K9 : nullptr);
      parts.loads -= lambda * pressure_ * (V - kernels::cone_volume(Xp, nullptr, nullptr));
      if (grad)
        for (int k = 0; k < 3; ++k)
          for (int d = 0; d < 3; ++d)
            grad[3 * tv[k] + d] -= lambda * pressure_ * g9[3 * k + d];
      if (hess) {
        H9 = -lambda * pressure_ * K9;
        hess->add(3, tv.data(), H9.data());
      }
    }
  } else if (pressure_ != 0.0 && (grad || hess)) {
    // Follower pressure without a potential: residual -f(x), Jacobian -df/dx.
    for (const auto &tv : mesh_->tri) {
      Vec9 xp;
      stencil_x(tv, u, xp);
      kernels::pressure_force(xp, lambda * pressure_, &g9, hess ? &K9 : nullptr);
      if (grad)
        for (int k = 0; k < 3; ++k)
          for (int d = 0; d < 3; ++d)
            grad[3 * tv[k] + d] -= g9[3 * k + d];
      if (hess) {
        H9 = -K9;
        hess->add(3, tv.data(), H9.data());
      }
    }
  }
  return parts;
}

void Model::accept(const double *u) {
  for (auto &w : wings_) {
    if (w.kind != WingKind::Follow) continue;
    Vec9 y;
    stencil_x(w.v, u, y);
    Vec12 x;
    x.head<9>() = y;
    x.segment<3>(9) = y.segment<3>(3) + vec(w.wing);
    const double theta = kernels::hinge_angle(x, nullptr, nullptr);
    w.angle_ref = w.angle_ref + kernels::wrap_angle(kMomentSign * theta - w.angle_ref);
  }
}

} // namespace thinshell
