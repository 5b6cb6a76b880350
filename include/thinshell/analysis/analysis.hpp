// Analyses on one Model and Assembler: load control (equal load steps), arc-length continuation
// (the load factor an unknown, through limit points) and linear buckling (an eigenproblem). Each
// drives the same Newton solver; the shared machinery (recording, saving, stability along the
// path, interrupts, restart) lives in the base class. Chosen by -analysis and -load_control.
#pragma once

#include "thinshell/analysis/advice.hpp"
#include "thinshell/assembly/assembler.hpp"
#include "thinshell/io/output.hpp"
#include "thinshell/solver/newton.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace thinshell {

/// A limit point (the load factor turns) or a bifurcation point (the number of negative
/// eigenvalues changes while the load keeps its direction), passed between two saved steps.
struct StabilityEvent {
  std::string type;   ///< "limit" or "bifurcation"
  int step = 0;       ///< the first saved step past it (index into SolveOutcome::steps)
  double load_factor; ///< where it lies, interpolated between the steps around it
  int negative_before = -1, negative_after = -1;
};

struct SolveOutcome {
  bool converged = false;
  std::string message;           ///< what failed and what to try ("" on success)
  std::vector<StepRecord> steps; ///< every step that converged, and the last failure
  double solve_seconds = 0;      ///< wall time in solves (assembly included)
  int interrupted = 0;           ///< the signal (SIGINT, SIGTERM) that stopped the run, or 0
  int restarted_steps = 0;       ///< steps taken over from -restart (the first of out.steps)
  std::vector<StabilityEvent> events;
  /// Sections of summary.json the analysis adds (key, raw JSON), e.g. "buckling".
  std::vector<std::pair<std::string, std::string>> sections;
};

/// Runs after each converged step is saved (the driver rewrites summary.json there).
using StepCallback = std::function<PetscErrorCode(const SolveOutcome &)>;

class Analysis {
public:
  virtual ~Analysis();
  /// The Newton solver and the linear solver's defaults, then the user's PETSc options.
  /// Collective.
  PetscErrorCode setup(const Case &c, Model &model, Assembler &assembler);
  /// Work that may end in a user error about the case, done before the output folder is
  /// touched (buckling: the whole computation). Collective.
  virtual PetscErrorCode prepare() { return PETSC_SUCCESS; }
  /// Run; each converged step is written by writer (may be null) and appended to out.steps.
  /// With restart (may be null), first take over its steps. Stops after the current step when
  /// a SIGINT or SIGTERM arrives. Collective.
  virtual PetscErrorCode run(ResultWriter *writer, SolveOutcome &out, const RestartReader *restart,
                             const StepCallback &on_step) = 0;
  /// The check that every option given has been read, to call once every option has been
  /// (after the first solve or eigensolve): the driver's, which knows the case layer's.
  void set_options_check(OptionsCheck f) {
    options_check_ = f;
    newton_.set_options_check(std::move(f));
  }
  /// Write the last converged step if -output_every left it unwritten (after run, also when
  /// it stopped early: a failed Newton, a signal). Collective.
  PetscErrorCode finish_output(ResultWriter *writer, SolveOutcome &out);
  /// The summary.json sections every analysis has: "analysis" and "stability".
  std::vector<std::pair<std::string, std::string>> summary_sections() const;
  Newton &newton() { return newton_; }
  KSP ksp() const { return newton_.ksp(); }
  Vec solution() const { return u_; }
  /// The reactions and equilibrium check of the last recorded step (null before one).
  const Reactions *last_reactions() const { return have_reactions_ ? &reactions_ : nullptr; }
  /// The error estimate per local triangle of the last recorded step (empty before one).
  const std::vector<double> &error_per_triangle() const { return eta_; }
  /// The goal-oriented weight of a probe's displacement component (the accuracy loop's adaptive
  /// meshes): the error estimate per local triangle of the dual problem, the tangent under a
  /// unit force at the point along the component (supports held), solved with the solver's
  /// last operator; empty where that solve fails. The error of the probe's value is about
  /// sum_T eta_T(u) eta_T(z) (docs/guide/accuracy.md#adaptive-refinement). Collective.
  PetscErrorCode dual_error_per_triangle(const Vec3 &point, int component,
                                         std::vector<double> &eta);
  /// The rest surface and supports, measured at setup (the advice and the solver policy).
  const SceneGeometry &scene() const { return scene_; }

protected:
  /// Energy, probes, residual and reactions of the converged state u at lambda (the reactions of
  /// the model linear about linear_about when given, else about Newton's linear start state
  /// with -model_linear).
  PetscErrorCode record_step(Vec u, double lambda, const NewtonResult &nr, StepRecord &rec,
                             Vec linear_about = nullptr);
  /// The recovered resultants of a state's fields (appended to them: the nodal fields and the
  /// error estimate; corners: the recovered values at every triangle's corners, for the
  /// probes) and the error estimate in rec.
  PetscErrorCode recover_resultants(std::vector<Field> &fields, std::vector<CornerField> &corners,
                                    StepRecord &rec);
  /// Negative eigenvalues and the eigenvalue nearest zero of the tangent at (u, lambda), from
  /// ksp's last factorization (refactor: assemble and factor the tangent at (u, lambda) first).
  PetscErrorCode stability(Vec u, double lambda, bool refactor, StepRecord &rec);
  /// Write the step, append it, find the events it passed (classified with load_rate, dlambda/ds
  /// at each step, when the analysis knows it), then on_step.
  PetscErrorCode save_step(const StepRecord &rec, Vec u, ResultWriter *writer, SolveOutcome &out,
                           const StepCallback &on_step,
                           const std::vector<std::pair<std::string, Vec>> &vectors = {});
  /// Collective check for a signal; sets out.message, out.interrupted.
  PetscErrorCode check_interrupt(double at, ResultWriter *writer, SolveOutcome &out, bool *stop);
  /// Replay the saved steps of restart (rewritten through writer) into out.steps; leaves u_ at
  /// the last saved state. Collective.
  PetscErrorCode take_over(const RestartReader &restart, ResultWriter *writer, SolveOutcome &out);
  /// Assemble the tangent at (u, lambda) and factor it (ksp's operators). Collective.
  PetscErrorCode factor_tangent(Vec u, double lambda);
  /// Assemble the tangent at (u, lambda) as ksp's operator, keeping its factorization (or
  /// preconditioner) where the linear solver's reuse rule says so (LinearSolver::post_solve):
  /// the next solve then iterates on the new tangent with the old factor. Collective.
  PetscErrorCode update_tangent(Vec u, double lambda);
  /// The event (if any) between the last two saved steps.
  void find_events(SolveOutcome &out) const;
  virtual const char *name() const = 0;

  /// A converged step -output_every did not write (yet): written when the next step passes an
  /// event, or by finish_output when it is the last.
  struct PendingStep {
    StepRecord rec;
    Vec u = nullptr;
    std::vector<std::pair<std::string, Vec>> vectors;
    std::size_t index = 0; ///< in out.steps
    bool active = false;
  };
  PetscErrorCode write_step_now(ResultWriter *writer, const StepRecord &rec, Vec u,
                                const std::vector<std::pair<std::string, Vec>> &vectors,
                                SolveOutcome &out, std::size_t index);
  PetscErrorCode keep_pending(const StepRecord &rec, Vec u,
                              const std::vector<std::pair<std::string, Vec>> &vectors,
                              std::size_t index);
  void drop_pending();
  PendingStep pending_;
  bool write_every_step_ = false; ///< take_over: the restart's steps are all written again

  OptionsCheck options_check_;
  const Case *case_ = nullptr;
  Model *model_ = nullptr;
  Assembler *assembler_ = nullptr;
  Newton newton_;
  SceneGeometry scene_;
  Vec u_ = nullptr;
  Vec mask_ = nullptr;         ///< 1 on free dofs
  Vec eig_warm_ = nullptr;     ///< eigenvector estimate for the eigenvalue nearest zero
  std::vector<Vec> eig_block_; ///< the eigensolver's last eigenvectors (no inertia)
  long eigen_solves_ = 0, eigen_iterations_ = 0, eigen_failures_ = 0;
  std::vector<double> load_rate_; ///< dlambda/ds at each saved step (NaN: unknown)
  Reactions reactions_;           ///< of the last recorded step
  bool have_reactions_ = false;
  std::vector<double> eta_; ///< error_per_triangle()
};

/// The analysis the case asks for (-analysis, -load_control).
std::unique_ptr<Analysis> make_analysis(const Case &c);

/// -imperfection DIR: add -imperfection_amplitude times mode -imperfection_mode of the buckling
/// run in DIR to the rest shape of mesh (before the model is set up). A missing folder, another
/// mesh, a run without modes or a mode it does not have is a user error naming the folder.
/// Collective.
PetscErrorCode apply_imperfection(const Case &c, LocalMesh &mesh);

} // namespace thinshell
