#include "thinshell/solver/time_model.hpp"

#include <algorithm>
#include <cmath>

namespace thinshell {

// Every constant below is a fit to docs/SCALING.md's tables (2 ranks, nothing else running; the
// "solve s" column: the linear solves' time, setups included), to the rows named beside it.
SolveTimePrediction predict_solve_time(const SolveTimeInput &in) {
  SolveTimePrediction p;
  const double n = std::max(in.unknowns, 1.0);
  const double m = n / 1e6;
  const int solves = in.linear ? 1 : kNewtonSolves;
  const int steps = std::max(in.steps, 1);
  // Direct: MUMPS's nested-dissection factorization of a surface mesh grows like n^1.25 at these
  // sizes (Scordelis-Lo 1.28e5 -> 1.26e6: 3.21 -> 56.45 s; the hemisphere alike), 44 s at 1e6
  // unknowns with edge unknowns (Scordelis-Lo 42, the hemisphere 45, the plate 42 after its
  // reuse), 32 s with vertex unknowns only (hinge: the plate 36, Scordelis-Lo 32, the
  // hemisphere 26). One factorization a step; each further Newton solve on it costs some 5 %
  // of it (GMRES on the reused factor: the plate's 3 solves 46 s against Scordelis-Lo's one).
  const double factor = (in.edge_dofs ? 44.0 : 32.0) * std::pow(m, 1.25);
  p.direct = steps * factor * (1 + 0.05 * (solves - 1));
  // Iterative: seconds an iteration at 1e6 unknowns (setup shared out), times the iterations.
  // Edge unknowns, the field split: 0.41 (plate 1.1e6: 28.2 s for 63 its; Scordelis-Lo 0.40,
  // the hemisphere 0.38 at 1.3e6). Vertex unknowns, BoomerAMG: W-cycles on a flat plate 0.65
  // (0.71 at 1e6, 0.58 at 3e5), V-cycles on a shell 0.19 (Scordelis-Lo 0.18, hemisphere 0.20).
  const double per_it = in.edge_dofs ? 0.41 : in.flat ? 0.65 : 0.19;
  // Iterations a solve. Flat: the plate's, nearly constant (split: 15-21 a solve from 2.8e5 to
  // 1.1e6; W-cycles 9.3 at 1e5, 12.0 at 1e6). Curved: they grow with radius / thickness, the
  // membrane stiffness's share: the split 43, 323, 2220 at R/t 1e2, 1e3, 1e4 on Scordelis-Lo
  // (5e4 unknowns), (R/t)^0.87; it over-predicts the hemisphere (R/t as measured 375: 204
  // predicted against 108 at 1.34e6), which errs toward the direct path. BoomerAMG's V-cycles
  // 131 on Scordelis-Lo (R/t 100), 266 on the hemisphere: (R/t / 100)^0.54.
  // A linear model's one solve goes to 1e-10 of the true residual where Newton's
  // (Eisenstat-Walker, the plate rows) stop at 1e-2: the linear clamped plate (2 ranks,
  // 2026-12-25) took 32, 39, 45 iterations at 2.9e4, 9.3e4, 2.2e5 unknowns with the split, 2.0-2.3
  // times the fit's Newton solves, and 23, 27 at 4.7e4, 1.7e5 with BoomerAMG (hinge), 2.7 times
  // (the shells' rows are linear, measured on the preconditioned residual, which needed fewer:
  // Scordelis-Lo 66 and 59 at 3.5e4 and 7.7e4 now, 1.2-1.5 times the fit below).
  const double slender = std::max(in.slenderness, 1.0);
  if (in.flat)
    p.iterations = in.edge_dofs ? (in.linear ? 2.2 : 1.0) * 18.0 * std::pow(n / 1e5, 0.1)
                                : (in.linear ? 2.7 : 1.0) * 9.3 * std::pow(n / 1e5, 0.11);
  else
    p.iterations = in.edge_dofs ? 0.91 * std::pow(slender, 0.87) * std::pow(n / 1e5, 0.1)
                                : 131.0 * std::pow(slender / 100, 0.54);
  p.iterative = steps * solves * per_it * m * p.iterations;
  // Ranks: the iterative path divides its work by the ranks; MUMPS less well (the plate at
  // 2.8e5, iterative over direct: 0.79 on 1 rank, 0.61 on 2, i.e. the ratio falls like
  // ranks^-0.37). Both are stated for 2 ranks.
  const double r = std::clamp(static_cast<double>(in.ranks), 1.0, 4096.0) / 2.0;
  p.direct /= std::pow(r, 0.63);
  p.iterative /= r;
  return p;
}

} // namespace thinshell
