#include "thinshell/analysis/analysis.hpp"

#include "thinshell/assembly/recovery.hpp"
#include "thinshell/kernels/resultants.hpp"

#include <algorithm>

#include "thinshell/io/json.hpp"
#include "thinshell/solver/interrupt.hpp"

#include <cmath>
#include <memory>
#include <sstream>

namespace thinshell {

// Defined in their own files.
std::unique_ptr<Analysis> make_load_control();
std::unique_ptr<Analysis> make_arclength();
std::unique_ptr<Analysis> make_buckling();

std::unique_ptr<Analysis> make_analysis(const Case &c) {
  if (c.analysis == AnalysisKind::Buckling) return make_buckling();
  if (c.steps.control == LoadControl::ArcLength) return make_arclength();
  return make_load_control();
}

Analysis::~Analysis() {
  drop_pending();
  VecDestroy(&u_);
  VecDestroy(&mask_);
  VecDestroy(&eig_warm_);
  for (Vec &v : eig_block_)
    VecDestroy(&v);
}

PetscErrorCode Analysis::setup(const Case &c, Model &model, Assembler &assembler) {
  PetscFunctionBeginUser;
  case_ = &c;
  model_ = &model;
  assembler_ = &assembler;
  PetscCall(assembler.create_vector(&u_));
  PetscCall(assembler.create_vector(&mask_));
  PetscCall(assembler.free_mask(mask_));
  // The scene, measured once: the advice reads it, and the linear-solver policy what it needs
  // of it (a flat plate, its loads transverse).
  PetscCall(measure_scene(model.mesh(), model.scene_supports(), scene_));
  for (const SectionData &d : model.sections().sections())
    if (d.triangles > 0) {
      scene_.t_min = scene_.t_min > 0 ? std::min(scene_.t_min, d.thickness) : d.thickness;
      scene_.t_max = std::max(scene_.t_max, d.thickness);
    }
  SolverScene scene;
  scene.plate = scene_.flat;
  scene.transverse = scene_.flat && in_plane_loads(c, scene_).empty();
  const double t_thin = scene_.t_min > 0 ? scene_.t_min : c.material.thickness;
  // Curved, or flat sheets meeting at folds (no finite radius: the span stands for it, which
  // errs toward the direct path).
  if (!scene_.flat && t_thin > 0)
    scene.slenderness = (std::isfinite(scene_.radius) ? scene_.radius : scene_.span) / t_thin;
  PetscCall(newton_.setup(c, model, assembler, scene));
  const LinearSolver &ls = newton_.linear_solver();
  PetscCall(PetscPrintf(model.mesh().comm, "linear solver: %s (%s)\n", ls.description().c_str(),
                        ls.reason().c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<std::pair<std::string, std::string>> Analysis::summary_sections() const {
  const LinearSolver &ls = newton_.linear_solver();
  std::vector<std::pair<std::string, std::string>> s;
  s.emplace_back("analysis",
                 json::object({{"type", json::string(to_string(case_->analysis))},
                               {"load_control", json::string(to_string(case_->steps.control))},
                               {"linear", json::boolean(case_->model.linear)}}));
  std::string note;
  if (ls.inertia_available())
    note = "negative eigenvalues of the tangent stiffness on the free dofs, from the inertia of "
           "its LDL^T factorization";
  else if (ls.eigen_stability())
    note = "negative eigenvalues of the tangent stiffness on the free dofs among its " +
           std::to_string(ls.stability_modes()) +
           " lowest (LOBPCG or Jacobi-Davidson, SLEPc, with the linear solver's preconditioner; "
           "when all are negative, at least that many): " +
           ls.inertia_note();
  else
    note = "not available: " + ls.inertia_note();
  s.emplace_back("stability",
                 json::object({{"inertia", json::boolean(ls.inertia_available())},
                               {"method", json::string(ls.inertia_available() ? "inertia"
                                                       : ls.eigen_stability() ? "eigensolver"
                                                                              : "none")},
                               {"note", json::string(note)},
                               {"eigensolves", json::integer(eigen_solves_)},
                               {"eigensolver_iterations", json::integer(eigen_iterations_)},
                               {"eigensolver_failures", json::integer(eigen_failures_)},
                               {"linear_solver", json::string(ls.description())}}));
  s.emplace_back("solver", ls.summary_json());
  return s;
}

PetscErrorCode Analysis::record_step(Vec u, double lambda, const NewtonResult &nr, StepRecord &rec,
                                     Vec linear_about) {
  PetscFunctionBeginUser;
  rec = StepRecord();
  rec.load_factor = lambda;
  rec.newton_iterations = nr.iterations;
  rec.converged = nr.converged;
  rec.residual_norm = nr.residual_norm;
  double e;
  if (case_->model.linear) {
    PetscCall(newton_.energy(u, lambda, &e)); // the linear model's quadratic energy
  } else {
    // The nonlinear energy and its load part, f.u = -loads / lambda (the loads' potential is
    // linear in lambda; not where prescribed displacements scale with it).
    EnergyParts parts;
    PetscCall(assembler_->energy(u, lambda, &e, &parts));
    const auto &fixed = model_->constrained_values();
    if (model_->conservative() && lambda != 0.0 &&
        std::all_of(fixed.begin(), fixed.end(), [](double v) { return v == 0.0; }))
      rec.load_work = -parts.loads / lambda;
  }
  rec.energy = model_->conservative() ? e : std::nan("");
  if (!model_->conservative()) rec.json.emplace_back("energy_note", json::string(kNoPotentialNote));
  PetscCall(assembler_->reactions(u, lambda, reactions_,
                                  linear_about ? linear_about : newton_.linear_start()));
  have_reactions_ = true;
  add_reactions_json(reactions_, rec);
  std::vector<double> local;
  PetscCall(assembler_->local_values(u, lambda, local));
  // The stress resultants of the state: written with the step, and reported by the probes.
  std::vector<Field> fields = model_->fields(local.data(), lambda);
  // The recovered (nodal) resultants and the error estimate from them.
  std::vector<CornerField> corners;
  PetscCall(recover_resultants(fields, corners, rec));
  rec.fields = std::make_shared<const std::vector<Field>>(std::move(fields));
  std::vector<const Field *> probe_fields;
  for (const Field &f : *rec.fields)
    if (f.probe) probe_fields.push_back(&f);
  std::vector<const CornerField *> probe_corners;
  for (const CornerField &f : corners)
    if (f.name == "membrane_force" || f.name == "moment") probe_corners.push_back(&f);
  for (const auto &p : case_->output.probes) {
    ProbeResult pr{p.name, p.point, {0, 0, 0}};
    double dist;
    PetscCall(probe_displacement(model_->mesh(), local.data(), p.point, pr.displacement, &dist,
                                 &probe_fields, &pr.cells, &probe_corners));
    pr.distance = dist;
    rec.probes.push_back(pr);
  }
  // The fields the output writes (-output_resultants, -output_fields; the probes had them all).
  std::vector<Field> kept;
  for (const Field &f : *rec.fields)
    if (case_->output.writes_field(f.name)) kept.push_back(f);
  rec.fields = kept.empty() ? nullptr : std::make_shared<const std::vector<Field>>(std::move(kept));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::recover_resultants(std::vector<Field> &fields,
                                            std::vector<CornerField> &corners, StepRecord &rec) {
  PetscFunctionBeginUser;
  auto find = [&](const char *name) -> const Field * {
    for (const Field &f : fields)
      if (f.name == name) return &f;
    return nullptr;
  };
  std::vector<const Field *> in;
  for (const char *n : {"membrane_force", "moment", "stress_top", "stress_bottom"})
    in.push_back(find(n));
  PetscCheck(std::all_of(in.begin(), in.end(), [](const Field *f) { return f != nullptr; }),
             PETSC_COMM_SELF, PETSC_ERR_PLIB, "recover_resultants: a resultant field is missing");
  std::vector<Field> nodal;
  const LocalMesh &mesh = model_->mesh();
  PetscCall(recover_fields(mesh, in, 2, corners, nodal)); // corners: N and M
  // The von Mises values of the nodal face stresses.
  for (int face = 0; face < 2; ++face) {
    const Field &s = nodal[2 + face];
    Field vm{face == 0 ? "von_mises_top_nodal" : "von_mises_bottom_nodal",
             FieldCenter::Node,
             FieldType::Scalar,
             {},
             false};
    vm.values.reserve(s.values.size() / 9);
    for (std::size_t v = 0; v < s.values.size() / 9; ++v)
      vm.values.push_back(
          kernels::von_mises(Eigen::Map<const kernels::Mat3>(&s.values[9 * v]).transpose()));
    nodal.push_back(std::move(vm));
  }
  ErrorEstimate est;
  PetscCall(estimate_error(
      mesh, *in[0], *in[1], corners[0], corners[1],
      [this](int t) -> const Eigen::Matrix<double, 6, 6> & { return model_->compliance(t); }, est));
  for (Field &f : nodal)
    fields.push_back(std::move(f));
  eta_ = est.eta;
  fields.push_back(
      {"error_estimate", FieldCenter::Cell, FieldType::Scalar, std::move(est.eta), false});
  rec.error_estimate = est.total;
  rec.error_estimate_relative = est.relative();
  rec.json.emplace_back("error_estimate",
                        json::object({{"total", json::number(est.total)},
                                      {"relative", json::number(est.relative())}}));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::dual_error_per_triangle(const Vec3 &point, int component,
                                                 std::vector<double> &eta) {
  PetscFunctionBeginUser;
  eta.clear();
  const LocalMesh &mesh = model_->mesh();
  ProbeTriangle hit;
  PetscCall(find_probe_triangle(mesh, point, hit));
  // The dual load: a unit force at the point along the component, on its triangle's vertices by
  // the barycentric weights; zero on the held dofs (their rows are the identity's).
  Vec b, z, mask;
  PetscCall(assembler_->create_vector(&b));
  PetscCall(VecDuplicate(b, &z));
  PetscCall(VecDuplicate(b, &mask));
  PetscCall(VecZeroEntries(b));
  if (mesh.rank == hit.root)
    for (int k = 0; k < 3; ++k)
      PetscCall(VecSetValue(b, assembler_->nodes().gdof(mesh.tri[hit.triangle][k]) + component,
                            hit.bary[k], ADD_VALUES));
  PetscCall(VecAssemblyBegin(b));
  PetscCall(VecAssemblyEnd(b));
  PetscCall(assembler_->free_mask(mask));
  PetscCall(VecPointwiseMult(b, b, mask));
  // The solver's last operator: the tangent at (about) the converged state.
  PetscCall(KSPSolve(ksp(), b, z));
  KSPConvergedReason reason;
  PetscCall(KSPGetConvergedReason(ksp(), &reason));
  PetscReal zmax = 0;
  PetscCall(VecNorm(z, NORM_INFINITY, &zmax));
  if (reason > 0 && zmax > 0 && std::isfinite(zmax)) {
    // z as a displacement of 1e-9 of the surface's size: its resultants are the linear ones.
    PetscCall(VecScale(z, 1e-9 * scene_.span / zmax));
    std::vector<double> local;
    PetscCall(assembler_->local_values(z, 0.0, local));
    const std::vector<Field> fields = model_->fields(local.data(), 0.0);
    const Field *N = nullptr, *M = nullptr;
    for (const Field &f : fields) {
      if (f.name == "membrane_force") N = &f;
      if (f.name == "moment") M = &f;
    }
    std::vector<CornerField> corners;
    std::vector<Field> nodal;
    PetscCall(recover_fields(mesh, {N, M}, 2, corners, nodal));
    ErrorEstimate est;
    PetscCall(estimate_error(
        mesh, *N, *M, corners[0], corners[1],
        [this](int t) -> const Eigen::Matrix<double, 6, 6> & { return model_->compliance(t); },
        est));
    eta = std::move(est.eta);
  }
  PetscCall(VecDestroy(&b));
  PetscCall(VecDestroy(&z));
  PetscCall(VecDestroy(&mask));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::update_tangent(Vec u, double lambda) {
  Mat J = assembler_->matrix();
  PetscFunctionBeginUser;
  PetscCall(assembler_->jacobian(u, lambda, J));
  // The bddc path preconditions with the subdomain matrix (assembled with J).
  Mat P = assembler_->subdomain_matrix() ? assembler_->subdomain_matrix() : J;
  PetscCall(KSPSetOperators(ksp(), J, P));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::factor_tangent(Vec u, double lambda) {
  PetscFunctionBeginUser;
  PetscCall(update_tangent(u, lambda));
  PetscCall(KSPSetReusePreconditioner(ksp(), PETSC_FALSE));
  PetscCall(KSPSetUp(ksp()));
  newton_.linear_solver().factored();
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::stability(Vec u, double lambda, bool refactor, StepRecord &rec) {
  const LinearSolver &ls = newton_.linear_solver();
  PetscFunctionBeginUser;
  if (!ls.inertia_available() && !ls.eigen_stability()) PetscFunctionReturn(PETSC_SUCCESS);
  if (refactor) PetscCall(factor_tangent(u, lambda));
  if (!ls.inertia_available()) {
    // No factorization: the lowest eigenvalues by LOBPCG or Jacobi-Davidson with the path's
    // preconditioner. The negative ones are counted up to -stability_modes (all of them
    // negative: at least that many); the eigenvalue nearest zero among them.
    LinearSolver::LowestEigenvalues le;
    PetscCall(ls.lowest_eigenvalues(ksp(), assembler_->matrix(), mask_, &eig_block_, &le));
    eigen_iterations_ += le.iterations;
    ++eigen_solves_;
    if (!le.converged) {
      // The eigensolvers converge the lowest first: those they have are the lowest.
      ++eigen_failures_;
      PetscCall(PetscPrintf(model_->mesh().comm,
                            "warning: the stability check did not converge at load factor %g "
                            "(%d of %d eigenvalue(s) in %d iterations): %s\n",
                            lambda, static_cast<int>(le.values.size()), ls.stability_modes(),
                            le.iterations,
                            le.values.empty() ? "no count of negative eigenvalues for this step"
                                              : "the count is from those it converged"));
      if (le.values.empty()) PetscFunctionReturn(PETSC_SUCCESS);
    }
    int neg = 0;
    double nearest = le.values.front();
    for (double v : le.values) {
      if (v < 0) ++neg;
      if (std::abs(v) < std::abs(nearest)) nearest = v;
    }
    rec.negative_eigenvalues = neg;
    if (case_->stability.lowest_eigenvalue) rec.lowest_eigenvalue = nearest;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscInt neg;
  PetscCall(ls.negative_eigenvalues(ksp(), &neg));
  rec.negative_eigenvalues = static_cast<int>(neg);
  if (case_->stability.lowest_eigenvalue) {
    double mu;
    PetscCall(ls.eigenvalue_nearest_zero(ksp(), assembler_->matrix(), mask_, &eig_warm_, &mu));
    rec.lowest_eigenvalue = mu;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {

// Where dlambda/ds = 0 on the cubic Hermite interpolant of lambda(s) over one step of arc length
// h, with end values l0, l1 and end slopes r0, r1 of opposite signs: the extreme load factor.
double hermite_extreme(double l0, double l1, double r0, double r1, double h) {
  // lambda(t) on t in [0, 1]: h00 l0 + h10 h r0 + h01 l1 + h11 h r1.
  const double m0 = h * r0, m1 = h * r1;
  // lambda'(t) = a t^2 + b t + c
  const double a = 6 * l0 + 3 * m0 - 6 * l1 + 3 * m1;
  const double b = -6 * l0 - 4 * m0 + 6 * l1 - 2 * m1;
  const double c = m0;
  double t = 0.5;
  if (std::abs(a) < 1e-14 * (std::abs(b) + std::abs(c))) {
    if (b != 0) t = -c / b;
  } else {
    const double disc = std::max(0.0, b * b - 4 * a * c);
    const double s1 = (-b + std::sqrt(disc)) / (2 * a), s2 = (-b - std::sqrt(disc)) / (2 * a);
    t = (s1 >= 0 && s1 <= 1) ? s1 : s2;
  }
  t = std::min(1.0, std::max(0.0, t));
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * l0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * l1 +
         (t3 - t2) * m1;
}

} // namespace

void Analysis::find_events(SolveOutcome &out) const {
  const std::size_t n = out.steps.size();
  if (n < 2) return;
  const StepRecord &a = out.steps[n - 2], &b = out.steps[n - 1];
  const double r0 = n - 2 < load_rate_.size() ? load_rate_[n - 2] : std::nan("");
  const double r1 = n - 1 < load_rate_.size() ? load_rate_[n - 1] : std::nan("");
  StabilityEvent ev;
  ev.step = static_cast<int>(n - 1);
  ev.negative_before = a.negative_eigenvalues;
  ev.negative_after = b.negative_eigenvalues;
  if (std::isfinite(r0) && std::isfinite(r1) && r0 * r1 < 0) {
    ev.type = "limit";
    const double h = std::isfinite(b.arc_length) ? b.arc_length : 1.0;
    ev.load_factor = hermite_extreme(a.load_factor, b.load_factor, r0, r1, h);
    out.events.push_back(ev);
  } else if (a.negative_eigenvalues >= 0 && b.negative_eigenvalues >= 0 &&
             a.negative_eigenvalues != b.negative_eigenvalues) {
    ev.type = "bifurcation";
    const double m0 = a.lowest_eigenvalue, m1 = b.lowest_eigenvalue;
    const double w = std::isfinite(m0) && std::isfinite(m1) && m0 * m1 < 0 ? m0 / (m0 - m1) : 0.5;
    ev.load_factor = a.load_factor + w * (b.load_factor - a.load_factor);
    out.events.push_back(ev);
  }
}

PetscErrorCode Analysis::save_step(const StepRecord &rec, Vec u, ResultWriter *writer,
                                   SolveOutcome &out, const StepCallback &on_step,
                                   const std::vector<std::pair<std::string, Vec>> &vectors) {
  MPI_Comm comm = model_->mesh().comm;
  PetscFunctionBeginUser;
  const std::size_t index = out.steps.size();
  out.steps.push_back(rec);
  out.steps.back().fields.reset(); // summary.json keeps the probes' values
  load_rate_.resize(out.steps.size(), std::nan(""));
  load_rate_.back() = rec.load_rate;
  const std::size_t before = out.events.size();
  find_events(out);
  if (writer) {
    // -output_every k: every k-th step, and both steps around a limit or bifurcation point;
    // the last one finish_output writes.
    const int every = case_->output.every;
    const bool event = out.events.size() > before;
    if (every <= 1 || write_every_step_ || event || (index + 1) % every == 0) {
      if (event && pending_.active) {
        const PendingStep &p = pending_;
        PetscCall(write_step_now(writer, p.rec, p.u, p.vectors, out, p.index));
      }
      drop_pending();
      const PetscErrorCode ierr = write_step_now(writer, rec, u, vectors, out, index);
      if (ierr) out.steps.pop_back(); // converged, but not saved
      PetscCall(ierr);
    } else {
      PetscCall(keep_pending(rec, u, vectors, index));
    }
  }
  for (std::size_t e = before; e < out.events.size(); ++e) {
    const StabilityEvent &ev = out.events[e];
    PetscCall(PetscPrintf(comm,
                          "  %s point passed between steps %d and %d, at load factor %.6g "
                          "(negative eigenvalues %d -> %d)\n",
                          ev.type.c_str(), ev.step, ev.step + 1, ev.load_factor, ev.negative_before,
                          ev.negative_after));
  }
  if (on_step) PetscCall(on_step(out));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::write_step_now(ResultWriter *writer, const StepRecord &rec, Vec u,
                                        const std::vector<std::pair<std::string, Vec>> &vectors,
                                        SolveOutcome &out, std::size_t index) {
  PetscFunctionBeginUser;
  PetscCall(writer->write_step(rec, u, vectors));
  // The step's group in solution.h5 (/steps/<h5_step>): every step has one unless
  // -output_every skipped it.
  out.steps[index].json.emplace_back("h5_step", json::integer(writer->steps_written() - 1));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::keep_pending(const StepRecord &rec, Vec u,
                                      const std::vector<std::pair<std::string, Vec>> &vectors,
                                      std::size_t index) {
  PetscFunctionBeginUser;
  drop_pending();
  pending_.rec = rec;
  PetscCall(VecDuplicate(u, &pending_.u));
  PetscCall(VecCopy(u, pending_.u));
  for (const auto &v : vectors) {
    Vec c;
    PetscCall(VecDuplicate(v.second, &c));
    PetscCall(VecCopy(v.second, c));
    pending_.vectors.emplace_back(v.first, c);
  }
  pending_.index = index;
  pending_.active = true;
  PetscFunctionReturn(PETSC_SUCCESS);
}

void Analysis::drop_pending() {
  VecDestroy(&pending_.u);
  for (auto &v : pending_.vectors)
    VecDestroy(&v.second);
  pending_ = PendingStep();
}

PetscErrorCode Analysis::finish_output(ResultWriter *writer, SolveOutcome &out) {
  PetscFunctionBeginUser;
  if (writer && pending_.active && pending_.index < out.steps.size())
    PetscCall(
        write_step_now(writer, pending_.rec, pending_.u, pending_.vectors, out, pending_.index));
  drop_pending();
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::check_interrupt(double at, ResultWriter *writer, SolveOutcome &out,
                                         bool *stop) {
  int sig = 0;
  PetscFunctionBeginUser;
  *stop = false;
  PetscCall(interrupt_requested(model_->mesh().comm, &sig));
  if (!sig) PetscFunctionReturn(PETSC_SUCCESS);
  std::ostringstream msg;
  msg << "interrupted by " << signal_name(sig) << " at load factor " << at << "; "
      << out.steps.size() << " converged step(s) are saved"
      << (writer ? " in " + writer->dir() : std::string()) << "; continue with -restart "
      << (writer ? writer->dir() : std::string("DIR")) << " -output NEW_DIR";
  out.message = msg.str();
  out.interrupted = sig;
  out.converged = false;
  *stop = true;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Analysis::take_over(const RestartReader &restart, ResultWriter *writer,
                                   SolveOutcome &out) {
  MPI_Comm comm = model_->mesh().comm;
  PetscFunctionBeginUser;
  // Replaying every saved step through accept() rebuilds the model's state (the unwrapped end
  // rotations of moment loads) exactly as the earlier run had it.
  const auto &saved = restart.steps();
  write_every_step_ = true; // the earlier run's saved steps are all saved again
  for (std::size_t k = 0; k < saved.size(); ++k) {
    const SavedStep &st = saved[k];
    PetscCall(restart.read_step(static_cast<int>(k), u_));
    std::vector<double> local;
    PetscCall(assembler_->local_values(u_, st.load_factor, local));
    model_->accept(local.data());
    StepRecord rec;
    NewtonResult nr;
    nr.converged = true;
    nr.iterations = st.newton_iterations;
    nr.residual_norm = st.residual_norm;
    PetscCall(record_step(u_, st.load_factor, nr, rec));
    if (std::isfinite(st.energy) || !model_->conservative()) rec.energy = st.energy;
    rec.increment = st.increment;
    rec.negative_eigenvalues = st.negative_eigenvalues;
    rec.lowest_eigenvalue = st.lowest_eigenvalue;
    rec.arc_length = st.arc_length;
    rec.arc_length_next = st.arc_length_next;
    rec.load_rate = st.load_rate;
    if (restart.has_vector(static_cast<int>(k), "path_tangent")) {
      Vec t;
      PetscCall(VecDuplicate(u_, &t));
      PetscCall(restart.read_vector(static_cast<int>(k), "path_tangent", "path_tangent_edge", t));
      PetscCall(save_step(rec, u_, writer, out, {}, {{"path_tangent", t}}));
      PetscCall(VecDestroy(&t));
    } else {
      PetscCall(save_step(rec, u_, writer, out, {}));
    }
  }
  write_every_step_ = false;
  out.restarted_steps = static_cast<int>(saved.size());
  PetscCall(PetscPrintf(comm, "restart from %s: %d converged step(s), load factor %.10g\n",
                        restart.dir().c_str(), out.restarted_steps, saved.back().load_factor));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
