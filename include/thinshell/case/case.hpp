// The validated settings of a load case, read from the PETSc options database (a load case is a
// YAML file of PETSc options; the command line overrides it). One struct per concern; each reads
// and checks its own options (its read(), src/case/settings.cpp, in the order of this file):
// the option's name, help, default and range stand together there. read_case is the list of
// those calls and the checks across structs. `thinshell -help` prints every option.
#pragma once

#include "thinshell/mesh/local_mesh.hpp"

#include <array>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace thinshell {

class OptionReader; // src/case/options.hpp

/// A named alternative of an option whose alternatives a layer above registers (the bending
/// models: include/thinshell/model/bending.hpp), as read_case takes them.
struct OptionChoice {
  std::string name, description;
};

using Vec3 = std::array<double, 3>;

enum class HingeEnergyKind { Shells, Willmore, Cloth };
enum class MembraneModel { StVK, Linear, None };

/// A file name's extension, lower case, with its dot (".msh"); "" when it has none.
std::string file_extension(const std::string &path);

struct MeshSettings {
  std::string file;    ///< -mesh_file, resolved against the case file's folder
  double size = 0.0;   ///< -mesh_size (0: as the .geo says)
  bool view = false;   ///< -mesh_view
  std::string convert; ///< -mesh_convert: write the mesh file for parallel input and exit
  PartitionMethod partition = PartitionMethod::Metis; ///< -partition
  PetscErrorCode read(OptionReader &o);
};

struct ModelSettings {
  /// Small-deflection theory (-model_linear) holds while |w| is at most this fraction of t and
  /// the normals turn by at most kLinearMaxRotation radians (the advice warns beyond).
  static constexpr double kLinearMaxDeflection = 0.1;
  static constexpr double kLinearMaxRotation = 0.05;
  std::string bending = "morley"; ///< -model_bending, a registered name (morley: right on any mesh)
  HingeEnergyKind hinge_energy = HingeEnergyKind::Shells; ///< -model_hinge_energy
  MembraneModel membrane = MembraneModel::StVK;           ///< -model_membrane
  bool linear = false; ///< -model_linear: one linear solve about the rest state
  PetscErrorCode read(OptionReader &o, const std::vector<OptionChoice> &bending_models);
};

/// The default section: every triangle no -section_GROUP names.
struct Material {
  double E = 1.0, nu = 0.3, thickness = 0.01; ///< -material_E, _nu, _thickness
  double alpha = 0;       ///< -material_alpha: thermal expansion (needed under a temperature)
  bool alpha_set = false; ///< -material_alpha given
  PetscErrorCode read(OptionReader &o);
};

/// A named material (-material_NAME_KEY): isotropic (E, nu, alpha) or an orthotropic ply (E1, E2,
/// G12, nu12, alpha1, alpha2 in its axes, and strengths Xt, Xc, Yt, Yc, S, the Tsai-Wu
/// interaction f12 for the failure index).
struct NamedMaterial {
  static constexpr const char *kIsotropicKeys[] = {"E", "nu", "alpha"};
  static constexpr const char *kOrthotropicKeys[] = {"E1", "E2", "G12", "nu12", "alpha1", "alpha2",
                                                     "Xt", "Xc", "Yt",  "Yc",   "S",      "f12"};
  std::string name;
  bool orthotropic = false;
  double E = 0, nu = 0, alpha = 0;
  double E1 = 0, E2 = 0, G12 = 0, nu12 = 0, alpha1 = 0, alpha2 = 0;
  double Xt = 0, Xc = 0, Yt = 0, Yc = 0, S = 0;
  double f12 = std::numeric_limits<double>::quiet_NaN();
  bool alpha_set = false; ///< alpha (isotropic) or alpha1 and alpha2 given
  bool strengths = false; ///< Xt, Xc, Yt, Yc and S given
  PetscErrorCode read(OptionReader &o, const std::vector<std::string> &keys);
};

/// The section of a physical surface group (-section_GROUP_KEY): homogeneous (thickness,
/// material) or a laminate (plies bottom to top: materials, thicknesses, angles in degrees about
/// the normal from the orientation projected onto each triangle), and its own temperature.
struct Section {
  static constexpr const char *kKeys[] = {"ply_thickness", "ply_angle",  "temperature_gradient",
                                          "thickness",     "material",   "plies",
                                          "orientation",   "temperature"}; ///< longest first
  std::string group;
  double thickness = 0;
  std::string material;
  std::vector<std::string> plies;
  std::vector<double> ply_thickness, ply_angle;
  Vec3 orientation{1, 0, 0};
  bool orientation_set = false;
  double temperature = 0, temperature_gradient = 0;
  bool temperature_set = false, gradient_set = false;
  bool laminate() const { return !plies.empty(); }
  PetscErrorCode read(OptionReader &o, const std::vector<std::string> &keys);
};

/// The named materials and the sections, found among the options given (-material_NAME_KEY,
/// -section_GROUP_KEY) and checked against each other (src/case/sections.cpp).
struct Sections {
  std::vector<NamedMaterial> materials;
  std::vector<Section> sections;
  const NamedMaterial *material(const std::string &name) const;
  PetscErrorCode read(OptionReader &o);
};

struct Supports {
  std::vector<std::string> clamped, pinned;           ///< -bc_clamped, -bc_pinned
  std::vector<std::string> fix[3];                    ///< -bc_fix_x, _y, _z
  std::vector<std::string> symmetry[3];               ///< -bc_symmetry_x, _y, _z
  std::vector<std::pair<std::string, Vec3>> displace; ///< -bc_displace G, -bc_displace_G u
  PetscErrorCode read(OptionReader &o);
};

struct Loads {
  double temperature = 0.0;          ///< -load_temperature: uniform change dT (every section)
  double temperature_gradient = 0.0; ///< -load_temperature_gradient: top minus bottom
  double pressure = 0.0;             ///< -load_pressure
  Vec3 traction{0, 0, 0};            ///< -load_traction
  std::vector<std::pair<std::string, Vec3>> force;    ///< -load_force G, -load_force_G f
  std::vector<std::pair<std::string, double>> moment; ///< -load_moment G, -load_moment_G m
  bool any() const;
  PetscErrorCode read(OptionReader &o);
};

enum class LoadControl { Load, ArcLength };
enum class AnalysisKind { Static, Buckling };

struct StepSettings {
  /// Arc-length's bounds when not given: these times the first arc length.
  static constexpr double kArclengthMinFactor = 1e-4, kArclengthMaxFactor = 1e4;
  int steps = 1;                ///< -load_steps (arc-length: the maximum number of steps)
  int max_cutbacks = 8;         ///< -load_max_cutbacks
  bool secant_predictor = true; ///< -load_predictor secant|none
  LoadControl control = LoadControl::Load; ///< -load_control load|arclength
  double max_factor = 1.0;                 ///< -load_max_factor: arc-length ends past it
  double min_factor = -std::numeric_limits<double>::infinity(); ///< -load_min_factor
  int arclength_target_its = 3; ///< -arclength_target_its: Newton iterations a step aims at
  double arclength_min = 0;     ///< -arclength_min (0: kArclengthMinFactor times the first)
  double arclength_max = 0;     ///< -arclength_max (0: kArclengthMaxFactor times the first)
  PetscErrorCode read(OptionReader &o);
};

/// Linear buckling (-analysis buckling) and imperfections taken from a buckling run.
struct BucklingSettings {
  int modes = 4;                     ///< -buckling_modes
  std::string imperfection;          ///< -imperfection DIR: a buckling run's output folder
  int imperfection_mode = 1;         ///< -imperfection_mode k (1-based)
  double imperfection_amplitude = 0; ///< -imperfection_amplitude a (length)
  PetscErrorCode read(OptionReader &o);
};

/// Stability along the path.
struct StabilitySettings {
  bool lowest_eigenvalue = true; ///< -stability_eigenvalue: the eigenvalue nearest 0 per step
  /// -stability_iterative: without a factorization (iterative, bddc), the lowest eigenvalues of
  /// the tangent by LOBPCG or Jacobi-Davidson at every step; auto: with arc-length only.
  enum class Iterative { Auto, On, Off } iterative = Iterative::Auto;
  int modes = 3; ///< -stability_modes: how many lowest eigenvalues (negatives counted up to it)
  PetscErrorCode read(OptionReader &o);
};

struct Probe {
  std::string name;
  Vec3 point;
};

struct OutputSettings {
  /// The values each triangle writes per step with -output_resultants (Model::fields).
  static constexpr int kResultantValuesPerTriangle = 38;
  std::string dir; ///< -output (default results/<case name>)
  std::vector<Probe> probes;
  bool resultants = true; ///< -output_resultants: write the per-triangle resultant fields
  /// -output_fields: the fields written with each step (empty: all the model has; "none": only
  /// the displacement and what a restart needs). The model checks the names (Model::setup).
  std::vector<std::string> fields;
  int every = 1; ///< -output_every k: write every k-th converged step (the last and events too)
  static constexpr int kMaxCompression = 9;
  int compression = 0; ///< -output_compression level: HDF5 deflate (with shuffle), 0: none
  /// Whether field `name` is written with each step.
  bool writes_field(const std::string &name) const;
  PetscErrorCode read(OptionReader &o, const std::string &case_name);
};

/// A reference value to compare one probe component with at the end of the run.
struct Reference {
  std::string probe; ///< -reference_probe
  /// -reference_field: "displacement" or a field the probes report ("moment_nodal",
  /// "membrane_force_nodal", "moment", "membrane_force"): the compared quantity's field.
  std::string field = "displacement";
  /// -reference_component: x|y|z for the displacement (0, 1, 2), xx|xy|..|zz for a tensor
  /// (3 i + j).
  int component = 2;
  double value = 0.0; ///< -reference_value
  std::string source; ///< -reference_source: where the value comes from (free text)
  /// The command-line option that changes the case the case file's value was given for (its
  /// loads, materials, sections, supports or imperfection): the value is then not compared. ""
  /// when it applies (or -reference_value is on the command line too).
  std::string changed_by;
  bool active() const { return !probe.empty(); }
  bool displacement() const { return field == "displacement"; }
  /// "u_z", "moment_nodal_yy": the quantity's name in messages.
  std::string quantity_name() const;
  PetscErrorCode read(OptionReader &o);
};

/// How the run starts and what it may use.
struct RunSettings {
  std::string restart;       ///< -restart DIR: continue from the last converged step saved there
  double memory_limit = 0.0; ///< -memory_limit GB per machine (0: MemAvailable of /proc/meminfo)
  PetscErrorCode read(OptionReader &o);
};

enum class SolverPath { Auto, Direct, Iterative, Bddc };

/// The linear-solver policy (src/solver/linear_solver.cpp); PETSc's -ksp_* / -pc_* options
/// override whatever it chooses.
struct SolverSettings {
  /// The iterative paths keep a preconditioner's setup while a solve's convergence rate (decades
  /// per iteration) stays above the rate right after the setup divided by this.
  static constexpr double kPcReuseSlowdown = 1.5;
  SolverPath path = SolverPath::Auto; ///< -solver auto|direct|iterative|bddc
  bool factor_reuse = true; ///< -solver_factor_reuse: direct path, a Krylov method on the last
                            ///< factor while it converges quickly
  int reuse_max_its = 5;    ///< -solver_reuse_max_its: refactor after a solve that took more
  bool pc_reuse = true;     ///< -solver_pc_reuse: iterative and bddc paths, the preconditioner's
                            ///< setup kept within a load step while it converges as fast
  /// -solver_direct_max_unknowns (0: memory only; -1, not given: auto's solve-time model)
  double direct_max_unknowns = -1;
  PetscErrorCode read(OptionReader &o);
};

/// Accuracy on demand (-accuracy tol): the refine-and-estimate loop over whole runs
/// (src/app/accuracy.cpp).
struct AccuracySettings {
  double target = 0; ///< -accuracy: relative error wanted on every probe (0: off)
  /// -accuracy_refine: factor by which the mesh size shrinks from mesh to mesh (adaptive: the
  /// square root of the growth of the triangle count) until the estimate chooses the next.
  double refine = 2;
  double max_unknowns = 0; ///< -accuracy_max_unknowns (0: the largest that fits in memory)
  /// -accuracy_adapt: refine where the error estimate says (gmsh remeshes the .geo with a size
  /// field from it) instead of everywhere.
  bool adapt = true;
  bool active() const { return target > 0; }
  PetscErrorCode read(OptionReader &o);
};

/// What the user gave of the PETSc options that thinshell's solver policy consults or gives a
/// default for, recorded once by read_case from the options database (the case file and the
/// command line), so that the solver and analysis layers never probe the database themselves.
struct PetscChoices {
  /// Every option recorded: the solver layer asks given() and value() of these only.
  static const std::vector<const char *> &names();
  std::map<std::string, std::string> values; ///< the given ones: name -> value ("" when bare)
  bool given(const std::string &name) const { return values.count(name) > 0; }
  /// Its value ("" when not given).
  std::string value(const std::string &name) const;
  /// -ksp_type or -pc_type given: PETSc's options choose the linear solver.
  bool user_solver() const { return given("-ksp_type") || given("-pc_type"); }
  PetscErrorCode read();
};

struct Case {
  std::string file;                             ///< the case YAML ("" when none)
  std::string name;                             ///< case file name without .yaml
  AnalysisKind analysis = AnalysisKind::Static; ///< -analysis static|buckling
  BucklingSettings buckling;
  StabilitySettings stability;
  MeshSettings mesh;
  ModelSettings model;
  Material material;
  Sections sections;
  Supports bc;
  Loads load;
  StepSettings steps;
  OutputSettings output;
  Reference reference;
  RunSettings run;
  SolverSettings solver;
  AccuracySettings accuracy;
  PetscChoices petsc;
};

/// Insert the case file (YAML) into the options database, below the command line: options on the
/// command line (argc, argv without the case file) override the file's. Collective.
/// (src/case/case_file.cpp)
PetscErrorCode insert_case_file(MPI_Comm comm, const std::string &case_file, int argc, char **argv);

/// Read and validate every thinshell option (printing them all under -help). Collective.
/// `argc, argv` are the command line, used to tell paths given there (resolved against the
/// working directory) from paths in the case file (resolved against the case file's folder).
/// `bending_models`: the names -model_bending may take, with their descriptions for -help.
PetscErrorCode read_case(MPI_Comm comm, const std::string &case_file, int argc, char **argv,
                         const std::vector<OptionChoice> &bending_models, Case &c);

/// Error on any option left unused whose name starts with one of thinshell's prefixes (a typo);
/// when `all` is set, on any unused option at all, except those starting with `defer` (options
/// that PETSc reads only later, e.g. "mat_" for the factorization's). The SLEPc options of the
/// stability check (-stability_eps_*, _st_, _bv_, _ds_) are left alone unless `all` is set and
/// `stability_later` is not (the check reads them at the first step). Collective.
PetscErrorCode check_unused_options(MPI_Comm comm, bool all, const char *defer = nullptr,
                                    bool stability_later = false);

const char *to_string(HingeEnergyKind m);
const char *to_string(MembraneModel m);
const char *to_string(LoadControl m);
const char *to_string(AnalysisKind m);
const char *to_string(SolverPath m);

} // namespace thinshell
