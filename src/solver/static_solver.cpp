#include "thinshell/solver/static_solver.hpp"

#include "thinshell/solver/interrupt.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <sstream>

namespace thinshell {

StaticSolver::~StaticSolver() {
  SNESDestroy(&snes_);
  VecDestroy(&u_);
  VecDestroy(&u_last_);
  VecDestroy(&r_);
}

PetscErrorCode StaticSolver::form_function(SNES, Vec u, Vec F, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  PetscFunctionBeginUser;
  try {
    PetscCall(s->assembler_->residual(u, s->lambda_, F));
  } catch (const std::bad_alloc &) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "out of memory in the residual");
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::form_jacobian(SNES, Vec u, Mat J, Mat P, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  PetscFunctionBeginUser;
  try {
    PetscCall(s->assembler_->jacobian(u, s->lambda_, P));
  } catch (const std::bad_alloc &) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "out of memory in the Jacobian");
  }
  if (J != P) {
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::form_objective(SNES, Vec u, PetscReal *E, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  double e;
  PetscFunctionBeginUser;
  PetscCall(s->assembler_->energy(u, s->lambda_, &e));
  *E = e;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The default stopping test, and a signal (SIGINT, SIGTERM) abandons the step. The check is
// collective, so that every rank stops at the same iteration.
PetscErrorCode StaticSolver::converged_test(SNES snes, PetscInt it, PetscReal xnorm,
                                            PetscReal gnorm, PetscReal f,
                                            SNESConvergedReason *reason, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  int sig = 0;
  PetscFunctionBeginUser;
  PetscCall(SNESConvergedDefault(snes, it, xnorm, gnorm, f, reason, nullptr));
  // NaN or Inf in the residual: a failed step (cut back), whatever the test says.
  if (!std::isfinite(static_cast<double>(f)) && *reason >= 0) *reason = SNES_DIVERGED_FNORM_NAN;
  PetscCall(interrupt_requested(PetscObjectComm(reinterpret_cast<PetscObject>(snes)), &sig));
  if (sig && *reason <= 0) {
    s->abandoned_ = true;
    *reason = SNES_DIVERGED_FUNCTION_COUNT; // any divergence: the step is not written
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Backtracking on the total potential energy (Armijo, quadratic interpolation), for loads with a
// potential. Close to the solution the energy decrease of a Newton step (about |F|^2) falls below
// the round-off of the energy itself; there the step is judged by the residual norm instead, so
// that Newton's last, quadratic steps are not refused (PETSc's bt then reports a failed line
// search at |F| ~ 1e-8 on large-rotation cases).
PetscErrorCode StaticSolver::energy_line_search(SNESLineSearch ls, void *ctx) {
  auto *s = static_cast<StaticSolver *>(ctx);
  SNES snes;
  Vec X, F, Y, W, G;
  PetscReal fnorm, gnorm = 0;
  PetscScalar FY;
  PetscFunctionBeginUser;
  PetscCall(SNESLineSearchGetSNES(ls, &snes));
  PetscCall(SNESLineSearchGetVecs(ls, &X, &F, &Y, &W, &G));
  PetscCall(SNESLineSearchGetNorms(ls, nullptr, &fnorm, nullptr));
  double E0, E1;
  PetscCall(s->assembler_->energy(X, s->lambda_, &E0));
  PetscCall(VecDot(F, Y, &FY));
  const double slope = -PetscRealPart(FY); // dE/dt along X - t Y at t = 0
  const double eps = PETSC_MACHINE_EPSILON;
  double t = 1.0;
  bool accepted = false, have_g = false;
  for (int it = 0; it < 30 && !accepted; ++it) {
    PetscCall(VecWAXPY(W, -t, Y, X));
    PetscCall(s->assembler_->energy(W, s->lambda_, &E1));
    if (std::isfinite(E1)) {
      const double noise = 1e3 * eps * std::max(std::abs(E0), std::abs(E1));
      if (E1 <= E0 + 1e-4 * t * std::min(slope, 0.0) && E1 - E0 < -noise) {
        accepted = true;
      } else if (std::abs(E1 - E0) <= noise) {
        // The energy cannot tell: accept if the residual drops.
        PetscCall(SNESComputeFunction(snes, W, G));
        PetscCall(VecNorm(G, NORM_2, &gnorm));
        have_g = true;
        accepted = std::isfinite(gnorm) && gnorm < fnorm;
      }
    }
    if (accepted) break;
    // Quadratic model E(t) = E0 + slope t + c t^2 through E1, clamped to [0.1 t, 0.5 t].
    double tn = 0.5 * t;
    if (std::isfinite(E1) && slope < 0) {
      const double denom = 2.0 * (E1 - E0 - slope * t);
      if (denom > 0) tn = std::min(0.5 * t, std::max(0.1 * t, -slope * t * t / denom));
    }
    t = tn;
    have_g = false;
    if (t < 1e-10) break;
  }
  if (!accepted) {
    PetscCall(SNESLineSearchSetReason(ls, SNES_LINESEARCH_FAILED_REDUCT));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(VecCopy(W, X));
  if (have_g)
    PetscCall(VecCopy(G, F));
  else
    PetscCall(SNESComputeFunction(snes, X, F));
  PetscCall(SNESLineSearchSetLambda(ls, t));
  PetscCall(SNESLineSearchComputeNorms(ls));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::setup(const Case &c, Model &model, Assembler &assembler) {
  KSP ksp;
  PC pc;
  SNESLineSearch ls;
  PetscFunctionBeginUser;
  case_ = &c;
  model_ = &model;
  assembler_ = &assembler;
  MPI_Comm comm = model.mesh().comm;
  PetscCall(assembler.create_vector(&u_));
  PetscCall(assembler.create_vector(&r_));
  PetscCall(SNESCreate(comm, &snes_));
  PetscCall(SNESSetType(snes_, c.model.linear ? SNESKSPONLY : SNESNEWTONLS));
  PetscCall(SNESSetFunction(snes_, r_, form_function, this));
  PetscCall(SNESSetJacobian(snes_, assembler.matrix(), assembler.matrix(), form_jacobian, this));
  if (model.conservative()) PetscCall(SNESSetObjective(snes_, form_objective, this));
  // Defaults. The residual's round-off floor on thin plates is set by the membrane forces
  // (about eps E t |grad u|); rtol 1e-9 sits above it down to t/a = 1e-5, and stol ends the
  // iteration once Newton's update is negligible against the displacement.
  PetscCall(SNESSetTolerances(snes_, 1e-50, 1e-9, 1e-10, 50, 10000));
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscCall(SNESSetFromOptions(snes_));
  // With a potential, backtracking on the energy; the residual norm is a poor merit function on
  // thin shells (membrane forces dwarf bending forces), so without one take full Newton steps
  // and rely on load-step cutbacks. Set after SNESSetFromOptions (which installs its own
  // default), unless the user chose one with -snes_linesearch_type.
  PetscBool user_ls;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, "-snes_linesearch_type", &user_ls));
  PetscCall(SNESGetLineSearch(snes_, &ls));
  if (!user_ls && model.conservative()) {
    PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHSHELL));
    PetscCall(SNESLineSearchShellSetUserFunc(ls, energy_line_search, this));
  } else if (!user_ls) {
    PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHBASIC));
  }
  PetscCall(SNESSetConvergenceTest(snes_, converged_test, this, nullptr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {

/// MemAvailable of /proc/meminfo in bytes, or a negative number when it cannot be read.
double mem_available() {
  std::FILE *f = std::fopen("/proc/meminfo", "r");
  if (!f) return -1;
  char line[256];
  double kb = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "MemAvailable: %lf kB", &kb) == 1) break;
  std::fclose(f);
  return kb < 0 ? -1 : 1024.0 * kb;
}

} // namespace

PetscErrorCode StaticSolver::check_memory(MemoryEstimate *est_out) {
  MPI_Comm comm = model_->mesh().comm;
  KSP ksp;
  PC pc;
  PCType pctype;
  MatInfo info;
  PetscMPIInt size, node_size, node_rank;
  MPI_Comm node;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCGetType(pc, &pctype));
  PetscCall(MatGetInfo(assembler_->matrix(), MAT_GLOBAL_SUM, &info));
  MemoryEstimate est;
  est.matrix_nonzeros = info.nz_allocated;
  est.direct = pctype && (std::strcmp(pctype, PCLU) == 0 || std::strcmp(pctype, PCCHOLESKY) == 0);
  const double n = std::max(2.0, static_cast<double>(assembler_->global_dofs()));
  // Per rank: about 60 MB for PETSc, MPI and the solver libraries. Direct: the factor and its
  // work space, fitted to MUMPS LU peak RSS (640 n ln n bytes: 0.79 GB at 1e5 unknowns, 8.9 GB
  // at 1e6), 17 % more in total on several ranks. Iterative: the matrix, a preconditioner of
  // about three times its size and a few dozen vectors.
  const double base = 60e6;
  double total = size * base;
  if (est.direct)
    total += 640.0 * n * std::log(n) * (size > 1 ? 1.17 : 1.0);
  else
    total += 4 * 12.0 * est.matrix_nonzeros + 40 * 8.0 * n;
  // Ranks on one machine share its memory.
  PetscCallMPI(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node));
  PetscCallMPI(MPI_Comm_size(node, &node_size));
  PetscCallMPI(MPI_Comm_rank(node, &node_rank));
  const double need = total / size * node_size;
  double limit = case_->run.memory_limit > 0 ? case_->run.memory_limit * 1e9 : -1;
  if (limit < 0 && node_rank == 0) limit = mem_available();
  PetscCallMPI(MPI_Bcast(&limit, 1, MPI_DOUBLE, 0, node));
  PetscCallMPI(MPI_Comm_free(&node));
  // The machine with the least room decides.
  struct {
    double ratio;
    int rank;
  } mine{limit > 0 ? need / limit : 0.0, 0}, worst{0, 0};
  PetscCallMPI(MPI_Comm_rank(comm, &mine.rank));
  PetscCallMPI(MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm));
  double pair[2] = {need, limit};
  PetscCallMPI(MPI_Bcast(pair, 2, MPI_DOUBLE, worst.rank, comm));
  est.needed = pair[0];
  est.limit = pair[1];
  if (est_out) *est_out = est;
  PetscCheck(est.limit <= 0 || est.needed <= est.limit, comm, PETSC_ERR_USER_INPUT,
             "not enough memory: the run would need about %.3g GB on one machine (%" PetscInt_FMT
             " unknowns, %.3g matrix nonzeros%s) but %.3g GB %s; try a coarser mesh (a larger "
             "-mesh_size), more ranks on more machines, or an iterative solver, which needs far "
             "less memory (-ksp_type cg -pc_type hypre)",
             est.needed / 1e9, assembler_->global_dofs(), est.matrix_nonzeros,
             est.direct ? ", and the direct solver's LU factor" : "", est.limit / 1e9,
             case_->run.memory_limit > 0 ? "is the limit (-memory_limit)"
                                         : "are available there (MemAvailable in /proc/meminfo; "
                                           "-memory_limit GB overrides it)");
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::record_step(double lambda, int iterations, bool converged,
                                         StepRecord &rec) {
  PetscFunctionBeginUser;
  rec = StepRecord();
  rec.load_factor = lambda;
  rec.newton_iterations = iterations;
  rec.converged = converged;
  double e;
  PetscCall(assembler_->energy(u_, lambda, &e));
  rec.energy = model_->conservative() ? e : std::nan("");
  std::vector<double> local;
  PetscCall(assembler_->local_values(u_, lambda, local));
  for (const auto &p : case_->output.probes) {
    ProbeResult pr{p.name, p.point, {0, 0, 0}};
    double dist;
    PetscCall(probe_displacement(model_->mesh(), local.data(), p.point, pr.displacement, &dist));
    pr.distance = dist;
    rec.probes.push_back(pr);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StaticSolver::take_over(const RestartReader &restart, ResultWriter *writer,
                                       SolveOutcome &out) {
  MPI_Comm comm = model_->mesh().comm;
  PetscFunctionBeginUser;
  // Replaying every saved step through accept() rebuilds the model's state (the unwrapped end
  // rotations of moment loads) exactly as the earlier run had it.
  const auto &saved = restart.steps();
  for (std::size_t k = 0; k < saved.size(); ++k) {
    const SavedStep &st = saved[k];
    PetscCall(restart.read_step(static_cast<int>(k), u_));
    std::vector<double> local;
    PetscCall(assembler_->local_values(u_, st.load_factor, local));
    model_->accept(local.data());
    StepRecord rec;
    PetscCall(record_step(st.load_factor, st.newton_iterations, true, rec));
    if (std::isfinite(st.energy) || !model_->conservative()) rec.energy = st.energy;
    rec.increment = st.increment;
    out.steps.push_back(rec);
    if (writer) PetscCall(writer->write_step(rec, u_));
  }
  // The secant predictor's previous state, as the interrupted run had it (the rest state before
  // the first step).
  if (saved.size() >= 2) {
    PetscCall(restart.read_step(static_cast<int>(saved.size()) - 2, u_last_));
    lambda_last_ = saved[saved.size() - 2].load_factor;
    PetscCall(restart.read_step(static_cast<int>(saved.size()) - 1, u_));
  } else {
    PetscCall(VecZeroEntries(u_last_));
    lambda_last_ = 0.0;
  }
  out.restarted_steps = static_cast<int>(saved.size());
  PetscCall(PetscPrintf(comm, "restart from %s: %d converged step(s), load factor %.10g\n",
                        restart.dir().c_str(), out.restarted_steps, saved.back().load_factor));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode
StaticSolver::solve(ResultWriter *writer, SolveOutcome &out, const RestartReader *restart,
                    const std::function<PetscErrorCode(const SolveOutcome &)> &on_step) {
  MPI_Comm comm = model_->mesh().comm;
  Vec u_prev;
  PetscFunctionBeginUser;
  out = SolveOutcome();
  PetscCall(VecDuplicate(u_, &u_prev));
  if (!u_last_) PetscCall(VecDuplicate(u_, &u_last_));
  PetscCall(VecZeroEntries(u_last_));
  lambda_last_ = -1;
  const int nsteps = case_->steps.steps;
  double done = 0.0;
  bool first_solve = true;
  // After a restart inside a load step that was cut back, go on with the cut-back increment,
  // as the interrupted run would have.
  double resume_inc = 0;
  if (restart) {
    PetscCall(take_over(*restart, writer, out));
    done = restart->steps().back().load_factor;
    const double d = restart->steps().back().increment, pos = done * nsteps;
    if (std::isfinite(d) && d > 0 && std::abs(pos - std::round(pos)) > 1e-9) resume_inc = d;
  }
  const std::string saved_in = writer ? " in " + writer->dir() : std::string();
  auto stop_if_interrupted = [&](bool *stopped) -> PetscErrorCode {
    int sig = 0;
    PetscFunctionBeginUser;
    *stopped = false;
    PetscCall(interrupt_requested(comm, &sig));
    if (!sig) PetscFunctionReturn(PETSC_SUCCESS);
    std::ostringstream msg;
    msg << "interrupted by " << signal_name(sig) << " at load factor " << done << "; "
        << out.steps.size() << " converged step(s) are saved" << saved_in
        << "; continue with -restart " << (writer ? writer->dir() : std::string("DIR"))
        << " -output NEW_DIR";
    out.message = msg.str();
    out.interrupted = sig;
    out.converged = false;
    *stopped = true;
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  bool stopped = false;
  PetscCall(stop_if_interrupted(&stopped));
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
      lambda_ = lam;
      abandoned_ = false;
      PetscCall(VecCopy(u_, u_prev));
      // Secant predictor: extrapolate the last two converged states to lam. Along a smooth load
      // path (large rotations) this lands much closer than the last state, whose Newton step
      // overshoots into the stiff membrane directions.
      if (case_->steps.secant_predictor && lambda_last_ >= 0 && from > lambda_last_ + 1e-14) {
        const double s = (lam - from) / (from - lambda_last_);
        PetscCall(VecAXPBYPCZ(u_, s, -s, 1.0, u_prev, u_last_));
      }
      PetscCall(assembler_->impose_constraints(u_, lam));
      const double t0 = MPI_Wtime();
      PetscCall(SNESSolve(snes_, nullptr, u_));
      out.solve_seconds += MPI_Wtime() - t0;
      // A misspelled PETSc option is an error, found once every option has been read.
      if (first_solve) PetscCall(check_unused_options(comm, true));
      first_solve = false;
      SNESConvergedReason reason;
      PetscInt its;
      PetscReal fnorm;
      PetscCall(SNESGetConvergedReason(snes_, &reason));
      PetscCall(SNESGetIterationNumber(snes_, &its));
      PetscCall(SNESGetFunctionNorm(snes_, &fnorm));
      bool ok = reason > 0 && std::isfinite(fnorm);
      StepRecord rec;
      if (ok) {
        std::vector<double> local;
        PetscCall(assembler_->local_values(u_, lam, local));
        model_->accept(local.data());
        PetscCall(record_step(lam, static_cast<int>(its), true, rec));
        rec.increment = lam - from;
        // A non-finite energy or probe value is a failed step too.
        ok = !model_->conservative() || std::isfinite(rec.energy);
        for (const auto &p : rec.probes)
          for (double v : p.displacement)
            ok = ok && std::isfinite(v);
        if (!ok) reason = SNES_DIVERGED_FNORM_NAN;
      }
      if (ok) {
        PetscCall(PetscPrintf(comm,
                              "step %d/%d  load factor %-10.6g  converged (%s) in %d Newton "
                              "iteration(s), |F| %.3e, energy %.10g\n",
                              k, nsteps, lam, SNESConvergedReasons[reason], static_cast<int>(its),
                              static_cast<double>(fnorm), rec.energy));
        out.steps.push_back(rec);
        if (writer) PetscCall(writer->write_step(rec, u_));
        if (on_step) PetscCall(on_step(out));
        PetscCall(VecCopy(u_prev, u_last_));
        lambda_last_ = from;
        done = lam;
        PetscCall(stop_if_interrupted(&stopped));
        if (stopped) break;
        continue;
      }
      PetscCall(VecCopy(u_prev, u_));
      if (abandoned_) {
        PetscCall(PetscPrintf(comm,
                              "step %d/%d  load factor %-10.6g  abandoned after %d Newton "
                              "iteration(s): a signal arrived\n",
                              k, nsteps, lam, static_cast<int>(its)));
        PetscCall(stop_if_interrupted(&stopped));
        break;
      }
      PetscCall(PetscPrintf(comm,
                            "step %d/%d  load factor %-10.6g  FAILED (%s) after %d Newton "
                            "iteration(s), |F| %.3e\n",
                            k, nsteps, lam, SNESConvergedReasons[reason], static_cast<int>(its),
                            static_cast<double>(fnorm)));
      if (cutbacks >= case_->steps.max_cutbacks) {
        std::ostringstream msg;
        msg << "Newton failed (" << SNESConvergedReasons[reason] << ") at load factor " << lam
            << " after " << cutbacks << " cutback(s) from load factor " << done << "; "
            << out.steps.size() << " converged step(s) are saved" << saved_in
            << "; try more load steps (-load_steps), more cutbacks (-load_max_cutbacks), another "
               "line search (-snes_linesearch_type l2 or cp) or more iterations (-snes_max_it)";
        out.message = msg.str();
        StepRecord failed;
        failed.load_factor = lam;
        failed.newton_iterations = static_cast<int>(its);
        failed.converged = false;
        failed.energy = std::nan("");
        out.steps.push_back(failed);
        out.converged = false;
        PetscCall(VecDestroy(&u_prev));
        PetscFunctionReturn(PETSC_SUCCESS);
      }
      ++cutbacks;
      inc *= 0.5;
      PetscCall(PetscPrintf(comm, "  cutback %d: load increment halved to %g\n", cutbacks, inc));
      PetscCall(stop_if_interrupted(&stopped));
      if (stopped) break;
    }
  }
  if (!stopped) out.converged = true;
  PetscCall(VecDestroy(&u_prev));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
