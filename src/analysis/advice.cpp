// Model advice (include/thinshell/analysis/advice.hpp): the measurements of the scene and of the
// solution (collective), and the decisions on them (pure), each with its reason.
#include "thinshell/analysis/advice.hpp"

#include "thinshell/io/json.hpp"
#include "thinshell/kernels/hinge_angle.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>

namespace thinshell {

namespace {

using V3 = Eigen::Vector3d;

V3 vec(const std::array<double, 3> &a) {
  return {a[0], a[1], a[2]};
}

std::string format(const char *f, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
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

// The displacement components the supports hold at each local vertex (bits x, y, z).
std::vector<unsigned> held_components(const Model &model) {
  const LocalMesh &m = model.mesh();
  std::vector<unsigned> fixed(m.num_local(), 0u);
  for (int d : model.constrained_dofs())
    if (d < 3 * m.num_local()) fixed[d / 3] |= 1u << (d % 3); // not the edge rotations
  return fixed;
}

PetscErrorCode boundary_records(const Case &c, const Model &model,
                                const std::vector<unsigned> &fixed, std::vector<double> &rec) {
  const LocalMesh &m = model.mesh();
  PetscFunctionBeginUser;
  std::vector<int> kind(m.boundary.size(), -1);
  const LocalGroup *g;
  for (const auto &name : c.bc.clamped) {
    PetscCall(m.find_group(name, "option -bc_clamped", &g));
    for (int b : model.boundary_edges_of(*g))
      kind[b] = kClamped;
  }
  for (int d = 0; d < 3; ++d)
    for (const auto &name : c.bc.symmetry[d]) {
      PetscCall(m.find_group(name, "option -bc_symmetry", &g));
      for (int b : model.boundary_edges_of(*g))
        if (kind[b] < 0) kind[b] = kSymmetry;
    }
  rec.clear();
  for (std::size_t b = 0; b < m.boundary.size(); ++b) {
    const auto &be = m.boundary[b];
    const V3 xa = vec(m.x[be.a]), xb = vec(m.x[be.b]), xc = vec(m.x[be.c]);
    const V3 n = (xa - xc).cross(xb - xc).normalized();
    if (kind[b] < 0) {
      // Held when the components fixed at both ends carry the normal displacement: the free
      // components' share of the unit normal below 0.1 (about 6 degrees). A pinned edge, a
      // diaphragm (u_x, u_z held on an arc in the x-z plane), a prescribed displacement.
      const unsigned both = fixed[be.a] & fixed[be.b];
      double share = 0;
      for (int d = 0; d < 3; ++d)
        if (!(both >> d & 1u)) share += n[d] * n[d];
      kind[b] = share < 0.01 ? kPinned : kFree;
    }
    rec.push_back(static_cast<double>(m.global[be.a]));
    rec.push_back(static_cast<double>(m.global[be.b]));
    rec.push_back(kind[b]);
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
    if (turn < advice::kCornerAngle) turning += turn;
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
  const double right_cos = std::sin(advice::kRightAngleTolDeg * M_PI / 180.0);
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
    counts[2] += aspect > advice::kSliverAspect;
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
  g.flat = g.area > 0 && nsum.norm() > advice::kFlatness * g.area;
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
    const double tol = advice::kSymmetryTol * l;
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
PetscErrorCode measure_boundary(const Case &c, const Model &model, SceneGeometry &g) {
  const LocalMesh &m = model.mesh();
  const MPI_Comm comm = m.comm;
  PetscFunctionBeginUser;
  const std::vector<unsigned> fixed = held_components(model);
  g.free_vertex_dofs = 0;
  for (int v = 0; v < m.num_owned; ++v)
    for (int d = 0; d < 3; ++d)
      g.free_vertex_dofs += (fixed[v] >> d & 1u) ? 0 : 1;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &g.free_vertex_dofs, 1, MPI_LONG_LONG, MPI_SUM, comm));
  std::vector<double> rec, all;
  PetscCall(boundary_records(c, model, fixed, rec));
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

PetscErrorCode measure_scene(const Case &c, const Model &model, SceneGeometry &g) {
  PetscFunctionBeginUser;
  g = SceneGeometry();
  PetscCall(measure_span(model.mesh(), g));
  PetscCall(measure_triangles(model.mesh(), g));
  PetscCall(measure_edges(model.mesh(), g)); // after the span: curvature is binned against it
  PetscCall(measure_boundary(c, model, g));
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::string in_plane_loads(const Case &c, const SceneGeometry &g) {
  const V3 n(g.normal[0], g.normal[1], g.normal[2]);
  std::string what;
  auto in_plane = [&](const Vec3 &f, const std::string &name) {
    const V3 v(f[0], f[1], f[2]);
    if ((v - v.dot(n) * n).norm() > advice::kInPlaneFraction * v.norm())
      what += (what.empty() ? "" : ", ") + name;
  };
  in_plane(c.load.traction, "-load_traction");
  for (const auto &f : c.load.force)
    in_plane(f.second, "-load_force_" + f.first);
  for (const auto &d : c.bc.displace)
    in_plane(d.second, "-bc_displace_" + d.first);
  return what;
}

std::vector<Finding> advise_scene(const Case &c, const SceneGeometry &g) {
  using namespace advice;
  std::vector<Finding> out;
  const BendingModel model = c.model.bending;
  const double t = c.material.thickness, nu = c.material.nu;
  const double shallow = std::isfinite(g.radius) ? g.span * g.span / (g.radius * t) : 0.0;
  const bool curved = shallow > kCurvedParameter;
  const std::string morley = "use -model_bending morley (the material's nu on any mesh, about 2.5 "
                             "times the hinge model's cost)";
  const std::string hinge_nu =
      format("the hinge model's bending has an effective Poisson ratio of -1/3 whatever "
             "-material_nu (%g; HINGE_MATH.md section 5)",
             nu);

  if (model == BendingModel::Hinge) {
    // Curved shells: a shell's membrane-bending coupling carries nu. The hinge model put the
    // Scordelis-Lo roof (nu = 0) 10 % too stiff and the pinched hemisphere 46 % at every mesh
    // size (docs/VERIFICATION.md section 2). Curved: the shallow-shell parameter span^2/(R t)
    // above 1, from where the curvature changes a plate's response.
    if (curved)
      out.push_back({"hinge_nu_curved",
                     format("the shell is curved (radius of curvature about %.3g, span^2/(R t) = "
                            "%.3g), so its answer depends on nu, but %s: it put the Scordelis-Lo "
                            "roof 10 %% too stiff and the pinched hemisphere at half its "
                            "displacement",
                            g.radius, shallow, hinge_nu.c_str()),
                     morley});
    // Free edges: the free-edge conditions (M_n = 0, V_n = 0) carry nu through the twisting
    // moment; measured with the hinge model: the cantilever strip 1-2 %, the slit annular
    // plate 3 % off.
    if (g.free_length > kFreeFraction * g.boundary_length)
      out.push_back({"hinge_nu_free_edge",
                     format("%.3g of the boundary's length %.3g is free (no support holds its "
                            "normal displacement), and the moments at a free edge depend on nu, "
                            "but %s",
                            g.free_length, g.boundary_length, hinge_nu.c_str()),
                     morley});
    // A curved simply supported edge: M_n = D (w_nn + nu w_tt) = 0 with w_tt != 0 along it. A
    // simply supported disk deflects (5 + nu)/(1 + nu) q a^4/(64 D): with nu = -1/3 instead of
    // 0.3, 1.72 times as much (measured with the hinge model: +71 %).
    if (g.pinned_turning > kCurvedEdgeTurning)
      out.push_back({"hinge_nu_curved_support",
                     format("a simply supported (pinned) edge is curved (it turns by %.3g rad "
                            "along the surface), where the edge condition M_n = 0 depends on nu, "
                            "but %s: a simply supported disk then deflects %.2f times as much as "
                            "with nu = %g",
                            g.pinned_turning, hinge_nu.c_str(), 7.0 * (1.0 + nu) / (5.0 + nu), nu),
                     morley});
    // A flat plate loaded in its plane: its buckling and stress-stiffened bending involve the
    // twist term of the bending energy, which carries nu.
    if (g.flat) {
      const std::string what = in_plane_loads(c, g);
      if (!what.empty())
        out.push_back({"hinge_nu_inplane",
                       format("the plate is loaded in its plane (%s), so its buckling and "
                              "stress-stiffened bending involve the twist term of the bending "
                              "energy, which carries nu, but %s",
                              what.c_str(), hinge_nu.c_str()),
                       morley});
    }
    // Right-triangle meshes: the hinge weights 3|e|^2/A_e model a Kirchhoff plate only on
    // near-equilateral meshes; on the structured squares of docs/VERIFICATION.md (all three
    // diagonal patterns) the hinge model stays 6-57 % off at every refinement. Unstructured
    // gmsh meshes have at most 0.2 % right-angled triangles, structured ones 100 %.
    if (g.triangles > 0 && g.right > kRightFraction * g.triangles)
      out.push_back({"structured_mesh",
                     format("%.0f %% of the triangles are right-angled (a structured mesh), where "
                            "the hinge model's bending is anisotropic and too stiff: 6 to 57 %% "
                            "off on structured squares, at any refinement",
                            100.0 * g.right / g.triangles),
                     "use -model_bending morley (right on any mesh), or with the hinge model an "
                     "unstructured, near-equilateral mesh (gmsh's Frontal-Delaunay, no "
                     "Transfinite)"});
  }
  // Alternating diagonals: the averaged mid-edge normal is exact where neighbours are
  // point-symmetric about their edge, not across mirror images; the structured squares with
  // alternating diagonals came out 23-40 % off (with the diagonals one way, within 1.5 %).
  // Mirror-image neighbours: 65 % of the interior edges with alternating diagonals, at most
  // 6.5 % on the unstructured meshes of the examples.
  if (model == BendingModel::Midedge && g.hinges > 0 && g.mirror_only > kMirrorFraction * g.hinges)
    out.push_back({"structured_mesh",
                   format("%.0f %% of the interior edges join mirror-image triangles that are not "
                          "point-symmetric about the edge (alternating diagonals), where the "
                          "averaged mid-edge normals are wrong: 23 to 40 %% off on such squares, "
                          "at any refinement",
                          100.0 * g.mirror_only / g.hinges),
                   "use -model_bending morley (right on any mesh), or a mesh with the diagonals "
                   "one way"});
  // Slivers: the hinge weights 3|e|^2/A_e grow with the aspect ratio, and the averaged
  // mid-edge normals lean on the slivers' neighbours: both lock the twist along the edge the
  // slivers line (a simply supported square with a strip of slivers of aspect 1e3 came out 30 %
  // too stiff with either). The morley model is unaffected there (+0.06 %, as without them), so
  // it gets no warning. The examples' meshes stay below an aspect of 3.
  if (g.slivers > 0 && (model == BendingModel::Hinge || model == BendingModel::Midedge))
    out.push_back({"sliver",
                   format("%lld sliver triangle(s) (longest edge over smallest altitude above %g; "
                          "the worst %.3g, gmsh element %lld), where the %s model's bending locks "
                          "the twist: a simply supported square with a strip of slivers came out "
                          "30 %% too stiff",
                          g.slivers, kSliverAspect, g.worst_aspect, g.worst_tag,
                          model == BendingModel::Hinge ? "hinge" : "averaged mid-edge"),
                   "use -model_bending morley (unaffected by slivers), or remesh without them "
                   "(no thin strips or near-coincident points)"});
  if (model == BendingModel::None) return out;
  // Thickness: Kirchhoff-Love theory neglects transverse shear, about 5 % of a simply supported
  // plate's deflection at t = span/10 (Mindlin: 1 + pi^2 (t/a)^2 / (3 (1 - nu) kappa)) and
  // growing as (t/span)^2; on a shell t is measured against the curvature radius too.
  {
    std::string what;
    if (t > kThickRatio * g.span) what = format("%.3g times the span (%.3g)", t / g.span, g.span);
    if (std::isfinite(g.radius) && t > kThickRatio * g.radius)
      what += format("%s%.3g times the radius of curvature (%.3g)", what.empty() ? "" : " and ",
                     t / g.radius, g.radius);
    if (!what.empty())
      out.push_back({"thick",
                     format("the thickness %g is %s, outside thin-shell theory (t below about a "
                            "tenth of each), which neglects transverse shear: about 5 %% of a "
                            "simply supported plate's deflection at t = span/10, growing as "
                            "(t/span)^2",
                            t, what.c_str()),
                     "read the result as the thin-shell limit, or use a shear-deformable "
                     "(Reissner-Mindlin) or solid model"});
  }
  // Boundary layer: at supports and edges a shell's bending decays over about sqrt(R t); the
  // Scordelis-Lo roof with morley was 3.5 % off at h = 0.8 sqrt(R t), 1.2 % at 0.4 and 0.3 % at
  // 0.2 (the pinched cylinder, whose point load adds its own scale, 15 % at 0.67 and 5.6 % at
  // 0.33). The boundary edges' mean length is the mesh size where the layer is.
  if (curved && g.mean_boundary_edge > kBoundaryLayerRatio * std::sqrt(g.radius * t)) {
    const double l = std::sqrt(g.radius * t);
    out.push_back({"boundary_layer",
                   format("the mesh is too coarse for the shell's bending boundary layer: its "
                          "boundary edges are %.3g long on average, but at supports and edges the "
                          "bending decays over about sqrt(R t) = %.3g (R = %.3g, t = %g), which "
                          "needs h at most sqrt(R t)/2 (the Scordelis-Lo roof: 3.5 %% off at "
                          "h = 0.8 sqrt(R t), 1.2 %% at 0.4)",
                          g.mean_boundary_edge, l, g.radius, t),
                   format("refine to h = %.3g or finer (-mesh_size for a .geo), at least near "
                          "the supports and free edges",
                          kBoundaryLayerRatio * l)});
  }
  // Nothing to solve: every displacement held by supports.
  if (g.free_vertex_dofs == 0)
    out.push_back({"all_held",
                   "every displacement of the mesh is held by a support (-bc_*): there is "
                   "nothing to solve for, and the result is the prescribed displacement",
                   "hold only what the structure needs (a boundary curve or a point, not the "
                   "whole surface)"});
  return out;
}

PetscErrorCode measure_solution(Assembler &assembler, Vec u, double lambda, SolutionMeasures &s) {
  const LocalMesh &m = assembler.model().mesh();
  std::vector<double> local;
  PetscFunctionBeginUser;
  PetscCall(assembler.local_values(u, lambda, local));
  double mx[2] = {0, 0};
  for (const auto &t : m.tri) {
    V3 X[3], x[3];
    for (int k = 0; k < 3; ++k) {
      X[k] = vec(m.x[t[k]]);
      x[k] = X[k] + V3(local[3 * t[k]], local[3 * t[k] + 1], local[3 * t[k] + 2]);
    }
    const V3 n0 = (X[1] - X[0]).cross(X[2] - X[0]).normalized();
    const V3 n1 = (x[1] - x[0]).cross(x[2] - x[0]).normalized();
    mx[1] = std::max(mx[1], std::atan2(n0.cross(n1).norm(), n0.dot(n1)));
    for (int k = 0; k < 3; ++k)
      mx[0] = std::max(mx[0], std::abs((x[k] - X[k]).dot(n0)));
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, mx, 2, MPI_DOUBLE, MPI_MAX, m.comm));
  s.max_deflection = mx[0];
  s.max_rotation = mx[1];
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<Finding> advise_solution(const Case &c, const SolutionMeasures &s) {
  using namespace advice;
  std::vector<Finding> out;
  const double t = c.material.thickness;
  // Small-deflection theory: a clamped plate stiffens by 0.488 (w/t)^2 of its linear stiffness
  // (Timoshenko, w/t + 0.488 (w/t)^3 = q a^4/(64 D t)): 0.5 % at w = t/10; a rotation of 0.05
  // rad changes the normals' direction by 0.1 % (1 - cos) and the loads' by 5 %.
  if (c.model.linear && c.analysis == AnalysisKind::Static) {
    const bool w = s.max_deflection > kDeflectionRatio * t, rot = s.max_rotation > kMaxRotation;
    if (w || rot) {
      std::string what;
      if (w)
        what = format("a deflection |w| of %.3g = %.3g t (above t/10)", s.max_deflection,
                      s.max_deflection / t);
      if (rot)
        what += format("%snormals turning by %.3g rad (above %g)", w ? " and " : "", s.max_rotation,
                       kMaxRotation);
      out.push_back({"linear_large_deflection",
                     format("-model_linear assumes small deflections, but the solution has %s, "
                            "where the stretching the deflection causes and the turning of the "
                            "loads change the answer (a clamped plate stiffens by 0.49 (w/t)^2; "
                            "the Scordelis-Lo roof's nonlinear answer is 16 %% smaller)",
                            what.c_str()),
                     "drop -model_linear (the nonlinear path, with -load_steps for large "
                     "deflections)"});
    }
  }
  return out;
}

// Along an equilibrium path the total potential energy E(lambda) has dE/dlambda = -q, q = f.u the
// loads' work per unit load factor (the load's potential is linear in lambda; f the load at
// lambda = 1). Along a stable path q does not decrease (dq/dlambda = f.K^-1 f > 0), so between two
// states a load step apart the energy can fall by at most dlambda q at the step's end. A larger
// fall means that no stable path joins them: load control jumped from a limit point to a far
// branch (a snap-through, a dynamic event a quasi-static solve steps over) and the energy the
// snap releases is in the difference (the hinged roof on the iterative path: 4.3 times the
// bound; the imperfect Euler strip's steep but stable rise past its buckling load stays below
// it, where a criterion on the growth of q alone raised a false alarm).
std::vector<Finding> advise_path(const Case &c, const std::vector<StepRecord> &steps) {
  using namespace advice;
  std::vector<Finding> out;
  if (c.model.linear || c.analysis != AnalysisKind::Static || c.steps.control != LoadControl::Load)
    return out;
  double lam = 0, energy = 0; // the previous converged state (first: the rest state)
  bool prev = false;          // lam and energy hold it
  for (const auto &st : steps) {
    if (!st.converged) continue;
    if (!std::isfinite(st.energy) || !std::isfinite(st.load_work)) return out;
    if (!prev && std::abs(st.load_factor - st.increment) <= 1e-12 * std::abs(st.load_factor))
      prev = true; // the first step started from rest: E(0) = 0
    if (prev) {
      const double dl = st.load_factor - lam, fall = energy - st.energy;
      const double bound = dl * st.load_work;
      if (dl > 0 && bound > 0 && fall > kSnapExcess * bound) {
        out.push_back(
            {"snap_through",
             format("under load control, between load factors %.6g and %.6g, the energy fell by "
                    "%.4g, %.3g times the most the loads can work along a stable path between the "
                    "two states (dlambda f.u = %.4g): the structure snapped through a limit point "
                    "to another equilibrium branch (a dynamic jump that a quasi-static analysis "
                    "steps over), so the path between those load factors is not followed and the "
                    "limit load is not reported",
                    lam, st.load_factor, fall, fall / bound, bound),
             "-load_control arclength follows the path through the limit point and reports it "
             "(with the stability of each step)"});
        break;
      }
    }
    lam = st.load_factor;
    energy = st.energy;
    prev = true;
  }
  return out;
}

PetscErrorCode Advice::report(MPI_Comm comm, const std::vector<Finding> &found) {
  PetscFunctionBeginUser;
  for (const auto &f : found) {
    bool known = false;
    for (const auto &k : findings_)
      known = known || k.code == f.code;
    if (known) continue;
    findings_.push_back(f);
    PetscCall(
        PetscPrintf(comm, "thinshell: warning: %s; %s\n", f.message.c_str(), f.remedy.c_str()));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Advice::before_solve(MPI_Comm comm, const Case &c, const SceneGeometry &g) {
  PetscFunctionBeginUser;
  PetscCall(report(comm, advise_scene(c, g)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Advice::after_solve(const Case &c, Assembler &assembler, Vec u,
                                   const std::vector<StepRecord> &steps) {
  PetscFunctionBeginUser;
  auto last =
      std::find_if(steps.rbegin(), steps.rend(), [](const StepRecord &s) { return s.converged; });
  if (last == steps.rend() || !u) PetscFunctionReturn(PETSC_SUCCESS);
  SolutionMeasures s;
  PetscCall(measure_solution(assembler, u, last->load_factor, s));
  PetscCall(report(assembler.model().mesh().comm, advise_solution(c, s)));
  PetscCall(report(assembler.model().mesh().comm, advise_path(c, steps)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::string Advice::json() const {
  std::vector<std::string> items;
  for (const auto &f : findings_)
    items.push_back(json::object({{"code", json::string(f.code)},
                                  {"message", json::string(f.message)},
                                  {"remedy", json::string(f.remedy)}}));
  return json::array(items);
}

} // namespace thinshell
