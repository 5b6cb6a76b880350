#include "thinshell/mesh/local_mesh.hpp"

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
  // Dual graph: triangles adjacent through an interior edge, or meeting at a junction.
  std::vector<idx_t> xadj(nt + 1, 0), adjncy;
  adjncy.reserve(3 * static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int e = topo.tri_edges[t][k];
      const auto &et = topo.edge_tris[e];
      if (et[1] == Topology::kJunction) {
        for (int s : topo.junctions[topo.junction_of[e]].tris)
          if (s != t) adjncy.push_back(s);
        continue;
      }
      const int s = et[0] == t ? et[1] : et[0];
      if (s >= 0) adjncy.push_back(s);
    }
    xadj[t + 1] = static_cast<idx_t>(adjncy.size());
  }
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
