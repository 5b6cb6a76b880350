// Writing solution.h5 (src/io/h5_write.hpp).
#include "h5_write.hpp"

#include "text_formats.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace thinshell::io_detail {

namespace {

H5Id h5_group(hid_t loc, const std::string &name) {
  return H5Id(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
              "cannot create group " + name);
}

/// A dataset of the given shape, written whole; chunked (about 1 MB a chunk, whole rows) with
/// byte shuffle and deflate when deflate > 0 and it has kMinChunkedValues values or more.
void h5_dataset(hid_t loc, const std::string &name, hid_t file_type, hid_t mem_type,
                const std::vector<hsize_t> &dims, const void *data, int deflate) {
  H5Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
             "cannot create dataspace");
  H5Id plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot create dataset properties");
  hsize_t values = 1, row = 1;
  for (std::size_t d = 0; d < dims.size(); ++d) {
    values *= dims[d];
    if (d > 0) row *= dims[d];
  }
  if (deflate > 0 && values >= kMinChunkedValues) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (1u << 17) / row));
    h5_check(H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data()),
             "cannot chunk dataset " + name);
    h5_check(H5Pset_shuffle(plist), "cannot shuffle dataset " + name);
    h5_check(H5Pset_deflate(plist, static_cast<unsigned>(deflate)),
             "cannot compress dataset " + name);
  }
  H5Id set(H5Dcreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, plist, H5P_DEFAULT),
           H5Dclose, "cannot create dataset " + name);
  if (dims[0] > 0)
    h5_check(H5Dwrite(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
             "cannot write dataset " + name);
}

/// A 1-d (cols == 0) or 2-d dataset, written whole.
void h5_dataset(hid_t loc, const std::string &name, hid_t file_type, hid_t mem_type, hsize_t rows,
                hsize_t cols, const void *data, int deflate) {
  h5_dataset(loc, name, file_type, mem_type,
             cols ? std::vector<hsize_t>{rows, cols} : std::vector<hsize_t>{rows}, data, deflate);
}

/// A scalar attribute (replaced when it exists).
void h5_attribute(hid_t loc, const char *name, hid_t file_type, hid_t mem_type, const void *value) {
  if (H5Aexists(loc, name) > 0)
    h5_check(H5Adelete(loc, name), std::string("cannot replace attribute ") + name);
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose, "cannot create dataspace");
  H5Id attr(H5Acreate2(loc, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
            std::string("cannot create attribute ") + name);
  h5_check(H5Awrite(attr, mem_type, value), std::string("cannot write attribute ") + name);
}

void h5_string_attribute(hid_t loc, const char *name, const std::string &value) {
  H5Id type(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create string type");
  h5_check(H5Tset_size(type, std::max<std::size_t>(value.size(), 1)), "cannot size string type");
  h5_check(H5Tset_strpad(type, H5T_STR_NULLPAD), "cannot pad string type");
  std::string padded = value;
  padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
  h5_attribute(loc, name, type, type, padded.data());
}

} // namespace

void write_geometry_h5(const std::string &path, const Geometry &g, int deflate) {
  H5Id file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
            "cannot create the file");
  {
    const std::int64_t version = 1, steps = 0;
    h5_string_attribute(file, "format", "thinshell");
    h5_attribute(file, "format_version", H5T_STD_I64LE, H5T_NATIVE_INT64, &version);
    h5_string_attribute(file, "mesh_source", g.source);
    h5_attribute(file, "num_steps", H5T_STD_I64LE, H5T_NATIVE_INT64, &steps);
    const hsize_t nv = g.node_tag.size(), nt = g.tri_tag.size();
    H5Id geometry = h5_group(file, "/geometry");
    h5_dataset(geometry, "coordinates", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, nv, 3, g.x.data(),
               deflate);
    h5_dataset(geometry, "node_tags", H5T_STD_U64LE, H5T_NATIVE_UINT64, nv, 0, g.node_tag.data(),
               deflate);
    H5Id topology = h5_group(file, "/topology");
    h5_dataset(topology, "triangles", H5T_STD_I64LE, H5T_NATIVE_INT64, nt, 3, g.tri.data(),
               deflate);
    h5_dataset(topology, "triangle_tags", H5T_STD_U64LE, H5T_NATIVE_UINT64, nt, 0, g.tri_tag.data(),
               deflate);
    if (!g.edges.empty()) {
      h5_dataset(topology, "edges", H5T_STD_I64LE, H5T_NATIVE_INT64, g.edges.size() / 2, 2,
                 g.edges.data(), deflate);
      h5_dataset(topology, "triangle_edges", H5T_STD_I64LE, H5T_NATIVE_INT64, nt, 3,
                 g.tri_edges.data(), deflate);
    }
    H5Id steps_group = h5_group(file, "/steps");
  }
  file.close("cannot close the file");
}

// fields: called with each field's dataset writer in turn; it gathers the next field (rank 0
// holds one gathered field at a time: on a 4e6-unknown plate the fields are 0.8 GB a step).
void append_step_h5(const std::string &path, int k, const StepRecord &step,
                    const std::vector<double> &u, const std::vector<double> &edge_rotation,
                    const std::vector<NamedVector> &extra,
                    const std::function<void(const std::function<void(const Field &)> &)> &fields,
                    int deflate) {
  H5Id file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "cannot open the file");
  {
    const std::string name = "/steps/" + std::to_string(k);
    H5Id group = h5_group(file, name);
    for (const NamedVector &v : extra) {
      h5_dataset(group, v.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.vertex.size() / 3, 3,
                 v.vertex.data(), deflate);
      if (!v.edge.empty())
        h5_dataset(group, v.name + "_edge", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.edge.size(), 0,
                   v.edge.data(), deflate);
    }
    h5_dataset(group, "displacement", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, u.size() / 3, 3, u.data(),
               deflate);
    if (!edge_rotation.empty())
      h5_dataset(group, "edge_rotation", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, edge_rotation.size(), 0,
                 edge_rotation.data(), deflate);
    fields([&](const Field &f) {
      h5_dataset(group, f.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                 field_shape(f, f.values.size() / static_cast<std::size_t>(f.components())),
                 f.values.data(), deflate);
    });
    const std::int64_t its = step.newton_iterations, steps = k + 1;
    h5_attribute(group, "load_factor", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &step.load_factor);
    h5_attribute(group, "newton_iterations", H5T_STD_I64LE, H5T_NATIVE_INT64, &its);
    h5_attribute(group, "energy", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &step.energy);
    if (std::isfinite(step.increment))
      h5_attribute(group, "load_increment", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &step.increment);
    const std::pair<const char *, double> optional[] = {
        {"residual_norm", step.residual_norm},
        {"lowest_eigenvalue", step.lowest_eigenvalue},
        {"arc_length", step.arc_length},
        {"arc_length_next", step.arc_length_next},
        {"load_rate", step.load_rate}};
    for (const auto &o : optional)
      if (std::isfinite(o.second))
        h5_attribute(group, o.first, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &o.second);
    const std::int64_t neg = step.negative_eigenvalues;
    h5_attribute(group, "negative_eigenvalues", H5T_STD_I64LE, H5T_NATIVE_INT64, &neg);
    h5_attribute(file, "num_steps", H5T_STD_I64LE, H5T_NATIVE_INT64, &steps);
  }
  file.close("cannot close the file");
}

void append_modes_h5(const std::string &path, const std::vector<double> &load_factors,
                     const std::vector<std::vector<double>> &u,
                     const std::vector<std::vector<double>> &edge_rotation, int deflate) {
  H5Id file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "cannot open the file");
  {
    if (H5Lexists(file, "/modes", H5P_DEFAULT) <= 0) H5Id modes = h5_group(file, "/modes");
    for (std::size_t k = 0; k < u.size(); ++k) {
      const std::string name = "/modes/" + std::to_string(k);
      H5Id group = h5_group(file, name);
      h5_dataset(group, "displacement", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, u[k].size() / 3, 3,
                 u[k].data(), deflate);
      if (!edge_rotation[k].empty())
        h5_dataset(group, "edge_rotation", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                   edge_rotation[k].size(), 0, edge_rotation[k].data(), deflate);
      h5_attribute(group, "load_factor", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &load_factors[k]);
    }
    const std::int64_t n = static_cast<std::int64_t>(u.size());
    h5_attribute(file, "num_modes", H5T_STD_I64LE, H5T_NATIVE_INT64, &n);
  }
  file.close("cannot close the file");
}

namespace {

/// Copy the attributes of src onto dst, raw (each read and written in its own file type).
void copy_attributes(hid_t src, hid_t dst, const std::string &what) {
  H5O_info_t info;
  h5_check(H5Oget_info(src, &info), "cannot query " + what);
  for (hsize_t a = 0; a < info.num_attrs; ++a) {
    H5Id attr(H5Aopen_by_idx(src, ".", H5_INDEX_NAME, H5_ITER_INC, a, H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "cannot open an attribute of " + what);
    const ssize_t len = H5Aget_name(attr, 0, nullptr);
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(len, 0)), '\0');
    H5Aget_name(attr, name.size() + 1, name.data());
    H5Id type(H5Aget_type(attr), H5Tclose, "cannot query attribute " + name);
    H5Id space(H5Aget_space(attr), H5Sclose, "cannot query attribute " + name);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    std::vector<unsigned char> buf(H5Tget_size(type) *
                                   static_cast<std::size_t>(std::max<hssize_t>(n, 1)));
    h5_check(H5Aread(attr, type, buf.data()), "cannot read attribute " + name + " of " + what);
    H5Id copy(H5Acreate2(dst, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "cannot create attribute " + name + " of " + what);
    h5_check(H5Awrite(copy, type, buf.data()), "cannot write attribute " + name + " of " + what);
  }
}

/// Copy the dataset src as `name` under dst: the same type, shape and creation properties; a
/// chunked one chunk by chunk as stored (still compressed), a contiguous one whole.
void copy_dataset(hid_t src, hid_t dst, const std::string &name, hid_t lcpl,
                  const std::string &what) {
  H5Id type(H5Dget_type(src), H5Tclose, "cannot query " + what);
  H5Id space(H5Dget_space(src), H5Sclose, "cannot query " + what);
  H5Id dcpl(H5Dget_create_plist(src), H5Pclose, "cannot query " + what);
  H5Id set(H5Dcreate2(dst, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT), H5Dclose,
           "cannot create " + what);
  std::vector<unsigned char> buf;
  if (H5Pget_layout(dcpl) == H5D_CHUNKED) {
    hsize_t chunks = 0;
    h5_check(H5Dget_num_chunks(src, space, &chunks), "cannot count the chunks of " + what);
    std::vector<hsize_t> offset(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    for (hsize_t c = 0; c < chunks; ++c) {
      unsigned mask = 0;
      haddr_t addr = 0;
      hsize_t size = 0;
      h5_check(H5Dget_chunk_info(src, space, c, offset.data(), &mask, &addr, &size),
               "cannot query a chunk of " + what);
      buf.resize(static_cast<std::size_t>(size));
      std::uint32_t filters = 0;
      h5_check(H5Dread_chunk(src, H5P_DEFAULT, offset.data(), &filters, buf.data()),
               "cannot read a chunk of " + what);
      h5_check(H5Dwrite_chunk(set, H5P_DEFAULT, filters, offset.data(), buf.size(), buf.data()),
               "cannot write a chunk of " + what);
    }
  } else {
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n > 0) {
      buf.resize(H5Tget_size(type) * static_cast<std::size_t>(n));
      h5_check(H5Dread(src, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()),
               "cannot read " + what);
      h5_check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()),
               "cannot write " + what);
    }
  }
  copy_attributes(src, set, what);
}

/// Copy the group src (at path `what`) as `name` under dst, with its groups, datasets and
/// attributes.
void copy_group(hid_t src, hid_t dst, const std::string &name, hid_t lcpl,
                const std::string &what) {
  H5Id group(H5Gcreate2(dst, name.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
             "cannot create group " + what);
  H5G_info_t info;
  h5_check(H5Gget_info(src, &info), "cannot query group " + what);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len =
        H5Lget_name_by_idx(src, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    std::string child(static_cast<std::size_t>(std::max<ssize_t>(len, 0)), '\0');
    H5Lget_name_by_idx(src, ".", H5_INDEX_NAME, H5_ITER_INC, k, child.data(), child.size() + 1,
                       H5P_DEFAULT);
    const std::string path = what + "/" + child;
    H5Id object(H5Oopen(src, child.c_str(), H5P_DEFAULT), H5Oclose, "cannot open " + path);
    switch (H5Iget_type(object)) {
    case H5I_GROUP:
      copy_group(object, group, child, H5P_DEFAULT, path);
      break;
    case H5I_DATASET:
      copy_dataset(object, group, child, H5P_DEFAULT, path);
      break;
    default:
      throw H5Failure("cannot copy " + path + ": neither a group nor a dataset");
    }
  }
  copy_attributes(src, group, what);
}

} // namespace

// Not H5Ocopy: HDF5 1.10.8's H5Ocopy crashes (in H5T_close_real) when a write fails during the
// copy, e.g. on a disk that fills up; this copy's failures are ordinary HDF5 errors.
void copy_groups_h5(const std::string &from, const std::string &to,
                    const std::vector<std::string> &groups) {
  H5Id src(H5Fopen(from.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
           "cannot open '" + from + "'");
  H5Id dst(H5Fopen(to.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "cannot open the file");
  {
    H5Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "cannot create link properties");
    h5_check(H5Pset_create_intermediate_group(lcpl, 1), "cannot set link properties");
    for (const std::string &g : groups) {
      H5Id group(H5Gopen2(src, g.c_str(), H5P_DEFAULT), H5Gclose,
                 "cannot open " + g + " in '" + from + "'");
      copy_group(group, dst, g, lcpl, g);
    }
    for (const char *name : {"num_steps", "num_modes"}) {
      if (H5Aexists(src, name) <= 0) continue;
      std::int64_t value = 0;
      {
        H5Id attr(H5Aopen(src, name, H5P_DEFAULT), H5Aclose, std::string("cannot open ") + name);
        h5_check(H5Aread(attr, H5T_NATIVE_INT64, &value), std::string("cannot read ") + name);
      }
      h5_attribute(dst, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
    }
  }
  src.close("cannot close '" + from + "'");
  dst.close("cannot close the file");
}

std::string h5_append_shadowed(const std::string &path, ResultWriter::Shadow &shadow,
                               const std::vector<std::string> &groups, std::uint64_t bytes,
                               const std::function<void(const std::string &)> &write) {
  const std::string tmp = path + ".tmp";
  std::string err = h5_write_file(
      tmp,
      [&](const std::string &) {
        if (shadow.ready) {
          copy_groups_h5(path, tmp, shadow.pending);
          return std::string();
        }
        std::error_code ec;
        fs::copy_file(path, tmp, fs::copy_options::overwrite_existing, ec);
        return ec ? "cannot copy '" + path + "' to '" + tmp + "': " + ec.message() : std::string();
      },
      write);
  bool exchanged = false;
  if (err.empty()) err = exchange_files(tmp, path, exchanged);
  if (!err.empty()) {
    std::remove(tmp.c_str());
    shadow = ResultWriter::Shadow();
    return err;
  }
  shadow.ready = exchanged;
  shadow.pending = exchanged ? groups : std::vector<std::string>();
  shadow.pending_bytes = exchanged ? bytes : 0;
  return "";
}

} // namespace thinshell::io_detail
