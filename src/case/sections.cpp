// Named materials and the sections of physical surface groups (include/thinshell/case/case.hpp):
// found among the options given (-material_NAME_KEY, -section_GROUP_KEY; a YAML case writes them
// as material: {NAME: {KEY: ..}} and section: {GROUP: {KEY: ..}}), each read and checked where it
// is read. Whether a group exists, and what its triangles' orientation makes of a section, the
// model checks on the mesh (src/model/sections.cpp).
#include "options.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

namespace thinshell {

namespace {

// The options given and not yet read whose names start with prefix: name (without the '-') ->
// the remainder after the prefix.
PetscErrorCode unread_options(const char *prefix, std::vector<std::string> &rest) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  rest.clear();
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  const std::size_t len = std::strlen(prefix);
  for (PetscInt i = 0; i < n; ++i) {
    const char *nm = names[i][0] == '-' ? names[i] + 1 : names[i];
    if (std::strncmp(nm, prefix, len) == 0) rest.push_back(nm + len);
  }
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  std::sort(rest.begin(), rest.end());
  rest.erase(std::unique(rest.begin(), rest.end()), rest.end());
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Split "NAME_KEY" at the longest known key it ends with ("" when none).
bool split_key(const std::string &s, const std::vector<std::string> &keys, std::string &name,
               std::string &key) {
  for (const std::string &k : keys) {
    if (s.size() > k.size() + 1 && s.compare(s.size() - k.size(), k.size(), k) == 0 &&
        s[s.size() - k.size() - 1] == '_') {
      name = s.substr(0, s.size() - k.size() - 1);
      key = k;
      return true;
    }
  }
  return false;
}

template <std::size_t N> std::vector<std::string> key_list(const char *const (&keys)[N]) {
  std::vector<std::string> out(keys, keys + N);
  std::stable_sort(out.begin(), out.end(),
                   [](const std::string &a, const std::string &b) { return a.size() > b.size(); });
  return out;
}

// A list of numbers (comma-separated), each checked.
PetscErrorCode read_numbers(OptionReader &o, const std::string &name, const char *help,
                            std::vector<double> &out, bool positive) {
  std::vector<std::string> items;
  PetscFunctionBeginUser;
  PetscCall(o.list(name.c_str(), help, items));
  out.clear();
  for (const auto &it : items) {
    double v;
    PetscCheck(parse_double(it, v), o.comm(), PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a number (expected comma-separated numbers)", name.c_str(),
               it.c_str());
    PetscCheck(!positive || v > 0, o.comm(), PETSC_ERR_USER_INPUT,
               "option %s: each value must be positive, got %s", name.c_str(), fmt(v).c_str());
    out.push_back(v);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::string join(const std::vector<std::string> &v) {
  std::string s;
  for (const auto &x : v)
    s += (s.empty() ? "" : ", ") + x;
  return s;
}

} // namespace

PetscErrorCode NamedMaterial::read(OptionReader &o, const std::vector<std::string> &keys) {
  PetscFunctionBeginUser;
  const std::string p = "-material_" + name + "_";
  std::set<std::string> given(keys.begin(), keys.end());
  bool iso = false;
  for (const char *k : kIsotropicKeys)
    iso = iso || given.count(k);
  orthotropic = false;
  for (const char *k : kOrthotropicKeys)
    orthotropic = orthotropic || given.count(k);
  PetscCheck(!(iso && orthotropic), o.comm(), PETSC_ERR_USER_INPUT,
             "material '%s' mixes isotropic keys (E, nu, alpha) with orthotropic ones (E1, E2, "
             "G12, nu12, alpha1, alpha2, Xt, Xc, Yt, Yc, S, f12): give one kind",
             name.c_str());
  auto opt = [&](const char *key) { return p + key; };
  auto need = [&](const char *key) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCheck(given.count(key), o.comm(), PETSC_ERR_USER_INPUT,
               "option %s is missing: an %s material needs %s", opt(key).c_str(),
               orthotropic ? "orthotropic" : "isotropic",
               orthotropic ? "E1, E2, G12 and nu12" : "E and nu");
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  if (!orthotropic) {
    PetscCall(need("E"));
    PetscCall(need("nu"));
    PetscCall(o.real(opt("E").c_str(), "Young's modulus", E,
                     RealCheck::positive("Young's modulus must be positive")));
    PetscCall(o.real(
        opt("nu").c_str(), "Poisson ratio", nu,
        {[](double v) { return v > -1 && v < 0.5; }, "the Poisson ratio must lie in (-1, 0.5)"}));
    PetscBool set = PETSC_FALSE;
    PetscCall(o.real(opt("alpha").c_str(), "thermal expansion", alpha, RealCheck::any(), &set));
    alpha_set = set;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  for (const char *k : {"E1", "E2", "G12", "nu12"})
    PetscCall(need(k));
  PetscCall(o.real(opt("E1").c_str(), "modulus along the fibres", E1,
                   RealCheck::positive("the modulus must be positive")));
  PetscCall(o.real(opt("E2").c_str(), "modulus across the fibres", E2,
                   RealCheck::positive("the modulus must be positive")));
  PetscCall(o.real(opt("G12").c_str(), "in-plane shear modulus", G12,
                   RealCheck::positive("the shear modulus must be positive")));
  PetscCall(o.real(opt("nu12").c_str(), "major Poisson ratio", nu12));
  PetscCheck(nu12 * nu12 * E2 / E1 < 1, o.comm(), PETSC_ERR_USER_INPUT,
             "option %s: nu12 = %s makes the ply's stiffness indefinite (nu12^2 E2/E1 must be "
             "below 1)",
             opt("nu12").c_str(), fmt(nu12).c_str());
  PetscBool a1 = PETSC_FALSE, a2 = PETSC_FALSE;
  PetscCall(o.real(opt("alpha1").c_str(), "thermal expansion along the fibres", alpha1,
                   RealCheck::any(), &a1));
  PetscCall(o.real(opt("alpha2").c_str(), "thermal expansion across the fibres", alpha2,
                   RealCheck::any(), &a2));
  PetscCheck(a1 == a2, o.comm(), PETSC_ERR_USER_INPUT,
             "material '%s': give both alpha1 and alpha2 (the thermal expansion along and across "
             "the fibres), or neither",
             name.c_str());
  alpha_set = a1;
  int nstr = 0;
  for (const char *k : {"Xt", "Xc", "Yt", "Yc", "S"})
    nstr += given.count(k) ? 1 : 0;
  PetscCheck(nstr == 0 || nstr == 5, o.comm(), PETSC_ERR_USER_INPUT,
             "material '%s': the failure index needs all five strengths Xt, Xc, Yt, Yc and S "
             "(positive; compressive strengths as magnitudes), %d given",
             name.c_str(), nstr);
  strengths = nstr == 5;
  double *str[] = {&Xt, &Xc, &Yt, &Yc, &S};
  const char *names[] = {"Xt", "Xc", "Yt", "Yc", "S"};
  for (int k = 0; k < 5 && strengths; ++k)
    PetscCall(o.real(opt(names[k]).c_str(), "strength", *str[k],
                     RealCheck::positive("a strength must be positive (compression as its "
                                         "magnitude)")));
  if (given.count("f12")) {
    PetscCheck(strengths, o.comm(), PETSC_ERR_USER_INPUT,
               "option %s: the Tsai-Wu interaction needs the strengths Xt, Xc, Yt, Yc and S",
               opt("f12").c_str());
    PetscCall(o.real(opt("f12").c_str(), "normalized Tsai-Wu interaction", f12,
                     {[](double v) { return v > -1 && v < 1; },
                      "the normalized interaction must lie in (-1, 1) (-0.5 is usual)"}));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Section::read(OptionReader &o, const std::vector<std::string> &keys) {
  PetscFunctionBeginUser;
  const std::string p = "-section_" + group + "_";
  std::set<std::string> given(keys.begin(), keys.end());
  auto opt = [&](const char *key) { return p + key; };
  const bool homogeneous = given.count("thickness") || given.count("material");
  const bool layup =
      given.count("plies") || given.count("ply_thickness") || given.count("ply_angle");
  PetscCheck(!(homogeneous && layup), o.comm(), PETSC_ERR_USER_INPUT,
             "section '%s' has both thickness/material and plies: a section is either a "
             "homogeneous layer (thickness, material) or a laminate (plies, ply_thickness, "
             "ply_angle)",
             group.c_str());
  PetscBool set = PETSC_FALSE;
  PetscCall(o.vec3(opt("orientation").c_str(), "the material's x1 direction", orientation, &set));
  orientation_set = set;
  PetscCheck(std::hypot(orientation[0], std::hypot(orientation[1], orientation[2])) > 0, o.comm(),
             PETSC_ERR_USER_INPUT, "option %s: the orientation is a direction, it cannot be zero",
             opt("orientation").c_str());
  PetscCall(o.real(opt("temperature").c_str(), "temperature change of the section", temperature,
                   RealCheck::any(), &set));
  temperature_set = set;
  PetscCall(o.real(opt("temperature_gradient").c_str(),
                   "temperature change of the section's top minus its bottom", temperature_gradient,
                   RealCheck::any(), &set));
  gradient_set = set;
  if (!layup) {
    PetscCheck(given.count("thickness") && given.count("material"), o.comm(), PETSC_ERR_USER_INPUT,
               "section '%s' needs %s (a homogeneous section: thickness and material; a "
               "laminate: plies and ply_thickness)",
               group.c_str(),
               given.count("thickness") ? opt("material").c_str() : opt("thickness").c_str());
    PetscCall(o.real(opt("thickness").c_str(), "thickness", thickness,
                     RealCheck::positive("the thickness must be positive")));
    PetscCall(o.string(opt("material").c_str(), "material (a -material_NAME)", "", material));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(o.list(opt("plies").c_str(), "ply materials, bottom to top", plies));
  PetscCheck(!plies.empty(), o.comm(), PETSC_ERR_USER_INPUT,
             "option %s is missing: a laminate lists its plies' materials bottom to top",
             opt("plies").c_str());
  PetscCall(read_numbers(o, opt("ply_thickness"), "ply thicknesses (one, or one per ply)",
                         ply_thickness, true));
  PetscCheck(ply_thickness.size() == 1 || ply_thickness.size() == plies.size(), o.comm(),
             PETSC_ERR_USER_INPUT,
             "option %s: %d value(s) for %d plies (give one thickness for all or one per ply)",
             opt("ply_thickness").c_str(), static_cast<int>(ply_thickness.size()),
             static_cast<int>(plies.size()));
  if (ply_thickness.size() == 1) ply_thickness.assign(plies.size(), ply_thickness[0]);
  PetscCall(read_numbers(o, opt("ply_angle"),
                         "ply angles in degrees (one per ply; 0: along the "
                         "orientation)",
                         ply_angle, false));
  PetscCheck(ply_angle.empty() || ply_angle.size() == plies.size(), o.comm(), PETSC_ERR_USER_INPUT,
             "option %s: %d value(s) for %d plies (one angle per ply)", opt("ply_angle").c_str(),
             static_cast<int>(ply_angle.size()), static_cast<int>(plies.size()));
  if (ply_angle.empty()) ply_angle.assign(plies.size(), 0.0);
  thickness = 0;
  for (double t : ply_thickness)
    thickness += t;
  PetscFunctionReturn(PETSC_SUCCESS);
}

const NamedMaterial *Sections::material(const std::string &name) const {
  for (const auto &m : materials)
    if (m.name == name) return &m;
  return nullptr;
}

PetscErrorCode Sections::read(OptionReader &o) {
  std::vector<std::string> rest;
  PetscFunctionBeginUser;
  materials.clear();
  sections.clear();
  // Materials: -material_NAME_KEY (the default material's -material_E has no NAME).
  std::vector<std::string> mkeys = key_list(NamedMaterial::kIsotropicKeys);
  for (const auto &k : key_list(NamedMaterial::kOrthotropicKeys))
    mkeys.push_back(k);
  std::stable_sort(mkeys.begin(), mkeys.end(),
                   [](const std::string &a, const std::string &b) { return a.size() > b.size(); });
  PetscCall(unread_options("material_", rest));
  std::map<std::string, std::vector<std::string>> by_material;
  for (const auto &r : rest) {
    std::string name, key;
    if (split_key(r, mkeys, name, key)) by_material[name].push_back(key);
  }
  for (const auto &kv : by_material) {
    NamedMaterial m;
    m.name = kv.first;
    PetscCall(m.read(o, kv.second));
    materials.push_back(m);
  }
  // Sections: -section_GROUP_KEY.
  PetscCall(unread_options("section_", rest));
  std::map<std::string, std::vector<std::string>> by_group;
  for (const auto &r : rest) {
    std::string group, key;
    if (split_key(r, key_list(Section::kKeys), group, key)) by_group[group].push_back(key);
  }
  std::vector<std::string> names;
  for (const auto &m : materials)
    names.push_back(m.name);
  const std::string known =
      names.empty() ? std::string("none: define one with -material_NAME_E and -material_NAME_nu")
                    : join(names);
  for (const auto &kv : by_group) {
    Section s;
    s.group = kv.first;
    PetscCall(s.read(o, kv.second));
    const std::vector<std::string> used =
        s.laminate() ? s.plies : std::vector<std::string>{s.material};
    for (const auto &mname : used)
      PetscCheck(material(mname), o.comm(), PETSC_ERR_USER_INPUT,
                 "option -section_%s_%s: unknown material '%s'; the materials are: %s",
                 s.group.c_str(), s.laminate() ? "plies" : "material", mname.c_str(),
                 known.c_str());
    sections.push_back(s);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
