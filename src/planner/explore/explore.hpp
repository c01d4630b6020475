// The exploration improvers (docs/planner.md, "Exploration: the start and
// the bound"): the plan's waits and the slack of its routes turned into
// walks through uncertain states, each change kept by one accept step
// (accept.hpp).
//
// Users (besides explore.cpp, which defines it): planner (candidates.cpp,
// margin.cpp); tests: planner/test_exploration.cpp.
#pragma once

#include <Eigen/Core>

#include "catlas/scenario.hpp"
#include "plan/schedule.hpp"
#include "planner/deadline.hpp"
#include "planner/explore/accept.hpp"
#include "planner/explore/context.hpp"

namespace catlas::detail {

/// Exploration improver: every stretch in which a robot waits at one state
/// is replaced, one at a time, by a greedy walk through the states that add
/// the most uncertainty Ω per unit of travel time (back in time, or for the
/// final stretch ending where it can wait); a walk is kept when it raises
/// J_exp and Acceptance::no_worse_than(plan) accepts it. Returns `plan`
/// unchanged when the monitor finds it infeasible on the stocks.
Schedule improve_exploration(const Scenario& scenario, const Schedule& plan,
                             const Eigen::MatrixXd& stocks,
                             const Eigen::VectorXd& omega);

/// Exploration window search, for a start that is not yet within the gap of
/// the ceiling: passes over the robots until one changes nothing; in each,
/// for each robot, repeatedly the first window of its route (most slack
/// first) whose walk raises J_exp and that Acceptance::no_worse_than(plan)
/// accepts. A window is a pair of steps at states with no shipment departing
/// between them and at least two steps more than the shortest way from the
/// first's state to the second's (or, ending at K, to a state where the robot
/// can wait): between two of the route's events (0, K, the ends of its
/// waits, its shipments' departures and arrivals) and from the start or to
/// the end of a wait from or to each of its steps (a robot that has to be at
/// a region for part of a wait is free for the rest). The walk goes from the
/// first state, greedily by Ω per unit of time or by Ω per target, and is at
/// the second state by the second step (the shortest way back always fits),
/// waiting there. When no window helps, a shifted detour: a later wait gives
/// Δ ≤ 6 of its steps to an earlier step k0 (everything from k0 to the wait,
/// shipments included, Δ later) and the Δ steps become a walk back to k0's
/// state. Stops with what it has once `work` is spent: a unit a move tried
/// (a walk, a kick, a detour; docs/planner.md, "Work budgets"). Returns
/// `plan` unchanged when the monitor finds it infeasible on the stocks.
/// (docs/planner.md, "Exploration: the start and the bound".)
/// With `kicks`, once a pass changes nothing: for each robot, its walk in
/// each of its 6 windows of most slack undone (a shortest path, then a
/// wait), the other robots' routes searched again with it last, and the
/// result kept when its J_exp is higher and the rule accepts it.
Schedule explore_windows(const Scenario& scenario, const Schedule& plan,
                         const Eigen::MatrixXd& stocks,
                         const Eigen::VectorXd& omega, WorkBudget& work,
                         bool kicks = false);

/// The exact route search (docs/planner.md, "The exact route"): sweeps over
/// the robots, each robot's whole route searched again depth-first with the
/// others' fixed (its anchors kept, the stops of each stretch between them in
/// any order), the best walk kept when J_exp does not fall, the route
/// changed and the monitor accepts the plan; then the window search's
/// passes. Stops with what it has once `work` is spent (a unit a move tried
/// or 1024 nodes of the depth-first search).
Schedule explore_routes(const Scenario& scenario, const Schedule& plan,
                        const Eigen::MatrixXd& stocks,
                        const Eigen::VectorXd& omega, WorkBudget& work);

/// The same three on a context made once (its scenario, stocks and Ω), for
/// a call site that runs several: each accepted
/// move counted by name into `moves` when given.
Schedule improve_exploration(const ExploreContext& context,
                             const Schedule& plan, MoveCounts* moves = nullptr);
Schedule explore_windows(const ExploreContext& context, const Schedule& plan,
                         WorkBudget& work, bool kicks = false,
                         MoveCounts* moves = nullptr);
Schedule explore_routes(const ExploreContext& context, const Schedule& plan,
                        WorkBudget& work, MoveCounts* moves = nullptr);

}  // namespace catlas::detail
