// Every triangle's section (include/thinshell/model/sections.hpp).
#include "thinshell/model/sections.hpp"

#include "thinshell/kernels/membrane.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <climits>
#include <cmath>
#include <sstream>

namespace thinshell {

namespace {

kernels::PlyMaterial ply_material(const NamedMaterial &m) {
  if (!m.orthotropic) return kernels::PlyMaterial::isotropic(m.E, m.nu, m.alpha);
  kernels::PlyMaterial p;
  p.E1 = m.E1;
  p.E2 = m.E2;
  p.G12 = m.G12;
  p.nu12 = m.nu12;
  p.alpha1 = m.alpha1;
  p.alpha2 = m.alpha2;
  p.Xt = m.Xt;
  p.Xc = m.Xc;
  p.Yt = m.Yt;
  p.Yc = m.Yc;
  p.S = m.S;
  p.f12 = m.f12;
  return p;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A -section_GROUP as SectionData (its materials checked by read_case).
SectionData from_section(const Case &c, const Section &s) {
  SectionData d;
  d.group = s.group;
  d.orientation = s.orientation;
  d.dT0 = s.temperature_set ? s.temperature : c.load.temperature;
  d.dTg = s.gradient_set ? s.temperature_gradient : c.load.temperature_gradient;
  if (!s.laminate()) {
    const NamedMaterial &m = *c.sections.material(s.material);
    d.plies.push_back({ply_material(m), s.thickness, 0.0});
    d.isotropic = !m.orthotropic;
    d.E = m.E;
    d.nu = m.nu;
    d.alpha = m.alpha;
    d.thickness = s.thickness;
    d.summary = "thickness " + fmt(s.thickness) + ", material " + s.material;
  } else {
    for (std::size_t k = 0; k < s.plies.size(); ++k)
      d.plies.push_back({ply_material(*c.sections.material(s.plies[k])), s.ply_thickness[k],
                         s.ply_angle[k] * M_PI / 180.0});
    d.isotropic = false;
    d.thickness = s.thickness;
    d.summary = "laminate of " + std::to_string(s.plies.size()) + " plies";
  }
  d.stiffness = kernels::laminate_stiffness(d.plies);
  return d;
}

} // namespace

PetscErrorCode SectionMap::setup(const Case &c, const LocalMesh &m) {
  PetscFunctionBeginUser;
  sections_.clear();
  {
    SectionData d;
    d.E = c.material.E;
    d.nu = c.material.nu;
    d.thickness = c.material.thickness;
    d.alpha = c.material.alpha;
    d.dT0 = c.load.temperature;
    d.dTg = c.load.temperature_gradient;
    d.plies.push_back({kernels::PlyMaterial::isotropic(d.E, d.nu, d.alpha), d.thickness, 0.0});
    d.stiffness = kernels::laminate_stiffness(d.plies);
    d.summary = "-material_E, -material_nu, -material_thickness";
    sections_.push_back(d);
  }
  for (const Section &s : c.sections.sections) {
    const LocalGroup *g;
    const std::string what = "option -section_" + s.group + "_*";
    PetscCall(m.find_group(s.group, what.c_str(), &g));
    PetscCheck(g->dim == 2, m.comm, PETSC_ERR_USER_INPUT,
               "%s: group '%s' of mesh '%s' is a %s; a section belongs to a physical surface",
               what.c_str(), s.group.c_str(), m.source.c_str(), g->dim == 0 ? "point" : "curve");
    sections_.push_back(from_section(c, s));
  }
  // The section of each surface set: the one section among its groups (none: the default).
  set_section_.assign(m.surface_sets.size(), 0);
  std::vector<std::string> conflict(m.surface_sets.size());
  for (std::size_t k = 0; k < m.surface_sets.size(); ++k)
    for (const std::string &name : m.surface_sets[k])
      for (std::size_t s = 1; s < sections_.size(); ++s)
        if (sections_[s].group == name) {
          if (set_section_[k] != 0 && conflict[k].empty())
            conflict[k] = "'" + sections_[set_section_[k]].group + "' and '" + name + "'";
          else
            set_section_[k] = static_cast<int>(s);
        }
  tri_section_.assign(m.tri.size(), 0);
  long long bad_tag = -1; // the smallest tag of a triangle with two sections
  std::size_t bad_set = 0;
  for (std::size_t t = 0; t < m.tri.size(); ++t) {
    const int set = m.tri_surface.empty() ? 0 : m.tri_surface[t];
    tri_section_[t] = m.tri_surface.empty() ? 0 : set_section_[set];
    if (!m.tri_surface.empty() && !conflict[set].empty() &&
        (bad_tag < 0 || static_cast<long long>(m.tri_tag[t]) < bad_tag)) {
      bad_tag = static_cast<long long>(m.tri_tag[t]);
      bad_set = set;
    }
  }
  long long any = bad_tag < 0 ? LLONG_MAX : bad_tag;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_LONG_LONG, MPI_MIN, m.comm));
  if (any != LLONG_MAX) {
    // The set of the smallest tag over all ranks: every rank names the same groups.
    int owner = bad_tag == any ? m.rank : m.size, first;
    PetscCallMPI(MPI_Allreduce(&owner, &first, 1, MPI_INT, MPI_MIN, m.comm));
    int set = static_cast<int>(bad_set);
    PetscCallMPI(MPI_Bcast(&set, 1, MPI_INT, first, m.comm));
    SETERRQ(m.comm, PETSC_ERR_USER_INPUT,
            "triangle %lld (gmsh element tag) belongs to the groups %s, each with its own "
            "section (-section_*): a triangle has one section; put it in one of them",
            any, conflict[set].c_str());
  }
  // Counts, areas, the material angle of every triangle.
  tri_angle_.assign(m.tri.size(), 0.0);
  std::vector<double> area(sections_.size(), 0.0), count(sections_.size(), 0.0);
  long long parallel_tag = -1;
  int parallel_section = 0;
  for (std::size_t t = 0; t < m.tri.size(); ++t) {
    kernels::Vec9 X;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        X[3 * k + d] = m.x[m.tri[t][k]][d];
    const kernels::MembraneRest r = kernels::membrane_rest(X);
    const int s = tri_section_[t];
    area[s] += r.area;
    count[s] += 1;
    if (sections_[s].isotropic) continue;
    // The orientation projected onto the triangle; its angle from the rest frame's t1.
    const Eigen::Vector3d o(sections_[s].orientation[0], sections_[s].orientation[1],
                            sections_[s].orientation[2]);
    const Eigen::Vector3d n = r.frame.col(0).cross(r.frame.col(1));
    const Eigen::Vector3d op = o - o.dot(n) * n;
    if (op.norm() < 1e-2 * o.norm()) {
      if (parallel_tag < 0 || static_cast<long long>(m.tri_tag[t]) < parallel_tag) {
        parallel_tag = static_cast<long long>(m.tri_tag[t]);
        parallel_section = s;
      }
      continue;
    }
    tri_angle_[t] = std::atan2(op.dot(r.frame.col(1)), op.dot(r.frame.col(0)));
  }
  {
    long long any_parallel = parallel_tag < 0 ? LLONG_MAX : parallel_tag;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &any_parallel, 1, MPI_LONG_LONG, MPI_MIN, m.comm));
    if (any_parallel != LLONG_MAX) {
      int s = parallel_tag == any_parallel ? parallel_section : -1;
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &s, 1, MPI_INT, MPI_MAX, m.comm));
      const Vec3 &o = sections_[s].orientation;
      const std::string dir = fmt(o[0]) + ", " + fmt(o[1]) + ", " + fmt(o[2]);
      SETERRQ(m.comm, PETSC_ERR_USER_INPUT,
              "option -section_%s_orientation: the direction (%s) is (within 0.6 degrees) normal "
              "to triangle %lld (gmsh element tag), where it gives the material axes no "
              "direction; choose a direction in the sheet's plane",
              sections_[s].group.c_str(), dir.c_str(), any_parallel);
    }
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, area.data(), static_cast<int>(area.size()), MPI_DOUBLE,
                             MPI_SUM, m.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, count.data(), static_cast<int>(count.size()), MPI_DOUBLE,
                             MPI_SUM, m.comm));
  plain_ = true;
  for (std::size_t s = 0; s < sections_.size(); ++s) {
    SectionData &d = sections_[s];
    d.area = area[s];
    d.triangles = static_cast<long long>(count[s]);
    if (d.triangles == 0) continue;
    plain_ = plain_ && d.isotropic && !d.thermal();
    // A temperature needs every material's thermal expansion.
    if (!d.thermal()) continue;
    if (s == 0) {
      PetscCheck(c.material.alpha_set, m.comm, PETSC_ERR_USER_INPUT,
                 "the case has a temperature change (-load_temperature, "
                 "-load_temperature_gradient) on the %lld triangle(s) of the default material, "
                 "whose thermal expansion -material_alpha is not given",
                 d.triangles);
      continue;
    }
    const Section &sec = c.sections.sections[s - 1];
    for (const std::string &name :
         sec.laminate() ? sec.plies : std::vector<std::string>{sec.material})
      PetscCheck(c.sections.material(name)->alpha_set, m.comm, PETSC_ERR_USER_INPUT,
                 "section '%s' has a temperature change, but its material '%s' has no thermal "
                 "expansion (-material_%s_%s)",
                 d.group.c_str(), name.c_str(), name.c_str(),
                 c.sections.material(name)->orthotropic ? "alpha1 and _alpha2" : "alpha");
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

kernels::SectionStiffness SectionMap::rest_frame(int t) const {
  const SectionData &d = section(t);
  kernels::SectionStiffness s =
      d.isotropic ? d.stiffness : kernels::rotate_section(d.stiffness, tri_angle_[t]);
  return s;
}

int SectionMap::max_plies() const {
  std::size_t n = 0;
  for (const auto &d : sections_)
    if (d.triangles > 0) n = std::max(n, d.plies.size());
  return static_cast<int>(n);
}

bool SectionMap::any_laminate() const {
  for (const auto &d : sections_)
    if (d.triangles > 0 && (!d.isotropic || d.plies.size() > 1)) return true;
  return false;
}

} // namespace thinshell
