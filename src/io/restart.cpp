// RestartReader: an earlier run's solution.h5, read on rank 0 and scattered to the ranks by file
// index, for -restart (the last converged step) and -imperfection (a buckling mode). Rank 0 reads
// and checks; its first failure is broadcast, so every rank raises the same error.
#include "thinshell/io/output.hpp"

#include "io_detail.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace thinshell {

namespace {

using namespace io_detail;

template <class T> void h5_read_attribute(hid_t loc, const char *name, hid_t mem_type, T &value) {
  H5Id attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, std::string("no attribute ") + name);
  h5_check(H5Aread(attr, mem_type, &value), std::string("cannot read attribute ") + name);
}

/// Rank 0: the dataset `name` as rows x cols values of mem_type (cols 0: 1-d).
template <class T>
void h5_read_dataset(hid_t file, const std::string &name, hid_t mem_type, std::vector<T> &out,
                     hsize_t &rows, hsize_t &cols) {
  H5Id set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, "no dataset " + name);
  H5Id space(H5Dget_space(set), H5Sclose, "cannot read the shape of " + name);
  hsize_t dims[2] = {0, 0};
  const int nd = H5Sget_simple_extent_ndims(space);
  if (nd < 1 || nd > 2) throw H5Failure(name + " has " + std::to_string(nd) + " dimensions");
  H5Sget_simple_extent_dims(space, dims, nullptr);
  rows = dims[0];
  cols = nd == 2 ? dims[1] : 0;
  out.resize(static_cast<std::size_t>(rows * (cols ? cols : 1)));
  if (!out.empty())
    h5_check(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
             "cannot read " + name);
}

} // namespace

PetscErrorCode RestartReader::open(const LocalMesh &mesh, const std::string &dir,
                                   const std::string &option, bool need_steps) {
  const MPI_Comm comm = mesh.comm;
  PetscFunctionBeginUser;
  mesh_ = nullptr;
  dir_ = dir;
  option_ = option;
  num_modes_ = 0;
  path_ = join(dir, kH5Name);
  steps_.clear();
  vectors_.clear();
  // The mesh's node tags in gmsh order, on rank 0.
  const int no = mesh.num_owned;
  std::vector<PetscInt> index(mesh.file_index.begin(), mesh.file_index.begin() + no), all_index;
  std::vector<std::uint64_t> ntag(mesh.node_tag.begin(), mesh.node_tag.begin() + no), all_ntag;
  PetscCall(gather_to_root(comm, index, 1, MPIU_INT, all_index));
  PetscCall(gather_to_root(comm, ntag, 1, MPI_UINT64_T, all_ntag));

  std::string err;
  std::vector<double> flat; // the SavedStep members of every step, in order
  if (mesh.rank == 0) {
    const std::string head = option + " " + dir + ": ";
    const std::string again = option == "-restart" ? "restart" : "run";
    std::vector<std::uint64_t> tags(all_ntag.size(), 0);
    for (std::size_t i = 0; i < all_index.size(); ++i)
      tags[all_index[i]] = all_ntag[i];
    std::error_code ec;
    if (!fs::exists(path_, ec)) {
      err = head + "there is no '" + path_ +
            "' (give the output folder of an earlier run, which holds solution.h5)";
    } else {
      H5Quiet quiet;
      try {
        H5Id file(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                  "cannot open the file");
        std::vector<std::uint64_t> file_tags;
        hsize_t rows = 0, cols = 0;
        h5_read_dataset(file, "/geometry/node_tags", H5T_NATIVE_UINT64, file_tags, rows, cols);
        if (file_tags.size() != tags.size()) {
          err = head + "its solution.h5 has " + std::to_string(file_tags.size()) +
                " vertices, this mesh has " + std::to_string(tags.size()) + "; " + again +
                " with the mesh (and -mesh_size) of that run";
        } else {
          for (std::size_t i = 0; i < tags.size() && err.empty(); ++i)
            if (tags[i] != file_tags[i])
              err = head + "its solution.h5 belongs to another mesh (vertex " + std::to_string(i) +
                    " has gmsh node tag " + std::to_string(file_tags[i]) + " there, " +
                    std::to_string(tags[i]) + " here); " + again +
                    " with the mesh (and -mesh_size) of that run";
        }
        std::int64_t nsteps = 0;
        if (err.empty()) h5_read_attribute(file, "num_steps", H5T_NATIVE_INT64, nsteps);
        for (std::int64_t k = 0; err.empty() && k < nsteps; ++k) {
          const std::string g = "/steps/" + std::to_string(k);
          H5Id group(H5Gopen2(file, g.c_str(), H5P_DEFAULT), H5Gclose, "no group " + g);
          double lf = 0, e = 0;
          std::int64_t its = 0;
          h5_read_attribute(group, "load_factor", H5T_NATIVE_DOUBLE, lf);
          h5_read_attribute(group, "newton_iterations", H5T_NATIVE_INT64, its);
          h5_read_attribute(group, "energy", H5T_NATIVE_DOUBLE, e);
          // Optional attributes (NaN, or -1 for the inertia, when an earlier version did not
          // record them).
          auto optional = [&](const char *name) {
            double v = std::nan("");
            if (H5Aexists(group, name) > 0) h5_read_attribute(group, name, H5T_NATIVE_DOUBLE, v);
            return v;
          };
          std::int64_t neg = -1;
          if (H5Aexists(group, "negative_eigenvalues") > 0)
            h5_read_attribute(group, "negative_eigenvalues", H5T_NATIVE_INT64, neg);
          flat.insert(flat.end(), {lf, static_cast<double>(its), e, optional("load_increment"),
                                   optional("residual_norm"), static_cast<double>(neg),
                                   optional("lowest_eigenvalue"), optional("arc_length"),
                                   optional("arc_length_next"), optional("load_rate"),
                                   H5Lexists(group, "path_tangent", H5P_DEFAULT) > 0 ? 1.0 : 0.0});
        }
        if (err.empty() && H5Aexists(file, "num_modes") > 0)
          h5_read_attribute(file, "num_modes", H5T_NATIVE_INT64, num_modes_);
        if (err.empty() && nsteps == 0 && need_steps)
          err = head + "its solution.h5 holds no converged step to restart from; run from the "
                       "start instead";
        if (err.empty() && need_steps && mesh.has_edges() &&
            H5Lexists(file, "/topology/edges", H5P_DEFAULT) <= 0)
          err = head + "its solution.h5 holds no edge rotations (/topology/edges): it was "
                       "written by a bending model without edge unknowns, and cannot restart "
                       "one with them (-model_bending morley); restart with the bending model "
                       "of that run";
      } catch (const H5Failure &f) {
        err = head + "cannot read '" + path_ + "': " + f.what();
      }
    }
  }
  PetscCall(raise_from_root(comm, err, PETSC_ERR_USER_INPUT));
  PetscCallMPI(MPI_Bcast(&num_modes_, 1, MPI_INT64_T, 0, comm));
  int n = static_cast<int>(flat.size());
  PetscCallMPI(MPI_Bcast(&n, 1, MPI_INT, 0, comm));
  flat.resize(static_cast<std::size_t>(n));
  PetscCallMPI(MPI_Bcast(flat.data(), n, MPI_DOUBLE, 0, comm));
  constexpr int kPerStep = 11;
  for (int i = 0; i + kPerStep - 1 < n; i += kPerStep) {
    SavedStep st;
    st.load_factor = flat[i];
    st.newton_iterations = static_cast<int>(flat[i + 1]);
    st.energy = flat[i + 2];
    st.increment = flat[i + 3];
    st.residual_norm = flat[i + 4];
    st.negative_eigenvalues = static_cast<int>(flat[i + 5]);
    st.lowest_eigenvalue = flat[i + 6];
    st.arc_length = flat[i + 7];
    st.arc_length_next = flat[i + 8];
    st.load_rate = flat[i + 9];
    steps_.push_back(st);
    vectors_.emplace_back();
    if (flat[i + 10] != 0) vectors_.back().insert("path_tangent");
  }
  mesh_ = &mesh;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode RestartReader::read_step(int k, Vec u) const {
  PetscFunctionBeginUser;
  PetscCall(read_vector(k, "displacement", "edge_rotation", u));
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool RestartReader::has_vector(int k, const std::string &name) const {
  return k >= 0 && k < static_cast<int>(vectors_.size()) && vectors_[k].count(name) > 0;
}

PetscErrorCode RestartReader::read_vector(int k, const std::string &name,
                                          const std::string &edge_name, Vec u) const {
  PetscFunctionBeginUser;
  PetscCheck(mesh_ && k >= 0 && k < static_cast<int>(steps_.size()), PETSC_COMM_SELF,
             PETSC_ERR_ARG_OUTOFRANGE, "RestartReader::read_step: no step %d", k);
  const MPI_Comm comm = mesh_->comm;
  std::string err;
  std::vector<double> all(3 * static_cast<std::size_t>(mesh_->global_vertices)), rotation;
  std::vector<std::int64_t> edges;
  if (mesh_->rank == 0) {
    H5Quiet quiet;
    try {
      H5Id file(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                "cannot open the file");
      std::vector<double> d;
      hsize_t rows = 0, cols = 0;
      const std::string dname = "/steps/" + std::to_string(k) + "/" + name;
      h5_read_dataset(file, dname, H5T_NATIVE_DOUBLE, d, rows, cols);
      if (d.size() != all.size() || cols != 3)
        throw H5Failure(dname + " is not " + std::to_string(mesh_->global_vertices) + " x 3");
      all = std::move(d);
      if (mesh_->has_edges()) { // open() checked that the file has edge unknowns
        const std::string rname = "/steps/" + std::to_string(k) + "/" + edge_name;
        h5_read_dataset(file, "/topology/edges", H5T_NATIVE_INT64, edges, rows, cols);
        if (cols != 2) throw H5Failure("/topology/edges is not ne x 2");
        h5_read_dataset(file, rname, H5T_NATIVE_DOUBLE, rotation, rows, cols);
        if (rotation.size() != edges.size() / 2)
          throw H5Failure(rname + " does not have one value per row of /topology/edges");
      }
    } catch (const H5Failure &f) {
      err = option_ + " " + dir_ + ": cannot read '" + path_ + "': " + f.what();
    }
  }
  PetscCall(raise_from_root(comm, err, PETSC_ERR_USER_INPUT));
  PetscCallMPI(MPI_Bcast(all.data(), static_cast<int>(all.size()), MPI_DOUBLE, 0, comm));
  int ne = static_cast<int>(rotation.size());
  PetscCallMPI(MPI_Bcast(&ne, 1, MPI_INT, 0, comm));
  edges.resize(2 * static_cast<std::size_t>(ne));
  rotation.resize(static_cast<std::size_t>(ne));
  PetscCallMPI(MPI_Bcast(edges.data(), 2 * ne, MPI_INT64_T, 0, comm));
  PetscCallMPI(MPI_Bcast(rotation.data(), ne, MPI_DOUBLE, 0, comm));
  PetscScalar *a;
  PetscInt n;
  PetscCall(VecGetLocalSize(u, &n));
  PetscCheck(n == 3 * mesh_->num_owned + mesh_->num_owned_edges, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "RestartReader::read_step: the Vec does not hold 3 values per owned vertex and 1 "
             "per owned edge");
  // Each owned edge's row of /topology/edges (sorted pairs of rows).
  std::vector<FileEdge> table(static_cast<std::size_t>(ne));
  for (int i = 0; i < ne; ++i)
    table[i] = {edges[2 * i], edges[2 * i + 1]};
  std::vector<PetscInt> row(mesh_->num_owned_edges, -1);
  int missing = 0, any_missing = 0;
  for (int e = 0; e < mesh_->num_owned_edges; ++e) {
    const FileEdge key = file_edge(*mesh_, e);
    const auto it = std::lower_bound(table.begin(), table.end(), key);
    if (it != table.end() && *it == key)
      row[e] = static_cast<PetscInt>(it - table.begin());
    else
      ++missing;
  }
  PetscCallMPI(MPI_Allreduce(&missing, &any_missing, 1, MPI_INT, MPI_SUM, comm));
  PetscCheck(any_missing == 0, comm, PETSC_ERR_USER_INPUT,
             "-restart %s: %d edge(s) of this mesh are missing from /topology/edges of '%s'; "
             "restart with the mesh of that run",
             dir_.c_str(), any_missing, path_.c_str());
  PetscCall(VecGetArray(u, &a));
  for (int v = 0; v < mesh_->num_owned; ++v)
    for (int d = 0; d < 3; ++d)
      a[3 * v + d] = all[3 * static_cast<std::size_t>(mesh_->file_index[v]) + d];
  for (int e = 0; e < mesh_->num_owned_edges; ++e)
    a[3 * mesh_->num_owned + e] = rotation[row[e]];
  PetscCall(VecRestoreArray(u, &a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode RestartReader::read_mode(int k, std::vector<Vec3> &local,
                                        double *load_factor) const {
  PetscFunctionBeginUser;
  PetscCheck(mesh_, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "RestartReader::read_mode: call open() first");
  const MPI_Comm comm = mesh_->comm;
  PetscCheck(num_modes_ > 0, comm, PETSC_ERR_USER_INPUT,
             "%s %s: its solution.h5 holds no buckling modes (/modes); give the output folder of "
             "a buckling run (-analysis buckling)",
             option_.c_str(), dir_.c_str());
  PetscCheck(k >= 1 && k <= num_modes_, comm, PETSC_ERR_USER_INPUT,
             "%s %s: mode %d does not exist; its solution.h5 holds modes 1 to %d", option_.c_str(),
             dir_.c_str(), k, static_cast<int>(num_modes_));
  std::string err;
  std::vector<double> all(3 * static_cast<std::size_t>(mesh_->global_vertices));
  double lf = std::nan("");
  if (mesh_->rank == 0) {
    H5Quiet quiet;
    try {
      H5Id file(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                "cannot open the file");
      std::vector<double> d;
      hsize_t rows = 0, cols = 0;
      const std::string g = "/modes/" + std::to_string(k - 1);
      h5_read_dataset(file, g + "/displacement", H5T_NATIVE_DOUBLE, d, rows, cols);
      if (d.size() != all.size() || cols != 3)
        throw H5Failure(g + "/displacement is not " + std::to_string(mesh_->global_vertices) +
                        " x 3");
      all = std::move(d);
      H5Id group(H5Gopen2(file, g.c_str(), H5P_DEFAULT), H5Gclose, "no group " + g);
      h5_read_attribute(group, "load_factor", H5T_NATIVE_DOUBLE, lf);
    } catch (const H5Failure &f) {
      err = option_ + " " + dir_ + ": cannot read '" + path_ + "': " + f.what();
    }
  }
  PetscCall(raise_from_root(comm, err, PETSC_ERR_USER_INPUT));
  PetscCallMPI(MPI_Bcast(all.data(), static_cast<int>(all.size()), MPI_DOUBLE, 0, comm));
  PetscCallMPI(MPI_Bcast(&lf, 1, MPI_DOUBLE, 0, comm));
  local.resize(static_cast<std::size_t>(mesh_->num_local()));
  for (int v = 0; v < mesh_->num_local(); ++v)
    for (int d = 0; d < 3; ++d)
      local[v][d] = all[3 * static_cast<std::size_t>(mesh_->file_index[v]) + d];
  if (load_factor) *load_factor = lf;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
