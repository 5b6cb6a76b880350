// Output tests on 1 and 2 ranks: ResultWriter (solution.h5, solution.xdmf, summary.json), its
// errors, and probe_displacement. The folder written by WriterTest.TwoStepsAndSummary is then read
// back by tools/check_output.py (see tests/io/CMakeLists.txt).
//
// Options: -io_out DIR (default io_out_np<size>), the folder for the results.
#include "thinshell/io/closest_point.hpp"
#include "thinshell/io/output.hpp"
#include "thinshell/mesh/local_mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>

namespace fs = std::filesystem;
using namespace thinshell;

namespace {

LocalMesh g_mesh;
std::string g_out;

int rank() {
  return g_mesh.rank;
}

/// The test displacement field, a function of the rest position.
Vec3 field(const std::array<double, 3> &x, double s) {
  return {s * x[0] * x[1], s * std::sin(x[1]), s * (x[0] + x[2])};
}

/// Test fields of a step at load factor s: a probe cell tensor and a cell scalar (functions of the
/// triangle's centroid) and a node vector on the owned vertices: the same values on any number of
/// ranks.
std::vector<Field> test_fields(double s) {
  Field tensor{"cell_tensor", FieldCenter::Cell, FieldType::Tensor, {}, true};
  Field scalar{"cell_scalar", FieldCenter::Cell, FieldType::Scalar, {}, false};
  Field node{"node_vector", FieldCenter::Node, FieldType::Vector, {}, false};
  for (const auto &t : g_mesh.tri) {
    std::array<double, 3> c{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        c[d] += g_mesh.x[t[k]][d] / 3;
    tensor.values.insert(tensor.values.end(),
                         {c[0], c[1], s, c[1], c[0] * c[1], 0.0, s, 0.0, -c[0]});
    scalar.values.push_back(s * (c[0] + 2 * c[1]));
  }
  for (int v = 0; v < g_mesh.num_owned; ++v) {
    const Vec3 w = field(g_mesh.x[v], 2 * s);
    node.values.insert(node.values.end(), w.begin(), w.end());
  }
  return {tensor, scalar, node};
}

/// A linear field u = A x + b.
Vec3 linear(const std::array<double, 3> &x) {
  return {0.5 * x[0] - 1.25 * x[1] + 0.1 * x[2] + 0.3, 2 * x[0] + 0.75 * x[1] - 0.2,
          -x[0] + 3 * x[1] + 0.5 * x[2] + 1};
}

/// Values of f at every local vertex (owned, then ghosts).
template <class F> std::vector<double> local_values(F f) {
  std::vector<double> u(3 * static_cast<std::size_t>(g_mesh.num_local()));
  for (int v = 0; v < g_mesh.num_local(); ++v) {
    const Vec3 w = f(g_mesh.x[v]);
    for (int d = 0; d < 3; ++d)
      u[3 * v + d] = w[d];
  }
  return u;
}

/// A displacement Vec (block size 3, owned vertices as its local part) holding u's owned part.
PetscErrorCode make_vec(const std::vector<double> &u, Vec *out) {
  PetscFunctionBeginUser;
  PetscCall(VecCreate(g_mesh.comm, out));
  PetscCall(VecSetSizes(*out, 3 * g_mesh.num_owned, PETSC_DECIDE));
  PetscCall(VecSetBlockSize(*out, 3));
  PetscCall(VecSetType(*out, VECSTANDARD));
  PetscScalar *a;
  PetscCall(VecGetArray(*out, &a));
  for (int i = 0; i < 3 * g_mesh.num_owned; ++i)
    a[i] = u[i];
  PetscCall(VecRestoreArray(*out, &a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/// Rest coordinates of all vertices (owned on some rank), on every rank.
std::vector<std::array<double, 3>> all_vertices() {
  const int n = 3 * g_mesh.num_owned;
  std::vector<double> mine(n);
  for (int v = 0; v < g_mesh.num_owned; ++v)
    for (int d = 0; d < 3; ++d)
      mine[3 * v + d] = g_mesh.x[v][d];
  std::vector<int> counts(g_mesh.size), displs(g_mesh.size, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, g_mesh.comm);
  for (int r = 1; r < g_mesh.size; ++r)
    displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<double> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 g_mesh.comm);
  std::vector<std::array<double, 3>> x(all.size() / 3);
  for (std::size_t v = 0; v < x.size(); ++v)
    x[v] = {all[3 * v], all[3 * v + 1], all[3 * v + 2]};
  return x;
}

/// Rank 0 runs fn (a file operation) once every rank has arrived, and every rank waits for it:
/// no rank may still be reading what fn changes (a file removed under another rank's check).
template <class F> void on_root(F fn) {
  MPI_Barrier(g_mesh.comm);
  if (rank() == 0) fn();
  MPI_Barrier(g_mesh.comm);
}

/// The message of the last PETSc error.
std::string last_error_message(PetscErrorCode ierr) {
  const char *text = nullptr;
  char *specific = nullptr;
  PetscErrorMessage(ierr, &text, &specific);
  return specific ? specific : "";
}

/// Every rank sees the same result.
bool all_ranks(bool b) {
  int v = b, all = 0;
  MPI_Allreduce(&v, &all, 1, MPI_INT, MPI_MIN, g_mesh.comm);
  return all == 1;
}

/// On ranks other than 0: print failed assertions only, marked with the rank.
class FailurePrinter : public ::testing::EmptyTestEventListener {
  void OnTestPartResult(const ::testing::TestPartResult &r) override {
    if (r.failed())
      std::fprintf(stderr, "[rank %d] %s:%d: failure\n%s\n", rank(),
                   r.file_name() ? r.file_name() : "?", r.line_number(), r.summary());
  }
};

class ReturnErrors : public ::testing::Test {
protected:
  void SetUp() override { PetscPushErrorHandler(PetscReturnErrorHandler, nullptr); }
  void TearDown() override { PetscPopErrorHandler(); }
};

} // namespace

TEST(ClosestPoint, Regions) {
  const std::array<double, 3> a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  auto cp = closest_point_on_triangle({0.25, 0.25, 2}, a, b, c);
  EXPECT_DOUBLE_EQ(cp.bary[1], 0.25);
  EXPECT_DOUBLE_EQ(cp.bary[2], 0.25);
  EXPECT_DOUBLE_EQ(cp.distance2, 4);
  cp = closest_point_on_triangle({-1, -1, 0}, a, b, c); // vertex a
  EXPECT_EQ(cp.bary[0], 1);
  EXPECT_DOUBLE_EQ(cp.distance2, 2);
  cp = closest_point_on_triangle({2, -1, 0}, a, b, c); // vertex b
  EXPECT_EQ(cp.bary[1], 1);
  cp = closest_point_on_triangle({0.5, -1, 0}, a, b, c); // edge ab
  EXPECT_DOUBLE_EQ(cp.bary[0], 0.5);
  EXPECT_DOUBLE_EQ(cp.bary[1], 0.5);
  EXPECT_EQ(cp.bary[2], 0);
  EXPECT_DOUBLE_EQ(cp.distance2, 1);
  cp = closest_point_on_triangle({1, 1, 0}, a, b, c); // edge bc
  EXPECT_EQ(cp.bary[0], 0);
  EXPECT_DOUBLE_EQ(cp.bary[1], 0.5);
  EXPECT_DOUBLE_EQ(cp.distance2, 0.5);
  for (const auto &p : {a, b, c}) { // exactly at a vertex: exactly that vertex
    cp = closest_point_on_triangle(p, a, b, c);
    EXPECT_EQ(cp.distance2, 0);
    EXPECT_EQ(cp.bary[0] + cp.bary[1] + cp.bary[2], 1);
    EXPECT_TRUE(cp.bary[0] == 1 || cp.bary[1] == 1 || cp.bary[2] == 1);
  }
}

TEST(Probe, VertexGivesItsDisplacementExactly) {
  const std::vector<double> u = local_values([](const auto &x) { return field(x, 1.0); });
  int bad = 0;
  for (const auto &p : all_vertices()) {
    Vec3 disp;
    double dist = -1;
    ASSERT_EQ(probe_displacement(g_mesh, u.data(), p, disp, &dist), PETSC_SUCCESS);
    const Vec3 want = field(p, 1.0);
    if (dist != 0 || disp != want) ++bad;
  }
  EXPECT_EQ(bad, 0) << "vertices whose probe is not exactly their displacement";
}

TEST(Probe, LinearFieldIsInterpolatedExactly) {
  const std::vector<double> u = local_values(linear);
  unsigned long long s = 12345; // same sequence on every rank
  auto rnd = [&s]() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 200; ++i) {
    // Inside the square, on it or above it, and beside it: the closest point of the unit square.
    const std::array<double, 3> p{-0.3 + 1.6 * rnd(), -0.3 + 1.6 * rnd(),
                                  i % 3 == 0 ? 0.0 : -0.2 + 0.4 * rnd()};
    const std::array<double, 3> q{std::clamp(p[0], 0.0, 1.0), std::clamp(p[1], 0.0, 1.0), 0.0};
    Vec3 disp;
    double dist;
    ASSERT_EQ(probe_displacement(g_mesh, u.data(), p, disp, &dist), PETSC_SUCCESS);
    const Vec3 want = linear(q);
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(disp[d], want[d], 1e-13) << "point " << i;
    EXPECT_NEAR(dist, std::hypot(p[0] - q[0], p[1] - q[1], p[2]), 1e-13);
  }
}

TEST(Writer, TwoStepsAndSummary) {
  on_root([] { fs::remove_all(g_out); });
  auto w = std::make_unique<ResultWriter>();
  ASSERT_EQ(w->open(g_mesh, g_out), PETSC_SUCCESS);
  EXPECT_TRUE(fs::exists(fs::path(g_out) / "solution.h5"));
  EXPECT_TRUE(fs::exists(fs::path(g_out) / "solution.xdmf"));

  const std::vector<std::pair<std::string, Vec3>> points = {
      {"center", {0.5, 0.5, 0}},   {"corner", {1, 1, 0}},         {"inside", {0.3, 0.2, 0}},
      {"above", {0.3, 0.4, 0.25}}, {"outside", {1.3, -0.2, 0.1}}, {"edge", {0.0, 0.37, 0}}};
  // Steps: 0.5 converged, 1.0 failed (not written), then cut back to 0.75 and 1.0.
  const double lf[] = {0.5, 1.0, 0.75, 1.0};
  const bool conv[] = {true, false, true, true};
  std::vector<StepRecord> steps;
  for (int k = 0; k < 4; ++k) {
    StepRecord r;
    r.load_factor = lf[k];
    r.converged = conv[k];
    r.newton_iterations = conv[k] ? 3 + k : 50;
    r.energy = k == 0 ? std::numeric_limits<double>::quiet_NaN() : -0.1 * k;
    const std::vector<double> u = local_values([&](const auto &x) { return field(x, lf[k]); });
    if (conv[k]) r.fields = std::make_shared<const std::vector<Field>>(test_fields(lf[k]));
    std::vector<const Field *> probe_fields;
    if (r.fields) probe_fields.push_back(&r.fields->front());
    for (const auto &pt : points) {
      ProbeResult pr;
      pr.name = pt.first;
      pr.point = pt.second;
      ASSERT_EQ(probe_displacement(g_mesh, u.data(), pt.second, pr.displacement, &pr.distance,
                                   &probe_fields, &pr.cells),
                PETSC_SUCCESS);
      if (r.fields) {
        EXPECT_EQ(pr.cells.size(), 1u);
        EXPECT_EQ(pr.cells.at(0).first, "cell_tensor");
        EXPECT_EQ(pr.cells.at(0).second.size(), 9u);
      }
      r.probes.push_back(pr);
    }
    steps.push_back(r);
    if (conv[k]) {
      Vec v;
      ASSERT_EQ(make_vec(u, &v), PETSC_SUCCESS);
      ASSERT_EQ(w->write_step(r, v), PETSC_SUCCESS);
      ASSERT_EQ(VecDestroy(&v), PETSC_SUCCESS);
    }
  }
  EXPECT_EQ(w->steps_written(), 3);

  SummaryInfo info;
  info.case_name = "io \"test\"\n\t\\ case";
  info.ranks = g_mesh.size;
  info.vertices = g_mesh.global_vertices;
  info.triangles = g_mesh.global_triangles;
  info.hinges = g_mesh.global_hinges;
  info.unknowns = 3 * g_mesh.global_vertices;
  info.converged = true;
  info.message = "";
  info.timing = {0.125, 1.0 / 3.0, 2e-7, std::numeric_limits<double>::infinity()};
  info.extra = {{"reference_w", 1.2345678901234567e-3}, {"missing", NAN}};
  ASSERT_EQ(w->write_summary(info, steps), PETSC_SUCCESS);

  // While the writer lives, the shadow of solution.h5 is its only temporary file; then none.
  for (const auto &e : fs::directory_iterator(g_out))
    if (e.path().filename() != "solution.h5.tmp")
      EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  w.reset();
  MPI_Barrier(PETSC_COMM_WORLD);
  for (const auto &e : fs::directory_iterator(g_out))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  if (rank() == 0) {
    std::ifstream in(fs::path(g_out) / "summary.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"case\": \"io \\\"test\\\"\\n\\t\\\\ case\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"energy\": null"), std::string::npos);
    EXPECT_NE(text.find("\"total_s\": null"), std::string::npos);
    EXPECT_NE(text.find("\"solve_s\": 2e-07"), std::string::npos);
    EXPECT_NE(text.find("\"assembly_s\": 0.3333333333333333"), std::string::npos);
    EXPECT_NE(text.find("\"reference_w\": 0.0012345678901234567"), std::string::npos);
    EXPECT_EQ(text.find("nan"), std::string::npos);
    EXPECT_EQ(text.find("inf"), std::string::npos);
  }
}

TEST(Writer, FailedFirstStepLeavesTheRestGeometry) {
  // A run whose first step failed: solution.xdmf shows the rest mesh, summary.json the failure.
  const std::string dir = g_out + "_rest";
  on_root([&] { fs::remove_all(dir); });
  ResultWriter w;
  ASSERT_EQ(w.open(g_mesh, dir), PETSC_SUCCESS);
  StepRecord failed{1.0, false, 50, NAN, {}};
  SummaryInfo info;
  info.case_name = "rest";
  info.ranks = g_mesh.size;
  info.vertices = g_mesh.global_vertices;
  info.triangles = g_mesh.global_triangles;
  info.hinges = g_mesh.global_hinges;
  info.unknowns = 3 * g_mesh.global_vertices;
  info.message = "load step 1 did not converge";
  ASSERT_EQ(w.write_summary(info, {failed}), PETSC_SUCCESS);
  EXPECT_EQ(w.steps_written(), 0);
}

TEST_F(ReturnErrors, UnwritableFolderIsAUserErrorOnEveryRank) {
  const std::string blocker = g_out + "_blocker";
  on_root([&] { std::ofstream(blocker) << "a regular file\n"; });
  for (const std::string &dir : {blocker + "/sub", blocker, std::string("/proc/thinshell-io/x")}) {
    ResultWriter w;
    const PetscErrorCode ierr = w.open(g_mesh, dir);
    EXPECT_TRUE(all_ranks(ierr == PETSC_ERR_USER_INPUT)) << dir << ": error " << ierr;
    const std::string msg = last_error_message(ierr);
    EXPECT_NE(msg.find("output folder '" + dir + "' cannot be written"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-output"), std::string::npos) << msg;
    // Still not open: steps are refused.
    Vec v;
    ASSERT_EQ(VecCreateMPI(g_mesh.comm, 3 * g_mesh.num_owned, PETSC_DECIDE, &v), PETSC_SUCCESS);
    EXPECT_TRUE(all_ranks(w.write_step(StepRecord{1.0, true, 1, 0, {}}, v) == PETSC_ERR_ORDER));
    VecDestroy(&v);
  }
  on_root([&] { fs::remove(blocker); });
}

TEST_F(ReturnErrors, BadStepsAreRefused) {
  const std::string dir = g_out + "_errors";
  on_root([&] { fs::remove_all(dir); });
  ResultWriter w;
  ASSERT_EQ(w.open(g_mesh, dir), PETSC_SUCCESS);
  const std::vector<double> u = local_values([](const auto &x) { return field(x, 1.0); });
  Vec v, wrong;
  ASSERT_EQ(make_vec(u, &v), PETSC_SUCCESS);
  EXPECT_TRUE(all_ranks(w.write_step(StepRecord{1.0, false, 1, 0, {}}, v) == PETSC_ERR_ARG_WRONG));
  // Block size 1, or a rank with a wrong local size: refused on every rank (no hang).
  ASSERT_EQ(VecCreateMPI(g_mesh.comm, 3 * g_mesh.num_owned + (rank() == g_mesh.size - 1 ? 3 : 0),
                         PETSC_DECIDE, &wrong),
            PETSC_SUCCESS);
  EXPECT_TRUE(all_ranks(w.write_step(StepRecord{1.0, true, 1, 0, {}}, wrong) == PETSC_ERR_ARG_SIZ));
  VecDestroy(&wrong);
  // A field with a wrong number of values on one rank: refused on every rank.
  {
    StepRecord r{1.0, true, 1, 0, {}};
    std::vector<Field> f = test_fields(1.0);
    if (rank() == g_mesh.size - 1) f[0].values.push_back(1.0);
    r.fields = std::make_shared<const std::vector<Field>>(f);
    const PetscErrorCode e = w.write_step(r, v);
    EXPECT_TRUE(all_ranks(e == PETSC_ERR_ARG_SIZ)) << e;
    EXPECT_NE(last_error_message(e).find("field 'cell_tensor'"), std::string::npos)
        << last_error_message(e);
  }

  // A solution.h5 that is not HDF5: an HDF5 error naming the file, on every rank; the old file
  // is left as it was and no temporary file remains.
  const fs::path h5 = fs::path(dir) / "solution.h5";
  on_root([&] { std::ofstream(h5, std::ios::trunc) << "not hdf5"; });
  const PetscErrorCode ierr = w.write_step(StepRecord{1.0, true, 1, 0, {}}, v);
  EXPECT_TRUE(all_ranks(ierr == PETSC_ERR_FILE_WRITE)) << ierr;
  const std::string msg = last_error_message(ierr);
  EXPECT_NE(msg.find("HDF5 cannot write '" + h5.string() + ".tmp'"), std::string::npos) << msg;
  std::error_code ec;
  EXPECT_EQ(fs::file_size(h5, ec), 8u) << ec.message();
  EXPECT_FALSE(fs::exists(h5.string() + ".tmp"));
  EXPECT_EQ(w.steps_written(), 0);
  VecDestroy(&v);
  on_root([&] { fs::remove_all(dir); });
}

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  PetscCall(PetscInitialize(&argc, &argv, nullptr, nullptr));
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  char out[PETSC_MAX_PATH_LEN] = "";
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsGetString(nullptr, nullptr, "-io_out", out, sizeof out, &set));
  g_out = set ? out : "io_out_np" + std::to_string(size);
  PetscCall(load_local_mesh(PETSC_COMM_WORLD, THINSHELL_SOURCE_DIR "/meshes/square.geo",
                            MeshReadOptions{0.1}, PartitionMethod::Metis, g_mesh));
  if (g_mesh.rank != 0) {
    auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
    listeners.Append(new FailurePrinter);
  }
  int result = RUN_ALL_TESTS();
  MPI_Allreduce(MPI_IN_PLACE, &result, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  g_mesh = LocalMesh();
  PetscCall(PetscFinalize());
  return result;
}
