#include "thinshell/solver/memory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace thinshell {

double mem_available() {
  std::FILE *f = std::fopen("/proc/meminfo", "r");
  if (!f) return -1;
  char line[256];
  double kb = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "MemAvailable: %lf kB", &kb) == 1) break;
  std::fclose(f);
  return kb < 0 ? -1 : 1024.0 * kb;
}

double predicted_memory(double unknowns, double nonzeros, int ranks, FactorKind factor) {
  const double n = std::max(2.0, unknowns);
  // 60 MB a rank of its own, and the libraries' code (about 80 MB, shared by the ranks of a
  // machine: counted once). The factor's fit is raised by 1.2 to bound what was measured, not
  // to match it: at 1.15e5 unknowns the largest rank used 1.11 times its share on 1, 2 and 8
  // ranks (tests/ranks measures the proportional set size of each rank).
  double total = ranks * 60e6 + 80e6;
  if (factor != FactorKind::None)
    total += 1.2 * (factor == FactorKind::Cholesky ? 0.65 : 1.0) * 640.0 * n * std::log(n) *
             (ranks > 1 ? 1.17 : 1.0);
  else
    total += 4 * 12.0 * nonzeros + 40 * 8.0 * n;
  return total;
}

PetscErrorCode estimate_memory(const Case &c, const Assembler &assembler, FactorKind factor,
                               MemoryEstimate *est) {
  MPI_Comm comm = assembler.model().mesh().comm;
  MatInfo info;
  PetscMPIInt size, node_size, node_rank;
  MPI_Comm node;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(MatGetInfo(assembler.matrix(), MAT_GLOBAL_SUM, &info));
  *est = MemoryEstimate();
  est->matrix_nonzeros = info.nz_allocated;
  est->direct = factor != FactorKind::None;
  est->factor = factor;
  const double total = predicted_memory(static_cast<double>(assembler.global_dofs()),
                                        est->matrix_nonzeros, size, factor);
  // Ranks on one machine share its memory.
  PetscCallMPI(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node));
  PetscCallMPI(MPI_Comm_size(node, &node_size));
  PetscCallMPI(MPI_Comm_rank(node, &node_rank));
  const double need = total / size * node_size;
  double limit = c.run.memory_limit > 0 ? c.run.memory_limit * 1e9 : -1;
  if (limit < 0 && node_rank == 0) limit = mem_available();
  PetscCallMPI(MPI_Bcast(&limit, 1, MPI_DOUBLE, 0, node));
  PetscCallMPI(MPI_Comm_free(&node));
  // The machine with the least room decides.
  struct {
    double ratio;
    int rank;
  } mine{limit > 0 ? need / limit : 0.0, 0}, worst{0, 0};
  PetscCallMPI(MPI_Comm_rank(comm, &mine.rank));
  PetscCallMPI(MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm));
  double pair[2] = {need, limit};
  PetscCallMPI(MPI_Bcast(pair, 2, MPI_DOUBLE, worst.rank, comm));
  est->needed = pair[0];
  est->limit = pair[1];
  est->machine_share = total > 0 ? est->needed / total : 1;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode estimate_memory(const Case &c, const Assembler &assembler, KSP ksp,
                               MemoryEstimate *est) {
  PC pc;
  PCType pctype;
  PetscFunctionBeginUser;
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCGetType(pc, &pctype));
  const FactorKind factor = !pctype                                ? FactorKind::None
                            : std::strcmp(pctype, PCCHOLESKY) == 0 ? FactorKind::Cholesky
                            : std::strcmp(pctype, PCLU) == 0       ? FactorKind::LU
                                                                   : FactorKind::None;
  PetscCall(estimate_memory(c, assembler, factor, est));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode check_memory(const Case &c, const Assembler &assembler, KSP ksp,
                            MemoryEstimate *est_out) {
  MPI_Comm comm = assembler.model().mesh().comm;
  PetscFunctionBeginUser;
  MemoryEstimate est;
  PetscCall(estimate_memory(c, assembler, ksp, &est));
  if (est_out) *est_out = est;
  const FactorKind factor = est.factor;
  PetscCheck(est.limit <= 0 || est.needed <= est.limit, comm, PETSC_ERR_USER_INPUT,
             "not enough memory: the run would need about %.3g GB on one machine (%" PetscInt_FMT
             " unknowns, %.3g matrix nonzeros%s) but %.3g GB %s; try the iterative solver, which "
             "needs far less memory (-solver iterative), a coarser mesh (a larger -mesh_size), or "
             "more ranks on more machines",
             est.needed / 1e9, assembler.global_dofs(), est.matrix_nonzeros,
             factor == FactorKind::Cholesky ? ", and the direct solver's Cholesky factor"
             : factor == FactorKind::LU     ? ", and the direct solver's LU factor"
                                            : "",
             est.limit / 1e9,
             c.run.memory_limit > 0 ? "is the limit (-memory_limit)"
                                    : "are available there (MemAvailable in /proc/meminfo; "
                                      "-memory_limit GB overrides it)");
  PetscFunctionReturn(PETSC_SUCCESS);
}

double largest_fitting(const MemoryEstimate &m, PetscInt unknowns, int ranks) {
  if (m.limit <= 0) return std::numeric_limits<double>::infinity();
  const double nz_per = m.matrix_nonzeros / std::max<double>(1, unknowns);
  auto need = [&](double n) {
    return predicted_memory(n, nz_per * n, ranks, m.factor) * m.machine_share;
  };
  double lo = 1, hi = 1e12;
  if (need(hi) <= m.limit) return hi;
  for (int it = 0; it < 200 && hi / lo > 1.001; ++it) {
    const double mid = std::sqrt(lo * hi);
    (need(mid) <= m.limit ? lo : hi) = mid;
  }
  return std::floor(lo);
}

} // namespace thinshell
