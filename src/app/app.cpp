#include "thinshell/app/app.hpp"

#include "exit_check.hpp"
#include "thinshell/app/accuracy.hpp"
#include "thinshell/app/run.hpp"

#include "thinshell/analysis/advice.hpp"
#include "thinshell/analysis/analysis.hpp"
#include "thinshell/case/case.hpp"
#include "thinshell/io/json.hpp"
#include "thinshell/io/output.hpp"
#include "thinshell/mesh/local_mesh.hpp"
#include "thinshell/model/bending.hpp"
#include "thinshell/solver/interrupt.hpp"
#include "thinshell/solver/memory.hpp"
#include "thinshell/solver/newton.hpp"

#include <slepcsys.h>

#include <petscviewer.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

namespace thinshell {

namespace {

// The text -help prints above the options; the numbers are the defaults' own constants.
std::string help_text() {
  std::ostringstream h;
  h << "thinshell: statics of thin elastic plates and shells (Kirchhoff-Love) on PETSc.\n"
       "Usage: mpiexec -n N thinshell CASE.yaml [options]\n"
       "The case file is a YAML file of PETSc options (nested keys join with '_'); options on the\n"
       "command line override it. Every thinshell option is listed below with its default.\n"
       "Solver defaults (each a PETSc option that the command line or the case overrides):\n"
       "  -snes_type newtonls, line search on the energy (basic for loads without a potential)\n"
    << "  -snes_rtol " << Newton::kRtol << " -snes_stol " << Newton::kStol << " -snes_max_it "
    << Newton::kMaxIt << "\n"
    << "  the linear solver chosen by -solver (auto: MUMPS Cholesky, or LU where the Jacobian is\n"
       "  unsymmetric, reused under GMRES across Newton iterations while it fits the memory;\n"
       "  CG with BoomerAMG beyond); -ksp_type or -pc_type take over from it\n"
       "Model advice: before and after the solve, 'thinshell: warning: <why>; <what instead>' "
       "where\n"
       "the case needs what the bending model or -model_linear lacks (also in summary.json).\n";
  // Named materials and sections are found among the options given, so they are not listed
  // below unless given.
  auto keys = [&h](const char *prefix, const auto &list) {
    bool first = true;
    for (const char *k : list) {
      h << (first ? "" : ", ") << prefix << k;
      first = false;
    }
  };
  h << "Materials and sections (docs/guide/sections.md), listed below only when given:\n  ";
  keys("-material_NAME_", NamedMaterial::kIsotropicKeys);
  h << " (an isotropic material), or\n  ";
  keys("_", NamedMaterial::kOrthotropicKeys);
  h << "\n  (an orthotropic ply, in its axes); -section_GROUP_thickness and _material (a\n"
       "  homogeneous section), or _plies, _ply_thickness, _ply_angle (a laminate, bottom to top,\n"
       "  angles in degrees), and _orientation x,y,z, _temperature, _temperature_gradient, for\n"
       "  a physical surface GROUP; -material_E, _nu, _thickness, _alpha make the section of\n"
       "  every triangle no section names.\n";
  return h.str();
}

// User input and file-write errors print one line from rank 0; anything else gets PETSc's
// traceback.
PetscErrorCode error_handler(MPI_Comm comm, int line, const char *fun, const char *file,
                             PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx) {
  if (n == PETSC_ERR_MEM && p == PETSC_ERROR_INITIAL) {
    // Any rank may run out; the others may be waiting in a collective: run() aborts the job.
    PetscMPIInt rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    std::fprintf(stderr,
                 "thinshell: error: out of memory on rank %d (%s); try a coarser mesh, more ranks "
                 "on more machines, or the iterative solver (-solver iterative)\n",
                 rank, mess);
    std::fflush(stderr);
    return n;
  }
  if (n == PETSC_ERR_MEM) return n;
  // User input errors, files that cannot be written (a full disk, a folder gone: the message
  // names the file and the reason), and a solve that failed (the message says which).
  if (n == PETSC_ERR_USER_INPUT || n == PETSC_ERR_FILE_WRITE || n == PETSC_ERR_NOT_CONVERGED) {
    if (p == PETSC_ERROR_INITIAL) {
      PetscMPIInt rank = 0;
      if (comm != MPI_COMM_NULL) MPI_Comm_rank(comm, &rank);
      if (rank == 0) std::fprintf(stderr, "thinshell: error: %s\n", mess);
      std::fflush(stderr);
    }
    return n;
  }
  return PetscTraceBackErrorHandler(comm, line, fun, file, n, p, mess, ctx);
}

/// Print `format` (with this rank's number for its %d) and abort the whole job with `code`: for an
/// error on some ranks only, while the others may be in a collective.
void abort_job(const char *format, int code) {
  PetscMPIInt rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::fprintf(stderr, format, rank);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
}

bool is_case_file(const char *arg) {
  if (!arg || arg[0] == '-') return false;
  const std::size_t n = std::strlen(arg);
  return (n > 5 && std::strcmp(arg + n - 5, ".yaml") == 0) ||
         (n > 4 && std::strcmp(arg + n - 4, ".yml") == 0);
}

} // namespace

bool probe_quantity(const Reference &r, const ProbeResult &p, double &v) {
  if (r.displacement()) {
    v = p.displacement[r.component];
    return true;
  }
  for (const auto &c : p.cells)
    if (c.first == r.field && r.component < static_cast<int>(c.second.size())) {
      v = c.second[r.component];
      return true;
    }
  return false;
}

namespace {

PetscErrorCode report_reference(const Case &c, const SolveOutcome &out, bool print,
                                SummaryInfo &info) {
  PetscFunctionBeginUser;
  if (!c.reference.active() || !out.converged || out.steps.empty() || !out.steps.back().converged)
    PetscFunctionReturn(PETSC_SUCCESS);
  for (const auto &p : out.steps.back().probes) {
    if (p.name != c.reference.probe) continue;
    double v;
    if (!probe_quantity(c.reference, p, v)) continue;
    if (!c.reference.changed_by.empty()) {
      // The case file's value is for the case as written, not for the changed one.
      if (print)
        PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                              "probe %s: %s = %.8g; not compared with the case file's reference "
                              "%.8g: it is for the case as written, which %s changes (give "
                              "-reference_value for the changed case)\n",
                              p.name.c_str(), c.reference.quantity_name().c_str(), v,
                              c.reference.value, c.reference.changed_by.c_str()));
      continue;
    }
    // One sign convention everywhere: (computed - reference) / |reference|.
    const double err = (v - c.reference.value) / std::abs(c.reference.value);
    if (print)
      PetscCall(PetscPrintf(
          PETSC_COMM_WORLD, "probe %s: %s = %.8g, reference %.8g%s%s%s, relative error %+.3e\n",
          p.name.c_str(), c.reference.quantity_name().c_str(), v, c.reference.value,
          c.reference.source.empty() ? "" : " (", c.reference.source.c_str(),
          c.reference.source.empty() ? "" : ")", err));
    info.extra.emplace_back("reference_value", c.reference.value);
    info.extra.emplace_back("reference_computed", v);
    info.extra.emplace_back("reference_relative_error", err);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/// Peak resident memory (VmHWM of /proc/self/status) of the largest rank and of all ranks, GB.
std::pair<double, double> peak_rss_gb(MPI_Comm comm) {
  double kb = 0;
  if (std::FILE *f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f))
      if (std::sscanf(line, "VmHWM: %lf kB", &kb) == 1) break;
    std::fclose(f);
  }
  double mx = 0, sum = 0;
  MPI_Allreduce(&kb, &mx, 1, MPI_DOUBLE, MPI_MAX, comm);
  MPI_Allreduce(&kb, &sum, 1, MPI_DOUBLE, MPI_SUM, comm);
  return {mx * 1024 / 1e9, sum * 1024 / 1e9};
}

std::string memory_json(MPI_Comm comm) {
  const auto [largest, all] = peak_rss_gb(comm);
  return json::object({{"peak_rss_largest_rank_gb", json::number(largest)},
                       {"peak_rss_all_ranks_gb", json::number(all)}});
}

// A run started without a launcher (a singleton: `thinshell case.yaml`) need not pay Open MPI's
// network start-up: here MPI_Init took 0.28-0.40 s, most of it choosing the messaging layer (pml),
// the rest forking an orted; 0.02 s with ob1 and an isolated singleton (no orted). A launcher sets
// one of the variables below (Open MPI's mpiexec/mpirun: OMPI_COMM_WORLD_SIZE; PMIx, also srun
// --mpi=pmix: PMIX_RANK; PMI, MPICH's hydra or srun --mpi=pmi2: PMI_RANK, PMI_SIZE; any srun task:
// SLURM_STEP_ID); under it nothing is touched, so a cluster run keeps the transports its site
// chose. A variable the user set wins. Called before MPI_Init; summary.json's "mpi_startup" says
// what it set.
struct MpiStartup {
  bool singleton = false;
  std::vector<std::pair<std::string, std::string>> set; // (variable, JSON string value)
};
MpiStartup mpi_startup;

void prepare_singleton_mpi() {
#ifdef OPEN_MPI
  for (const char *launcher :
       {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "SLURM_STEP_ID"})
    if (std::getenv(launcher)) return;
  mpi_startup.singleton = true;
  const std::pair<const char *, const char *> settings[] = {
      {"OMPI_MCA_pml", "ob1"}, {"OMPI_MCA_ess_singleton_isolated", "1"}};
  for (const auto &[name, value] : settings)
    if (!std::getenv(name) && ::setenv(name, value, /*overwrite=*/0) == 0)
      mpi_startup.set.emplace_back(name, json::string(value));
#endif
}

std::string mpi_startup_json() {
  return json::object({{"singleton", json::boolean(mpi_startup.singleton)},
                       {"set", json::object(mpi_startup.set)}});
}

// summary.json's "sections": each section with triangles, its A, B, D in its material frame.
std::string sections_json(const SectionMap &map) {
  std::vector<std::pair<std::string, std::string>> out;
  auto mat = [](const kernels::Mat3 &M) {
    std::array<double, 9> a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        a[3 * i + j] = M(i, j);
    return json::mat3(a);
  };
  for (const SectionData &d : map.sections()) {
    if (d.triangles == 0 && d.group.empty()) continue;
    out.emplace_back(d.group.empty() ? "default" : d.group,
                     json::object({{"description", json::string(d.summary)},
                                   {"triangles", json::integer(d.triangles)},
                                   {"area", json::number(d.area)},
                                   {"thickness", json::number(d.thickness)},
                                   {"A", mat(d.stiffness.A)},
                                   {"B", mat(d.stiffness.B)},
                                   {"D", mat(d.stiffness.D)}}));
  }
  return json::object(out);
}

std::string events_json(const std::vector<StabilityEvent> &events) {
  std::vector<std::string> items;
  for (const auto &e : events)
    items.push_back(
        json::object({{"type", json::string(e.type)},
                      {"step", json::integer(e.step)},
                      {"load_factor", json::number(e.load_factor)},
                      {"negative_eigenvalues_before", json::integer(e.negative_before)},
                      {"negative_eigenvalues_after", json::integer(e.negative_after)}}));
  return json::array(items);
}

/// The restart folder must not be the output folder: opening the output starts it afresh.
PetscErrorCode check_restart_folder(MPI_Comm comm, const Case &c) {
  PetscFunctionBeginUser;
  std::error_code ec;
  const bool same = std::filesystem::equivalent(c.run.restart, c.output.dir, ec);
  PetscCheck(!same, comm, PETSC_ERR_USER_INPUT,
             "-restart %s is also the output folder (-output %s); write the continued run into "
             "another folder (it receives the earlier steps too)",
             c.run.restart.c_str(), c.output.dir.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode run_case(MPI_Comm comm, const std::string &case_file, int argc, char **argv,
                        int &status) {
  PetscFunctionBeginUser;
  PetscCall(insert_case_file(comm, case_file, argc, argv));
  Case c;
  PetscCall(read_case(comm, case_file, argc, argv, bending_model_choices(), c));
  PetscBool help = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(nullptr, &help));
  PetscBool version = PETSC_FALSE;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, "-version", &version));
  // PETSc printed the help or its version at initialization: nothing to run.
  if (help || version) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(check_unused_options(comm, false));
  PetscCheck(!c.mesh.file.empty(), comm, PETSC_ERR_USER_INPUT,
             "no mesh: give -mesh_file FILE (.msh or .geo), or mesh: {file: FILE} in the case "
             "file%s%s",
             case_file.empty() ? "" : " ", case_file.c_str());
  if (!c.mesh.convert.empty()) {
    // Only the conversion: read and check the mesh, write it for parallel input, stop.
    MeshReadOptions ropts;
    ropts.mesh_size = c.mesh.size;
    MeshFileSummary sum;
    PetscCall(convert_mesh(comm, c.mesh.file, ropts, c.mesh.convert, &sum));
    PetscCall(PetscPrintf(comm,
                          "thinshell: wrote the mesh file %s (%lld vertices, %lld triangles, "
                          "%lld edges) from %s; every rank reads its share of it with -mesh_file "
                          "%s\n",
                          c.mesh.convert.c_str(), sum.vertices, sum.triangles, sum.edges,
                          c.mesh.file.c_str(), c.mesh.convert.c_str()));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (c.accuracy.active()) {
    PetscCall(run_accuracy(comm, c, status));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  RunResult result;
  PetscCall(run_once(comm, c, RunRequest(), result));
  status = result.status;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

PetscErrorCode run_once(MPI_Comm comm, const Case &case_in, const RunRequest &request,
                        RunResult &result) {
  PetscFunctionBeginUser;
  const double t_start = MPI_Wtime();
  interrupt_at_once(true); // until the output folder is open: nothing to save
  result = RunResult();
  Case c = case_in;
  if (request.mesh_size >= 0) c.mesh.size = request.mesh_size;
  if (!request.output_dir.empty()) c.output.dir = request.output_dir;
  result.mesh_size = c.mesh.size;

  LocalMesh mesh;
  MeshReadOptions ropts;
  ropts.mesh_size = c.mesh.size;
  ropts.size_field = request.size_field;
  ropts.refine = request.refine;
  ropts.memory_bytes = c.run.memory_limit > 0 ? c.run.memory_limit * 1e9 : mem_available();
  const BendingModelInfo &bending = bending_model(c.model.bending);
  PetscCall(load_local_mesh(comm, c.mesh.file, ropts, c.mesh.partition, mesh, bending.flaps,
                            bending.edges));
  if (c.mesh.view) {
    PetscCall(view_mesh(mesh, PETSC_VIEWER_STDOUT_(comm)));
    PetscCall(check_unused_options(comm, true));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // -imperfection: the rest shape of the model is the mesh plus a buckling mode.
  PetscCall(apply_imperfection(c, mesh));
  Model model;
  PetscCall(model.setup(c, mesh));
  Assembler assembler;
  PetscCall(assembler.setup(model));
  std::unique_ptr<Analysis> analysis = make_analysis(c);
  // A misspelled option is an error, found once every option has been read (PETSc reads some,
  // e.g. -mat_mumps_*, only inside the first solve): the analysis calls this then.
  analysis->set_options_check([comm](bool stability_later) {
    return check_unused_options(comm, true, nullptr, stability_later);
  });
  PetscCall(analysis->setup(c, model, assembler));
  // Everything that can be checked before solving is, before the output folder is touched.
  PetscCall(check_probes(mesh, c.output.probes));
  result.unknowns = assembler.global_dofs();
  if (request.soft_memory) {
    PetscCall(estimate_memory(c, assembler, analysis->ksp(), &result.memory));
    if (result.memory.limit > 0 && result.memory.needed > result.memory.limit) {
      result.memory_exceeded = true;
      result.status = 1;
      PetscFunctionReturn(PETSC_SUCCESS);
    }
  } else {
    PetscCall(check_memory(c, assembler, analysis->ksp(), &result.memory));
  }
  RestartReader restart;
  if (!c.run.restart.empty()) {
    PetscCall(check_restart_folder(comm, c));
    PetscCall(restart.open(mesh, c.run.restart));
  }
  // prepare() is the analysis's own work before the output folder opens (buckling: the whole
  // eigensolve): solve time, not setup.
  const double t_prepare = MPI_Wtime();
  PetscCall(analysis->prepare());
  const double prepare_s = MPI_Wtime() - t_prepare;
  // PETSc reads some options only inside the first solve (-snes_test_jacobian, -mat_mumps_*,
  // -ksp_view, ...): the solver checks for unused options right after it.
  OutputEstimate output = estimate_output(c, mesh, model.field_layout());
  PetscCall(check_output_room(comm, c.output.dir, output));
  ResultWriter writer;
  writer.set_compression(c.output.compression);
  PetscCall(writer.open(mesh, c.output.dir));
  interrupt_at_once(false); // from here a signal ends the run through its summary
  // Model advice: where the scene needs what the chosen model lacks (printed, and in summary.json).
  Advice advice;
  PetscCall(advice.before_solve(comm, c, analysis->scene()));
  const double t_setup = MPI_Wtime() - t_start - prepare_s;

  auto summary = [&](const SolveOutcome &out, SummaryInfo &info) {
    info = SummaryInfo();
    info.case_name = c.name;
    info.ranks = mesh.size;
    info.vertices = mesh.global_vertices;
    info.triangles = mesh.global_triangles;
    info.hinges = mesh.global_hinges;
    info.unknowns = assembler.global_dofs();
    info.converged = out.converged;
    info.message = out.message;
    info.interrupted = out.interrupted != 0;
    info.restarted_from = c.run.restart;
    info.timing.setup_s = t_setup;
    info.timing.assembly_s = assembler.assembly_seconds();
    info.timing.solve_s = prepare_s + out.solve_seconds;
    info.timing.total_s = MPI_Wtime() - t_start;
    info.sections = analysis->summary_sections();
    info.sections.emplace_back("memory", memory_json(comm));
    info.sections.emplace_back("mpi_startup", mpi_startup_json());
    info.sections.emplace_back("output", output_estimate_json(output));
    info.sections.emplace_back("sections", sections_json(model.sections()));
    info.sections.emplace_back("events", events_json(out.events));
    info.sections.emplace_back("warnings", advice.json());
    for (const auto &sec : out.sections)
      info.sections.push_back(sec);
  };
  // summary.json is rewritten after every saved step (a killed run keeps it), then at the end.
  auto on_step = [&](const SolveOutcome &partial) -> PetscErrorCode {
    SummaryInfo info;
    PetscFunctionBeginUser;
    summary(partial, info);
    info.message = "running: " + std::to_string(partial.steps.size()) + " step(s) saved";
    PetscCall(writer.write_summary(info, partial.steps));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  SolveOutcome out;
  const PetscErrorCode run_error =
      analysis->run(&writer, out, c.run.restart.empty() ? nullptr : &restart, on_step);
  if (run_error == PETSC_ERR_FILE_WRITE && !writer.failure().empty()) {
    // A step converged but could not be saved (the error is printed): summary.json says so
    // where there is room to write it; otherwise the last one written stays. The steps saved
    // before are intact.
    SummaryInfo info;
    summary(out, info);
    info.converged = false;
    info.message = writer.failure();
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));
    (void)writer.write_summary(info, out.steps);
    PetscCall(PetscPopErrorHandler());
  }
  PetscCall(run_error);
  PetscCall(analysis->finish_output(&writer, out));
  PetscCall(advice.after_solve(c, assembler, analysis->solution(), out.steps));

  SummaryInfo info;
  summary(out, info);
  if (request.report && analysis->last_reactions())
    PetscCall(print_reactions(comm, *analysis->last_reactions()));
  PetscCall(report_reference(c, out, request.report, info));
  if (request.report && !out.steps.empty() && out.steps.back().converged &&
      std::isfinite(out.steps.back().error_estimate))
    PetscCall(PetscPrintf(comm, "error estimate (resultants, energy norm): %.4g, relative %.3e\n",
                          out.steps.back().error_estimate,
                          out.steps.back().error_estimate_relative));
  PetscCall(writer.write_summary(info, out.steps));
  if (request.report)
    PetscCall(PetscPrintf(comm,
                          "results in %s (solution.xdmf, summary.json); setup %.3f s, solve %.3f "
                          "s (assembly %.3f s), total %.3f s\n",
                          writer.dir().c_str(), info.timing.setup_s, info.timing.solve_s,
                          info.timing.assembly_s, info.timing.total_s));
  result.converged = out.converged && !out.interrupted;
  result.interrupted = out.interrupted;
  result.message = out.message;
  if (out.interrupted) {
    if (request.report) PetscCall(PetscPrintf(comm, "thinshell: %s\n", out.message.c_str()));
    result.status = 128 + out.interrupted; // as a shell reports a process killed by the signal
  } else if (!out.converged) {
    if (request.report) PetscCall(PetscPrintf(comm, "thinshell: error: %s\n", out.message.c_str()));
    result.status = 1;
  }
  for (auto it = out.steps.rbegin(); it != out.steps.rend(); ++it)
    if (it->converged) {
      result.probes = it->probes;
      break;
    }
  for (const auto &f : advice.findings())
    result.warnings.push_back(f.code);
  result.seconds = MPI_Wtime() - t_start;
  result.peak_rss_gb = peak_rss_gb(comm).first;
  result.summary = info;
  result.steps = out.steps;
  for (auto &s : result.steps)
    s.fields.reset();
  result.steps_written = writer.steps_written();
  result.triangles_total = mesh.global_triangles;
  for (auto it = out.steps.rbegin(); it != out.steps.rend(); ++it)
    if (it->converged) {
      result.error_estimate = it->error_estimate;
      result.error_estimate_relative = it->error_estimate_relative;
      break;
    }
  std::vector<double> eta = analysis->error_per_triangle();
  if (request.gather_estimate && request.goal && result.converged) {
    std::vector<double> dual;
    PetscCall(analysis->dual_error_per_triangle(request.goal->point, request.goal_component, dual));
    int ok = dual.size() == eta.size(), all = 0;
    PetscCallMPI(MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, comm));
    if (all)
      for (std::size_t t = 0; t < eta.size(); ++t)
        eta[t] = std::sqrt(eta[t] * dual[t]);
    result.goal_oriented = all != 0;
  }
  result.area = analysis->scene().area;
  result.flat = analysis->scene().flat;
  if (request.gather_estimate) PetscCall(gather_triangle_samples(mesh, eta, result.triangles));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int run(int argc, char **argv) {
  // The case file is the first argument that is not an option; PETSc sees the rest.
  std::string case_file;
  std::vector<char *> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && case_file.empty() && is_case_file(argv[i]) &&
        (i == 1 || argv[i - 1][0] != '-' || is_case_file(argv[i]))) {
      case_file = argv[i];
      continue;
    }
    args.push_back(argv[i]);
  }
  int pargc = static_cast<int>(args.size());
  args.push_back(nullptr);
  char **pargv = args.data();
  // SLEPc (buckling eigenproblems) initializes PETSc too.
  const std::string help = help_text();
  // Past a file size limit (ulimit -f) a write fails with EFBIG, reported like a full disk,
  // instead of the signal killing the run.
  std::signal(SIGXFSZ, SIG_IGN);
  prepare_singleton_mpi();
  if (SlepcInitialize(&pargc, &pargv, nullptr, help.c_str())) return 1;
  PetscPushErrorHandler(error_handler, nullptr);
  install_interrupt_handlers();
  MPI_Comm exit_comm; // for all_ranks_failed only
  MPI_Comm_dup(MPI_COMM_WORLD, &exit_comm);
  int status = 0;
  PetscErrorCode ierr;
  try {
    ierr = run_case(PETSC_COMM_WORLD, case_file, pargc, pargv, status);
  } catch (const std::bad_alloc &) {
    // Possibly on one rank only, with the others in a collective: abort the job.
    abort_job("thinshell: error: out of memory on rank %d (std::bad_alloc) during setup; try a "
              "coarser mesh, more ranks on more machines, or the iterative solver (-solver "
              "iterative)\n",
              1);
    return 1;
  }
  PetscPopErrorHandler();
  if (hdf5_left_unclean()) {
    // The error is printed and the files saved before are intact; finalizing would crash in HDF5.
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(1);
  }
  if (ierr == PETSC_ERR_MEM) {
    MPI_Abort(MPI_COMM_WORLD, 1);
    return 1;
  }
  if (ierr) {
    // Everything printed before the ranks leave: under mpiexec the first non-zero exit ends the
    // job's other processes.
    std::fflush(stdout);
    std::fflush(stderr);
    PetscMPIInt size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (size > 1 && !all_ranks_failed(exit_comm, 10.0))
      abort_job("thinshell: the error above stopped rank %d while other ranks went on (they did "
                "not reach it within 10 s): aborting the job; the files saved before are intact\n",
                ierr == PETSC_ERR_USER_INPUT ? 2 : 1);
    // Unused-option warnings at finalize would only repeat the error.
    PetscOptionsSetValue(nullptr, "-options_left", "0");
  }
  MPI_Comm_free(&exit_comm);
  SlepcFinalize();
  if (ierr == 0) return status;
  return ierr == PETSC_ERR_USER_INPUT ? 2 : 1;
}

} // namespace thinshell
