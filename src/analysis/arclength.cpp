// Arc-length continuation: the load factor lambda is an unknown besides the state u, and each
// step moves a given arc length ds along the equilibrium path, so that the path is followed
// through limit points (where the load turns) as well as where it rises.
//
// Mathematics. F(u, lambda) = 0 is equilibrium, K = dF/du the tangent stiffness, q = -dF/dlambda
// the load vector (Assembler::load_vector). With the scaled norm |(du, dl)|^2 = du.du / u0^2 +
// dl^2 (u0 = |K0^-1 q0|, the linear response to the whole load at the start state, so that
// displacement and load count alike), a step from the converged (u_n, l_n) solves
//   F(u, l) = 0,   c(u, l) = |u - u_n|^2 / u0^2 + (l - l_n)^2 - ds^2 = 0
// (Crisfield's spherical constraint) by Newton on the bordered system: per iteration one
// factorization of K and two solves with it, a = -K^-1 F and b = K^-1 q, then
//   dl = -(c + 2 (u - u_n).a / u0^2) / (2 (u - u_n).b / u0^2 + 2 (l - l_n)),   du = a + dl b,
// the exact linearization of the two equations. K is factored once a step, at the converged
// state (for its inertia and the next predictor's tangent). On the direct path with factor reuse
// the corrector solves that linearization as one bordered system of n + 1 unknowns, by GMRES
// preconditioned by the kept factorization (block elimination, src/solver/bordered.cpp): one
// Krylov solve an iteration instead of two, its factorization kept while a solve on it takes at
// most kBorderedReuseMaxIts GMRES iterations (a count, not a time: the same run makes the same
// choices on any machine); on the
// other paths the two solves above, the factorization (or setup) kept while they converge in a
// few iterations (-solver_reuse_max_its), and factor afresh where they do not. Predictor: the
// tangent (b, 1) at (u_n, l_n), scaled to arc length ds, with the sign that keeps it pointing the
// way the last increment went (the sign of its scaled projection on the last increment, not of det
// K: that also changes at bifurcation points, where the path does not turn). The arc length adapts
// to the iterations of the last step (those until |F| <= sqrt(rtol) |F_ref|), ds *= target / its
// within a factor 2 and the bounds
// [-arclength_min, -arclength_max]; a failed step is retried with half the arc length.
// A step is converged only when its residual has passed the test in that step (Newton's
// tests, against max(|dl|, |l_n|) |q|: the force of the load increment, or of the whole load). The
// first arc length is the one whose predictor has the load increment 1 / -load_steps.
#include "thinshell/analysis/analysis.hpp"

#include "thinshell/solver/bordered.hpp"
#include "thinshell/solver/interrupt.hpp"

#include <cmath>
#include <sstream>

namespace thinshell {

namespace {

// The bordered corrector keeps its factorization while a solve on it takes at most this many
// GMRES iterations. On the hinged roof at 7.3e4 unknowns (one rank) an iteration on the kept
// factor cost 0.07 s against 0.83-0.99 s a factorization, 12-14 iterations; the solves there took
// 4-9 (the first of a step, at the predictor, the most). A larger mesh's factorization costs
// relatively more (n^1.25 against a solve's n log n), so the bound errs towards factoring.
constexpr int kBorderedReuseMaxIts = 12;

class ArcLengthAnalysis : public Analysis {
public:
  ~ArcLengthAnalysis() override;
  PetscErrorCode run(ResultWriter *writer, SolveOutcome &out, const RestartReader *restart,
                     const StepCallback &on_step) override;

private:
  const char *name() const override { return "arc-length"; }
  struct Corrector {
    bool converged = false, abandoned = false;
    int iterations = 0;
    /// Iterations until |F| first fell below sqrt(rtol) |F_ref|: what the arc length adapts
    /// to (the iterations at the round-off floor after it depend on the last bits).
    int effective = -1;
    double residual_norm = 0;
    std::string reason;
  };
  /// Scaled inner product x.y / u0^2 + a b.
  PetscErrorCode sdot(Vec x, double a, Vec y, double b, double *r) const;
  /// b_ = K^-1 q(u, lambda) with ksp's current factorization; also q_ and its norm. A solve
  /// that did not converge leaves its description in tangent_failure_ ("" when it did).
  PetscErrorCode tangent(Vec u, double lambda);
  /// The run ends on a failed tangent solve: out's message (what failed, the steps saved, what
  /// to try) and state.
  PetscErrorCode fail_on_tangent(ResultWriter *writer, SolveOutcome &out, double t_start);
  std::string tangent_failure_;
  /// Newton on the bordered system from the predictor (u_, lambda) around (un_, ln) and ds.
  PetscErrorCode correct(double &lambda, double ln, double ds, double f_ref, Corrector &c);
  /// A load-control Newton solve at lambda = target from the interpolation between (un_, ln)
  /// and (u_, lambda): lands the last step on -load_max_factor (or -load_min_factor).
  PetscErrorCode land(double ln, double lambda, double target, NewtonResult &nr);

  Vec un_ = nullptr, q_ = nullptr, b_ = nullptr, a_ = nullptr, r_ = nullptr, du_ = nullptr,
      dprev_ = nullptr;
  double u02_ = 1.0, qnorm_ = 0.0;
  BorderedSolver bordered_; ///< the corrector's update on the direct path (factor reuse)
  PetscErrorCode factor(Vec u, double lambda) { return factor_tangent(u, lambda); }
};

ArcLengthAnalysis::~ArcLengthAnalysis() {
  for (Vec *v : {&un_, &q_, &b_, &a_, &r_, &du_, &dprev_})
    VecDestroy(v);
}

PetscErrorCode ArcLengthAnalysis::sdot(Vec x, double a, Vec y, double b, double *r) const {
  PetscScalar d;
  PetscFunctionBeginUser;
  PetscCall(VecDot(x, y, &d));
  *r = PetscRealPart(d) / u02_ + a * b;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ArcLengthAnalysis::tangent(Vec u, double lambda) {
  KSPConvergedReason kr;
  PetscReal n;
  PetscFunctionBeginUser;
  PetscCall(assembler_->load_vector(u, lambda, q_));
  PetscCall(VecNorm(q_, NORM_2, &n));
  qnorm_ = n;
  PetscCall(KSPSolve(ksp(), q_, b_));
  PetscCall(KSPGetConvergedReason(ksp(), &kr));
  tangent_failure_.clear();
  if (kr <= 0) {
    PetscInt its;
    PetscCall(KSPGetIterationNumber(ksp(), &its));
    std::ostringstream m;
    m << "the solve for the path's tangent at load factor " << lambda << " did not converge ("
      << KSPConvergedReasons[kr] << " after " << its << " iteration(s), "
      << newton_.linear_solver().description() << ")";
    tangent_failure_ = m.str();
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ArcLengthAnalysis::fail_on_tangent(ResultWriter *writer, SolveOutcome &out,
                                                  double t_start) {
  PetscFunctionBeginUser;
  std::ostringstream msg;
  msg << "arc-length: " << tangent_failure_ << "; " << out.steps.size()
      << " converged step(s) are saved" << (writer ? " in " + writer->dir() : std::string())
      << "; try -solver direct (MUMPS, any tangent), or more Krylov iterations (-ksp_max_it)";
  out.message = msg.str();
  out.converged = false;
  out.solve_seconds = MPI_Wtime() - t_start;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ArcLengthAnalysis::correct(double &lambda, double ln, double ds, double f_ref,
                                          Corrector &c) {
  MPI_Comm comm = model_->mesh().comm;
  const double atol = newton_.atol(), rtol = newton_.rtol(), stol = newton_.stol();
  const int max_it = newton_.max_it();
  PetscReal rnorm, dunorm = 0, unorm;
  double rlast = PETSC_MAX_REAL;
  PetscFunctionBeginUser;
  c = Corrector();
  for (int it = 0;; ++it) {
    PetscCall(assembler_->impose_constraints(u_, lambda));
    PetscCall(assembler_->residual(u_, lambda, r_));
    PetscCall(VecNorm(r_, NORM_2, &rnorm));
    PetscCall(VecNorm(u_, NORM_2, &unorm));
    c.iterations = it;
    if (c.effective < 0 && rnorm <= std::sqrt(rtol) * f_ref) c.effective = it;
    c.residual_norm = rnorm;
    const double rprev = rlast;
    rlast = rnorm;
    if (!std::isfinite(static_cast<double>(rnorm))) {
      c.reason = "DIVERGED_FNORM_NAN";
      break;
    }
    if (rnorm <= atol || rnorm <= rtol * f_ref) {
      c.converged = true;
      c.reason = rnorm <= atol ? "CONVERGED_FNORM_ABS" : "CONVERGED_FNORM_RELATIVE";
      break;
    }
    if (it >= 2 && rnorm <= std::sqrt(rtol) * f_ref && rnorm > 0.5 * rprev) {
      c.converged = true; // the round-off floor (see Newton::solve)
      c.reason = "CONVERGED_ROUNDOFF";
      break;
    }
    if (it > 0 && dunorm <= stol * unorm) {
      c.converged = rnorm <= std::sqrt(rtol) * f_ref;
      c.reason = c.converged ? "CONVERGED_SNORM_RELATIVE" : "STAGNATED";
      break;
    }
    if (it >= max_it) {
      c.reason = "DIVERGED_MAX_IT";
      break;
    }
    if (rnorm > 1e12 * f_ref) {
      c.reason = "DIVERGED_DTOL";
      break;
    }
    int sig = 0;
    PetscCall(interrupt_requested(comm, &sig));
    if (sig) {
      c.abandoned = true;
      c.reason = "ABANDONED";
      break;
    }
    PetscCall(VecScale(r_, -1.0));
    PetscCall(VecWAXPY(du_, -1.0, un_, u_));
    const double dl = lambda - ln;
    double dudu = 0;
    PetscCall(sdot(du_, dl, du_, dl, &dudu));
    const double cval = dudu - ds * ds;
    double dlam = 0;
    LinearSolver &ls = newton_.linear_solver();
    if (ls.factor_reuse()) {
      // The direct path: one GMRES solve of the bordered system on the factorization kept from
      // an earlier iterate (factored afresh when the last solve on it was slow or failed).
      // Its constraint row: c_u = 2 (u - u_n) / u0^2 (in b_, free until the next tangent),
      // c_l = 2 (l - l_n).
      PetscCall(VecCopy(du_, b_));
      PetscCall(VecScale(b_, 2.0 / u02_));
      // The factor is kept while a solve on it takes at most kBorderedReuseMaxIts iterations.
      BorderedSolver::Result br;
      for (int attempt = 0; attempt < 2; ++attempt) {
        const bool fresh = attempt > 0 || !ls.factor_reusable();
        if (fresh)
          PetscCall(factor(u_, lambda));
        else
          PetscCall(update_tangent(u_, lambda));
        PetscCall(assembler_->load_vector(u_, lambda, q_));
        PetscCall(bordered_.solve(ksp(), ls.factorizations(), q_, b_, 2.0 * dl, r_, -cval, a_,
                                  &dlam, &br));
        ls.solved(br.iterations, !fresh,
                  br.converged && !br.singular && br.iterations <= kBorderedReuseMaxIts);
        if ((br.converged && !br.singular) || fresh) break;
      }
      if (br.singular) {
        c.reason = "DIVERGED_CONSTRAINT"; // the update cannot move along the constraint
        break;
      }
      if (!br.converged) {
        c.reason = "DIVERGED_LINEAR_SOLVE";
        break;
      }
    } else {
      // K at this iterate (its factorization reused while the solves converge fast), two solves;
      // a solve that failed with a reused factorization is repeated with a fresh one (by the
      // linear solver's hook: LinearSolver::post_solve).
      PetscCall(update_tangent(u_, lambda));
      PetscCall(assembler_->load_vector(u_, lambda, q_));
      auto solve = [&](Vec rhs, Vec x, KSPConvergedReason *kr) -> PetscErrorCode {
        PetscFunctionBeginUser;
        PetscCall(KSPSolve(ksp(), rhs, x));
        PetscCall(KSPGetConvergedReason(ksp(), kr));
        PetscFunctionReturn(PETSC_SUCCESS);
      };
      KSPConvergedReason k1, k2;
      PetscCall(solve(r_, a_, &k1));
      PetscCall(solve(q_, b_, &k2));
      if (k1 <= 0 || k2 <= 0) {
        c.reason = "DIVERGED_LINEAR_SOLVE";
        break;
      }
      double dua = 0, dub = 0;
      PetscCall(sdot(du_, 0.0, a_, 0.0, &dua));
      PetscCall(sdot(du_, dl, b_, 1.0, &dub));
      const double den = 2.0 * dub;
      if (!(std::abs(den) > 1e-14 * ds)) {
        c.reason = "DIVERGED_CONSTRAINT"; // the update cannot move along the constraint
        break;
      }
      dlam = -(cval + 2.0 * dua) / den;
      // du = a + dlam b
      PetscCall(VecAXPY(a_, dlam, b_));
    }
    PetscCall(VecNorm(a_, NORM_2, &dunorm));
    PetscCall(VecAXPY(u_, 1.0, a_));
    lambda += dlam;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ArcLengthAnalysis::land(double ln, double lambda, double target, NewtonResult &nr) {
  PetscFunctionBeginUser;
  const double w = (target - ln) / (lambda - ln);
  // u_ = un_ + w (u_ - un_)
  PetscCall(VecAXPBY(u_, 1.0 - w, w, un_));
  double f_ref;
  PetscCall(newton_.residual_norm(un_, target, &f_ref));
  PetscCall(assembler_->impose_constraints(u_, target));
  PetscCall(newton_.solve(u_, target, f_ref, nr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ArcLengthAnalysis::run(ResultWriter *writer, SolveOutcome &out,
                                      const RestartReader *restart, const StepCallback &on_step) {
  MPI_Comm comm = model_->mesh().comm;
  const StepSettings &st = case_->steps;
  // The solve time is the run's wall time (every solve with its assemblies and factorizations,
  // the stability checks, recording and writing each step): summary.json's solve_s, which holds
  // the assembly time; the summary rewritten after each step has it so far.
  const double t_start = MPI_Wtime();
  const StepCallback timed = [&out, &on_step, t_start](const SolveOutcome &o) -> PetscErrorCode {
    out.solve_seconds = MPI_Wtime() - t_start;
    return on_step ? on_step(o) : PETSC_SUCCESS;
  };
  PetscFunctionBeginUser;
  out = SolveOutcome();
  load_rate_.clear();
  for (Vec *v : {&un_, &q_, &b_, &a_, &r_, &du_, &dprev_})
    if (!*v) PetscCall(VecDuplicate(u_, v));
  const int nmax = st.steps;
  const double ds0 = std::sqrt(2.0) / nmax;
  const double ds_min =
      st.arclength_min > 0 ? st.arclength_min : StepSettings::kArclengthMinFactor * ds0;
  const double ds_max =
      st.arclength_max > 0 ? st.arclength_max : StepSettings::kArclengthMaxFactor * ds0;
  const std::string saved_in = writer ? " in " + writer->dir() : std::string();

  // The scale u0: the linear response to the whole load at the rest state.
  PetscCall(VecZeroEntries(u_));
  PetscCall(assembler_->impose_constraints(u_, 0.0));
  PetscCall(factor(u_, 0.0));
  PetscCall(tangent(u_, 0.0));
  if (!tangent_failure_.empty()) {
    PetscCall(fail_on_tangent(writer, out, t_start));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  {
    PetscScalar bb;
    PetscCall(VecDot(b_, b_, &bb));
    u02_ = PetscRealPart(bb);
  }
  PetscCheck(u02_ > 0 && std::isfinite(u02_) && qnorm_ > 0, comm, PETSC_ERR_USER_INPUT,
             "-load_control arclength: the case has no load to follow (the load vector is zero); "
             "give a load (-load_pressure, -load_traction, -load_force, -load_moment) or a "
             "prescribed displacement (-bc_displace)");

  double ln = 0.0, ds = ds0, dl_prev = 0.0;
  bool has_prev = false;
  if (restart) {
    PetscCall(take_over(*restart, writer, out));
    const auto &saved = restart->steps();
    const int last = static_cast<int>(saved.size()) - 1;
    ln = saved.back().load_factor;
    PetscCall(restart->read_step(last, un_));
    if (last >= 1) {
      PetscCall(restart->read_step(last - 1, dprev_));
      dl_prev = ln - saved[last - 1].load_factor;
    } else {
      PetscCall(VecZeroEntries(dprev_));
      dl_prev = ln;
    }
    PetscCall(VecAYPX(dprev_, -1.0, un_)); // un - u_{n-1}
    has_prev = true;
    if (std::isfinite(saved.back().arc_length_next)) ds = saved.back().arc_length_next;
    PetscCall(VecCopy(un_, u_));
    // The factorization at the last saved state, which the interrupted run's next corrector
    // reused.
    PetscCall(factor(un_, ln));
    if (restart->has_vector(last, "path_tangent")) {
      // The tangent the interrupted run had, so that the restarted run takes the same steps.
      PetscCall(restart->read_vector(last, "path_tangent", "path_tangent_edge", b_));
      PetscCall(assembler_->load_vector(un_, ln, q_));
      PetscReal n;
      PetscCall(VecNorm(q_, NORM_2, &n));
      qnorm_ = n;
    } else {
      PetscCall(tangent(un_, ln));
      if (!tangent_failure_.empty()) {
        PetscCall(fail_on_tangent(writer, out, t_start));
        PetscFunctionReturn(PETSC_SUCCESS);
      }
    }
  } else {
    PetscCall(VecCopy(u_, un_));
  }
  ds = std::min(ds_max, std::max(ds_min, ds));
  // The tangent at (un_, ln) is in b_; its direction along the path.
  auto direction = [&](double *sigma, double *norm_t) -> PetscErrorCode {
    PetscFunctionBeginUser;
    double tt = 1.0, proj = 1.0;
    PetscCall(sdot(b_, 1.0, b_, 1.0, &tt));
    *norm_t = std::sqrt(tt);
    if (has_prev) PetscCall(sdot(dprev_, dl_prev, b_, 1.0, &proj));
    *sigma = proj < 0 ? -1.0 : 1.0;
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  double sigma = 1.0, norm_t = 1.0;
  PetscCall(direction(&sigma, &norm_t));
  Vec bn;
  PetscCall(VecDuplicate(b_, &bn));
  PetscCall(VecCopy(b_, bn));
  double qn = qnorm_;

  bool stopped = false, done = false;
  PetscCall(check_interrupt(ln, writer, out, &stopped));
  while (!stopped && !done && static_cast<int>(out.steps.size()) < nmax) {
    const int k = static_cast<int>(out.steps.size()) + 1;
    int cutbacks = 0;
    Corrector cr;
    double lambda = ln, dl_pred = 0;
    for (;;) {
      dl_pred = sigma * ds / norm_t;
      PetscCall(VecWAXPY(u_, dl_pred, bn, un_));
      lambda = ln + dl_pred;
      // The residual the tests refer to: the load increment's force, or the whole load's, the
      // larger (near a limit point the predictor hardly changes the load, and the increment's
      // force would fall below the residual's round-off floor).
      const double f_ref = std::max(std::abs(dl_pred), std::abs(ln)) * qn;
      PetscCall(correct(lambda, ln, ds, f_ref, cr));
      if (cr.converged || cr.abandoned) break;
      PetscCall(PetscPrintf(comm,
                            "step %d/%d  load factor %-10.6g  FAILED (%s) after %d Newton "
                            "iteration(s), |F| %.3e, arc length %.4g\n",
                            k, nmax, lambda, cr.reason.c_str(), cr.iterations, cr.residual_norm,
                            ds));
      if (cutbacks >= st.max_cutbacks || ds * 0.5 < ds_min) {
        std::ostringstream msg;
        msg << "arc-length step failed (" << cr.reason << ") from load factor " << ln << " after "
            << cutbacks << " cutback(s) (arc length " << ds << "); " << out.steps.size()
            << " converged step(s) are saved" << saved_in
            << "; try a smaller first arc length (more -load_steps), more cutbacks "
               "(-load_max_cutbacks), a smaller -arclength_min or more iterations (-snes_max_it)";
        out.message = msg.str();
        StepRecord failed;
        failed.load_factor = lambda;
        failed.newton_iterations = cr.iterations;
        failed.converged = false;
        failed.energy = std::nan("");
        failed.residual_norm = cr.residual_norm;
        failed.arc_length = ds;
        out.steps.push_back(failed);
        out.converged = false;
        out.solve_seconds = MPI_Wtime() - t_start;
        PetscCall(VecDestroy(&bn));
        PetscFunctionReturn(PETSC_SUCCESS);
      }
      ++cutbacks;
      ds *= 0.5;
      PetscCall(PetscPrintf(comm, "  cutback %d: arc length halved to %g\n", cutbacks, ds));
      // The retry's corrector starts from the factorization at the step's start, not from one
      // of the failed iterates.
      PetscCall(factor(un_, ln));
    }
    if (cr.abandoned) {
      PetscCall(PetscPrintf(comm,
                            "step %d/%d  load factor %-10.6g  abandoned after %d Newton "
                            "iteration(s): a signal arrived\n",
                            k, nmax, lambda, cr.iterations));
      PetscCall(check_interrupt(ln, writer, out, &stopped));
      break;
    }
    // Past -load_max_factor (or below -load_min_factor): land on it with load control.
    NewtonResult nr;
    nr.converged = true;
    nr.iterations = cr.iterations;
    nr.residual_norm = cr.residual_norm;
    nr.reason_text = cr.reason;
    double ds_used = ds;
    const double bound = lambda > st.max_factor   ? st.max_factor
                         : lambda < st.min_factor ? st.min_factor
                                                  : std::nan("");
    if (std::isfinite(bound)) {
      done = true;
      if ((ln - bound) * (lambda - bound) < 0) {
        Vec keep;
        PetscCall(VecDuplicate(u_, &keep));
        PetscCall(VecCopy(u_, keep));
        NewtonResult landing;
        PetscCall(land(ln, lambda, bound, landing));
        if (landing.converged) {
          nr = landing;
          nr.iterations += cr.iterations;
          PetscCall(VecWAXPY(du_, -1.0, un_, u_));
          PetscCall(sdot(du_, bound - ln, du_, bound - ln, &ds_used));
          ds_used = std::sqrt(ds_used);
          lambda = bound;
        } else {
          PetscCall(VecCopy(keep, u_));
          PetscCall(PetscPrintf(comm,
                                "  landing on load factor %g failed (%s): the step past it is "
                                "kept\n",
                                bound, landing.reason_text.c_str()));
        }
        PetscCall(VecDestroy(&keep));
      }
    }
    // The converged state: accept it, its stability and the path's tangent there.
    std::vector<double> local;
    PetscCall(assembler_->local_values(u_, lambda, local));
    model_->accept(local.data());
    StepRecord rec;
    PetscCall(record_step(u_, lambda, nr, rec));
    // The inertia and the tangent from the factorization at the converged state (the next
    // step's corrector reuses it).
    PetscCall(factor(u_, lambda));
    PetscCall(stability(u_, lambda, false, rec));
    PetscCall(VecWAXPY(dprev_, -1.0, un_, u_));
    dl_prev = lambda - ln;
    has_prev = true;
    PetscCall(tangent(u_, lambda));
    // Without the tangent the path cannot go on: the step (an equilibrium) is saved, then the
    // run ends.
    const bool tangent_ok = tangent_failure_.empty();
    if (tangent_ok) {
      PetscCall(direction(&sigma, &norm_t));
      PetscCall(VecCopy(b_, bn));
      qn = qnorm_;
    }
    const int its = cr.effective >= 0 ? cr.effective : cr.iterations;
    const double grow = static_cast<double>(st.arclength_target_its) / std::max(1, its);
    const double ds_next =
        std::min(ds_max, std::max(ds_min, ds * std::min(2.0, std::max(0.5, grow))));
    rec.increment = dl_prev;
    rec.arc_length = ds_used;
    rec.arc_length_next = ds_next;
    rec.load_rate = sigma / norm_t;
    std::string stab;
    if (rec.negative_eigenvalues >= 0)
      stab = ", negative eigenvalues " + std::to_string(rec.negative_eigenvalues);
    PetscCall(PetscPrintf(comm,
                          "step %d/%d  load factor %-10.6g  converged (%s) in %d Newton "
                          "iteration(s), |F| %.3e, %s, arc length %.4g%s\n",
                          k, nmax, lambda, nr.reason_text.c_str(), nr.iterations, nr.residual_norm,
                          energy_text(rec.energy).c_str(), ds_used, stab.c_str()));
    if (!tangent_ok) {
      PetscCall(save_step(rec, u_, writer, out, timed));
      PetscCall(fail_on_tangent(writer, out, t_start));
      PetscCall(VecDestroy(&bn));
      PetscFunctionReturn(PETSC_SUCCESS);
    }
    PetscCall(save_step(rec, u_, writer, out, timed, {{"path_tangent", bn}}));
    PetscCall(VecCopy(u_, un_));
    ln = lambda;
    ds = ds_next;
    PetscCall(check_interrupt(ln, writer, out, &stopped));
  }
  PetscCall(VecDestroy(&bn));
  out.solve_seconds = MPI_Wtime() - t_start;
  if (stopped) PetscFunctionReturn(PETSC_SUCCESS);
  if (done) {
    out.converged = true;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  std::ostringstream msg;
  msg << "arc-length: the maximum of " << nmax << " steps (-load_steps) ended the run at load "
      << "factor " << ln << ", before it passed -load_max_factor " << st.max_factor;
  if (std::isfinite(st.min_factor)) msg << " or -load_min_factor " << st.min_factor;
  msg << "; " << out.steps.size() << " converged step(s) are saved" << saved_in
      << "; allow more steps (-load_steps), or a larger -arclength_max";
  out.message = msg.str();
  out.converged = false;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

std::unique_ptr<Analysis> make_arclength() {
  return std::make_unique<ArcLengthAnalysis>();
}

} // namespace thinshell
