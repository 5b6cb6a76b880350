// Probes: the displacement at a rest point, interpolated on the nearest triangle of the whole mesh;
// and the triangles' samples gathered to rank 0 (gather_triangle_samples).
#include "thinshell/io/closest_point.hpp"
#include "thinshell/io/output.hpp"

#include "io_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace thinshell {

PetscErrorCode find_probe_triangle(const LocalMesh &mesh, const Vec3 &point, ProbeTriangle &hit) {
  PetscFunctionBeginUser;
  PetscCheck(mesh.global_triangles > 0, mesh.comm, PETSC_ERR_ARG_WRONG,
             "probe at (%g, %g, %g): the mesh has no triangles", point[0], point[1], point[2]);
  // The nearest local triangle; among equal distances the smallest gmsh tag, so that the winner
  // (and hence the interpolated value) does not depend on the partition.
  const double inf = std::numeric_limits<double>::infinity();
  double best_d2 = inf;
  std::uint64_t best_tag = std::numeric_limits<std::uint64_t>::max();
  int best_t = -1;
  ClosestPoint best_cp{{0, 0, 0}, inf};
  for (std::size_t t = 0; t < mesh.tri.size(); ++t) {
    const auto &v = mesh.tri[t];
    const ClosestPoint cp =
        closest_point_on_triangle(point, mesh.x[v[0]], mesh.x[v[1]], mesh.x[v[2]]);
    const std::uint64_t tag = mesh.tri_tag[t];
    if (cp.distance2 < best_d2 || (cp.distance2 == best_d2 && tag < best_tag)) {
      best_d2 = cp.distance2;
      best_tag = tag;
      best_t = static_cast<int>(t);
      best_cp = cp;
    }
  }

  // Global winner: smallest distance, then smallest tag (triangles are owned by one rank each,
  // so the tag names one rank).
  double global_d2 = inf;
  PetscCallMPI(MPI_Allreduce(&best_d2, &global_d2, 1, MPI_DOUBLE, MPI_MIN, mesh.comm));
  std::uint64_t my_tag =
      (best_t >= 0 && best_d2 == global_d2) ? best_tag : std::numeric_limits<std::uint64_t>::max();
  std::uint64_t global_tag = 0;
  PetscCallMPI(MPI_Allreduce(&my_tag, &global_tag, 1, MPI_UINT64_T, MPI_MIN, mesh.comm));
  int my_root = (best_t >= 0 && best_d2 == global_d2 && best_tag == global_tag)
                    ? mesh.rank
                    : std::numeric_limits<int>::max();
  int root = 0;
  PetscCallMPI(MPI_Allreduce(&my_root, &root, 1, MPI_INT, MPI_MIN, mesh.comm));
  PetscCheck(root != std::numeric_limits<int>::max(), mesh.comm, PETSC_ERR_PLIB,
             "probe at (%g, %g, %g): no nearest triangle found (distance %g)", point[0], point[1],
             point[2], global_d2);
  hit = ProbeTriangle();
  hit.root = root;
  hit.distance2 = global_d2;
  if (mesh.rank == root) {
    hit.triangle = best_t;
    for (int k = 0; k < 3; ++k)
      hit.bary[k] = best_cp.bary[k];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode probe_displacement(const LocalMesh &mesh, const double *u_local, const Vec3 &point,
                                  Vec3 &disp, double *distance,
                                  const std::vector<const Field *> *cell_fields,
                                  std::vector<std::pair<std::string, std::vector<double>>> *cells,
                                  const std::vector<const CornerField *> *corner_fields) {
  PetscFunctionBeginUser;
  PetscCheck(u_local || mesh.num_local() == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL,
             "probe_displacement: no displacement array");
  ProbeTriangle hit;
  PetscCall(find_probe_triangle(mesh, point, hit));
  const int root = hit.root, best_t = hit.triangle;
  const double global_d2 = hit.distance2;

  // The displacement, then the cell fields' values of the winning triangle.
  std::vector<double> out(3, 0.0);
  if (cell_fields)
    for (const Field *f : *cell_fields) {
      PetscCheck(f->center == FieldCenter::Cell &&
                     f->values.size() == mesh.tri.size() * f->components(),
                 PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
                 "probe_displacement: field '%s' is not a cell field of this rank's triangles",
                 f->name.c_str());
      out.resize(out.size() + static_cast<std::size_t>(f->components()), 0.0);
    }
  if (corner_fields)
    for (const CornerField *f : *corner_fields) {
      PetscCheck(f->values.size() == 3 * mesh.tri.size() * f->components(), PETSC_COMM_SELF,
                 PETSC_ERR_ARG_SIZ,
                 "probe_displacement: field '%s' is not a corner field of this rank's triangles",
                 f->name.c_str());
      out.resize(out.size() + static_cast<std::size_t>(f->components()), 0.0);
    }
  if (mesh.rank == root) {
    const auto &v = mesh.tri[best_t];
    for (int d = 0; d < 3; ++d)
      out[d] = hit.bary[0] * u_local[3 * v[0] + d] + hit.bary[1] * u_local[3 * v[1] + d] +
               hit.bary[2] * u_local[3 * v[2] + d];
    std::size_t at = 3;
    if (cell_fields)
      for (const Field *f : *cell_fields)
        for (int c = 0; c < f->components(); ++c)
          out[at++] = f->values[static_cast<std::size_t>(best_t) * f->components() + c];
    if (corner_fields)
      for (const CornerField *f : *corner_fields) {
        const int nc = f->components();
        const double *cv = &f->values[static_cast<std::size_t>(best_t) * 3 * nc];
        for (int c = 0; c < nc; ++c)
          out[at++] = hit.bary[0] * cv[c] + hit.bary[1] * cv[nc + c] + hit.bary[2] * cv[2 * nc + c];
      }
  }
  PetscCallMPI(MPI_Bcast(out.data(), static_cast<int>(out.size()), MPI_DOUBLE, root, mesh.comm));
  for (int d = 0; d < 3; ++d)
    disp[d] = out[d];
  if (cells) {
    cells->clear();
    std::size_t at = 3;
    if (cell_fields)
      for (const Field *f : *cell_fields) {
        cells->emplace_back(
            f->name, std::vector<double>(out.begin() + at, out.begin() + at + f->components()));
        at += f->components();
      }
    if (corner_fields)
      for (const CornerField *f : *corner_fields) {
        cells->emplace_back(
            f->name + "_nodal",
            std::vector<double>(out.begin() + at, out.begin() + at + f->components()));
        at += f->components();
      }
  }
  if (distance) *distance = std::sqrt(global_d2);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode check_probes(const LocalMesh &mesh, const std::vector<Probe> &probes) {
  PetscFunctionBeginUser;
  if (probes.empty()) PetscFunctionReturn(PETSC_SUCCESS);
  // Bounding box and longest edge of the rest mesh.
  double lo[3], hi[3], hmax = 0;
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::numeric_limits<double>::infinity();
    hi[d] = -lo[d];
  }
  for (const auto &x : mesh.x)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], x[d]);
      hi[d] = std::max(hi[d], x[d]);
    }
  for (const auto &t : mesh.tri)
    for (int k = 0; k < 3; ++k) {
      const auto &a = mesh.x[t[k]], &b = mesh.x[t[(k + 1) % 3]];
      hmax =
          std::max(hmax, std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                   (a[2] - b[2]) * (a[2] - b[2])));
    }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, lo, 3, MPI_DOUBLE, MPI_MIN, mesh.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, hi, 3, MPI_DOUBLE, MPI_MAX, mesh.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &hmax, 1, MPI_DOUBLE, MPI_MAX, mesh.comm));
  const double diag =
      std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double tol = std::max(1e-6 * diag, 0.5 * hmax);
  // Interpolating the rest coordinates gives the nearest surface point.
  std::vector<double> xl(3 * mesh.x.size());
  for (std::size_t v = 0; v < mesh.x.size(); ++v)
    for (int d = 0; d < 3; ++d)
      xl[3 * v + d] = mesh.x[v][d];
  for (const auto &p : probes) {
    Vec3 near;
    double dist = 0;
    PetscCall(probe_displacement(mesh, xl.data(), p.point, near, &dist));
    std::ostringstream msg;
    msg.precision(6);
    msg << "probe '" << p.name << "' at (" << p.point[0] << ", " << p.point[1] << ", " << p.point[2]
        << ") is " << dist << " from the surface of mesh '" << mesh.source
        << "' (nearest surface point (" << near[0] << ", " << near[1] << ", " << near[2]
        << "); allowed: " << tol << "); give -probe_" << p.name << " a rest point on the surface";
    PetscCheck(dist <= tol, mesh.comm, PETSC_ERR_USER_INPUT, "%s", msg.str().c_str());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode gather_triangle_samples(const LocalMesh &mesh, const std::vector<double> &values,
                                       std::vector<TriangleSample> &on_root) {
  PetscFunctionBeginUser;
  std::vector<double> mine;
  mine.reserve(5 * mesh.tri.size());
  for (std::size_t t = 0; t < mesh.tri.size(); ++t) {
    const auto &a = mesh.x[mesh.tri[t][0]], &b = mesh.x[mesh.tri[t][1]],
               &c = mesh.x[mesh.tri[t][2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    for (int d = 0; d < 3; ++d)
      mine.push_back((a[d] + b[d] + c[d]) / 3.0);
    mine.push_back(0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]));
    mine.push_back(t < values.size() ? values[t] : 0.0);
  }
  std::vector<double> all;
  PetscCall(io_detail::gather_to_root(mesh.comm, mine, 5, MPI_DOUBLE, all));
  on_root.clear();
  for (std::size_t i = 0; i + 5 <= all.size(); i += 5)
    on_root.push_back({{all[i], all[i + 1], all[i + 2]}, all[i + 3], all[i + 4]});
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
