// The accuracy loop's records and estimates (accuracy.cpp runs the loop; accuracy_estimate.cpp
// estimates the probes' errors over the solved meshes and writes the loop's report).
#pragma once

#include "thinshell/app/accuracy.hpp"
#include "thinshell/app/run.hpp"
#include "thinshell/case/case.hpp"

#include "loop_math.hpp"

#include <limits>
#include <string>
#include <vector>

namespace thinshell::accuracy_loop {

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
    const double n = loop_math::norm(est.extrapolated);
    return n > 0 ? loop_math::norm(d) / n : 0.0;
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

/// The loop's state, for summary.json and the final line.
struct Loop {
  const Case *c = nullptr;
  std::vector<MeshRecord> meshes;
  std::vector<ProbeEstimate> est;
  double max_unknowns = 0;
  bool adapt = false; ///< adaptive meshes (a .geo with -accuracy_adapt true)
  bool split = false; ///< a .msh: each mesh the last one's triangles split in four
  bool reached = false;
  std::string message;
  std::vector<std::string> bias_warnings; ///< model advice codes refining does not remove

  std::string json() const;
  /// "center u_z 1.26644e-06 (finest), extrapolated 1.2653e-06 +- 2e-05, est. error 8.9e-04"
  std::string best_text() const;
};

/// The probes' estimates after the latest mesh (Richardson over the last three of one family).
std::vector<ProbeEstimate> estimate(const Case &c, const std::vector<MeshRecord> &meshes);

/// Whether every estimated probe is within the target.
bool reached(const Case &c, const std::vector<ProbeEstimate> &est);

/// The mesh line's probe part: "center u_z 1.2663e-06  est. error 8.9e-04 (order 2.00)".
std::string probe_text(const Case &c, const ProbeEstimate &e);

/// The factor by which the next mesh's size shrinks: the target's need where the estimate is
/// asymptotic (the finest error over half the target, to the power 1 / order, within
/// [1.25, 4]; after two meshes of one family with the expected order), else -accuracy_refine.
double next_ratio(const Case &c, const std::vector<MeshRecord> &meshes,
                  const std::vector<ProbeEstimate> &est);

} // namespace thinshell::accuracy_loop
