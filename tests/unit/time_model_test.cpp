// The solve-time model of -solver auto (src/solver/time_model.cpp) against the measurements it
// stands on (docs/SCALING.md, 2 ranks: the "solve s" of the direct and iterative paths, the
// default model's shells since the field split, the hinge plate of 2026-12-19, the hinge shells
// and the thickness rows; the linear plates measured 2026-12-25 with the linear solve on the true
// residual, two runs each, their mean). The model was fitted to
// these rows, so this is a check that it represents them, not a prediction: each predicted time
// within a factor 2 of the measured one from 2e4 unknowns (below, both paths take under half a
// second, and the coarsest meshes' extra iterations, 115 against 45 on Scordelis-Lo at 1.3e4, are
// not modelled: 2.2x under), and from 1e5 unknowns the path auto takes at most 1.25 times slower
// than the faster path measured (the path the policy before the model took on the default model's
// Scordelis-Lo at 1.26e6 was 1.52 times slower).
#include "thinshell/solver/time_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using thinshell::kIterativeMargin;
using thinshell::predict_solve_time;
using thinshell::SolveTimeInput;

struct Row {
  const char *name;
  bool edge_dofs, flat;
  double slenderness; ///< radius / thickness as the scene measures it (0: flat)
  int solves;         ///< Newton solves (1: a linear model; the nonlinear plates: 3)
  double unknowns, direct, iterative;
};

const std::vector<Row> &rows() {
  static const std::vector<Row> r = {
      {"Scordelis-Lo, morley", true, false, 95, 1, 1.32e4, 0.30, 0.47},
      {"Scordelis-Lo, morley", true, false, 95, 1, 3.92e4, 0.96, 0.63},
      {"Scordelis-Lo, morley", true, false, 95, 1, 1.28e5, 3.21, 3.33},
      {"Scordelis-Lo, morley", true, false, 95, 1, 3.76e5, 12.74, 8.92},
      {"Scordelis-Lo, morley", true, false, 95, 1, 1.26e6, 56.45, 37.07},
      {"hemisphere, morley", true, false, 340, 1, 1.40e4, 0.28, 0.76},
      {"hemisphere, morley", true, false, 340, 1, 4.13e4, 1.10, 2.33},
      {"hemisphere, morley", true, false, 340, 1, 1.36e5, 3.94, 5.46},
      {"hemisphere, morley", true, false, 340, 1, 4.12e5, 12.00, 17.55},
      {"hemisphere, morley", true, false, 340, 1, 1.34e6, 65.18, 54.94},
      {"clamped plate, morley", true, true, 0, 3, 2.8e5, 9.2, 5.6},
      {"clamped plate, morley", true, true, 0, 3, 1.1e6, 61.8, 28.2},
      {"linear clamped plate, morley", true, true, 0, 1, 2.91e4, 0.63, 0.57},
      {"linear clamped plate, morley", true, true, 0, 1, 9.28e4, 2.36, 1.88},
      {"linear clamped plate, morley", true, true, 0, 1, 2.15e5, 5.90, 4.71},
      {"linear clamped plate, hinge", false, true, 0, 1, 1.73e5, 3.68, 3.11},
      {"linear clamped plate, hinge", false, true, 0, 1, 3.41e5, 9.17, 6.35},
      {"clamped plate, hinge", false, true, 0, 3, 1.04e4, 0.21, 0.26},
      {"clamped plate, hinge", false, true, 0, 3, 3.07e4, 0.66, 0.48},
      {"clamped plate, hinge", false, true, 0, 3, 1.01e5, 1.97, 2.02},
      {"clamped plate, hinge", false, true, 0, 3, 3.01e5, 6.88, 5.64},
      {"clamped plate, hinge", false, true, 0, 3, 9.99e5, 39.17, 25.49},
      {"Scordelis-Lo, hinge", false, false, 95, 1, 1.30e4, 0.17, 0.24},
      {"Scordelis-Lo, hinge", false, false, 95, 1, 3.87e4, 0.52, 0.66},
      {"Scordelis-Lo, hinge", false, false, 95, 1, 1.27e5, 2.40, 2.95},
      {"hemisphere, hinge", false, false, 340, 1, 1.38e4, 0.18, 0.73},
      {"hemisphere, hinge", false, false, 340, 1, 4.12e4, 0.57, 2.01},
      {"hemisphere, hinge", false, false, 340, 1, 1.35e5, 2.14, 7.21},
      {"Scordelis-Lo t/R 1e-3, morley", true, false, 950, 1, 4.96e4, 1.30, 5.70},
      {"Scordelis-Lo t/R 1e-4, morley", true, false, 9500, 1, 4.96e4, 1.30, 38.4},
  };
  return r;
}

SolveTimeInput input(const Row &r) {
  SolveTimeInput in;
  in.unknowns = r.unknowns;
  in.ranks = 2;
  in.edge_dofs = r.edge_dofs;
  in.flat = r.flat;
  in.slenderness = r.slenderness;
  in.linear = r.solves == 1; // the shells' rows are linear too (their formula is fitted so)
  return in;
}

TEST(TimeModel, RepresentsTheMeasurements) {
  for (const Row &r : rows()) {
    const auto p = predict_solve_time(input(r));
    std::printf("%-30s %9.3g  direct %6.2f s (predicted %6.2f)  iterative %6.2f s (predicted "
                "%6.2f, %.0f its)\n",
                r.name, r.unknowns, r.direct, p.direct, r.iterative, p.iterative, p.iterations);
    if (r.unknowns < 2e4) continue;
    EXPECT_GT(p.direct, r.direct / 2) << r.name << " " << r.unknowns;
    EXPECT_LT(p.direct, r.direct * 2) << r.name << " " << r.unknowns;
    EXPECT_GT(p.iterative, r.iterative / 2) << r.name << " " << r.unknowns;
    EXPECT_LT(p.iterative, r.iterative * 2) << r.name << " " << r.unknowns;
  }
}

TEST(TimeModel, ChoosesNearlyTheFasterPath) {
  for (const Row &r : rows()) {
    if (r.unknowns < 1e5) continue; // both paths within a second or two
    const auto p = predict_solve_time(input(r));
    const bool iterative =
        p.iterative < kIterativeMargin * p.direct && p.direct >= thinshell::kDirectSeconds;
    const double taken = iterative ? r.iterative : r.direct;
    EXPECT_LE(taken, 1.25 * std::min(r.direct, r.iterative))
        << r.name << " at " << r.unknowns << ": took the " << (iterative ? "iterative" : "direct")
        << " path";
  }
}

TEST(TimeModel, ThinShellsAndRanks) {
  // The split's iterations grow with R/t on a shell, not on a plate; more ranks favour the
  // iterative path (MUMPS divides its work less well).
  SolveTimeInput in;
  in.unknowns = 5e5;
  in.ranks = 2;
  in.edge_dofs = true;
  in.slenderness = 100;
  const double thick = predict_solve_time(in).iterations;
  in.slenderness = 1e4;
  EXPECT_GT(predict_solve_time(in).iterations, 20 * thick);
  in.slenderness = 100;
  const auto two = predict_solve_time(in);
  in.ranks = 16;
  const auto sixteen = predict_solve_time(in);
  EXPECT_LT(sixteen.iterative / sixteen.direct, two.iterative / two.direct);
  EXPECT_LT(sixteen.iterative, two.iterative);
}

} // namespace
