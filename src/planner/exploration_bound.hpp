// A bound on the exploration part of the objective (docs/planner.md,
// "Exploration: the start and the bound").
//
// Users (besides exploration_bound.cpp, which defines it): planner
// (exact_solve.cpp, graph_start.cpp); tests: planner/test_exploration.cpp.
#pragma once

#include "catlas/scenario.hpp"
#include "planner/encoder.hpp"

namespace catlas::detail {

/// The number of states robot `robot` can observe at the steps k < K:
/// |Sees(start)| + ⌊(K − 1)·δ⌋, where Sees(p) = {q : p ∈ Ball_ρ(q)} and δ is
/// the largest |Sees(v) \ Sees(u)| / W(e) over the moving edges e = (u, v)
/// (the robot is at a state again only at the end of a move, the last by
/// K − 1), and at most the number of states.
int observation_capacity(const Scenario& scenario, int robot, int horizon);

/// An upper bound on the exploration part Σ_q w·α·Ω(q)·y[q] of the model's
/// objective: the largest C of the exploration columns' objective
/// coefficients, C = Σ_r observation_capacity(r) (no state counts twice; a
/// state no robot can reach in time has no column), and at most the sum of
/// all of them.
double exploration_ceiling(const Scenario& scenario, const Encoding& encoding);

}  // namespace catlas::detail
