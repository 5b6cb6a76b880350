// Results on disk: solution.h5 (rest coordinates, triangles, displacement and the fields of every
// converged load step, in gmsh node order and triangle tag order), solution.xdmf (opens in
// ParaView; the load steps are its time series) and summary.json. Every file is written
// atomically (temporary name, then rename).
#pragma once

#include "thinshell/case/case.hpp"
#include "thinshell/io/field.hpp"
#include "thinshell/mesh/local_mesh.hpp"

#include <petscvec.h>

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace thinshell {

struct ProbeResult {
  std::string name;
  Vec3 point;        ///< requested rest point
  Vec3 displacement; ///< interpolated on the nearest triangle
  double distance = std::numeric_limits<double>::quiet_NaN(); ///< of the point from the rest
                                                              ///< surface (NaN: not known)
  /// The probe fields (Field::probe) of the triangle under the point: (name, its values), e.g.
  /// "moment" and "membrane_force" (9 values, a 3 x 3 tensor row by row).
  std::vector<std::pair<std::string, std::vector<double>>> cells = {};
};

struct StepRecord {
  double load_factor = 0;
  bool converged = false;
  int newton_iterations = 0;
  double energy = 0; ///< total potential energy (NaN when not defined)
  /// f.u: the loads' work per unit load factor at this state, minus the energy's derivative in
  /// the load factor at fixed u (loads whose potential is linear in it); NaN without a potential,
  /// for linear models, and where prescribed displacements scale with the load.
  double load_work = std::numeric_limits<double>::quiet_NaN();
  double increment = std::numeric_limits<double>::quiet_NaN();     ///< load factor step that led
                                                                   ///< here (after cutbacks)
  double residual_norm = std::numeric_limits<double>::quiet_NaN(); ///< |F| of the saved state
  /// Negative eigenvalues of the tangent stiffness on the free dofs (inertia of its symmetric
  /// factorization), -1 when not available (iterative or unsymmetric solver).
  int negative_eigenvalues = -1;
  /// The tangent stiffness's eigenvalue nearest zero (free dofs), NaN when not computed.
  double lowest_eigenvalue = std::numeric_limits<double>::quiet_NaN();
  /// Arc-length continuation: the arc length of the step that led here, and the one the next
  /// step starts with (NaN under load control).
  double arc_length = std::numeric_limits<double>::quiet_NaN();
  double arc_length_next = std::numeric_limits<double>::quiet_NaN();
  /// Arc-length: dlambda/ds of the path's tangent at this state (its sign says whether the load
  /// rises along the path); NaN under load control.
  double load_rate = std::numeric_limits<double>::quiet_NaN();
  /// The error estimate of the resultants (assembly/recovery.hpp): the energy norm of the
  /// recovered minus the raw resultants, and that over the resultants' norm.
  double error_estimate = std::numeric_limits<double>::quiet_NaN();
  double error_estimate_relative = std::numeric_limits<double>::quiet_NaN();
  std::vector<ProbeResult> probes;
  /// Further members of this step's object in summary.json: (key, raw JSON value).
  std::vector<std::pair<std::string, std::string>> json;
  /// The fields of this state (the stress resultants) for ResultWriter::write_step; dropped once
  /// the step is written (summary.json keeps only the probes' values).
  std::shared_ptr<const std::vector<Field>> fields;
};

struct Timing {
  double setup_s = 0, assembly_s = 0, solve_s = 0, total_s = 0;
};

/// Everything summary.json says besides the steps.
struct SummaryInfo {
  std::string case_name;
  int ranks = 1;
  PetscInt vertices = 0, triangles = 0, hinges = 0, unknowns = 0;
  bool converged = false;
  std::string message;        ///< why a run failed ("" when it converged)
  bool interrupted = false;   ///< stopped by SIGINT or SIGTERM (message says which)
  std::string restarted_from; ///< -restart folder ("" when none)
  Timing timing;
  std::vector<std::pair<std::string, double>> extra; ///< further numbers, e.g. reference values
  /// Further top-level members of summary.json, (key, raw JSON value), written in this order
  /// after "timing" (e.g. "analysis", "solver", "events", "buckling", "warnings").
  std::vector<std::pair<std::string, std::string>> sections;
};

/// Writes the results of one run into a folder. Collective on the mesh's communicator; only rank
/// 0 touches files. Displacements are gathered to rank 0 in gmsh node order, so that the files are
/// the same for any number of ranks. The layout of solution.h5, solution.xdmf and summary.json
/// is written once, in docs/guide/output.md; every file is written under "<name>.tmp" and
/// renamed.
class ResultWriter {
public:
  /// What HDF5 adds to a file per dataset besides its data (object header, links), bounded.
  static constexpr std::uint64_t kH5BytesPerDataset = 4096;
  /// Its typical value, for estimates (measured: about 600 bytes with the step's attributes).
  static constexpr std::uint64_t kH5TypicalBytesPerDataset = 1024;
  /// Create (or reuse) the folder, check that it can be written, and write the rest geometry
  /// (solution.h5 and solution.xdmf with no steps; a summary.json left by an earlier run is
  /// removed, so the folder never pairs new results with an old summary).
  /// An unwritable folder is a PETSc user error (PETSC_ERR_USER_INPUT) on every rank that names
  /// it and the reason. The mesh must outlive the writer.
  PetscErrorCode open(const LocalMesh &mesh, const std::string &dir);
  /// Append one converged load step (step.converged must be true): u is the displacement Vec
  /// with the mesh's owned vertices as its local part, in local order (3 * num_owned values:
  /// ux, uy, uz of owned vertex 0, 1, ...; block size 3), followed with edge unknowns by the
  /// rotations of the owned edges (num_owned_edges values); step.fields (may be null) are the
  /// step's fields, the same names on every rank, each with its values for this rank's
  /// triangles (Cell) or owned vertices (Node). The step is written into the shadow of
  /// solution.h5 (solution.h5.tmp: the file as it was before the last append, brought up to
  /// date), which then replaces it atomically; solution.h5 is whole at every instant and an
  /// append costs the step's size, not the file's. solution.xdmf is rewritten.
  /// `vectors` are further state vectors of the step (the same layout as u), written as
  /// /steps/<k>/<name> (nv x 3) and, with edge unknowns, /steps/<k>/<name>_edge.
  PetscErrorCode write_step(const StepRecord &step, Vec u,
                            const std::vector<std::pair<std::string, Vec>> &vectors = {});
  /// (Re)write summary.json with all steps written so far (converged or not; its members:
  /// docs/guide/output.md). Numbers round-trip exactly (shortest of %.15g..%.17g that reads back
  /// the same); NaN and infinities are written as null. Collective; may be called before open() has
  /// written any step, but needs open() to have succeeded.
  PetscErrorCode write_summary(const SummaryInfo &info, const std::vector<StepRecord> &steps);
  /// The HDF5 deflate level of solution.h5's larger datasets (-output_compression; 0: none).
  /// Set before open().
  void set_compression(int level) { deflate_ = level; }
  const std::string &dir() const { return dir_; }
  int steps_written() const { return steps_written_; }
  /// The message of the first write that failed (the same on every rank; "" when none did):
  /// the run reports it in summary.json where there is room to write it.
  const std::string &failure() const { return failure_; }

  /// Buckling modes (each a Vec as write_step takes it, with its load factor): solution.h5
  /// gains /modes/<k>/displacement (nv x 3, gmsh order), with edge unknowns
  /// /modes/<k>/edge_rotation, attribute load_factor, and the root attribute num_modes; every
  /// grid of solution.xdmf gains the node vectors mode_1 ... mode_<n>. Collective.
  PetscErrorCode write_modes(const std::vector<double> &load_factors,
                             const std::vector<Vec> &modes);

  /// Removes the shadow of solution.h5 (rank 0).
  ~ResultWriter();
  ResultWriter() = default;
  ResultWriter(const ResultWriter &) = delete;
  ResultWriter &operator=(const ResultWriter &) = delete;

  /// Rank 0: the state of solution.h5's shadow. ready: it exists and lacks only the groups of
  /// the last append (pending, pending_bytes of data) of the published file.
  struct Shadow {
    bool ready = false;
    std::vector<std::string> pending;
    std::uint64_t pending_bytes = 0;
  };

private:
  PetscErrorCode write_xdmf() const;
  /// Every field holds one value set per owned item of every rank (collective: a wrong one
  /// stops every rank before a gather).
  PetscErrorCode check_fields(const std::vector<Field> &fields) const;
  /// Rank 0: one field in file order (Cell: /topology/triangles' rows; Node: the vertices').
  PetscErrorCode gather_field(const Field &f, Field &ordered) const;
  /// Rank 0: u in gmsh order (nv x 3) and the edge rotations in canonical edge order.
  PetscErrorCode gather_ordered(Vec u, std::vector<double> &ordered,
                                std::vector<double> &rotation) const;
  /// Rank 0: copy solution.h5, let `write` add to the copy, and publish it; "" or a message.
  std::string append_h5(const std::vector<std::string> &groups, std::uint64_t bytes,
                        const std::function<void(const std::string &)> &write) const;
  /// "" when an append of `bytes` fits: solution.h5 with it under the file size limit, and what
  /// the shadow gains (the pending groups and the new ones, or a whole copy) in the free space.
  std::string check_append_room(std::uint64_t bytes) const;

  /// Rank 0: the size of solution.h5 now (0 when it cannot be read).
  std::uint64_t h5_file_bytes() const;
  /// raise_from_root for this writer's files: records the first failure (failure()).
  PetscErrorCode raise(const std::string &root_error) const;

  const LocalMesh *mesh_ = nullptr;
  std::string dir_;
  mutable std::string failure_;
  mutable Shadow shadow_;
  int dir_fd_ = -1; ///< rank 0: the output folder (the shadow's removal follows it if moved)
  int deflate_ = 0; ///< (written by const writers too)
  int steps_written_ = 0;
  std::vector<double> load_factors_;
  std::vector<std::vector<Field>> step_fields_; ///< per written step: its fields (no values)
  int num_modes_ = 0;
  PetscInt nv_ = 0, nt_ = 0;
  // Gather of the owned vertices to rank 0: counts and offsets per rank (in vertices), and on
  // rank 0 the file_index of each gathered vertex.
  std::vector<int> counts_, displs_;
  std::vector<PetscInt> gathered_index_;
  // On rank 0, with edge unknowns: the row of /topology/edges of each gathered owned edge.
  std::vector<PetscInt> edge_slot_;
  // On rank 0: the row of /topology/triangles of each gathered triangle (in rank order), and
  // with edge unknowns /topology/triangle_edges (nt x 3).
  std::vector<PetscInt> tri_slot_;
  std::vector<std::int64_t> tri_edges_;
};

/// Write DIR/summary.json (as ResultWriter::write_summary does) for a run whose solution files
/// are already in DIR, e.g. moved there by publish_results; steps_written is what solution.h5
/// holds. Collective; rank 0 writes.
PetscErrorCode write_summary_file(MPI_Comm comm, const std::string &dir, const SummaryInfo &info,
                                  const std::vector<StepRecord> &steps, int steps_written);

/// Move the solution files (solution.h5, solution.xdmf) of the output folder `from` into the
/// folder `to` (created if needed), each by one rename over the old one; to's summary.json is
/// removed first, so that the folder never pairs the new files with an old summary until
/// write_summary_file writes theirs. Collective; rank 0 moves.
PetscErrorCode publish_results(MPI_Comm comm, const std::string &from, const std::string &to);

/// What a run will write (the driver fills the counts, check_output_room the rest).
struct OutputEstimate {
  double geometry_bytes = 0; ///< the rest geometry (solution.h5 with no steps)
  double step_bytes = 0;     ///< one step: displacement, edge rotations, state vectors, fields
  int steps = 0;             ///< the steps it writes (at least: cutbacks may add more)
  bool upper_bound = false;  ///< steps is a maximum (arc-length), not a count
  bool compressed = false;   ///< -output_compression > 0: the sizes are upper bounds
  double file_bytes = 0;     ///< solution.h5 at the end
  double peak_bytes = 0;     ///< on disk at the last step: the file and its copy with the step
  double free_bytes = 0;     ///< of the output file system (infinity: unknown)
  double file_limit = 0;     ///< RLIMIT_FSIZE (infinity: none)
  std::vector<std::string> fields; ///< the fields written with each step (-output_fields)
  int every = 1;                   ///< -output_every
  int compression = 0;             ///< -output_compression
};

/// The counts of what the run of case c on mesh writes: the rest geometry, one step (the
/// displacement, edge rotations, the arc-length's tangent and the fields of `layout`, the
/// model's fields, that -output_fields keeps) and the number of steps -output_every saves (the
/// buckling modes count as geometry). check_output_room fills in the rest.
OutputEstimate estimate_output(const Case &c, const LocalMesh &mesh,
                               const std::vector<Field> &layout);

/// Before the output folder is touched: the size of what the run will write against the free
/// space of the output file system and the file size limit. A run that cannot fit is a user
/// error (exit 2) with the numbers and what to change; where the sizes are upper bounds
/// (compression) the run goes on with a warning. Collective; rank 0 looks at the file system.
PetscErrorCode check_output_room(MPI_Comm comm, const std::string &dir, OutputEstimate &e);
/// The estimate as summary.json's "output" member.
std::string output_estimate_json(const OutputEstimate &e);

/// Whether HDF5 failed to close a file of this process (its final flush failed): HDF5 would
/// crash flushing it again inside MPI_Finalize, so that the driver ends such a run without it.
bool hdf5_left_unclean();

/// Remove an output folder written only as a staging area (its solution files and summary).
/// Collective; rank 0 removes.
PetscErrorCode remove_results(MPI_Comm comm, const std::string &dir);

/// One converged step of an earlier run, as its solution.h5 records it.
struct SavedStep {
  double load_factor = 0;
  int newton_iterations = 0;
  double energy = 0;
  double increment = std::numeric_limits<double>::quiet_NaN(); ///< NaN: not recorded
  double residual_norm = std::numeric_limits<double>::quiet_NaN();
  int negative_eigenvalues = -1;
  double lowest_eigenvalue = std::numeric_limits<double>::quiet_NaN();
  double arc_length = std::numeric_limits<double>::quiet_NaN();
  double arc_length_next = std::numeric_limits<double>::quiet_NaN();
  double load_rate = std::numeric_limits<double>::quiet_NaN();
};

/// Reads the converged steps of an earlier run (DIR/solution.h5, written by ResultWriter) for
/// -restart. Collective on the mesh's communicator; rank 0 reads the file.
class RestartReader {
public:
  /// Open DIR/solution.h5 and check that it belongs to this mesh (same vertex count and gmsh
  /// node tags) and holds at least one step. A missing or unreadable file, another mesh or no
  /// steps is a PETSc user error (PETSC_ERR_USER_INPUT) naming DIR and what differs.
  /// `option` names the folder in messages ("-restart", "-imperfection"); without need_steps a
  /// file with no steps (e.g. of a buckling run) is accepted.
  PetscErrorCode open(const LocalMesh &mesh, const std::string &dir,
                      const std::string &option = "-restart", bool need_steps = true);
  const std::vector<SavedStep> &steps() const { return steps_; }
  /// Buckling modes the file holds (/modes/0 ... /modes/<n-1>).
  int num_modes() const { return static_cast<int>(num_modes_); }
  /// Mode k (1-based) as the displacement of every local vertex (owned and ghosts), and its
  /// load factor. A file without modes, or k out of range, is a user error naming the folder.
  PetscErrorCode read_mode(int k, std::vector<Vec3> &local, double *load_factor = nullptr) const;
  const std::string &dir() const { return dir_; }
  /// Load the displacement of step k into u (owned vertices in local order, then with edge
  /// unknowns the owned edges' rotations, as ResultWriter::write_step takes it). A file without
  /// edge rotations cannot restart a mesh with edge unknowns: a user error that says so.
  PetscErrorCode read_step(int k, Vec u) const;
  /// A further state vector of step k written with write_step (name and, with edge unknowns,
  /// its edge part edge_name), in the layout of read_step.
  PetscErrorCode read_vector(int k, const std::string &name, const std::string &edge_name,
                             Vec u) const;
  /// Whether step k has the state vector `name` (read at open()).
  bool has_vector(int k, const std::string &name) const;

private:
  const LocalMesh *mesh_ = nullptr;
  std::string dir_, path_, option_ = "-restart";
  std::vector<SavedStep> steps_;
  std::vector<std::set<std::string>> vectors_; ///< datasets of each step
  std::int64_t num_modes_ = 0;
};

/// Check that every probe lies on the rest surface: its distance to the nearest triangle must
/// not exceed max(1e-6 times the bounding-box diagonal, half the longest mesh edge), which
/// allows for the chordal error of a curved shell meshed with flat triangles. A probe farther
/// away is a PETSc user error naming the probe, its point, its distance and the nearest surface
/// point. Collective.
PetscErrorCode check_probes(const LocalMesh &mesh, const std::vector<Probe> &probes);

/// One triangle of a mesh with a value of it (the accuracy loop's error estimate per triangle).
struct TriangleSample {
  std::array<double, 3> centroid;
  double area = 0, value = 0;
};

/// Every local triangle's centroid, rest area and values[t] (0 where values is shorter) on rank
/// 0, in rank order (empty elsewhere). Collective.
PetscErrorCode gather_triangle_samples(const LocalMesh &mesh, const std::vector<double> &values,
                                       std::vector<TriangleSample> &on_root);

/// The triangle a probe at a rest point reads: the nearest over all ranks (among equal
/// distances the smallest gmsh tag), on rank `root`, where `triangle` is its local index and
/// `bary` the closest point's barycentric coordinates (elsewhere triangle = -1). Collective.
struct ProbeTriangle {
  int root = -1, triangle = -1;
  std::array<double, 3> bary{{0, 0, 0}};
  double distance2 = 0;
};
PetscErrorCode find_probe_triangle(const LocalMesh &mesh, const Vec3 &point, ProbeTriangle &hit);

/// Interpolate the displacement at a rest point: the nearest triangle over all ranks (distance
/// from the point to the triangle; among equal distances the smallest gmsh tag), linear
/// interpolation with the closest point's barycentric coordinates. u_local holds 3 values per
/// local vertex (owned, then ghosts, as in LocalMesh). Collective. Sets *distance to the
/// distance of the point from the rest surface. With cell_fields (Cell fields of this rank's
/// triangles, the same list on every rank), *cells receives each one's values on that triangle;
/// with corner_fields (recovered fields, the same list on every rank) also each one's value
/// interpolated at the point like the displacement, named "<name>_nodal", after them.
PetscErrorCode
probe_displacement(const LocalMesh &mesh, const double *u_local, const Vec3 &point, Vec3 &disp,
                   double *distance, const std::vector<const Field *> *cell_fields = nullptr,
                   std::vector<std::pair<std::string, std::vector<double>>> *cells = nullptr,
                   const std::vector<const CornerField *> *corner_fields = nullptr);

} // namespace thinshell
