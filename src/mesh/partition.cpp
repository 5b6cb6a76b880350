#include "mesh_file.hpp"

#include <metis.h>

#include <stdexcept>

namespace thinshell {

std::vector<int> partition_triangles(const SurfaceMesh &mesh, const Topology &topo, int nparts,
                                     PartitionMethod method) {
  const int nt = mesh.num_triangles();
  std::vector<int> part(nt, 0);
  if (nparts <= 1 || nt == 0) return part;
  if (method == PartitionMethod::Simple || nt < nparts) {
    for (int t = 0; t < nt; ++t)
      part[t] = static_cast<int>((static_cast<long long>(t) * nparts) / nt);
    return part;
  }
  std::vector<std::int64_t> ptr;
  std::vector<int> adj;
  mesh_file::dual_graph(mesh, topo, ptr, adj);
  return mesh_file::metis_parts(ptr, adj, nparts);
}

std::vector<int> mesh_file::metis_parts(const std::vector<std::int64_t> &ptr,
                                        const std::vector<int> &adj, int nparts) {
  const int nt = static_cast<int>(ptr.size()) - 1;
  std::vector<int> part(nt, 0);
  if (nparts <= 1 || nt == 0) return part;
  std::vector<idx_t> xadj(ptr.begin(), ptr.end()), adjncy(adj.begin(), adj.end());
  idx_t n = nt, ncon = 1, np = nparts, objval = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1; // reproducible partitions
  std::vector<idx_t> p(nt);
  const int status =
      METIS_PartGraphKway(&n, &ncon, xadj.data(), adjncy.data(), nullptr, nullptr, nullptr, &np,
                          nullptr, nullptr, options, &objval, p.data());
  if (status != METIS_OK) throw std::runtime_error("METIS_PartGraphKway failed");
  for (int t = 0; t < nt; ++t)
    part[t] = static_cast<int>(p[t]);
  return part;
}

} // namespace thinshell
