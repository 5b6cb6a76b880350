// The package a rank receives of the mesh (mesh/distribute.cpp): a flat byte buffer, the
// spatial order of the items and the numbering by owner, and the packing of one rank's part and
// its unpacking into a LocalMesh. Internal to the mesh layer.
#pragma once

#include "thinshell/mesh/local_mesh.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace thinshell::mesh_package {

// A flat byte buffer of vectors of trivially copyable values.
class Packer {
public:
  template <class T> void put(const std::vector<T> &v) {
    static_assert(std::is_trivially_copyable<T>::value, "POD only");
    const std::uint64_t n = v.size();
    raw(&n, sizeof n);
    raw(v.data(), n * sizeof(T));
  }
  void put(const std::string &s) { put(std::vector<char>(s.begin(), s.end())); }
  /// Throws std::out_of_range where the buffer ends too soon (a damaged file's tables).
  template <class T> void get(std::vector<T> &v) {
    std::uint64_t n;
    if (buf.size() < pos + sizeof n) throw std::out_of_range("package ends too soon");
    std::memcpy(&n, &buf[pos], sizeof n);
    pos += sizeof n;
    if (n > (buf.size() - pos) / sizeof(T)) throw std::out_of_range("package ends too soon");
    v.resize(n);
    if (n) std::memcpy(static_cast<void *>(v.data()), &buf[pos], n * sizeof(T));
    pos += n * sizeof(T);
  }
  void get(std::string &s) {
    std::vector<char> c;
    get(c);
    s.assign(c.begin(), c.end());
  }
  std::vector<char> buf;
  std::size_t pos = 0;

private:
  void raw(const void *p, std::size_t n) {
    const char *c = static_cast<const char *>(p);
    buf.insert(buf.end(), c, c + n);
  }
};

// A spatially local order of items (vertices, edges, triangles, hinges) given a point of each:
// along a Morton (Z-order) curve of the mesh's bounding box, 21 bits per coordinate. gmsh numbers
// nodes and elements in the order it meshes them, so that the vertices of one triangle may lie
// far apart in memory; numbered along the curve, the rows an element adds to are close in the
// matrix and the vectors (the Jacobian assembly is bound by those cache misses: bench_assembly's
// hinge case took 2.3 times its kernels in gmsh's order, 1.7 times in this one).
class MortonOrder {
public:
  explicit MortonOrder(const std::vector<std::array<double, 3>> &x) {
    std::array<double, 3> lo{{1e300, 1e300, 1e300}}, hi{{-1e300, -1e300, -1e300}};
    for (const auto &p : x)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], p[d]);
        hi[d] = std::max(hi[d], p[d]);
      }
    set_box(lo, hi);
  }
  /// The curve of a given bounding box (the whole mesh's, where a rank holds only a part).
  MortonOrder(const std::array<double, 3> &lo, const std::array<double, 3> &hi) { set_box(lo, hi); }
  std::uint64_t key(const std::array<double, 3> &p) const {
    std::uint64_t k = 0;
    for (int d = 0; d < 3; ++d) {
      const double f = std::min(2097151.0, std::max(0.0, (p[d] - lo_[d]) * scale_[d]));
      const auto i = static_cast<std::uint64_t>(f);
      for (int b = 0; b < 21; ++b)
        k |= ((i >> b) & 1u) << (3 * b + d);
    }
    return k;
  }
  /// The permutation of 0 .. n-1 sorting the points point(i) along the curve (stable: ties keep
  /// their order, so that the result is deterministic).
  template <class Point> std::vector<int> order(int n, Point point) const {
    std::vector<std::pair<std::uint64_t, int>> k(n);
    for (int i = 0; i < n; ++i)
      k[i] = {key(point(i)), i};
    std::sort(k.begin(), k.end());
    std::vector<int> o(n);
    for (int i = 0; i < n; ++i)
      o[i] = k[i].second;
    return o;
  }

private:
  void set_box(const std::array<double, 3> &lo, const std::array<double, 3> &hi) {
    for (int d = 0; d < 3; ++d) {
      lo_[d] = lo[d];
      scale_[d] = hi[d] > lo[d] ? 2097151.0 / (hi[d] - lo[d]) : 0.0;
    }
  }
  double lo_[3], scale_[3];
};

// Contiguous global numbers by owner rank: the items of rank r get begin[r] .. begin[r + 1] - 1,
// in the given order of the items.
void number_by_owner(const std::vector<int> &owner, const std::vector<int> &order, int size,
                     std::vector<PetscInt> &begin, std::vector<PetscInt> &number);

std::array<double, 3> mean(std::initializer_list<std::array<double, 3>> ps);

// Build the package of rank r. vertex_owner and global_number are over all vertices.
void pack_rank(const SurfaceMesh &mesh, const Topology &topo, const std::vector<int> &part,
               const std::vector<int> &vertex_owner, const std::vector<PetscInt> &global_number,
               const std::vector<PetscInt> &rank_begin, const std::vector<int> &edge_owner,
               const std::vector<PetscInt> &edge_number, const std::vector<PetscInt> &edge_begin,
               const std::vector<int> &tri_order, const std::vector<int> &hinge_order,
               const std::vector<int> &tri_set, int r, bool flaps, Packer &pk);

void unpack_rank(Packer &pk, LocalMesh &local);

/// Counts of the whole mesh every rank gets.
struct Globals {
  PetscInt vertices, triangles, hinges, boundary, edges, edge_cut, junctions;
  int components, reoriented;
};

/// The first of distributing a mesh: local emptied, its communicator, rank and size set.
PetscErrorCode start_local(MPI_Comm comm, LocalMesh &local);

/// The last of distributing a mesh, on every rank after its part is unpacked: the global counts
/// and the per-rank counts. Collective.
PetscErrorCode finish_local(MPI_Comm comm, const std::string &source, const Globals &info,
                            bool edges, LocalMesh &local);

/// -log_view events of the mesh pipeline: MeshRead and MeshCheck where the mesh is read,
/// MeshPartition, MeshDistribute (numbering, packing, sending, unpacking) on every rank.
struct MeshEvents {
  PetscLogEvent read, check, partition, distribute;
};
PetscErrorCode mesh_events(const MeshEvents **events);

/// An event that ends when the scope does, also when an exception leaves it.
class EventScope {
public:
  explicit EventScope(PetscLogEvent e) : e_(e) { (void)PetscLogEventBegin(e_, 0, 0, 0, 0); }
  ~EventScope() { (void)PetscLogEventEnd(e_, 0, 0, 0, 0); }
  EventScope(const EventScope &) = delete;
  EventScope &operator=(const EventScope &) = delete;

private:
  PetscLogEvent e_;
};

} // namespace thinshell::mesh_package
