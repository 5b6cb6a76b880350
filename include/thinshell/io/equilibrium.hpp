// The supports' reactions and the equilibrium check of a converged state, as data (the assembly
// layer computes them: Assembler::reactions), and their report: the step's summary.json members
// and the printed lines (src/io/equilibrium.cpp).
#pragma once

#include "thinshell/io/output.hpp"

#include <array>
#include <string>
#include <vector>

namespace thinshell {

/// A force and its moment about the origin.
struct Resultant {
  std::array<double, 3> force{{0, 0, 0}}, moment{{0, 0, 0}};
};

/// The supports' reactions at a converged state, and the equilibrium check (Assembler::reactions
/// computes them). A reaction is the force (and moment) the support exerts on the shell, so that
/// reactions plus loads vanish in equilibrium. Moments are about the origin, at the deformed
/// positions (the linear model: at the positions of the state it is linear about, the rest state).
struct Reactions {
  std::vector<std::string> names; ///< support groups, in the order of Model::support_groups
  std::vector<Resultant> groups;  ///< each group's reaction: every dof it holds (a dof two
                                  ///< groups hold counts in both) and its ghost points
  /// With edge unknowns: per group, sum over the edge rotations it holds of m_e t_e (m_e the
  /// generalized force of the edge angle, t_e the unit edge from its first vertex to its
  /// second, in the sign of solution.h5's edge_rotation). Not part of the moment balance: the
  /// edge angle is relative to the triangles' mean normal, so a rigid rotation leaves it.
  std::vector<std::array<double, 3>> edge_moments;
  Resultant total;           ///< every held dof once, and every ghost point of every support
  Resultant load;            ///< the applied loads (dead, pressure, follower moments)
  double load_magnitude = 0; ///< sum of |f| over the loads' element forces (does not cancel)
  double lever = 0;          ///< the largest distance of a vertex from the origin
  bool linear = false;       ///< the linear model's reactions
  /// |total.force + load.force| / load_magnitude (NaN without load).
  double force_residual() const;
  /// |total.moment + load.moment| / (lever load_magnitude) (NaN without load).
  double moment_residual() const;
};

/// The step's summary.json members "reactions" ({GROUP: {"force", "moment"[, "edge_moment"]}})
/// and "equilibrium" (the loads' and the reactions' totals, and the relative residuals).
void add_reactions_json(const Reactions &r, StepRecord &rec);
/// Print each group's reaction and the equilibrium check (rank 0). Collective.
PetscErrorCode print_reactions(MPI_Comm comm, const Reactions &r);
/// "energy E" for a step line, or "energy n/a (...)" when the loads have no potential.
std::string energy_text(double energy);
/// Why a step's energy is null in summary.json when the loads have no potential.
extern const char *const kNoPotentialNote;

} // namespace thinshell
