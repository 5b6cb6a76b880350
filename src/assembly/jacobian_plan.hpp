// The Jacobian's scatter plan (private to the assembly layer): where every element Hessian that
// Model::evaluate hands to its ElementSink lands in the local CSR value arrays of the matrix, so
// that a Jacobian is the kernels plus straight additions at precomputed places.
//
// The positions are recorded on the first Jacobian (found by search, as any assembly would) and
// replayed on every later one. The sequence of ElementSink::add calls of Model::evaluate is
// deterministic for a given model; the replay checks it anyway (the node list of every call
// against the recording, and the number of calls) and re-records when it changed (collectively,
// so all ranks agree).
//
// Three destinations: the diagonal part (owned row, owned column node), the off-diagonal part
// (owned row, ghost column node) and the ghost-row buffer (rows of nodes other ranks own). The
// ghost-row buffer is laid out at setup per destination rank in the order its owner expects; it
// is sent as one message per neighbour, and the owner adds it at positions it computed at setup.
// Nothing goes through MatSetValues (the matrix is flagged MAT_NO_OFF_PROC_ENTRIES, so
// MatAssemblyBegin/End communicate nothing).
//
// The rows of one node (its 3 dofs, or 1) have the same columns (the pattern is set per node),
// and the dofs of a column node are contiguous in every row: a block (a, b) is stored as one
// column offset within row a, and row i of the block is at that offset plus i row lengths.
// Constrained dofs (rows and columns removed) are skipped where the element is added (a mask per
// element), without copying the element matrix.
//
// Memory: per element call 2 n^2 bytes of offsets and 4 n of node ids (n nodes), about a fifth of
// the matrix's own (values and column indices). Time: the additions are bound by cache misses on
// the matrix rows, so they cost less the more local the mesh numbering is (bench_assembly's
// hinge_morton case: gmsh's numbering is not).
#pragma once

#include "thinshell/assembly/assembler.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace thinshell {

/// PETSc log events of the assembly (-log_view): the gather of the ghosted state, the element
/// loop of a Jacobian (kernels and scatter) and its off-rank exchange. Registered on first use.
struct AssemblyEvents {
  PetscLogEvent gather, elements, exchange;
};
const AssemblyEvents &assembly_events();

class JacobianPlan {
public:
  using NodeMap = Assembler::NodeMap;

  /// Rows of ghost nodes that this rank's stencils add to, in increasing global dof (so grouped
  /// by owner rank): the local node of each and its column nodes (first global dof), sorted.
  struct GhostRows {
    std::vector<int> node, owner;
    std::vector<std::vector<PetscInt>> cols;
  };
  /// Rows other ranks add to this rank's rows, as received at setup from each source rank in
  /// its GhostRows order: (first global dof of the row node, ncols, column nodes...) per row.
  struct IncomingRows {
    std::vector<int> from;
    std::vector<std::vector<PetscInt>> rows;
  };

  /// J assembled with its final pattern. `constrained` flags every model-local dof;
  /// `identity_rows` are the PETSc-local rows (owned) of the constrained owned dofs.
  /// `col_width(g)`: the dof count of the column node whose first global dof is g. Collective.
  PetscErrorCode setup(Mat J, const NodeMap &nodes, const std::vector<char> &constrained,
                       const std::vector<PetscInt> &identity_rows, GhostRows ghosts,
                       const IncomingRows &incoming, const std::function<int(PetscInt)> &col_width);

  /// J = the Hessian of the model at the local state u (constraints imposed), constrained rows
  /// and columns those of the identity, assembled. Collective.
  PetscErrorCode assemble(const Model &model, const double *u, double lambda, Mat J);

  /// ElementSink::add calls of one evaluation as recorded (0 before the first assembly).
  std::size_t calls() const { return size_.size(); }
  /// How many times the positions were recorded (1 after the first assembly, more if the
  /// sequence of element calls changed).
  int recordings() const { return recordings_; }

  // Per-call flags.
  static constexpr std::uint8_t kLocal = 1;    ///< every node owned: all of it in the diagonal part
  static constexpr std::uint8_t kVertices = 2; ///< every node a vertex (3 dofs)
  static constexpr std::uint8_t kConstrained = 4; ///< some dof is constrained
  static constexpr std::uint8_t kEdgesLast = 8;   ///< some edge nodes (1 dof), after every vertex
  static constexpr int kMaxNodes = 16, kMaxDofs = 64;

  /// Where one Jacobian writes: the diagonal and off-diagonal value arrays and the ghost rows.
  struct Arrays {
    PetscScalar *d = nullptr, *o = nullptr, *r = nullptr;
  };
  /// Add one element Hessian with the column offsets p (n x n) and flags f.
  void apply(std::uint8_t f, int n, const int *v, const double *H, const std::uint16_t *p,
             const Arrays &A) const;
  template <int N>
  void apply_local_vertices(const int *v, const double *H, const std::uint16_t *p,
                            PetscScalar *d) const;
  template <int NV, int NE>
  void apply_local_vertices_edges(const int *v, const double *H, const std::uint16_t *p,
                                  PetscScalar *d) const;
  void apply_general(std::uint8_t f, int n, const int *v, const double *H, const std::uint16_t *p,
                     const Arrays &A) const;

  /// A row of a node in one value array: offset of its first dof row, and the row length.
  struct Row {
    PetscInt start = 0, len = 0;
  };

private:
  friend class RecordSink;
  friend class ReplaySink;
  PetscErrorCode evaluate(const Model &model, const double *u, double lambda, Mat J,
                          const Arrays &A, bool record, int *status);
  void forget();

  const NodeMap *nodes_ = nullptr;
  const std::vector<char> *constrained_ = nullptr;
  MPI_Comm comm_ = MPI_COMM_NULL;
  PetscMPIInt tag_ = 0;
  // Per node: owned: its rows in the diagonal (rd_) and off-diagonal (ro_) parts; ghost: its row
  // in the ghost-row buffer (rd_).
  std::vector<Row> rd_, ro_;
  std::vector<PetscInt> bcol_; ///< per ghost node: compressed off-diagonal column, or -1
  // Ghost rows: column nodes (first global dof) and their dof offset in the row, per ghost node.
  std::vector<PetscInt> gcol_ptr_, gcol_, gcol_pos_;
  std::vector<PetscScalar> ghost_values_; ///< the ghost-row buffer, by destination rank
  std::vector<int> send_to_, send_displ_, recv_from_, recv_displ_; ///< displ: one more entry
  std::vector<PetscScalar> recv_values_;
  std::vector<PetscInt> recv_pos_;     ///< per received value: >= 0 diagonal part, < 0 -(o + 1)
  std::vector<PetscInt> identity_pos_; ///< diagonal-part positions of the identity entries
  std::vector<MPI_Request> requests_;  ///< receives, then sends
  PetscInt nnz_d_ = 0, nnz_o_ = 0;     ///< lengths of the value arrays
  // The recording: per call its stencil size, flags and nodes, and n x n column offsets.
  std::vector<std::uint8_t> size_, flags_;
  std::vector<int> call_nodes_;
  std::vector<std::uint16_t> offsets_;
  int recordings_ = 0;
  bool recorded_ = false;
};

} // namespace thinshell
