// The scene's geometric measures (include/thinshell/mesh/scene.hpp): the rest surface's span,
// triangles, edges and curvature, and its boundary as the supports hold it.
#include "thinshell/mesh/scene.hpp"

#include "thinshell/kernels/hinge_angle.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>

namespace thinshell {

namespace {

using V3 = Eigen::Vector3d;

V3 vec(const std::array<double, 3> &a) {
  return {a[0], a[1], a[2]};
}

// Histogram of the edges' curvature, kappa * span, in bins of 0.05 decades from 1e-4 to 1e4;
// bin 0 holds the flat edges (below 1e-4: a normal turning by less than 1e-4 radians over the
// span). Weighted by area, so the percentiles are over the surface, not over the edges.
constexpr int kBins = 160;
constexpr double kLogMin = -4.0, kBinWidth = 0.05;

int curvature_bin(double v) {
  if (!(v >= 1e-4)) return 0;
  const int b = 1 + static_cast<int>((std::log10(v) - kLogMin) / kBinWidth);
  return std::min(b, kBins);
}

double bin_centre(int b) {
  return std::pow(10.0, kLogMin + (b - 0.5) * kBinWidth);
}

// The radius of the 90th percentile (by area) of the curvature: the larger principal curvature
// over most of the surface (on a cylinder the edges across the generators see 1/R, those along
// them 0), not thrown off by a few folds or a coarse spot. Infinity when that is flat.
double percentile_radius(const std::vector<double> &hist, double span) {
  double total = 0, cum = 0;
  for (double w : hist)
    total += w;
  for (int b = 0; b <= kBins && total > 0; ++b) {
    cum += hist[b];
    if (cum >= 0.9 * total) return b > 0 ? span / bin_centre(b) : HUGE_VAL;
  }
  return HUGE_VAL;
}

// The normal curvature across an interior edge x1-x2 with wings x0, x3 at distances d0, d3 from
// it: the dihedral angle over (d0 + d3)/2, the distance between the middles of the triangles'
// extents across the edge. A flat triangle inscribed in a cylinder has the surface normal of
// that middle when an edge lies along the generators (exact there: the 90th percentile then
// finds R), and in a sphere the normal of its circumcentre, closer to the edge: on a sphere
// of near-equilateral triangles this gives 1.5 R. So R is not underestimated, and the checks
// that a small R triggers (thick, boundary layer, curved) err on the side of silence.
double edge_curvature(const V3 &x0, const V3 &x1, const V3 &x2, const V3 &x3, double d0,
                      double d3) {
  kernels::Vec12 X;
  X << x0, x1, x2, x3;
  return std::abs(kernels::hinge_angle(X, nullptr, nullptr)) / (0.5 * (d0 + d3));
}

// Boundary edge kinds, as far as the bending models' Poisson ratio is concerned.
enum EdgeKind { kFree = 0, kPinned = 1, kClamped = 2, kSymmetry = 3 };

// One boundary edge sent to rank 0: global vertex numbers a, b (counter-clockwise in its
// triangle), kind, the coordinates of a and b, its triangle's unit normal.
constexpr int kRecord = 12;

PetscErrorCode boundary_records(const LocalMesh &m, const SceneSupports &s,
                                std::vector<double> &rec) {
  PetscFunctionBeginUser;
  rec.clear();
  for (std::size_t b = 0; b < m.boundary.size(); ++b) {
    const auto &be = m.boundary[b];
    const V3 xa = vec(m.x[be.a]), xb = vec(m.x[be.b]), xc = vec(m.x[be.c]);
    const V3 n = (xa - xc).cross(xb - xc).normalized();
    int kind = s.edge[b] == SceneSupports::kClamped    ? kClamped
               : s.edge[b] == SceneSupports::kSymmetry ? kSymmetry
                                                       : -1;
    if (kind < 0) {
      // Held when the components fixed at both ends carry the normal displacement: the free
      // components' share of the unit normal below 0.1 (about 6 degrees). A pinned edge, a
      // diaphragm (u_x, u_z held on an arc in the x-z plane), a prescribed displacement.
      const unsigned both = s.held[be.a] & s.held[be.b];
      double share = 0;
      for (int d = 0; d < 3; ++d)
        if (!(both >> d & 1u)) share += n[d] * n[d];
      kind = share < 0.01 ? kPinned : kFree;
    }
    rec.push_back(static_cast<double>(m.global[be.a]));
    rec.push_back(static_cast<double>(m.global[be.b]));
    rec.push_back(kind);
    for (const V3 *p : {&xa, &xb, &n})
      rec.insert(rec.end(), p->data(), p->data() + 3);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// On rank 0, from every boundary edge: total and free length, and the smooth geodesic turning
// of the pinned edges (the turning about the surface normal at each vertex where two pinned
// edges meet, without corners).
void boundary_measures(const std::vector<double> &all, double out[3]) {
  const std::size_t n = all.size() / kRecord;
  std::map<long long, std::size_t> pinned_from; // start vertex -> pinned edge
  double length = 0, free_length = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double *r = &all[kRecord * i];
    const double l = (V3(r[6], r[7], r[8]) - V3(r[3], r[4], r[5])).norm();
    length += l;
    if (r[2] == kFree) free_length += l;
    if (r[2] == kPinned) pinned_from[static_cast<long long>(r[0])] = i;
  }
  double turning = 0;
  for (const auto &kv : pinned_from) {
    const double *r1 = &all[kRecord * kv.second];
    auto next = pinned_from.find(static_cast<long long>(r1[1]));
    if (next == pinned_from.end()) continue;
    const double *r2 = &all[kRecord * next->second];
    const V3 t1 = (V3(r1[6], r1[7], r1[8]) - V3(r1[3], r1[4], r1[5])).normalized();
    const V3 t2 = (V3(r2[6], r2[7], r2[8]) - V3(r2[3], r2[4], r2[5])).normalized();
    const V3 nv = (V3(r1[9], r1[10], r1[11]) + V3(r2[9], r2[10], r2[11])).normalized();
    const double turn = std::abs(std::atan2(t1.cross(t2).dot(nv), t1.dot(t2)));
    if (turn < scene::kCornerAngle) turning += turn;
  }
  out[0] = length;
  out[1] = free_length;
  out[2] = turning;
}

} // namespace

namespace {

// The bounding box's largest side.
PetscErrorCode measure_span(const LocalMesh &m, SceneGeometry &g) {
  const MPI_Comm comm = m.comm;
  PetscFunctionBeginUser;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto &x : m.x)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], x[d]);
      hi[d] = std::max(hi[d], x[d]);
    }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, lo, 3, MPI_DOUBLE, MPI_MIN, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, hi, 3, MPI_DOUBLE, MPI_MAX, comm));
  g.span = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Triangles: area, mean normal (flatness), right angles, slivers.
PetscErrorCode measure_triangles(const LocalMesh &m, SceneGeometry &g) {
  const MPI_Comm comm = m.comm;
  PetscFunctionBeginUser;
  const double right_cos = std::sin(scene::kRightAngleTolDeg * M_PI / 180.0);
  double sums[4] = {0, 0, 0, 0};   // area, area-weighted normal
  long long counts[3] = {0, 0, 0}; // triangles, right-angled, slivers
  struct {
    double aspect;
    int rank;
  } worst{0.0, m.rank};
  long long worst_tag = -1;
  for (std::size_t t = 0; t < m.tri.size(); ++t) {
    const V3 p = vec(m.x[m.tri[t][0]]), q = vec(m.x[m.tri[t][1]]), r = vec(m.x[m.tri[t][2]]);
    const V3 N = (q - p).cross(r - p);
    sums[0] += 0.5 * N.norm();
    for (int d = 0; d < 3; ++d)
      sums[1 + d] += 0.5 * N[d];
    const V3 e[3] = {r - q, p - r, q - p}; // opposite p, q, r
    double lmax2 = 0;
    bool right = false;
    for (int k = 0; k < 3; ++k) {
      lmax2 = std::max(lmax2, e[k].squaredNorm());
      const V3 &u = e[(k + 1) % 3], &v = e[(k + 2) % 3]; // the edges at vertex k
      right = right || std::abs(u.dot(v)) < right_cos * u.norm() * v.norm();
    }
    // Longest edge over smallest altitude: l_max / (2 A / l_max) = l_max^2 / |N|.
    const double aspect = lmax2 / N.norm();
    ++counts[0];
    counts[1] += right;
    counts[2] += aspect > scene::kSliverAspect;
    if (aspect > worst.aspect) {
      worst.aspect = aspect;
      worst_tag = static_cast<long long>(m.tri_tag[t]);
    }
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 4, MPI_DOUBLE, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, counts, 3, MPI_LONG_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm));
  PetscCallMPI(MPI_Bcast(&worst_tag, 1, MPI_LONG_LONG, worst.rank, comm));
  g.area = sums[0];
  const V3 nsum(sums[1], sums[2], sums[3]);
  g.flat = g.area > 0 && nsum.norm() > scene::kFlatness * g.area;
  if (nsum.norm() > 0)
    g.normal = {nsum[0] / nsum.norm(), nsum[1] / nsum.norm(), nsum[2] / nsum.norm()};
  g.triangles = counts[0];
  g.right = counts[1];
  g.slivers = counts[2];
  g.worst_aspect = worst.aspect;
  g.worst_tag = worst_tag;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Interior edges (each once: a hinge belongs to one rank): neighbour symmetry, curvature;
// and the mean length of all edges.
PetscErrorCode measure_edges(const LocalMesh &m, SceneGeometry &g) {
  const MPI_Comm comm = m.comm;
  PetscFunctionBeginUser;
  std::vector<double> hist(kBins + 1, 0.0);
  double edge_sum[2] = {0, 0};  // length, count (interior and boundary edges, each once)
  long long sym[3] = {0, 0, 0}; // hinges, point-symmetric, mirror only
  for (const auto &h : m.hinge) {
    const V3 x0 = vec(m.x[h[0]]), x1 = vec(m.x[h[1]]), x2 = vec(m.x[h[2]]), x3 = vec(m.x[h[3]]);
    const V3 e = x2 - x1;
    const double l = e.norm();
    const V3 u = e / l;
    const double s0 = (x0 - x1).dot(u), s3 = (x3 - x1).dot(u);
    const double d0 = (x0 - x1 - s0 * u).norm(), d3 = (x3 - x1 - s3 * u).norm();
    const double tol = scene::kSymmetryTol * l;
    const bool same_d = std::abs(d0 - d3) < tol;
    const bool point = same_d && std::abs(s0 + s3 - l) < tol;
    const bool mirror = same_d && std::abs(s0 - s3) < tol;
    ++sym[0];
    sym[1] += point;
    sym[2] += mirror && !point;
    const double area = 0.5 * l * (d0 + d3);
    hist[curvature_bin(edge_curvature(x0, x1, x2, x3, d0, d3) * g.span)] += area / 3.0;
    edge_sum[0] += l;
    edge_sum[1] += 1;
  }
  for (const auto &be : m.boundary) {
    edge_sum[0] += (vec(m.x[be.a]) - vec(m.x[be.b])).norm();
    edge_sum[1] += 1;
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, hist.data(), kBins + 1, MPI_DOUBLE, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, edge_sum, 2, MPI_DOUBLE, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sym, 3, MPI_LONG_LONG, MPI_SUM, comm));
  g.hinges = sym[0];
  g.point_sym = sym[1];
  g.mirror_only = sym[2];
  g.mean_edge = edge_sum[1] > 0 ? edge_sum[0] / edge_sum[1] : 0.0;
  g.radius = percentile_radius(hist, g.span);
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Boundary edges, gathered on rank 0 (a boundary has far fewer edges than the surface): free
// and pinned length, turning; and the free vertex dofs.
PetscErrorCode measure_boundary(const LocalMesh &m, const SceneSupports &s, SceneGeometry &g) {
  const MPI_Comm comm = m.comm;
  PetscFunctionBeginUser;
  const std::vector<unsigned> &fixed = s.held;
  g.free_vertex_dofs = 0;
  for (int v = 0; v < m.num_owned; ++v)
    for (int d = 0; d < 3; ++d)
      g.free_vertex_dofs += (fixed[v] >> d & 1u) ? 0 : 1;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &g.free_vertex_dofs, 1, MPI_LONG_LONG, MPI_SUM, comm));
  std::vector<double> rec, all;
  PetscCall(boundary_records(m, s, rec));
  const int mine = static_cast<int>(rec.size());
  std::vector<int> sizes(m.size), offsets(m.size, 0);
  PetscCallMPI(MPI_Gather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, comm));
  if (m.rank == 0) {
    for (int r = 1; r < m.size; ++r)
      offsets[r] = offsets[r - 1] + sizes[r - 1];
    all.resize(offsets[m.size - 1] + sizes[m.size - 1]);
  }
  PetscCallMPI(MPI_Gatherv(rec.data(), mine, MPI_DOUBLE, all.data(), sizes.data(), offsets.data(),
                           MPI_DOUBLE, 0, comm));
  double bm[3] = {0, 0, 0};
  if (m.rank == 0) boundary_measures(all, bm);
  PetscCallMPI(MPI_Bcast(bm, 3, MPI_DOUBLE, 0, comm));
  g.boundary_length = bm[0];
  g.free_length = bm[1];
  g.pinned_turning = bm[2];
  g.mean_boundary_edge = m.global_boundary > 0 ? bm[0] / m.global_boundary : 0.0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

PetscErrorCode measure_scene(const LocalMesh &mesh, const SceneSupports &supports,
                             SceneGeometry &g) {
  PetscFunctionBeginUser;
  g = SceneGeometry();
  PetscCall(measure_span(mesh, g));
  PetscCall(measure_triangles(mesh, g));
  PetscCall(measure_edges(mesh, g)); // after the span: curvature is binned against it
  PetscCall(measure_boundary(mesh, supports, g));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
