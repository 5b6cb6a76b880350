// Each struct of the case reads and checks its own options (include/thinshell/case/case.hpp, in
// its order): the option's name, its help, its default (the member's initial value) and its range
// stand together here.
#include "options.hpp"

#include <algorithm>
#include <cstring>
#include <map>

namespace thinshell {

bool Loads::any() const {
  return pressure != 0 || traction[0] != 0 || traction[1] != 0 || traction[2] != 0 ||
         !force.empty() || !moment.empty() || temperature != 0 || temperature_gradient != 0;
}

PetscErrorCode MeshSettings::read(OptionReader &o) {
  PetscFunctionBeginUser;
  PetscCall(o.string("-mesh_file",
                     "gmsh mesh: .msh (formats 2, 4) or .geo (meshed here), or a thinshell mesh "
                     "file (.h5, from -mesh_convert: read in parallel); relative to the case "
                     "file's folder",
                     "", file));
  PetscCall(o.real("-mesh_size", "target element size for a .geo (0: the sizes the .geo sets)",
                   size,
                   RealCheck::non_negative("the element size must be positive (or 0 for the "
                                           ".geo's own sizes)")));
  PetscCall(o.flag("-mesh_view", "print mesh statistics and exit", view));
  PetscCall(o.string("-mesh_convert",
                     "write the checked mesh as a thinshell mesh file (.h5) that every rank "
                     "reads a share of (give it as -mesh_file), and exit",
                     "", convert));
  PetscCall(o.choice<PartitionMethod>(
      "-partition",
      "triangle partition: metis (METIS on rank 0), ptscotch (PT-Scotch in parallel, for a "
      "thinshell mesh file: not reproducible run to run) or simple (contiguous blocks)",
      {{"metis", PartitionMethod::Metis},
       {"ptscotch", PartitionMethod::Ptscotch},
       {"simple", PartitionMethod::Simple}},
      partition));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ModelSettings::read(OptionReader &o,
                                   const std::vector<OptionChoice> &bending_models) {
  PetscFunctionBeginUser;
  std::vector<std::pair<const char *, std::string>> choices;
  std::string help = "bending model";
  for (const auto &b : bending_models) {
    choices.push_back({b.name.c_str(), b.name});
    help += std::string(choices.size() == 1 ? ": " : "; ") + b.name + " = " + b.description;
  }
  PetscCall(o.choice<std::string>("-model_bending", help.c_str(), choices, bending));
  PetscCall(o.choice<HingeEnergyKind>("-model_hinge_energy", "energy per hinge of the hinge model",
                                      {{"shells", HingeEnergyKind::Shells},
                                       {"willmore", HingeEnergyKind::Willmore},
                                       {"cloth", HingeEnergyKind::Cloth}},
                                      hinge_energy));
  PetscCall(o.choice<MembraneModel>("-model_membrane", "membrane model",
                                    {{"stvk", MembraneModel::StVK},
                                     {"linear", MembraneModel::Linear},
                                     {"none", MembraneModel::None}},
                                    membrane));
  const std::string linear_help =
      "one linear solve about the rest state (small deflection: warned past |w| = " +
      fmt(kLinearMaxDeflection) + " t or " + fmt(kLinearMaxRotation) + " rad)";
  PetscCall(o.flag("-model_linear", linear_help.c_str(), linear));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Material::read(OptionReader &o) {
  PetscFunctionBeginUser;
  PetscCall(o.real("-material_E", "Young's modulus (> 0)", E,
                   RealCheck::positive("Young's modulus must be positive")));
  PetscCall(o.real(
      "-material_nu", "Poisson ratio, in (-1, 0.5)", nu,
      {[](double v) { return v > -1 && v < 0.5; }, "the Poisson ratio must lie in (-1, 0.5)"}));
  PetscCall(o.real("-material_thickness", "shell thickness (> 0)", thickness,
                   RealCheck::positive("the thickness must be positive")));
  PetscBool set = PETSC_FALSE;
  PetscCall(o.real("-material_alpha", "thermal expansion (needed under a temperature load)", alpha,
                   RealCheck::any(), &set));
  alpha_set = set;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Supports::read(OptionReader &o) {
  std::vector<std::string> groups;
  PetscFunctionBeginUser;
  PetscCall(o.list("-bc_clamped", "displacement and rotation fixed", clamped));
  PetscCall(o.list("-bc_pinned", "displacement fixed, rotation free (simply supported)", pinned));
  const char *axis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    const std::string fixname = std::string("-bc_fix_") + axis[d];
    const std::string symname = std::string("-bc_symmetry_") + axis[d];
    const std::string fixhelp = std::string("displacement u_") + axis[d] + " fixed";
    const std::string symhelp = std::string("mirror plane normal to ") + axis[d] +
                                " through the group: u_" + axis[d] + " = 0, zero slope across";
    PetscCall(o.list(fixname.c_str(), fixhelp.c_str(), fix[d]));
    PetscCall(o.list(symname.c_str(), symhelp.c_str(), symmetry[d]));
  }
  PetscCall(o.list("-bc_displace",
                   "prescribed displacement on groups G (each with -bc_displace_G ux,uy,uz), "
                   "ramped with the load steps",
                   groups));
  PetscCall(
      o.group_vec3("-bc_displace", groups, "displacement of the group", "ux,uy,uz", displace));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Loads::read(OptionReader &o) {
  std::vector<std::string> forces, moments;
  PetscFunctionBeginUser;
  PetscCall(o.real("-load_pressure", "pressure along the deformed normal", pressure));
  PetscCall(o.real("-load_temperature",
                   "uniform temperature change of every section (a section's own "
                   "-section_GROUP_temperature replaces it)",
                   temperature));
  PetscCall(o.real("-load_temperature_gradient",
                   "temperature change of the top face (the normals' side) minus the bottom's",
                   temperature_gradient));
  PetscCall(o.vec3("-load_traction", "dead load per unit rest area gx,gy,gz", traction));
  PetscCall(o.list("-load_force",
                   "groups G carrying a total dead force (each with -load_force_G fx,fy,fz)",
                   forces));
  PetscCall(o.group_vec3("-load_force", forces, "total force on the group", "fx,fy,fz", force));
  PetscCall(o.list("-load_moment",
                   "boundary curves G carrying a total bending moment about their tangent (each "
                   "with -load_moment_G m)",
                   moments));
  moment.clear();
  for (const auto &g : moments) {
    double m = 0;
    const std::string name = "-load_moment_" + g;
    PetscBool set;
    PetscCall(o.real(name.c_str(), "total moment on the curve", m, RealCheck::any(), &set));
    PetscCheck(set, o.comm(), PETSC_ERR_USER_INPUT,
               "option -load_moment names group '%s' but %s m is missing", g.c_str(), name.c_str());
    moment.emplace_back(g, m);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StepSettings::read(OptionReader &o) {
  PetscFunctionBeginUser;
  PetscCall(o.integer("-load_steps", "number of load steps", steps, 1));
  PetscCall(o.integer("-load_max_cutbacks", "halvings of a failed load step before giving up",
                      max_cutbacks, 0));
  PetscCall(o.choice<bool>("-load_predictor",
                           "first guess of a load step under load control: secant extrapolation "
                           "of the last two converged states (a case with a temperature starts "
                           "along the path's tangent), or the last state",
                           {{"secant", true}, {"none", false}}, secant_predictor));
  PetscCall(o.choice<LoadControl>(
      "-load_control",
      "load: equal load steps (-load_steps of them); arclength: the load factor is an unknown, "
      "steps of adaptive arc length along the equilibrium path (through limit points)",
      {{"load", LoadControl::Load}, {"arclength", LoadControl::ArcLength}}, control));
  PetscCall(o.real("-load_max_factor", "arc-length: the run ends once the load factor passes it",
                   max_factor));
  {
    // -inf has no finite text: read as a string, "-inf" or a number.
    std::string s;
    PetscBool set;
    PetscCall(o.string("-load_min_factor",
                       "arc-length: the run ends once the load factor falls below it", "-inf", s,
                       &set));
    if (set && trim(s) != "-inf") {
      double v;
      PetscCheck(parse_double(s, v), o.comm(), PETSC_ERR_USER_INPUT,
                 "option -load_min_factor: '%s' is not a number (expected a finite real, or -inf)",
                 s.c_str());
      min_factor = v;
    }
  }
  PetscCall(o.integer("-arclength_target_its",
                      "arc-length: Newton iterations per step (until |F| < sqrt(rtol) |F_ref|) "
                      "the arc length adapts to",
                      arclength_target_its, 1));
  const std::string min_help = "arc-length: smallest arc length (0: the first arc length times " +
                               fmt(kArclengthMinFactor) + ")";
  const std::string max_help = "arc-length: largest arc length (0: the first arc length times " +
                               fmt(kArclengthMaxFactor) + ")";
  PetscCall(o.real("-arclength_min", min_help.c_str(), arclength_min));
  PetscCall(o.real("-arclength_max", max_help.c_str(), arclength_max));
  PetscCheck(arclength_min >= 0 && arclength_max >= 0 &&
                 (arclength_max == 0 || arclength_min <= arclength_max),
             o.comm(), PETSC_ERR_USER_INPUT,
             "options -arclength_min %g and -arclength_max %g: each must be positive (0: its "
             "default) and the minimum at most the maximum",
             arclength_min, arclength_max);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode BucklingSettings::read(OptionReader &o) {
  PetscFunctionBeginUser;
  PetscCall(o.integer("-buckling_modes",
                      "buckling: number of modes (smallest positive load factors)", modes, 1));
  PetscCall(o.string("-imperfection",
                     "output folder of an earlier buckling run: its mode (-imperfection_mode) "
                     "times -imperfection_amplitude is added to the rest shape",
                     "", imperfection));
  PetscCall(o.integer("-imperfection_mode", "mode of the imperfection (1: the first)",
                      imperfection_mode, 1));
  PetscCall(o.real("-imperfection_amplitude", "largest displacement of the imperfection (length)",
                   imperfection_amplitude));
  PetscCheck(imperfection.empty() || imperfection_amplitude != 0, o.comm(), PETSC_ERR_USER_INPUT,
             "option -imperfection %s needs -imperfection_amplitude a (the largest displacement "
             "of the imperfection, nonzero)",
             imperfection.c_str());
  PetscCheck(imperfection_amplitude == 0 || !imperfection.empty(), o.comm(), PETSC_ERR_USER_INPUT,
             "option -imperfection_amplitude needs -imperfection DIR (the output folder of a "
             "buckling run whose mode it scales)");
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode StabilitySettings::read(OptionReader &o) {
  PetscFunctionBeginUser;
  PetscCall(o.boolean("-stability_eigenvalue",
                      "report the tangent stiffness's eigenvalue nearest zero at every step (a "
                      "few solves with the step's factorization)",
                      lowest_eigenvalue));
  PetscCall(o.choice<Iterative>(
      "-stability_iterative",
      "without a factorization (the iterative and bddc paths: no inertia), the stability at "
      "every step from the tangent's lowest eigenvalues by LOBPCG or Jacobi-Davidson (SLEPc) "
      "with the path's preconditioner (0.2-2.5 times the cost of the step's linear solves: "
      "docs/SCALING.md); auto: with -load_control arclength only; true: under load control "
      "too (which can follow an unstable path, past a symmetric bifurcation, without knowing); "
      "false: no stability report there",
      {{"auto", Iterative::Auto}, {"true", Iterative::On}, {"false", Iterative::Off}}, iterative));
  PetscCall(o.integer("-stability_modes",
                      "-stability_iterative: how many lowest eigenvalues it computes (negative "
                      "eigenvalues are counted up to this number)",
                      modes, 1));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OutputSettings::read(OptionReader &o, const std::string &case_name) {
  std::vector<std::string> names;
  PetscFunctionBeginUser;
  PetscCall(o.string("-output", "output folder (solution.h5, solution.xdmf, summary.json)",
                     "results/" + case_name, dir));
  const std::string resultants_help =
      "write the stress resultants of every step to solution.h5 and solution.xdmf (" +
      std::to_string(kResultantValuesPerTriangle) +
      " values per triangle and step, more with sections: strains, curvatures, plies' stresses; "
      "the probes report them either way)";
  PetscCall(o.boolean("-output_resultants", resultants_help.c_str(), resultants));
  PetscCall(o.list("-output_fields",
                   "fields written with each step, e.g. moment,membrane_force (default all; "
                   "none: only the displacement; the probes report every field either way)",
                   fields));
  if (fields.size() == 1 && fields[0] == "all") fields.clear();
  PetscCall(o.integer("-output_every",
                      "write every k-th converged step to solution.h5 (the last step and the "
                      "steps at limit and bifurcation points always)",
                      every, 1));
  const std::string compression_help =
      "HDF5 deflate level of solution.h5's datasets (with byte shuffle), 0 (none) to " +
      std::to_string(kMaxCompression);
  PetscCall(o.integer("-output_compression", compression_help.c_str(), compression, 0));
  PetscCheck(compression <= kMaxCompression, o.comm(), PETSC_ERR_USER_INPUT,
             "option -output_compression: the level must be 0 to %d, got %d", kMaxCompression,
             compression);
  PetscCall(o.list("-probe", "probe names N (each with -probe_N x,y,z: a rest point)", names));
  probes.clear();
  for (const auto &p : names) {
    Probe probe{p, {0, 0, 0}};
    PetscBool set;
    const std::string name = "-probe_" + p;
    PetscCall(o.vec3(name.c_str(), "rest point of the probe", probe.point, &set));
    PetscCheck(set, o.comm(), PETSC_ERR_USER_INPUT,
               "option -probe names '%s' but %s x,y,z is missing", p.c_str(), name.c_str());
    probes.push_back(probe);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool OutputSettings::writes_field(const std::string &name) const {
  if (!resultants) return false;
  if (fields.empty()) return true;
  return std::find(fields.begin(), fields.end(), name) != fields.end();
}

std::string Reference::quantity_name() const {
  if (displacement()) return std::string("u_") + "xyz"[component];
  return field + "_" + "xyz"[component / 3] + "xyz"[component % 3];
}

PetscErrorCode Reference::read(OptionReader &o) {
  PetscFunctionBeginUser;
  PetscCall(o.string("-reference_probe",
                     "probe compared with a reference value at the end of the run", "", probe));
  PetscCall(o.choice<std::string>(
      "-reference_field",
      "the probe's quantity compared: its displacement, or its recovered or triangle's moment or "
      "membrane force",
      {{"displacement", "displacement"},
       {"moment_nodal", "moment_nodal"},
       {"membrane_force_nodal", "membrane_force_nodal"},
       {"moment", "moment"},
       {"membrane_force", "membrane_force"}},
      field));
  const std::vector<std::pair<const char *, int>> vec = {{"x", 0}, {"y", 1}, {"z", 2}};
  const std::vector<std::pair<const char *, int>> ten = {{"xx", 0}, {"xy", 1}, {"xz", 2},
                                                         {"yx", 3}, {"yy", 4}, {"yz", 5},
                                                         {"zx", 6}, {"zy", 7}, {"zz", 8}};
  if (!displacement()) component = -1; // a tensor's component has no default
  PetscCall(o.choice<int>("-reference_component",
                          displacement() ? "the displacement component compared"
                                         : "the tensor component of -reference_field compared",
                          displacement() ? vec : ten, component));
  PetscCheck(component >= 0, o.comm(), PETSC_ERR_USER_INPUT,
             "option -reference_component: -reference_field %s is a tensor: give its component "
             "(xx, xy, xz, yx, yy, yz, zx, zy, zz)",
             field.c_str());
  PetscCall(o.real("-reference_value", "the reference value of the quantity", value));
  PetscCall(o.string("-reference_source", "where the reference value comes from", "", source));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode RunSettings::read(OptionReader &o) {
  PetscFunctionBeginUser;
  PetscCall(o.string("-restart",
                     "continue from the last converged step of an earlier run's output folder "
                     "(same mesh)",
                     "", restart));
  PetscCall(o.real("-memory_limit", "memory the run may use per machine, in GB (0: MemAvailable)",
                   memory_limit,
                   RealCheck::non_negative("the memory limit must be positive (GB per machine; "
                                           "0: what the machine has available)")));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SolverSettings::read(OptionReader &o) {
  PetscFunctionBeginUser;
  const std::string path_help =
      "linear solver: auto (direct while its predicted factor fits the memory and the "
      "solve-time model does not predict the iterative path faster, or a nonlinear analysis "
      "needs its inertia; else iterative), direct (MUMPS Cholesky or LU), iterative (Krylov with "
      "algebraic multigrid), bddc (Krylov with domain decomposition, one subdomain per rank: "
      "PCBDDC); -ksp_type and -pc_type override it";
  PetscCall(o.choice<SolverPath>("-solver", path_help.c_str(),
                                 {{"auto", SolverPath::Auto},
                                  {"direct", SolverPath::Direct},
                                  {"iterative", SolverPath::Iterative},
                                  {"bddc", SolverPath::Bddc}},
                                 path));
  PetscCall(o.boolean("-solver_factor_reuse",
                      "direct path: solve with GMRES preconditioned by the last factorization "
                      "while it converges quickly, refactor when not",
                      factor_reuse));
  PetscCall(o.integer("-solver_reuse_max_its",
                      "factor reuse: refactor after a solve that took more Krylov iterations",
                      reuse_max_its, 1));
  const std::string reuse_help =
      "iterative and bddc paths: keep the preconditioner's setup (multigrid hierarchy, BDDC "
      "factorizations) from the first Newton iteration of a load step while the Krylov solves "
      "reduce the residual at least 1/" +
      fmt(kPcReuseSlowdown) +
      " as fast per iteration, set it up afresh when not (-snes_lag_preconditioner replaces it)";
  PetscCall(o.boolean("-solver_pc_reuse", reuse_help.c_str(), pc_reuse));
  // Not given: auto's solve-time model, which -help shows as -1.
  const std::string max_help =
      "auto: the largest problem solved directly, instead of the solve-time model's choice (0: "
      "no bound but the memory)";
  PetscBool given = PETSC_FALSE;
  PetscCall(o.real("-solver_direct_max_unknowns", max_help.c_str(), direct_max_unknowns,
                   RealCheck::any(), &given));
  PetscCheck(!given || direct_max_unknowns >= 0, o.comm(), PETSC_ERR_USER_INPUT,
             "option -solver_direct_max_unknowns: %s is negative (expected a number of unknowns "
             ">= 0, 0 for no bound but the memory)",
             fmt(direct_max_unknowns).c_str());
  if (!given) direct_max_unknowns = -1;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode AccuracySettings::read(OptionReader &o) {
  PetscFunctionBeginUser;
  std::string s;
  PetscBool set = PETSC_FALSE;
  PetscCall(o.string("-accuracy",
                     "relative error wanted on every probe: solve on finer meshes of the .geo "
                     "(adaptive by default; a .msh: its triangles split) until the Richardson "
                     "estimate is below it",
                     "0", s, &set));
  if (set) {
    double v;
    PetscCheck(parse_double(s, v), o.comm(), PETSC_ERR_USER_INPUT,
               "option -accuracy: '%s' is not a number (expected a relative error such as 1e-3)",
               s.c_str());
    PetscCheck(v > 0 && v < 1, o.comm(), PETSC_ERR_USER_INPUT,
               "option -accuracy: the target must be a relative error in (0, 1), such as 1e-3; "
               "got %s",
               fmt(v).c_str());
    target = v;
  }
  const std::string refine_help = "accuracy: factor by which the mesh size shrinks from one mesh "
                                  "to the next (" +
                                  fmt(refine) + "; 1.4 for a gentler growth of the cost)";
  PetscCall(o.real("-accuracy_refine", refine_help.c_str(), refine,
                   {[](double v) { return v > 1 && v <= 4; },
                    "the refinement factor must lie in (1, 4] (2 halves h, 1.4 is gentler)"}));
  PetscCall(o.boolean("-accuracy_adapt",
                      "accuracy: refine where the error estimate says (a size field for gmsh) "
                      "instead of everywhere",
                      adapt));
  PetscCall(o.real("-accuracy_max_unknowns",
                   "accuracy: the largest mesh (unknowns) the loop may solve (0: the largest "
                   "whose predicted memory fits)",
                   max_unknowns,
                   RealCheck::non_negative("must be positive (0: from the memory estimate)")));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The PETSc options of the solver policy, in one place: the paths' choice (-ksp_type, -pc_type),
// the Newton line search and lag, MUMPS's inertia and workspace controls (plain, and under the
// buckling eigensolver's "st_" prefix), and the BoomerAMG, BDDC and field-split defaults
// thinshell sets (the solver layer refuses a default for an option not listed here: the user's
// value would be overwritten unseen).
const std::vector<const char *> &PetscChoices::names() {
  static const std::vector<const char *> n = {"-ksp_type",
                                              "-pc_type",
                                              "-snes_linesearch_type",
                                              "-snes_lag_preconditioner",
                                              "-mat_mumps_icntl_13",
                                              "-mat_mumps_icntl_14",
                                              "-st_mat_mumps_icntl_14",
                                              "-pc_hypre_boomeramg_relax_type_all",
                                              "-pc_hypre_boomeramg_cycle_type",
                                              "-pc_bddc_dirichlet_pc_factor_mat_solver_type",
                                              "-pc_bddc_neumann_pc_factor_mat_solver_type",
                                              "-pc_fieldsplit_type",
                                              "-fieldsplit_u_pc_type",
                                              "-fieldsplit_u_mg_levels_ksp_chebyshev_esteig",
                                              "-fieldsplit_u_pc_gamg_threshold",
                                              "-fieldsplit_u_pc_gamg_reuse_interpolation",
                                              "-fieldsplit_u_pc_gamg_use_sa_esteig",
                                              "-mat_product_clear",
                                              "-fieldsplit_r_pc_type",
                                              "-fieldsplit_r_pc_sor_local_symmetric"};
  return n;
}

std::string PetscChoices::value(const std::string &name) const {
  auto it = values.find(name);
  return it == values.end() ? std::string() : it->second;
}

// Without marking any option used (an option nobody reads stays an error, check_unused_options):
// the unused ones from PetscOptionsLeftGet, the few already read (by PETSc's start-up) as PETSc
// reads them.
PetscErrorCode PetscChoices::read() {
  PetscInt n;
  char **left_names, **left_values;
  PetscFunctionBeginUser;
  values.clear();
  std::map<std::string, std::string> left;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &left_names, &left_values));
  for (PetscInt i = 0; i < n; ++i)
    left[left_names[i][0] == '-' ? left_names[i] + 1 : left_names[i]] =
        left_values[i] ? left_values[i] : "";
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &left_names, &left_values));
  for (const char *name : names()) {
    auto it = left.find(name + 1);
    if (it != left.end()) {
      values[name] = it->second;
      continue;
    }
    PetscBool used = PETSC_FALSE;
    PetscCall(PetscOptionsUsed(nullptr, name + 1, &used));
    if (!used) continue;
    char buf[PETSC_MAX_PATH_LEN] = "";
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsGetString(nullptr, nullptr, name, buf, sizeof buf, &set));
    if (set) values[name] = buf;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
