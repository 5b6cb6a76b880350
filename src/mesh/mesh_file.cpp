// The thinshell mesh file (mesh_file.hpp): writing a checked mesh, reading it by slices.
#include "mesh_file.hpp"

#include "../io/io_detail.hpp"
#include "mesh_package.hpp"

#include <hdf5.h>

#include <algorithm>
#include <map>

namespace thinshell::mesh_file {

namespace {

using io_detail::h5_check;
using io_detail::H5Failure;
using io_detail::H5Id;
using io_detail::H5Quiet;

template <class T> hid_t h5_type();
template <> hid_t h5_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <> hid_t h5_type<int>() {
  return H5T_NATIVE_INT;
}
template <> hid_t h5_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <> hid_t h5_type<std::uint64_t>() {
  return H5T_NATIVE_UINT64;
}
template <> hid_t h5_type<char>() {
  return H5T_NATIVE_CHAR;
}

template <class T> void put(hid_t file, const char *name, const T *data, std::size_t n) {
  const hsize_t dims[1] = {n};
  H5Id space(H5Screate_simple(1, dims, nullptr), H5Sclose, "cannot create a dataspace");
  H5Id set(H5Dcreate2(file, name, h5_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Dclose, std::string("cannot create dataset ") + name);
  if (n)
    h5_check(H5Dwrite(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
             std::string("cannot write dataset ") + name);
}
template <class T> void put(hid_t file, const char *name, const std::vector<T> &v) {
  put(file, name, v.data(), v.size());
}

} // namespace

bool is_mesh_file(const std::string &path) {
  return path.size() > 3 && path.compare(path.size() - 3, 3, ".h5") == 0;
}

std::vector<std::vector<std::string>> surface_sets(const SurfaceMesh &mesh,
                                                   std::vector<int> &tri_set) {
  std::vector<std::vector<std::string>> of(mesh.num_triangles()), sets;
  for (const auto &kv : mesh.groups)
    if (kv.second.dim == 2)
      for (int t : kv.second.triangles)
        of[t].push_back(kv.first); // groups are visited in name order: each set sorted
  std::map<std::vector<std::string>, int> index;
  tri_set.resize(mesh.num_triangles());
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    auto it = index.find(of[t]);
    if (it == index.end()) {
      it = index.emplace(of[t], static_cast<int>(sets.size())).first;
      sets.push_back(of[t]);
    }
    tri_set[t] = it->second;
  }
  return sets;
}

void dual_graph(const SurfaceMesh &mesh, const Topology &topo, std::vector<std::int64_t> &ptr,
                std::vector<int> &adj) {
  const int nt = mesh.num_triangles();
  ptr.assign(nt + 1, 0);
  adj.clear();
  adj.reserve(3 * static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int e = topo.tri_edges[t][k];
      const auto &et = topo.edge_tris[e];
      if (et[1] == Topology::kJunction) {
        for (int s : topo.junctions[topo.junction_of[e]].tris)
          if (s != t) adj.push_back(s);
        continue;
      }
      const int s = et[0] == t ? et[1] : et[0];
      if (s >= 0) adj.push_back(s);
    }
    ptr[t + 1] = static_cast<std::int64_t>(adj.size());
  }
}

void write(const std::string &path, const SurfaceMesh &mesh, const Topology &topo) {
  H5Quiet quiet;
  try {
    H5Id file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              "cannot create the file");
    const std::string format(kFormat);
    put(file, "format", format.data(), format.size());
    put(file, "source", mesh.source.data(), mesh.source.size());
    const std::vector<std::int64_t> info{mesh.num_vertices(),
                                         mesh.num_triangles(),
                                         topo.num_edges(),
                                         static_cast<std::int64_t>(topo.hinges.size()),
                                         static_cast<std::int64_t>(topo.boundary.size()),
                                         static_cast<std::int64_t>(topo.junctions.size()),
                                         topo.num_components,
                                         mesh.reoriented};
    put(file, "info", info);
    put(file, "x", mesh.x.empty() ? nullptr : mesh.x[0].data(), 3 * mesh.x.size());
    put(file, "node_tag", mesh.node_tag);
    put(file, "tri", mesh.tri.empty() ? nullptr : mesh.tri[0].data(), 3 * mesh.tri.size());
    put(file, "tri_tag", mesh.tri_tag);
    std::vector<int> tri_set;
    const auto sets = surface_sets(mesh, tri_set);
    put(file, "tri_set", tri_set);
    std::vector<std::int64_t> ptr;
    std::vector<int> adj;
    dual_graph(mesh, topo, ptr, adj);
    put(file, "adj_ptr", ptr);
    put(file, "adj", adj);
    // Groups of each vertex, groups numbered in name order.
    std::vector<std::vector<int>> of(mesh.num_vertices());
    int gi = 0;
    for (const auto &kv : mesh.groups) {
      for (int v : kv.second.vertices)
        of[v].push_back(gi);
      ++gi;
    }
    std::vector<std::int64_t> vptr{0};
    std::vector<int> vgroup;
    for (const auto &g : of) {
      vgroup.insert(vgroup.end(), g.begin(), g.end());
      vptr.push_back(static_cast<std::int64_t>(vgroup.size()));
    }
    put(file, "vgroup_ptr", vptr);
    put(file, "vgroup", vgroup);
    mesh_package::Packer pk;
    pk.put(std::vector<std::uint64_t>{sets.size()});
    for (const auto &s : sets) {
      pk.put(std::vector<std::uint64_t>{s.size()});
      for (const auto &n : s)
        pk.put(n);
    }
    pk.put(std::vector<std::uint64_t>{mesh.groups.size()});
    for (const auto &kv : mesh.groups) {
      pk.put(kv.first);
      pk.put(std::vector<std::int64_t>{kv.second.dim,
                                       static_cast<std::int64_t>(kv.second.vertices.size())});
      pk.put(kv.second.edges);
    }
    put(file, "tables", pk.buf);
    file.close("cannot close the file");
  } catch (const H5Failure &e) {
    throw MeshError("cannot write the mesh file '" + path + "': " + e.what());
  }
}

Reader::Reader(const std::string &path) : path_(path) {
  H5Quiet quiet;
  const std::string what = "mesh file '" + path + "'";
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw MeshError("cannot read the " + what +
                    ": it does not exist or is not an HDF5 file (a thinshell mesh file is "
                    "written by -mesh_convert)");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw MeshError("cannot open the " + what + ": " + io_detail::h5_error_text());
  std::vector<char> format;
  try {
    format = range<char>("format", 0, -1);
  } catch (const MeshError &) {
    format.clear();
  }
  if (std::string(format.begin(), format.end()) != kFormat)
    throw MeshError("the " + what + " is not a thinshell mesh file of format '" +
                    std::string(kFormat) + "' (found '" +
                    std::string(format.begin(), format.end()) +
                    "'); write one with -mesh_convert from the .msh or .geo");
  const auto source = range<char>("source", 0, -1);
  header_.source.assign(source.begin(), source.end());
  const auto info = range<std::int64_t>("info", 0, -1);
  if (info.size() != 8)
    throw MeshError("the " + what + " is damaged: its info has " + std::to_string(info.size()) +
                    " values, not 8");
  Info &i = header_.info;
  i.vertices = info[0];
  i.triangles = info[1];
  i.edges = info[2];
  i.hinges = info[3];
  i.boundary = info[4];
  i.junctions = info[5];
  i.components = info[6];
  i.reoriented = info[7];
  mesh_package::Packer pk;
  pk.buf = range<char>("tables", 0, -1);
  try {
    read_tables(pk);
  } catch (const std::exception &) { // out_of_range, or a damaged count
    throw MeshError("the " + what + " is damaged: its tables end too soon");
  }
}

void Reader::read_tables(mesh_package::Packer &pk) {
  std::vector<std::uint64_t> n;
  pk.get(n);
  header_.sets.assign(n.at(0), {});
  for (auto &s : header_.sets) {
    pk.get(n);
    s.resize(n.at(0));
    for (auto &name : s)
      pk.get(name);
  }
  pk.get(n);
  header_.groups.resize(n.at(0));
  for (auto &g : header_.groups) {
    std::vector<std::int64_t> d;
    pk.get(g.name);
    pk.get(d);
    g.dim = static_cast<int>(d.at(0));
    g.vertices = d.at(1);
    pk.get(g.edges);
  }
}

Reader::~Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

template <class T>
std::vector<T> Reader::range(const char *name, std::int64_t begin, std::int64_t end) {
  H5Quiet quiet;
  const std::string what = std::string("dataset '") + name + "' of the mesh file '" + path_ + "'";
  const hid_t set = H5Dopen2(file_, name, H5P_DEFAULT);
  if (set < 0) throw MeshError("cannot read " + what + ": it is missing");
  H5Id set_id(set, H5Dclose, "");
  H5Id space(H5Dget_space(set), H5Sclose, "");
  hsize_t dims[1] = {0};
  if (H5Sget_simple_extent_ndims(space) != 1 || H5Sget_simple_extent_dims(space, dims, nullptr) < 0)
    throw MeshError("cannot read " + what + ": it is not one-dimensional");
  if (end < 0) end = static_cast<std::int64_t>(dims[0]);
  if (begin < 0 || end < begin || static_cast<hsize_t>(end) > dims[0])
    throw MeshError("the " + what + " is damaged: it has " + std::to_string(dims[0]) +
                    " values, values up to " + std::to_string(end) + " are needed");
  std::vector<T> out(static_cast<std::size_t>(end - begin));
  if (out.empty()) return out;
  const hsize_t start[1] = {static_cast<hsize_t>(begin)}, count[1] = {out.size()};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  H5Id mem(H5Screate_simple(1, count, nullptr), H5Sclose, "");
  if (H5Dread(set, h5_type<T>(), mem, space, H5P_DEFAULT, out.data()) < 0)
    throw MeshError("cannot read " + what + ": " + io_detail::h5_error_text());
  return out;
}

template std::vector<char> Reader::range(const char *, std::int64_t, std::int64_t);
template std::vector<int> Reader::range(const char *, std::int64_t, std::int64_t);
template std::vector<double> Reader::range(const char *, std::int64_t, std::int64_t);
template std::vector<std::int64_t> Reader::range(const char *, std::int64_t, std::int64_t);
template std::vector<std::uint64_t> Reader::range(const char *, std::int64_t, std::int64_t);

} // namespace thinshell::mesh_file
