// load_local_mesh on 1 and 2 ranks, checked against the serial mesh (which every rank also reads
// for itself): ownership exactly once, ghosts exactly what the stencils need, contiguous global
// numbers that are a permutation of the gmsh nodes, groups, and mesh errors on every rank.
//
// Every test first does all its collective calls and only then asserts, so that a failure on
// one rank cannot leave the others waiting in a collective.
#include "thinshell/mesh/local_mesh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace thinshell {
namespace {

using ::testing::HasSubstr;

MPI_Comm world() {
  return PETSC_COMM_WORLD;
}
int comm_rank() {
  int r;
  MPI_Comm_rank(world(), &r);
  return r;
}
int comm_size() {
  int s;
  MPI_Comm_size(world(), &s);
  return s;
}

/// Concatenation over ranks (in rank order) of every rank's vector, on every rank.
template <class T> std::vector<T> allgatherv(const std::vector<T> &mine) {
  const int size = comm_size();
  const int n = static_cast<int>(mine.size() * sizeof(T));
  std::vector<int> counts(size), displs(size, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world());
  for (int r = 1; r < size; ++r)
    displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<T> all((displs[size - 1] + counts[size - 1]) / sizeof(T));
  MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE,
                 world());
  return all;
}

template <class T> std::vector<T> sorted(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  return v;
}

using Tag = std::size_t;
using Tags3 = std::array<Tag, 3>;
using Tags4 = std::array<Tag, 4>;
using TagPair = std::array<Tag, 2>;

TagPair tag_pair(Tag a, Tag b) {
  return {std::min(a, b), std::max(a, b)};
}

// Triangle node tags rotated so that the smallest comes first (orientation kept).
Tags3 canonical(Tags3 t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

struct Params {
  const char *mesh; // relative to the source tree
  PartitionMethod method;
};

std::string param_name(const ::testing::TestParamInfo<Params> &info) {
  std::string s = info.param.mesh;
  s = s.substr(s.find_last_of('/') + 1);
  for (char &c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s + (info.param.method == PartitionMethod::Metis ? "_metis" : "_simple");
}

class LocalMeshTest : public ::testing::TestWithParam<Params> {
protected:
  void SetUp() override {
    path_ = std::string(THINSHELL_SOURCE_DIR) + "/" + GetParam().mesh;
    load_surface(path_, {}, serial_, topo_);
    PetscErrorCode ierr = load_local_mesh(world(), path_, {}, GetParam().method, local_);
    ASSERT_EQ(ierr, 0);
    for (std::size_t v = 0; v < serial_.node_tag.size(); ++v)
      vertex_of_tag_[serial_.node_tag[v]] = v;
  }
  Tag tag(int local_vertex) const { return local_.node_tag.at(local_vertex); }
  std::string path_;
  SurfaceMesh serial_;
  Topology topo_;
  LocalMesh local_;
  std::map<Tag, std::size_t> vertex_of_tag_;
};

TEST_P(LocalMeshTest, GlobalCounts) {
  const LocalMesh &l = local_;
  EXPECT_EQ(l.rank, comm_rank());
  EXPECT_EQ(l.size, comm_size());
  EXPECT_EQ(l.source, path_);
  EXPECT_EQ(l.global_vertices, serial_.num_vertices());
  EXPECT_EQ(l.global_triangles, serial_.num_triangles());
  EXPECT_EQ(l.global_hinges, static_cast<PetscInt>(topo_.hinges.size()));
  EXPECT_EQ(l.global_boundary, static_cast<PetscInt>(topo_.boundary.size()));
  EXPECT_EQ(l.global_edges, topo_.num_edges());
  EXPECT_EQ(l.components, topo_.num_components);
  EXPECT_EQ(l.reoriented, serial_.reoriented);
}

TEST_P(LocalMeshTest, EveryTriangleOwnedExactlyOnce) {
  const std::vector<Tag> all = allgatherv(local_.tri_tag);
  const std::vector<int> counts = allgatherv(std::vector<int>{static_cast<int>(local_.tri.size())});
  EXPECT_EQ(local_.tri.size(), local_.tri_tag.size());
  EXPECT_EQ(sorted(all), sorted(serial_.tri_tag)); // a set: each tag once
  EXPECT_EQ(local_.triangles_per_rank, counts);
  if (GetParam().method == PartitionMethod::Simple) { // contiguous blocks in file order (each
    // rank's triangles in their spatial order, src/mesh/distribute.cpp: sorted here)
    std::vector<Tag> own = local_.tri_tag;
    std::sort(own.begin(), own.end());
    EXPECT_EQ(allgatherv(own), serial_.tri_tag);
  }
  // Each local triangle is the serial one, same nodes, same orientation.
  std::map<Tag, int> tri_of_tag;
  for (int t = 0; t < serial_.num_triangles(); ++t)
    tri_of_tag[serial_.tri_tag[t]] = t;
  for (std::size_t t = 0; t < local_.tri.size(); ++t) {
    const auto &s = serial_.tri[tri_of_tag.at(local_.tri_tag[t])];
    const Tags3 want{serial_.node_tag[s[0]], serial_.node_tag[s[1]], serial_.node_tag[s[2]]};
    const auto &lt = local_.tri[t];
    EXPECT_EQ(canonical({tag(lt[0]), tag(lt[1]), tag(lt[2])}), canonical(want))
        << "triangle " << local_.tri_tag[t];
  }
}

TEST_P(LocalMeshTest, EveryHingeOwnedExactlyOnceWithItsStencil) {
  std::vector<Tags4> mine;
  for (const auto &h : local_.hinge)
    mine.push_back({tag(h[0]), tag(h[1]), tag(h[2]), tag(h[3])});
  const std::vector<Tags4> all = allgatherv(mine);
  std::vector<Tags4> want;
  for (const Hinge &h : topo_.hinges)
    want.push_back({serial_.node_tag[h.v[0]], serial_.node_tag[h.v[1]], serial_.node_tag[h.v[2]],
                    serial_.node_tag[h.v[3]]});
  // Same stencils (x0, x1, x2, x3 in this order), each exactly once.
  EXPECT_EQ(sorted(all), sorted(want));
  EXPECT_EQ(static_cast<PetscInt>(all.size()), local_.global_hinges);

  // A hinge lives on a rank that owns at least one of its triangles.
  std::set<Tags3> my_tris;
  for (const auto &t : local_.tri)
    my_tris.insert(canonical({tag(t[0]), tag(t[1]), tag(t[2])}));
  for (const Tags4 &h : mine)
    EXPECT_TRUE(my_tris.count(canonical({h[0], h[1], h[2]})) ||
                my_tris.count(canonical({h[3], h[2], h[1]})));
}

TEST_P(LocalMeshTest, EveryBoundaryEdgeOwnedExactlyOnce) {
  std::vector<Tags3> mine;
  for (const auto &b : local_.boundary) {
    mine.push_back({tag(b.a), tag(b.b), tag(b.c)});
    ASSERT_GE(b.t, 0);
    ASSERT_LT(b.t, static_cast<int>(local_.tri.size()));
    const auto &t = local_.tri[b.t];
    EXPECT_EQ(canonical({tag(t[0]), tag(t[1]), tag(t[2])}), canonical(mine.back()));
  }
  const std::vector<Tags3> all = allgatherv(mine);
  std::vector<Tags3> want;
  for (const BoundaryEdge &b : topo_.boundary)
    want.push_back({serial_.node_tag[b.a], serial_.node_tag[b.b], serial_.node_tag[b.c]});
  EXPECT_EQ(sorted(all), sorted(want));
}

TEST_P(LocalMeshTest, GhostsAreExactlyWhatStencilsNeed) {
  const LocalMesh &l = local_;
  const int nl = l.num_local();
  std::vector<char> used(nl, 0);
  bool in_range = true;
  for (const auto &t : l.tri)
    for (int v : t)
      in_range = in_range && v >= 0 && v < nl && (used[v] = 1);
  for (const auto &h : l.hinge)
    for (int v : h)
      in_range = in_range && v >= 0 && v < nl && (used[v] = 1);
  EXPECT_TRUE(in_range) << "a stencil refers to a vertex this rank does not hold";
  for (int v = 0; v < nl; ++v)
    EXPECT_TRUE(used[v]) << "local vertex " << v << " is in no stencil";
  EXPECT_EQ(l.ghosts_per_rank.at(l.rank), l.num_ghost());
  EXPECT_EQ(l.owned_per_rank.at(l.rank), l.num_owned);

  // Ghosts are other ranks' owned vertices, with the owner's global number.
  std::vector<std::pair<PetscInt, Tag>> owned;
  for (int v = 0; v < l.num_owned; ++v)
    owned.emplace_back(l.global[v], l.node_tag[v]);
  const auto all_owned = allgatherv(owned);
  const std::map<PetscInt, Tag> tag_of_global(all_owned.begin(), all_owned.end());
  for (int v = l.num_owned; v < nl; ++v) {
    EXPECT_TRUE(l.global[v] < l.owned_begin || l.global[v] >= l.owned_begin + l.num_owned);
    auto it = tag_of_global.find(l.global[v]);
    ASSERT_NE(it, tag_of_global.end()) << "ghost " << l.global[v] << " is owned by nobody";
    EXPECT_EQ(it->second, l.node_tag[v]);
  }
  EXPECT_TRUE(std::is_sorted(l.global.begin() + l.num_owned, l.global.end()));
  std::set<Tag> distinct(l.node_tag.begin(), l.node_tag.end());
  EXPECT_EQ(static_cast<int>(distinct.size()), nl) << "a vertex is held twice";

  // Coordinates are the serial ones.
  for (int v = 0; v < nl; ++v)
    EXPECT_EQ(l.x[v], serial_.x[vertex_of_tag_.at(l.node_tag[v])]) << "node " << l.node_tag[v];

  // With METIS, each rank holds only its share plus a ghost layer, not the whole mesh. (The
  // simple blocks follow gmsh's element order, which is not spatially coherent: no such bound.)
  if (l.size > 1 && l.global_triangles > 200 && GetParam().method == PartitionMethod::Metis)
    EXPECT_LT(nl, 0.75 * l.global_vertices);
}

TEST_P(LocalMeshTest, OwnedNumbersContiguousAndAPermutationOfTheNodes) {
  const LocalMesh &l = local_;
  PetscInt n = l.num_owned, begin = 0;
  MPI_Exscan(&n, &begin, 1, MPIU_INT, MPI_SUM, world());
  if (l.rank == 0) begin = 0;
  std::vector<std::tuple<PetscInt, Tag, PetscInt>> owned;
  for (int v = 0; v < l.num_owned; ++v)
    owned.emplace_back(l.global[v], l.node_tag[v], l.file_index[v]);
  const auto all = allgatherv(owned);
  const auto owned_counts = allgatherv(std::vector<int>{l.num_owned});

  EXPECT_EQ(l.owned_begin, begin);
  EXPECT_EQ(l.owned_per_rank, owned_counts);
  for (int v = 0; v < l.num_owned; ++v)
    EXPECT_EQ(l.global[v], l.owned_begin + v);
  ASSERT_EQ(static_cast<PetscInt>(all.size()), l.global_vertices);
  // In rank order the owned ranges tile 0 .. N-1; node tags are each gmsh node used, once.
  std::vector<Tag> tags;
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(std::get<0>(all[i]), static_cast<PetscInt>(i));
    tags.push_back(std::get<1>(all[i]));
    // file_index: the position of the node in increasing node tag order.
    const PetscInt fi = std::get<2>(all[i]);
    ASSERT_GE(fi, 0);
    ASSERT_LT(fi, static_cast<PetscInt>(serial_.node_tag.size()));
    EXPECT_EQ(serial_.node_tag[fi], std::get<1>(all[i]));
  }
  EXPECT_EQ(sorted(tags), serial_.node_tag);
  // Ghosts carry the same file index as their owner.
  for (int v = l.num_owned; v < l.num_local(); ++v)
    EXPECT_EQ(serial_.node_tag[l.file_index[v]], l.node_tag[v]);
}

TEST_P(LocalMeshTest, GroupsAreTheSerialGroupsSplit) {
  const LocalMesh &l = local_;
  ASSERT_EQ(l.groups.size(), serial_.groups.size());
  EXPECT_EQ(l.group_names(), serial_.group_names());
  for (const auto &kv : serial_.groups) {
    const MeshGroup &g = kv.second;
    // Every rank has every group (maybe empty), in the same map order: collectives line up.
    const LocalGroup &lg = l.groups.at(kv.first);
    std::vector<Tag> vt;
    for (int v : lg.vertices)
      vt.push_back(tag(v));
    std::vector<TagPair> et;
    for (const auto &e : lg.edges)
      et.push_back(tag_pair(tag(e[0]), tag(e[1])));
    std::vector<Tag> tt;
    for (int t : lg.triangles)
      tt.push_back(local_.tri_tag.at(t));
    const auto all_v = allgatherv(vt);
    const auto all_e = allgatherv(et);
    const auto all_t = allgatherv(tt);

    SCOPED_TRACE(kv.first);
    EXPECT_EQ(lg.name, g.name);
    EXPECT_EQ(lg.dim, g.dim);
    EXPECT_EQ(lg.global_vertices, static_cast<PetscInt>(g.vertices.size()));
    std::vector<Tag> want_v;
    for (int v : g.vertices)
      want_v.push_back(serial_.node_tag[v]);
    const std::set<Tag> union_v(all_v.begin(), all_v.end());
    EXPECT_EQ(std::vector<Tag>(union_v.begin(), union_v.end()), sorted(want_v));
    std::vector<TagPair> want_e;
    for (const auto &e : g.edges)
      want_e.push_back(tag_pair(serial_.node_tag[e[0]], serial_.node_tag[e[1]]));
    EXPECT_EQ(sorted(all_e), sorted(want_e)); // each edge on one rank
    std::vector<Tag> want_t;
    for (int t : g.triangles)
      want_t.push_back(serial_.tri_tag[t]);
    EXPECT_EQ(sorted(all_t), sorted(want_t)); // each triangle on its owner
  }
  const LocalGroup *g = nullptr;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = l.find_group("no_such_group", "-bc_clamped", &g);
  PetscPopErrorHandler();
  EXPECT_EQ(ierr, PETSC_ERR_USER_INPUT);
  if (!serial_.groups.empty()) {
    EXPECT_EQ(l.find_group(serial_.groups.begin()->first, "test", &g), 0);
    EXPECT_EQ(g, &l.groups.begin()->second);
  }
}

TEST_P(LocalMeshTest, EdgeCutCountsHingesAcrossRanks) {
  std::vector<std::pair<Tag, int>> mine;
  for (Tag t : local_.tri_tag)
    mine.emplace_back(t, local_.rank);
  const auto all = allgatherv(mine);
  const std::map<Tag, int> owner(all.begin(), all.end());
  PetscInt cut = 0;
  for (const Hinge &h : topo_.hinges)
    cut += owner.at(serial_.tri_tag[h.t[0]]) != owner.at(serial_.tri_tag[h.t[1]]);
  EXPECT_EQ(local_.edge_cut, cut);
  if (local_.size == 1) EXPECT_EQ(cut, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Meshes, LocalMeshTest,
    ::testing::Values(Params{"meshes/square.geo", PartitionMethod::Metis},
                      Params{"meshes/square.geo", PartitionMethod::Simple},
                      Params{"meshes/disk.geo", PartitionMethod::Metis},
                      Params{"meshes/disk.geo", PartitionMethod::Simple},
                      Params{"tests/meshes/flipped.msh", PartitionMethod::Metis},
                      Params{"tests/meshes/square_msh4_bin.msh", PartitionMethod::Simple}),
    param_name);

TEST(LocalMeshMeshSize, MeshSizeReachesRankZero) {
  const std::string path = std::string(THINSHELL_SOURCE_DIR) + "/meshes/square.geo";
  LocalMesh coarse, fine;
  EXPECT_EQ(load_local_mesh(world(), path, MeshReadOptions{0.1}, PartitionMethod::Metis, coarse),
            0);
  EXPECT_EQ(load_local_mesh(world(), path, MeshReadOptions{0.05}, PartitionMethod::Metis, fine), 0);
  EXPECT_GT(fine.global_triangles, 2 * coarse.global_triangles);
  EXPECT_EQ(coarse.groups.at("left").global_vertices, 11);
}

class MeshErrorTest : public ::testing::TestWithParam<const char *> {};

TEST_P(MeshErrorTest, IsAUserErrorOnEveryRank) {
  // The error happens on rank 0 only (it reads the mesh); every rank must return it.
  const std::string path = std::string(THINSHELL_TEST_MESHES) + "/" + GetParam();
  LocalMesh local;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = load_local_mesh(world(), path, {}, PartitionMethod::Metis, local);
  PetscPopErrorHandler();
  const char *text = nullptr;
  char *specific = nullptr;
  PetscErrorMessage(ierr, &text, &specific);
  EXPECT_EQ(ierr, PETSC_ERR_USER_INPUT);
  ASSERT_NE(specific, nullptr);
  EXPECT_THAT(std::string(specific), HasSubstr(path));
  // Every rank is still in step afterwards.
  int one = 1, sum = 0;
  MPI_Allreduce(&one, &sum, 1, MPI_INT, MPI_SUM, world());
  EXPECT_EQ(sum, comm_size());
}

INSTANTIATE_TEST_SUITE_P(BadMeshes, MeshErrorTest,
                         ::testing::Values("moebius.msh", "does_not_exist.msh", "quads.msh",
                                           "truncated.msh"),
                         [](const ::testing::TestParamInfo<const char *> &info) {
                           std::string s = info.param;
                           return s.substr(0, s.find('.'));
                         });

} // namespace
} // namespace thinshell
