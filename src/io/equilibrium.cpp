// The reactions and the equilibrium check as summary.json members and as printed lines, and the
// residuals of the check (include/thinshell/io/equilibrium.hpp).
#include "thinshell/io/equilibrium.hpp"

#include "thinshell/io/json.hpp"

#include <cmath>
#include <cstdio>

namespace thinshell {

const char *const kNoPotentialNote =
    "n/a: a follower load without a potential (pressure on a surface with a free boundary) has "
    "no total potential energy";

std::string energy_text(double energy) {
  if (!std::isfinite(energy)) return "energy n/a (follower load without a potential)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "energy %.10g", energy);
  return buf;
}

void add_reactions_json(const Reactions &r, StepRecord &rec) {
  std::vector<std::pair<std::string, std::string>> groups;
  for (std::size_t k = 0; k < r.names.size(); ++k) {
    std::vector<std::pair<std::string, std::string>> g = {
        {"force", json::vec3(r.groups[k].force)}, {"moment", json::vec3(r.groups[k].moment)}};
    if (k < r.edge_moments.size()) g.emplace_back("edge_moment", json::vec3(r.edge_moments[k]));
    groups.emplace_back(r.names[k], json::object(g));
  }
  rec.json.emplace_back("reactions", json::object(groups));
  rec.json.emplace_back(
      "equilibrium", json::object({{"load_force", json::vec3(r.load.force)},
                                   {"load_moment", json::vec3(r.load.moment)},
                                   {"reaction_force", json::vec3(r.total.force)},
                                   {"reaction_moment", json::vec3(r.total.moment)},
                                   {"force_residual", json::number(r.force_residual())},
                                   {"moment_residual", json::number(r.moment_residual())},
                                   {"load_magnitude", json::number(r.load_magnitude)},
                                   {"lever", json::number(r.lever)},
                                   {"positions", json::string(r.linear ? "rest" : "deformed")}}));
}

namespace {

double norm_sum(const std::array<double, 3> &a, const std::array<double, 3> &b) {
  return std::sqrt((a[0] + b[0]) * (a[0] + b[0]) + (a[1] + b[1]) * (a[1] + b[1]) +
                   (a[2] + b[2]) * (a[2] + b[2]));
}

std::string vec_text(const std::array<double, 3> &a) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", a[0], a[1], a[2]);
  return buf;
}

} // namespace

double Reactions::force_residual() const {
  return load_magnitude > 0 ? norm_sum(total.force, load.force) / load_magnitude : std::nan("");
}

double Reactions::moment_residual() const {
  const double scale = lever * load_magnitude;
  return scale > 0 ? norm_sum(total.moment, load.moment) / scale : std::nan("");
}

PetscErrorCode print_reactions(MPI_Comm comm, const Reactions &r) {
  PetscFunctionBeginUser;
  if (r.names.empty()) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscPrintf(comm,
                        "reactions (on the shell; moments about the origin at the %s "
                        "positions):\n",
                        r.linear ? "rest" : "deformed"));
  for (std::size_t k = 0; k < r.names.size(); ++k)
    PetscCall(PetscPrintf(comm, "  %-12s force %s, moment %s\n", r.names[k].c_str(),
                          vec_text(r.groups[k].force).c_str(),
                          vec_text(r.groups[k].moment).c_str()));
  PetscCall(PetscPrintf(comm,
                        "equilibrium: |reactions + loads| / load = %.3e (force), %.3e (moment); "
                        "load force %s, moment %s\n",
                        r.force_residual(), r.moment_residual(), vec_text(r.load.force).c_str(),
                        vec_text(r.load.moment).c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
