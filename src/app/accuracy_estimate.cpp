#include "accuracy_loop.hpp"

#include "loop_math.hpp"

#include "thinshell/io/json.hpp"
#include "thinshell/model/bending.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace thinshell::accuracy_loop {

using loop_math::fmt;
using loop_math::norm;

namespace {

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

} // namespace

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

namespace {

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

} // namespace

std::string Loop::json() const {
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
       {"adapt", json::boolean(adapt)},
       {"refinement", json::string(split   ? "split"
                                   : adapt ? "adaptive"
                                           : "uniform")},
       {"quantity",
        json::string(c->reference.active() ? c->reference.probe + " " + c->reference.quantity_name()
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

std::string Loop::best_text() const {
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
      if (std::string(e.kind()) == "extrapolated") s += ", finest mesh " + fmt("%.6g", e.finest[k]);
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

} // namespace thinshell::accuracy_loop
