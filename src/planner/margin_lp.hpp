// The margin LP: spare belief stock spread over the claims, on the robot
// flows of an optimal solution (an improver at the level of the model).
//
// Users (besides margin_lp.cpp, which defines it): planner (plan_round.cpp);
// tests: planner/test_margin.cpp.
#pragma once

#include <vector>

#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "planner/encoder.hpp"

namespace catlas::detail {

/// On the robot flows of `solution` (an optimal assignment of `encoding`):
/// robot flows, integer and binary columns and exploration stay at their
/// values; resource flows r, stocks s, claims and the continuous formula
/// columns are free; J_sat may not drop (z_φ ≥ its value, weighted 10⁴);
/// the LP (a MILP for indivisible resources) maximises
/// m + 0.01·mean_i e_i subject to s[q,h,t] ≥ rs(h)·(1 + m) and
/// s[q,h,t] ≥ rs(h)·(1 + e_i), m, e_i ∈ [0,1], for every state q of a true
/// resource predicate ζ[π,h,t] that a claim with credit at t relies on.
/// Returns `solution` itself when there is nothing to protect or the solve
/// fails.
std::vector<double> spread_margin(const Scenario& scenario,
                                  const Encoding& encoding,
                                  const std::vector<double>& solution,
                                  const SolverOptions& options,
                                  MilpSolver& solver);

}  // namespace catlas::detail
