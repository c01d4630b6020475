// Candidate generators: constructive plans for a round, each scored as a
// complete assignment of the round's model (docs/planner.md, "The round").
#pragma once

#include <Eigen/Core>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "catlas/formula.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "plan/schedule.hpp"
#include "planner/budget.hpp"
#include "planner/encoder.hpp"

namespace catlas {

/// A plan together with its assignment of the round model's columns
/// (computed once) and that assignment's objective value.
struct Candidate {
  Schedule plan;
  std::vector<double> assignment;
  double objective = -std::numeric_limits<double>::infinity();
};

/// `plan` as a candidate of `encoding`: nullopt when the plan has no robots,
/// uses a move or flow the model does not have, or its assignment violates a
/// row by more than 1e-6.
std::optional<Candidate> make_candidate(const Scenario& scenario,
                                        const Encoding& encoding,
                                        Schedule plan);

/// Every robot waits at its start for the whole horizon. Robots whose start
/// has no self-loop cannot wait: the result is then empty (no robots).
Schedule waiting_plan(const Scenario& scenario);

/// Greedy delivery routes for the task instances with the fixed start times
/// `starts` (task id -> t): one plan of timelines (no carries, no claims) per
/// variant (all tasks equal, then each task first), leaving out those that
/// cannot be built. Robots are assigned to capabilities, pickups and relays
/// inserted by value per unit of added travel time (docs/planner.md,
/// "Delivery routes").
std::vector<Schedule> delivery_routes(const Scenario& scenario,
                                      const Eigen::MatrixXd& stocks,
                                      const std::map<int, int>& starts);

/// For a formula whose top is F[a,b] T or an ∧/∨ of such operands, each of
/// those tasks mapped to its window [a,b]; empty for other shapes.
std::map<int, Interval> eventually_windows(const Formula& formula);

/// Start-time variants that stagger the claims: for each windowed task S
/// with resources that `plan` claims below 1 and each other windowed task B
/// requesting one of S's resources, S starts at min(b_S, b_B − the longest
/// travel time from S's region to B's) when that lies in S's window; the
/// others keep their latest starts.
std::vector<std::map<int, int>> staggered_starts(
    const Scenario& scenario, const std::map<int, Interval>& windows,
    const Schedule& plan);

/// The best candidate for `encoding` by objective, from the generators in
/// turn: for the latest starts and then each staggered variant, the
/// delivery routes with the rest of the easy model for those starts solved
/// by `solver` (robot flows fixed, each solve budget.candidate_solve_s());
/// the waiting plan when none exists. Stops once a candidate is within the
/// solver's gap of `ceiling`. nullopt when no generator yields one.
std::optional<Candidate> best_candidate(
    const Scenario& scenario, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const Encoding& encoding,
    const PlannerOptions& options, double ceiling, const RoundBudget& budget,
    MilpSolver& solver);

}  // namespace catlas
