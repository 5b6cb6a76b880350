// The loads (docs/theory/supports.md), all scaled by the load factor lambda:
//   end moments  -load_moment: potential -M phi, phi the rotation of each boundary triangle about
//                its edge against a wing normal to the edge, unwrapped beyond pi (roll-up);
//   dead loads   -load_traction, -load_force, and the pressure of the linear model: potential
//                -f . u;
//   pressure     -load_pressure along the deformed normal: the potential -p (V - V_rest), V the
//                volume of the cones from an origin on every symmetry plane, where every
//                boundary edge is held or lies on a symmetry plane; elsewhere a follower load
//                without a potential (its residual and Jacobian only).
#include "terms.hpp"

#include "thinshell/kernels/pressure.hpp"
#include "thinshell/kernels/volume.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <set>

namespace thinshell {

namespace {

using kernels::Mat12;
using kernels::Mat9;
using kernels::Vec12;
using kernels::Vec9;

// Sign between the hinge angle against the flat continuation and the rotation of a boundary
// triangle about its edge a -> b (right-hand rule).
constexpr double kMomentSign = -1.0;

class MomentLoads {
public:
  explicit MomentLoads(const LocalMesh &m) : mesh_(m) {}
  PetscErrorCode add(const std::string &group, double moment);
  bool empty() const { return wings_.empty(); }

  void evaluate(const double *u, double lambda, const Scatter &out, double &energy) const {
    for (const auto &w : wings_) {
      Vec9 g9;
      Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9;
      energy += element(w, u, lambda, out.wants_gradient() ? &g9 : nullptr,
                        out.wants_hessian() ? &H9 : nullptr);
      out.add(3, w.v.data(), g9.data(), H9.data());
    }
  }

  void for_each_stencil(const StencilVisitor &f) const {
    for (const auto &w : wings_)
      f(3, w.v.data());
  }

  // Minus the gradient of the potential, wing by wing.
  void load_forces(const double *u, double lambda, double *f, double &mag) const {
    for (const auto &w : wings_) {
      Vec9 g9;
      element(w, u, lambda, &g9, nullptr);
      for (int k = 0; k < 3; ++k) {
        double n2 = 0.0;
        for (int d = 0; d < 3; ++d) {
          const double gd = 0.0 + g9[3 * k + d];
          f[3 * w.v[k] + d] -= gd;
          n2 += gd * gd;
        }
        mag += std::sqrt(n2);
      }
    }
  }

  void accept(const double *u) {
    for (auto &w : wings_)
      w.angle_ref = w.angle_ref + kernels::wrap_angle(kMomentSign * angle(w, u) - w.angle_ref);
  }

private:
  // The boundary triangle (x0, x1, x2) = (c, a, b) and the wing x3 = x1 + d, d fixed.
  struct Wing {
    std::array<int, 3> v;
    std::array<double, 3> d;
    double moment;    ///< at load factor 1
    double angle_ref; ///< unwrapped angle at the last accepted state
  };

  Vec12 stencil(const Wing &w, const double *u) const {
    const Vec9 y = current_stencil<3>(mesh_, w.v, u);
    Vec12 x;
    x.head<9>() = y;
    x.segment<3>(9) = y.segment<3>(3) + vec(w.d);
    return x;
  }
  double angle(const Wing &w, const double *u) const {
    return kernels::hinge_angle(stencil(w, u), nullptr, nullptr);
  }

  // Potential of the moment: -M phi, phi = the rotation of the boundary triangle about its edge
  // since the rest state, unwrapped from the last accepted state (so it may exceed pi: roll-up
  // to a full circle). phi = kMomentSign * theta against the flat continuation x3 = x1 + d;
  // kMomentSign makes M > 0 turn the normal by the right-hand rule about a -> b. x3 depends on
  // x1: g9 = J^T g12, H9 = J^T H12 J.
  double element(const Wing &w, const double *u, double lambda, Vec9 *g9,
                 Eigen::Matrix<double, 9, 9, Eigen::RowMajor> *H9) const {
    const Vec12 x = stencil(w, u);
    Eigen::Matrix<double, 12, 9> J = Eigen::Matrix<double, 12, 9>::Zero();
    J.topRows<9>().setIdentity();
    J.block<3, 3>(9, 3).setIdentity();
    Vec12 g12;
    Mat12 H12;
    const double theta = kernels::hinge_angle(x, g9 ? &g12 : nullptr, H9 ? &H12 : nullptr);
    const double phi = w.angle_ref + kernels::wrap_angle(kMomentSign * theta - w.angle_ref);
    const double M = lambda * w.moment;
    if (g9) {
      g12 *= -M * kMomentSign;
      *g9 = J.transpose() * g12;
    }
    if (H9) {
      H12 *= -M * kMomentSign;
      *H9 = J.transpose() * H12 * J;
    }
    return -M * phi;
  }

  const LocalMesh &mesh_;
  std::vector<Wing> wings_;
};

PetscErrorCode MomentLoads::add(const std::string &group, double moment) {
  const LocalMesh &m = mesh_;
  const LocalGroup *grp;
  std::vector<int> verts;
  PetscFunctionBeginUser;
  const std::string opt = "option -load_moment (group " + group + ")";
  PetscCall(group_vertices(m, group, opt.c_str(), verts, &grp));
  PetscCheck(grp->dim == 1, m.comm, PETSC_ERR_USER_INPUT,
             "%s: a moment needs a boundary curve, but '%s' is a %s group", opt.c_str(),
             group.c_str(), grp->dim == 0 ? "point" : "surface");
  const std::vector<int> edges = boundary_edges_of(m, *grp);
  long missing = static_cast<long>(grp->edges.size()) - static_cast<long>(edges.size());
  double length = 0;
  for (int b : edges)
    length += (vec(m.x[m.boundary[b].a]) - vec(m.x[m.boundary[b].b])).norm();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &missing, 1, MPI_LONG, MPI_SUM, m.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &length, 1, MPI_DOUBLE, MPI_SUM, m.comm));
  PetscCheck(missing == 0, m.comm, PETSC_ERR_USER_INPUT,
             "%s: %ld edge(s) of curve '%s' are not on the boundary of the surface; a moment "
             "acts on a free boundary curve",
             opt.c_str(), missing, group.c_str());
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
    wings_.push_back(
        {{be.c, be.a, be.b}, {d[0], d[1], d[2]}, moment * (xb - xa).norm() / length, 0.0});
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Dead loads: a force per local dof at load factor 1 (only on rows this rank adds).
class DeadLoads {
public:
  explicit DeadLoads(std::vector<double> force) : force_(std::move(force)) {}
  void evaluate(const double *u, double lambda, const Scatter &out, double &energy) const {
    const int n = static_cast<int>(force_.size());
    for (int i = 0; i < n; ++i) {
      if (force_[i] == 0.0) continue;
      energy -= lambda * force_[i] * u[i];
      out.add_gradient(i, -(lambda * force_[i]));
    }
  }
  void load_forces(double lambda, double *f, double &mag) const {
    for (std::size_t v = 0; 3 * v < force_.size(); ++v) {
      double n2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double fd = lambda * force_[3 * v + d];
        f[3 * v + d] += fd;
        n2 += fd * fd;
      }
      mag += std::sqrt(n2);
    }
  }

private:
  std::vector<double> force_;
};

class Pressure {
public:
  Pressure(const LocalMesh &m, double p, bool potential, const std::array<double, 3> &origin)
      : mesh_(m), p_(p), potential_(potential), origin_(origin) {}
  bool conservative() const { return potential_; }

  void evaluate(const double *u, double lambda, const Scatter &out, double &energy) const {
    const bool grad = out.wants_gradient(), hess = out.wants_hessian();
    Vec9 g9;
    Mat9 K9;
    Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9;
    if (potential_) {
      // Potential -p (V - V_rest).
      for (const auto &tv : mesh_.tri) {
        Vec9 xp = current_stencil<3>(mesh_, tv, u), Xp;
        for (int k = 0; k < 3; ++k)
          for (int d = 0; d < 3; ++d) {
            xp[3 * k + d] -= origin_[d];
            Xp[3 * k + d] = mesh_.x[tv[k]][d] - origin_[d];
          }
        const double V = kernels::cone_volume(xp, grad ? &g9 : nullptr, hess ? &K9 : nullptr);
        energy -= lambda * p_ * (V - kernels::cone_volume(Xp, nullptr, nullptr));
        if (grad) g9 *= -(lambda * p_);
        if (hess) H9 = -lambda * p_ * K9;
        out.add(3, tv.data(), g9.data(), H9.data());
      }
    } else if (grad || hess) {
      // Follower pressure without a potential: residual -f(x), Jacobian -df/dx.
      for (const auto &tv : mesh_.tri) {
        kernels::pressure_force(current_stencil<3>(mesh_, tv, u), lambda * p_, &g9,
                                hess ? &K9 : nullptr);
        g9 = -g9;
        if (hess) H9 = -K9;
        out.add(3, tv.data(), g9.data(), H9.data());
      }
    }
  }

  void for_each_stencil(const StencilVisitor &f) const {
    for (const auto &t : mesh_.tri)
      f(3, t.data());
  }

  // Both forms: the forces p A n / 3 on the deformed triangles.
  void load_forces(const double *u, double lambda, double *f, double &mag) const {
    for (const auto &tv : mesh_.tri) {
      Vec9 g;
      kernels::pressure_force(current_stencil<3>(mesh_, tv, u), lambda * p_, &g, nullptr);
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          f[3 * tv[k] + d] += g[3 * k + d];
      mag += 3.0 * g.head<3>().norm();
    }
  }

private:
  const LocalMesh &mesh_;
  double p_;
  bool potential_;
  std::array<double, 3> origin_;
};

// The loads of a case: each part only where the case has it. Evaluated in the order moments, dead
// loads, pressure; their forces summed as dead loads, pressure, moments.
class LoadTerm : public Term {
public:
  explicit LoadTerm(const LocalMesh &m) : moments_(m) {}
  Part part() const override { return Part::Loads; }
  bool conservative() const override { return !pressure_ || pressure_->conservative(); }
  void evaluate(const double *u, double lambda, const Scatter &out, double &energy) const override {
    moments_.evaluate(u, lambda, out, energy);
    if (dead_) dead_->evaluate(u, lambda, out, energy);
    if (pressure_) pressure_->evaluate(u, lambda, out, energy);
  }
  void for_each_stencil(const StencilVisitor &f) const override {
    moments_.for_each_stencil(f);
    if (pressure_) pressure_->for_each_stencil(f);
  }
  void load_forces(const double *u, double lambda, double *f, double &mag) const override {
    if (dead_) dead_->load_forces(lambda, f, mag);
    if (pressure_) pressure_->load_forces(u, lambda, f, mag);
    moments_.load_forces(u, lambda, f, mag);
  }
  void accept(const double *u) override { moments_.accept(u); }

  MomentLoads moments_;
  std::unique_ptr<DeadLoads> dead_;
  std::unique_ptr<Pressure> pressure_;
};

// Whether the pressure has its volume potential: every boundary edge held at both ends or on a
// symmetry plane, and at most one symmetry plane normal to each axis (collective); and the
// volume's origin, on every symmetry plane. Two parallel planes cannot both hold the origin: the
// cones' volume would then miss a cap that changes as the edges on the other plane move in it.
PetscErrorCode pressure_potential(const LocalMesh &m, const MeshSupports &supports, bool *potential,
                                  std::array<double, 3> &origin) {
  PetscFunctionBeginUser;
  // Per axis the smallest and largest plane coordinate over all ranks (+-inf: no plane).
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  std::vector<char> held(m.num_local(), 1);
  {
    std::vector<int> count(m.num_local(), 0);
    for (int d : supports.constrained_dofs())
      if (d < 3 * m.num_local()) ++count[d / 3]; // not the edge rotations
    for (int v = 0; v < m.num_local(); ++v)
      held[v] = count[v] == 3;
  }
  std::set<std::array<int, 2>> mirror_edges;
  for (const auto &se : supports.symmetry()) {
    mirror_edges.insert({std::min(se.a, se.b), std::max(se.a, se.b)});
    lo[se.axis] = std::min(lo[se.axis], se.plane);
    hi[se.axis] = std::max(hi[se.axis], se.plane);
  }
  int closed = 1;
  for (const auto &be : m.boundary)
    if (!(held[be.a] && held[be.b]) &&
        !mirror_edges.count({std::min(be.a, be.b), std::max(be.a, be.b)}))
      closed = 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &closed, 1, MPI_INT, MPI_MIN, m.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, lo, 3, MPI_DOUBLE, MPI_MIN, m.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, hi, 3, MPI_DOUBLE, MPI_MAX, m.comm));
  for (int d = 0; d < 3; ++d) {
    origin[d] = lo[d] <= hi[d] ? lo[d] : 0.0;
    if (lo[d] < hi[d]) closed = 0; // two parallel planes
  }
  *potential = closed != 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The dead forces of -load_force on group `name`: equal shares on a point group, by length on
// a curve, by area on a surface. Collective.
PetscErrorCode add_group_force(const LocalMesh &m, const std::string &name, const Vec3 &F,
                               std::vector<double> &force) {
  const LocalGroup *grp;
  std::vector<int> verts;
  PetscFunctionBeginUser;
  const std::string opt = "option -load_force (group " + name + ")";
  PetscCall(group_vertices(m, name, opt.c_str(), verts, &grp));
  if (grp->dim == 0) {
    for (int v : verts)
      if (v < m.num_owned)
        for (int d = 0; d < 3; ++d)
          force[3 * v + d] += F[d] / grp->global_vertices;
  } else if (grp->dim == 1) {
    double length = 0;
    for (const auto &e : grp->edges)
      length += (vec(m.x[e[0]]) - vec(m.x[e[1]])).norm();
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &length, 1, MPI_DOUBLE, MPI_SUM, m.comm));
    for (const auto &e : grp->edges) {
      const double share = (vec(m.x[e[0]]) - vec(m.x[e[1]])).norm() / length / 2.0;
      for (int v : e)
        for (int d = 0; d < 3; ++d)
          force[3 * v + d] += F[d] * share;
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
          force[3 * v + d] += F[d] * share;
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

PetscErrorCode make_loads(const Case &c, const LocalMesh &m, const MeshSupports &supports,
                          std::vector<std::unique_ptr<Term>> &terms) {
  PetscFunctionBeginUser;
  auto loads = std::make_unique<LoadTerm>(m);
  // End moments.
  for (const auto &gm : c.load.moment)
    PetscCall(loads->moments_.add(gm.first, gm.second));
  // Dead loads: the linear model's pressure on the rest normals, the traction, the forces.
  std::vector<double> force(3 * m.num_local(), 0.0);
  const bool linear_pressure = c.load.pressure != 0.0 && c.model.linear;
  if (linear_pressure)
    for (const auto &t : m.tri) {
      Vec9 f;
      kernels::pressure_force(rest_stencil<3>(m, t), c.load.pressure, &f, nullptr);
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          force[3 * t[k] + d] += f[3 * k + d];
    }
  const auto &g = c.load.traction;
  const bool traction = g[0] != 0 || g[1] != 0 || g[2] != 0;
  if (traction)
    for (const auto &t : m.tri) {
      const double a = triangle_area(vec(m.x[t[0]]), vec(m.x[t[1]]), vec(m.x[t[2]]));
      for (int v : t)
        for (int d = 0; d < 3; ++d)
          force[3 * v + d] += g[d] * a / 3.0;
    }
  for (const auto &gf : c.load.force)
    PetscCall(add_group_force(m, gf.first, gf.second, force));
  if (linear_pressure || traction || !c.load.force.empty())
    loads->dead_ = std::make_unique<DeadLoads>(std::move(force));
  // The pressure along the deformed normal.
  if (c.load.pressure != 0.0 && !c.model.linear) {
    bool potential = false;
    std::array<double, 3> origin{0, 0, 0};
    PetscCall(pressure_potential(m, supports, &potential, origin));
    loads->pressure_ = std::make_unique<Pressure>(m, c.load.pressure, potential, origin);
  }
  if (!loads->moments_.empty() || loads->dead_ || loads->pressure_)
    terms.push_back(std::move(loads));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
