// Model advice (include/thinshell/analysis/advice.hpp): the measurements of the scene and of the
// solution (collective), and the decisions on them (pure), each with its reason.
#include "thinshell/analysis/advice.hpp"

#include "thinshell/io/json.hpp"
#include "thinshell/model/bending.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace thinshell {

namespace {

using V3 = Eigen::Vector3d;

V3 vec(const std::array<double, 3> &a) {
  return {a[0], a[1], a[2]};
}

} // namespace

std::vector<Finding> advise_scene(const Case &c, const SceneGeometry &g) {
  using namespace advice;
  std::vector<Finding> out;
  const BendingModelInfo &model = bending_model(c.model.bending);
  // The thickest section for thin-shell theory, the thinnest for the boundary layer.
  const double t = g.t_max > 0 ? g.t_max : c.material.thickness;
  const double t_thin = g.t_min > 0 ? g.t_min : c.material.thickness;
  // The bending model's own rules (its file), then those of thin-shell theory.
  if (model.advise) model.advise(c, g, out);
  if (!model.make) return out; // no bending (membrane only)
  // Thickness: Kirchhoff-Love theory neglects transverse shear, about 5 % of a simply supported
  // plate's deflection at t = span/10 (Mindlin: 1 + pi^2 (t/a)^2 / (3 (1 - nu) kappa)) and
  // growing as (t/span)^2; on a shell t is measured against the curvature radius too.
  {
    std::string what;
    if (t > kThickRatio * g.span)
      what = format_text("%.3g times the span (%.3g)", t / g.span, g.span);
    if (std::isfinite(g.radius) && t > kThickRatio * g.radius)
      what += format_text("%s%.3g times the radius of curvature (%.3g)",
                          what.empty() ? "" : " and ", t / g.radius, g.radius);
    if (!what.empty())
      out.push_back(
          {"thick",
           format_text("the thickness %g is %s, outside thin-shell theory (t below about a "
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
  if (g.curved(t_thin) &&
      g.mean_boundary_edge > kBoundaryLayerRatio * std::sqrt(g.radius * t_thin)) {
    const double l = std::sqrt(g.radius * t_thin);
    out.push_back(
        {"boundary_layer",
         format_text("the mesh is too coarse for the shell's bending boundary layer: its "
                     "boundary edges are %.3g long on average, but at supports and edges the "
                     "bending decays over about sqrt(R t) = %.3g (R = %.3g, t = %g), which "
                     "needs h at most sqrt(R t)/2 (the Scordelis-Lo roof: 3.5 %% off at "
                     "h = 0.8 sqrt(R t), 1.2 %% at 0.4)",
                     g.mean_boundary_edge, l, g.radius, t_thin),
         format_text("refine to h = %.3g or finer (-mesh_size for a .geo), at least near "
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
  double mx[3] = {0, 0, 0};
  const SectionMap &sections = assembler.model().sections();
  for (std::size_t ti = 0; ti < m.tri.size(); ++ti) {
    const auto &t = m.tri[ti];
    const double th = sections.section(static_cast<int>(ti)).thickness;
    V3 X[3], x[3];
    for (int k = 0; k < 3; ++k) {
      X[k] = vec(m.x[t[k]]);
      x[k] = X[k] + V3(local[3 * t[k]], local[3 * t[k] + 1], local[3 * t[k] + 2]);
    }
    const V3 n0 = (X[1] - X[0]).cross(X[2] - X[0]).normalized();
    const V3 n1 = (x[1] - x[0]).cross(x[2] - x[0]).normalized();
    mx[1] = std::max(mx[1], std::atan2(n0.cross(n1).norm(), n0.dot(n1)));
    for (int k = 0; k < 3; ++k) {
      const double w = std::abs((x[k] - X[k]).dot(n0));
      mx[0] = std::max(mx[0], w);
      mx[2] = std::max(mx[2], w / th);
    }
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, mx, 3, MPI_DOUBLE, MPI_MAX, m.comm));
  s.max_deflection = mx[0];
  s.max_rotation = mx[1];
  s.max_deflection_ratio = mx[2];
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<Finding> advise_solution(const Case &c, const SolutionMeasures &s) {
  using namespace advice;
  std::vector<Finding> out;
  // Small-deflection theory: a clamped plate stiffens by 0.488 (w/t)^2 of its linear stiffness
  // (Timoshenko, w/t + 0.488 (w/t)^3 = q a^4/(64 D t)): 0.5 % at w = t/10; a rotation of 0.05
  // rad changes the normals' direction by 0.1 % (1 - cos) and the loads' by 5 %.
  if (c.model.linear && c.analysis == AnalysisKind::Static) {
    // |w| against its own triangle's thickness (not measured: against -material_thickness).
    const double ratio = s.max_deflection_ratio > 0 ? s.max_deflection_ratio
                                                    : s.max_deflection / c.material.thickness;
    const bool w = ratio > kDeflectionRatio, rot = s.max_rotation > kMaxRotation;
    if (w || rot) {
      std::string what;
      if (w)
        what =
            format_text("a deflection |w| of %.3g = %.3g t (above t/10)", s.max_deflection, ratio);
      if (rot)
        what += format_text("%snormals turning by %.3g rad (above %g)", w ? " and " : "",
                            s.max_rotation, kMaxRotation);
      out.push_back(
          {"linear_large_deflection",
           format_text("-model_linear assumes small deflections, but the solution has %s, "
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
             format_text(
                 "under load control, between load factors %.6g and %.6g, the energy fell by "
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
