// The start on the graph: the round's constructive start made, completed and
// scored without the time-expanded model (docs/planner.md, "The start on the
// graph"), so that a round whose start meets the ceiling is proven before
// anything is built.
//
// Users (besides graph_start.cpp, which defines it): planner (plan_round.cpp,
// round.hpp, routing.cpp); tests: planner/test_graph_start.cpp,
// planner/test_routing.cpp.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <vector>

#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "plan/schedule.hpp"
#include "planner/budget.hpp"
#include "planner/explore/context.hpp"

namespace catlas::detail {

/// delivery_routes (candidates.hpp) with the loads: every move of a robot
/// after one of its pickups carries what it has picked up so far (no
/// claims). The same timelines as delivery_routes'.
std::vector<Schedule> loaded_delivery_routes(
    const Scenario& scenario, const Eigen::MatrixXd& stocks,
    const std::map<int, int>& starts, const std::map<int, int>& spans = {});

/// `plan` (timelines and planned loads) completed on the graph: a claim at
/// credit 1 for every resource task of `starts` at each t in
/// [start, start + span] (`spans`, default 0) that fits the horizon; then the
/// loads and the claims cut to what a replay of the stocks can pay
/// (check::PickupPolicy::kClamp: each pickup what is there, each claim what
/// its predicates and the stock give, whole units), shipments and claims of
/// nothing left out. The plan's stocks are `stocks`. The result replays
/// under the monitor's strict policy exactly as under the clamp.
Schedule complete_on_graph(const Scenario& scenario,
                           const Eigen::MatrixXd& stocks, Schedule plan,
                           const std::map<int, int>& starts,
                           const std::map<int, int>& spans = {});

/// A plan made and scored on the graph, without the model.
struct GraphCandidate {
  Schedule plan;
  double satisfaction = 0;  ///< the monitor's J_sat on the planning stocks
  double exploration = 0;   ///< J_exp (exploration_value) on Ω
  /// J_sat + w·α·J_exp: the model's objective of the plan (travel penalty
  /// 0), as make_candidate would score it.
  double objective = 0;
};

/// An upper bound on the round model's objective without the model: J_sat at
/// `bound` (1 without one) plus the exploration ceiling (exploration_bound.hpp)
/// over every state with Ω > 0 at weight w·α·Ω (a superset of the model's
/// exploration columns, so never below objective_ceiling).
double graph_ceiling(const Scenario& scenario, const Eigen::VectorXd& omega,
                     const EncoderOptions& options,
                     std::optional<double> bound);

/// The best start on the graph by objective: for the same start variants as
/// best_candidate (the latest starts of the windows of a top-level ∧/∨ of
/// F[a,b] T operands and their staggered variants; for other shapes the
/// demands at the latest and at the earliest ends, and with an until its
/// late switch), each loaded_delivery_routes plan completed by
/// complete_on_graph and accepted when the monitor finds it feasible; the
/// waiting plan when none is. Stops once one is within the solver's gap of
/// `ceiling`, or when the budget's limit passes. nullopt without a plan the
/// monitor accepts.
std::optional<GraphCandidate> graph_start(const Scenario& scenario,
                                          const Eigen::MatrixXd& stocks,
                                          const Eigen::VectorXd& omega,
                                          const PlannerOptions& options,
                                          double ceiling,
                                          const RoundBudget& budget);

/// `start` after the exploration improvers, for a round whose start on the
/// graph is its result (its model above the memory limit): with exploration
/// weight w·α > 0, improve_exploration, then explore_windows within
/// SearchWork::graph_window_moves (on distances made on demand where their
/// table does not fit), rescored by the monitor; nullopt without weight or
/// Ω, past the round's limit, or when the monitor rejects the result or it
/// satisfies less. (Each change passes the improvers' acceptance rule: J_sat
/// no lower, J_exp higher.) The accepted moves are counted into `moves`
/// when given.
std::optional<GraphCandidate> explored_on_graph(const Scenario& scenario,
                                                const Eigen::MatrixXd& stocks,
                                                const Eigen::VectorXd& omega,
                                                const EncoderOptions& options,
                                                const GraphCandidate& start,
                                                const RoundBudget& budget,
                                                MoveCounts* moves = nullptr);

}  // namespace catlas::detail
