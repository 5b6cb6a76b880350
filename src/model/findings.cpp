// What the advice rules of several places share (include/thinshell/model/finding.hpp).
#include "thinshell/model/finding.hpp"

#include <Eigen/Core>

#include <cstdarg>
#include <cstdio>

namespace thinshell {

std::string format_text(const char *fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

std::string in_plane_loads(const Case &c, const SceneGeometry &g) {
  const Eigen::Vector3d n(g.normal[0], g.normal[1], g.normal[2]);
  std::string what;
  auto in_plane = [&](const Vec3 &f, const std::string &name) {
    const Eigen::Vector3d v(f[0], f[1], f[2]);
    if ((v - v.dot(n) * n).norm() > advice::kInPlaneFraction * v.norm())
      what += (what.empty() ? "" : ", ") + name;
  };
  in_plane(c.load.traction, "-load_traction");
  for (const auto &f : c.load.force)
    in_plane(f.second, "-load_force_" + f.first);
  for (const auto &d : c.bc.displace)
    in_plane(d.second, "-bc_displace_" + d.first);
  return what;
}

// Slivers: the hinge weights 3|e|^2/A_e grow with the aspect ratio, and the averaged mid-edge
// normals lean on the slivers' neighbours: both lock the twist along the edge the slivers line
// (a simply supported square with a strip of slivers of aspect 1e3 came out 30 % too stiff
// with either). The morley model is unaffected there (+0.06 %, as without them), so it gets no
// warning. The examples' meshes stay below an aspect of 3.
Finding sliver_finding(const SceneGeometry &g, const char *model) {
  return {"sliver",
          format_text("%lld sliver triangle(s) (longest edge over smallest altitude above %g; the "
                      "worst %.3g, gmsh element %lld), where the %s model's bending locks the "
                      "twist: a simply supported square with a strip of slivers came out 30 %% "
                      "too stiff",
                      g.slivers, scene::kSliverAspect, g.worst_aspect, g.worst_tag, model),
          "use -model_bending morley (unaffected by slivers), or remesh without them (no thin "
          "strips or near-coincident points)"};
}

} // namespace thinshell
