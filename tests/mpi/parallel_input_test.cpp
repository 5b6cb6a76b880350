// Parallel input (load_mesh_file on a -mesh_convert .h5) against the serial path
// (load_local_mesh on the mesh it came from): with the same partition (simple blocks, or METIS
// on the gathered graph) every rank's LocalMesh is the same, field by field, with flaps and edge
// unknowns; with PT-Scotch the partition is balanced and the global counts are the serial ones;
// a damaged or foreign file, or ptscotch on a serial mesh, is a user error on every rank.
//
// Every test first does all its collective calls and only then asserts.
#include "thinshell/mesh/local_mesh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace thinshell {
namespace {

using ::testing::HasSubstr;

MPI_Comm world() {
  return PETSC_COMM_WORLD;
}

// A file name in the temporary folder, the same on every rank and unique to this run (rank 0's
// process id): the test binary runs on 1, 2 and 3 ranks at once under ctest -j.
std::string shared_temp(const std::string &name) {
  int pid = static_cast<int>(getpid());
  MPI_Bcast(&pid, 1, MPI_INT, 0, world());
  return (std::filesystem::temp_directory_path() /
          ("thinshell_pin_" + std::to_string(pid) + "_" + name))
      .string();
}

// A converted copy of a mesh in a temporary file (rank 0 writes it), removed at the end.
class Converted {
public:
  Converted(const std::string &mesh, double size) {
    static int count = 0;
    path_ = shared_temp(std::to_string(count++) + ".h5");
    MeshReadOptions opts;
    opts.mesh_size = size;
    ierr_ = convert_mesh(world(), mesh, opts, path_, &summary_);
  }
  ~Converted() {
    int rank;
    MPI_Barrier(world());
    MPI_Comm_rank(world(), &rank);
    if (rank == 0) std::remove(path_.c_str());
  }
  const std::string &path() const { return path_; }
  PetscErrorCode ierr() const { return ierr_; }
  const MeshFileSummary &summary() const { return summary_; }

private:
  std::string path_;
  PetscErrorCode ierr_ = 0;
  MeshFileSummary summary_;
};

struct Params {
  const char *mesh; // relative to the source tree
  double size;
};

std::string param_name(const ::testing::TestParamInfo<Params> &info) {
  std::string s = info.param.mesh;
  s = s.substr(s.find_last_of('/') + 1);
  for (char &c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

class ParallelInputTest : public ::testing::TestWithParam<Params> {};

void expect_same_groups(const LocalMesh &a, const LocalMesh &b) {
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (const auto &kv : a.groups) {
    const auto it = b.groups.find(kv.first);
    ASSERT_NE(it, b.groups.end()) << kv.first;
    const LocalGroup &g = kv.second, &h = it->second;
    EXPECT_EQ(g.dim, h.dim) << g.name;
    EXPECT_EQ(g.vertices, h.vertices) << g.name;
    EXPECT_EQ(g.edges, h.edges) << g.name;
    EXPECT_EQ(g.triangles, h.triangles) << g.name;
    EXPECT_EQ(g.junction_edges, h.junction_edges) << g.name;
    EXPECT_EQ(g.global_vertices, h.global_vertices) << g.name;
  }
}

TEST_P(ParallelInputTest, SameLocalMeshAsTheSerialPathWithTheSamePartition) {
  const std::string mesh = std::string(THINSHELL_SOURCE_DIR) + "/" + GetParam().mesh;
  const Converted file(mesh, GetParam().size);
  ASSERT_EQ(file.ierr(), 0);
  MeshReadOptions opts;
  opts.mesh_size = GetParam().size;
  // Nothing, flaps, flaps and edge unknowns; simple blocks, then METIS (on the gathered graph,
  // which is the serial path's: the same parts).
  for (int with : {0, 1, 2, 3}) {
    const PartitionMethod method = with == 3 ? PartitionMethod::Metis : PartitionMethod::Simple;
    const bool flaps = with >= 1, edges = with >= 2;
    LocalMesh a, b;
    const PetscErrorCode ea = load_local_mesh(world(), mesh, opts, method, a, flaps, edges);
    const PetscErrorCode eb = load_local_mesh(world(), file.path(), {}, method, b, flaps, edges);
    ASSERT_EQ(ea, 0);
    ASSERT_EQ(eb, 0);
    SCOPED_TRACE("case " + std::to_string(with));
    EXPECT_EQ(b.source, file.path());
    EXPECT_EQ(a.global_vertices, b.global_vertices);
    EXPECT_EQ(a.global_triangles, b.global_triangles);
    EXPECT_EQ(a.global_hinges, b.global_hinges);
    EXPECT_EQ(a.global_boundary, b.global_boundary);
    EXPECT_EQ(a.global_edges, b.global_edges);
    EXPECT_EQ(a.global_junctions, b.global_junctions);
    EXPECT_EQ(a.edge_cut, b.edge_cut);
    EXPECT_EQ(a.components, b.components);
    EXPECT_EQ(a.reoriented, b.reoriented);
    EXPECT_EQ(a.owned_begin, b.owned_begin);
    EXPECT_EQ(a.num_owned, b.num_owned);
    EXPECT_EQ(a.global, b.global);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.node_tag, b.node_tag);
    EXPECT_EQ(a.file_index, b.file_index);
    EXPECT_EQ(a.tri, b.tri);
    EXPECT_EQ(a.tri_tag, b.tri_tag);
    EXPECT_EQ(a.tri_flap, b.tri_flap);
    EXPECT_EQ(a.tri_joint, b.tri_joint);
    EXPECT_EQ(a.tri_surface, b.tri_surface);
    EXPECT_EQ(a.hinge_surface, b.hinge_surface);
    EXPECT_EQ(a.surface_sets, b.surface_sets);
    EXPECT_EQ(a.hinge, b.hinge);
    ASSERT_EQ(a.boundary.size(), b.boundary.size());
    for (std::size_t i = 0; i < a.boundary.size(); ++i) {
      const auto &p = a.boundary[i], &q = b.boundary[i];
      EXPECT_TRUE(p.a == q.a && p.b == q.b && p.c == q.c && p.t == q.t) << "boundary edge " << i;
    }
    EXPECT_EQ(a.edge_begin, b.edge_begin);
    EXPECT_EQ(a.num_owned_edges, b.num_owned_edges);
    EXPECT_EQ(a.edge_global, b.edge_global);
    EXPECT_EQ(a.edge_vertex, b.edge_vertex);
    EXPECT_EQ(a.tri_edge, b.tri_edge);
    EXPECT_EQ(a.owned_edges_per_rank, b.owned_edges_per_rank);
    EXPECT_EQ(a.owned_per_rank, b.owned_per_rank);
    EXPECT_EQ(a.ghosts_per_rank, b.ghosts_per_rank);
    EXPECT_EQ(a.triangles_per_rank, b.triangles_per_rank);
    expect_same_groups(a, b);
  }
}

TEST_P(ParallelInputTest, PtScotchPartitionIsBalancedWithTheSerialCounts) {
  const std::string mesh = std::string(THINSHELL_SOURCE_DIR) + "/" + GetParam().mesh;
  const Converted file(mesh, GetParam().size);
  ASSERT_EQ(file.ierr(), 0);
  MeshReadOptions opts;
  opts.mesh_size = GetParam().size;
  LocalMesh a, b;
  ASSERT_EQ(load_local_mesh(world(), mesh, opts, PartitionMethod::Metis, a, true, true), 0);
  ASSERT_EQ(load_local_mesh(world(), file.path(), {}, PartitionMethod::Ptscotch, b, true, true), 0);
  EXPECT_EQ(file.summary().vertices, a.global_vertices);
  EXPECT_EQ(file.summary().triangles, a.global_triangles);
  EXPECT_EQ(a.global_vertices, b.global_vertices);
  EXPECT_EQ(a.global_edges, b.global_edges);
  EXPECT_EQ(a.global_hinges, b.global_hinges);
  // Every triangle once; parts within PT-Scotch's default imbalance (plus one triangle).
  int sum = 0, most = 0;
  for (int n : b.triangles_per_rank) {
    sum += n;
    most = std::max(most, n);
  }
  EXPECT_EQ(sum, b.global_triangles);
  EXPECT_LE(most, 1.05 * b.global_triangles / b.size + 1);
  // A cut comparable with METIS's (no worse than twice it, plus the rank count).
  EXPECT_LE(b.edge_cut, 2 * a.edge_cut + b.size);
  // Every group the serial one.
  EXPECT_EQ(a.group_names(), b.group_names());
  for (const auto &kv : a.groups)
    EXPECT_EQ(kv.second.global_vertices, b.groups.at(kv.first).global_vertices);
}

INSTANTIATE_TEST_SUITE_P(Meshes, ParallelInputTest,
                         ::testing::Values(Params{"meshes/i_beam.geo", 0.1},
                                           Params{"meshes/disk.geo", 0.0},
                                           Params{"meshes/stiffened_panel.geo", 0.0},
                                           Params{"tests/meshes/flipped.msh", 0.0}),
                         param_name);

// Every rank gets the same user error for a file that is not a thinshell mesh file.
TEST(ParallelInputErrors, ForeignDamagedAndMissingFilesAreUserErrors) {
  int rank;
  MPI_Comm_rank(world(), &rank);
  const std::string text = shared_temp("text.h5"), foreign = shared_temp("foreign.h5"),
                    cut = shared_temp("cut.h5");
  if (rank == 0) {
    std::ofstream(text) << "not hdf5\n";
    // An HDF5 file of another kind, and one of the right format without its datasets.
    for (const auto &[path, format] :
         {std::pair<std::string, std::string>{foreign, "other"}, {cut, "thinshell mesh 1"}}) {
      const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
      const hsize_t n = format.size();
      const hid_t space = H5Screate_simple(1, &n, nullptr);
      const hid_t set =
          H5Dcreate2(f, "format", H5T_NATIVE_CHAR, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      H5Dwrite(set, H5T_NATIVE_CHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, format.data());
      H5Dclose(set);
      H5Sclose(space);
      H5Fclose(f);
    }
  }
  MPI_Barrier(world());
  const std::string missing = shared_temp("missing_file.h5");
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  std::vector<std::pair<PetscErrorCode, std::string>> got;
  for (const std::string &p : {text, missing, foreign, cut}) {
    LocalMesh l;
    const PetscErrorCode e = load_local_mesh(world(), p, {}, PartitionMethod::Metis, l);
    const char *t = nullptr;
    char *specific = nullptr;
    PetscErrorMessage(e, &t, &specific);
    got.push_back({e, specific ? specific : ""});
  }
  PetscPopErrorHandler();
  MPI_Barrier(world());
  if (rank == 0)
    for (const std::string &p : {text, foreign, cut})
      std::remove(p.c_str());
  ASSERT_EQ(got.size(), 4u);
  const std::string paths[4] = {text, missing, foreign, cut};
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].first, PETSC_ERR_USER_INPUT);
    EXPECT_THAT(got[i].second, HasSubstr(paths[i]));
  }
  EXPECT_THAT(got[0].second, HasSubstr("is not an HDF5 file"));
  EXPECT_THAT(got[1].second, HasSubstr("-mesh_convert"));
  EXPECT_THAT(got[2].second, HasSubstr("is not a thinshell mesh file of format"));
  EXPECT_THAT(got[2].second, HasSubstr("found 'other'"));
  EXPECT_THAT(got[3].second, HasSubstr("dataset 'source'"));
  EXPECT_THAT(got[3].second, HasSubstr("is missing"));
}

TEST(ParallelInputErrors, PtScotchOnASerialMeshIsAUserError) {
  const std::string mesh = std::string(THINSHELL_SOURCE_DIR) + "/meshes/square.geo";
  LocalMesh l;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode e = load_local_mesh(world(), mesh, {}, PartitionMethod::Ptscotch, l);
  PetscPopErrorHandler();
  const char *t = nullptr;
  char *specific = nullptr;
  PetscErrorMessage(e, &t, &specific);
  EXPECT_EQ(e, PETSC_ERR_USER_INPUT);
  ASSERT_NE(specific, nullptr);
  EXPECT_THAT(std::string(specific), HasSubstr("-partition ptscotch"));
  EXPECT_THAT(std::string(specific), HasSubstr(mesh));
}

} // namespace
} // namespace thinshell
