// Load control: -load_steps equal load steps, each solved by Newton from a secant predictor, a
// failed step cut back by halving its increment.
#include "thinshell/analysis/analysis.hpp"

#include <cmath>
#include <sstream>

namespace thinshell {

namespace {

class LoadControlAnalysis : public Analysis {
public:
  PetscErrorCode run(ResultWriter *writer, SolveOutcome &out, const RestartReader *restart,
                     const StepCallback &on_step) override;

private:
  const char *name() const override { return "load control"; }
  /// u_ = u + dlambda J(u, lambda)^-1 q(u, lambda), the tangent of the path at the converged
  /// state (u, lambda); u_ unchanged where that solve fails (Newton then starts from u).
  PetscErrorCode tangent_predictor(Vec u, double lambda, double dlambda);
};

PetscErrorCode LoadControlAnalysis::tangent_predictor(Vec u, double lambda, double dlambda) {
  Vec q, du;
  KSPConvergedReason kr;
  PetscFunctionBeginUser;
  PetscCall(VecDuplicate(u, &q));
  PetscCall(VecDuplicate(u, &du));
  PetscCall(factor_tangent(u, lambda));
  PetscCall(assembler_->load_vector(u, lambda, q));
  PetscCall(KSPSolve(ksp(), q, du));
  PetscCall(KSPGetConvergedReason(ksp(), &kr));
  if (kr > 0) PetscCall(VecWAXPY(u_, dlambda, du, u));
  PetscCall(VecDestroy(&q));
  PetscCall(VecDestroy(&du));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LoadControlAnalysis::run(ResultWriter *writer, SolveOutcome &out,
                                        const RestartReader *restart, const StepCallback &on_step) {
  MPI_Comm comm = model_->mesh().comm;
  Vec u_prev, u_last;
  // The solve time is the run's wall time (Newton with its assemblies and factorizations, the
  // predictors, the stability checks, recording and writing each step): summary.json's solve_s,
  // which holds the assembly time; the summary rewritten after each step has it so far.
  const double t_start = MPI_Wtime();
  const StepCallback timed = [&out, &on_step, t_start](const SolveOutcome &o) -> PetscErrorCode {
    out.solve_seconds = MPI_Wtime() - t_start;
    return on_step ? on_step(o) : PETSC_SUCCESS;
  };
  PetscFunctionBeginUser;
  out = SolveOutcome();
  load_rate_.clear();
  PetscCall(VecDuplicate(u_, &u_prev));
  PetscCall(VecDuplicate(u_, &u_last));
  PetscCall(VecZeroEntries(u_));
  PetscCall(VecZeroEntries(u_last));
  double lambda_last = -1; // load factor of u_last, the converged state before the current one
  const int nsteps = case_->steps.steps;
  double done = 0.0;
  // After a restart inside a load step that was cut back, go on with the cut-back increment,
  // as the interrupted run would have.
  double resume_inc = 0;
  if (restart) {
    PetscCall(take_over(*restart, writer, out));
    const auto &saved = restart->steps();
    done = saved.back().load_factor;
    const double d = saved.back().increment, pos = done * nsteps;
    if (std::isfinite(d) && d > 0 && std::abs(pos - std::round(pos)) > 1e-9) resume_inc = d;
    // The secant predictor's previous state, as the interrupted run had it.
    if (saved.size() >= 2) {
      PetscCall(restart->read_step(static_cast<int>(saved.size()) - 2, u_last));
      lambda_last = saved[saved.size() - 2].load_factor;
    } else {
      lambda_last = 0.0;
    }
    PetscCall(restart->read_step(static_cast<int>(saved.size()) - 1, u_));
  }
  const std::string saved_in = writer ? " in " + writer->dir() : std::string();
  const bool thermal_start = model_->sections().thermal() && !case_->model.linear;
  bool stopped = false;
  PetscCall(check_interrupt(done, writer, out, &stopped));
  for (int k = 1; k <= nsteps && !stopped; ++k) {
    const double target = static_cast<double>(k) / nsteps;
    if (target <= done + 1e-14) continue; // reached before the restart
    double inc = target - done;
    int cutbacks = 0;
    if (resume_inc > 0 && resume_inc < inc) {
      inc = resume_inc;
      cutbacks = static_cast<int>(std::lround(std::log2(1.0 / (nsteps * inc))));
    }
    resume_inc = 0;
    while (done < target - 1e-14) {
      const double lam = std::min(target, done + inc), from = done;
      PetscCall(VecCopy(u_, u_prev));
      // The residual the step starts from, before the predictor: the reference of its tests.
      double f_ref;
      PetscCall(newton_.residual_norm(u_prev, lam, &f_ref));
      // Secant predictor: extrapolate the last two converged states to lam. Along a smooth load
      // path (large rotations) this lands much closer than the last state, whose Newton step
      // overshoots into the stiff membrane directions.
      if (case_->steps.secant_predictor && lambda_last >= 0 && from > lambda_last + 1e-14) {
        const double s = (lam - from) / (from - lambda_last);
        PetscCall(VecAXPBYPCZ(u_, s, -s, 1.0, u_prev, u_last));
      } else if (case_->steps.secant_predictor && thermal_start) {
        // No secant yet, and a temperature: the thermal prestress grows with the load factor,
        // so at the new load the start state is a heated shell not yet expanded, whose tangent
        // (compressed by the whole prestress) sends Newton's first step far off the path (a
        // free bimetal strip: 21 iterations for a fifth of its curl, and no convergence for
        // all of it in one step). The tangent at the start load has no such error: step along
        // it, du/dlambda = J^-1 q.
        PetscCall(tangent_predictor(u_prev, from, lam - from));
      }
      PetscCall(assembler_->impose_constraints(u_, lam));
      NewtonResult nr;
      PetscCall(newton_.solve(u_, lam, f_ref, nr));
      bool ok = nr.converged;
      StepRecord rec;
      if (ok) {
        // Every step's first solve sets the preconditioner up afresh: the last one's is freed
        // before the step is recorded (the recovery's memory then does not add to it).
        PetscCall(newton_.linear_solver().release_setup(ksp()));
        std::vector<double> local;
        PetscCall(assembler_->local_values(u_, lam, local));
        model_->accept(local.data());
        PetscCall(record_step(u_, lam, nr, rec));
        rec.increment = lam - from;
        // A non-finite energy or probe value is a failed step too.
        ok = !model_->conservative() || std::isfinite(rec.energy);
        for (const auto &p : rec.probes)
          for (double v : p.displacement)
            ok = ok && std::isfinite(v);
        if (!ok) nr.reason_text = "DIVERGED_FNORM_NAN";
      }
      if (ok) {
        // The inertia of the last factorization (the tangent at the last Newton iterate,
        // within the tolerance of the converged state); a step that needed no iteration has
        // none of its own.
        PetscCall(stability(u_, lam, nr.iterations == 0, rec));
        std::string stab;
        if (rec.negative_eigenvalues >= 0)
          stab = ", negative eigenvalues " + std::to_string(rec.negative_eigenvalues);
        PetscCall(PetscPrintf(comm,
                              "step %d/%d  load factor %-10.6g  converged (%s) in %d Newton "
                              "iteration(s), |F| %.3e, %s%s\n",
                              k, nsteps, lam, nr.reason_text.c_str(), nr.iterations,
                              nr.residual_norm, energy_text(rec.energy).c_str(), stab.c_str()));
        PetscCall(save_step(rec, u_, writer, out, timed));
        PetscCall(VecCopy(u_prev, u_last));
        lambda_last = from;
        done = lam;
        PetscCall(check_interrupt(done, writer, out, &stopped));
        if (stopped) break;
        continue;
      }
      PetscCall(VecCopy(u_prev, u_));
      if (nr.abandoned) {
        PetscCall(PetscPrintf(comm,
                              "step %d/%d  load factor %-10.6g  abandoned after %d Newton "
                              "iteration(s): a signal arrived\n",
                              k, nsteps, lam, nr.iterations));
        PetscCall(check_interrupt(done, writer, out, &stopped));
        break;
      }
      PetscCall(PetscPrintf(comm,
                            "step %d/%d  load factor %-10.6g  FAILED (%s) after %d Newton "
                            "iteration(s), |F| %.3e\n",
                            k, nsteps, lam, nr.reason_text.c_str(), nr.iterations,
                            nr.residual_norm));
      // A linear model's failed linear solve fails the same at any load: no cutback.
      if (cutbacks >= case_->steps.max_cutbacks || nr.linear_solve_failed ||
          nr.linear_residual_floor) {
        std::ostringstream msg;
        if (nr.linear_residual_floor) {
          // A singular stiffness (a mechanism) leaves a residual of the order of the load's part
          // along the free motion; round-off in an ill-conditioned one a small fraction of it
          // (the pinched hemisphere at t/R = 1e-5: 2e-4).
          const double rel = nr.residual_norm / nr.reference;
          const bool singular = rel >= 1e-2;
          msg << "the linear solver (" << newton_.linear_solver().description() << ") met its "
              << "own test (" << nr.linear_reason << " after " << nr.linear_iterations
              << " iteration(s)) at load factor " << lam << ", but the residual recomputed from "
              << "its solution, |F0 + J du| = " << nr.residual_norm << " (" << rel
              << " |F0|), is above the stopping test, sqrt(-snes_rtol) |F0| = "
              << std::sqrt(newton_.rtol()) * nr.reference << ": ";
          if (singular)
            msg << "the stiffness is singular: a mechanism, a rigid-body motion that no support "
                   "holds (check the supports, -bc_*); ";
          else
            msg << "round-off in a stiffness too ill-conditioned for double precision (a very "
                   "thin shell: its membrane stiffness is (h/t)^2 times its bending stiffness), "
                   "or a nearly free motion (check the supports, -bc_*); ";
          msg << "the model is linear, so a smaller load would not help; " << out.steps.size()
              << " converged step(s) are saved" << saved_in;
          if (!singular)
            msg << "; try a thicker shell, or accept this equilibrium to |F|/|F0| = " << rel
                << " with -snes_rtol " << 1.01 * rel * rel << " (now " << newton_.rtol() << ")";
        } else if (nr.linear_solve_failed) {
          msg << "the linear solver (" << newton_.linear_solver().description()
              << ") did not converge (" << nr.reason_text << " after " << nr.linear_iterations
              << " iteration(s)) at load factor " << lam << "; the model is linear, so a smaller "
              << "load would not help; " << out.steps.size() << " converged step(s) are saved"
              << saved_in;
          if (newton_.linear_solver().factorization() &&
              nr.reason_text.find("PC_FAILED") != std::string::npos)
            msg << "; a factorization that fails on a linear model has met a singular "
                   "stiffness: a mechanism, the shell not held against some rigid-body motion "
                   "(check the supports, -bc_*)";
          else if (newton_.linear_solver().factorization())
            msg << "; the iterations on the factorization did not converge: the stiffness is "
                   "singular (a mechanism: check the supports, -bc_*) or too ill-conditioned for "
                   "double precision (a very thin shell)";
          else
            msg << "; try -solver direct (MUMPS, while it fits in memory), -solver bddc on more "
                   "ranks, or more Krylov iterations (-ksp_max_it)";
        } else {
          msg << "Newton failed (" << nr.reason_text << ") at load factor " << lam << " after "
              << cutbacks << " cutback(s) from load factor " << done << "; " << out.steps.size()
              << " converged step(s) are saved" << saved_in
              << "; try more load steps (-load_steps), more cutbacks (-load_max_cutbacks), "
                 "another line search (-snes_linesearch_type l2 or cp) or more iterations "
                 "(-snes_max_it); if the load has reached a limit point (the structure snaps "
                 "through), follow the path past it with -load_control arclength";
        }
        out.message = msg.str();
        StepRecord failed;
        failed.load_factor = lam;
        failed.newton_iterations = nr.iterations;
        failed.converged = false;
        failed.energy = std::nan("");
        failed.residual_norm = nr.residual_norm;
        out.steps.push_back(failed);
        out.converged = false;
        out.solve_seconds = MPI_Wtime() - t_start;
        PetscCall(VecDestroy(&u_prev));
        PetscCall(VecDestroy(&u_last));
        PetscFunctionReturn(PETSC_SUCCESS);
      }
      ++cutbacks;
      inc *= 0.5;
      PetscCall(PetscPrintf(comm, "  cutback %d: load increment halved to %g\n", cutbacks, inc));
      PetscCall(check_interrupt(done, writer, out, &stopped));
      if (stopped) break;
    }
  }
  if (!stopped) out.converged = true;
  out.solve_seconds = MPI_Wtime() - t_start;
  PetscCall(VecDestroy(&u_prev));
  PetscCall(VecDestroy(&u_last));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

std::unique_ptr<Analysis> make_load_control() {
  return std::make_unique<LoadControlAnalysis>();
}

} // namespace thinshell
