#include "thinshell/case/case.hpp"

#include <cctype>
#include <yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace thinshell {

namespace {

std::string trim(const std::string &s) {
  const auto b = s.find_first_not_of(" \t\n\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\n\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_list(const std::string &s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!trim(item).empty()) out.push_back(trim(item));
  return out;
}

bool parse_double(const std::string &s, double &v) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  errno = 0;
  char *end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end && *end == '\0' && errno != ERANGE && std::isfinite(v);
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The option readers publish to -help through PetscOptionsString and parse the value themselves,
// so that a malformed value names its option.
PetscErrorCode opt_string(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                          const std::string &def, std::string &value, PetscBool *set) {
  char buf[PETSC_MAX_PATH_LEN];
  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(buf, def.c_str(), sizeof buf));
  PetscCall(PetscOptionsString(name, help, "thinshell", buf, buf, sizeof buf, set));
  value = buf;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode opt_real(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name,
                        const char *help, double &value) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(opt_string(PetscOptionsObject, name, help, fmt(value), s, &set));
  if (set) {
    double v;
    PetscCheck(parse_double(s, v), comm, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a number (expected a finite real such as 0.25 or 1e6)", name,
               s.c_str());
    value = v;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// A boolean: true, false, yes, no, on, off, 1, 0 (any case), or the bare option (true).
PetscErrorCode opt_bool(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name,
                        const char *help, bool &value) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(opt_string(PetscOptionsObject, name, help, value ? "true" : "false", s, &set));
  if (set) {
    std::string l;
    for (char ch : s)
      l += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const bool t = l.empty() || l == "true" || l == "yes" || l == "on" || l == "1";
    const bool f = l == "false" || l == "no" || l == "off" || l == "0";
    PetscCheck(t || f, comm, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a boolean (expected true or false)", name, s.c_str());
    value = t;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode opt_int(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name,
                       const char *help, int &value, int min_value) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(opt_string(PetscOptionsObject, name, help, std::to_string(value), s, &set));
  if (set) {
    char *end = nullptr;
    errno = 0;
    const long v = std::strtol(trim(s).c_str(), &end, 10);
    PetscCheck(!trim(s).empty() && end && *end == '\0' && errno == 0 && v >= min_value &&
                   v < 1000000000L,
               comm, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a valid value (expected an integer >= %d)", name, s.c_str(),
               min_value);
    value = static_cast<int>(v);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode opt_vec3(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name,
                        const char *help, Vec3 &value, PetscBool *was_set = nullptr) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(opt_string(PetscOptionsObject, name, help,
                       fmt(value[0]) + "," + fmt(value[1]) + "," + fmt(value[2]), s, &set));
  if (set) {
    std::vector<std::string> parts = split_list(s);
    bool ok = parts.size() == 3;
    for (int d = 0; ok && d < 3; ++d)
      ok = parse_double(parts[d], value[d]);
    PetscCheck(ok, comm, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a vector (expected three comma-separated numbers x,y,z)",
               name, s.c_str());
  }
  if (was_set) *was_set = set;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// For each group G named by option `list` (e.g. -load_force), the required vector option
// `list`_G (e.g. -load_force_G fx,fy,fz).
PetscErrorCode opt_group_vec3(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *list,
                              const std::vector<std::string> &groups, const char *help,
                              const char *components,
                              std::vector<std::pair<std::string, Vec3>> &out) {
  PetscFunctionBeginUser;
  out.clear();
  for (const auto &g : groups) {
    Vec3 v{0, 0, 0};
    PetscBool set;
    const std::string name = std::string(list) + "_" + g;
    PetscCall(opt_vec3(PetscOptionsObject, comm, name.c_str(), help, v, &set));
    PetscCheck(set, comm, PETSC_ERR_USER_INPUT, "option %s names group '%s' but %s %s is missing",
               list, g.c_str(), name.c_str(), components);
    out.emplace_back(g, v);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode opt_list(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                        std::vector<std::string> &value) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(opt_string(PetscOptionsObject, name, help, "", s, &set));
  value = split_list(s);
  PetscFunctionReturn(PETSC_SUCCESS);
}

template <class E>
PetscErrorCode opt_choice(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name,
                          const char *help, const std::vector<std::pair<const char *, E>> &choices,
                          E &value) {
  std::string def, known, s;
  PetscBool set;
  PetscFunctionBeginUser;
  for (const auto &c : choices) {
    if (c.second == value) def = c.first;
    known += (known.empty() ? "" : ", ") + std::string(c.first);
  }
  const std::string text = std::string(help) + " (" + known + ")";
  PetscCall(opt_string(PetscOptionsObject, name, text.c_str(), def, s, &set));
  if (set) {
    bool found = false;
    for (const auto &c : choices)
      if (trim(s) == c.first) {
        value = c.second;
        found = true;
      }
    PetscCheck(found, comm, PETSC_ERR_USER_INPUT, "option %s: unknown value '%s'; known: %s", name,
               s.c_str(), known.c_str());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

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

std::string resolve(const std::string &path, const std::string &case_file, bool from_command_line) {
  if (path.empty() || path[0] == '/' || from_command_line || case_file.empty()) return path;
  return dirname_of(case_file) + "/" + path;
}

const char *const kPrefixes[] = {"mesh_",      "model_",   "material_", "bc_",      "load_",
                                 "probe",      "output",   "partition", "restart",  "reference_",
                                 "memory_",    "analysis", "arclength", "buckling", "imperfection",
                                 "stability_", "solver",   "accuracy"};

// -accuracy remeshes the .geo at smaller and smaller sizes and estimates the probes' errors.
PetscErrorCode check_accuracy_case(MPI_Comm comm, const Case &c) {
  PetscFunctionBeginUser;
  const std::string &f = c.mesh.file;
  const bool geo = f.size() > 4 && f.compare(f.size() - 4, 4, ".geo") == 0;
  PetscCheck(f.empty() || geo, comm, PETSC_ERR_USER_INPUT,
             "option -accuracy needs a .geo mesh (it remeshes at finer sizes), but -mesh_file is "
             "'%s'; give the .geo it was made from",
             f.c_str());
  PetscCheck(c.mesh.size > 0, comm, PETSC_ERR_USER_INPUT,
             "option -accuracy needs the starting element size -mesh_size h (> 0); the loop "
             "refines from it by -accuracy_refine");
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

} // namespace

bool Loads::any() const {
  return pressure != 0 || traction[0] != 0 || traction[1] != 0 || traction[2] != 0 ||
         !force.empty() || !moment.empty();
}

// The registry of bending models: to add one, add its line here and its terms in the model layer.
const std::vector<BendingModelInfo> &bending_models() {
  static const std::vector<BendingModelInfo> models = {
      // The hinge model's stencils are its hinges; it takes the flaps for its curvature field
      // (the moments of src/model/fields.cpp).
      {"hinge", BendingModel::Hinge, true, false,
       "discrete shells: one term per interior edge (fast; effective nu = -1/3 whatever "
       "-material_nu, biased on structured meshes: for plates whose answer does not depend on "
       "nu, on near-equilateral meshes)"},
      {"midedge", BendingModel::Midedge, true, false,
       "averaged mid-edge normals, Kirchhoff-Love energy with nu (no extra unknowns; exact on "
       "regular meshes, wrong on alternating diagonals)"},
      {"morley", BendingModel::Morley, true, true,
       "the default: mid-edge directors with one rotation per edge, Kirchhoff-Love energy with "
       "nu (right on any mesh; about 2.5 times the hinge model's cost)"},
      {"none", BendingModel::None, false, false, "membrane only"},
  };
  return models;
}

const BendingModelInfo &bending_model_info(BendingModel m) {
  for (const auto &b : bending_models())
    if (b.model == m) return b;
  return bending_models().back();
}

const char *to_string(BendingModel m) {
  return bending_model_info(m).name;
}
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

namespace {

// Parse the case file with libyaml (the parser PETSc's YAML reader uses) and describe its first
// error, "" when it parses: PETSc itself only says "YAML parser loading error".
std::string yaml_problem(const std::string &path) {
  FILE *f = std::fopen(path.c_str(), "rb");
  if (!f) return "it cannot be read";
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) {
    std::fclose(f);
    return "the YAML parser could not start";
  }
  yaml_parser_set_input_file(&parser, f);
  std::string problem;
  for (bool done = false; !done;) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser, &event)) {
      std::ostringstream msg;
      msg << (parser.problem ? parser.problem : "YAML syntax error") << " at line "
          << parser.problem_mark.line + 1 << ", column " << parser.problem_mark.column + 1;
      if (parser.context)
        msg << " (" << parser.context << " at line " << parser.context_mark.line + 1 << ")";
      problem = msg.str();
      break;
    }
    done = event.type == YAML_STREAM_END_EVENT;
    yaml_event_delete(&event);
  }
  yaml_parser_delete(&parser);
  std::fclose(f);
  return problem;
}

// Keeps PETSc's first error message quiet, for a call whose failure becomes a user error.
PetscErrorCode quiet_handler(MPI_Comm, int, const char *, const char *, PetscErrorCode n,
                             PetscErrorType p, const char *mess, void *ctx) {
  if (p == PETSC_ERROR_INITIAL && mess) *static_cast<std::string *>(ctx) = mess;
  return n;
}

} // namespace

PetscErrorCode insert_case_file(MPI_Comm comm, const std::string &case_file, int argc,
                                char **argv) {
  PetscFunctionBeginUser;
  if (case_file.empty()) PetscFunctionReturn(PETSC_SUCCESS);
  {
    FILE *f = std::fopen(case_file.c_str(), "r");
    PetscCheck(f, comm, PETSC_ERR_USER_INPUT,
               "case file '%s' does not exist or cannot be read (usage: thinshell CASE.yaml "
               "[options])",
               case_file.c_str());
    std::fclose(f);
  }
  // Rank 0 parses the file; every rank learns the verdict.
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string problem = rank == 0 ? yaml_problem(case_file) : std::string();
  int len = static_cast<int>(problem.size());
  PetscCallMPI(MPI_Bcast(&len, 1, MPI_INT, 0, comm));
  problem.resize(len);
  PetscCallMPI(MPI_Bcast(problem.data(), len, MPI_CHAR, 0, comm));
  PetscCheck(problem.empty(), comm, PETSC_ERR_USER_INPUT,
             "case file '%s' is not valid YAML: %s; a case file is a YAML mapping of options "
             "(key: value, nested keys, [a, b] lists)",
             case_file.c_str(), problem.c_str());
  // YAML that parses but that PETSc cannot take as options (e.g. a list at the top): its error
  // as a user error naming the file.
  std::string petsc_msg;
  PetscCall(PetscPushErrorHandler(quiet_handler, &petsc_msg));
  const PetscErrorCode ierr =
      PetscOptionsInsertFileYAML(comm, nullptr, case_file.c_str(), PETSC_TRUE);
  PetscCall(PetscPopErrorHandler());
  PetscCheck(ierr == PETSC_SUCCESS, comm, PETSC_ERR_USER_INPUT,
             "case file '%s' is YAML that PETSc cannot read as options (%s); a case file is a "
             "YAML mapping of options (key: value, nested keys, [a, b] lists)",
             case_file.c_str(), petsc_msg.empty() ? "no reason given" : petsc_msg.c_str());
  // The command line wins over the file: insert it again on top.
  if (argc > 1) PetscCall(PetscOptionsInsertArgs(nullptr, argc - 1, argv + 1));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode read_case(MPI_Comm comm, const std::string &case_file, int argc, char **argv,
                         Case &c) {
  PetscFunctionBeginUser;
  c = Case();
  c.file = case_file;
  c.name = case_file.empty() ? "thinshell" : stem_of(case_file);
  std::vector<std::string> displace, force, moment, probes;

  PetscBool view = PETSC_FALSE, linear = PETSC_FALSE, out_set = PETSC_FALSE;
  PetscOptionsBegin(comm, nullptr, "thinshell: mesh", "thinshell");
  PetscCall(opt_string(PetscOptionsObject, "-mesh_file",
                       "gmsh mesh: .msh (formats 2, 4) or .geo (meshed here); relative to the "
                       "case file's folder",
                       "", c.mesh.file, nullptr));
  PetscCall(opt_real(PetscOptionsObject, comm, "-mesh_size",
                     "target element size for a .geo (0: the sizes the .geo sets)", c.mesh.size));
  PetscCall(PetscOptionsBool("-mesh_view", "print mesh statistics and exit", "thinshell", view,
                             &view, nullptr));
  c.mesh.view = view;
  PetscCall(opt_choice<PartitionMethod>(
      PetscOptionsObject, comm, "-partition", "triangle partition",
      {{"metis", PartitionMethod::Metis}, {"simple", PartitionMethod::Simple}}, c.mesh.partition));
  PetscOptionsEnd();

  PetscOptionsBegin(comm, nullptr, "thinshell: model and material", "thinshell");
  {
    std::vector<std::pair<const char *, BendingModel>> choices;
    std::string help = "bending model";
    for (const auto &b : bending_models()) {
      choices.push_back({b.name, b.model});
      help += std::string(choices.size() == 1 ? ": " : "; ") + b.name + " = " + b.description;
    }
    PetscCall(opt_choice<BendingModel>(PetscOptionsObject, comm, "-model_bending", help.c_str(),
                                       choices, c.model.bending));
  }
  PetscCall(opt_choice<HingeEnergyKind>(PetscOptionsObject, comm, "-model_hinge_energy",
                                        "energy per hinge of the hinge model",
                                        {{"shells", HingeEnergyKind::Shells},
                                         {"willmore", HingeEnergyKind::Willmore},
                                         {"cloth", HingeEnergyKind::Cloth}},
                                        c.model.hinge_energy));
  PetscCall(opt_choice<MembraneModel>(PetscOptionsObject, comm, "-model_membrane", "membrane model",
                                      {{"stvk", MembraneModel::StVK},
                                       {"linear", MembraneModel::Linear},
                                       {"none", MembraneModel::None}},
                                      c.model.membrane));
  PetscCall(PetscOptionsBool("-model_linear",
                             "one linear solve about the rest state (small deflection: warned "
                             "past |w| = t/10 or 0.05 rad)",
                             "thinshell", linear, &linear, nullptr));
  c.model.linear = linear;
  PetscCall(
      opt_real(PetscOptionsObject, comm, "-material_E", "Young's modulus (> 0)", c.material.E));
  PetscCall(opt_real(PetscOptionsObject, comm, "-material_nu", "Poisson ratio, in (-1, 0.5)",
                     c.material.nu));
  PetscCall(opt_real(PetscOptionsObject, comm, "-material_thickness", "shell thickness (> 0)",
                     c.material.thickness));
  PetscOptionsEnd();

  PetscOptionsBegin(comm, nullptr, "thinshell: supports (comma-separated physical groups)",
                    "thinshell");
  PetscCall(
      opt_list(PetscOptionsObject, "-bc_clamped", "displacement and rotation fixed", c.bc.clamped));
  PetscCall(opt_list(PetscOptionsObject, "-bc_pinned",
                     "displacement fixed, rotation free (simply supported)", c.bc.pinned));
  const char *axis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    const std::string fixname = std::string("-bc_fix_") + axis[d];
    const std::string symname = std::string("-bc_symmetry_") + axis[d];
    const std::string fixhelp = std::string("displacement u_") + axis[d] + " fixed";
    const std::string symhelp = std::string("mirror plane normal to ") + axis[d] +
                                " through the group: u_" + axis[d] + " = 0, zero slope across";
    PetscCall(opt_list(PetscOptionsObject, fixname.c_str(), fixhelp.c_str(), c.bc.fix[d]));
    PetscCall(opt_list(PetscOptionsObject, symname.c_str(), symhelp.c_str(), c.bc.symmetry[d]));
  }
  PetscCall(opt_list(PetscOptionsObject, "-bc_displace",
                     "prescribed displacement on groups G (each with -bc_displace_G ux,uy,uz), "
                     "ramped with the load steps",
                     displace));
  PetscCall(opt_group_vec3(PetscOptionsObject, comm, "-bc_displace", displace,
                           "displacement of the group", "ux,uy,uz", c.bc.displace));
  PetscOptionsEnd();

  PetscOptionsBegin(comm, nullptr, "thinshell: loads (scaled by the load factor of each step)",
                    "thinshell");
  PetscCall(opt_real(PetscOptionsObject, comm, "-load_pressure",
                     "pressure along the deformed normal", c.load.pressure));
  PetscCall(opt_vec3(PetscOptionsObject, comm, "-load_traction",
                     "dead load per unit rest area gx,gy,gz", c.load.traction));
  PetscCall(opt_list(PetscOptionsObject, "-load_force",
                     "groups G carrying a total dead force (each with -load_force_G fx,fy,fz)",
                     force));
  PetscCall(opt_group_vec3(PetscOptionsObject, comm, "-load_force", force,
                           "total force on the group", "fx,fy,fz", c.load.force));
  PetscCall(opt_list(PetscOptionsObject, "-load_moment",
                     "boundary curves G carrying a total bending moment about their tangent "
                     "(each with -load_moment_G m)",
                     moment));
  c.load.moment.clear();
  for (const auto &g : moment) {
    double m = 0;
    const std::string name = "-load_moment_" + g;
    PetscBool set;
    PetscCall(PetscOptionsHasName(nullptr, nullptr, name.c_str(), &set));
    PetscCheck(set, comm, PETSC_ERR_USER_INPUT,
               "option -load_moment names group '%s' but %s m is missing", g.c_str(), name.c_str());
    PetscCall(opt_real(PetscOptionsObject, comm, name.c_str(), "total moment on the curve", m));
    c.load.moment.emplace_back(g, m);
  }
  PetscCall(
      opt_int(PetscOptionsObject, comm, "-load_steps", "number of load steps", c.steps.steps, 1));
  PetscCall(opt_int(PetscOptionsObject, comm, "-load_max_cutbacks",
                    "halvings of a failed load step before giving up", c.steps.max_cutbacks, 0));
  PetscCall(opt_choice<bool>(PetscOptionsObject, comm, "-load_predictor",
                             "first guess of a load step under load control: secant "
                             "extrapolation of the last two converged states, or the last state",
                             {{"secant", true}, {"none", false}}, c.steps.secant_predictor));
  PetscCall(opt_choice<LoadControl>(
      PetscOptionsObject, comm, "-load_control",
      "load: equal load steps (-load_steps of them); arclength: the load factor is an unknown, "
      "steps of adaptive arc length along the equilibrium path (through limit points)",
      {{"load", LoadControl::Load}, {"arclength", LoadControl::ArcLength}}, c.steps.control));
  PetscCall(opt_real(PetscOptionsObject, comm, "-load_max_factor",
                     "arc-length: the run ends once the load factor passes it",
                     c.steps.max_factor));
  {
    // -inf has no finite text: read as a string, "-inf" or a number.
    std::string s;
    PetscBool set;
    PetscCall(opt_string(PetscOptionsObject, "-load_min_factor",
                         "arc-length: the run ends once the load factor falls below it", "-inf", s,
                         &set));
    if (set && trim(s) != "-inf") {
      double v;
      PetscCheck(parse_double(s, v), comm, PETSC_ERR_USER_INPUT,
                 "option -load_min_factor: '%s' is not a number (expected a finite real, or -inf)",
                 s.c_str());
      c.steps.min_factor = v;
    }
  }
  PetscCall(opt_int(PetscOptionsObject, comm, "-arclength_target_its",
                    "arc-length: Newton iterations per step (until |F| < sqrt(rtol) |F_ref|) the "
                    "arc length adapts to",
                    c.steps.arclength_target_its, 1));
  PetscCall(opt_real(PetscOptionsObject, comm, "-arclength_min",
                     "arc-length: smallest arc length (0: the first arc length / 1000)",
                     c.steps.arclength_min));
  PetscCall(opt_real(PetscOptionsObject, comm, "-arclength_max",
                     "arc-length: largest arc length (0: 100 times the first arc length)",
                     c.steps.arclength_max));
  PetscOptionsEnd();

  PetscOptionsBegin(comm, nullptr, "thinshell: analysis", "thinshell");
  PetscCall(opt_choice<AnalysisKind>(
      PetscOptionsObject, comm, "-analysis",
      "static: equilibrium under the loads (load steps or arc-length); buckling: linear "
      "buckling load factors and modes of the loads' prebuckling state",
      {{"static", AnalysisKind::Static}, {"buckling", AnalysisKind::Buckling}}, c.analysis));
  PetscCall(opt_int(PetscOptionsObject, comm, "-buckling_modes",
                    "buckling: number of modes (smallest positive load factors)", c.buckling.modes,
                    1));
  PetscCall(opt_string(PetscOptionsObject, "-imperfection",
                       "output folder of an earlier buckling run: its mode (-imperfection_mode) "
                       "times -imperfection_amplitude is added to the rest shape",
                       "", c.buckling.imperfection, nullptr));
  PetscCall(opt_int(PetscOptionsObject, comm, "-imperfection_mode",
                    "mode of the imperfection (1: the first)", c.buckling.imperfection_mode, 1));
  PetscCall(opt_real(PetscOptionsObject, comm, "-imperfection_amplitude",
                     "largest displacement of the imperfection (length)",
                     c.buckling.imperfection_amplitude));
  PetscCall(opt_bool(PetscOptionsObject, comm, "-stability_eigenvalue",
                     "report the tangent stiffness's eigenvalue nearest zero at every step (a few "
                     "solves with the step's factorization)",
                     c.stability.lowest_eigenvalue));
  using StabIt = StabilitySettings::Iterative;
  PetscCall(opt_choice<StabIt>(
      PetscOptionsObject, comm, "-stability_iterative",
      "without a factorization (the iterative and bddc paths: no inertia), the stability at "
      "every step from the tangent's lowest eigenvalues by LOBPCG or Jacobi-Davidson (SLEPc) "
      "with the path's preconditioner (0.2-2.5 times the cost of the step's linear solves: "
      "docs/SCALING.md); auto: with -load_control arclength only; true: under load control "
      "too (which can follow an unstable path, past a symmetric bifurcation, without knowing); "
      "false: no stability report there",
      {{"auto", StabIt::Auto}, {"true", StabIt::On}, {"false", StabIt::Off}},
      c.stability.iterative));
  PetscCall(opt_int(PetscOptionsObject, comm, "-stability_modes",
                    "-stability_iterative: how many lowest eigenvalues it computes (negative "
                    "eigenvalues are counted up to this number)",
                    c.stability.modes, 1));
  PetscOptionsEnd();

  PetscOptionsBegin(comm, nullptr, "thinshell: output", "thinshell");
  const std::string default_dir = "results/" + c.name;
  PetscCall(opt_string(PetscOptionsObject, "-output",
                       "output folder (solution.h5, solution.xdmf, summary.json)", default_dir,
                       c.output.dir, &out_set));
  PetscCall(opt_bool(PetscOptionsObject, comm, "-output_resultants",
                     "write the stress resultants of every step to solution.h5 and solution.xdmf "
                     "(38 values per triangle and step; the probes report them either way)",
                     c.output.resultants));
  PetscCall(opt_list(PetscOptionsObject, "-probe",
                     "probe names N (each with -probe_N x,y,z: a rest point)", probes));
  c.output.probes.clear();
  for (const auto &p : probes) {
    Probe probe{p, {0, 0, 0}};
    PetscBool set;
    const std::string name = "-probe_" + p;
    PetscCall(opt_vec3(PetscOptionsObject, comm, name.c_str(), "rest point of the probe",
                       probe.point, &set));
    PetscCheck(set, comm, PETSC_ERR_USER_INPUT, "option -probe names '%s' but %s x,y,z is missing",
               p.c_str(), name.c_str());
    c.output.probes.push_back(probe);
  }
  PetscCall(opt_string(PetscOptionsObject, "-reference_probe",
                       "probe compared with a reference value at the end of the run", "",
                       c.reference.probe, nullptr));
  PetscCall(opt_choice<int>(PetscOptionsObject, comm, "-reference_component",
                            "displacement component compared", {{"x", 0}, {"y", 1}, {"z", 2}},
                            c.reference.component));
  PetscCall(opt_real(PetscOptionsObject, comm, "-reference_value", "the reference displacement",
                     c.reference.value));
  PetscCall(opt_string(PetscOptionsObject, "-reference_source",
                       "where the reference value comes from", "", c.reference.source, nullptr));
  PetscOptionsEnd();

  PetscOptionsBegin(comm, nullptr, "thinshell: run", "thinshell");
  PetscCall(opt_string(PetscOptionsObject, "-restart",
                       "continue from the last converged step of an earlier run's output folder "
                       "(same mesh)",
                       "", c.run.restart, nullptr));
  PetscCall(opt_real(PetscOptionsObject, comm, "-memory_limit",
                     "memory the run may use per machine, in GB (0: MemAvailable)",
                     c.run.memory_limit));
  PetscOptionsEnd();

  PetscOptionsBegin(comm, nullptr, "thinshell: linear solver", "thinshell");
  PetscCall(opt_choice<SolverPath>(
      PetscOptionsObject, comm, "-solver",
      "linear solver: auto (direct while its predicted factor fits the memory and, on a flat "
      "plate with the hinge model under transverse loads, up to 2e5 unknowns; else iterative), "
      "direct (MUMPS Cholesky or LU), iterative (Krylov with algebraic multigrid), bddc (Krylov "
      "with domain decomposition, one subdomain per rank: PCBDDC); -ksp_type and -pc_type "
      "override it",
      {{"auto", SolverPath::Auto},
       {"direct", SolverPath::Direct},
       {"iterative", SolverPath::Iterative},
       {"bddc", SolverPath::Bddc}},
      c.solver.path));
  PetscCall(opt_bool(PetscOptionsObject, comm, "-solver_factor_reuse",
                     "direct path: solve with GMRES preconditioned by the last factorization "
                     "while it converges quickly, refactor when not",
                     c.solver.factor_reuse));
  PetscCall(opt_int(PetscOptionsObject, comm, "-solver_reuse_max_its",
                    "factor reuse: refactor after a solve that took more Krylov iterations",
                    c.solver.reuse_max_its, 1));
  PetscCall(opt_bool(PetscOptionsObject, comm, "-solver_pc_reuse",
                     "iterative and bddc paths: keep the preconditioner's setup (multigrid "
                     "hierarchy, BDDC factorizations) from the first Newton iteration of a load "
                     "step while the Krylov solves reduce the residual at least 2/3 as fast per "
                     "iteration, set it up afresh when not (-snes_lag_preconditioner replaces "
                     "it)",
                     c.solver.pc_reuse));
  {
    // Not given: auto's own bound (2e5 on a transversely loaded plate with the hinge model,
    // none elsewhere), which -help shows as -1.
    PetscCall(opt_real(PetscOptionsObject, comm, "-solver_direct_max_unknowns",
                       "auto: the largest problem solved directly (0: no bound but the memory; "
                       "not given: 2e5 on a flat plate with vertex unknowns (hinge) under "
                       "transverse loads and load control, no bound elsewhere)",
                       c.solver.direct_max_unknowns));
    PetscBool given = PETSC_FALSE;
    PetscCall(PetscOptionsHasName(nullptr, nullptr, "-solver_direct_max_unknowns", &given));
    PetscCheck(!given || c.solver.direct_max_unknowns >= 0, comm, PETSC_ERR_USER_INPUT,
               "option -solver_direct_max_unknowns: %s is negative (expected a number of "
               "unknowns >= 0, 0 for no bound but the memory)",
               fmt(c.solver.direct_max_unknowns).c_str());
    if (!given) c.solver.direct_max_unknowns = -1;
  }
  PetscOptionsEnd();

  PetscBool accuracy_set = PETSC_FALSE;
  PetscOptionsBegin(comm, nullptr, "thinshell: accuracy on demand", "thinshell");
  {
    std::string s;
    PetscCall(opt_string(PetscOptionsObject, "-accuracy",
                         "relative error wanted on every probe: solve on finer and finer meshes "
                         "of the .geo (from -mesh_size) until the Richardson estimate is below it",
                         "0", s, &accuracy_set));
    if (accuracy_set) {
      double v;
      PetscCheck(parse_double(s, v), comm, PETSC_ERR_USER_INPUT,
                 "option -accuracy: '%s' is not a number (expected a relative error such as "
                 "1e-3)",
                 s.c_str());
      PetscCheck(v > 0 && v < 1, comm, PETSC_ERR_USER_INPUT,
                 "option -accuracy: the target must be a relative error in (0, 1), such as 1e-3; "
                 "got %s",
                 fmt(v).c_str());
      c.accuracy.target = v;
    }
  }
  PetscCall(opt_real(PetscOptionsObject, comm, "-accuracy_refine",
                     "accuracy: factor by which the mesh size shrinks from one mesh to the next "
                     "(2; 1.4 for a gentler growth of the cost)",
                     c.accuracy.refine));
  PetscCall(opt_real(PetscOptionsObject, comm, "-accuracy_max_unknowns",
                     "accuracy: the largest mesh (unknowns) the loop may solve (0: the largest "
                     "whose predicted memory fits)",
                     c.accuracy.max_unknowns));
  PetscOptionsEnd();

  // Validation with ranges.
  PetscCheck(c.material.E > 0, comm, PETSC_ERR_USER_INPUT,
             "option -material_E: Young's modulus must be positive, got %s",
             fmt(c.material.E).c_str());
  PetscCheck(c.material.thickness > 0, comm, PETSC_ERR_USER_INPUT,
             "option -material_thickness: the thickness must be positive, got %s",
             fmt(c.material.thickness).c_str());
  PetscCheck(c.material.nu > -1 && c.material.nu < 0.5, comm, PETSC_ERR_USER_INPUT,
             "option -material_nu: the Poisson ratio must lie in (-1, 0.5), got %s",
             fmt(c.material.nu).c_str());
  PetscCheck(c.mesh.size >= 0, comm, PETSC_ERR_USER_INPUT,
             "option -mesh_size: the element size must be positive (or 0 for the .geo's own "
             "sizes), got %g",
             c.mesh.size);

  if (c.reference.active()) {
    bool known = false;
    for (const auto &p : c.output.probes)
      known = known || p.name == c.reference.probe;
    PetscCheck(known, comm, PETSC_ERR_USER_INPUT,
               "option -reference_probe: '%s' is not one of the probes (-probe)",
               c.reference.probe.c_str());
  }
  PetscCheck(c.run.memory_limit >= 0, comm, PETSC_ERR_USER_INPUT,
             "option -memory_limit: the memory limit must be positive (GB per machine; 0: what "
             "the machine has available), got %s",
             fmt(c.run.memory_limit).c_str());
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
  PetscCheck(c.steps.arclength_min >= 0 && c.steps.arclength_max >= 0 &&
                 (c.steps.arclength_max == 0 || c.steps.arclength_min <= c.steps.arclength_max),
             comm, PETSC_ERR_USER_INPUT,
             "options -arclength_min %g and -arclength_max %g: each must be positive (0: its "
             "default) and the minimum at most the maximum",
             c.steps.arclength_min, c.steps.arclength_max);
  PetscCheck(c.buckling.imperfection.empty() || c.buckling.imperfection_amplitude != 0, comm,
             PETSC_ERR_USER_INPUT,
             "option -imperfection %s needs -imperfection_amplitude a (the largest displacement "
             "of the imperfection, nonzero)",
             c.buckling.imperfection.c_str());
  PetscCheck(c.buckling.imperfection_amplitude == 0 || !c.buckling.imperfection.empty(), comm,
             PETSC_ERR_USER_INPUT,
             "option -imperfection_amplitude needs -imperfection DIR (the output folder of a "
             "buckling run whose mode it scales)");
  PetscCheck(c.accuracy.refine > 1 && c.accuracy.refine <= 4, comm, PETSC_ERR_USER_INPUT,
             "option -accuracy_refine: the refinement factor must lie in (1, 4] (2 halves h, 1.4 "
             "is gentler), got %s",
             fmt(c.accuracy.refine).c_str());
  PetscCheck(c.accuracy.max_unknowns >= 0, comm, PETSC_ERR_USER_INPUT,
             "option -accuracy_max_unknowns: must be positive (0: from the memory estimate), "
             "got %s",
             fmt(c.accuracy.max_unknowns).c_str());
  if (c.accuracy.active()) PetscCall(check_accuracy_case(comm, c));
  c.mesh.file = resolve(c.mesh.file, case_file, on_command_line(argc, argv, "-mesh_file"));
  c.buckling.imperfection =
      resolve(c.buckling.imperfection, case_file, on_command_line(argc, argv, "-imperfection"));
  c.run.restart = resolve(c.run.restart, case_file, on_command_line(argc, argv, "-restart"));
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
