// ResultWriter: solution.h5 (HDF5 C API, serial, rank 0 only), solution.xdmf and summary.json
// (the restart reader of those files: restart.cpp).
// Rank 0 does all file work and records the first failure as a message; the message is then
// broadcast, so that every rank raises the same PETSc error instead of waiting in a collective.
#include "thinshell/io/output.hpp"

#include "files.hpp"
#include "h5_write.hpp"
#include "io_detail.hpp"
#include "text_formats.hpp"
#include "thinshell/io/json.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numeric>
#include <set>
#include <stdexcept>

namespace thinshell {

namespace {

using namespace io_detail;

/// Rank 0: the gathered geometry in gmsh order, or a message saying what is inconsistent.
/// tri_slot[i]: the row of the i-th gathered triangle in the file.
std::string arrange_geometry(PetscInt nv_expected, const std::vector<PetscInt> &index,
                             const std::vector<double> &x, const std::vector<std::uint64_t> &ntag,
                             const std::vector<std::int64_t> &tri,
                             const std::vector<std::uint64_t> &ttag, Geometry &g,
                             std::vector<PetscInt> &tri_slot) {
  const std::size_t nv = index.size(), nt = ttag.size();
  if (static_cast<PetscInt>(nv) != nv_expected)
    return "owned vertices add up to " + std::to_string(nv) + ", the mesh has " +
           std::to_string(nv_expected);
  g.x.assign(3 * nv, 0.0);
  g.node_tag.assign(nv, 0);
  std::vector<char> seen(nv, 0);
  for (std::size_t i = 0; i < nv; ++i) {
    const PetscInt f = index[i];
    if (f < 0 || static_cast<std::size_t>(f) >= nv || seen[f])
      return "file_index " + std::to_string(f) + " is out of range or owned twice";
    seen[f] = 1;
    for (int d = 0; d < 3; ++d)
      g.x[3 * f + d] = x[3 * i + d];
    g.node_tag[f] = ntag[i];
  }
  std::vector<std::size_t> order(nt);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return ttag[a] < ttag[b]; });
  g.tri.resize(3 * nt);
  g.tri_tag.resize(nt);
  tri_slot.assign(nt, 0);
  for (std::size_t i = 0; i < nt; ++i) {
    const std::size_t t = order[i];
    tri_slot[t] = static_cast<PetscInt>(i);
    if (i > 0 && ttag[t] == g.tri_tag[i - 1])
      return "triangle tag " + std::to_string(ttag[t]) + " is owned twice";
    g.tri_tag[i] = ttag[t];
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = tri[3 * t + k];
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        return "triangle " + std::to_string(ttag[t]) + " refers to vertex " + std::to_string(v);
      g.tri[3 * i + k] = v;
    }
  }
  return "";
}

/// Rank 0, with edge unknowns: g.tri_edges, the row of g.edges (sorted pairs) of the edge
/// opposite each vertex of each triangle; or a message when an edge is missing.
std::string arrange_triangle_edges(Geometry &g) {
  const std::size_t nt = g.tri_tag.size(), ne = g.edges.size() / 2;
  std::vector<FileEdge> table(ne);
  for (std::size_t i = 0; i < ne; ++i)
    table[i] = {g.edges[2 * i], g.edges[2 * i + 1]};
  g.tri_edges.assign(3 * nt, -1);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t a = g.tri[3 * t + (k + 1) % 3], b = g.tri[3 * t + (k + 2) % 3];
      const FileEdge key{std::min(a, b), std::max(a, b)};
      const auto it = std::lower_bound(table.begin(), table.end(), key);
      if (it == table.end() || *it != key)
        return "edge (" + std::to_string(key.first) + ", " + std::to_string(key.second) +
               ") of triangle " + std::to_string(g.tri_tag[t]) + " has no edge unknown";
      g.tri_edges[3 * t + k] = it - table.begin();
    }
  return "";
}

} // namespace

// -----------------------------------------------------------------------------------------------

PetscErrorCode ResultWriter::open(const LocalMesh &mesh, const std::string &dir) {
  const MPI_Comm comm = mesh.comm;
  PetscFunctionBeginUser;
  mesh_ = nullptr; // not open until everything below succeeded
  steps_written_ = 0;
  num_modes_ = 0;
  load_factors_.clear();
  step_fields_.clear();
  dir_ = dir;

  std::string err;
  if (mesh.rank == 0) err = prepare_folder(dir);
  PetscCall(raise_from_root(comm, err, PETSC_ERR_USER_INPUT));
  if (mesh.rank == 0) {
    // The folder itself, so that the shadow is removed at the end even from a folder that was
    // moved during the run.
    if (dir_fd_ >= 0) ::close(dir_fd_);
    dir_fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  }

  // Owned vertices and local triangles, in file numbering, to rank 0.
  const int no = mesh.num_owned;
  PetscCheck(no <= mesh.num_local() && mesh.file_index.size() == mesh.global.size() &&
                 mesh.node_tag.size() == mesh.global.size() &&
                 mesh.x.size() == mesh.global.size() && mesh.tri_tag.size() == mesh.tri.size(),
             PETSC_COMM_SELF, PETSC_ERR_ARG_CORRUPT,
             "ResultWriter::open: inconsistent LocalMesh on rank %d", mesh.rank);
  std::vector<PetscInt> index(mesh.file_index.begin(), mesh.file_index.begin() + no);
  std::vector<double> x(3 * static_cast<std::size_t>(no));
  std::vector<std::uint64_t> ntag(no);
  for (int v = 0; v < no; ++v) {
    for (int d = 0; d < 3; ++d)
      x[3 * v + d] = mesh.x[v][d];
    ntag[v] = mesh.node_tag[v];
  }
  std::vector<std::int64_t> tri(3 * mesh.tri.size());
  std::vector<std::uint64_t> ttag(mesh.tri_tag.begin(), mesh.tri_tag.end());
  for (std::size_t t = 0; t < mesh.tri.size(); ++t)
    for (int k = 0; k < 3; ++k)
      tri[3 * t + k] = mesh.file_index[mesh.tri[t][k]];

  std::vector<PetscInt> all_index;
  std::vector<double> all_x;
  std::vector<std::uint64_t> all_ntag, all_ttag;
  std::vector<std::int64_t> all_tri;
  PetscCall(gather_to_root(comm, index, 1, MPIU_INT, all_index, &counts_, &displs_));
  PetscCall(gather_to_root(comm, x, 3, MPI_DOUBLE, all_x));
  PetscCall(gather_to_root(comm, ntag, 1, MPI_UINT64_T, all_ntag));
  PetscCall(gather_to_root(comm, tri, 3, MPI_INT64_T, all_tri));
  PetscCall(gather_to_root(comm, ttag, 1, MPI_UINT64_T, all_ttag));
  // Owned edges (edge unknowns only) as pairs of file indices, smaller first.
  std::vector<std::int64_t> edges, all_edges;
  for (int e = 0; e < mesh.num_owned_edges; ++e) {
    const FileEdge fe = file_edge(mesh, e);
    edges.insert(edges.end(), {fe.first, fe.second});
  }
  PetscCall(gather_to_root(comm, edges, 2, MPI_INT64_T, all_edges));

  if (mesh.rank == 0) {
    Geometry g;
    g.source = mesh.source;
    // Canonical edge order: by (smaller, larger) file index, the same for any partition.
    const std::size_t ne = all_edges.size() / 2;
    std::vector<std::size_t> order(ne);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
      return std::make_pair(all_edges[2 * i], all_edges[2 * i + 1]) <
             std::make_pair(all_edges[2 * j], all_edges[2 * j + 1]);
    });
    edge_slot_.assign(ne, 0);
    g.edges.resize(2 * ne);
    for (std::size_t i = 0; i < ne; ++i) {
      edge_slot_[order[i]] = static_cast<PetscInt>(i);
      g.edges[2 * i] = all_edges[2 * order[i]];
      g.edges[2 * i + 1] = all_edges[2 * order[i] + 1];
    }
    err = arrange_geometry(mesh.global_vertices, all_index, all_x, all_ntag, all_tri, all_ttag, g,
                           tri_slot_);
    if (err.empty() && ne > 0) err = arrange_triangle_edges(g);
    if (!err.empty()) err = "output to '" + dir + "': inconsistent distributed mesh: " + err;
    tri_edges_ = g.tri_edges;
    nv_ = static_cast<PetscInt>(g.node_tag.size());
    nt_ = static_cast<PetscInt>(g.tri_tag.size());
    if (err.empty())
      err = h5_atomic(
          join(dir, kH5Name), [](const std::string &) { return std::string(); },
          [&](const std::string &tmp) { write_geometry_h5(tmp, g, deflate_); });
    if (err.empty()) err = write_text_atomic(join(dir, kXdmfName), xdmf_text(nv_, nt_, {}));
    if (err.empty()) {
      std::error_code ec; // a summary of an earlier run must not sit beside the new results
      fs::remove(join(dir, kSummaryName), ec);
      if (ec) err = "cannot remove the old '" + join(dir, kSummaryName) + "': " + ec.message();
    }
    gathered_index_ = std::move(all_index);
  }
  PetscCall(raise_from_root(comm, err, PETSC_ERR_FILE_WRITE));
  PetscCallMPI(MPI_Bcast(&nv_, 1, MPIU_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(&nt_, 1, MPIU_INT, 0, comm));
  mesh_ = &mesh;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ResultWriter::raise(const std::string &root_error) const {
  std::string msg;
  PetscErrorCode ierr = raise_from_root(mesh_->comm, root_error, PETSC_ERR_FILE_WRITE, &msg);
  if (ierr && failure_.empty()) failure_ = msg;
  return ierr;
}

std::uint64_t ResultWriter::h5_file_bytes() const {
  std::error_code ec;
  const std::uintmax_t n = fs::file_size(join(dir_, kH5Name), ec);
  return ec ? 0 : static_cast<std::uint64_t>(n);
}

std::string ResultWriter::append_h5(const std::vector<std::string> &groups, std::uint64_t bytes,
                                    const std::function<void(const std::string &)> &write) const {
  return h5_append_shadowed(join(dir_, kH5Name), shadow_, groups, bytes, write);
}

std::string ResultWriter::check_append_room(std::uint64_t bytes) const {
  const std::uint64_t file = h5_file_bytes();
  return check_room(join(dir_, kH5Name), file + bytes,
                    (shadow_.ready ? shadow_.pending_bytes : file) + bytes);
}

ResultWriter::~ResultWriter() {
  if (dir_fd_ < 0) return;
  ::unlinkat(dir_fd_, (std::string(kH5Name) + ".tmp").c_str(), 0);
  ::close(dir_fd_);
}

PetscErrorCode ResultWriter::write_xdmf() const {
  std::string err;
  PetscFunctionBeginUser;
  if (mesh_->rank == 0)
    err = write_text_atomic(join(dir_, kXdmfName),
                            xdmf_text(nv_, nt_, load_factors_, step_fields_, num_modes_));
  PetscCall(raise(err));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ResultWriter::gather_ordered(Vec u, std::vector<double> &ordered,
                                            std::vector<double> &rotation) const {
  PetscInt n, bs;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(u, &n));
  PetscCall(VecGetBlockSize(u, &bs));
  // Collective check, so that a wrong Vec on one rank does not leave the others in the gather.
  const bool edges = mesh_->has_edges();
  const PetscInt nvd = 3 * static_cast<PetscInt>(mesh_->num_owned);
  int ok = (edges || bs == 3) && n == nvd + mesh_->num_owned_edges, all_ok = 0;
  PetscCallMPI(MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, mesh_->comm));
  PetscCheck(all_ok, mesh_->comm, PETSC_ERR_ARG_SIZ,
             "ResultWriter: the displacement Vec must hold 3 values per owned vertex "
             "(block size 3), then 1 per owned edge with edge unknowns, on every rank (rank %d: "
             "block size %" PetscInt_FMT ", local size %" PetscInt_FMT
             ", owned vertices %d, owned edges %d)",
             mesh_->rank, bs, n, mesh_->num_owned, mesh_->num_owned_edges);

  std::vector<double> mine(static_cast<std::size_t>(nvd)),
      mine_e(static_cast<std::size_t>(n - nvd)), all, all_e;
  const PetscScalar *a;
  PetscCall(VecGetArrayRead(u, &a));
  for (PetscInt i = 0; i < nvd; ++i)
    mine[i] = PetscRealPart(a[i]);
  for (PetscInt i = nvd; i < n; ++i)
    mine_e[i - nvd] = PetscRealPart(a[i]);
  PetscCall(VecRestoreArrayRead(u, &a));
  PetscCall(gather_to_root(mesh_->comm, mine, 3, MPI_DOUBLE, all));
  if (edges) PetscCall(gather_to_root(mesh_->comm, mine_e, 1, MPI_DOUBLE, all_e));
  ordered.clear();
  rotation.clear();
  if (mesh_->rank == 0) {
    ordered.assign(3 * static_cast<std::size_t>(nv_), 0.0);
    for (std::size_t i = 0; i < gathered_index_.size(); ++i)
      for (int d = 0; d < 3; ++d)
        ordered[3 * gathered_index_[i] + d] = all[3 * i + d];
    rotation.assign(all_e.size(), 0.0);
    for (std::size_t i = 0; i < all_e.size(); ++i)
      rotation[edge_slot_[i]] = all_e[i];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Collective check of every field's size, so that a wrong field on one rank does not leave the
// others in a gather.
PetscErrorCode ResultWriter::check_fields(const std::vector<Field> &fields) const {
  PetscFunctionBeginUser;
  for (const Field &f : fields) {
    const int nc = f.components();
    const bool cell = f.center == FieldCenter::Cell;
    const std::size_t items = cell ? mesh_->tri.size() : static_cast<std::size_t>(mesh_->num_owned);
    int ok = f.values.size() == items * static_cast<std::size_t>(nc), all_ok = 0;
    PetscCallMPI(MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, mesh_->comm));
    PetscCheck(all_ok, mesh_->comm, PETSC_ERR_ARG_SIZ,
               "ResultWriter: field '%s' must hold %d value(s) per %s of every rank (rank %d: %zu "
               "values for %zu %s)",
               f.name.c_str(), nc, cell ? "triangle" : "owned vertex", mesh_->rank, f.values.size(),
               items, cell ? "triangles" : "owned vertices");
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// One field, checked by check_fields, to rank 0 in file order. Collective.
PetscErrorCode ResultWriter::gather_field(const Field &f, Field &ordered) const {
  PetscFunctionBeginUser;
  const int nc = f.components();
  const bool cell = f.center == FieldCenter::Cell;
  std::vector<double> all;
  PetscCall(gather_to_root(mesh_->comm, f.values, nc, MPI_DOUBLE, all));
  ordered = Field{f.name, f.center, f.type, {}, f.probe};
  if (mesh_->rank == 0) {
    const std::vector<PetscInt> &slot = cell ? tri_slot_ : gathered_index_;
    ordered.values.assign(all.size(), 0.0);
    for (std::size_t i = 0; i < slot.size(); ++i)
      for (int c = 0; c < nc; ++c)
        ordered.values[static_cast<std::size_t>(slot[i]) * nc + c] = all[i * nc + c];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ResultWriter::write_step(const StepRecord &step, Vec u,
                                        const std::vector<std::pair<std::string, Vec>> &vectors) {
  MPI_Comm comm;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetComm(reinterpret_cast<PetscObject>(u), &comm));
  PetscCheck(mesh_, comm, PETSC_ERR_ORDER, "ResultWriter::write_step: call open() first");
  PetscCheck(step.converged, comm, PETSC_ERR_ARG_WRONG,
             "ResultWriter::write_step: only converged steps are written (load factor %g)",
             step.load_factor);
  PetscCheck(std::isfinite(step.load_factor), comm, PETSC_ERR_ARG_OUTOFRANGE,
             "ResultWriter::write_step: load factor %g is not finite", step.load_factor);
  std::vector<double> ordered, rotation;
  PetscCall(gather_ordered(u, ordered, rotation));
  std::vector<NamedVector> extra(vectors.size());
  for (std::size_t i = 0; i < vectors.size(); ++i) {
    extra[i].name = vectors[i].first;
    PetscCall(gather_ordered(vectors[i].second, extra[i].vertex, extra[i].edge));
  }
  // The fields are gathered one at a time, each written (rank 0) before the next is gathered;
  // the XDMF needs their names and types only.
  const std::vector<Field> none;
  const std::vector<Field> &local = step.fields ? *step.fields : none;
  PetscCall(check_fields(local));
  std::vector<Field> fields;
  for (const Field &f : local)
    fields.push_back(Field{f.name, f.center, f.type, {}, f.probe});
  Field te{"triangle_edge_rotation", FieldCenter::Cell, FieldType::Vector, {}, false};
  if (mesh_->has_edges()) {
    // The edge rotations as a cell field (ParaView has no edges on this grid): each triangle's
    // three edges' values.
    te.values.resize(tri_edges_.size());
    for (std::size_t i = 0; i < tri_edges_.size(); ++i)
      te.values[i] = rotation[tri_edges_[i]];
  }
  std::string err;
  const int k = steps_written_;
  std::size_t gathered = 0;
  std::uint64_t step_bytes = 0;
  if (mesh_->rank == 0) {
    // The shadow with the step added must fit before HDF5 writes any of it: HDF5 cannot recover
    // from a full disk inside a file (its close fails and MPI_Finalize then crashes in it).
    double bytes = 8.0 * static_cast<double>(ordered.size() + rotation.size());
    for (const NamedVector &v : extra)
      bytes += 8.0 * static_cast<double>(v.vertex.size() + v.edge.size());
    for (const Field &f : local)
      bytes +=
          8.0 * f.components() * static_cast<double>(f.center == FieldCenter::Cell ? nt_ : nv_);
    if (mesh_->has_edges()) bytes += 8.0 * 3.0 * static_cast<double>(nt_);
    step_bytes = static_cast<std::uint64_t>(bytes) +
                 kH5BytesPerDataset * (local.size() + 2 * extra.size() + 4);
    err = check_append_room(step_bytes);
    if (!err.empty())
      err = "cannot save step " + std::to_string(k + 1) + ": " + err +
            "; the steps saved before are intact";
  }
  if (mesh_->rank == 0 && err.empty())
    err = append_h5({"/steps/" + std::to_string(k)}, step_bytes, [&](const std::string &tmp) {
      append_step_h5(
          tmp, k, step, ordered, rotation, extra,
          [&](const std::function<void(const Field &)> &write) {
            for (; gathered < local.size();) {
              Field f;
              if (gather_field(local[gathered++], f) != PETSC_SUCCESS)
                throw std::runtime_error("cannot gather field " + local[gathered - 1].name);
              write(f);
            }
            if (mesh_->has_edges()) write(te);
          },
          deflate_);
    });
  if (mesh_->rank == 0 && !err.empty() && err.rfind("cannot save step", 0) != 0)
    err = "cannot save step " + std::to_string(k + 1) + ": " + err;
  // The gathers rank 0 did not reach (it failed to write before), so that every rank's gathers
  // match.
  for (; gathered < local.size(); ++gathered) {
    Field f;
    PetscCall(gather_field(local[gathered], f));
  }
  PetscCall(raise(err));
  if (mesh_->has_edges()) fields.push_back(Field{te.name, te.center, te.type, {}, te.probe});
  ++steps_written_;
  load_factors_.push_back(step.load_factor);
  step_fields_.push_back(std::move(fields));
  PetscCall(write_xdmf());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ResultWriter::write_modes(const std::vector<double> &load_factors,
                                         const std::vector<Vec> &modes) {
  PetscFunctionBeginUser;
  PetscCheck(mesh_, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "ResultWriter::write_modes: call open() first");
  PetscCheck(load_factors.size() == modes.size(), mesh_->comm, PETSC_ERR_ARG_SIZ,
             "ResultWriter::write_modes: %zu load factors for %zu modes", load_factors.size(),
             modes.size());
  std::vector<std::vector<double>> ordered(modes.size()), rotation(modes.size());
  for (std::size_t k = 0; k < modes.size(); ++k)
    PetscCall(gather_ordered(modes[k], ordered[k], rotation[k]));
  std::string err;
  if (mesh_->rank == 0) {
    double bytes = 0;
    for (std::size_t k = 0; k < modes.size(); ++k)
      bytes += 8.0 * static_cast<double>(ordered[k].size() + rotation[k].size());
    const std::uint64_t mode_bytes =
        static_cast<std::uint64_t>(bytes) + kH5BytesPerDataset * (2 * modes.size() + 2);
    err = check_append_room(mode_bytes);
    std::vector<std::string> groups;
    for (std::size_t k = 0; k < modes.size(); ++k)
      groups.push_back("/modes/" + std::to_string(k));
    if (err.empty())
      err = append_h5(groups, mode_bytes, [&](const std::string &tmp) {
        append_modes_h5(tmp, load_factors, ordered, rotation, deflate_);
      });
  }
  PetscCall(raise(err));
  num_modes_ = static_cast<int>(modes.size());
  PetscCall(write_xdmf());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ResultWriter::write_summary(const SummaryInfo &info,
                                           const std::vector<StepRecord> &steps) {
  PetscFunctionBeginUser;
  PetscCheck(mesh_, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "ResultWriter::write_summary: call open() first");
  for (const StepRecord &s : steps) {
    std::set<std::string> names;
    for (const ProbeResult &p : s.probes)
      PetscCheck(names.insert(p.name).second, mesh_->comm, PETSC_ERR_ARG_WRONG,
                 "summary.json: probe '%s' appears twice in one step", p.name.c_str());
  }
  std::set<std::string> extra;
  for (const auto &e : info.extra)
    PetscCheck(extra.insert(e.first).second, mesh_->comm, PETSC_ERR_ARG_WRONG,
               "summary.json: extra value '%s' appears twice", e.first.c_str());
  PetscCall(write_summary_file(mesh_->comm, dir_, info, steps, steps_written_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode write_summary_file(MPI_Comm comm, const std::string &dir, const SummaryInfo &info,
                                  const std::vector<StepRecord> &steps, int steps_written) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string err;
  if (rank == 0)
    err = write_text_atomic(join(dir, kSummaryName), summary_json(info, steps, steps_written));
  PetscCall(raise_from_root(comm, err, PETSC_ERR_FILE_WRITE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode publish_results(MPI_Comm comm, const std::string &from, const std::string &to) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string err;
  if (rank == 0) {
    err = prepare_folder(to);
    std::remove(join(to, kSummaryName).c_str());
    // solution.xdmf names solution.h5 by its relative name: the pair moves as it is.
    for (const char *name : {kH5Name, kXdmfName})
      if (err.empty()) err = publish(join(from, name), join(to, name));
  }
  PetscCall(raise_from_root(comm, err, PETSC_ERR_FILE_WRITE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

OutputEstimate estimate_output(const Case &c, const LocalMesh &mesh,
                               const std::vector<Field> &layout) {
  OutputEstimate e;
  const double nv = static_cast<double>(mesh.global_vertices);
  const double nt = static_cast<double>(mesh.global_triangles);
  const double ne = mesh.has_edges() ? static_cast<double>(mesh.global_edges) : 0.0;
  const double per_dataset = static_cast<double>(ResultWriter::kH5TypicalBytesPerDataset);
  e.geometry_bytes = 8.0 * (4.0 * nv + 4.0 * nt) + (ne > 0 ? 8.0 * (2.0 * ne + 3.0 * nt) : 0.0) +
                     8.0 * per_dataset;
  const bool arclength = c.steps.control == LoadControl::ArcLength;
  double state = 8.0 * (3.0 * nv + ne) + per_dataset;       // the displacement (and edge rotations)
  e.step_bytes = state * (arclength ? 2.0 : 1.0);           // arc-length: the path's tangent too
  if (ne > 0) e.step_bytes += 8.0 * 3.0 * nt + per_dataset; // triangle_edge_rotation
  for (const Field &f : layout)
    if (c.output.writes_field(f.name)) {
      e.step_bytes +=
          8.0 * f.components() * (f.center == FieldCenter::Cell ? nt : nv) + per_dataset;
      e.fields.push_back(f.name);
    }
  const int steps = c.analysis == AnalysisKind::Buckling ? 1 : c.steps.steps;
  const int every = std::max(1, c.output.every);
  e.steps = steps / every + (steps % every != 0 ? 1 : 0); // and the last
  if (c.analysis == AnalysisKind::Buckling)               // the modes: a displacement each
    e.geometry_bytes += c.buckling.modes * state;
  e.upper_bound = arclength;
  e.compressed = c.output.compression > 0;
  e.every = every;
  e.compression = c.output.compression;
  return e;
}

PetscErrorCode check_output_room(MPI_Comm comm, const std::string &dir, OutputEstimate &e) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  e.file_bytes = e.geometry_bytes + e.steps * e.step_bytes;
  e.peak_bytes = 2.0 * e.file_bytes - e.step_bytes;
  double fs[2] = {0, 0};
  if (rank == 0) {
    const std::uint64_t avail = free_bytes(dir), limit = file_size_limit();
    const std::uint64_t none = std::numeric_limits<std::uint64_t>::max();
    fs[0] = avail == none ? INFINITY : static_cast<double>(avail);
    fs[1] = limit == none ? INFINITY : static_cast<double>(limit);
  }
  PetscCallMPI(MPI_Bcast(fs, 2, MPI_DOUBLE, 0, comm));
  e.free_bytes = fs[0];
  e.file_limit = fs[1];
  const std::string plan = std::to_string(e.steps) +
                           (e.upper_bound ? " step(s) at most" : " step(s)") + " of about " +
                           format_bytes(e.step_bytes);
  std::string what;
  if (e.file_bytes > e.file_limit)
    what = "solution.h5 would grow to about " + format_bytes(e.file_bytes) + " (" + plan +
           "), past the file size limit (ulimit -f) of " + format_bytes(e.file_limit);
  else if (e.peak_bytes > e.free_bytes)
    what = "the run would need about " + format_bytes(e.peak_bytes) + " in '" + dir + "' (" + plan +
           "; solution.h5 and its copy with the last step), its file system has " +
           format_bytes(e.free_bytes) + " free";
  if (what.empty()) PetscFunctionReturn(PETSC_SUCCESS);
  const std::string fix = "; write fewer steps (-output_every K) or fields (-output_fields), "
                          "compress them (-output_compression 1), or choose another folder "
                          "(-output DIR)";
  if (e.compressed) {
    PetscCall(PetscPrintf(comm, "warning: output: %s uncompressed; compressed it may fit%s\n",
                          what.c_str(), fix.c_str()));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  SETERRQ(comm, PETSC_ERR_USER_INPUT, "output: %s%s", what.c_str(), fix.c_str());
}

std::string output_estimate_json(const OutputEstimate &e) {
  std::vector<std::string> names;
  for (const auto &f : e.fields)
    names.push_back(json::string(f));
  return json::object({{"fields", json::array(names)},
                       {"every", json::integer(e.every)},
                       {"compression", json::integer(e.compression)},
                       {"step_bytes", json::number(e.step_bytes)},
                       {"steps_planned", json::integer(e.steps)},
                       {"steps_upper_bound", json::boolean(e.upper_bound)},
                       {"file_bytes_estimate", json::number(e.file_bytes)},
                       {"peak_bytes_estimate", json::number(e.peak_bytes)},
                       {"free_bytes", json::number(e.free_bytes)},
                       {"compressed", json::boolean(e.compressed)}});
}

bool hdf5_left_unclean() {
  return io_detail::h5_unclean_flag();
}

PetscErrorCode remove_results(MPI_Comm comm, const std::string &dir) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    for (const char *name : {kH5Name, kXdmfName, kSummaryName})
      std::remove(join(dir, name).c_str());
    std::remove((join(dir, kH5Name) + ".tmp").c_str());
    std::error_code ec;
    fs::remove(dir, ec); // only if empty: never anything else that lives there
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
