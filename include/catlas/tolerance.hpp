// The numerical tolerances of catlas, each defined once. Every comparison of
// computed amounts, credits and satisfactions uses one of these, by meaning.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace catlas {

/// Relative feasibility tolerance: an amount x meets a bound b when it misses
/// it by at most kFeasibilityTol·max(1, |b|) (feasibility_slack). The
/// monitor, the executor and the decoder judge stocks, capacities, claims and
/// integrality with it; the planner accepts a MILP assignment violating no
/// row by more than it, and compares satisfactions (planned and executed,
/// the MILP's and the monitor's) with it (docs/plan-format.md).
inline constexpr double kFeasibilityTol = 1e-6;

/// Solver noise: a column value of a MILP solution within kSolverTol of zero
/// is zero (a flow, an amount or a claim the decoder and the MIP start
/// ignore); a bound read off the solver is raised by it.
inline constexpr double kSolverTol = 1e-7;

/// Rounding noise of computed values: a value within kZeroTol of zero, of an
/// integer or of another value counts as equal to it (snapping to integers,
/// "is there any of it", "J_sat is 1", scores that must not drop, drawing
/// sizes that must not be 0).
inline constexpr double kZeroTol = 1e-9;

/// Ties: a gain or score must exceed another by more than kTieTol to count
/// as an improvement; an area below it is no area.
inline constexpr double kTieTol = 1e-12;

/// kFeasibilityTol·max(1, |x|): how far an amount may miss the bound x.
inline double feasibility_slack(double x) {
  return kFeasibilityTol * std::max(1.0, std::abs(x));
}

/// The relative gap of an objective below a bound, as CBC states it:
/// (bound − objective) / |objective|; 0 when the two are within kZeroTol of
/// each other, and +infinity when the objective is (within kZeroTol) 0 and
/// the bound is not: no relative gap can be stated there (dividing by
/// kZeroTol made it 1e9 times the bound). Plan and result files write an
/// infinite gap as null.
inline double relative_gap(double bound, double objective) {
  const double difference = bound - objective;
  if (std::isnan(difference)) return std::numeric_limits<double>::infinity();
  if (difference <= kZeroTol) return 0;
  if (std::abs(objective) < kZeroTol)
    return std::numeric_limits<double>::infinity();
  return difference / std::abs(objective);
}

/// Whether an objective is within the relative gap `mip_gap` of a bound:
/// bound − objective ≤ max(kZeroTol, mip_gap·|objective|).
inline bool within_gap(double bound, double objective, double mip_gap) {
  return !(bound - objective >
           std::max(kZeroTol, mip_gap * std::abs(objective)));
}

}  // namespace catlas
