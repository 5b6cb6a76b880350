// The validated settings of a load case, read from the PETSc options database (a load case is a
// YAML file of PETSc options; the command line overrides it).
#pragma once

#include "thinshell/mesh/local_mesh.hpp"

#include <array>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace thinshell {

enum class BendingModel { Hinge, Midedge, Morley, None };

/// The bending models, chosen by name with -model_bending: one line each in bending_models()
/// (src/case/case.cpp), with the stencil data the mesh layer must distribute for it and the
/// description -help shows.
struct BendingModelInfo {
  const char *name;
  BendingModel model;
  bool flaps; ///< needs each triangle's three neighbours (triangle-based models, and the hinge
              ///< model's curvature field)
  bool edges; ///< has one unknown per edge
  const char *description;
};
const std::vector<BendingModelInfo> &bending_models();
const BendingModelInfo &bending_model_info(BendingModel m);
enum class HingeEnergyKind { Shells, Willmore, Cloth };
enum class MembraneModel { StVK, Linear, None };

struct MeshSettings {
  std::string file;  ///< -mesh_file, resolved against the case file's folder
  double size = 0.0; ///< -mesh_size (0: as the .geo says)
  bool view = false; ///< -mesh_view
  PartitionMethod partition = PartitionMethod::Metis; ///< -partition
};

struct ModelSettings {
  BendingModel bending = BendingModel::Morley; ///< -model_bending (morley: right on any mesh)
  HingeEnergyKind hinge_energy = HingeEnergyKind::Shells;
  MembraneModel membrane = MembraneModel::StVK;
  bool linear = false; ///< -model_linear: one linear solve about the rest state
};

struct Material {
  double E = 1.0, nu = 0.3, thickness = 0.01;
};

using Vec3 = std::array<double, 3>;

struct Supports {
  std::vector<std::string> clamped, pinned;
  std::vector<std::string> fix[3];                    ///< -bc_fix_x, _y, _z
  std::vector<std::string> symmetry[3];               ///< -bc_symmetry_x, _y, _z
  std::vector<std::pair<std::string, Vec3>> displace; ///< -bc_displace G, -bc_displace_G u
};

struct Loads {
  double pressure = 0.0;
  Vec3 traction{0, 0, 0};
  std::vector<std::pair<std::string, Vec3>> force;    ///< -load_force G, -load_force_G f
  std::vector<std::pair<std::string, double>> moment; ///< -load_moment G, -load_moment_G m
  bool any() const;
};

enum class LoadControl { Load, ArcLength };
enum class AnalysisKind { Static, Buckling };

struct StepSettings {
  int steps = 1;                ///< -load_steps (arc-length: the maximum number of steps)
  int max_cutbacks = 8;         ///< -load_max_cutbacks
  bool secant_predictor = true; ///< -load_predictor secant|none
  LoadControl control = LoadControl::Load; ///< -load_control load|arclength
  double max_factor = 1.0;                 ///< -load_max_factor: arc-length ends past it
  double min_factor = -std::numeric_limits<double>::infinity(); ///< -load_min_factor
  int arclength_target_its = 3; ///< -arclength_target_its: Newton iterations a step aims at
  double arclength_min = 0;     ///< -arclength_min (0: the first arc length / 1000)
  double arclength_max = 0;     ///< -arclength_max (0: 100 times the first arc length)
};

/// Linear buckling (-analysis buckling) and imperfections taken from a buckling run.
struct BucklingSettings {
  int modes = 4;                     ///< -buckling_modes
  std::string imperfection;          ///< -imperfection DIR: a buckling run's output folder
  int imperfection_mode = 1;         ///< -imperfection_mode k (1-based)
  double imperfection_amplitude = 0; ///< -imperfection_amplitude a (length)
};

/// Stability along the path.
struct StabilitySettings {
  bool lowest_eigenvalue = true; ///< -stability_eigenvalue: the eigenvalue nearest 0 per step
  /// -stability_iterative: without a factorization (iterative, bddc), the lowest eigenvalues of
  /// the tangent by LOBPCG or Jacobi-Davidson at every step; auto: with arc-length only.
  enum class Iterative { Auto, On, Off } iterative = Iterative::Auto;
  int modes = 3; ///< -stability_modes: how many lowest eigenvalues (negatives counted up to it)
};

struct Probe {
  std::string name;
  Vec3 point;
};

struct OutputSettings {
  std::string dir; ///< -output (default results/<case name>)
  std::vector<Probe> probes;
  bool resultants = true; ///< -output_resultants: write the per-triangle resultant fields
};

/// A reference value to compare one probe component with at the end of the run.
struct Reference {
  std::string probe;  ///< -reference_probe
  int component = 2;  ///< -reference_component x|y|z
  double value = 0.0; ///< -reference_value
  std::string source; ///< -reference_source: where the value comes from (free text)
  bool active() const { return !probe.empty(); }
};

/// How the run starts and what it may use.
struct RunSettings {
  std::string restart;       ///< -restart DIR: continue from the last converged step saved there
  double memory_limit = 0.0; ///< -memory_limit GB per machine (0: MemAvailable of /proc/meminfo)
};

enum class SolverPath { Auto, Direct, Iterative, Bddc };

/// The linear-solver policy (src/solver/linear_solver.cpp); PETSc's -ksp_* / -pc_* options
/// override whatever it chooses.
struct SolverSettings {
  SolverPath path = SolverPath::Auto; ///< -solver auto|direct|iterative|bddc
  bool factor_reuse = true; ///< -solver_factor_reuse: direct path, a Krylov method on the last
                            ///< factor while it converges quickly
  int reuse_max_its = 5;    ///< -solver_reuse_max_its: refactor after a solve that took more
  bool pc_reuse = true;     ///< -solver_pc_reuse: iterative and bddc paths, the preconditioner's
                            ///< setup kept within a load step while it converges as fast
  /// -solver_direct_max_unknowns (0: memory only; -1, not given: auto's own, LinearSolver)
  double direct_max_unknowns = -1;
};

/// Accuracy on demand (-accuracy tol): the refine-and-estimate loop over whole runs
/// (src/app/accuracy.cpp).
struct AccuracySettings {
  double target = 0;       ///< -accuracy: relative error wanted on every probe (0: off)
  double refine = 2;       ///< -accuracy_refine: factor by which h shrinks from mesh to mesh
  double max_unknowns = 0; ///< -accuracy_max_unknowns (0: the largest that fits in memory)
  bool active() const { return target > 0; }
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
  Supports bc;
  Loads load;
  StepSettings steps;
  OutputSettings output;
  Reference reference;
  RunSettings run;
  SolverSettings solver;
  AccuracySettings accuracy;
};

/// Insert the case file (YAML) into the options database, below the command line: options on the
/// command line (argc, argv without the case file) override the file's. Collective.
PetscErrorCode insert_case_file(MPI_Comm comm, const std::string &case_file, int argc, char **argv);

/// Read and validate every thinshell option (printing them all under -help). Collective.
/// `argc, argv` are the command line, used to tell paths given there (resolved against the
/// working directory) from paths in the case file (resolved against the case file's folder).
PetscErrorCode read_case(MPI_Comm comm, const std::string &case_file, int argc, char **argv,
                         Case &c);

/// Error on any option left unused whose name starts with one of thinshell's prefixes (a typo);
/// when `all` is set, on any unused option at all, except those starting with `defer` (options
/// that PETSc reads only later, e.g. "mat_" for the factorization's). The SLEPc options of the
/// stability check (-stability_eps_*, _st_, _bv_, _ds_) are left alone unless `all` is set and
/// `stability_later` is not (the check reads them at the first step). Collective.
PetscErrorCode check_unused_options(MPI_Comm comm, bool all, const char *defer = nullptr,
                                    bool stability_later = false);

const char *to_string(BendingModel m);
const char *to_string(HingeEnergyKind m);
const char *to_string(MembraneModel m);
const char *to_string(LoadControl m);
const char *to_string(AnalysisKind m);
const char *to_string(SolverPath m);

} // namespace thinshell
