#include "jacobian_plan.hpp"

#include <algorithm>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace thinshell {

namespace {

constexpr PetscInt kMaxRow = 65535; // column offsets within a row are 16-bit

// The diagonal and off-diagonal SeqAIJ parts of J (off-diagonal null on one rank).
PetscErrorCode local_parts(Mat J, Mat *Ad, Mat *Ao, const PetscInt **garray) {
  PetscBool mpi;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(J), MATMPIAIJ, &mpi));
  if (mpi) {
    PetscCall(MatMPIAIJGetSeqAIJ(J, Ad, Ao, garray));
  } else {
    *Ad = J;
    *Ao = nullptr;
    *garray = nullptr;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The CSR structure of a SeqAIJ matrix, held while in scope (the matrix's own arrays).
class CsrView {
public:
  CsrView() = default;
  CsrView(const CsrView &) = delete;
  CsrView &operator=(const CsrView &) = delete;
  ~CsrView() {
    if (A_) MatRestoreRowIJ(A_, 0, PETSC_FALSE, PETSC_FALSE, &n_, &ia, &ja, &done_);
  }
  PetscErrorCode get(Mat A) {
    PetscFunctionBeginUser;
    if (!A) PetscFunctionReturn(PETSC_SUCCESS);
    PetscCall(MatGetRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &n_, &ia, &ja, &done_));
    PetscCheck(done_, PETSC_COMM_SELF, PETSC_ERR_SUP, "MatGetRowIJ is not supported here");
    A_ = A;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscInt rows() const { return n_; }
  const PetscInt *ia = nullptr, *ja = nullptr;

private:
  Mat A_ = nullptr;
  PetscInt n_ = 0;
  PetscBool done_ = PETSC_FALSE;
};

// Position of col in the sorted row [row, row + len), or -1.
PetscInt find(const PetscInt *row, PetscInt len, PetscInt col) {
  const PetscInt *p = std::lower_bound(row, row + len, col);
  return p != row + len && *p == col ? static_cast<PetscInt>(p - row) : -1;
}

} // namespace

const AssemblyEvents &assembly_events() {
  static const AssemblyEvents events = [] {
    AssemblyEvents e{};
    PetscClassId id;
    PetscClassIdRegister("thinshell assembly", &id);
    PetscLogEventRegister("AsmGather", id, &e.gather);
    PetscLogEventRegister("AsmJacElements", id, &e.elements);
    PetscLogEventRegister("AsmJacExchange", id, &e.exchange);
    return e;
  }();
  return events;
}

// ---------------------------------------------------------------------------------------------
// The sinks: the recording finds every block by search and stores it; the replay reads it back.

class RecordSink final : public ElementSink {
public:
  RecordSink(JacobianPlan &plan, const JacobianPlan::Arrays &A, const CsrView &d, const CsrView &o)
      : P_(plan), A_(A), d_(d), o_(o) {}

  void add(int n, const int *v, const double *H) override {
    if (!error_.empty()) return;
    const JacobianPlan::NodeMap &N = *P_.nodes_;
    const std::vector<char> &fixed = *P_.constrained_;
    if (n > JacobianPlan::kMaxNodes) {
      error_ = "an element with " + std::to_string(n) + " nodes";
      return;
    }
    std::uint8_t f = JacobianPlan::kLocal | JacobianPlan::kVertices | JacobianPlan::kEdgesLast;
    int m = 0;
    for (int a = 0; a < n; ++a) {
      const int w = N.width(v[a]);
      if (!N.owned(v[a])) f &= ~JacobianPlan::kLocal;
      if (w != 3) f &= ~JacobianPlan::kVertices;
      if (w == 3 && a > 0 && N.width(v[a - 1]) != 3) f &= ~JacobianPlan::kEdgesLast;
      for (int c = 0; c < w; ++c)
        if (fixed[N.ldof(v[a]) + c]) f |= JacobianPlan::kConstrained;
      m += w;
    }
    if (f & JacobianPlan::kVertices) f &= ~JacobianPlan::kEdgesLast; // kEdgesLast: some edges
    if (m > JacobianPlan::kMaxDofs) {
      error_ = "an element with " + std::to_string(m) + " dofs";
      return;
    }
    std::uint16_t p[JacobianPlan::kMaxNodes * JacobianPlan::kMaxNodes];
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const PetscInt q = offset(v[a], v[b]);
        if (q < 0) {
          error_ = "the block of nodes " + std::to_string(v[a]) + ", " + std::to_string(v[b]) +
                   " is not in the matrix pattern";
          return;
        }
        p[a * n + b] = static_cast<std::uint16_t>(q);
      }
    P_.size_.push_back(static_cast<std::uint8_t>(n));
    P_.flags_.push_back(f);
    P_.call_nodes_.insert(P_.call_nodes_.end(), v, v + n);
    P_.offsets_.insert(P_.offsets_.end(), p, p + n * n);
    P_.apply(f, n, v, H, p, A_);
  }
  const std::string &error() const { return error_; }

private:
  // Column offset of node b's first dof in the row of node a, or -1.
  PetscInt offset(int a, int b) const {
    const JacobianPlan::NodeMap &N = *P_.nodes_;
    const int wb = N.width(b);
    if (N.owned(a)) {
      const bool diag = N.owned(b);
      const JacobianPlan::Row &r = diag ? P_.rd_[a] : P_.ro_[a];
      const PetscInt col = diag ? N.plocal(b) : P_.bcol_[N.ghost_index(b)];
      if (col < 0) return -1;
      const PetscInt *row = (diag ? d_.ja : o_.ja) + r.start;
      const PetscInt q = find(row, r.len, col);
      if (q < 0 || q + wb > r.len) return -1;
      for (int j = 0; j < wb; ++j) // the node's dofs are contiguous columns
        if (row[q + j] != col + j) return -1;
      return q;
    }
    const int g = N.ghost_index(a);
    const PetscInt *cols = P_.gcol_.data() + P_.gcol_ptr_[g];
    const PetscInt k = find(cols, P_.gcol_ptr_[g + 1] - P_.gcol_ptr_[g], N.gdof(b));
    return k < 0 ? -1 : P_.gcol_pos_[P_.gcol_ptr_[g] + k];
  }

  JacobianPlan &P_;
  const JacobianPlan::Arrays &A_;
  const CsrView &d_, &o_;
  std::string error_;
};

class ReplaySink final : public ElementSink {
public:
  ReplaySink(const JacobianPlan &plan, const JacobianPlan::Arrays &A)
      : P_(plan), A_(A), size_(plan.size_.data()), flags_(plan.flags_.data()),
        nodes_(plan.call_nodes_.data()), offsets_(plan.offsets_.data()), calls_(plan.size_.size()) {
  }

  void add(int n, const int *v, const double *H) override {
    if (mismatch_) return;
    if (k_ == calls_ || size_[k_] != n || !same_nodes(n, v)) {
      mismatch_ = true; // the sequence of calls changed: the caller records it again
      return;
    }
    P_.apply(flags_[k_], n, v, H, offsets_, A_);
    ++k_;
    nodes_ += n;
    offsets_ += n * n;
  }
  bool mismatch() const { return mismatch_ || k_ != calls_; }

private:
  bool same_nodes(int n, const int *v) const {
    int diff = 0;
    for (int a = 0; a < n; ++a)
      diff |= v[a] ^ nodes_[a];
    return diff == 0;
  }

  const JacobianPlan &P_;
  const JacobianPlan::Arrays &A_;
  const std::uint8_t *size_, *flags_;
  const int *nodes_;
  const std::uint16_t *offsets_;
  std::size_t calls_, k_ = 0;
  bool mismatch_ = false;
};

// ---------------------------------------------------------------------------------------------
// Adding one element.

static_assert(std::is_same<PetscScalar, double>::value, "the assembly plan adds real values");

// d[0..2] += s[0..2] (unaligned; two lanes at once where SSE2 is there, as on every x86-64).
inline void add3(PetscScalar *__restrict d, const double *__restrict s) {
#if defined(__SSE2__)
  _mm_storeu_pd(d, _mm_add_pd(_mm_loadu_pd(d), _mm_loadu_pd(s)));
  d[2] += s[2];
#else
  d[0] += s[0];
  d[1] += s[1];
  d[2] += s[2];
#endif
}

// Every node an owned vertex, nothing constrained: 3 x 3 blocks into the diagonal part.
template <int N>
void JacobianPlan::apply_local_vertices(const int *v, const double *__restrict H,
                                        const std::uint16_t *__restrict p,
                                        PetscScalar *__restrict d) const {
  constexpr int M = 3 * N;
  for (int a = 0; a < N; ++a) {
    const Row r = rd_[v[a]];
    PetscScalar *__restrict r0 = d + r.start;
    PetscScalar *__restrict r1 = r0 + r.len;
    PetscScalar *__restrict r2 = r1 + r.len;
    const double *h = H + 3 * a * M;
    for (int b = 0; b < N; ++b) {
      const int q = p[a * N + b];
      const double *s = h + 3 * b;
      add3(r0 + q, s);
      add3(r1 + q, s + M);
      add3(r2 + q, s + 2 * M);
    }
  }
}

// Every node owned, nothing constrained, NV vertices (3 dofs) then NE edges (1 dof): the mid-edge
// triangle with its flaps and edge rotations (morley), into the diagonal part.
template <int NV, int NE>
void JacobianPlan::apply_local_vertices_edges(const int *v, const double *__restrict H,
                                              const std::uint16_t *__restrict p,
                                              PetscScalar *__restrict d) const {
  constexpr int N = NV + NE, M = 3 * NV + NE;
  for (int a = 0; a < N; ++a) {
    const Row r = rd_[v[a]];
    const int wa = a < NV ? 3 : 1, oa = a < NV ? 3 * a : 3 * NV + (a - NV);
    for (int i = 0; i < wa; ++i) {
      PetscScalar *__restrict row = d + r.start + i * r.len;
      const double *h = H + (oa + i) * M;
      for (int b = 0; b < NV; ++b)
        add3(row + p[a * N + b], h + 3 * b);
      for (int b = NV; b < N; ++b)
        row[p[a * N + b]] += h[3 * NV + (b - NV)];
    }
  }
}

// Any element: nodes of any width, owned or not, constrained dofs skipped (their rows and columns
// are those of the identity, added once per Jacobian).
void JacobianPlan::apply_general(std::uint8_t f, int n, const int *v, const double *H,
                                 const std::uint16_t *p, const Arrays &A) const {
  const NodeMap &N = *nodes_;
  int off[kMaxNodes], wid[kMaxNodes], m = 0;
  for (int a = 0; a < n; ++a) {
    off[a] = m;
    wid[a] = N.width(v[a]);
    m += wid[a];
  }
  std::uint64_t skip = 0; // constrained element dofs
  if (f & kConstrained)
    for (int a = 0; a < n; ++a)
      for (int c = 0; c < wid[a]; ++c)
        if ((*constrained_)[N.ldof(v[a]) + c]) skip |= std::uint64_t(1) << (off[a] + c);
  for (int a = 0; a < n; ++a) {
    const bool owned = (f & kLocal) || N.owned(v[a]);
    for (int i = 0; i < wid[a]; ++i) {
      if ((skip >> (off[a] + i)) & 1) continue;
      const double *h = H + (off[a] + i) * m;
      for (int b = 0; b < n; ++b) {
        PetscScalar *dst;
        if (!owned) {
          dst = A.r + rd_[v[a]].start + i * rd_[v[a]].len;
        } else if ((f & kLocal) || N.owned(v[b])) {
          dst = A.d + rd_[v[a]].start + i * rd_[v[a]].len;
        } else {
          dst = A.o + ro_[v[a]].start + i * ro_[v[a]].len;
        }
        dst += p[a * n + b];
        const double *s = h + off[b];
        if (!skip) {
          for (int j = 0; j < wid[b]; ++j)
            dst[j] += s[j];
        } else {
          for (int j = 0; j < wid[b]; ++j)
            if (!((skip >> (off[b] + j)) & 1)) dst[j] += s[j];
        }
      }
    }
  }
}

void JacobianPlan::apply(std::uint8_t f, int n, const int *v, const double *H,
                         const std::uint16_t *p, const Arrays &A) const {
  if (f == (kLocal | kVertices)) {
    switch (n) {
    case 3:
      apply_local_vertices<3>(v, H, p, A.d);
      return;
    case 4:
      apply_local_vertices<4>(v, H, p, A.d);
      return;
    case 5:
      apply_local_vertices<5>(v, H, p, A.d);
      return;
    case 6:
      apply_local_vertices<6>(v, H, p, A.d);
      return;
    default:
      break;
    }
  } else if (f == (kLocal | kEdgesLast) && n == 9 && v[5] < nodes_->nl && v[6] >= nodes_->nl) {
    apply_local_vertices_edges<6, 3>(v, H, p, A.d);
    return;
  }
  apply_general(f, n, v, H, p, A);
}

// ---------------------------------------------------------------------------------------------
// Setup: the rows of every node, the ghost-row buffer and the exchange pattern.

void JacobianPlan::forget() {
  size_.clear();
  flags_.clear();
  call_nodes_.clear();
  offsets_.clear();
  recorded_ = false;
}

PetscErrorCode JacobianPlan::setup(Mat J, const NodeMap &N, const std::vector<char> &constrained,
                                   const std::vector<PetscInt> &identity_rows, GhostRows ghosts,
                                   const IncomingRows &incoming,
                                   const std::function<int(PetscInt)> &col_width) {
  Mat Ad, Ao;
  const PetscInt *garray;
  PetscFunctionBeginUser;
  forget();
  recordings_ = 0;
  nodes_ = &N;
  constrained_ = &constrained;
  comm_ = PetscObjectComm(reinterpret_cast<PetscObject>(J));
  PetscCall(PetscObjectGetNewTag(reinterpret_cast<PetscObject>(J), &tag_));
  PetscCall(local_parts(J, &Ad, &Ao, &garray));
  CsrView d, o;
  PetscCall(d.get(Ad));
  PetscCall(o.get(Ao));
  PetscInt ncols_o = 0, rstart, rend;
  if (Ao) PetscCall(MatGetSize(Ao, nullptr, &ncols_o));
  PetscCall(MatGetOwnershipRange(J, &rstart, &rend));
  nnz_d_ = d.ia[d.rows()];
  nnz_o_ = Ao ? o.ia[o.rows()] : 0;

  // Rows of the owned nodes: every dof row of a node has the same columns.
  const int nnodes = N.nl + N.nel;
  rd_.assign(nnodes, Row());
  ro_.assign(nnodes, Row());
  auto node_rows = [&](const CsrView &csr, int n, Row &out) -> PetscErrorCode {
    PetscFunctionBeginUser;
    const PetscInt r = N.plocal(n), len = csr.ia[r + 1] - csr.ia[r];
    PetscCheck(len <= kMaxRow, PETSC_COMM_SELF, PETSC_ERR_SUP,
               "a matrix row of %" PetscInt_FMT " columns: the assembly plan allows %" PetscInt_FMT,
               len, kMaxRow);
    for (int i = 1; i < N.width(n); ++i)
      PetscCheck(csr.ia[r + i + 1] - csr.ia[r + i] == len &&
                     std::equal(csr.ja + csr.ia[r], csr.ja + csr.ia[r + 1], csr.ja + csr.ia[r + i]),
                 PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "the rows of a node have different columns (local row %" PetscInt_FMT ")", r + i);
    out = {csr.ia[r], len};
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  for (int n = 0; n < nnodes; ++n) {
    if (!N.owned(n)) continue;
    PetscCall(node_rows(d, n, rd_[n]));
    if (Ao) PetscCall(node_rows(o, n, ro_[n]));
  }
  identity_pos_.clear();
  for (PetscInt r : identity_rows) {
    const PetscInt q = find(d.ja + d.ia[r], d.ia[r + 1] - d.ia[r], r);
    PetscCheck(q >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "no diagonal entry in row %" PetscInt_FMT,
               r);
    identity_pos_.push_back(d.ia[r] + q);
  }

  // Ghost nodes: their compressed off-diagonal column, and their rows in the ghost-row buffer,
  // laid out in the order of `ghosts` (by owner rank, then global dof), as the owners expect.
  const int nghost = (N.nl - N.no) + (N.nel - N.neo);
  bcol_.assign(nghost, -1);
  for (int n = 0; n < nnodes && garray; ++n)
    if (!N.owned(n)) {
      const PetscInt q = find(garray, ncols_o, N.gdof(n));
      if (q >= 0) bcol_[N.ghost_index(n)] = q;
    }
  std::vector<int> row_of(nghost, -1);
  for (std::size_t k = 0; k < ghosts.node.size(); ++k)
    row_of[N.ghost_index(ghosts.node[k])] = static_cast<int>(k);
  gcol_ptr_.assign(nghost + 1, 0);
  for (int g = 0; g < nghost; ++g)
    gcol_ptr_[g + 1] =
        gcol_ptr_[g] + (row_of[g] < 0 ? 0 : static_cast<PetscInt>(ghosts.cols[row_of[g]].size()));
  gcol_.resize(gcol_ptr_[nghost]);
  gcol_pos_.resize(gcol_ptr_[nghost]);
  send_to_.clear();
  send_displ_.assign(1, 0);
  PetscInt cursor = 0;
  for (std::size_t k = 0; k < ghosts.node.size(); ++k) {
    const int n = ghosts.node[k], g = N.ghost_index(n);
    PetscInt len = 0;
    for (std::size_t c = 0; c < ghosts.cols[k].size(); ++c) {
      gcol_[gcol_ptr_[g] + c] = ghosts.cols[k][c];
      gcol_pos_[gcol_ptr_[g] + c] = len;
      len += col_width(ghosts.cols[k][c]);
    }
    PetscCheck(len <= kMaxRow, PETSC_COMM_SELF, PETSC_ERR_SUP,
               "a matrix row of %" PetscInt_FMT " columns: the assembly plan allows %" PetscInt_FMT,
               len, kMaxRow);
    rd_[n] = {cursor, len};
    if (send_to_.empty() || send_to_.back() != ghosts.owner[k]) {
      if (!send_to_.empty()) send_displ_.push_back(static_cast<int>(cursor));
      send_to_.push_back(ghosts.owner[k]);
    }
    cursor += N.width(n) * len;
  }
  if (!send_to_.empty()) send_displ_.push_back(static_cast<int>(cursor));
  ghost_values_.assign(cursor, 0.0);

  // Rows other ranks send: the position of every value they will send, in their order (for each
  // row dof, the column nodes' dofs in order).
  recv_from_.clear();
  recv_displ_.assign(1, 0);
  recv_pos_.clear();
  for (std::size_t s = 0; s < incoming.from.size(); ++s) {
    const std::vector<PetscInt> &buf = incoming.rows[s];
    for (std::size_t k = 0; k < buf.size();) {
      const PetscInt g = buf[k], nc = buf[k + 1];
      const PetscInt *cols = buf.data() + k + 2;
      PetscCheck(g >= rstart && g < rend, PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "rank %d sent row %" PetscInt_FMT ", not owned here", incoming.from[s], g);
      for (int i = 0; i < col_width(g); ++i) {
        const PetscInt r = g - rstart + i;
        for (PetscInt c = 0; c < nc; ++c)
          for (int j = 0; j < col_width(cols[c]); ++j) {
            const PetscInt gc = cols[c] + j;
            PetscInt pos = 0, q = -1;
            if (gc >= rstart && gc < rend) {
              q = find(d.ja + d.ia[r], d.ia[r + 1] - d.ia[r], gc - rstart);
              pos = d.ia[r] + q;
            } else {
              const PetscInt cc = garray ? find(garray, ncols_o, gc) : -1;
              if (cc >= 0) q = find(o.ja + o.ia[r], o.ia[r + 1] - o.ia[r], cc);
              pos = -(o.ia[r] + q) - 1;
            }
            PetscCheck(q >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB,
                       "entry (%" PetscInt_FMT ", %" PetscInt_FMT ") sent by rank %d is not in the "
                       "matrix pattern",
                       g + i, gc, incoming.from[s]);
            recv_pos_.push_back(pos);
          }
      }
      k += 2 + nc;
    }
    recv_from_.push_back(incoming.from[s]);
    recv_displ_.push_back(static_cast<int>(recv_pos_.size()));
  }
  recv_values_.assign(recv_pos_.size(), 0.0);
  requests_.assign(send_to_.size() + recv_from_.size(), MPI_REQUEST_NULL);
  PetscFunctionReturn(PETSC_SUCCESS);
}

// ---------------------------------------------------------------------------------------------
// One Jacobian.

PetscErrorCode JacobianPlan::evaluate(const Model &model, const double *u, double lambda, Mat J,
                                      const Arrays &A, bool record, int *status) {
  PetscFunctionBeginUser;
  *status = 0;
  if (record) {
    Mat Ad, Ao;
    const PetscInt *garray;
    PetscCall(local_parts(J, &Ad, &Ao, &garray));
    CsrView d, o;
    PetscCall(d.get(Ad));
    PetscCall(o.get(Ao));
    forget();
    // The same stencils as the element calls (in another order): room for the recording.
    std::size_t calls = 0, nodes = 0, blocks = 0;
    model.for_each_stencil([&](int n, const int *) {
      ++calls;
      nodes += n;
      blocks += n * n;
    });
    size_.reserve(calls);
    flags_.reserve(calls);
    call_nodes_.reserve(nodes);
    offsets_.reserve(blocks);
    RecordSink sink(*this, A, d, o);
    model.evaluate(u, lambda, nullptr, &sink);
    if (!sink.error().empty()) {
      PetscCall(PetscInfo(J, "assembly plan: %s\n", sink.error().c_str()));
      *status = 2;
    }
    ++recordings_;
    recorded_ = true;
  } else {
    ReplaySink sink(*this, A);
    model.evaluate(u, lambda, nullptr, &sink);
    if (sink.mismatch()) *status = 1;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode JacobianPlan::assemble(const Model &model, const double *u, double lambda, Mat J) {
  Mat Ad, Ao;
  const PetscInt *garray;
  Arrays A;
  PetscFunctionBeginUser;
  PetscCall(MatZeroEntries(J));
  PetscCall(local_parts(J, &Ad, &Ao, &garray));
  PetscCall(MatSeqAIJGetArray(Ad, &A.d));
  if (Ao) PetscCall(MatSeqAIJGetArray(Ao, &A.o));
  std::fill(ghost_values_.begin(), ghost_values_.end(), 0.0);
  A.r = ghost_values_.data();
  // Receives first: the values of other ranks' ghost rows, once their elements are done.
  const std::size_t nr = recv_from_.size(), ns = send_to_.size();
  for (std::size_t s = 0; s < nr; ++s)
    PetscCallMPI(MPI_Irecv(recv_values_.data() + recv_displ_[s],
                           recv_displ_[s + 1] - recv_displ_[s], MPIU_SCALAR, recv_from_[s], tag_,
                           comm_, &requests_[s]));
  int status;
  const AssemblyEvents &ev = assembly_events();
  PetscCall(PetscLogEventBegin(ev.elements, J, 0, 0, 0));
  PetscCall(evaluate(model, u, lambda, J, A, !recorded_, &status));
  // Every rank replays or records alike: a changed sequence anywhere is recorded again.
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &status, 1, MPI_INT, MPI_MAX, comm_));
  PetscCheck(status < 2, comm_, PETSC_ERR_PLIB,
             "an element Hessian does not fit the matrix pattern (-info for details)");
  if (status == 1) {
    PetscCall(PetscInfo(J, "assembly plan: the element calls changed; recording them again\n"));
    std::fill(A.d, A.d + nnz_d_, 0.0);
    if (A.o) std::fill(A.o, A.o + nnz_o_, 0.0);
    std::fill(ghost_values_.begin(), ghost_values_.end(), 0.0);
    PetscCall(evaluate(model, u, lambda, J, A, true, &status));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &status, 1, MPI_INT, MPI_MAX, comm_));
    PetscCheck(status < 2, comm_, PETSC_ERR_PLIB,
               "an element Hessian does not fit the matrix pattern (-info for details)");
  }
  // Identity rows and columns of the constrained owned dofs (element entries there skipped).
  for (PetscInt q : identity_pos_)
    A.d[q] += 1.0;
  PetscCall(PetscLogEventEnd(ev.elements, J, 0, 0, 0));
  PetscCall(PetscLogEventBegin(ev.exchange, J, 0, 0, 0));
  // Ghost rows to their owners; other ranks' contributions to ours at their positions.
  for (std::size_t s = 0; s < ns; ++s)
    PetscCallMPI(MPI_Isend(ghost_values_.data() + send_displ_[s],
                           send_displ_[s + 1] - send_displ_[s], MPIU_SCALAR, send_to_[s], tag_,
                           comm_, &requests_[nr + s]));
  PetscCallMPI(MPI_Waitall(static_cast<int>(nr), requests_.data(), MPI_STATUSES_IGNORE));
  for (std::size_t k = 0; k < recv_pos_.size(); ++k) {
    const PetscInt q = recv_pos_[k];
    if (q >= 0)
      A.d[q] += recv_values_[k];
    else
      A.o[-q - 1] += recv_values_[k];
  }
  PetscCallMPI(MPI_Waitall(static_cast<int>(ns), requests_.data() + nr, MPI_STATUSES_IGNORE));
  PetscCall(PetscLogEventEnd(ev.exchange, J, 0, 0, 0));
  PetscCall(MatSeqAIJRestoreArray(Ad, &A.d));
  if (Ao) PetscCall(MatSeqAIJRestoreArray(Ao, &A.o));
  // Nothing stashed (MAT_NO_OFF_PROC_ENTRIES): no communication, the local parts' bookkeeping.
  PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
