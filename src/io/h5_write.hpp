// Writing solution.h5 (private to the io layer; its layout: docs/guide/output.md): the rest
// geometry, one step, the buckling modes, each into a file that h5_atomic then publishes. Rank 0
// only; an HDF5 failure throws H5Failure (io_detail.hpp), which h5_atomic turns into a message.
#pragma once

#include "files.hpp"
#include "io_detail.hpp"
#include "thinshell/io/output.hpp"

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace thinshell::io_detail {

/// The rest geometry in gmsh order, as rank 0 holds it after the gather.
struct Geometry {
  std::vector<double> x;               // nv x 3
  std::vector<std::uint64_t> node_tag; // nv
  std::vector<std::int64_t> tri;       // nt x 3
  std::vector<std::uint64_t> tri_tag;  // nt
  std::vector<std::int64_t> edges;     // ne x 2 (only with edge unknowns)
  std::vector<std::int64_t> tri_edges; // nt x 3 (only with edge unknowns)
  std::string source;
};

/// A named state vector of a step, in gmsh order (nv x 3) and canonical edge order.
struct NamedVector {
  std::string name;
  std::vector<double> vertex, edge;
};

/// Smaller datasets are written contiguous and uncompressed whatever the deflate level.
constexpr std::uint64_t kMinChunkedValues = 4096;

/// Create path and write the rest geometry with no steps. deflate (here and below): the HDF5
/// deflate level of the datasets of at least kMinChunkedValues values (chunked, byte-shuffled;
/// 0: contiguous and uncompressed).
void write_geometry_h5(const std::string &path, const Geometry &g, int deflate = 0);
/// Add step k to the file at path: its attributes, the displacement (gmsh order) and edge
/// rotations, the further state vectors, and the fields (each written by `fields`, which hands
/// the writer of one dataset at a time).
void append_step_h5(const std::string &path, int k, const StepRecord &step,
                    const std::vector<double> &u, const std::vector<double> &rotation,
                    const std::vector<NamedVector> &vectors,
                    const std::function<void(const std::function<void(const Field &)> &)> &fields,
                    int deflate = 0);
/// Add the buckling modes to the file at path.
void append_modes_h5(const std::string &path, const std::vector<double> &load_factors,
                     const std::vector<std::vector<double>> &modes,
                     const std::vector<std::vector<double>> &rotations, int deflate = 0);

/// Run `prepare` (returns "" or a message), then `write` on the file tmp, with HDF5's own error
/// printing off; "" on success, else a message naming tmp (a thrown H5Failure or exception; after
/// an HDF5 failure the run ends without finalizing HDF5: h5_unclean_flag).
template <class Prepare, class Write>
std::string h5_write_file(const std::string &tmp, Prepare prepare, Write write) {
  std::string err;
  try {
    H5Quiet quiet;
    err = prepare(tmp);
    if (err.empty()) write(tmp);
  } catch (const H5Failure &e) {
    err = "HDF5 cannot write '" + tmp + "': " + e.what();
    h5_unclean_flag() = true;
  } catch (const std::exception &e) {
    err = "cannot write '" + tmp + "': " + e.what();
  }
  return err;
}

/// Run an HDF5 writer on "<path>.tmp" and publish it; "" on success, else a message naming the
/// file. `prepare` may fill the temporary file first (e.g. copy the current one).
template <class Prepare, class Write>
std::string h5_atomic(const std::string &path, Prepare prepare, Write write) {
  const std::string tmp = path + ".tmp";
  const std::string err = h5_write_file(tmp, prepare, write);
  if (!err.empty()) {
    std::remove(tmp.c_str());
    return err;
  }
  return publish(tmp, path);
}

/// Copy the groups (full paths, e.g. "/steps/7") and the root attributes num_steps and num_modes
/// from the file at `from` into the file at `to`.
void copy_groups_h5(const std::string &from, const std::string &to,
                    const std::vector<std::string> &groups);

/// Append to the file at path through its shadow "<path>.tmp": bring the shadow up to date (copy
/// shadow.pending from path, or the whole file when the shadow is not ready), run write on it,
/// flush it and exchange it with path (exchange_files), so that path is whole at every instant
/// and the old file becomes the next shadow. groups: what write adds, bytes: its size. "" on
/// success, else a message naming the file; on failure the shadow is removed and path untouched.
std::string h5_append_shadowed(const std::string &path, ResultWriter::Shadow &shadow,
                               const std::vector<std::string> &groups, std::uint64_t bytes,
                               const std::function<void(const std::string &)> &write);

} // namespace thinshell::io_detail
