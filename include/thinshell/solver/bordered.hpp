// Arc-length's Newton update as one Krylov solve: the bordered system
//
//   [ K     -q ] [du]   [r_u]
//   [ c_u^T c_l] [dl] = [r_l]
//
// (K the tangent stiffness, q the load vector, c_u and c_l the constraint's gradient) by GMRES
// on the (n+1) unknowns, preconditioned by the factorization of a nearby tangent K0 that a KSP
// holds (the direct path's reused factor), applied by block elimination with b0 = K0^-1 q:
//
//   z_u' = K0^-1 r_u,   z_l = (r_l - c_u.z_u') / (c_l + c_u.b0),   z_u = z_u' + z_l b0,
//
// which is the exact inverse of the bordered matrix with K0 in place of K. An (n + 1)-vector is
// laid out as the n-vector, the last rank holding one entry more: the bordered unknown. Where K0 =
// K, GMRES converges in one iteration; with the factor of an earlier iterate, in about as many as
// one solve with K on that factor. Two separate solves (K a = r_u, K b = q) cost twice that.
#pragma once

#include "thinshell/petsc_compat.hpp"

#include <petscksp.h>

namespace thinshell {

class BorderedSolver {
public:
  BorderedSolver() = default;
  BorderedSolver(const BorderedSolver &) = delete;
  BorderedSolver &operator=(const BorderedSolver &) = delete;
  ~BorderedSolver();

  /// What one solve did.
  struct Result {
    bool converged = false;
    int iterations = 0;
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    bool singular = false; ///< c_l + c_u.b0 = 0: the preconditioner's elimination is undefined
  };

  /// Solve for (du, dl) with K = `factored`'s operator and its preconditioner's factorization
  /// (kept: the KSP is told to reuse it), to `factored`'s Krylov tolerances. `factor_id`
  /// names that factorization: b0 = K0^-1 q is kept while it and q stay the same (a dead
  /// load). Collective.
  PetscErrorCode solve(KSP factored, long factor_id, Vec q, Vec c_u, double c_l, Vec r_u,
                       double r_l, Vec du, double *dl, Result *res);

private:
  PetscErrorCode setup(Vec like);
  /// y = op on the parts of x: x's n-vector part in xu_, y's in yu_ (their arrays placed
  /// there), x's bordered entry to every rank; op(x_l, &y_l) sets y_u and y_l.
  template <class Op> PetscErrorCode on_parts(Vec x, Vec y, Op &&op);
  /// y = B x, the bordered matrix (K from the current solve).
  static PetscErrorCode mult(Mat B, Vec x, Vec y);
  /// y = P^-1 x, the block elimination with K0's factorization.
  static PetscErrorCode apply(PC pc, Vec x, Vec y);

  MPI_Comm comm_ = MPI_COMM_NULL;
  PetscMPIInt rank_ = 0, last_rank_ = 0;
  PetscInt n_local_ = 0;
  Mat B_ = nullptr;
  KSP ksp_ = nullptr;
  Vec X_ = nullptr, R_ = nullptr;                  // (n + 1)-vectors
  Vec xu_ = nullptr, yu_ = nullptr, b0_ = nullptr; // n-vectors (the first two: views)
  Vec q0_ = nullptr;                               // the q of b0_
  long b0_factor_ = -1;                            // the factorization of b0_
  // The current solve's data.
  Mat K_ = nullptr;
  PC pc0_ = nullptr;
  Vec q_ = nullptr, cu_ = nullptr;
  double cl_ = 0, schur_ = 0;
};

} // namespace thinshell
