// Probes: the displacement at a rest point, interpolated on the nearest triangle of the whole mesh.
#include "thinshell/io/closest_point.hpp"
#include "thinshell/io/output.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace thinshell {

PetscErrorCode probe_displacement(const LocalMesh &mesh, const double *u_local, const Vec3 &point,
                                  Vec3 &disp, double *distance) {
  PetscFunctionBeginUser;
  PetscCheck(mesh.global_triangles > 0, mesh.comm, PETSC_ERR_ARG_WRONG,
             "probe at (%g, %g, %g): the mesh has no triangles", point[0], point[1], point[2]);
  PetscCheck(u_local || mesh.num_local() == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL,
             "probe_displacement: no displacement array");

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

  double out[3] = {0, 0, 0};
  if (mesh.rank == root) {
    const auto &v = mesh.tri[best_t];
    for (int d = 0; d < 3; ++d)
      out[d] = best_cp.bary[0] * u_local[3 * v[0] + d] + best_cp.bary[1] * u_local[3 * v[1] + d] +
               best_cp.bary[2] * u_local[3 * v[2] + d];
  }
  PetscCallMPI(MPI_Bcast(out, 3, MPI_DOUBLE, root, mesh.comm));
  for (int d = 0; d < 3; ++d)
    disp[d] = out[d];
  if (distance) *distance = std::sqrt(global_d2);
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
