// The hinge bending model (-model_bending hinge): discrete-shell bending, one term per interior
// edge, psi(theta - theta_rest) with the stiffness k w = D/6 3 |e|^2 / A_e
// (kernels/hinge_energy.hpp; docs/theory/hinge_energies.md). Its supports are boundary hinges
// (src/model/boundary_hinges.cpp); its moments come from the averaged mid-edge second
// fundamental form of its hinge angles (the mid-edge triangles, used for that alone). Fast, but
// its effective Poisson ratio is -1/3 whatever nu, and it is biased on structured meshes and by
// slivers: its advice rules below say where.
#include "terms.hpp"

#include "thinshell/kernels/hinge_energy.hpp"
#include "thinshell/model/bending.hpp"

#include <Eigen/Geometry>

namespace thinshell {

kernels::HingeEnergy hinge_energy_kind(HingeEnergyKind k) {
  return k == HingeEnergyKind::Shells     ? kernels::HingeEnergy::Shells
         : k == HingeEnergyKind::Willmore ? kernels::HingeEnergy::Willmore
                                          : kernels::HingeEnergy::Cloth;
}

namespace {

using kernels::Mat12;
using kernels::Vec12;

class HingeBending : public BendingTerm {
public:
  // A hinge across two sections takes the area-weighted mean of their rigidities: its energy
  // stands for the bending of a third of each triangle (docs/theory/laminates.md, Sections).
  HingeBending(const BendingSetup &s, std::unique_ptr<BendingTerm> curvature)
      : mesh_(s.mesh), kind_(hinge_energy_kind(s.c.model.hinge_energy)),
        curvature_(std::move(curvature)) {
    auto rigidity = [&](int set) {
      const SectionData &d =
          s.sections.sections()[s.mesh.hinge_surface.empty() ? 0 : s.sections.of_set(set)];
      return kernels::plate_rigidity(d.E, d.nu, d.thickness);
    };
    hinges_.reserve(s.mesh.hinge.size());
    for (std::size_t i = 0; i < s.mesh.hinge.size(); ++i) {
      const auto &h = s.mesh.hinge[i];
      const Vec12 X = rest_stencil<4>(s.mesh, h);
      const Eigen::Vector3d x0 = X.segment<3>(0), x1 = X.segment<3>(3), x2 = X.segment<3>(6),
                            x3 = X.segment<3>(9);
      const double a0 = triangle_area(x0, x1, x2), a1 = triangle_area(x3, x2, x1);
      const double area = a0 + a1;
      const std::array<int, 2> sets =
          s.mesh.hinge_surface.empty() ? std::array<int, 2>{0, 0} : s.mesh.hinge_surface[i];
      const int s0 = s.mesh.hinge_surface.empty() ? 0 : s.sections.of_set(sets[0]);
      const int s1 = s.mesh.hinge_surface.empty() ? 0 : s.sections.of_set(sets[1]);
      const double D =
          s0 == s1 ? rigidity(sets[0]) : (rigidity(sets[0]) * a0 + rigidity(sets[1]) * a1) / area;
      hinges_.push_back({h, kernels::hinge_angle(X, nullptr, nullptr),
                         kernels::hinge_stiffness(D, (x2 - x1).norm(), area)});
    }
  }

  void evaluate(const double *u, double, const Scatter &out, double &energy) const override {
    Vec12 g12;
    Mat12 H12;
    Eigen::Matrix<double, 12, 12, Eigen::RowMajor> H12r;
    for (const auto &h : hinges_) {
      const Vec12 x = current_stencil<4>(mesh_, h.v, u);
      energy += kernels::hinge_bending(kind_, x, h.theta_rest, h.kw,
                                       out.wants_gradient() ? &g12 : nullptr,
                                       out.wants_hessian() ? &H12 : nullptr);
      if (out.wants_hessian()) H12r = H12;
      out.add(4, h.v.data(), g12.data(), H12r.data());
    }
  }

  void for_each_stencil(const StencilVisitor &f) const override {
    for (const auto &h : hinges_)
      f(4, h.v.data());
  }

  void stencil_triangles(std::vector<std::array<int, 3>> &out) const override {
    for (const auto &h : hinges_) {
      out.push_back({h.v[0], h.v[1], h.v[2]});
      out.push_back({h.v[3], h.v[2], h.v[1]});
    }
  }

  void curvature_change(const double *u, std::vector<Eigen::Matrix2d> &db) const override {
    curvature_->curvature_change(u, db);
  }

private:
  struct Hinge {
    std::array<int, 4> v;
    double theta_rest, kw;
  };
  const LocalMesh &mesh_;
  kernels::HingeEnergy kind_;
  std::vector<Hinge> hinges_;
  std::unique_ptr<BendingTerm> curvature_; ///< the mid-edge triangles, for the moments only
};

PetscErrorCode make_hinge(const BendingSetup &s, BendingTerms &out) {
  std::unique_ptr<BendingTerm> curvature;
  PetscFunctionBeginUser;
  // The hinge model knows one rigidity per hinge: no anisotropy, no coupling, no thermal
  // curvature, no rigid joint.
  for (const SectionData &d : s.sections.sections()) {
    if (d.triangles == 0) continue;
    PetscCheck(d.isotropic, s.mesh.comm, PETSC_ERR_USER_INPUT,
               "section '%s' (%s) is anisotropic or laminated, and the hinge model has no "
               "anisotropic form: use -model_bending morley",
               d.group.c_str(), d.summary.c_str());
    PetscCheck(d.dTg == 0, s.mesh.comm, PETSC_ERR_USER_INPUT,
               "the %s has a temperature gradient through the thickness (its thermal "
               "curvature), which the hinge model has no form for: use -model_bending morley",
               d.group.empty() ? std::string("default section").c_str()
                               : ("section '" + d.group + "'").c_str());
  }
  PetscCheck(s.mesh.global_junctions == 0, s.mesh.comm, PETSC_ERR_USER_INPUT,
             "mesh '%s' has %lld junction edge(s) (edges of three or more triangles), which the "
             "hinge model cannot join rigidly: use -model_bending morley",
             s.mesh.source.c_str(), static_cast<long long>(s.mesh.global_junctions));
  PetscCall(make_midedge(s, false, &curvature));
  auto hinge = std::make_unique<HingeBending>(s, std::move(curvature));
  out.curvature = hinge.get();
  out.terms.push_back(std::move(hinge));
  out.terms.push_back(make_boundary_hinges(s.c, s.mesh, s.supports, s.sections));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Where the hinge model's answer is off: its effective Poisson ratio of -1/3, and its weights
// 3|e|^2/A_e, which model a Kirchhoff plate only on near-equilateral meshes.
void advise_hinge(const Case &c, const SceneGeometry &g, std::vector<Finding> &out) {
  using namespace advice;
  const double t = g.t_min > 0 ? g.t_min : c.material.thickness, nu = c.material.nu;
  const std::string morley = "use -model_bending morley (the material's nu on any mesh, about 2.5 "
                             "times the hinge model's cost)";
  const std::string hinge_nu =
      format_text("the hinge model's bending has an effective Poisson ratio of -1/3 whatever "
                  "-material_nu (%g; docs/theory/hinge_energies.md, Effective Poisson ratio)",
                  nu);
  // Curved shells: a shell's membrane-bending coupling carries nu. The hinge model put the
  // Scordelis-Lo roof (nu = 0) 10 % too stiff and the pinched hemisphere 46 % at every mesh
  // size (docs/VERIFICATION.md section 2).
  if (g.curved(t))
    out.push_back({"hinge_nu_curved",
                   format_text("the shell is curved (radius of curvature about %.3g, span^2/(R t) "
                               "= %.3g), so its answer depends on nu, but %s: it put the "
                               "Scordelis-Lo roof 10 %% too stiff and the pinched hemisphere at "
                               "half its displacement",
                               g.radius, g.shallow_parameter(t), hinge_nu.c_str()),
                   morley});
  // Free edges: the free-edge conditions (M_n = 0, V_n = 0) carry nu through the twisting
  // moment; measured with the hinge model: the cantilever strip 1-2 %, the slit annular
  // plate 3 % off.
  if (g.free_length > kFreeFraction * g.boundary_length)
    out.push_back({"hinge_nu_free_edge",
                   format_text("%.3g of the boundary's length %.3g is free (no support holds its "
                               "normal displacement), and the moments at a free edge depend on "
                               "nu, but %s",
                               g.free_length, g.boundary_length, hinge_nu.c_str()),
                   morley});
  // A curved simply supported edge: M_n = D (w_nn + nu w_tt) = 0 with w_tt != 0 along it. A
  // simply supported disk deflects (5 + nu)/(1 + nu) q a^4/(64 D): with nu = -1/3 instead of
  // 0.3, 1.72 times as much (measured with the hinge model: +71 %).
  if (g.pinned_turning > kCurvedEdgeTurning)
    out.push_back(
        {"hinge_nu_curved_support",
         format_text("a simply supported (pinned) edge is curved (it turns by %.3g rad "
                     "along the surface), where the edge condition M_n = 0 depends on "
                     "nu, but %s: a simply supported disk then deflects %.2f times as "
                     "much as with nu = %g",
                     g.pinned_turning, hinge_nu.c_str(), 7.0 * (1.0 + nu) / (5.0 + nu), nu),
         morley});
  // A flat plate loaded in its plane: its buckling and stress-stiffened bending involve the
  // twist term of the bending energy, which carries nu.
  if (g.flat) {
    const std::string what = in_plane_loads(c, g);
    if (!what.empty())
      out.push_back({"hinge_nu_inplane",
                     format_text("the plate is loaded in its plane (%s), so its buckling and "
                                 "stress-stiffened bending involve the twist term of the bending "
                                 "energy, which carries nu, but %s",
                                 what.c_str(), hinge_nu.c_str()),
                     morley});
  }
  // Right-triangle meshes: the hinge weights 3|e|^2/A_e model a Kirchhoff plate only on
  // near-equilateral meshes; on the structured squares of docs/VERIFICATION.md (all three
  // diagonal patterns) the hinge model stays 6-57 % off at every refinement. Unstructured
  // gmsh meshes have at most 0.2 % right-angled triangles, structured ones 100 %.
  if (g.triangles > 0 && g.right > kRightFraction * g.triangles)
    out.push_back({"structured_mesh",
                   format_text("%.0f %% of the triangles are right-angled (a structured mesh), "
                               "where the hinge model's bending is anisotropic and too stiff: 6 "
                               "to 57 %% off on structured squares, at any refinement",
                               100.0 * g.right / g.triangles),
                   "use -model_bending morley (right on any mesh), or with the hinge model an "
                   "unstructured, near-equilateral mesh (gmsh's Frontal-Delaunay, no "
                   "Transfinite)"});
  if (g.slivers > 0) out.push_back(sliver_finding(g, "hinge"));
}

} // namespace

BendingModelInfo hinge_bending_model() {
  // The hinge model's stencils are its hinges; it takes the flaps for its curvature field.
  return {"hinge",
          "discrete shells: one term per interior edge (fast; effective nu = -1/3 whatever "
          "-material_nu, biased on structured meshes: for plates whose answer does not depend on "
          "nu, on near-equilateral meshes)",
          true,
          false,
          2.0, // on unstructured meshes (docs/VERIFICATION.md)
          make_hinge,
          advise_hinge};
}

} // namespace thinshell
