// A round whose plan keeps a given prefix: the repair during execution
// (docs/formulation.md section 11, "Repair") replans the whole horizon with
// what the robots already did fixed, so that the formula's encoding itself
// counts what is already satisfied or violated.
//
// Users (besides pinned_round.cpp, which defines it): loop (repair.cpp).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"

namespace catlas::detail {

/// What a pinned round keeps of `plan` (a complete plan of the round's
/// scenario, whose robots all have classes of one robot each, so that a
/// class's flows are its robot's): robot j's departures at every t <
/// `until[j]` (its robot flows there fixed at the plan's); the resource
/// flows leaving before `k` fixed and those leaving later at least the
/// plan's (the loads of robots held past k); the claims of instances started
/// before `k`: fixed at what the plan's replay pays when the instance ended
/// by k (t + d <= k), at most the plan's claim when it still runs.
struct PrefixPins {
  Plan plan;
  int k = 0;
  std::vector<int> until;  ///< by scenario robot index, each >= k
  /// Other plans of the scenario that keep the pins (e.g. going on with
  /// the plan being repaired), tried as starts too.
  std::vector<Plan> starts;
  /// An upper bound of the round's J_sat the caller already has (e.g.
  /// satisfaction_bound of the round's scenario and stocks, which ignores
  /// the pins and so holds for the pinned round); without one the round
  /// computes satisfaction_bound itself.
  std::optional<double> satisfaction_bound;
};

/// plan_round with `pins` kept: the model of `scenario` is built, the pins
/// fix its columns, the best of the plan of the pins (every robot waiting
/// after its pinned part) and `pins.starts` that the model holds is the
/// start, and
/// the exact solve finds the rest (no heuristic start, no margin passes):
/// none when the start reaches the objective ceiling (the satisfaction
/// bound, also a row z_φ ≤ bound of the model, plus the exploration
/// ceiling), else CBC from the start (StartUse::kIncumbent) within
/// search_work's repair_nodes_for(columns) nodes and the time limit.
/// The plan is re-scored by the monitor against `stocks` (InternalError if
/// infeasible or below the MILP's J_sat). No solution (status without one)
/// when the build passes the time limit or the pins leave the model none.
PlanningResult plan_pinned_round(const Scenario& scenario,
                                 const Eigen::MatrixXd& stocks,
                                 const Eigen::VectorXd& omega,
                                 const PlannerOptions& options,
                                 MilpSolver& solver, const PrefixPins& pins);

}  // namespace catlas::detail
