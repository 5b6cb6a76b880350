#include "thinshell/assembly/assembler.hpp"

#include <algorithm>
#include <numeric>

namespace thinshell {

namespace {

// Element Hessians straight into the local CSR value arrays of the matrix (the pattern is fixed
// at setup), with the rows and columns of constrained dofs removed. Blocks of rows owned by other
// ranks are kept and added through MatSetValuesBlocked at the end (few: stencils on the cut).
class CsrSink : public ElementSink {
public:
  CsrSink(const Assembler::CsrLayout &layout, const std::vector<char> &constrained,
          const std::vector<PetscInt> &global, int num_owned, PetscScalar *vd, PetscScalar *vo)
      : L_(layout), constrained_(constrained), global_(global), no_(num_owned), vd_(vd), vo_(vo) {}

  void add(int n, const int *v, const double *Hin) override {
    const int m = 3 * n;
    const double *H = Hin;
    bool any = false;
    for (int a = 0; a < n && !any; ++a)
      any = constrained_[3 * v[a]] || constrained_[3 * v[a] + 1] || constrained_[3 * v[a] + 2];
    if (any) {
      buf_.assign(Hin, Hin + m * m);
      for (int a = 0; a < n; ++a)
        for (int c = 0; c < 3; ++c)
          if (constrained_[3 * v[a] + c]) {
            const int i = 3 * a + c;
            for (int k = 0; k < m; ++k)
              buf_[i * m + k] = buf_[k * m + i] = 0.0;
          }
      H = buf_.data();
    }
    for (int a = 0; a < n; ++a) {
      if (v[a] >= no_) {
        for (int b = 0; b < n; ++b) {
          remote_idx_.push_back(global_[v[a]]);
          remote_idx_.push_back(global_[v[b]]);
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              remote_val_.push_back(H[(3 * a + i) * m + 3 * b + j]);
        }
        continue;
      }
      const PetscInt r0 = 3 * v[a];
      for (int b = 0; b < n; ++b) {
        const bool diag = v[b] < no_;
        const std::vector<PetscInt> &ia = diag ? L_.ia_d : L_.ia_o;
        const std::vector<PetscInt> &ja = diag ? L_.ja_d : L_.ja_o;
        PetscScalar *val = diag ? vd_ : vo_;
        const PetscInt col = diag ? 3 * v[b] : L_.bcol[v[b] - no_];
        const PetscInt *row = ja.data() + ia[r0], *end = ja.data() + ia[r0 + 1];
        const PetscInt p = static_cast<PetscInt>(std::lower_bound(row, end, col) - row);
        for (int i = 0; i < 3; ++i) {
          PetscScalar *dst = val + ia[r0 + i] + p;
          const double *src = &H[(3 * a + i) * m + 3 * b];
          dst[0] += src[0];
          dst[1] += src[1];
          dst[2] += src[2];
        }
      }
    }
  }
  PetscErrorCode flush_remote(Mat J) {
    PetscFunctionBeginUser;
    for (std::size_t k = 0; k < remote_idx_.size() / 2; ++k)
      PetscCall(MatSetValuesBlocked(J, 1, &remote_idx_[2 * k], 1, &remote_idx_[2 * k + 1],
                                    &remote_val_[9 * k], ADD_VALUES));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

private:
  const Assembler::CsrLayout &L_;
  const std::vector<char> &constrained_;
  const std::vector<PetscInt> &global_;
  int no_;
  PetscScalar *vd_, *vo_;
  std::vector<double> buf_;
  std::vector<PetscInt> remote_idx_;
  std::vector<PetscScalar> remote_val_;
};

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

} // namespace

Assembler::~Assembler() {
  VecDestroy(&work_);
  MatDestroy(&J_);
  ISLocalToGlobalMappingDestroy(&l2g_);
}

PetscErrorCode Assembler::setup(const Model &model) {
  PetscFunctionBeginUser;
  model_ = &model;
  const LocalMesh &m = model.mesh();
  const int nl = m.num_local(), no = m.num_owned;
  MPI_Comm comm = m.comm;

  std::vector<PetscInt> ghosts(m.global.begin() + no, m.global.end());
  PetscCall(VecCreateGhostBlock(comm, 3, 3 * no, PETSC_DECIDE, static_cast<PetscInt>(ghosts.size()),
                                ghosts.data(), &work_));
  PetscCall(ISLocalToGlobalMappingCreate(comm, 3, nl, m.global.data(), PETSC_COPY_VALUES, &l2g_));
  ulocal_.assign(3 * nl, 0.0);
  glocal_.assign(3 * nl, 0.0);
  constrained_.assign(3 * nl, 0);
  for (int d : model.constrained_dofs())
    constrained_[d] = 1;

  // Block sparsity: the columns of every block row, from every stencil on every rank.
  std::vector<std::vector<PetscInt>> cols(nl);
  for (int v = 0; v < no; ++v)
    cols[v].push_back(m.global[v]);
  model.for_each_stencil([&](int n, const int *v) {
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        cols[v[a]].push_back(m.global[v[b]]);
  });
  for (auto &c : cols) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  // Rows of ghost vertices go to their owners.
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  std::vector<PetscInt> begin(size + 1, 0);
  {
    std::vector<PetscInt> owned(size);
    const PetscInt mine = no;
    PetscCallMPI(MPI_Allgather(&mine, 1, MPIU_INT, owned.data(), 1, MPIU_INT, comm));
    for (int r = 0; r < size; ++r)
      begin[r + 1] = begin[r] + owned[r];
  }
  std::vector<std::vector<PetscInt>> out(size); // (row, ncols, cols...) per destination
  for (int v = no; v < nl; ++v) {
    const PetscInt g = m.global[v];
    const int r =
        static_cast<int>(std::upper_bound(begin.begin(), begin.end(), g) - begin.begin()) - 1;
    out[r].push_back(g);
    out[r].push_back(static_cast<PetscInt>(cols[v].size()));
    out[r].insert(out[r].end(), cols[v].begin(), cols[v].end());
  }
  std::vector<int> scount(size), rcount(size), sdispl(size + 1, 0), rdispl(size + 1, 0);
  for (int r = 0; r < size; ++r)
    scount[r] = static_cast<int>(out[r].size());
  PetscCallMPI(MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm));
  for (int r = 0; r < size; ++r) {
    sdispl[r + 1] = sdispl[r] + scount[r];
    rdispl[r + 1] = rdispl[r] + rcount[r];
  }
  std::vector<PetscInt> sbuf(sdispl[size]), rbuf(rdispl[size]);
  for (int r = 0; r < size; ++r)
    std::copy(out[r].begin(), out[r].end(), sbuf.begin() + sdispl[r]);
  PetscCallMPI(MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPIU_INT, rbuf.data(),
                             rcount.data(), rdispl.data(), MPIU_INT, comm));
  for (std::size_t k = 0; k < rbuf.size();) {
    const PetscInt row = rbuf[k] - m.owned_begin, nc = rbuf[k + 1];
    auto &c = cols[row];
    c.insert(c.end(), rbuf.begin() + k + 2, rbuf.begin() + k + 2 + nc);
    k += 2 + nc;
  }
  std::vector<PetscInt> dnz(no), onz(no);
  const PetscInt lo = m.owned_begin, hi = m.owned_begin + no;
  for (int v = 0; v < no; ++v) {
    auto &c = cols[v];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    dnz[v] = std::count_if(c.begin(), c.end(), [&](PetscInt g) { return g >= lo && g < hi; });
    onz[v] = static_cast<PetscInt>(c.size()) - dnz[v];
  }
  PetscCall(MatCreate(comm, &J_));
  PetscCall(MatSetSizes(J_, 3 * no, 3 * no, PETSC_DETERMINE, PETSC_DETERMINE));
  PetscCall(MatSetType(J_, MATAIJ));
  PetscCall(MatSetBlockSize(J_, 3));
  PetscCall(MatXAIJSetPreallocation(J_, 3, dnz.data(), onz.data(), nullptr, nullptr));
  PetscCall(MatSetLocalToGlobalMapping(J_, l2g_, l2g_));
  PetscCall(MatSetOption(J_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  PetscCall(MatSetOption(J_, MAT_SYMMETRIC, model.conservative() ? PETSC_TRUE : PETSC_FALSE));
  PetscCall(
      MatSetOption(J_, MAT_SYMMETRY_ETERNAL, model.conservative() ? PETSC_TRUE : PETSC_FALSE));
  cols.resize(no);
  PetscCall(insert_pattern(cols));
  cols.clear();
  cols.shrink_to_fit();
  PetscCall(build_layout());
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Fix the nonzero pattern once: explicit zeros at every block of every owned block row.
PetscErrorCode Assembler::insert_pattern(const std::vector<std::vector<PetscInt>> &cols) {
  PetscFunctionBeginUser;
  const LocalMesh &m = model_->mesh();
  std::vector<PetscScalar> zeros;
  for (int v = 0; v < m.num_owned; ++v) {
    const PetscInt row = m.global[v], nc = static_cast<PetscInt>(cols[v].size());
    zeros.assign(9 * nc, 0.0);
    PetscCall(MatSetValuesBlocked(J_, 1, &row, nc, cols[v].data(), zeros.data(), INSERT_VALUES));
  }
  PetscCall(MatAssemblyBegin(J_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(J_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatSetOption(J_, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Copy the CSR structure of the local parts, and map ghost vertices to off-diagonal columns.
PetscErrorCode Assembler::build_layout() {
  Mat parts[2];
  const PetscInt *garray;
  PetscFunctionBeginUser;
  PetscCall(local_parts(J_, &parts[0], &parts[1], &garray));
  std::vector<PetscInt> *ia[2] = {&layout_.ia_d, &layout_.ia_o};
  std::vector<PetscInt> *ja[2] = {&layout_.ja_d, &layout_.ja_o};
  PetscInt ncols_o = 0;
  for (int k = 0; k < 2; ++k) {
    if (!parts[k]) continue;
    PetscInt n;
    const PetscInt *i, *j;
    PetscBool done;
    PetscCall(MatGetRowIJ(parts[k], 0, PETSC_FALSE, PETSC_FALSE, &n, &i, &j, &done));
    PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "MatGetRowIJ is not supported here");
    ia[k]->assign(i, i + n + 1);
    ja[k]->assign(j, j + i[n]);
    PetscCall(MatRestoreRowIJ(parts[k], 0, PETSC_FALSE, PETSC_FALSE, &n, &i, &j, &done));
    if (k == 1) PetscCall(MatGetSize(parts[1], nullptr, &ncols_o));
  }
  const LocalMesh &m = model_->mesh();
  layout_.bcol.assign(m.num_ghost(), -1);
  for (int g = 0; g < m.num_ghost(); ++g) {
    if (!garray) break;
    const PetscInt want = 3 * m.global[m.num_owned + g];
    const PetscInt *p = std::lower_bound(garray, garray + ncols_o, want);
    if (p != garray + ncols_o && *p == want) layout_.bcol[g] = static_cast<PetscInt>(p - garray);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::create_vector(Vec *v) const {
  PetscFunctionBeginUser;
  PetscCall(VecDuplicate(work_, v));
  PetscCall(VecZeroEntries(*v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::gather_local(Vec u, double lambda) {
  Vec loc;
  const PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(VecCopy(u, work_));
  PetscCall(VecGhostUpdateBegin(work_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGhostUpdateEnd(work_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGhostGetLocalForm(work_, &loc));
  PetscCall(VecGetArrayRead(loc, &a));
  std::copy(a, a + ulocal_.size(), ulocal_.begin());
  PetscCall(VecRestoreArrayRead(loc, &a));
  PetscCall(VecGhostRestoreLocalForm(work_, &loc));
  model_->apply_constraints(ulocal_.data(), lambda);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::local_values(Vec u, double lambda, std::vector<double> &local) {
  PetscFunctionBeginUser;
  PetscCall(gather_local(u, lambda));
  local = ulocal_;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::impose_constraints(Vec u, double lambda) const {
  PetscScalar *a;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(u, &n));
  PetscCall(VecGetArray(u, &a));
  const auto &dofs = model_->constrained_dofs();
  const auto &vals = model_->constrained_values();
  for (std::size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i] < n) a[dofs[i]] = lambda * vals[i];
  PetscCall(VecRestoreArray(u, &a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::energy(Vec u, double lambda, double *E, EnergyParts *parts) {
  PetscFunctionBeginUser;
  const double t0 = MPI_Wtime();
  PetscCall(gather_local(u, lambda));
  EnergyParts p = model_->evaluate(ulocal_.data(), lambda, nullptr, nullptr);
  double v[3] = {p.membrane, p.bending, p.loads};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, v, 3, MPI_DOUBLE, MPI_SUM, model_->mesh().comm));
  p.membrane = v[0];
  p.bending = v[1];
  p.loads = v[2];
  *E = p.total();
  if (parts) *parts = p;
  assembly_seconds_ += MPI_Wtime() - t0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::residual(Vec u, double lambda, Vec F) {
  Vec loc;
  PetscScalar *a;
  PetscFunctionBeginUser;
  const double t0 = MPI_Wtime();
  PetscCall(gather_local(u, lambda));
  std::fill(glocal_.begin(), glocal_.end(), 0.0);
  model_->evaluate(ulocal_.data(), lambda, glocal_.data(), nullptr);
  PetscCall(VecGhostGetLocalForm(work_, &loc));
  PetscCall(VecGetArray(loc, &a));
  std::copy(glocal_.begin(), glocal_.end(), a);
  PetscCall(VecRestoreArray(loc, &a));
  PetscCall(VecGhostRestoreLocalForm(work_, &loc));
  PetscCall(VecGhostUpdateBegin(work_, ADD_VALUES, SCATTER_REVERSE));
  PetscCall(VecGhostUpdateEnd(work_, ADD_VALUES, SCATTER_REVERSE));
  PetscCall(VecCopy(work_, F));
  // Constrained rows: u_i - lambda u_bar_i.
  const PetscScalar *ua;
  PetscInt n;
  PetscCall(VecGetLocalSize(F, &n));
  PetscCall(VecGetArray(F, &a));
  PetscCall(VecGetArrayRead(u, &ua));
  const auto &dofs = model_->constrained_dofs();
  const auto &vals = model_->constrained_values();
  for (std::size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i] < n) a[dofs[i]] = ua[dofs[i]] - lambda * vals[i];
  PetscCall(VecRestoreArrayRead(u, &ua));
  PetscCall(VecRestoreArray(F, &a));
  assembly_seconds_ += MPI_Wtime() - t0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::jacobian(Vec u, double lambda, Mat J) {
  Mat Ad, Ao;
  const PetscInt *garray;
  PetscScalar *vd, *vo = nullptr;
  PetscFunctionBeginUser;
  PetscCheck(J == J_, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "the Jacobian must be assembled into the assembler's own matrix");
  const double t0 = MPI_Wtime();
  PetscCall(gather_local(u, lambda));
  PetscCall(MatZeroEntries(J));
  PetscCall(local_parts(J, &Ad, &Ao, &garray));
  PetscCall(MatSeqAIJGetArray(Ad, &vd));
  if (Ao) PetscCall(MatSeqAIJGetArray(Ao, &vo));
  const LocalMesh &m = model_->mesh();
  CsrSink sink(layout_, constrained_, m.global, m.num_owned, vd, vo);
  model_->evaluate(ulocal_.data(), lambda, nullptr, &sink);
  // Identity rows and columns of the owned constrained dofs.
  for (int d : model_->constrained_dofs()) {
    if (d >= 3 * m.num_owned) continue;
    const PetscInt *row = layout_.ja_d.data() + layout_.ia_d[d];
    const PetscInt *end = layout_.ja_d.data() + layout_.ia_d[d + 1];
    vd[layout_.ia_d[d] + (std::lower_bound(row, end, static_cast<PetscInt>(d)) - row)] += 1.0;
  }
  PetscCall(MatSeqAIJRestoreArray(Ad, &vd));
  if (Ao) PetscCall(MatSeqAIJRestoreArray(Ao, &vo));
  PetscCall(sink.flush_remote(J));
  PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  assembly_seconds_ += MPI_Wtime() - t0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
