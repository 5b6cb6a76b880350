#include "thinshell/assembly/assembler.hpp"

#include "jacobian_plan.hpp"

#include <algorithm>
#include <functional>
#include <numeric>

namespace thinshell {

Assembler::Assembler() : plan_(std::make_unique<JacobianPlan>()) {}

Assembler::~Assembler() {
  VecDestroy(&work_);
  MatDestroy(&J_);
  MatDestroy(&P_);
}

int Assembler::jacobian_recordings() const {
  return plan_->recordings();
}

PetscErrorCode Assembler::setup(const Model &model) {
  PetscFunctionBeginUser;
  PetscCall(VecDestroy(&work_)); // a second setup starts afresh
  PetscCall(MatDestroy(&J_));
  PetscCall(MatDestroy(&P_));
  model_ = &model;
  const LocalMesh &m = model.mesh();
  const int nl = m.num_local(), no = m.num_owned;
  const bool edges = model.edge_dofs();
  MPI_Comm comm = m.comm;
  PetscMPIInt size, rank;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));

  // Node map: global dof numbers of every local vertex and edge.
  NodeMap &N = nodes_;
  N = NodeMap();
  N.nl = nl;
  N.no = no;
  N.nel = edges ? m.num_local_edges() : 0;
  N.neo = edges ? m.num_owned_edges : 0;
  std::vector<PetscInt> vbegin(size + 1, 0), ebegin(size + 1, 0), dbegin(size + 1, 0);
  for (int r = 0; r < size; ++r) {
    vbegin[r + 1] = vbegin[r] + m.owned_per_rank[r];
    ebegin[r + 1] = ebegin[r] + (edges ? m.owned_edges_per_rank[r] : 0);
    dbegin[r + 1] = dbegin[r] + 3 * m.owned_per_rank[r] + (edges ? m.owned_edges_per_rank[r] : 0);
  }
  auto owner = [](const std::vector<PetscInt> &begin, PetscInt g) {
    return static_cast<int>(std::upper_bound(begin.begin(), begin.end(), g) - begin.begin()) - 1;
  };
  N.vertex_gdof.resize(nl);
  for (int v = 0; v < nl; ++v) {
    const int r = owner(vbegin, m.global[v]);
    N.vertex_gdof[v] = dbegin[r] + 3 * (m.global[v] - vbegin[r]);
  }
  N.edge_gdof.resize(N.nel);
  for (int e = 0; e < N.nel; ++e) {
    const int r = owner(ebegin, m.edge_global[e]);
    N.edge_gdof[e] = dbegin[r] + 3 * m.owned_per_rank[r] + (m.edge_global[e] - ebegin[r]);
  }
  global_dofs_ = dbegin[size];
  const int nnodes = nl + N.nel;
  const int ndof_local = model.num_local_dofs();

  // Ghosted work vector (block size 3 without edge unknowns) and the local-state permutation.
  std::vector<PetscInt> ghosts;
  if (!edges) {
    ghosts.assign(m.global.begin() + no, m.global.end());
    PetscCall(VecCreateGhostBlock(comm, 3, 3 * no, PETSC_DECIDE,
                                  static_cast<PetscInt>(ghosts.size()), ghosts.data(), &work_));
    perm_.clear();
  } else {
    for (int v = no; v < nl; ++v)
      for (int c = 0; c < 3; ++c)
        ghosts.push_back(N.vertex_gdof[v] + c);
    for (int e = N.neo; e < N.nel; ++e)
      ghosts.push_back(N.edge_gdof[e]);
    PetscCall(VecCreateGhost(comm, N.owned_dofs(), PETSC_DECIDE,
                             static_cast<PetscInt>(ghosts.size()), ghosts.data(), &work_));
    perm_.assign(ndof_local, 0);
    for (int n = 0; n < nnodes; ++n)
      for (int c = 0; c < N.width(n); ++c)
        perm_[N.ldof(n) + c] = N.plocal(n) + c;
  }
  ulocal_.assign(ndof_local, 0.0);
  glocal_.assign(ndof_local, 0.0);
  constrained_.assign(ndof_local, 0);
  for (int d : model.constrained_dofs())
    constrained_[d] = 1;

  // Node sparsity: the nodes (by first global dof) of every node row, from every stencil.
  std::vector<std::vector<PetscInt>> cols(nnodes);
  for (int n = 0; n < nnodes; ++n)
    if (N.owned(n)) cols[n].push_back(N.gdof(n));
  model.for_each_stencil([&](int n, const int *v) {
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        cols[v[a]].push_back(N.gdof(v[b]));
  });
  for (auto &c : cols) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  // Rows of ghost nodes go to their owners, in increasing global dof (so by owner rank): the
  // order of the values the Jacobian sends them (JacobianPlan).
  JacobianPlan::GhostRows ghost_rows;
  for (int n = 0; n < nnodes; ++n)
    if (!N.owned(n)) ghost_rows.node.push_back(n);
  std::sort(ghost_rows.node.begin(), ghost_rows.node.end(),
            [&](int a, int b) { return N.gdof(a) < N.gdof(b); });
  std::vector<std::vector<PetscInt>> out(size); // (row, ncols, cols...) per destination
  for (int n : ghost_rows.node) {
    const PetscInt g = N.gdof(n);
    const int r = owner(dbegin, g);
    out[r].push_back(g);
    out[r].push_back(static_cast<PetscInt>(cols[n].size()));
    out[r].insert(out[r].end(), cols[n].begin(), cols[n].end());
    ghost_rows.owner.push_back(r);
    ghost_rows.cols.push_back(cols[n]);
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
  JacobianPlan::IncomingRows incoming;
  for (int r = 0; r < size; ++r)
    if (rcount[r] > 0) {
      incoming.from.push_back(r);
      incoming.rows.emplace_back(rbuf.begin() + rdispl[r], rbuf.begin() + rdispl[r + 1]);
    }
  const PetscInt lo = dbegin[rank], hi = dbegin[rank + 1];
  auto owned_node_of = [&](PetscInt g) {
    const PetscInt d = g - lo;
    return d < 3 * no ? static_cast<int>(d / 3) : nl + static_cast<int>(d - 3 * no);
  };
  for (std::size_t k = 0; k < rbuf.size();) {
    const PetscInt nc = rbuf[k + 1];
    auto &c = cols[owned_node_of(rbuf[k])];
    c.insert(c.end(), rbuf.begin() + k + 2, rbuf.begin() + k + 2 + nc);
    k += 2 + nc;
  }
  // Width of a column node from its first global dof (3 for vertices, 1 for edges).
  auto col_width = [&](PetscInt g) {
    if (!edges) return 3;
    const int r = owner(dbegin, g);
    return g - dbegin[r] < 3 * m.owned_per_rank[r] ? 3 : 1;
  };
  const int bs = edges ? 1 : 3;
  std::vector<PetscInt> dnz(N.owned_dofs() / bs), onz(N.owned_dofs() / bs);
  for (int n = 0; n < nnodes; ++n) {
    if (!N.owned(n)) continue;
    auto &c = cols[n];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    PetscInt d = 0, o = 0;
    for (PetscInt g : c)
      ((g >= lo && g < hi) ? d : o) += col_width(g) / bs;
    for (int i = 0; i < N.width(n) / bs; ++i) {
      dnz[N.plocal(n) / bs + i] = d;
      onz[N.plocal(n) / bs + i] = o;
    }
  }
  PetscCall(MatCreate(comm, &J_));
  PetscCall(MatSetSizes(J_, N.owned_dofs(), N.owned_dofs(), PETSC_DETERMINE, PETSC_DETERMINE));
  PetscCall(MatSetType(J_, MATAIJ));
  if (!edges) PetscCall(MatSetBlockSize(J_, 3));
  PetscCall(MatXAIJSetPreallocation(J_, bs, dnz.data(), onz.data(), nullptr, nullptr));
  PetscCall(MatSetOption(J_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  // Every row is added by its owner (JacobianPlan sends ghost rows itself): nothing is stashed,
  // and MatAssemblyBegin/End need not communicate.
  PetscCall(MatSetOption(J_, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE));
  PetscCall(MatSetOption(J_, MAT_SYMMETRIC, model.conservative() ? PETSC_TRUE : PETSC_FALSE));
  PetscCall(
      MatSetOption(J_, MAT_SYMMETRY_ETERNAL, model.conservative() ? PETSC_TRUE : PETSC_FALSE));
  PetscCall(insert_pattern(cols, col_width));
  cols.clear();
  cols.shrink_to_fit();
  std::vector<PetscInt> identity_rows;
  for (int dl : model.constrained_dofs()) {
    const PetscInt d = petsc_local(dl);
    if (d < N.owned_dofs()) identity_rows.push_back(d);
  }
  PetscCall(plan_->setup(J_, nodes_, constrained_, identity_rows, std::move(ghost_rows), incoming,
                         col_width));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Fix the nonzero pattern once: explicit zeros at every dof of every owned node row.
PetscErrorCode Assembler::insert_pattern(const std::vector<std::vector<PetscInt>> &cols,
                                         const std::function<int(PetscInt)> &col_width) {
  PetscFunctionBeginUser;
  std::vector<PetscScalar> zeros;
  std::vector<PetscInt> cidx;
  const int nnodes = nodes_.nl + nodes_.nel;
  for (int n = 0; n < nnodes; ++n) {
    if (!nodes_.owned(n)) continue;
    cidx.clear();
    for (PetscInt g : cols[n])
      for (int j = 0; j < col_width(g); ++j)
        cidx.push_back(g + j);
    PetscInt rows[3];
    const int w = nodes_.width(n);
    for (int i = 0; i < w; ++i)
      rows[i] = nodes_.gdof(n) + i;
    zeros.assign(w * cidx.size(), 0.0);
    PetscCall(MatSetValues(J_, w, rows, static_cast<PetscInt>(cidx.size()), cidx.data(),
                           zeros.data(), INSERT_VALUES));
  }
  PetscCall(MatAssemblyBegin(J_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(J_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatSetOption(J_, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE));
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
  PetscCall(PetscLogEventBegin(assembly_events().gather, u, 0, 0, 0));
  PetscCall(VecCopy(u, work_));
  PetscCall(VecGhostUpdateBegin(work_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGhostUpdateEnd(work_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGhostGetLocalForm(work_, &loc));
  PetscCall(VecGetArrayRead(loc, &a));
  if (perm_.empty())
    std::copy(a, a + ulocal_.size(), ulocal_.begin());
  else
    for (std::size_t i = 0; i < ulocal_.size(); ++i)
      ulocal_[i] = a[perm_[i]];
  PetscCall(VecRestoreArrayRead(loc, &a));
  PetscCall(VecGhostRestoreLocalForm(work_, &loc));
  model_->apply_constraints(ulocal_.data(), lambda);
  PetscCall(PetscLogEventEnd(assembly_events().gather, u, 0, 0, 0));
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
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const PetscInt p = petsc_local(dofs[i]);
    if (p < n) a[p] = lambda * vals[i];
  }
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
  if (perm_.empty())
    std::copy(glocal_.begin(), glocal_.end(), a);
  else
    for (std::size_t i = 0; i < glocal_.size(); ++i)
      a[perm_[i]] = glocal_[i];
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
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const PetscInt p = petsc_local(dofs[i]);
    if (p < n) a[p] = ua[p] - lambda * vals[i];
  }
  PetscCall(VecRestoreArrayRead(u, &ua));
  PetscCall(VecRestoreArray(F, &a));
  assembly_seconds_ += MPI_Wtime() - t0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::jacobian(Vec u, double lambda, Mat J) {
  PetscFunctionBeginUser;
  PetscCheck(J == J_, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "the Jacobian must be assembled into the assembler's own matrix");
  const double t0 = MPI_Wtime();
  PetscCall(gather_local(u, lambda));
  PetscCall(plan_->assemble(*model_, ulocal_.data(), lambda, J));
  if (P_) PetscCall(assemble_subdomains(lambda));
  assembly_seconds_ += MPI_Wtime() - t0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
