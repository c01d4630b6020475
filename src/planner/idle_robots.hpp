// The robots a round's objective cannot see, left out of its model and put
// back waiting at their starts (docs/formulation.md section 6, "Robots the
// objective cannot see"; docs/planner.md, lever 10).
// Users: plan_round.cpp (plan_round), tests/planner/test_idle_robots.cpp.
#pragma once
#include <string>
#include <vector>

#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"

namespace catlas::detail {

/// The robots of `scenario` (indices into scenario.robots, ascending) that
/// can add nothing to the round's objective J_sat + w·α·J_exp − λ·travel:
/// robot j of class g is idle when
/// - w·α ≤ 0 (the objective has no exploration term),
/// - no task of the formula names a capability of g (not even with count 0),
/// - g can carry nothing (capacity 0) of every resource a task names, and
/// - j's start state has a self-loop (j can wait there for the whole
///   horizon).
/// Then for every plan P of the round, P with j waiting at its start is a
/// plan too (j is in no other robot's rows), with the same J_sat (a task's
/// value depends on the counts of the capabilities it names and the
/// resources delivered to it, and j adds to none) and no more travel
/// (λ ≥ 0): the round's optimum is the optimum of the scenario without the
/// idle robots.
std::vector<int> idle_robots(const Scenario& scenario,
                             const EncoderOptions& options);

/// `scenario` without the robots `idle` (indices, ascending); the classes,
/// and every other robot's id and start, unchanged.
Scenario without_robots(const Scenario& scenario, const std::vector<int>& idle);

/// `plan`, a plan of without_robots(scenario, idle), with the robots `idle`
/// waiting at their starts at every step 0…plan.horizon and carrying
/// nothing, every robot in the scenario's order. A plan without robots (a
/// round without one) is returned as it is.
Plan with_waiting_robots(const Scenario& scenario, Plan plan,
                         const std::vector<int>& idle);

}  // namespace catlas::detail
