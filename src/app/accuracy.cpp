#include "thinshell/app/accuracy.hpp"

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

using loop_math::fmt;
using loop_math::norm;

/// A probe whose displacement is below this fraction of the largest probe's is not estimated:
/// its relative error is dominated by how close to zero it is, not by the mesh.
constexpr double kNearZero = 1e-3;

/// One solved mesh of the sequence.
struct MeshRecord {
  double h = 0;           ///< the size asked of gmsh (adaptive: the field's largest)
  double h_effective = 0; ///< sqrt(area / triangles): the ratios Richardson takes
  bool adaptive = false;  ///< meshed with the size field from the first mesh's estimate
  /// Meshes of one family (the uniform meshes; the adapted ones, one size field scaled) are
  /// alike but for their size: Richardson compares three of one family only.
  int family = 0;
  PetscInt unknowns = 0, triangles = 0;
  double seconds = 0, peak_gb = 0;
  double predicted_seconds = std::numeric_limits<double>::quiet_NaN();
  double predicted_gb = std::numeric_limits<double>::quiet_NaN();
  double error_estimate = std::numeric_limits<double>::quiet_NaN(); ///< relative, resultants
  std::vector<ProbeResult> probes;
  std::vector<double> quantity; ///< per probe: the reference quantity (NaN but for its probe)
  std::string note; ///< why the loop went on from here ("" where it stopped or has no estimate)
};

/// The estimate of one probe after the latest mesh.
struct ProbeEstimate {
  std::string name;
  bool excluded = false;  ///< near zero: reported, not estimated
  bool available = false; ///< three meshes solved
  bool scalar = false;    ///< the reference probe: its quantity, else the displacement vector
  std::vector<double> finest;
  Richardson est;               ///< on the finest three meshes
  std::vector<double> previous; ///< the extrapolation of the three before (four meshes)
  bool previous_asymptotic = false;
  /// The answer: the extrapolated value where both extrapolations are asymptotic, with the
  /// relative difference of the two as its error bar; else the finest value with its estimate.
  bool extrapolated() const {
    return available && est.asymptotic && previous_asymptotic && !previous.empty() &&
           est.extrapolated.size() == finest.size();
  }
  double extrapolated_error() const {
    if (!extrapolated()) return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> d(finest.size());
    for (std::size_t i = 0; i < d.size(); ++i)
      d[i] = est.extrapolated[i] - previous[i];
    const double n = norm(est.extrapolated);
    return n > 0 ? norm(d) / n : 0.0;
  }
  /// The error bar of the answer.
  double error() const {
    const double e = est.error;
    return extrapolated() ? std::min(e, extrapolated_error()) : e;
  }
  std::vector<double> answer() const {
    return extrapolated() && extrapolated_error() < est.error ? est.extrapolated : finest;
  }
  const char *kind() const {
    return extrapolated() && extrapolated_error() < est.error ? "extrapolated" : "finest";
  }
};

std::vector<double> as_vector(const Vec3 &v) {
  return {v[0], v[1], v[2]};
}

/// The probe's quantity on one mesh: the reference quantity for the reference probe, else the
/// displacement.
std::vector<double> probe_value(const Case &c, const MeshRecord &m, std::size_t i) {
  if (c.reference.active() && m.probes[i].name == c.reference.probe && std::isfinite(m.quantity[i]))
    return {m.quantity[i]};
  return as_vector(m.probes[i].displacement);
}

/// The component a mesh line shows: the probe's quantity (0) or its largest displacement's.
int shown_component(const std::vector<double> &v) {
  int k = 0;
  for (int d = 1; d < static_cast<int>(v.size()); ++d)
    if (std::abs(v[d]) > std::abs(v[k])) k = d;
  return k;
}

std::string shown_name(const Case &c, std::size_t size, int k) {
  if (size == 1) return c.reference.quantity_name();
  return std::string("u_") + "xyz"[k];
}

std::vector<ProbeEstimate> estimate(const Case &c, const std::vector<MeshRecord> &meshes) {
  const MeshRecord &last = meshes.back();
  const std::size_t n = meshes.size();
  double largest = 0;
  for (const auto &p : last.probes)
    largest = std::max(largest, norm(as_vector(p.displacement)));
  const double p_exp = expected_order(c.model.bending);
  auto same = [&](std::size_t a) {
    return meshes[a].family == meshes[a + 1].family && meshes[a + 1].family == meshes[a + 2].family;
  };
  auto triple = [&](std::size_t a, std::size_t i) {
    const std::vector<double> f1 = probe_value(c, meshes[a], i),
                              f2 = probe_value(c, meshes[a + 1], i),
                              f3 = probe_value(c, meshes[a + 2], i);
    return richardson(f1, f2, f3, meshes[a].h_effective / meshes[a + 1].h_effective,
                      meshes[a + 1].h_effective / meshes[a + 2].h_effective, p_exp);
  };
  std::vector<ProbeEstimate> out;
  for (std::size_t i = 0; i < last.probes.size(); ++i) {
    ProbeEstimate e;
    e.name = last.probes[i].name;
    e.finest = probe_value(c, last, i);
    e.scalar = e.finest.size() == 1;
    e.excluded = !e.scalar && norm(e.finest) <= kNearZero * largest;
    if (n >= 3 && !e.excluded && same(n - 3)) {
      e.available = true;
      e.est = triple(n - 3, i);
      if (n >= 4 && same(n - 4)) {
        const Richardson before = triple(n - 4, i);
        e.previous_asymptotic = before.asymptotic;
        e.previous = before.extrapolated;
      }
    }
    out.push_back(e);
  }
  return out;
}

bool reached(const Case &c, const std::vector<ProbeEstimate> &est) {
  bool any = false;
  for (const auto &e : est) {
    if (e.excluded) continue;
    if (!e.available || !(e.est.asymptotic || e.est.oscillating || e.est.bounded) ||
        !(e.error() <= c.accuracy.target))
      return false;
    any = true;
  }
  return any;
}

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

/// The mesh line's probe part: "center u_z 1.2663e-06  est. error 8.9e-04 (order 2.00)".
std::string probe_text(const Case &c, const ProbeEstimate &e) {
  const int k = shown_component(e.finest);
  std::string s = e.name + " " + shown_name(c, e.finest.size(), k) + " " + fmt("%.6g", e.finest[k]);
  if (e.excluded) return s + "  (near zero: not estimated)";
  if (!e.available) return s + "  est. error n/a (three meshes of one family needed)";
  s += "  est. error " + (std::isfinite(e.est.error) ? fmt("%.2e", e.est.error) : "n/a");
  s += " (order " + (std::isfinite(e.est.order) ? fmt("%.2f", e.est.order) : "n/a") + ")";
  if (e.extrapolated())
    s += ", extrapolated " + fmt("%.6g", e.est.extrapolated[k]) + " +- " +
         fmt("%.1e", e.extrapolated_error());
  if (e.est.oscillating)
    s += " oscillating: the range of the last three";
  else if (e.est.bounded)
    s += " faster than expected: bounded by the last change";
  else if (!e.est.asymptotic)
    s += " not asymptotic: " + e.est.why;
  return s;
}

std::string probes_json(const std::vector<ProbeResult> &probes) {
  std::vector<std::pair<std::string, std::string>> m;
  for (const auto &p : probes)
    m.emplace_back(p.name, json::vec3(p.displacement));
  return json::object(m);
}

std::string values_json(const std::vector<double> &v) {
  if (v.size() == 3) return json::vec3({v[0], v[1], v[2]});
  return v.empty() ? "null" : json::number(v[0]);
}

std::string estimates_json(const std::vector<ProbeEstimate> &est, const std::string &w) {
  std::vector<std::pair<std::string, std::string>> m;
  for (const auto &e : est) {
    std::string v = "null";
    if (w == "error" && e.available) v = json::number(e.error());
    if (w == "finest_error" && e.available) v = json::number(e.est.error);
    if (w == "order" && e.available) v = json::number(e.est.order);
    if (w == "asymptotic" && e.available) v = json::boolean(e.est.asymptotic);
    if (w == "oscillating" && e.available) v = json::boolean(e.est.oscillating);
    if (w == "bounded" && e.available) v = json::boolean(e.est.bounded);
    if (w == "extrapolated" && e.available && e.est.asymptotic) v = values_json(e.est.extrapolated);
    if (w == "extrapolated_error" && e.extrapolated()) v = json::number(e.extrapolated_error());
    if (w == "answer" && e.available) v = values_json(e.answer());
    if (w == "answer_kind" && e.available) v = json::string(e.kind());
    if (w == "finest") v = values_json(e.finest);
    if (w == "note")
      v = json::string(e.excluded     ? "near zero (below 1e-3 of the largest probe): not "
                                        "estimated"
                       : !e.available ? "three meshes of one family needed"
                                      : e.est.why);
    m.emplace_back(e.name, v);
  }
  return json::object(m);
}

/// The loop's state, for summary.json and the final line.
struct Loop {
  const Case *c = nullptr;
  std::vector<MeshRecord> meshes;
  std::vector<ProbeEstimate> est;
  double max_unknowns = 0;
  bool reached = false;
  std::string message;
  std::vector<std::string> bias_warnings; ///< model advice codes refining does not remove

  std::string json() const {
    std::vector<std::string> ms;
    for (std::size_t k = 0; k < meshes.size(); ++k) {
      const MeshRecord &m = meshes[k];
      std::vector<std::pair<std::string, std::string>> q;
      for (std::size_t i = 0; i < m.probes.size(); ++i)
        if (std::isfinite(m.quantity[i]))
          q.emplace_back(m.probes[i].name, json::number(m.quantity[i]));
      ms.push_back(json::object({{"h", json::number(m.h)},
                                 {"h_effective", json::number(m.h_effective)},
                                 {"adaptive", json::boolean(m.adaptive)},
                                 {"family", json::integer(m.family)},
                                 {"unknowns", json::integer(m.unknowns)},
                                 {"triangles", json::integer(m.triangles)},
                                 {"seconds", json::number(m.seconds)},
                                 {"peak_rss_gb", json::number(m.peak_gb)},
                                 {"predicted_seconds", json::number(m.predicted_seconds)},
                                 {"predicted_gb", json::number(m.predicted_gb)},
                                 {"error_estimate", json::number(m.error_estimate)},
                                 {"probes", probes_json(m.probes)},
                                 {"quantity", json::object(q)},
                                 {"note", json::string(m.note)}}));
    }
    std::vector<std::string> bias;
    for (const auto &b : bias_warnings)
      bias.push_back(json::string(b));
    return json::object(
        {{"target", json::number(c->accuracy.target)},
         {"refine", json::number(c->accuracy.refine)},
         {"adapt", json::boolean(c->accuracy.adapt)},
         {"quantity", json::string(c->reference.active()
                                       ? c->reference.probe + " " + c->reference.quantity_name()
                                       : "")},
         {"expected_order", json::number(expected_order(c->model.bending))},
         {"max_unknowns", json::number(max_unknowns)},
         {"reached", json::boolean(reached)},
         {"message", json::string(message)},
         {"estimated_error", estimates_json(est, "error")},
         {"finest_error", estimates_json(est, "finest_error")},
         {"order", estimates_json(est, "order")},
         {"asymptotic", estimates_json(est, "asymptotic")},
         {"oscillating", estimates_json(est, "oscillating")},
         {"bounded", estimates_json(est, "bounded")},
         {"finest", estimates_json(est, "finest")},
         {"extrapolated", estimates_json(est, "extrapolated")},
         {"extrapolated_error", estimates_json(est, "extrapolated_error")},
         {"answer", estimates_json(est, "answer")},
         {"answer_kind", estimates_json(est, "answer_kind")},
         {"notes", estimates_json(est, "note")},
         {"model_bias_warnings", json::array(bias)},
         {"meshes", json::array(ms)}});
  }

  /// "center u_z 1.26644e-06 (finest), extrapolated 1.2653e-06 +- 2e-05, est. error 8.9e-04"
  std::string best_text() const {
    if (meshes.empty()) return "no mesh was solved";
    std::string s;
    for (const ProbeEstimate &e : est) {
      const int k = shown_component(e.finest);
      s += (s.empty() ? "" : "; ") + e.name + " " + shown_name(*c, e.finest.size(), k) + " ";
      if (e.excluded) {
        s += fmt("%.6g", e.finest[k]) + " (near zero: not estimated)";
      } else if (!e.available) {
        s += fmt("%.6g", e.finest[k]) + " (no estimate: three meshes of one family needed)";
      } else {
        s += fmt("%.6g", e.answer()[k]) + " (" + e.kind() + ", est. error " +
             (std::isfinite(e.error()) ? fmt("%.2e", e.error()) : "n/a") + ")";
        if (std::string(e.kind()) == "extrapolated")
          s += ", finest mesh " + fmt("%.6g", e.finest[k]);
        if (e.est.oscillating)
          s += " (oscillating: the range of the last three meshes)";
        else if (e.est.bounded)
          s += " (faster than expected: bounded by the last change)";
        else if (!e.est.asymptotic)
          s += " (not asymptotic: " + e.est.why + ")";
      }
    }
    return s;
  }
};

/// Write the output folder's summary.json: the best (latest solved) mesh's run with the loop.
PetscErrorCode write_summary(MPI_Comm comm, const Case &c, const RunResult &best,
                             const Loop &loop) {
  PetscFunctionBeginUser;
  SummaryInfo info = best.summary;
  info.sections.emplace_back("accuracy", loop.json());
  PetscCall(write_summary_file(comm, c.output.dir, info, best.steps, best.steps_written));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/// The factor by which the next mesh's size shrinks: the target's need where the estimate is
/// asymptotic (the finest error over half the target, to the power 1 / order, within
/// [1.25, 4]; after two meshes of one family with the expected order), else -accuracy_refine.
double next_ratio(const Case &c, const std::vector<MeshRecord> &meshes,
                  const std::vector<ProbeEstimate> &est) {
  const std::size_t n = meshes.size();
  const double p_exp = expected_order(c.model.bending);
  double need = 0;
  bool known = true;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const ProbeEstimate &e = est[i];
    if (e.excluded) continue;
    double err = e.est.error, p = e.est.order;
    if (!e.available && n >= 2 && meshes[n - 1].family == meshes[n - 2].family) {
      // Two meshes of one family: the finest's error with the expected order, to choose the
      // third (the stop still needs three).
      const std::vector<double> f1 = probe_value(c, meshes[n - 2], i),
                                f2 = probe_value(c, meshes[n - 1], i);
      std::vector<double> d(f1.size());
      for (std::size_t j = 0; j < d.size(); ++j)
        d[j] = f2[j] - f1[j];
      const double r1 = meshes[n - 2].h_effective / meshes[n - 1].h_effective;
      p = p_exp;
      err = norm(f2) > 0 && r1 > 1 ? norm(d) / ((std::pow(r1, p) - 1) * norm(f2))
                                   : std::numeric_limits<double>::quiet_NaN();
    } else if (!e.available || !e.est.asymptotic) {
      known = false;
      break;
    }
    if (!(p > 0) || !std::isfinite(err)) {
      known = false;
      break;
    }
    need = std::max(need, std::pow(err / (0.5 * c.accuracy.target), 1.0 / p));
  }
  if (!known || !(need > 0)) return c.accuracy.refine;
  return std::clamp(need, 1.25, 4.0);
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
  // The first mesh: coarser than the case's where the target allows (the sequence then goes
  // down to what the target needs, not up from the case's mesh): two refinements above the
  // mesh whose error a plate's deflection would have at the target (about 3 (h / L)^2 with the
  // geometry's extent L), at most L / 8, never finer than the case's.
  double extent = rank == 0 ? geometry_extent(c.mesh.file) : 0;
  PetscCallMPI(MPI_Bcast(&extent, 1, MPI_DOUBLE, 0, comm));
  const double r = c.accuracy.refine;
  double h = c.mesh.size;
  if (extent > 0)
    h = std::max(h, std::min(extent / 8, extent * r * r * std::sqrt(c.accuracy.target / 3)));
  PetscCall(say(comm,
                "accuracy: target %.3g (relative) on probe(s) %s; first mesh h = %g (the case's "
                "%g), then %s; expected order %g (%s)\n",
                c.accuracy.target, probe_names.c_str(), h, c.mesh.size,
                c.accuracy.adapt ? "adapted to the error estimate" : "uniform",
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
      ratio = next_ratio(c, loop.meshes, loop.est);
      const MeshRecord &m = loop.meshes.back();
      // A step the unknowns limit cuts short still refines, as far as it allows.
      if (m.unknowns * ratio * ratio > loop.max_unknowns &&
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
                    c.accuracy.adapt ? "adapted, h_effective " : "h = ",
                    c.accuracy.adapt ? m.h_effective / ratio : h, n_next, predicted_s,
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
      if (c.accuracy.adapt && k == 1 && rank == 0) {
        std::vector<std::array<double, 3>> pts;
        std::vector<double> areas, eta;
        for (const auto &t : best.triangles) {
          pts.push_back(t.centroid);
          areas.push_back(t.area);
          eta.push_back(t.value);
        }
        field = adapted_size_field(pts, areas, eta, m.triangles * ratio * ratio);
      } else if (c.accuracy.adapt && k > 1) {
        field.set_scale(field.scale() / ratio);
      }
    }
    RunRequest req;
    req.mesh_size = h;
    req.output_dir = staging;
    req.report = false;
    req.soft_memory = true;
    req.gather_estimate = c.accuracy.adapt && k == 0;
    req.size_field = (c.accuracy.adapt && k > 0) ? &field : nullptr;
    // The adaptive meshes aim at the reference probe's displacement component where there is
    // one (goal-oriented), else at the resultants' energy norm.
    if (c.reference.active() && c.reference.displacement())
      for (const auto &p : c.output.probes)
        if (p.name == c.reference.probe) {
          req.goal = &p;
          req.goal_component = c.reference.component;
        }
    RunResult res;
    PetscCall(run_once(comm, c, req, res));
    if (res.memory_exceeded) {
      loop.message = "cannot reach the target: the mesh h = " + fmt("%g", h) + " (" +
                     std::to_string(res.unknowns) + " unknowns) would need about " +
                     fmt("%.3g", res.memory.needed / 1e9) + " GB, more than the " +
                     fmt("%.3g", res.memory.limit / 1e9) + " GB available";
      break;
    }
    if (!res.converged) {
      loop.message = std::string(res.interrupted ? "interrupted" : "the solve failed") +
                     " on the mesh h = " + fmt("%g", h) + ": " + res.message;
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
    loop.meshes.push_back(m);
    loop.est = estimate(c, loop.meshes);
    loop.reached = reached(c, loop.est);
    std::string line;
    for (const auto &e : loop.est)
      line += "  " + probe_text(c, e);
    PetscCall(say(comm, "accuracy: mesh %d  %s %g  unknowns %lld  %.3g s%s\n", k + 1,
                  m.adaptive ? "h_eff" : "h", m.adaptive ? m.h_effective : h,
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
