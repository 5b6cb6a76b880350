// The supports' boundary terms of the hinge model (docs/theory/supports.md): a clamped edge is a
// boundary hinge against a fixed ghost wing, the point reflection of the opposite vertex through
// the edge midpoint (the flat continuation of the rest triangle), weighted with that one
// triangle's area; a symmetry plane is half of the hinge across the plane, against the mirror
// image of the opposite vertex, which moves with it. The mid-edge models hold their clamped and
// symmetry edges in their own triangle terms (src/model/midedge_bending.cpp).
#include "terms.hpp"

#include <Eigen/Geometry>

namespace thinshell {

namespace {

using kernels::Mat12;
using kernels::Vec12;
using kernels::Vec9;

class BoundaryHinges : public Term {
public:
  BoundaryHinges(const Case &c, const LocalMesh &m, const MeshSupports &supports,
                 const SectionMap &sections)
      : mesh_(m), kind_(hinge_energy_kind(c.model.hinge_energy)) {
    // The rigidity of the one triangle of a boundary edge.
    auto rigidity = [&](int b) {
      const SectionData &d = sections.section(m.boundary[b].t);
      return kernels::plate_rigidity(d.E, d.nu, d.thickness);
    };
    for (const ClampedEdge &ce : supports.clamped()) {
      const double D = rigidity(ce.boundary);
      const auto &be = m.boundary[ce.boundary];
      const Eigen::Vector3d xc = vec(m.x[be.c]), xa = vec(m.x[be.a]), xb = vec(m.x[be.b]);
      const Eigen::Vector3d w = xa + xb - xc;
      Wing t{};
      t.v = {be.c, be.a, be.b};
      t.mirror = false;
      t.group = ce.group;
      t.wing = {w[0], w[1], w[2]};
      t.theta_rest = 0.0;
      t.kw = kernels::hinge_stiffness(D, (xb - xa).norm(), triangle_area(xc, xa, xb));
      wings_.push_back(t);
    }
    for (const SymmetryEdge &se : supports.symmetry()) {
      const double D = rigidity(se.boundary);
      const auto &be = m.boundary[se.boundary];
      const Eigen::Vector3d xc = vec(m.x[be.c]), xa = vec(m.x[be.a]), xb = vec(m.x[be.b]);
      Eigen::Vector3d w = xc;
      w[se.axis] = 2 * se.plane - xc[se.axis];
      Wing t{};
      t.v = {be.c, be.a, be.b};
      t.mirror = true;
      t.group = se.group;
      t.axis = se.axis;
      t.plane = se.plane;
      Vec12 X;
      X << xc, xa, xb, w;
      t.theta_rest = kernels::hinge_angle(X, nullptr, nullptr);
      // Half of the full hinge across the plane: the other half is the mirror model's.
      t.kw = 0.5 * kernels::hinge_stiffness(D, (xb - xa).norm(), 2 * triangle_area(xc, xa, xb));
      wings_.push_back(t);
    }
  }

  Part part() const override { return Part::Bending; }

  // x3 is derived from (x0, x1, x2), so the 12-dof hinge reduces to 9 dofs through
  // x = J y + const: g9 = J^T g12, H9 = J^T H12 J.
  void evaluate(const double *u, double, const Scatter &out, double &energy) const override {
    Vec12 g12;
    Mat12 H12;
    for (const auto &w : wings_) {
      Vec12 x;
      Eigen::Matrix<double, 12, 9> J;
      stencil(w, u, x, J);
      energy += kernels::hinge_bending(kind_, x, w.theta_rest, w.kw,
                                       out.wants_gradient() ? &g12 : nullptr,
                                       out.wants_hessian() ? &H12 : nullptr);
      Vec9 g9;
      Eigen::Matrix<double, 9, 9, Eigen::RowMajor> H9;
      if (out.wants_gradient()) g9 = J.transpose() * g12;
      if (out.wants_hessian()) H9 = J.transpose() * H12 * J;
      out.add(3, w.v.data(), g9.data(), H9.data());
    }
  }

  void for_each_stencil(const StencilVisitor &f) const override {
    for (const auto &w : wings_)
      f(3, w.v.data());
  }

  void support_point_forces(const double *u, double, std::vector<PointForce> &out) const override {
    for (const auto &w : wings_) {
      Vec12 x, g12;
      Eigen::Matrix<double, 12, 9> J;
      stencil(w, u, x, J);
      kernels::hinge_bending(kind_, x, w.theta_rest, w.kw, &g12, nullptr);
      const Eigen::Vector3d x3 = x.segment<3>(9), g3 = g12.segment<3>(9);
      if (!w.mirror) {
        out.push_back({w.group, x3, g3, Eigen::Vector3d::Zero()});
        continue;
      }
      // The mirror image's force is the mirror half's; the copy R g that the term folded into
      // x0 is taken back.
      Eigen::Vector3d rg = g3;
      rg[w.axis] = -rg[w.axis];
      out.push_back({w.group, x3, g3, Eigen::Vector3d::Zero()});
      out.push_back({w.group, x.head<3>(), -rg, Eigen::Vector3d::Zero()});
    }
  }

private:
  // (x0, x1, x2) = (c, a, b) of a boundary edge a -> b and the ghost wing x3: fixed at its rest
  // position (clamp) or the mirror of x0 (symmetry plane).
  struct Wing {
    std::array<int, 3> v;
    bool mirror;
    std::array<double, 3> wing; ///< clamp: the wing's position
    int axis;                   ///< mirror: the axis normal to the plane
    int group;                  ///< index into the support groups
    double plane;               ///< mirror: the plane's coordinate
    double theta_rest, kw;
  };

  void stencil(const Wing &w, const double *u, Vec12 &x, Eigen::Matrix<double, 12, 9> &J) const {
    const Vec9 y = current_stencil<3>(mesh_, w.v, u);
    x.head<9>() = y;
    J.setZero();
    J.topRows<9>().setIdentity();
    if (!w.mirror) {
      x.segment<3>(9) = vec(w.wing);
    } else {
      x.segment<3>(9) = y.head<3>();
      x[9 + w.axis] = 2 * w.plane - y[w.axis];
      J.block<3, 3>(9, 0).setIdentity();
      J(9 + w.axis, w.axis) = -1.0;
    }
  }

  const LocalMesh &mesh_;
  kernels::HingeEnergy kind_;
  std::vector<Wing> wings_;
};

} // namespace

std::unique_ptr<Term> make_boundary_hinges(const Case &c, const LocalMesh &mesh,
                                           const MeshSupports &supports,
                                           const SectionMap &sections) {
  return std::make_unique<BoundaryHinges>(c, mesh, supports, sections);
}

} // namespace thinshell
