// The text formats of the writer's output (src/io/output.cpp): summary.json and solution.xdmf,
// and the dataset shape of a field (which solution.h5 and the XDMF share).
#include "text_formats.hpp"

#include "io_detail.hpp"
#include "thinshell/io/json.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace thinshell::io_detail {

/// The shape of a field's dataset: n, n x 3 or n x 3 x 3 (n items).
std::vector<hsize_t> field_shape(const Field &f, hsize_t n) {
  if (f.type == FieldType::Scalar) return {n};
  if (f.type == FieldType::Vector) return {n, 3};
  return {n, 3, 3};
}

namespace {

std::string json_number(double v) {
  return json::number(v);
}
std::string json_string(const std::string &s) {
  return json::string(s);
}
std::string json_vec3(const Vec3 &v) {
  return json::vec3(v);
}
std::string json_bool(bool b) {
  return json::boolean(b);
}

} // namespace

std::string summary_json(const SummaryInfo &info, const std::vector<StepRecord> &steps,
                         int steps_written) {
  std::string j = "{\n";
  j += "  \"case\": " + json_string(info.case_name) + ",\n";
  j += "  \"ranks\": " + std::to_string(info.ranks) + ",\n";
  j += "  \"mesh\": {\"vertices\": " + std::to_string(info.vertices) +
       ", \"triangles\": " + std::to_string(info.triangles) +
       ", \"hinges\": " + std::to_string(info.hinges) +
       ", \"unknowns\": " + std::to_string(info.unknowns) + "},\n";
  j += "  \"steps\": [";
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const StepRecord &r = steps[s];
    j += s ? ",\n    {" : "\n    {";
    j += "\"load_factor\": " + json_number(r.load_factor) +
         ", \"converged\": " + json_bool(r.converged) +
         ", \"newton_iterations\": " + std::to_string(r.newton_iterations) +
         ", \"energy\": " + json_number(r.energy) +
         ", \"residual_norm\": " + json_number(r.residual_norm) +
         ",\n     \"negative_eigenvalues\": " +
         (r.negative_eigenvalues >= 0 ? std::to_string(r.negative_eigenvalues) : "null") +
         ", \"lowest_eigenvalue\": " + json_number(r.lowest_eigenvalue);
    if (std::isfinite(r.arc_length)) j += ", \"arc_length\": " + json_number(r.arc_length);
    for (const auto &m : r.json)
      j += ", " + json_string(m.first) + ": " + m.second;
    j += ",\n     \"probes\": {";
    for (std::size_t p = 0; p < r.probes.size(); ++p) {
      const ProbeResult &q = r.probes[p];
      j += p ? ",\n       " : "\n       ";
      j += json_string(q.name) + ": {\"point\": " + json_vec3(q.point) +
           ", \"displacement\": " + json_vec3(q.displacement) +
           ", \"distance\": " + json_number(q.distance);
      for (const auto &c : q.cells) {
        std::array<double, 9> m{};
        const bool tensor = c.second.size() == 9;
        if (tensor) std::copy(c.second.begin(), c.second.end(), m.begin());
        j +=
            ", " + json_string(c.first) + ": " + (tensor ? json::mat3(m) : json::numbers(c.second));
      }
      j += "}";
    }
    j += r.probes.empty() ? "}}" : "\n     }}";
  }
  j += steps.empty() ? "],\n" : "\n  ],\n";
  j += "  \"converged\": " + json_bool(info.converged) + ",\n";
  j += "  \"message\": " + json_string(info.message) + ",\n";
  j += "  \"interrupted\": " + json_bool(info.interrupted) + ",\n";
  j += "  \"restarted_from\": " + json_string(info.restarted_from) + ",\n";
  j += "  \"timing\": {\"setup_s\": " + json_number(info.timing.setup_s) +
       ", \"assembly_s\": " + json_number(info.timing.assembly_s) +
       ", \"solve_s\": " + json_number(info.timing.solve_s) +
       ", \"total_s\": " + json_number(info.timing.total_s) + "},\n";
  for (const auto &sec : info.sections)
    j += "  " + json_string(sec.first) + ": " + sec.second + ",\n";
  j += "  \"extra\": {";
  for (std::size_t e = 0; e < info.extra.size(); ++e)
    j += (e ? ", " : "") + json_string(info.extra[e].first) + ": " +
         json_number(info.extra[e].second);
  j += "},\n";
  j += "  \"solution\": {\"h5\": " + json_string(kH5Name) +
       ", \"xdmf\": " + json_string(kXdmfName) +
       ", \"steps_written\": " + std::to_string(steps_written) + "}\n";
  return j + "}\n";
}

namespace {

std::string xdmf_item(const std::string &dims, bool integer, const std::string &h5_path) {
  return std::string("<DataItem Dimensions=\"") + dims + "\" NumberType=\"" +
         (integer ? "Int" : "Float") + "\" Precision=\"8\" Format=\"HDF\">" + kH5Name + ":" +
         h5_path + "</DataItem>";
}

/// One Uniform grid: the rest mesh, with the displacement and the fields of step k when k >= 0
/// and the buckling modes mode_1 ... mode_<modes> (node vectors) when there are any.
std::string xdmf_grid(PetscInt nv, PetscInt nt, int k, double load_factor, int modes,
                      const std::vector<Field> &fields, const char *indent) {
  const std::string in = indent;
  const std::string nv3 = std::to_string(nv) + " 3", nt3 = std::to_string(nt) + " 3";
  std::string g = in + "<Grid Name=\"" + (k >= 0 ? "step_" + std::to_string(k) : "mesh") +
                  "\" GridType=\"Uniform\">\n";
  if (k >= 0) g += in + "  <Time Value=\"" + json_number(load_factor) + "\"/>\n";
  g += in + "  <Topology TopologyType=\"Triangle\" NumberOfElements=\"" + std::to_string(nt) +
       "\" NodesPerElement=\"3\">\n";
  g += in + "    " + xdmf_item(nt3, true, "/topology/triangles") + "\n";
  g += in + "  </Topology>\n";
  g += in + "  <Geometry GeometryType=\"XYZ\">\n";
  g += in + "    " + xdmf_item(nv3, false, "/geometry/coordinates") + "\n";
  g += in + "  </Geometry>\n";
  if (k >= 0) {
    g += in + "  <Attribute Name=\"displacement\" AttributeType=\"Vector\" Center=\"Node\">\n";
    g +=
        in + "    " + xdmf_item(nv3, false, "/steps/" + std::to_string(k) + "/displacement") + "\n";
    g += in + "  </Attribute>\n";
  }
  for (const Field &f : fields) {
    const PetscInt n = f.center == FieldCenter::Cell ? nt : nv;
    std::string dims;
    for (hsize_t d : field_shape(f, static_cast<hsize_t>(n)))
      dims += (dims.empty() ? "" : " ") + std::to_string(d);
    g += in + "  <Attribute Name=\"" + f.name + "\" AttributeType=\"" + to_string(f.type) +
         "\" Center=\"" + to_string(f.center) + "\">\n";
    g += in + "    " + xdmf_item(dims, false, "/steps/" + std::to_string(k) + "/" + f.name) + "\n";
    g += in + "  </Attribute>\n";
  }
  for (int m = 0; m < modes; ++m) {
    g += in + "  <Attribute Name=\"mode_" + std::to_string(m + 1) +
         "\" AttributeType=\"Vector\" Center=\"Node\">\n";
    g +=
        in + "    " + xdmf_item(nv3, false, "/modes/" + std::to_string(m) + "/displacement") + "\n";
    g += in + "  </Attribute>\n";
  }
  return g + in + "</Grid>\n";
}

} // namespace

std::string xdmf_text(PetscInt nv, PetscInt nt, const std::vector<double> &load_factors,
                      const std::vector<std::vector<Field>> &fields, int modes) {
  std::string x = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
                  "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
                  "  <Domain>\n";
  if (load_factors.empty()) {
    x += xdmf_grid(nv, nt, -1, 0, modes, {}, "    ");
  } else {
    // Time is the load factor while it increases from step to step; along a path that turns
    // (arc-length past a limit point) ParaView would sort and merge equal times, so there the
    // steps are numbered 1, 2, ... instead (the load factor is in solution.h5 and summary.json).
    bool increasing = true;
    for (std::size_t k = 1; k < load_factors.size(); ++k)
      increasing = increasing && load_factors[k] > load_factors[k - 1];
    x += "    <Grid Name=\"thinshell\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < load_factors.size(); ++k)
      x += xdmf_grid(nv, nt, static_cast<int>(k),
                     increasing ? load_factors[k] : static_cast<double>(k + 1), modes,
                     k < fields.size() ? fields[k] : std::vector<Field>(), "      ");
    x += "    </Grid>\n";
  }
  return x + "  </Domain>\n</Xdmf>\n";
}

} // namespace thinshell::io_detail
