// The sections of a case on one rank's mesh: every triangle's section (the default -material_*
// or the -section_GROUP of its physical surface), its stiffness by classical lamination theory
// (kernels/laminate.hpp), its temperature, and the angle of its material axes in the triangle.
// The terms read a triangle's section from here; a hinge across two sections takes the
// area-weighted mean of their bending stiffness (docs/theory/laminates.md, Sections).
#pragma once

#include "thinshell/case/case.hpp"
#include "thinshell/kernels/laminate.hpp"
#include "thinshell/mesh/local_mesh.hpp"

#include <string>
#include <vector>

namespace thinshell {

/// One section as the terms use it.
struct SectionData {
  std::string group;   ///< its physical surface ("" for the default section)
  std::string summary; ///< what it is, for messages ("-material_E ...", "laminate of 3 plies")
  /// One isotropic homogeneous layer (E, nu, thickness): the isotropic kernels take it.
  bool isotropic = true;
  double E = 1, nu = 0.3, thickness = 0.01, alpha = 0;
  std::vector<kernels::Ply> plies;     ///< bottom to top (one for a homogeneous section)
  kernels::SectionStiffness stiffness; ///< in the section's material frame
  Vec3 orientation{1, 0, 0};           ///< the material x1 direction (before projection)
  double dT0 = 0, dTg = 0;             ///< temperature change (uniform, top minus bottom) at 1
  bool thermal() const { return dT0 != 0 || dTg != 0; }
  /// A bending stiffness the isotropic kernels cannot take (anisotropic D, or coupling B).
  bool coupled() const { return stiffness.coupled(); }
  long long triangles = 0; ///< over all ranks
  double area = 0;         ///< rest area over all ranks
};

class SectionMap {
public:
  /// Assign every local triangle its section; each section's stiffness, temperature and the
  /// material angle of its triangles. User errors (one line, every rank): a section on a group
  /// the mesh lacks or that is no surface, a triangle in two sections, a material without the
  /// thermal expansion its section's temperature needs, an orientation parallel to a triangle's
  /// normal. Collective.
  PetscErrorCode setup(const Case &c, const LocalMesh &mesh);
  const std::vector<SectionData> &sections() const { return sections_; }
  int of_triangle(int t) const { return tri_section_.empty() ? 0 : tri_section_[t]; }
  const SectionData &section(int t) const { return sections_[of_triangle(t)]; }
  /// The section of local triangle t seen in its rest frame (membrane_rest's), with the thermal
  /// resultants at load factor 1.
  kernels::SectionStiffness rest_frame(int t) const;
  /// True when every triangle's section is one isotropic layer without a temperature: the
  /// isotropic kernels, as without sections.
  bool plain() const { return plain_; }
  /// Whether any section has plies of several layers or is anisotropic or thermal.
  bool any_laminate() const;
  /// The angle of local triangle t's material x1 axis from its rest frame's t1 (about n).
  double angle(int t) const { return tri_angle_.empty() ? 0.0 : tri_angle_[t]; }
  /// Whether any section with triangles has a temperature change (its thermal prestress grows
  /// with the load factor).
  bool thermal() const {
    for (const auto &d : sections_)
      if (d.triangles > 0 && d.thermal()) return true;
    return false;
  }
  /// The most plies of any section with triangles.
  int max_plies() const;
  /// The section set of a surface-group set (LocalMesh::surface_sets index).
  int of_set(int s) const { return set_section_[s]; }

private:
  std::vector<SectionData> sections_; ///< [0]: the default section
  std::vector<int> tri_section_;      ///< per local triangle
  std::vector<double> tri_angle_;     ///< per local triangle: the section's x1 from the rest t1
  std::vector<int> set_section_;      ///< per surface set
  bool plain_ = true;
};

} // namespace thinshell
