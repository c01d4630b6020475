// Class-level MILP solution to one trajectory per robot (docs/formulation.md
// section 12).
//
// Users (besides decoder.cpp, which defines it): planner (candidates.cpp,
// explore/accept.cpp, explore/context.hpp, explore/walks.cpp, graph_start.cpp,
// improve.cpp, improve.hpp, margin.cpp, pinned_round.cpp, plan_round.cpp);
// tests: planner/test_decoder.cpp, planner/test_exploration.cpp,
// planner/test_margin.cpp, planner/test_mip_start.cpp,
// planner/test_pipeline.cpp, planner/test_planner.cpp.
#pragma once

#include <vector>

#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "plan/schedule.hpp"
#include "planner/encoder.hpp"

namespace catlas::detail {

/// Decomposes the integer class flows x[e,g,k] into one timeline per robot
/// (robots of a class are interchangeable: at every (q, k) the robots that
/// are there take the departing edges in edge order, robots in id order),
/// splits each edge's carried resources among the robots on it within each
/// robot's capacity (indivisible amounts first, in whole units), and lists a
/// claim for every resource-requesting task instance with positive credit.
/// Throws InternalError if the flows do not decompose (a broken model).
/// The schedule's stocks are the encoding's.
Schedule decode_schedule(const Scenario& scenario, const Encoding& encoding,
                         const std::vector<double>& values);

/// J_exp of a plan as section 7 counts it: Σ Ω(q) over the states q within
/// ρ_g hops of a state occupied by a class-g robot at some k < K.
double exploration_value(const Scenario& scenario, const Schedule& schedule,
                         const Eigen::VectorXd& omega);

/// What a robot of each class observes from each state: sight[g][q] =
/// states_within_hops(q, ρ_g).
using SightTable = std::vector<std::vector<std::vector<int>>>;
SightTable sight_table(const Scenario& scenario);

/// exploration_value with the observed states looked up in `sight` (made
/// once by sight_table) instead of searched at every step.
double exploration_value(const Schedule& schedule, const Scenario& scenario,
                         const SightTable& sight, const Eigen::VectorXd& omega);

}  // namespace catlas::detail
