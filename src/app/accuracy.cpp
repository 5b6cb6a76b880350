#include "thinshell/app/accuracy.hpp"

#include "thinshell/app/run.hpp"
#include "thinshell/io/json.hpp"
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

double norm(const std::vector<double> &v) {
  double s = 0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s);
}

/// A probe whose displacement is below this fraction of the largest probe's is not estimated:
/// its relative error is dominated by how close to zero it is, not by the mesh.
constexpr double kNearZero = 1e-3;
/// Differences below this fraction of the value are round-off: the quantity has converged.
constexpr double kRoundOff = 1e-12;

/// One solved mesh of the sequence.
struct MeshRecord {
  double h = 0;
  PetscInt unknowns = 0;
  double seconds = 0, peak_gb = 0;
  double predicted_seconds = std::numeric_limits<double>::quiet_NaN();
  double predicted_gb = std::numeric_limits<double>::quiet_NaN();
  std::vector<ProbeResult> probes;
  std::string note; ///< why the loop went on from here ("" where it stopped or has no estimate)
};

/// The estimate of one probe after the latest mesh.
struct ProbeEstimate {
  std::string name;
  bool excluded = false;  ///< near zero: reported, not estimated
  bool available = false; ///< three meshes solved
  int component = -1;     ///< the reference component for the reference probe, else -1
  Vec3 finest{0, 0, 0};
  Richardson vec;  ///< on the displacement vector
  Richardson comp; ///< on the reference component (reference probe only)
  /// The probe's verdict: the more pessimistic of the vector's and the component's.
  double error() const { return component < 0 ? vec.error : std::max(vec.error, comp.error); }
  bool asymptotic() const { return vec.asymptotic && (component < 0 || comp.asymptotic); }
  double order() const { return component < 0 ? vec.order : comp.order; }
  const std::string &why() const { return vec.asymptotic ? comp.why : vec.why; }
};

std::vector<double> as_vector(const Vec3 &v) {
  return {v[0], v[1], v[2]};
}

/// The probe's largest displacement component, for the mesh lines (the reference component for
/// the reference probe).
int shown_component(const Case &c, const ProbeResult &p) {
  if (c.reference.active() && p.name == c.reference.probe) return c.reference.component;
  int k = 0;
  for (int d = 1; d < 3; ++d)
    if (std::abs(p.displacement[d]) > std::abs(p.displacement[k])) k = d;
  return k;
}

std::vector<ProbeEstimate> estimate(const Case &c, const std::vector<MeshRecord> &meshes) {
  const MeshRecord &last = meshes.back();
  double largest = 0;
  for (const auto &p : last.probes)
    largest = std::max(largest, norm(as_vector(p.displacement)));
  const double p_exp = expected_order(c.model.bending);
  std::vector<ProbeEstimate> out;
  for (std::size_t i = 0; i < last.probes.size(); ++i) {
    ProbeEstimate e;
    e.name = last.probes[i].name;
    e.finest = last.probes[i].displacement;
    if (c.reference.active() && e.name == c.reference.probe) e.component = c.reference.component;
    e.excluded = norm(as_vector(e.finest)) <= kNearZero * largest;
    if (meshes.size() >= 3 && !e.excluded) {
      e.available = true;
      const std::size_t n = meshes.size();
      const Vec3 &f1 = meshes[n - 3].probes[i].displacement;
      const Vec3 &f2 = meshes[n - 2].probes[i].displacement;
      e.vec =
          richardson(as_vector(f1), as_vector(f2), as_vector(e.finest), c.accuracy.refine, p_exp);
      if (e.component >= 0) {
        const int k = e.component;
        e.comp = richardson({f1[k]}, {f2[k]}, {e.finest[k]}, c.accuracy.refine, p_exp);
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
    if (!e.available || !e.asymptotic() || !(e.error() <= c.accuracy.target)) return false;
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

std::string fmt(const char *f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// The mesh line's probe part: "center u_z 1.2663e-06  est. error 8.9e-04 (order 2.00)".
std::string probe_text(const Case &c, const ProbeResult &p, const ProbeEstimate &e) {
  const int k = shown_component(c, p);
  std::string s = p.name + " u_" + "xyz"[k] + " " + fmt("%.6g", p.displacement[k]);
  if (e.excluded) return s + "  (near zero: not estimated)";
  if (!e.available) return s + "  est. error n/a (three meshes needed)";
  s += "  est. error " + (std::isfinite(e.error()) ? fmt("%.2e", e.error()) : "n/a");
  s += " (order " + (std::isfinite(e.order()) ? fmt("%.2f", e.order()) : "n/a") + ")";
  if (!e.asymptotic()) s += " not asymptotic: " + e.why();
  return s;
}

std::string probes_json(const std::vector<ProbeResult> &probes) {
  std::vector<std::pair<std::string, std::string>> m;
  for (const auto &p : probes)
    m.emplace_back(p.name, json::vec3(p.displacement));
  return json::object(m);
}

std::string estimates_json(const std::vector<ProbeEstimate> &est, const char *what) {
  std::vector<std::pair<std::string, std::string>> m;
  for (const auto &e : est) {
    const std::string w = what;
    std::string v = "null";
    if (w == "error" && e.available) v = json::number(e.error());
    if (w == "order" && e.available) v = json::number(e.order());
    if (w == "asymptotic" && e.available) v = json::boolean(e.asymptotic());
    if (w == "extrapolated" && e.available && e.vec.extrapolated.size() == 3)
      v = json::vec3({e.vec.extrapolated[0], e.vec.extrapolated[1], e.vec.extrapolated[2]});
    if (w == "finest") v = json::vec3(e.finest);
    if (w == "note")
      v = json::string(e.excluded     ? "near zero (below 1e-3 of the largest probe): not "
                                        "estimated"
                       : !e.available ? "three meshes needed"
                                      : e.why());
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
      ms.push_back(json::object({{"h", json::number(m.h)},
                                 {"unknowns", json::integer(m.unknowns)},
                                 {"seconds", json::number(m.seconds)},
                                 {"peak_rss_gb", json::number(m.peak_gb)},
                                 {"predicted_seconds", json::number(m.predicted_seconds)},
                                 {"predicted_gb", json::number(m.predicted_gb)},
                                 {"probes", probes_json(m.probes)},
                                 {"note", json::string(m.note)}}));
    }
    std::vector<std::string> bias;
    for (const auto &b : bias_warnings)
      bias.push_back(json::string(b));
    return json::object({{"target", json::number(c->accuracy.target)},
                         {"refine", json::number(c->accuracy.refine)},
                         {"expected_order", json::number(expected_order(c->model.bending))},
                         {"max_unknowns", json::number(max_unknowns)},
                         {"reached", json::boolean(reached)},
                         {"message", json::string(message)},
                         {"estimated_error", estimates_json(est, "error")},
                         {"order", estimates_json(est, "order")},
                         {"asymptotic", estimates_json(est, "asymptotic")},
                         {"finest", estimates_json(est, "finest")},
                         {"extrapolated", estimates_json(est, "extrapolated")},
                         {"notes", estimates_json(est, "note")},
                         {"model_bias_warnings", json::array(bias)},
                         {"meshes", json::array(ms)}});
  }

  /// "center u_z 1.26644e-06, extrapolated 1.2653e-06, est. error 8.9e-04"
  std::string best_text() const {
    if (meshes.empty()) return "no mesh was solved";
    std::string s;
    for (std::size_t i = 0; i < est.size(); ++i) {
      const ProbeEstimate &e = est[i];
      const int k = shown_component(*c, meshes.back().probes[i]);
      s += (s.empty() ? "" : "; ") + e.name + " u_" + "xyz"[k] + " " + fmt("%.6g", e.finest[k]);
      if (e.excluded) {
        s += " (near zero: not estimated)";
      } else if (!e.available) {
        s += " (no estimate: three meshes needed)";
      } else {
        if (e.vec.extrapolated.size() == 3 && e.asymptotic())
          s += ", extrapolated " + fmt("%.6g", e.vec.extrapolated[k]);
        s += ", est. error " + (std::isfinite(e.error()) ? fmt("%.2e", e.error()) : "n/a");
        if (!e.asymptotic()) s += " (not asymptotic: " + e.why() + ")";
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

/// The largest number of unknowns whose predicted memory (scaled like this mesh's estimate)
/// fits the limit; +inf when the limit is not known.
double largest_fitting(const RunResult &r, int ranks) {
  const MemoryEstimate &m = r.memory;
  if (m.limit <= 0) return std::numeric_limits<double>::infinity();
  const double nz_per = m.matrix_nonzeros / std::max<double>(1, r.unknowns);
  auto need = [&](double n) {
    return predicted_memory(n, nz_per * n, ranks, m.factor) * m.machine_share;
  };
  double lo = 1, hi = 1e12;
  if (need(hi) <= m.limit) return hi;
  for (int it = 0; it < 200 && hi / lo > 1.001; ++it) {
    const double mid = std::sqrt(lo * hi);
    (need(mid) <= m.limit ? lo : hi) = mid;
  }
  return std::floor(lo);
}

} // namespace

double expected_order(const std::string &bending) {
  return bending_model(bending).order;
}

Richardson richardson(const std::vector<double> &f1, const std::vector<double> &f2,
                      const std::vector<double> &f3, double r, double expected) {
  Richardson out;
  out.extrapolated = f3;
  std::vector<double> d1(f3.size()), d2(f3.size());
  double dot = 0;
  for (std::size_t i = 0; i < f3.size(); ++i) {
    d1[i] = f2[i] - f1[i];
    d2[i] = f3[i] - f2[i];
    dot += d1[i] * d2[i];
  }
  const double n1 = norm(d1), n2 = norm(d2), n3 = norm(f3);
  if (n2 <= kRoundOff * n3) {
    // Nothing changed from the last mesh to the finest: converged to round-off (a value that
    // does not depend on the mesh, e.g. a held point).
    out.error = n3 > 0 ? n2 / n3 : 0;
    out.asymptotic = true;
    return out;
  }
  if (n1 <= kRoundOff * n3) {
    out.why = "the value moved only on the finest mesh";
    return out;
  }
  out.order = std::log(n1 / n2) / std::log(r);
  const bool monotone = dot > 0.5 * n1 * n2;
  const bool order_ok = out.order >= 0.5 * expected && out.order <= 2 * expected;
  if (!monotone) {
    out.why = "the error changed sign (the differences of the last three meshes point apart)";
  } else if (!order_ok) {
    out.why = "observed order " + fmt("%.2f", out.order) + " far from the expected " +
              fmt("%g", expected);
  }
  out.asymptotic = monotone && order_ok;
  // Where the order is off, the estimate takes the smaller of the observed and the expected
  // order (the larger remaining error); differences that do not shrink give no estimate.
  const double p = out.asymptotic ? out.order : std::min(out.order, expected);
  if (!(p > 0)) return out;
  const double q = std::pow(r, p) - 1;
  std::vector<double> inf(f3.size());
  for (std::size_t i = 0; i < f3.size(); ++i)
    inf[i] = f3[i] + d2[i] / q;
  const double ninf = norm(inf);
  out.error = ninf > 0 ? n2 / (q * ninf) : std::numeric_limits<double>::quiet_NaN();
  if (out.asymptotic) out.extrapolated = inf;
  return out;
}

PetscErrorCode run_accuracy(MPI_Comm comm, const Case &c, int &status) {
  PetscFunctionBeginUser;
  const double t_start = MPI_Wtime();
  PetscMPIInt ranks;
  PetscCallMPI(MPI_Comm_size(comm, &ranks));
  const double r = c.accuracy.refine;
  // Every mesh is written into a staging folder inside the output folder and moved into it once
  // solved: the output folder always holds the latest good mesh, whatever happens to the next.
  const std::string staging = c.output.dir + "/.accuracy_mesh";
  Loop loop;
  loop.c = &c;
  loop.max_unknowns = c.accuracy.max_unknowns;
  std::string probe_names;
  for (const auto &p : c.output.probes)
    probe_names += (probe_names.empty() ? "" : ", ") + p.name;
  PetscCall(say(comm,
                "accuracy: target %.3g (relative) on probe(s) %s; meshes from h = %g, "
                "refined by %g; expected order %g (%s)\n",
                c.accuracy.target, probe_names.c_str(), c.mesh.size, r,
                expected_order(c.model.bending), c.model.bending.c_str()));
  RunResult best; // the latest solved mesh, whose output the folder holds
  bool have_best = false;
  double h = c.mesh.size;
  double predicted_s = std::numeric_limits<double>::quiet_NaN();
  double predicted_gb = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0;; ++k) {
    if (k > 0) {
      // Cost of the next mesh from the last ones: unknowns grow like r^2 (a surface mesh), time
      // with the exponent measured between the last two meshes (at least linear; 1.2, the
      // direct solver's growth at these sizes, after one mesh), memory by the estimate the run
      // itself checks (src/solver/memory.cpp), scaled like this mesh's.
      const MeshRecord &m = loop.meshes.back();
      const double n_next = m.unknowns * r * r;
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
      PetscCall(say(comm,
                    "accuracy: next mesh h = %g: about %.2g unknowns, %.2g s, %.2g GB "
                    "(predicted)\n",
                    h, n_next, predicted_s, predicted_gb));
      char why[512] = "";
      if (n_next > loop.max_unknowns)
        std::snprintf(why, sizeof why,
                      "the next mesh (h = %g, about %.2g unknowns) exceeds -accuracy_max_unknowns "
                      "%.6g",
                      h, n_next, loop.max_unknowns);
      else if (me.limit > 0 && need > me.limit)
        std::snprintf(why, sizeof why,
                      "the next mesh (h = %g, about %.2g unknowns) would need about %.3g GB, more "
                      "than the %.3g GB %s",
                      h, n_next, need / 1e9, me.limit / 1e9,
                      c.run.memory_limit > 0 ? "of -memory_limit" : "available");
      if (why[0]) {
        loop.message = std::string("cannot reach the target: ") + why;
        break;
      }
    }
    RunRequest req;
    req.mesh_size = h;
    req.output_dir = staging;
    req.report = false;
    req.soft_memory = true;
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
    if (k == 0 && loop.max_unknowns <= 0) loop.max_unknowns = largest_fitting(res, ranks);
    for (const auto &w : res.warnings)
      if (w.rfind("hinge_nu", 0) == 0 || w == "structured_mesh" || w == "sliver" || w == "thick")
        if (std::find(loop.bias_warnings.begin(), loop.bias_warnings.end(), w) ==
            loop.bias_warnings.end())
          loop.bias_warnings.push_back(w);

    MeshRecord m;
    m.h = h;
    m.unknowns = res.unknowns;
    m.seconds = res.seconds;
    m.peak_gb = res.peak_rss_gb;
    m.predicted_seconds = predicted_s;
    m.predicted_gb = predicted_gb;
    m.probes = res.probes;
    loop.meshes.push_back(m);
    loop.est = estimate(c, loop.meshes);
    loop.reached = reached(c, loop.est);
    std::string line;
    for (std::size_t i = 0; i < res.probes.size(); ++i)
      line += "  " + probe_text(c, res.probes[i], loop.est[i]);
    PetscCall(say(comm, "accuracy: mesh %d  h %g  unknowns %lld  %.3g s%s\n", k + 1, h,
                  static_cast<long long>(res.unknowns), res.seconds, line.c_str()));
    if (!loop.reached)
      loop.meshes.back().note = loop.meshes.size() < 3 ? "three meshes needed" : "refining";
    loop.message = loop.reached ? "" : "running";
    PetscCall(write_summary(comm, c, best, loop));
    if (loop.reached) break;
    h /= r;
  }
  if (!loop.reached && !loop.meshes.empty())
    loop.meshes.back().note = "stopped here: " + loop.message;
  PetscCall(remove_results(comm, staging));
  const double total = MPI_Wtime() - t_start;
  if (loop.reached) {
    const MeshRecord &m = loop.meshes.back();
    loop.message = "reached";
    PetscCall(say(comm,
                  "accuracy: reached %.3g at mesh %zu (h %g, %lld unknowns): %s; total %.3g "
                  "s; results in %s\n",
                  c.accuracy.target, loop.meshes.size(), m.h, static_cast<long long>(m.unknowns),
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
