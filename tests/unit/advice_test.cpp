// Model advice, the decisions: advise_scene and advise_solution on measured numbers, each check
// just below and just above its threshold, and a clean scene that gives nothing.
#include "thinshell/analysis/advice.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace thinshell {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

// A unit square plate meshed near-equilateral, clamped (no free edge), t = 0.01.
SceneGeometry clean_plate() {
  SceneGeometry g;
  g.span = 1;
  g.area = 1;
  g.mean_edge = g.mean_boundary_edge = 0.05;
  g.triangles = 1000;
  g.hinges = 1450;
  g.point_sym = 1000;
  g.mirror_only = 20;
  g.worst_aspect = 2.0;
  g.boundary_length = 4;
  g.free_vertex_dofs = 1200;
  return g;
}

// A shell of radius 25 and span 25, t = 0.25, boundary edges of 0.5: curved, layer resolved.
SceneGeometry clean_shell(Case &c) {
  SceneGeometry g = clean_plate();
  g.span = 25;
  g.radius = 25;
  g.flat = false;
  g.mean_boundary_edge = 0.5;
  c.material.thickness = 0.25;
  return g;
}

Case with_model(const std::string &m) {
  Case c;
  c.model.bending = m;
  return c;
}

std::vector<std::string> codes(const std::vector<Finding> &f) {
  std::vector<std::string> out;
  for (const auto &x : f) {
    EXPECT_FALSE(x.message.empty()) << x.code;
    EXPECT_FALSE(x.remedy.empty()) << x.code;
    out.push_back(x.code);
  }
  return out;
}

TEST(Advice, DefaultModelIsMorley) {
  EXPECT_EQ(Case().model.bending, "morley");
}

TEST(Advice, CleanScenesGiveNothing) {
  for (const char *m : {"morley", "hinge", "midedge"}) {
    EXPECT_THAT(codes(advise_scene(with_model(m), clean_plate())), IsEmpty());
    SolutionMeasures s{0.5e-3, 0.01}; // w = t/20
    Case c = with_model(m);
    c.model.linear = true;
    EXPECT_THAT(codes(advise_solution(c, s)), IsEmpty());
  }
  Case c = with_model("morley");
  EXPECT_THAT(codes(advise_scene(c, clean_shell(c))), IsEmpty());
}

TEST(Advice, HingeOnACurvedShell) {
  Case c = with_model("hinge");
  SceneGeometry g = clean_shell(c);
  EXPECT_THAT(codes(advise_scene(c, g)), ElementsAre("hinge_nu_curved"));
  // Curved means span^2 / (R t) above 1: a nearly flat plate (R = 2 span^2/t) is not.
  c.material.thickness = 0.01;
  g.span = 1;
  g.radius = 2.0 / c.material.thickness;
  g.mean_boundary_edge = 0.05;
  EXPECT_THAT(codes(advise_scene(c, g)), IsEmpty());
  g.radius = 0.9 / c.material.thickness;
  EXPECT_THAT(codes(advise_scene(c, g)), ElementsAre("hinge_nu_curved"));
  EXPECT_THAT(codes(advise_scene(with_model("morley"), g)), IsEmpty());
}

TEST(Advice, HingeWithFreeEdges) {
  Case c = with_model("hinge");
  SceneGeometry g = clean_plate();
  g.free_length = 0.5 * advice::kFreeFraction * g.boundary_length;
  EXPECT_THAT(codes(advise_scene(c, g)), IsEmpty());
  g.free_length = 3;
  EXPECT_THAT(codes(advise_scene(c, g)), ElementsAre("hinge_nu_free_edge"));
  EXPECT_THAT(codes(advise_scene(with_model("midedge"), g)), IsEmpty());
}

TEST(Advice, HingeWithACurvedPinnedEdge) {
  Case c = with_model("hinge");
  SceneGeometry g = clean_plate();
  g.pinned_turning = 0.9 * advice::kCurvedEdgeTurning;
  EXPECT_THAT(codes(advise_scene(c, g)), IsEmpty());
  g.pinned_turning = 2 * M_PI;
  const auto f = advise_scene(c, g);
  EXPECT_THAT(codes(f), ElementsAre("hinge_nu_curved_support"));
  // 7 (1 + nu) / (5 + nu) at nu = 0.3: the disk's deflection with nu = -1/3 over nu = 0.3.
  EXPECT_THAT(f[0].message, ::testing::HasSubstr("deflects 1.72 times"));
}

TEST(Advice, HingeOnAPlateLoadedInItsPlane) {
  Case c = with_model("hinge");
  SceneGeometry g = clean_plate();
  c.load.pressure = 1;
  c.load.force.push_back({"center", {0, 0, 1}});
  EXPECT_THAT(codes(advise_scene(c, g)), IsEmpty());
  c.load.force.push_back({"right", {1e-4, 0, 1}}); // in-plane part 1e-4 of it: not counted
  EXPECT_THAT(codes(advise_scene(c, g)), IsEmpty());
  c.load.force.push_back({"edge", {1, 0, 0}});
  EXPECT_THAT(codes(advise_scene(c, g)), ElementsAre("hinge_nu_inplane"));
  // Not on a curved shell: there the curvature finding says it.
  g.flat = false;
  EXPECT_THAT(codes(advise_scene(c, g)), IsEmpty());
  // A prescribed in-plane displacement on another plate, normal x.
  Case d = with_model("hinge");
  g.flat = true;
  g.normal = {1, 0, 0};
  d.bc.displace.push_back({"top", {0, 0, -0.01}});
  d.load.traction = {1, 0, 0};
  EXPECT_THAT(codes(advise_scene(d, g)), ElementsAre("hinge_nu_inplane"));
}

TEST(Advice, StructuredMeshes) {
  SceneGeometry g = clean_plate();
  g.right = static_cast<long long>(advice::kRightFraction * g.triangles); // not above
  EXPECT_THAT(codes(advise_scene(with_model("hinge"), g)), IsEmpty());
  g.right = g.triangles;
  EXPECT_THAT(codes(advise_scene(with_model("hinge"), g)), ElementsAre("structured_mesh"));
  // Right triangles with the diagonals one way are fine for the mid-edge models.
  EXPECT_THAT(codes(advise_scene(with_model("midedge"), g)), IsEmpty());
  g.mirror_only = g.hinges / 2;
  EXPECT_THAT(codes(advise_scene(with_model("midedge"), g)), ElementsAre("structured_mesh"));
  EXPECT_THAT(codes(advise_scene(with_model("morley"), g)), IsEmpty());
}

TEST(Advice, Slivers) {
  SceneGeometry g = clean_plate();
  g.slivers = 3;
  g.worst_aspect = 1e3;
  g.worst_tag = 324;
  const auto f = advise_scene(with_model("hinge"), g);
  EXPECT_THAT(codes(f), ElementsAre("sliver"));
  EXPECT_THAT(f[0].message, ::testing::HasSubstr("gmsh element 324"));
  EXPECT_THAT(codes(advise_scene(with_model("midedge"), g)), ElementsAre("sliver"));
  EXPECT_THAT(codes(advise_scene(with_model("morley"), g)), IsEmpty());
}

TEST(Advice, Thickness) {
  Case c = with_model("morley");
  SceneGeometry g = clean_plate();
  c.material.thickness = advice::kThickRatio * g.span; // a tenth: still thin
  EXPECT_THAT(codes(advise_scene(c, g)), IsEmpty());
  c.material.thickness = 0.11;
  EXPECT_THAT(codes(advise_scene(c, g)), ElementsAre("thick"));
  // On a shell, against the radius too: t = 0.3 on R = 2, span 10.
  Case s = with_model("morley");
  g = clean_shell(s);
  g.span = 10;
  g.radius = 2;
  g.mean_boundary_edge = 0.1;
  s.material.thickness = 0.3;
  const auto f = advise_scene(s, g);
  EXPECT_THAT(codes(f), ElementsAre("thick"));
  EXPECT_THAT(f[0].message, ::testing::HasSubstr("0.15 times the radius of curvature (2)"));
}

TEST(Advice, BoundaryLayer) {
  Case c = with_model("morley");
  SceneGeometry g = clean_shell(c); // sqrt(R t) = 2.5
  g.mean_boundary_edge = 1.24;
  EXPECT_THAT(codes(advise_scene(c, g)), IsEmpty());
  g.mean_boundary_edge = 1.26;
  const auto f = advise_scene(c, g);
  EXPECT_THAT(codes(f), ElementsAre("boundary_layer"));
  EXPECT_THAT(f[0].remedy, ::testing::HasSubstr("h = 1.25"));
  // No layer on a plate.
  g = clean_plate();
  g.mean_boundary_edge = 0.09;
  EXPECT_THAT(codes(advise_scene(with_model("morley"), g)), IsEmpty());
}

TEST(Advice, AllHeld) {
  SceneGeometry g = clean_plate();
  g.free_vertex_dofs = 1;
  EXPECT_THAT(codes(advise_scene(Case(), g)), IsEmpty());
  g.free_vertex_dofs = 0;
  EXPECT_THAT(codes(advise_scene(Case(), g)), ElementsAre("all_held"));
}

TEST(Advice, LinearModelPastSmallDeflections) {
  Case c;
  c.model.linear = true;
  const double t = c.material.thickness;
  EXPECT_THAT(codes(advise_solution(c, {0.1 * t, 0.05})), IsEmpty());
  EXPECT_THAT(codes(advise_solution(c, {0.11 * t, 0.01})), ElementsAre("linear_large_deflection"));
  const auto f = advise_solution(c, {0.01 * t, 0.06});
  EXPECT_THAT(codes(f), ElementsAre("linear_large_deflection"));
  EXPECT_THAT(f[0].message, ::testing::HasSubstr("normals turning by 0.06 rad"));
  // Only -model_linear assumes small deflections; buckling's prebuckling state is linear anyway.
  c.model.linear = false;
  EXPECT_THAT(codes(advise_solution(c, {10 * t, 1})), IsEmpty());
  c.model.linear = true;
  c.analysis = AnalysisKind::Buckling;
  EXPECT_THAT(codes(advise_solution(c, {10 * t, 1})), IsEmpty());
}

// A load-control path of n equal steps to load factor top, from rest, on a path whose load work
// f.u is q(lambda): E(lambda) = -integral of q, less `released` at the step that crosses
// lambda_snap (the energy a snap-through releases; q then is the far branch's).
std::vector<StepRecord> path(int n, double top, double (*q_of)(double), double lambda_snap = 2,
                             double released = 0) {
  std::vector<StepRecord> steps;
  double E = 0, lam = 0;
  const double dl = top / n;
  for (int k = 1; k <= n; ++k) {
    E -= dl / 6 * (q_of(lam) + 4 * q_of(lam + dl / 2) + q_of(lam + dl)); // Simpson
    if (lam < lambda_snap && lam + dl >= lambda_snap) E -= released;
    lam += dl;
    StepRecord r;
    r.load_factor = lam;
    r.increment = dl;
    r.converged = true;
    r.energy = E;
    r.load_work = q_of(lam);
    steps.push_back(r);
  }
  return steps;
}

TEST(Advice, SnapThroughUnderLoadControl) {
  Case c;
  ASSERT_FALSE(c.model.linear);
  // Stable paths: linear (q = lambda), stiffening (q = lambda^(1/3)), softening towards a limit
  // point at lambda = 1 (q = 1 - sqrt(1 - lambda), sampled to 0.95), and a steep but continuous
  // rise within one step (q = lambda + 1000 max(0, lambda - 0.71)^2, as an imperfect strip past
  // its buckling load): nothing.
  EXPECT_THAT(codes(advise_path(c, path(20, 1.0, [](double l) { return l; }))), IsEmpty());
  EXPECT_THAT(codes(advise_path(c, path(20, 1.0, [](double l) { return std::cbrt(l); }))),
              IsEmpty());
  EXPECT_THAT(codes(advise_path(c, path(19, 0.95, [](double l) { return 1 - std::sqrt(1 - l); }))),
              IsEmpty());
  auto steep = [](double l) { return l + 1000 * std::pow(std::max(0.0, l - 0.71), 2); };
  EXPECT_THAT(codes(advise_path(c, path(20, 1.0, steep))), IsEmpty());
  // A snap at lambda = 0.72 onto a branch of 5 times the work, releasing 0.1 (the step's load
  // work is about 0.05 x 3.6): found, naming the step.
  auto far = [](double l) { return l < 0.72 ? l : 5 * l; };
  auto snap = path(20, 1.0, far, 0.72, 0.1);
  const auto f = advise_path(c, snap);
  ASSERT_THAT(codes(f), ElementsAre("snap_through"));
  EXPECT_NE(f[0].message.find("between load factors 0.7 and 0.75"), std::string::npos)
      << f[0].message;
  // The same jump with no energy released: a steep stable rise (within the bound): nothing.
  EXPECT_THAT(codes(advise_path(c, path(20, 1.0, far, 0.72, 0.0))), IsEmpty());
  // Not under arc-length (the path is followed), not for linear models, not without energies.
  Case arc = c;
  arc.steps.control = LoadControl::ArcLength;
  EXPECT_THAT(codes(advise_path(arc, snap)), IsEmpty());
  Case lin = c;
  lin.model.linear = true;
  EXPECT_THAT(codes(advise_path(lin, snap)), IsEmpty());
  auto no_energy = snap;
  no_energy[10].energy = std::nan("");
  EXPECT_THAT(codes(advise_path(c, no_energy)), IsEmpty());
  auto no_work = snap;
  no_work[3].load_work = std::nan("");
  EXPECT_THAT(codes(advise_path(c, no_work)), IsEmpty());
  // Failed steps are skipped (a cutback between converged steps).
  auto cut = path(20, 1.0, [](double l) { return l; });
  StepRecord failed;
  failed.load_factor = 0.5;
  failed.converged = false;
  cut.insert(cut.begin() + 9, failed);
  EXPECT_THAT(codes(advise_path(c, cut)), IsEmpty());
}

} // namespace
} // namespace thinshell
