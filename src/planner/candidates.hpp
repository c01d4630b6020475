// Candidate generators: constructive plans for a round, each scored as a
// complete assignment of the round's model (docs/planner.md, "The round").
//
// Users (besides candidates.cpp, which defines it): loop (repair.cpp); planner
// (exact_solve.hpp, graph_start.cpp, pinned_round.cpp, plan_round.cpp,
// routing.cpp, start.hpp); tests: planner/test_exploration.cpp,
// planner/test_graph_start.cpp, planner/test_pipeline.cpp,
// planner/test_start.cpp,
// planner/test_planner.cpp, planner/test_routing.cpp, planner/test_shapes.cpp,
// report/test_render.cpp.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "catlas/formula.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "plan/schedule.hpp"
#include "planner/budget.hpp"
#include "planner/encoder.hpp"
#include "planner/explore/context.hpp"

namespace catlas::detail {

/// A plan together with its assignment of the round model's columns
/// (computed once) and that assignment's objective value, and what made it:
/// the generator, the improvers that raised its objective (in turn) and
/// the moves they accepted by name (the plan statistics' `start`).
struct Candidate {
  Schedule plan;
  std::vector<double> assignment;
  double objective = -std::numeric_limits<double>::infinity();
  std::string generator;
  std::vector<std::string> improvers;
  MoveCounts moves;
};

/// `next`, an improvement of `from` by the improver `by` with the accepted
/// `moves`, with from's generator, improvers and moves before its own.
Candidate improved_from(const Candidate& from, Candidate next, const char* by,
                        const MoveCounts& moves = {});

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
/// "Delivery routes"). A task with a span L in `spans` (default 0) is served
/// at every start in [t, t + L]: its robots stay until t + L + d and its
/// stocks, (L + 1)·rs(h) at each region state, arrive by t.
std::vector<Schedule> delivery_routes(const Scenario& scenario,
                                      const Eigen::MatrixXd& stocks,
                                      const std::map<int, int>& starts,
                                      const std::map<int, int>& spans = {});

/// Delivery routes with one pickup handed to another robot (docs/planner.md,
/// "Couriers"): for each pickup of delivery_routes' first variant (all tasks
/// equal) and each other robot, the same greedy after that robot has first
/// taken, for the same slot, what it can carry of the stock there. A robot
/// bound for another slot takes it through the slot's state (due there by the
/// slot's start: it drops the load there) on the way to its own; one without
/// a slot gets that slot. Variants whose courier pickup cannot be made on
/// time are left out.
std::vector<Schedule> courier_routes(const Scenario& scenario,
                                     const Eigen::MatrixXd& stocks,
                                     const std::map<int, int>& starts,
                                     const std::map<int, int>& spans = {});

/// What a constructive plan asks of one task so that the formula holds: the
/// task at every start in [s, s + span], for one first start s in `first`.
struct TaskDemand {
  Interval first;
  int span = 0;
  bool operator==(const TaskDemand& o) const {
    return first == o.first && span == o.span;
  }
};

/// The demands of every task of `formula` under any nesting of ∧, ∨, F, G
/// and U, evaluated at 0 (docs/planner.md, "Starts for any formula"): ∧ and ∨
/// pass their demand to every operand (∨ asks for all, as the top-level ∨
/// of the delivery routes does); on a demand (first ∈ [l, h], span L),
/// G[c,d] ψ asks ψ for ([l + c, h + c], L + d − c); F[c,d] ψ asks for
/// ([l + c, h + d], 0) when L = 0 and ([l + d, h + d], max(0, L − (d − c)))
/// otherwise (a ψ held over that block meets every window); ψ1 U[c,d] ψ2
/// switches after c steps, asking ψ2 for ([l + c, h + c], L) and, when
/// c > 0, ψ1 for ([l, h], L + c − 1) (with `late_switch`, after d steps
/// instead). Taking the same end of every window (all latest, or all
/// earliest) gives one consistent witness of the Boolean formula. nullopt
/// when a task occurs twice.
std::optional<std::map<int, TaskDemand>> task_demands(const Formula& formula,
                                                      bool late_switch = false);

/// The first step at which some state of `task`'s region can hold every
/// capability count of the task: min over its states q of the max over the
/// capabilities c (count n) of the n-th smallest shortest travel time to q
/// of the robots whose class has c; 0 without capabilities, kUnreachable
/// when no state can.
int earliest_presence(const Scenario& sc, const Task& task);

/// `demands` moved to when their robots can be there (e =
/// earliest_presence): a demand (first ∈ [l, h], span L) with l < e ≤ h
/// starts in [e, h]; with h < e ≤ h + L it becomes ([e, e], h + L − e), the
/// rest of its hold (a G whose window opens before the robots can arrive
/// keeps the steps they can meet); others are unchanged.
std::map<int, TaskDemand> reachable_demands(
    const Scenario& sc, const std::map<int, TaskDemand>& demands);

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

/// The candidates of one start variant: the delivery routes for `starts`
/// (and `spans`, as in delivery_routes; with `couriers`, courier_routes
/// instead), each completed by the easy model
/// (α = 0, the tasks' starts fixed to [t, t + span], the robot flows fixed
/// to the routes') solved by `solver` within search_work's candidate_nodes
/// (its safety net budget.candidate_solve_s()), handed in turn to `take`
/// while it returns true; their generator "delivery_routes" (with
/// `couriers`, "courier_routes").
void start_candidates(const Scenario& scenario, const Eigen::MatrixXd& stocks,
                      const Eigen::VectorXd& omega, const Encoding& encoding,
                      const PlannerOptions& options,
                      const std::map<int, int>& starts,
                      const std::map<int, int>& spans,
                      const RoundBudget& budget, MilpSolver& solver,
                      const std::function<bool(Candidate)>& take,
                      bool couriers = false);

/// The best candidate for `encoding` by objective, from the generators in
/// turn: for the latest starts and then each staggered variant, the
/// delivery routes with the rest of the easy model for those starts solved
/// by `solver` (robot flows fixed, each solve within its node limit);
/// the waiting plan ("waiting") when none exists. Stops once a candidate is
/// within the solver's gap of `ceiling`. nullopt when no generator yields one.
std::optional<Candidate> best_candidate(
    const Scenario& scenario, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const Encoding& encoding,
    const PlannerOptions& options, double ceiling, const RoundBudget& budget,
    MilpSolver& solver);

/// The tasks' demands that the start variants move: task_demands(formula)
/// (for a top-level ∧/∨ of F[a,b] T operands, their windows with span 0),
/// or, when a task occurs twice, the windows of eventually_windows; empty
/// when neither applies.
std::map<int, TaskDemand> start_demands(const Formula& formula);

/// Every task of `demands` δ steps before the latest start of its window,
/// but not before its earliest: task → max(a, b − δ).
std::map<int, int> earlier_starts(const std::map<int, TaskDemand>& demands,
                                  int delta);

/// The work budgets of `scenario`'s round (SearchWork of its robots, tasks
/// and horizon).
SearchWork search_work(const Scenario& scenario);

/// `candidate` after the exploration improvers: improve_exploration, then
/// (unless already within the solver's gap of `ceiling`) explore_windows
/// within `work` (with its kicks when `kicks`); each kept only when its
/// objective is higher.
/// The improvers that raised the objective are appended to the candidate's
/// `improvers` (improve_exploration, explore_windows), their accepted moves
/// to its `moves`.
Candidate explored(const Scenario& scenario, const Eigen::MatrixXd& stocks,
                   const Eigen::VectorXd& omega, const Encoding& encoding,
                   Candidate candidate, double ceiling, double mip_gap,
                   WorkBudget& work, bool kicks = false);
/// explored on a context made once for the round (its scenario, stocks, Ω).
Candidate explored(const ExploreContext& context, const Encoding& encoding,
                   Candidate candidate, double ceiling, double mip_gap,
                   WorkBudget& work, bool kicks = false);

/// The earlier-starts search (docs/planner.md, "Earlier starts and the beam
/// walk"), for a start whose exploration is what keeps it from the ceiling:
/// `best` explored again with the kicks (the window search going on where
/// its share cut it); then the courier routes of the latest starts; then for
/// δ = 1, 2, … up to the longest window, every task at
/// earlier_starts(start_demands(formula), δ), then each task alone δ steps
/// earlier (the others at their latest), each with the greedy's and then the
/// courier routes: the candidates of start_candidates, each explored with
/// the kicks (each candidate a unit of the work; each variant, and the
/// window search on `best` first, with its own budget of search_work's
/// variant_moves, beside `work`). Then, while the best is not within
/// the solver's gap of `ceiling`, explore_routes from each of the (at most
/// 4) explored candidates of highest objective in turn, best first, each
/// with an equal part of what is left of `work`. Returns the best by
/// objective, `best` when none beats it; the variants stop when one is
/// within the gap or `work`'s net has passed. Doing a task earlier
/// frees the end
/// of the horizon, where a robot may walk anywhere; handing a pickup to
/// another robot frees the one that made it.
Candidate search_earlier_starts(const Scenario& scenario,
                                const Eigen::MatrixXd& stocks,
                                const Eigen::VectorXd& omega,
                                const Encoding& encoding,
                                const PlannerOptions& options, Candidate best,
                                double ceiling, WorkBudget& work,
                                const RoundBudget& budget, MilpSolver& solver);
/// search_earlier_starts on a context made once for the round. A candidate
/// of the variants has the generator "earlier_starts/" + its routes'
/// (delivery_routes, courier_routes); the route search appends
/// explore_routes to the improvers of the candidate it started from.
Candidate search_earlier_starts(const ExploreContext& context,
                                const Encoding& encoding,
                                const PlannerOptions& options, Candidate best,
                                double ceiling, WorkBudget& work,
                                const RoundBudget& budget, MilpSolver& solver);

}  // namespace catlas::detail
