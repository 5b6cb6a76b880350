// Support reactions and the equilibrium check.
//
// At a held dof the residual row is the constraint u_i - lambda ubar_i; the equilibrium of that
// dof is instead dE_int/du_i - f_i = r_i, r_i the reaction (the force the support exerts on the
// shell). Summed over every dof, the internal forces cancel (E_int does not change under a
// rigid motion of every point its terms see), except at the points that are no dofs: the fixed
// ghost wings and flaps of clamps and the mirror images on symmetry planes, where the supports
// act too (Model::support_point_forces). So the reactions plus the loads vanish up to the
// residual of the free dofs, and their sum is the equilibrium check.
#include "thinshell/assembly/assembler.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace thinshell {

namespace {

// What one state contributes: q = dE_int/du - f per local dof, the load forces f (3 per local
// vertex), the supports' point forces and the loads' magnitude.
struct Sample {
  std::vector<double> q, f;
  std::vector<Model::PointForce> points;
  double magnitude = 0;
};

void take_sample(const Model &model, const std::vector<double> &ul, double lambda, Sample &s) {
  const int nv = 3 * model.mesh().num_local();
  s.q.assign(model.num_local_dofs(), 0.0);
  s.f.assign(nv, 0.0);
  s.magnitude = 0;
  model.evaluate(ul.data(), lambda, s.q.data(), nullptr, false);
  model.load_forces(ul.data(), lambda, s.f.data(), &s.magnitude);
  for (int i = 0; i < nv; ++i)
    s.q[i] -= s.f[i];
  model.support_point_forces(ul.data(), lambda, s.points);
}

// s0 + ds/dt, ds/dt = (8 (s(h) - s(-h)) - (s(2h) - s(-2h))) / (12 h) (fourth order): the
// sample of the model linear about the state of s0. s[0..3] at t = h, -h, 2h, -2h.
void linearize(Sample &s0, const Sample s[4], double h) {
  auto d = [h](double p1, double m1, double p2, double m2) {
    return (8.0 * (p1 - m1) - (p2 - m2)) / (12.0 * h);
  };
  for (std::size_t i = 0; i < s0.q.size(); ++i)
    s0.q[i] += d(s[0].q[i], s[1].q[i], s[2].q[i], s[3].q[i]);
  for (std::size_t i = 0; i < s0.f.size(); ++i)
    s0.f[i] += d(s[0].f[i], s[1].f[i], s[2].f[i], s[3].f[i]);
  for (std::size_t k = 0; k < s0.points.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      s0.points[k].f[c] +=
          d(s[0].points[k].f[c], s[1].points[k].f[c], s[2].points[k].f[c], s[3].points[k].f[c]);
      s0.points[k].edge_moment[c] +=
          d(s[0].points[k].edge_moment[c], s[1].points[k].edge_moment[c],
            s[2].points[k].edge_moment[c], s[3].points[k].edge_moment[c]);
    }
}

void add(std::array<double, 3> &a, const Eigen::Vector3d &b) {
  for (int d = 0; d < 3; ++d)
    a[d] += b[d];
}

void add_force(Resultant &r, const Eigen::Vector3d &x, const Eigen::Vector3d &f) {
  add(r.force, f);
  add(r.moment, x.cross(f));
}

} // namespace

PetscErrorCode Assembler::reactions(Vec u, double lambda, Reactions &r, Vec u0) {
  PetscFunctionBeginUser;
  const Model &model = *model_;
  const LocalMesh &m = model.mesh();
  const int nl = m.num_local();
  std::vector<double> ul, base;
  PetscCall(local_values(u, lambda, ul));
  Sample s;
  if (!u0) {
    take_sample(model, ul, lambda, s);
    base = ul;
  } else {
    // The linear model about u0: every quantity is its value at u0 plus its derivative along
    // d = u - u0, by fourth-order central differences with a largest displacement of 1e-3 of
    // the model's size: the internal forces of a thin shell are large and cancel, so round-off
    // limits a small step (a second-order difference reaches 1e-8 at best on the Scordelis-Lo
    // roof); this one is at 2e-11 there.
    PetscCall(local_values(u0, lambda, base));
    double dmax = 0, size = 0;
    for (std::size_t i = 0; i < ul.size(); ++i)
      dmax = std::max(dmax, std::abs(ul[i] - base[i]));
    for (const auto &x : m.x)
      for (int d = 0; d < 3; ++d)
        size = std::max(size, std::abs(x[d]));
    double mx[2] = {dmax, size};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, mx, 2, MPI_DOUBLE, MPI_MAX, m.comm));
    take_sample(model, base, lambda, s);
    if (mx[0] > 0) {
      const double eps = 1e-3 * std::max(mx[1], 1e-300) / mx[0];
      Sample at[4];
      const double t[4] = {eps, -eps, 2 * eps, -2 * eps};
      std::vector<double> ut(ul.size());
      for (int k = 0; k < 4; ++k) {
        for (std::size_t i = 0; i < ul.size(); ++i)
          ut[i] = base[i] + t[k] * (ul[i] - base[i]);
        take_sample(model, ut, lambda, at[k]);
      }
      linearize(s, at, eps);
    }
  }
  auto position = [&](int v) {
    return Eigen::Vector3d(m.x[v][0] + base[3 * v], m.x[v][1] + base[3 * v + 1],
                           m.x[v][2] + base[3 * v + 2]);
  };
  auto unit = [](int c) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[c] = 1.0;
    return e;
  };

  const auto &groups = model.support_groups();
  const std::size_t ng = groups.size();
  r = Reactions();
  r.linear = u0 != nullptr;
  r.groups.assign(ng, Resultant());
  if (model.edge_dofs()) r.edge_moments.assign(ng, {0, 0, 0});
  for (const auto &g : groups)
    r.names.push_back(g.name);
  for (int d : model.constrained_dofs())
    if (d < 3 * nl) add_force(r.total, position(d / 3), s.q[d] * unit(d % 3));
  for (std::size_t k = 0; k < ng; ++k)
    for (int d : groups[k].dofs)
      if (d < 3 * nl) add_force(r.groups[k], position(d / 3), s.q[d] * unit(d % 3));
  for (const auto &p : s.points) {
    add_force(r.groups[p.group], p.x, p.f);
    add_force(r.total, p.x, p.f);
    if (!r.edge_moments.empty()) add(r.edge_moments[p.group], p.edge_moment);
  }
  double lever = 0;
  for (int v = 0; v < nl; ++v) {
    const Eigen::Vector3d x = position(v);
    add_force(r.load, x, Eigen::Vector3d(s.f[3 * v], s.f[3 * v + 1], s.f[3 * v + 2]));
    lever = std::max(lever, x.norm());
  }
  // Sum over the ranks (ghost entries are partial sums: each term lives on one rank).
  auto each_vector = [&r](auto &&f) {
    for (auto &g : r.groups) {
      f(g.force);
      f(g.moment);
    }
    for (auto &e : r.edge_moments)
      f(e);
    for (Resultant *t : {&r.total, &r.load}) {
      f(t->force);
      f(t->moment);
    }
  };
  std::vector<double> buf;
  each_vector(
      [&buf](const std::array<double, 3> &a) { buf.insert(buf.end(), a.begin(), a.end()); });
  buf.push_back(s.magnitude);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, buf.data(), static_cast<int>(buf.size()), MPI_DOUBLE,
                             MPI_SUM, m.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &lever, 1, MPI_DOUBLE, MPI_MAX, m.comm));
  std::size_t at = 0;
  each_vector([&](std::array<double, 3> &a) {
    for (double &v : a)
      v = buf[at++];
  });
  r.load_magnitude = buf[at];
  r.lever = lever;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
