// The supports of a case (include/thinshell/model/supports.hpp): constrained dofs, support
// groups, and the clamped and symmetry boundary edges the bending terms hold.
#include "thinshell/model/supports.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

namespace thinshell {

std::vector<int> boundary_edges_of(const LocalMesh &mesh, const LocalGroup &g) {
  std::vector<int> out;
  if (g.dim == 1) {
    std::set<std::array<int, 2>> edges;
    for (const auto &e : g.edges)
      edges.insert({std::min(e[0], e[1]), std::max(e[0], e[1])});
    for (int b = 0; b < static_cast<int>(mesh.boundary.size()); ++b) {
      const auto &be = mesh.boundary[b];
      if (edges.count({std::min(be.a, be.b), std::max(be.a, be.b)})) out.push_back(b);
    }
  } else {
    std::vector<char> in(mesh.num_local(), 0);
    for (int v : g.vertices)
      in[v] = 1;
    for (int b = 0; b < static_cast<int>(mesh.boundary.size()); ++b)
      if (in[mesh.boundary[b].a] && in[mesh.boundary[b].b]) out.push_back(b);
  }
  return out;
}

PetscErrorCode group_vertices(const LocalMesh &mesh, const std::string &name, const char *option,
                              std::vector<int> &vertices, const LocalGroup **g) {
  PetscFunctionBeginUser;
  PetscCall(mesh.find_group(name, option, g));
  PetscCheck((*g)->global_vertices > 0, mesh.comm, PETSC_ERR_USER_INPUT,
             "%s: physical group '%s' of mesh '%s' has no vertex on the triangles", option,
             name.c_str(), mesh.source.c_str());
  vertices = (*g)->vertices;
  PetscFunctionReturn(PETSC_SUCCESS);
}

int MeshSupports::group(const std::string &name) {
  for (std::size_t k = 0; k < groups_.size(); ++k)
    if (groups_[k].name == name) return static_cast<int>(k);
  groups_.push_back({name, {}});
  return static_cast<int>(groups_.size()) - 1;
}

void MeshSupports::hold(int d, double value, int group) {
  fixed_[d] = value;
  groups_[group].dofs.push_back(d);
}

PetscErrorCode MeshSupports::setup(const Case &c, const LocalMesh &mesh) {
  PetscFunctionBeginUser;
  mesh_ = &mesh;
  fixed_.clear();
  groups_.clear();
  clamped_.clear();
  symmetry_.clear();
  clamped_joints_.clear();
  const LocalMesh &m = mesh;
  auto fix = [&](const std::vector<int> &verts, int comp, double value, int grp) {
    for (int v : verts)
      hold(3 * v + comp, value, grp);
  };
  std::vector<int> verts;
  const LocalGroup *g;
  for (const auto &name : c.bc.clamped) {
    PetscCall(group_vertices(m, name, "option -bc_clamped", verts, &g));
    const int grp = group(name);
    for (int d = 0; d < 3; ++d)
      fix(verts, d, 0.0, grp);
    for (int b : boundary_edges_of(m, *g))
      clamped_.push_back({b, grp});
    for (const auto &tk : g->junction_edges)
      clamped_joints_.push_back({tk[0], tk[1], grp});
  }
  for (const auto &name : c.bc.pinned) {
    PetscCall(group_vertices(m, name, "option -bc_pinned", verts, &g));
    const int grp = group(name);
    for (int d = 0; d < 3; ++d)
      fix(verts, d, 0.0, grp);
  }
  const char *axis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    const std::string fixopt = std::string("option -bc_fix_") + axis[d];
    for (const auto &name : c.bc.fix[d]) {
      PetscCall(group_vertices(m, name, fixopt.c_str(), verts, &g));
      fix(verts, d, 0.0, group(name));
    }
    const std::string symopt = std::string("option -bc_symmetry_") + axis[d];
    for (const auto &name : c.bc.symmetry[d]) {
      PetscCall(group_vertices(m, name, symopt.c_str(), verts, &g));
      const int grp = group(name);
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
      long long joints = static_cast<long long>(g->junction_edges.size());
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &joints, 1, MPI_LONG_LONG, MPI_SUM, m.comm));
      PetscCheck(joints == 0, m.comm, PETSC_ERR_USER_INPUT,
                 "%s: group '%s' runs along a junction edge (three or more sheets): a symmetry "
                 "plane cuts the structure, so its edges are the sheets' free edges, not a "
                 "joint; remesh the half structure without the mirrored sheets",
                 symopt.c_str(), name.c_str());
      const double plane = 0.5 * (lo + hi);
      fix(verts, d, 0.0, grp);
      for (int b : boundary_edges_of(m, *g))
        symmetry_.push_back({b, m.boundary[b].a, m.boundary[b].b, d, plane, grp});
    }
  }
  for (const auto &gd : c.bc.displace) {
    const std::string opt = "option -bc_displace (group " + gd.first + ")";
    PetscCall(group_vertices(m, gd.first, opt.c_str(), verts, &g));
    const int grp = group(gd.first);
    for (int d = 0; d < 3; ++d)
      fix(verts, d, gd.second[d], grp);
  }
  finish();
  PetscFunctionReturn(PETSC_SUCCESS);
}

void MeshSupports::finish() {
  for (auto &sg : groups_) {
    std::sort(sg.dofs.begin(), sg.dofs.end());
    sg.dofs.erase(std::unique(sg.dofs.begin(), sg.dofs.end()), sg.dofs.end());
  }
  fixed_dofs_.clear();
  fixed_values_.clear();
  for (const auto &kv : fixed_) {
    fixed_dofs_.push_back(kv.first);
    fixed_values_.push_back(kv.second);
  }
}

} // namespace thinshell
