// read_case: the list of each struct's own reading (src/case/settings.cpp), one section of -help
// each, then the checks that involve several of them, and the paths resolved.
#include "options.hpp"

#include <cctype>
#include <cstring>
#include <filesystem>

namespace thinshell {

std::string file_extension(const std::string &path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char &ch : ext)
    ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext;
}

namespace {

std::string dirname_of(const std::string &path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string stem_of(const std::string &path) {
  std::string base =
      path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  for (const char *ext : {".yaml", ".yml"}) {
    const std::size_t n = std::strlen(ext);
    if (base.size() > n && base.compare(base.size() - n, n, ext) == 0)
      return base.substr(0, base.size() - n);
  }
  return base;
}

bool on_command_line(int argc, char **argv, const char *name) {
  for (int i = 1; i < argc; ++i)
    if (argv[i] && std::strcmp(argv[i], name) == 0) return true;
  return false;
}

/// The first option of the command line that changes the physical case (what a reference value
/// is for): its loads and their final factor, materials, sections, supports or imperfection; not
/// how it is solved (load steps, models, the mesh: -mesh_size, or -mesh_file with another mesh
/// of the same surface, solvers). "" if none.
std::string option_changing_case(int argc, char **argv) {
  const char *const changing[] = {"-load_", "-material_", "-section_", "-bc_", "-imperfection"};
  const char *const solving[] = {"-load_steps", "-load_max_cutbacks", "-load_predictor",
                                 "-load_min_factor", "-load_control"};
  for (int i = 1; i < argc; ++i) {
    if (!argv[i]) continue;
    const std::string a = argv[i];
    bool changes = false;
    for (const char *p : changing)
      changes = changes || a.compare(0, std::strlen(p), p) == 0;
    for (const char *p : solving)
      changes = changes && a != p;
    if (changes) return a;
  }
  return "";
}

std::string resolve(const std::string &path, const std::string &case_file, bool from_command_line) {
  if (path.empty() || path[0] == '/' || from_command_line || case_file.empty()) return path;
  return dirname_of(case_file) + "/" + path;
}

const char *const kPrefixes[] = {"section_",     "mesh_",      "model_",   "material_", "bc_",
                                 "load_",        "probe",      "output",   "partition", "restart",
                                 "reference_",   "memory_",    "analysis", "arclength", "buckling",
                                 "imperfection", "stability_", "solver",   "accuracy"};

// The first words (up to the first '_') of the options PETSc and SLEPc 3.18 and the packages
// they drive read: their objects' prefixes and global options (-ksp_type, -log_view,
// -malloc_debug, -on_error_abort, ...) and the nested prefixes of their solvers (-sub_, -mg_,
// -fieldsplit_, -st_, -redundant_, ...), generously. An option that starts with none of them and
// with no thinshell prefix is read by nobody: it is an error before anything runs, not after the
// first solve (by then the output folder is written).
const char kPetscWords[] =
    " adapt adaptor all ao asm blas bv check checkfunctionlist checkstack citations coarse "
    " compare conv convest da debug debugger default device disable display dll dm dmcomposite "
    " dmnetwork dmplex dmsnes dmts down draw drawaxis ds eps error fas fieldsplit fn fp gamg gdsw "
    " get global globaltonatural glvis h help history hpddm hwloc hypre info interp is "
    " islocaltoglobalmapping ksp levels lg library lme log malloc mat matconvert matis matload "
    " matmatmatmult matmatmult matmattransmult matptap matrart matstash mattransposematmult "
    " memory mfn mg ml mpi mpidump mumps nep no noise noshared not nox npc objects omp on openmp "
    " options papi partition pc pep petsc petscds petscdualspace petscfe petscfv petsclimiter "
    " petscpartitioner petscsection petscsf petscspace pf popen print psubcomm python random "
    " redundant rg saws schur section sf shared skip slepc snes splitreduction st stag start stop "
    " sub superlu svd sys tao telescope tmp tmpdir ts up use v vec vecload vecscatter vecstash "
    " version view viewer viewfromoptions x ";

bool petsc_word(const char *name) {
  const char *us = std::strchr(name, '_');
  const std::string word =
      " " + std::string(name, us ? static_cast<std::size_t>(us - name) : std::strlen(name)) + " ";
  return word.size() > 2 && std::strstr(kPetscWords, word.c_str()) != nullptr;
}

// A thinshell option group named alone (-bc, -material: a YAML key with nothing under it).
bool group_word(const char *name) {
  for (const char *p : kPrefixes) {
    const std::size_t n = std::strlen(p);
    if (p[n - 1] == '_' && std::strlen(name) == n - 1 && std::strncmp(name, p, n - 1) == 0)
      return true;
  }
  return false;
}

// -accuracy remeshes the .geo at smaller and smaller sizes (or splits a .msh's triangles) and
// estimates the probes' errors.
PetscErrorCode check_accuracy_case(MPI_Comm comm, const Case &c) {
  PetscFunctionBeginUser;
  const std::string &f = c.mesh.file;
  const std::string ext = file_extension(f);
  PetscCheck(f.empty() || ext == ".geo" || ext == ".msh", comm, PETSC_ERR_USER_INPUT,
             "option -accuracy needs a .geo mesh (it remeshes at finer sizes) or a .msh (its "
             "triangles are split), but -mesh_file is '%s'; give the .geo or .msh it was made "
             "from",
             f.c_str());
  PetscCheck(ext != ".geo" || c.mesh.size > 0, comm, PETSC_ERR_USER_INPUT,
             "option -accuracy needs the starting element size -mesh_size h (> 0) for the .geo "
             "'%s'; the loop refines from it by -accuracy_refine",
             f.c_str());
  PetscCheck(!c.output.probes.empty(), comm, PETSC_ERR_USER_INPUT,
             "option -accuracy estimates the error of the probes, but the case has none; add "
             "-probe NAME -probe_NAME x,y,z at the points whose accuracy matters");
  PetscCheck(c.analysis == AnalysisKind::Static, comm, PETSC_ERR_USER_INPUT,
             "option -accuracy is for -analysis static (it estimates the probes' displacements)");
  PetscCheck(c.run.restart.empty() && c.buckling.imperfection.empty(), comm, PETSC_ERR_USER_INPUT,
             "option -accuracy solves on several meshes: it cannot take -restart or "
             "-imperfection, which belong to one mesh");
  PetscCheck(!c.mesh.view, comm, PETSC_ERR_USER_INPUT,
             "option -accuracy solves on several meshes; -mesh_view only shows one: drop one");
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The checks that involve several structs.
PetscErrorCode check_across(MPI_Comm comm, const Case &c) {
  PetscFunctionBeginUser;
  if (c.reference.active()) {
    bool known = false;
    for (const auto &p : c.output.probes)
      known = known || p.name == c.reference.probe;
    PetscCheck(known, comm, PETSC_ERR_USER_INPUT,
               "option -reference_probe: '%s' is not one of the probes (-probe)",
               c.reference.probe.c_str());
  }
  PetscCheck(!(c.steps.control == LoadControl::ArcLength && c.model.linear), comm,
             PETSC_ERR_USER_INPUT,
             "option -load_control arclength follows a nonlinear equilibrium path, but "
             "-model_linear solves the linear model once; drop one of them");
  PetscCheck(!(c.steps.control == LoadControl::ArcLength && c.analysis == AnalysisKind::Buckling),
             comm, PETSC_ERR_USER_INPUT,
             "option -load_control arclength is for -analysis static; -analysis buckling solves "
             "a linear prebuckling state and an eigenproblem");
  PetscCheck(c.steps.max_factor > c.steps.min_factor, comm, PETSC_ERR_USER_INPUT,
             "options -load_min_factor %g and -load_max_factor %g: the minimum must be below the "
             "maximum",
             c.steps.min_factor, c.steps.max_factor);
  if (c.accuracy.active()) PetscCall(check_accuracy_case(comm, c));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

const char *to_string(HingeEnergyKind m) {
  return m == HingeEnergyKind::Shells     ? "shells"
         : m == HingeEnergyKind::Willmore ? "willmore"
                                          : "cloth";
}
const char *to_string(MembraneModel m) {
  return m == MembraneModel::StVK ? "stvk" : m == MembraneModel::Linear ? "linear" : "none";
}
const char *to_string(LoadControl m) {
  return m == LoadControl::Load ? "load" : "arclength";
}
const char *to_string(AnalysisKind m) {
  return m == AnalysisKind::Static ? "static" : "buckling";
}
const char *to_string(SolverPath m) {
  return m == SolverPath::Auto     ? "auto"
         : m == SolverPath::Direct ? "direct"
         : m == SolverPath::Bddc   ? "bddc"
                                   : "iterative";
}

PetscErrorCode read_case(MPI_Comm comm, const std::string &case_file, int argc, char **argv,
                         const std::vector<OptionChoice> &bending_models, Case &c) {
  PetscFunctionBeginUser;
  c = Case();
  c.file = case_file;
  c.name = case_file.empty() ? "thinshell" : stem_of(case_file);
  PetscCall(c.petsc.read()); // before any of them is read
  PetscCall(
      options_section(comm, "thinshell: mesh", [&](OptionReader &o) { return c.mesh.read(o); }));
  PetscCall(options_section(comm, "thinshell: model and material", [&](OptionReader &o) {
    PetscFunctionBeginUser;
    PetscCall(c.model.read(o, bending_models));
    PetscCall(c.material.read(o));
    PetscCall(c.sections.read(o));
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscCall(options_section(comm, "thinshell: supports (comma-separated physical groups)",
                            [&](OptionReader &o) { return c.bc.read(o); }));
  PetscCall(options_section(comm, "thinshell: loads (scaled by the load factor of each step)",
                            [&](OptionReader &o) {
                              PetscFunctionBeginUser;
                              PetscCall(c.load.read(o));
                              PetscCall(c.steps.read(o));
                              PetscFunctionReturn(PETSC_SUCCESS);
                            }));
  PetscCall(options_section(comm, "thinshell: analysis", [&](OptionReader &o) {
    PetscFunctionBeginUser;
    PetscCall(o.choice<AnalysisKind>(
        "-analysis",
        "static: equilibrium under the loads (load steps or arc-length); buckling: linear "
        "buckling load factors and modes of the loads' prebuckling state",
        {{"static", AnalysisKind::Static}, {"buckling", AnalysisKind::Buckling}}, c.analysis));
    PetscCall(c.buckling.read(o));
    PetscCall(c.stability.read(o));
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscCall(options_section(comm, "thinshell: output", [&](OptionReader &o) {
    PetscFunctionBeginUser;
    PetscCall(c.output.read(o, c.name));
    PetscCall(c.reference.read(o));
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscCall(
      options_section(comm, "thinshell: run", [&](OptionReader &o) { return c.run.read(o); }));
  PetscCall(options_section(comm, "thinshell: linear solver",
                            [&](OptionReader &o) { return c.solver.read(o); }));
  PetscCall(options_section(comm, "thinshell: accuracy on demand",
                            [&](OptionReader &o) { return c.accuracy.read(o); }));
  PetscCall(check_across(comm, c));
  c.mesh.file = resolve(c.mesh.file, case_file, on_command_line(argc, argv, "-mesh_file"));
  c.buckling.imperfection =
      resolve(c.buckling.imperfection, case_file, on_command_line(argc, argv, "-imperfection"));
  c.run.restart = resolve(c.run.restart, case_file, on_command_line(argc, argv, "-restart"));
  if (c.reference.active() && !on_command_line(argc, argv, "-reference_value"))
    c.reference.changed_by = option_changing_case(argc, argv);
  PetscFunctionReturn(PETSC_SUCCESS);
}

const char *const kStabilitySlepc[] = {"stability_eps_", "stability_st_", "stability_bv_",
                                       "stability_ds_"};

PetscErrorCode check_unused_options(MPI_Comm comm, bool all, const char *defer,
                                    bool stability_later) {
  PetscInt n;
  char **names, **values;
  std::string bad;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  for (PetscInt i = 0; i < n; ++i) {
    const char *nm = names[i][0] == '-' ? names[i] + 1 : names[i];
    bool ours = all && !(defer && std::strncmp(nm, defer, std::strlen(defer)) == 0);
    for (const char *p : kPrefixes)
      ours = ours || std::strncmp(nm, p, std::strlen(p)) == 0;
    ours = ours || group_word(nm) ||
           (!petsc_word(nm) && !(defer && std::strncmp(nm, defer, std::strlen(defer)) == 0));
    // SLEPc's options of the stability check (-stability_eps_monitor, ...) are read when the
    // first step is checked (which checks them).
    for (const char *p : kStabilitySlepc)
      ours = ours && !((!all || stability_later) && std::strncmp(nm, p, std::strlen(p)) == 0);
    if (ours) bad += (bad.empty() ? "-" : ", -") + std::string(nm);
  }
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscCheck(bad.empty(), comm, PETSC_ERR_USER_INPUT,
             "unknown or unused option(s): %s; check the spelling (thinshell -help lists every "
             "option)",
             bad.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
