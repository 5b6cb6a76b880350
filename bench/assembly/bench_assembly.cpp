// Benchmarks of the Jacobian assembly against its element kernels (Google Benchmark, PETSc main),
// per bending model, on a clamped unit square under pressure (examples/plate_clamped.yaml)
// meshed from meshes/square.geo to about 1e5 unknowns:
//   BM_JacobianAssembly/<case>  the whole Assembler::jacobian: gather of the ghosted state,
//                               kernels, scatter into the matrix, off-rank exchange, assembly
//   BM_JacobianKernels/<case>   the same Model::evaluate with a sink that only touches each
//                               element Hessian: the kernels alone, the floor of the assembly
//   BM_Recovery/<case>          the patch recovery of the resultants and the error estimate
//                               from them (src/assembly/recovery.cpp), as every step does
//   BM_MatZeroEntries/<case>, BM_MatAssembly/<case> (MatAssemblyBegin/End of the assembled
//                               matrix, as the Jacobian calls it), BM_Residual/<case>
// Cases hinge, morley, midedge, and morley_section (an isotropic section of its own) and
// morley_laminate (an angle-ply laminate): their ratios to morley are the price of sections.
// The ratio of the first two is the assembly's overhead over its kernels (the mesh layer numbers
// vertices, edges and elements along a Morton curve, src/mesh/distribute.cpp: in gmsh's order
// the hinge case took 2.3 times its kernels, 1.8 in this one). Measures only, never passes or
// fails.
//
// On several ranks (mpiexec -n N bench_assembly) every iteration's time is the slowest rank's
// (manual time, reduced with MPI_MAX), so that every rank's Google Benchmark takes the same
// decisions (iteration counts) and the collectives match (so no --benchmark_enable_random_
// interleaving there: each rank would shuffle its own way); rank 0 prints. Each benchmark also
// reports the minimum over repetitions (--benchmark_repetitions=N): on a shared machine the
// least disturbed run.
#include <benchmark/benchmark.h>

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/assembly/recovery.hpp"
#include "thinshell/case/case.hpp"
#include "thinshell/model/bending.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

using namespace thinshell;

namespace {

struct ModelCase {
  const char *name, *bending;
  double mesh_size;  ///< about 1e5 unknowns on meshes/square.geo
  const char *extra; ///< more options: the sections
};
// The square's surface group 'plate' with a section of its own: one isotropic layer (the
// isotropic kernels, through the section lookup), and the angle-ply [45/-45/-45/45] of
// tests/sections (the section kernels).
#define ISO_SECTION                                                                                \
  "-material_steel_E 1.092e6 -material_steel_nu 0.3 -section_plate_thickness 0.01 "                \
  "-section_plate_material steel"
#define LAMINATE_SECTION                                                                           \
  "-material_ud_E1 25e3 -material_ud_E2 1e3 -material_ud_G12 500 -material_ud_nu12 0.25 "          \
  "-section_plate_plies ud,ud,ud,ud -section_plate_ply_thickness 0.0025 "                          \
  "-section_plate_ply_angle 45,-45,-45,45"
// hinge/midedge: 3 per vertex (h = 0.006: 32556 vertices, 97668 unknowns); morley: 3 per vertex
// and 1 per edge (h = 0.0085: 16284 vertices, 48377 edges, 97229 unknowns).
const ModelCase kCases[] = {{"hinge", "hinge", 0.006, ""},
                            {"morley", "morley", 0.0085, ""},
                            {"midedge", "midedge", 0.006, ""},
                            {"morley_section", "morley", 0.0085, ISO_SECTION},
                            {"morley_laminate", "morley", 0.0085, LAMINATE_SECTION}};

struct Problem {
  LocalMesh mesh;
  Case c;
  Model model;
  Assembler assembler;
  Vec u = nullptr, F = nullptr;
  std::vector<double> local; ///< the local state of u (constraints imposed)
  double lambda = 1.0;
  ~Problem() {
    VecDestroy(&u);
    VecDestroy(&F);
  }
};

#define BENCH_CHECK(call)                                                                          \
  do {                                                                                             \
    if ((call) != 0) {                                                                             \
      std::fprintf(stderr, "bench_assembly: %s failed\n", #call);                                  \
      std::abort();                                                                                \
    }                                                                                              \
  } while (0)

// Clamped square plate under pressure, at a smooth displaced state (so that every kernel does its
// generic work), identical on any number of ranks.
std::unique_ptr<Problem> build(const ModelCase &mc) {
  auto p = std::make_unique<Problem>();
  char options[1024];
  std::snprintf(options, sizeof options,
                "-mesh_file %s/meshes/square.geo -mesh_size %g -model_bending %s "
                "-material_E 1.092e6 -material_nu 0.3 -material_thickness 0.01 "
                "-bc_clamped boundary -load_pressure 1e-4 %s",
                THINSHELL_SOURCE_DIR, mc.mesh_size, mc.bending, mc.extra);
  BENCH_CHECK(PetscOptionsClear(nullptr));
  BENCH_CHECK(PetscOptionsInsertString(nullptr, options));
  BENCH_CHECK(read_case(PETSC_COMM_WORLD, "", 0, nullptr, bending_model_choices(), p->c));
  const BendingModelInfo &bm = bending_model(p->c.model.bending);
  MeshReadOptions ropts;
  ropts.mesh_size = p->c.mesh.size;
  BENCH_CHECK(load_local_mesh(PETSC_COMM_WORLD, p->c.mesh.file, ropts, PartitionMethod::Metis,
                              p->mesh, bm.flaps, bm.edges));
  BENCH_CHECK(p->model.setup(p->c, p->mesh));
  BENCH_CHECK(p->assembler.setup(p->model));
  BENCH_CHECK(p->assembler.create_vector(&p->u));
  BENCH_CHECK(p->assembler.create_vector(&p->F));
  PetscScalar *a;
  BENCH_CHECK(VecGetArray(p->u, &a));
  for (int v = 0; v < p->mesh.num_owned; ++v) {
    const auto &x = p->mesh.x[v];
    for (int d = 0; d < 3; ++d)
      a[3 * v + d] = 1e-3 * std::sin(1.3 * x[0] + 2.1 * x[1] + 0.7 * x[2] + 1.7 * d + 0.3);
  }
  for (int e = 0; e < p->mesh.num_owned_edges; ++e)
    a[3 * p->mesh.num_owned + e] = 1e-3 * std::cos(0.7 * e);
  BENCH_CHECK(VecRestoreArray(p->u, &a));
  BENCH_CHECK(p->assembler.impose_constraints(p->u, p->lambda));
  BENCH_CHECK(p->assembler.local_values(p->u, p->lambda, p->local));
  // One Jacobian before timing: the first records the positions the later ones replay.
  BENCH_CHECK(p->assembler.jacobian(p->u, p->lambda, p->assembler.matrix()));
  return p;
}

// Built on first use (every rank runs the same benchmarks in the same order), kept for the case's
// other benchmarks, destroyed before PetscFinalize.
std::map<std::string, std::unique_ptr<Problem>> &problems() {
  static std::map<std::string, std::unique_ptr<Problem>> cache;
  return cache;
}
Problem &problem(const ModelCase &mc) {
  auto &p = problems()[mc.name];
  if (!p) p = build(mc);
  return *p;
}

// A sink that only reads each element Hessian (its first and last entries), so that the kernels
// and the model's own copies run but nothing is scattered.
class TouchSink : public ElementSink {
public:
  explicit TouchSink(int num_local) : nl_(num_local) {}
  void add(int n, const int *nodes, const double *hessian) override {
    int m = 0;
    for (int a = 0; a < n; ++a)
      m += nodes[a] < nl_ ? 3 : 1;
    sum_ += hessian[0] + hessian[m * m - 1];
    ++calls_;
  }
  double sum_ = 0.0;
  long calls_ = 0;

private:
  int nl_;
};

// Time one iteration as the slowest rank's.
template <class F> void timed(benchmark::State &state, F &&f) {
  for (auto _ : state) {
    MPI_Barrier(PETSC_COMM_WORLD);
    const double t0 = MPI_Wtime();
    f();
    double t = MPI_Wtime() - t0;
    MPI_Allreduce(MPI_IN_PLACE, &t, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
    state.SetIterationTime(t);
  }
}

void set_counters(benchmark::State &state, Problem &p) {
  state.counters["unknowns"] = static_cast<double>(p.assembler.global_dofs());
  MatInfo info;
  MatGetInfo(p.assembler.matrix(), MAT_GLOBAL_SUM, &info);
  state.counters["nonzeros"] = info.nz_used;
}

void BM_JacobianAssembly(benchmark::State &state, const ModelCase *mc) {
  Problem &p = problem(*mc);
  Mat J = p.assembler.matrix();
  timed(state, [&] { BENCH_CHECK(p.assembler.jacobian(p.u, p.lambda, J)); });
  set_counters(state, p);
  state.counters["recordings"] = p.assembler.jacobian_recordings();
}

void BM_JacobianKernels(benchmark::State &state, const ModelCase *mc) {
  Problem &p = problem(*mc);
  TouchSink sink(p.mesh.num_local());
  timed(state, [&] {
    EnergyParts e = p.model.evaluate(p.local.data(), p.lambda, nullptr, &sink);
    benchmark::DoNotOptimize(e);
  });
  benchmark::DoNotOptimize(sink.sum_);
  long calls = sink.calls_ / std::max<long>(1, static_cast<long>(state.iterations()));
  MPI_Allreduce(MPI_IN_PLACE, &calls, 1, MPI_LONG, MPI_SUM, PETSC_COMM_WORLD);
  state.counters["elements"] = static_cast<double>(calls);
  set_counters(state, p);
}

void BM_Recovery(benchmark::State &state, const ModelCase *mc) {
  Problem &p = problem(*mc);
  const std::vector<Field> fields = p.model.fields(p.local.data(), p.lambda);
  std::vector<const Field *> in;
  for (const char *n : {"membrane_force", "moment", "stress_top", "stress_bottom"})
    for (const Field &f : fields)
      if (f.name == n) in.push_back(&f);
  std::vector<CornerField> corners;
  std::vector<Field> nodal;
  ErrorEstimate est;
  timed(state, [&] {
    BENCH_CHECK(recover_fields(p.mesh, in, 2, corners, nodal));
    BENCH_CHECK(estimate_error(
        p.mesh, *in[0], *in[1], corners[0], corners[1],
        [&](int t) -> const Eigen::Matrix<double, 6, 6> & { return p.model.compliance(t); }, est));
  });
  state.counters["estimate"] = est.total;
}

void BM_MatZeroEntries(benchmark::State &state, const ModelCase *mc) {
  Problem &p = problem(*mc);
  Mat J = p.assembler.matrix();
  timed(state, [&] { BENCH_CHECK(MatZeroEntries(J)); });
  BENCH_CHECK(p.assembler.jacobian(p.u, p.lambda, J)); // leave it assembled with values
}

// What the Jacobian pays for MatAssemblyBegin/End: nothing stashed, the pattern unchanged.
void BM_MatAssembly(benchmark::State &state, const ModelCase *mc) {
  Problem &p = problem(*mc);
  Mat J = p.assembler.matrix();
  timed(state, [&] {
    BENCH_CHECK(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    BENCH_CHECK(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  });
}

void BM_Residual(benchmark::State &state, const ModelCase *mc) {
  Problem &p = problem(*mc);
  timed(state, [&] { BENCH_CHECK(p.assembler.residual(p.u, p.lambda, p.F)); });
}

// Ranks other than 0 report nothing.
class NullReporter : public benchmark::BenchmarkReporter {
public:
  bool ReportContext(const Context &) override { return true; }
  void ReportRuns(const std::vector<Run> &) override {}
};

} // namespace

int main(int argc, char **argv) {
  benchmark::Initialize(&argc, argv);
  if (PetscInitialize(&argc, &argv, nullptr, nullptr)) return 1;
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  using Fn = void (*)(benchmark::State &, const ModelCase *);
  const std::pair<const char *, Fn> benches[] = {{"BM_JacobianAssembly/", BM_JacobianAssembly},
                                                 {"BM_JacobianKernels/", BM_JacobianKernels},
                                                 {"BM_Recovery/", BM_Recovery},
                                                 {"BM_MatZeroEntries/", BM_MatZeroEntries},
                                                 {"BM_MatAssembly/", BM_MatAssembly},
                                                 {"BM_Residual/", BM_Residual}};
  for (const ModelCase &mc : kCases) {
    for (const auto &b : benches) {
      benchmark::RegisterBenchmark((b.first + std::string(mc.name)).c_str(), b.second, &mc)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->ComputeStatistics("min", [](const std::vector<double> &v) {
            return *std::min_element(v.begin(), v.end());
          });
    }
  }
  if (rank == 0) {
    benchmark::RunSpecifiedBenchmarks();
  } else {
    NullReporter quiet;
    benchmark::RunSpecifiedBenchmarks(&quiet);
  }
  benchmark::Shutdown();
  problems().clear();
  return PetscFinalize() ? 1 : 0;
}
