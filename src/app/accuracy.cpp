#include "thinshell/app/accuracy.hpp"

#include "accuracy_loop.hpp"
#include "loop_math.hpp"

#include "thinshell/app/run.hpp"
#include "thinshell/io/json.hpp"
#include "thinshell/mesh/surface_mesh.hpp"
#include "thinshell/model/bending.hpp"
#include "thinshell/solver/memory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

namespace thinshell {

namespace {

using namespace accuracy_loop;
using loop_math::fmt;

/// Print one line on rank 0, formatted by the C library: PetscPrintf writes %g of a whole
/// number as "2." (its real-number convention), which the mesh lines should not show.
PetscErrorCode say(MPI_Comm comm, const char *format, ...) {
  char buf[4096];
  va_list ap;
  va_start(ap, format);
  std::vsnprintf(buf, sizeof buf, format, ap);
  va_end(ap);
  return PetscPrintf(comm, "%s", buf);
}

/// Write the output folder's summary.json: the best (latest solved) mesh's run with the loop.
PetscErrorCode write_summary(MPI_Comm comm, const Case &c, const RunResult &best,
                             const Loop &loop) {
  PetscFunctionBeginUser;
  SummaryInfo info = best.summary;
  info.sections.emplace_back("accuracy", loop.json());
  PetscCall(write_summary_file(comm, c.output.dir, info, best.steps, best.steps_written));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

PetscErrorCode run_accuracy(MPI_Comm comm, const Case &c, int &status) {
  PetscFunctionBeginUser;
  const double t_start = MPI_Wtime();
  PetscMPIInt ranks, rank;
  PetscCallMPI(MPI_Comm_size(comm, &ranks));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  // Every mesh is written into a staging folder inside the output folder and moved into it once
  // solved: the output folder always holds the latest good mesh, whatever happens to the next.
  const std::string staging = c.output.dir + "/.accuracy_mesh";
  Loop loop;
  loop.c = &c;
  loop.max_unknowns = c.accuracy.max_unknowns;
  std::string probe_names;
  for (const auto &p : c.output.probes)
    probe_names += (probe_names.empty() ? "" : ", ") + p.name;
  // A .msh has no geometry to remesh: its own mesh first, then its triangles split in four per
  // mesh (uniformly: the estimate cannot place gmsh's sizes on it).
  loop.split = file_extension(c.mesh.file) == ".msh";
  loop.adapt = c.accuracy.adapt && !loop.split;
  const bool adapt = loop.adapt;
  if (loop.split) {
    PetscCall(say(comm,
                  "accuracy: target %.3g (relative) on probe(s) %s; the .msh's own mesh first, "
                  "then its triangles split in four per mesh: a .msh has no geometry to remesh, "
                  "so the refinement is uniform%s (give the .geo for adaptive meshes); expected "
                  "order %g (%s)\n",
                  c.accuracy.target, probe_names.c_str(),
                  c.accuracy.adapt ? ", not adapted to the error estimate" : "",
                  expected_order(c.model.bending), c.model.bending.c_str()));
  }
  // The first mesh: coarser than the case's where the target allows (the sequence then goes
  // down to what the target needs, not up from the case's mesh): two refinements above the
  // mesh whose error a plate's deflection would have at the target (about 3 (h / L)^2 with the
  // geometry's extent L), at most L / 8, never finer than the case's.
  double extent = rank == 0 && !loop.split ? geometry_extent(c.mesh.file) : 0;
  PetscCallMPI(MPI_Bcast(&extent, 1, MPI_DOUBLE, 0, comm));
  const double r = c.accuracy.refine;
  double h = c.mesh.size;
  if (extent > 0)
    h = std::max(h, std::min(extent / 8, extent * r * r * std::sqrt(c.accuracy.target / 3)));
  if (!loop.split)
    PetscCall(say(comm,
                  "accuracy: target %.3g (relative) on probe(s) %s; first mesh h = %g (the "
                  "case's %g), then %s; expected order %g (%s)\n",
                  c.accuracy.target, probe_names.c_str(), h, c.mesh.size,
                  adapt ? "adapted to the error estimate" : "uniform",
                  expected_order(c.model.bending), c.model.bending.c_str()));
  RunResult best; // the latest solved mesh, whose output the folder holds
  bool have_best = false;
  double predicted_s = std::numeric_limits<double>::quiet_NaN();
  double predicted_gb = std::numeric_limits<double>::quiet_NaN();
  SizeField field;
  for (int k = 0;; ++k) {
    double ratio = r;
    if (k > 0) {
      // Cost of the next mesh from the last ones: unknowns grow like ratio^2 (a surface mesh),
      // time with the exponent measured between the last two meshes (at least linear; 1.2, the
      // direct solver's growth at these sizes, after one mesh), memory by the estimate the run
      // itself checks (src/solver/memory.cpp), scaled like this mesh's.
      // A split halves every side: the ratio is 2, whatever the target needs.
      ratio = loop.split ? 2.0 : next_ratio(c, loop.meshes, loop.est);
      const MeshRecord &m = loop.meshes.back();
      // A step the unknowns limit cuts short still refines, as far as it allows.
      if (!loop.split && m.unknowns * ratio * ratio > loop.max_unknowns &&
          m.unknowns * 1.25 * 1.25 <= 0.98 * loop.max_unknowns)
        ratio = std::sqrt(0.98 * loop.max_unknowns / m.unknowns);
      const double n_next = m.unknowns * ratio * ratio;
      double alpha = 1.2;
      if (loop.meshes.size() >= 2) {
        const MeshRecord &m0 = loop.meshes[loop.meshes.size() - 2];
        if (m0.seconds > 0 && m.seconds > 0 && m.unknowns > m0.unknowns)
          alpha = std::clamp(std::log(m.seconds / m0.seconds) /
                                 std::log(double(m.unknowns) / double(m0.unknowns)),
                             1.0, 2.0);
      }
      predicted_s = m.seconds * std::pow(n_next / m.unknowns, alpha);
      const MemoryEstimate &me = best.memory;
      const double nz_per = me.matrix_nonzeros / std::max<double>(1, m.unknowns);
      const double need =
          predicted_memory(n_next, nz_per * n_next, ranks, me.factor) * me.machine_share;
      predicted_gb = need / 1e9;
      h /= ratio;
      PetscCall(say(comm,
                    "accuracy: next mesh %s%g: about %.2g unknowns, %.2g s, %.2g GB "
                    "(predicted)\n",
                    adapt        ? "adapted, h_effective "
                    : loop.split ? "split, h_effective "
                                 : "h = ",
                    adapt || loop.split ? m.h_effective / ratio : h, n_next, predicted_s,
                    predicted_gb));
      char why[512] = "";
      if (n_next > loop.max_unknowns)
        std::snprintf(why, sizeof why,
                      "the next mesh (about %.2g unknowns) exceeds -accuracy_max_unknowns %.6g",
                      n_next, loop.max_unknowns);
      else if (me.limit > 0 && need > me.limit)
        std::snprintf(why, sizeof why,
                      "the next mesh (about %.2g unknowns) would need about %.3g GB, more than "
                      "the %.3g GB %s",
                      n_next, need / 1e9, me.limit / 1e9,
                      c.run.memory_limit > 0 ? "of -memory_limit" : "available");
      if (why[0]) {
        loop.message = std::string("cannot reach the target: ") + why;
        break;
      }
      // The adapted meshes: sizes from the first mesh's error estimate for ratio^2 as many
      // triangles, then that field scaled by 1 / ratio per mesh (one family of alike meshes
      // for Richardson; rank 0 meshes, the others need no field).
      if (adapt && k == 1 && rank == 0) {
        std::vector<std::array<double, 3>> pts;
        std::vector<double> areas, eta;
        for (const auto &t : best.triangles) {
          pts.push_back(t.centroid);
          areas.push_back(t.area);
          eta.push_back(t.value);
        }
        field = adapted_size_field(pts, areas, eta, m.triangles * ratio * ratio);
      } else if (adapt && k > 1) {
        field.set_scale(field.scale() / ratio);
      }
    }
    RunRequest req;
    req.mesh_size = h;
    req.output_dir = staging;
    req.report = false;
    req.soft_memory = true;
    req.gather_estimate = adapt && k == 0;
    req.size_field = (adapt && k > 0) ? &field : nullptr;
    req.refine = loop.split ? k : 0;
    // The adaptive meshes aim at the reference probe's displacement component where there is
    // one (goal-oriented), else at the resultants' energy norm.
    if (c.reference.active() && c.reference.displacement())
      for (const auto &p : c.output.probes)
        if (p.name == c.reference.probe) {
          req.goal = &p;
          req.goal_component = c.reference.component;
        }
    const std::string mesh_name = loop.split ? "the .msh split " + std::to_string(k) + " times"
                                             : "the mesh h = " + fmt("%g", h);
    RunResult res;
    PetscCall(run_once(comm, c, req, res));
    if (res.memory_exceeded) {
      loop.message = "cannot reach the target: " + mesh_name + " (" + std::to_string(res.unknowns) +
                     " unknowns) would need about " + fmt("%.3g", res.memory.needed / 1e9) +
                     " GB, more than the " + fmt("%.3g", res.memory.limit / 1e9) + " GB available";
      break;
    }
    if (!res.converged) {
      loop.message = std::string(res.interrupted ? "interrupted" : "the solve failed") + " on " +
                     mesh_name + ": " + res.message;
      status = res.status;
      if (!have_best) {
        // Nothing better to keep: the failed run's own output (its converged steps) stays.
        PetscCall(publish_results(comm, staging, c.output.dir));
        best = res;
        have_best = true;
      }
      break;
    }
    PetscCall(publish_results(comm, staging, c.output.dir));
    best = res;
    have_best = true;
    if (k == 0 && loop.split && !res.flat) {
      // The scene's measure (the normals within about a degree): a curved .msh's splits keep
      // its facets.
      loop.bias_warnings.push_back("faceted_surface");
      PetscCall(say(comm, "accuracy: warning: the .msh's surface is not flat; splitting keeps its "
                          "facets, so the meshes converge to the faceted surface, not to the "
                          "smooth one it was made from (give the .geo to remesh the smooth "
                          "surface)\n"));
    }
    if (k == 0 && loop.max_unknowns <= 0)
      loop.max_unknowns = largest_fitting(res.memory, res.unknowns, ranks);
    for (const auto &w : res.warnings)
      if (w.rfind("hinge_nu", 0) == 0 || w == "structured_mesh" || w == "sliver" || w == "thick")
        if (std::find(loop.bias_warnings.begin(), loop.bias_warnings.end(), w) ==
            loop.bias_warnings.end())
          loop.bias_warnings.push_back(w);

    MeshRecord m;
    m.h = req.size_field ? field.max() : h;
    m.adaptive = req.size_field != nullptr;
    m.family = m.adaptive ? 1 : 0;
    m.unknowns = res.unknowns;
    m.triangles = res.triangles_total;
    m.h_effective = res.triangles_total > 0 ? std::sqrt(res.area / res.triangles_total) : h;
    m.seconds = res.seconds;
    m.peak_gb = res.peak_rss_gb;
    m.predicted_seconds = predicted_s;
    m.predicted_gb = predicted_gb;
    m.error_estimate = res.error_estimate_relative;
    m.probes = res.probes;
    for (const auto &p : res.probes) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (c.reference.active() && p.name == c.reference.probe && !probe_quantity(c.reference, p, v))
        v = std::numeric_limits<double>::quiet_NaN();
      m.quantity.push_back(v);
    }
    if (!(m.h_effective > 0)) m.h_effective = h;
    if (loop.split) m.h = m.h_effective;
    loop.meshes.push_back(m);
    loop.est = estimate(c, loop.meshes);
    loop.reached = reached(c, loop.est);
    std::string line;
    for (const auto &e : loop.est)
      line += "  " + probe_text(c, e);
    PetscCall(say(comm, "accuracy: mesh %d  %s %g  unknowns %lld  %.3g s%s\n", k + 1,
                  m.adaptive || loop.split ? "h_eff" : "h",
                  m.adaptive || loop.split ? m.h_effective : h,
                  static_cast<long long>(res.unknowns), res.seconds, line.c_str()));
    if (!loop.reached)
      loop.meshes.back().note = loop.meshes.size() < 3 ? "three meshes needed" : "refining";
    loop.message = loop.reached ? "" : "running";
    PetscCall(write_summary(comm, c, best, loop));
    if (loop.reached) break;
  }
  if (!loop.reached && !loop.meshes.empty())
    loop.meshes.back().note = "stopped here: " + loop.message;
  PetscCall(remove_results(comm, staging));
  const double total = MPI_Wtime() - t_start;
  if (loop.reached) {
    const MeshRecord &m = loop.meshes.back();
    loop.message = "reached";
    PetscCall(say(comm,
                  "accuracy: reached %.3g at mesh %zu (%lld unknowns): %s; total %.3g s; "
                  "results in %s\n",
                  c.accuracy.target, loop.meshes.size(), static_cast<long long>(m.unknowns),
                  loop.best_text().c_str(), total, c.output.dir.c_str()));
  } else {
    if (status == 0) status = 1;
    PetscCall(say(comm, "thinshell: error: accuracy %.3g: %s; best estimate: %s\n",
                  c.accuracy.target, loop.message.c_str(), loop.best_text().c_str()));
  }
  if (!loop.bias_warnings.empty()) {
    std::string codes;
    for (const auto &b : loop.bias_warnings)
      codes += (codes.empty() ? "" : ", ") + b;
    PetscCall(say(comm,
                  "accuracy: the estimate is of the discretization error only; the model "
                  "warnings (%s) are biases that refining does not remove\n",
                  codes.c_str()));
  }
  if (have_best) PetscCall(write_summary(comm, c, best, loop));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
