// The preconditioning matrix of domain decomposition (PCBDDC), a MATIS: each rank's local matrix
// is the sum of the Hessians of its own elements (the Neumann matrix of its subdomain), on the
// dofs those elements touch, plus the membrane Hessians of the other ranks' triangles its
// stencils reach across the partition (the neighbour triangle of a hinge or a mid-edge flap:
// Model::guest_membrane_hessians). Every element is evaluated by exactly one rank, so without the
// guests the sum of the local matrices would be the Jacobian on the free dofs; the guests make it
// the Jacobian plus at most a few times the membrane stiffness of the triangles along the
// partition (P between J and a small multiple of J: a preconditioner, the Krylov operator is the
// MPIAIJ Jacobian). Without them a far vertex had bending stiffness only in its in-plane
// directions in the subdomain that borrows it, about (t/h)^2 times too soft: on Scordelis-Lo
// (1.3e5 unknowns, 2 ranks) the CG iterations grew from 58 to 186 from t/R = 1e-2 to 1e-4 and
// CG diverged at 1e-5; with them 27, 27, 27 and 36 (docs/SCALING.md).
// Constrained dofs: no element entries in their rows or columns, and 1 on the diagonal of every
// local matrix that holds them (the global diagonal is the number of subdomains that share the
// dof: the preconditioning matrix's business only, J itself has 1 there).
#include "thinshell/assembly/assembler.hpp"

#include <algorithm>

namespace thinshell {

namespace {

// Adds element Hessians into the local matrix of the MATIS, in its local numbering (-1: a
// constrained dof, which MatSetValues skips).
class SubdomainSink final : public ElementSink {
public:
  SubdomainSink(Mat A, const Assembler::NodeMap &N, const std::vector<PetscInt> &sub,
                const std::vector<char> &fixed)
      : A_(A), N_(N), sub_(sub), fixed_(fixed) {}
  void add(int n, const int *v, const double *H) override {
    if (err_) return;
    constexpr int kMax = 64;
    PetscInt idx[kMax];
    int m = 0;
    for (int a = 0; a < n; ++a)
      for (int c = 0; c < N_.width(v[a]); ++c) {
        if (m == kMax) {
          err_ = PETSC_ERR_PLIB; // more dofs than any element has
          return;
        }
        const int d = N_.ldof(v[a]) + c;
        idx[m++] = fixed_[d] ? -1 : sub_[d];
      }
    err_ = MatSetValues(A_, m, idx, m, idx, H, ADD_VALUES);
  }
  PetscErrorCode error() const { return err_; }

private:
  Mat A_;
  const Assembler::NodeMap &N_;
  const std::vector<PetscInt> &sub_;
  const std::vector<char> &fixed_;
  PetscErrorCode err_ = PETSC_SUCCESS;
};

} // namespace

PetscErrorCode Assembler::setup_subdomain_matrix() {
  const NodeMap &N = nodes_;
  const int nnodes = N.nl + N.nel;
  PetscFunctionBeginUser;
  if (P_) PetscFunctionReturn(PETSC_SUCCESS);
  // The nodes this rank's elements touch, and their node adjacency.
  std::vector<std::vector<int>> adj(nnodes);
  model_->for_each_stencil([&](int n, const int *v) {
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        adj[v[a]].push_back(v[b]);
  });
  const int ndof = model_->num_local_dofs();
  sub_dof_.assign(ndof, -1);
  std::vector<PetscInt> l2g;
  std::vector<int> first(nnodes, -1);
  for (int n = 0; n < nnodes; ++n) {
    auto &a = adj[n];
    if (a.empty()) continue;
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    first[n] = static_cast<int>(l2g.size());
    for (int c = 0; c < N.width(n); ++c) {
      sub_dof_[N.ldof(n) + c] = static_cast<PetscInt>(l2g.size());
      l2g.push_back(N.gdof(n) + c);
    }
  }
  const PetscInt nsub = static_cast<PetscInt>(l2g.size());
  std::vector<PetscInt> nnz(nsub, 0);
  sub_fixed_.clear();
  for (int n = 0; n < nnodes; ++n) {
    if (first[n] < 0) continue;
    PetscInt w = 0;
    for (int b : adj[n])
      w += N.width(b);
    for (int c = 0; c < N.width(n); ++c) {
      nnz[first[n] + c] = w;
      if (constrained_[N.ldof(n) + c]) sub_fixed_.push_back(first[n] + c);
    }
  }
  ISLocalToGlobalMapping map;
  PetscCall(ISLocalToGlobalMappingCreate(model_->mesh().comm, 1, nsub, l2g.data(),
                                         PETSC_COPY_VALUES, &map));
  const PetscInt owned = N.owned_dofs();
  PetscCall(MatCreateIS(model_->mesh().comm, 1, owned, owned, PETSC_DETERMINE, PETSC_DETERMINE, map,
                        map, &P_));
  PetscCall(ISLocalToGlobalMappingDestroy(&map));
  Mat A;
  PetscCall(MatCreateSeqAIJ(PETSC_COMM_SELF, nsub, nsub, 0, nnz.data(), &A));
  PetscCall(MatSetOption(A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  PetscCall(MatISSetLocalMat(P_, A));
  PetscCall(MatDestroy(&A));
  const PetscBool sym = model_->conservative() ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(MatSetOption(P_, MAT_SYMMETRIC, sym));
  PetscCall(MatSetOption(P_, MAT_SYMMETRY_ETERNAL, sym));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::subdomain_dirichlet(IS *is) const {
  PetscFunctionBeginUser;
  PetscCheck(P_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "no subdomain matrix (setup_subdomain_matrix)");
  PetscCall(ISCreateGeneral(PETSC_COMM_SELF, static_cast<PetscInt>(sub_fixed_.size()),
                            sub_fixed_.data(), PETSC_COPY_VALUES, is));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// A vertex that one rank's elements touch but none of its triangles holds (the far vertex of a
// hinge or mid-edge stencil across the partition): on every rank that holds it, a primal (coarse)
// unknown. Without membrane terms (no guests) its in-plane motion is (nearly) free in the
// borrowing rank's Neumann matrix, which would be singular beyond what the coarse space
// constrains; with the guest membranes, the subdomain problems are still indefinite without
// these primal vertices (Scordelis-Lo, 2 ranks: CG stopped with DIVERGED_INDEFINITE_PC).
PetscErrorCode Assembler::subdomain_primal(IS *is) {
  const NodeMap &N = nodes_;
  Vec loc;
  PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCheck(P_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "no subdomain matrix (setup_subdomain_matrix)");
  std::vector<char> in_triangle(N.nl, 0);
  for (const auto &t : model_->mesh().tri)
    for (int v : t)
      in_triangle[v] = 1;
  PetscCall(VecGhostGetLocalForm(work_, &loc));
  PetscCall(VecZeroEntries(loc)); // owned and ghost entries
  PetscCall(VecGetArray(loc, &a));
  for (int v = 0; v < N.nl; ++v)
    if (!in_triangle[v] && sub_dof_[N.ldof(v)] >= 0) a[N.plocal(v)] = 1.0;
  PetscCall(VecRestoreArray(loc, &a));
  PetscCall(VecGhostRestoreLocalForm(work_, &loc));
  PetscCall(VecGhostUpdateBegin(work_, ADD_VALUES, SCATTER_REVERSE));
  PetscCall(VecGhostUpdateEnd(work_, ADD_VALUES, SCATTER_REVERSE));
  PetscCall(VecGhostUpdateBegin(work_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGhostUpdateEnd(work_, INSERT_VALUES, SCATTER_FORWARD));
  std::vector<PetscInt> primal;
  PetscCall(VecGhostGetLocalForm(work_, &loc));
  PetscCall(VecGetArray(loc, &a));
  for (int v = 0; v < N.nl; ++v)
    if (PetscRealPart(a[N.plocal(v)]) > 0)
      for (int c = 0; c < 3; ++c) {
        const int d = N.ldof(v) + c;
        if (sub_dof_[d] >= 0 && !constrained_[d]) primal.push_back(sub_dof_[d]);
      }
  PetscCall(VecRestoreArray(loc, &a));
  PetscCall(VecGhostRestoreLocalForm(work_, &loc));
  PetscCall(ISCreateGeneral(PETSC_COMM_SELF, static_cast<PetscInt>(primal.size()), primal.data(),
                            PETSC_COPY_VALUES, is));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Assembler::subdomain_fields(std::vector<IS> &fields) const {
  const NodeMap &N = nodes_;
  PetscFunctionBeginUser;
  PetscCheck(P_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "no subdomain matrix (setup_subdomain_matrix)");
  std::vector<std::vector<PetscInt>> f(model_->edge_dofs() ? 4 : 3);
  for (int n = 0; n < N.nl + N.nel; ++n)
    for (int c = 0; c < N.width(n); ++c) {
      const PetscInt d = sub_dof_[N.ldof(n) + c];
      if (d >= 0) f[n < N.nl ? c : 3].push_back(d);
    }
  fields.resize(f.size());
  for (std::size_t k = 0; k < f.size(); ++k)
    PetscCall(ISCreateGeneral(PETSC_COMM_SELF, static_cast<PetscInt>(f[k].size()), f[k].data(),
                              PETSC_COPY_VALUES, &fields[k]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The state is in ulocal_ (gather_local was called for the Jacobian). The element Hessians are
// evaluated a second time here, after the MPIAIJ's plan: only on the bddc path, where they are a
// few % of a solve (Scordelis-Lo at 1.3e5 unknowns: 4.4 s of assembly in 230 s).
PetscErrorCode Assembler::assemble_subdomains(double lambda) {
  Mat A;
  PetscFunctionBeginUser;
  PetscCall(MatISGetLocalMat(P_, &A));
  PetscCall(MatZeroEntries(A));
  SubdomainSink sink(A, nodes_, sub_dof_, constrained_);
  model_->evaluate(ulocal_.data(), lambda, nullptr, &sink);
  model_->guest_membrane_hessians(ulocal_.data(), &sink);
  PetscCall(sink.error());
  for (PetscInt d : sub_fixed_)
    PetscCall(MatSetValue(A, d, d, 1.0, ADD_VALUES));
  PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatISRestoreLocalMat(P_, &A));
  PetscCall(MatAssemblyBegin(P_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(P_, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
