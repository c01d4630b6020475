// The upper bounds on J_sat of a round (docs/planner.md, "Bounds"): the
// resource bound of a flat formula and the formula bound of any shape.
//
// Users (besides bound.cpp, which defines it): loop (repair.cpp); planner
// (pinned_round.cpp, plan_round.cpp); tests: planner/test_bound.cpp,
// planner/test_exchange.cpp, planner/test_planner.cpp,
// planner/test_property.cpp.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"

namespace catlas::detail {

/// The resource bound: an upper bound on J_sat from the stocks alone, for a
/// formula that is an ∧ (mean) or ∨ (max) of operands of which some are
/// `F[a,b] T` with resources (other operands count 1). With S_h = Σ_q B[h,q]
/// and u_ih = rs_i(h)·|R_i| it is the optimum of the small MILP
///   max mean_i z_i,  (1 + |rs_i|)·z_i − Σ_h ζ_ih ≤ 1,  z ∈ [0,1],
///   Σ_i u_ih·z_i ≤ S_h  (claims consume z·rs at every region state),
///   ζ_ih ∈ {0,1}, and ζ_ih = 0 where u_ih > S_h (a resource predicate needs
///   rs at every state of the region at once).
/// For ∨ the max of the single-task bounds. It ignores travel, time and
/// capacity, so no plan can beat it. For every other shape, formula_bound.
/// nullopt for a flat formula without resource tasks. Its solves stop at a
/// node limit (10 a column, at least 1000), or after `time_limit_s` seconds,
/// the safety net (keeping what they proved).
std::optional<double> satisfaction_bound(const Scenario& scenario,
                                         const Eigen::MatrixXd& stocks,
                                         MilpSolver& solver,
                                         double time_limit_s = 10);

/// The formula bound, for any nesting of ∧, ∨, F, G and U: the optimum (or,
/// when its search stops at the node limit of satisfaction_bound or at
/// `time_limit_s`, the proven bound) of the MILP that
/// evaluates every instance (ψ, t) the formula reaches with the monitor's
/// rules (∧ and G the mean, ∨ and F the max, U the max over the switch
/// times of ½(z_ψ2(s) + mean_{r<s} z_ψ1(r))) and the predicates at their
/// largest: a capability predicate (c, m) at τ is 1 when every region state
/// has m robots with c whose earliest arrival is at most τ, else 0; a
/// resource predicate is 1 when S_h ≥ rs(h)·|R|, else 0. A task without
/// resources is its predicate value p; a task with resources is its claim
/// c ∈ [0, p], with whole units of indivisible resources, and the claims of
/// all instances share the stock totals, Σ c·rs(h)·|R| ≤ S_h. It ignores
/// the robots' exclusivity, capacities and the stocks' travel, so no plan
/// beats it. nullopt when the model would pass 20,000 columns or 2·10⁶
/// lookups of instance values, or the search proves no bound.
std::optional<double> formula_bound(const Scenario& scenario,
                                    const Eigen::MatrixXd& stocks,
                                    MilpSolver& solver,
                                    double time_limit_s = 10);

}  // namespace catlas::detail
