// The exact solve of a round's model, and the proof by the start that can
// make it unnecessary.
//
// Users (besides exact_solve.cpp, which defines it): planner (pinned_round.cpp,
// plan_round.cpp); tests: planner/test_exploration.cpp,
// planner/test_graph_start.cpp, planner/test_pipeline.cpp.
#pragma once

#include <optional>
#include <vector>

#include "catlas/solver.hpp"
#include "planner/budget.hpp"
#include "planner/candidates.hpp"
#include "planner/encoder.hpp"

namespace catlas::detail {

/// The largest objective the model can reach: J_sat at `bound` (1 without
/// one; its constant when the formula folded to one) plus the objective
/// coefficient of every exploration column y[q] at 1.
double objective_ceiling(const Encoding& encoding, std::optional<double> bound);

/// The same with the exploration part bounded by what the robots can observe
/// (exploration_ceiling, exploration_bound.hpp): never above the ceiling
/// above, below it when the robots' steps cannot see every rewarded state.
double objective_ceiling(const Scenario& scenario, const Encoding& encoding,
                         std::optional<double> bound);

/// The proof by the start: when the travel penalty is 0 and the start's
/// objective s is within the relative gap of `ceiling`
/// (ceiling − s ≤ max(1e-9, gap·|s|)), the start is optimal as CBC would
/// call it, without a search. Returns that result (status optimal, values
/// the start, best bound max(ceiling, s)), or nullopt.
std::optional<SolveResult> proof_by_start(const Candidate& start,
                                          double ceiling, double mip_gap,
                                          double travel_penalty);

/// The start as the round's result when there is no time left for the exact
/// solve: status feasible, bound max(ceiling, its objective).
SolveResult start_as_incumbent(const Candidate& start, double ceiling);

/// What the exact solve does with the round's start.
enum class StartUse {
  /// Kept beside the solver: the model is solved as without it (presolve
  /// off), and the start replaces a result that is no better (a planning
  /// round; docs/cbc.md explains why).
  kBeside,
  /// Handed to the solver as its incumbent too (options.mip_start, presolve
  /// off: for CBC a cutoff, with its feasibility pump and root cuts off), so
  /// that a small node budget is spent on plans better than the start (a
  /// repair's pinned round).
  kIncumbent,
};

/// Solves the whole model with `options` in budget.exact_solve_s() seconds.
/// A `start` is used as `use` says; either way it replaces a result that is
/// no better: the start with the solver's bound, optimal when the solver
/// finished its search or that bound is within the gap. Without a `start`
/// the options' own start, if any, goes to the solver. A plan whose bound
/// the solver does not know, or knows only above `ceiling` (a valid upper
/// bound on the objective), reports max(ceiling, its objective) as its
/// bound.
SolveResult solve_exact(const Encoding& encoding,
                        const std::optional<Candidate>& start,
                        const SolverOptions& options, const RoundBudget& budget,
                        double ceiling, MilpSolver& solver,
                        StartUse use = StartUse::kBeside);

}  // namespace catlas::detail
