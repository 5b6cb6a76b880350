// Mesh input through the gmsh C++ API: .msh (2 and 4, ASCII and binary) and .geo meshed here.
#include "thinshell/mesh/surface_mesh.hpp"

#include "msh_check.hpp"

#include "thinshell/case/case.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace thinshell {

namespace {

std::string fmt_g(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// gmsh is one global state: one session at a time.
std::mutex &gmsh_mutex() {
  static std::mutex m;
  return m;
}

// One gmsh session for the scope of a read; gmsh keeps global state.
class GmshSession {
public:
  GmshSession() {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 1);
    // gmsh's errors must not throw: a throw from inside its OpenMP meshing loops cannot be
    // caught and aborts the process. They are logged instead and checked after each call.
    gmsh::option::setNumber("General.AbortOnError", 0);
    gmsh::option::setNumber("General.NumThreads", 1);
    gmsh::logger::start();
  }
  // Throw (as a plain exception, turned into a MeshError by the caller) if gmsh logged an error.
  static void check() {
    std::vector<std::string> log;
    gmsh::logger::get(log);
    for (const auto &l : log)
      if (l.rfind("Error", 0) == 0) throw std::runtime_error(l);
  }
  ~GmshSession() {
    try {
      gmsh::logger::stop();
      gmsh::finalize();
    } catch (...) {
    }
  }
  // The errors gmsh logged, one line.
  static std::string errors() {
    std::vector<std::string> log;
    try {
      gmsh::logger::get(log);
    } catch (...) {
    }
    std::string s;
    for (const auto &l : log)
      if (l.rfind("Error", 0) == 0) s += (s.empty() ? "" : "; ") + l;
    if (s.empty()) {
      std::string last;
      try {
        gmsh::logger::getLastError(last);
      } catch (...) {
      }
      s = last;
    }
    return s.empty() ? "gmsh reported no details" : s;
  }
};

const char *dim_word(int dim) {
  return dim == 0 ? "point" : dim == 1 ? "curve" : "surface";
}

// Coordinates beyond this make the squared lengths of the checks and the model overflow.
constexpr double kMaxCoordinate = 1e150;
// A .geo meshed at -mesh_size h whose extent is more than this many h would not fit in memory
// (at least as many triangles, squared on a surface): gmsh would mesh until killed.
constexpr double kMaxExtentPerSize = 1e8;

std::string point_text(const double *x) {
  std::ostringstream s;
  s << "(" << x[0] << ", " << x[1] << ", " << x[2] << ")";
  return s.str();
}

// The element types gmsh knows, for the structure check of a .msh.
msh_check::ElementType element_type(int type) {
  try {
    std::string name;
    int dim, order, nodes, primary;
    std::vector<double> local;
    gmsh::model::mesh::getElementProperties(type, name, dim, order, nodes, local, primary);
    return {nodes, dim};
  } catch (...) {
    return {0, 0};
  }
}

// Before a .geo is meshed: a finite geometry within kMaxCoordinate, and at -mesh_size h an
// extent of at most kMaxExtentPerSize h. Returns the extent (0: no entities or an empty box).
double check_geometry(const std::string &path, double mesh_size) {
  double lo[3], hi[3];
  try {
    gmsh::model::getBoundingBox(-1, -1, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  } catch (...) {
    return 0; // no entities: "no triangles" below
  }
  double extent = 0;
  for (int d = 0; d < 3; ++d) {
    if (lo[d] > hi[d]) return 0; // an empty box
    if (!(std::fabs(lo[d]) <= kMaxCoordinate && std::fabs(hi[d]) <= kMaxCoordinate))
      throw MeshError("mesh file '" + path + "': the geometry spans " + point_text(lo) + " to " +
                      point_text(hi) + ", beyond +-" + fmt_g(kMaxCoordinate) +
                      " where squared lengths overflow; check the points' coordinates");
    extent = std::max(extent, hi[d] - lo[d]);
  }
  if (mesh_size > 0 && extent > kMaxExtentPerSize * mesh_size)
    throw MeshError("mesh file '" + path + "': -mesh_size " + fmt_g(mesh_size) + " is " +
                    fmt_g(mesh_size / extent) + " of the geometry's extent " + fmt_g(extent) +
                    ": gmsh would make more than " + fmt_g(kMaxExtentPerSize * kMaxExtentPerSize) +
                    " triangles; give a size above " + fmt_g(extent / kMaxExtentPerSize));
  return extent;
}

// gmsh's memory for a triangle while it meshes a surface (a .geo of the unit square at 5.8e5
// triangles: 466 MB peak, 800 bytes each): a bound from below of what the reading rank needs.
constexpr double kGmshBytesPerTriangle = 800;
// Meshes up to about this many triangles (at uniform size: an extent of 1e3 sizes) are not
// checked: the coarse trial mesh of the check would cost more than it saves.
constexpr double kCheckedExtentPerSize = 1e3;

// Before a .geo of the given extent (check_geometry) is meshed at the uniform size h: whether
// gmsh could make that mesh in memory_bytes. Its triangles, about area / (sqrt(3)/4 h^2), from
// the area of a coarse trial mesh (sizes of the extent / 40, removed after).
void check_mesh_memory(const std::string &path, double extent, double h, double memory_bytes) {
  if (!(h > 0 && memory_bytes > 0 && extent > kCheckedExtentPerSize * h)) return;
  gmsh::option::setNumber("Mesh.MeshSizeMax", extent / 40);
  gmsh::model::mesh::generate(2);
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> tags, nodes;
  gmsh::model::mesh::getElements(types, tags, nodes, 2, -1);
  std::vector<std::size_t> node_tags;
  std::vector<double> x, param;
  gmsh::model::mesh::getNodes(node_tags, x, param, -1, -1, true, false);
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < node_tags.size(); ++i) {
    if (node_tags[i] >= index.size()) index.resize(node_tags[i] + 1, 0);
    index[node_tags[i]] = i;
  }
  double area = 0;
  for (std::size_t t = 0; t < types.size(); ++t) {
    if (types[t] != 2) continue; // 3-node triangles
    for (std::size_t e = 0; e + 2 < nodes[t].size(); e += 3) {
      const double *a = &x[3 * index[nodes[t][e]]], *b = &x[3 * index[nodes[t][e + 1]]],
                   *c = &x[3 * index[nodes[t][e + 2]]];
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                           u[0] * v[1] - u[1] * v[0]};
      area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
  }
  gmsh::model::mesh::clear();
  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  const double triangles = area / (std::sqrt(3.0) / 4 * h * h);
  const double need = triangles * kGmshBytesPerTriangle;
  if (need <= memory_bytes) return;
  const double h_min = h * std::sqrt(need / memory_bytes);
  throw MeshError("mesh file '" + path + "': at -mesh_size " + fmt_g(h) + " its surface (area " +
                  fmt_g(area) + ") would have about " + fmt_g(triangles) +
                  " triangles; gmsh needs about " + fmt_g(need / 1e9) +
                  " GB to make them on the rank that reads the mesh, more than its " +
                  fmt_g(memory_bytes / 1e9) +
                  " GB (MemAvailable, or -memory_limit); give -mesh_size above " + fmt_g(h_min));
}

} // namespace

double geometry_extent(const std::string &path) {
  std::lock_guard<std::mutex> lock(gmsh_mutex());
  GmshSession session;
  double lo[3], hi[3];
  try {
    gmsh::open(path);
    gmsh::model::getBoundingBox(-1, -1, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  } catch (...) {
    return 0;
  }
  double extent = 0;
  for (int d = 0; d < 3; ++d)
    if (hi[d] >= lo[d] && std::isfinite(hi[d] - lo[d])) extent = std::max(extent, hi[d] - lo[d]);
  return extent;
}

SurfaceMesh read_mesh(const std::string &path, const MeshReadOptions &opts) {
  {
    std::ifstream f(path);
    if (!f.good()) throw MeshError("mesh file '" + path + "' does not exist or cannot be read");
  }
  const std::string ext = file_extension(path);
  if (ext != ".msh" && ext != ".geo")
    throw MeshError("mesh file '" + path + "': unknown format '" + ext +
                    "'; thinshell reads gmsh .msh (formats 2 and 4) and .geo files");
  if (ext == ".msh") {
    // gmsh silently accepts some files that are not meshes at all; check the header first.
    std::ifstream f(path, std::ios::binary);
    std::string first;
    std::getline(f, first);
    if (first.rfind("$MeshFormat", 0) != 0)
      throw MeshError("mesh file '" + path +
                      "' is not a gmsh mesh: it does not start with $MeshFormat");
  }

  std::lock_guard<std::mutex> lock(gmsh_mutex());
  GmshSession session;
  SurfaceMesh mesh;
  mesh.source = path;

  std::vector<int> types;
  std::vector<std::vector<std::size_t>> elem_tags, elem_nodes;
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, param;
  gmsh::vectorpair physicals;
  // gmsh trusts a .msh's counts (one off corrupts its heap): its structure first.
  const msh_check::MshFacts facts =
      ext == ".msh" ? msh_check::check_file(path, element_type) : msh_check::MshFacts();
  try {
    gmsh::open(path);
    GmshSession::check();
    if (ext == ".msh")
      for (int k = 0; k < opts.refine; ++k) {
        gmsh::model::mesh::refine();
        GmshSession::check();
      }
    if (ext == ".geo") {
      const SizeField *sf =
          opts.size_field && !opts.size_field->empty() ? opts.size_field : nullptr;
      const double extent = check_geometry(path, sf ? sf->min() : opts.mesh_size);
      if (opts.mesh_size > 0 || sf) {
        gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
        gmsh::option::setNumber("Mesh.MeshSizeMax", sf ? sf->max() : opts.mesh_size);
        gmsh::option::setNumber("Mesh.MeshSizeMin", 0);
      }
      if (!sf) check_mesh_memory(path, extent, opts.mesh_size, opts.memory_bytes);
      if (sf) {
        // The field alone: no size from the curves' lengths or curvature (gmsh's defaults).
        gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
        gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
        gmsh::model::mesh::setSizeCallback(
            [sf](int, int, double x, double y, double z) { return sf->at(x, y, z); });
      }
      gmsh::model::mesh::generate(2);
      if (sf) {
        gmsh::model::mesh::removeSizeCallback();
        gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
      }
      GmshSession::check();
    }
    gmsh::model::getPhysicalGroups(physicals);
    // With physical surfaces, they are the domain (as gmsh saves it); otherwise every surface.
    std::vector<int> surfaces;
    for (const auto &p : physicals)
      if (p.first == 2) {
        std::vector<int> ents;
        gmsh::model::getEntitiesForPhysicalGroup(2, p.second, ents);
        surfaces.insert(surfaces.end(), ents.begin(), ents.end());
      }
    std::sort(surfaces.begin(), surfaces.end());
    surfaces.erase(std::unique(surfaces.begin(), surfaces.end()), surfaces.end());
    if (surfaces.empty()) {
      gmsh::model::mesh::getElements(types, elem_tags, elem_nodes, 2, -1);
    } else {
      for (int s : surfaces) {
        std::vector<int> ty;
        std::vector<std::vector<std::size_t>> et, en;
        gmsh::model::mesh::getElements(ty, et, en, 2, s);
        for (std::size_t i = 0; i < ty.size(); ++i) {
          types.push_back(ty[i]);
          elem_tags.push_back(std::move(et[i]));
          elem_nodes.push_back(std::move(en[i]));
        }
      }
    }
    gmsh::model::mesh::getNodes(node_tags, coords, param, -1, -1, false, false);
  } catch (const MeshError &) {
    throw;
  } catch (...) {
    // gmsh says only "Error loading" for a .msh cut short; say what that usually means.
    throw MeshError("cannot read mesh '" + path + "': " + GmshSession::errors() +
                    (ext == ".msh" ? " (is the file truncated or corrupt?)" : ""));
  }

  // Surface elements must be 3-node triangles.
  std::vector<std::size_t> tri_nodes;
  std::map<std::string, std::vector<std::size_t>> others;
  for (std::size_t i = 0; i < types.size(); ++i) {
    if (types[i] == 2) {
      mesh.tri_tag.insert(mesh.tri_tag.end(), elem_tags[i].begin(), elem_tags[i].end());
      tri_nodes.insert(tri_nodes.end(), elem_nodes[i].begin(), elem_nodes[i].end());
    } else {
      std::string name;
      int edim, order, nn, np;
      std::vector<double> lc;
      gmsh::model::mesh::getElementProperties(types[i], name, edim, order, nn, lc, np);
      auto &v = others[name];
      v.insert(v.end(), elem_tags[i].begin(), elem_tags[i].end());
    }
  }
  // What the file holds beside the triangles of a family (gmsh's API reports a family by the
  // type of its first element).
  for (const auto &[type, tags] : facts.other_surface_elements) {
    std::string name;
    int edim, order, nn, np;
    std::vector<double> lc;
    gmsh::model::mesh::getElementProperties(type, name, edim, order, nn, lc, np);
    auto &v = others[name];
    v.insert(v.end(), tags.begin(), tags.end());
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  if (!others.empty()) {
    std::string msg = "mesh '" + path + "' has surface elements that are not 3-node triangles:";
    for (const auto &o : others) {
      msg += " " + std::to_string(o.second.size()) + " " + o.first + " (element tags ";
      for (std::size_t k = 0; k < o.second.size() && k < 5; ++k)
        msg += (k ? ", " : "") + std::to_string(o.second[k]);
      msg += o.second.size() > 5 ? ", ...)" : ")";
    }
    msg += "; thinshell needs first-order triangles: remove 'Recombine Surface' from the .geo "
           "(or set Mesh.RecombineAll = 0) and keep Mesh.ElementOrder = 1";
    throw MeshError(msg);
  }
  if (mesh.tri_tag.empty())
    throw MeshError("mesh '" + path +
                    "' has no triangles; thinshell needs a surface meshed with triangles "
                    "(for a .geo, define a Plane Surface or Surface to mesh in 2D)");

  // Vertices: the nodes triangles use, in increasing gmsh node tag order.
  std::unordered_map<std::size_t, std::size_t> coord_of;
  coord_of.reserve(node_tags.size());
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    coord_of[node_tags[i]] = i;
  std::vector<std::size_t> used(tri_nodes);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  {
    // Two triangles with one element tag: the output (in file order, by tag) and the
    // partition's bookkeeping need each tag once.
    std::vector<std::size_t> tags(mesh.tri_tag);
    std::sort(tags.begin(), tags.end());
    const auto dup = std::adjacent_find(tags.begin(), tags.end());
    if (dup != tags.end()) {
      const std::size_t first = *dup;
      const auto n = tags.size() -
                     static_cast<std::size_t>(std::unique(tags.begin(), tags.end()) - tags.begin());
      throw MeshError("mesh '" + path + "': " + std::to_string(n) +
                      " triangle element tag(s) used more than once, the first " +
                      std::to_string(first) +
                      "; every element needs a tag of its own (renumber the elements in gmsh)");
    }
  }
  std::unordered_map<std::size_t, int> vertex_of;
  vertex_of.reserve(used.size());
  mesh.node_tag = used;
  mesh.x.resize(used.size());
  for (std::size_t v = 0; v < used.size(); ++v) {
    auto it = coord_of.find(used[v]);
    if (it == coord_of.end())
      throw MeshError("mesh '" + path + "': triangles refer to node " + std::to_string(used[v]) +
                      ", which the file does not define");
    for (int d = 0; d < 3; ++d)
      mesh.x[v][d] = coords[3 * it->second + d];
    vertex_of[used[v]] = static_cast<int>(v);
  }
  {
    // Coordinates a triangle uses: finite, and small enough to square.
    std::vector<std::size_t> bad;
    for (std::size_t v = 0; v < used.size(); ++v)
      for (int d = 0; d < 3; ++d)
        if (!(std::fabs(mesh.x[v][d]) <= kMaxCoordinate)) {
          bad.push_back(v);
          break;
        }
    if (!bad.empty()) {
      std::string msg = "mesh '" + path + "': " + std::to_string(bad.size()) +
                        " node(s) with a coordinate that is not a finite number within +-" +
                        fmt_g(kMaxCoordinate) + ": gmsh node ";
      for (std::size_t k = 0; k < bad.size() && k < 3; ++k)
        msg += (k ? ", " : "") + std::to_string(mesh.node_tag[bad[k]]) + " at " +
               point_text(mesh.x[bad[k]].data());
      msg += bad.size() > 3 ? ", ..." : "";
      msg += "; every node a triangle uses needs finite coordinates";
      throw MeshError(msg);
    }
  }
  const std::size_t nt = mesh.tri_tag.size();
  mesh.tri.resize(nt);
  std::unordered_map<std::size_t, int> tri_of;
  tri_of.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k)
      mesh.tri[t][k] = vertex_of[tri_nodes[3 * t + k]];
    tri_of[mesh.tri_tag[t]] = static_cast<int>(t);
  }

  // Physical groups by name, restricted to the vertices triangles use.
  try {
    for (const auto &p : physicals) {
      const int dim = p.first, tag = p.second;
      if (dim > 2) continue;
      std::string name;
      gmsh::model::getPhysicalName(dim, tag, name);
      if (name.empty()) name = std::string(dim_word(dim)) + std::to_string(tag);
      MeshGroup &g = mesh.groups[name];
      if (!g.name.empty() && g.dim != dim)
        throw MeshError("mesh '" + path + "': the physical name '" + name +
                        "' is used for groups of different dimensions; give each a unique name");
      g.name = name;
      g.dim = dim;
      if (dim == 0) {
        // Curves and surfaces take their vertices from their elements below: gmsh's
        // getNodesForPhysicalGroup goes through a std::set of node pointers, seconds for 1e6
        // triangles.
        std::vector<std::size_t> nodes;
        std::vector<double> c;
        gmsh::model::mesh::getNodesForPhysicalGroup(dim, tag, nodes, c);
        for (auto n : nodes) {
          auto it = vertex_of.find(n);
          if (it != vertex_of.end()) g.vertices.push_back(it->second);
        }
      }
      std::vector<int> ents;
      gmsh::model::getEntitiesForPhysicalGroup(dim, tag, ents);
      for (int ent : ents) {
        if (dim == 0) continue;
        std::vector<int> ty;
        std::vector<std::vector<std::size_t>> et, en;
        gmsh::model::mesh::getElements(ty, et, en, dim, ent);
        for (std::size_t i = 0; i < ty.size(); ++i) {
          if (dim == 1 && ty[i] == 1) {
            for (std::size_t k = 0; k < et[i].size(); ++k) {
              auto a = vertex_of.find(en[i][2 * k]), b = vertex_of.find(en[i][2 * k + 1]);
              if (a != vertex_of.end()) g.vertices.push_back(a->second);
              if (b != vertex_of.end()) g.vertices.push_back(b->second);
              if (a != vertex_of.end() && b != vertex_of.end())
                g.edges.push_back({std::min(a->second, b->second), std::max(a->second, b->second)});
            }
          } else if (dim == 2 && ty[i] == 2) {
            for (auto etag : et[i]) {
              auto it = tri_of.find(etag);
              if (it == tri_of.end()) continue;
              g.triangles.push_back(it->second);
              const auto &t = mesh.tri[it->second];
              g.vertices.insert(g.vertices.end(), t.begin(), t.end());
            }
          }
        }
      }
      std::sort(g.vertices.begin(), g.vertices.end());
      g.vertices.erase(std::unique(g.vertices.begin(), g.vertices.end()), g.vertices.end());
      std::sort(g.edges.begin(), g.edges.end());
      g.edges.erase(std::unique(g.edges.begin(), g.edges.end()), g.edges.end());
      std::sort(g.triangles.begin(), g.triangles.end());
      g.triangles.erase(std::unique(g.triangles.begin(), g.triangles.end()), g.triangles.end());
    }
  } catch (const MeshError &) {
    throw;
  } catch (...) {
    throw MeshError("cannot read the physical groups of mesh '" + path +
                    "': " + GmshSession::errors());
  }
  return mesh;
}

} // namespace thinshell
