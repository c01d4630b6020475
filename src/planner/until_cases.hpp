// A round whose formula has an until evaluated at time 0 only, solved as one
// round per switch time of that until (docs/formulation.md section 6,
// "Until cases"; docs/planner.md, lever 9).
// Users: plan_round.cpp (plan_round), tests/planner/test_until_cases.cpp.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "catlas/formula.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"

namespace catlas::detail {

/// An until split no further than this many switch times (b − a + 1).
inline constexpr int kMaxUntilCases = 40;

/// The cases of one until ψ1 U[a,b] ψ2 of a formula φ: formulas[i] is φ with
/// that until's interval replaced by [a + i, a + i].
struct UntilCases {
  Interval interval;                  ///< [a, b] of the until split
  std::vector<Formula> formulas;      ///< b − a + 1 of them, switch a first
  const FormulaNode* node = nullptr;  ///< the until split, a node of φ
};

/// The cases of the first until, in text order, that φ reaches through ∧
/// and ∨ only (so it is evaluated at t = 0 alone) and that has a < b and
/// b − a < kMaxUntilCases; nullopt when there is none.
///
/// Exact: at one time t the until's value is the max over its switch times,
/// z(ψ1 U[a,b] ψ2, t) = max_{c ∈ [a,b]} z(ψ1 U[c,c] ψ2, t), and ∧ (a mean)
/// and ∨ (a max) are nondecreasing in every operand, so for every plan
/// z_φ = max_c z_{φ_c}, and the round's optimum is the best of the cases'
/// optima (the exploration part of the objective is the same in all).
std::optional<UntilCases> until_cases(const Formula& formula);

/// One case's round: the scenario with the case's formula, its options and
/// its satisfaction_bound when known (null: compute it).
using CaseRound = std::function<PlanningResult(
    const Scenario&, const PlannerOptions&, const std::optional<double>*)>;

/// A round of `scenario` (whose formula has the cases `cases`) solved case by
/// case with `round` (plan_round on the whole formula of its scenario):
/// - every case's ceiling, graph_ceiling at its satisfaction_bound, is
///   computed first; the cases are solved from the highest ceiling down
///   (ties: the earlier switch first);
/// - a case whose ceiling is within the gap of the best objective found is
///   not solved (pruned), nor is one when the round's time limit has passed
///   (each case gets what is left of it);
/// - the result is the best case's plan, checked by the monitor against the
///   scenario's own formula, with best bound max over the cases of the
///   solved cases' bounds (each at most its ceiling) and the pruned ones'
///   ceilings: status optimal when the plan is within the gap of it. Its
///   statistics add `until_cases` (docs/plan-format.md).
/// nullopt when no case has a solution (the caller plans the whole formula).
/// `round` plans one case; it is handed the case's satisfaction_bound when
/// that was computed for the scenario it is given (the same formula and
/// horizon), so that the round does not compute it again.
///
/// `whole_start` (may be null) is the round of the whole formula with its
/// start only (no exact solve): its bound, the whole formula's ceiling C,
/// caps every case's ceiling (for every plan z_{φ_c} ≤ z_φ); when its start
/// is proven (within the gap of C) it is the result, no case is solved, and
/// `until_cases` says `by_whole_start`; otherwise its plan is the best so far
/// (the cases must beat it), and cases of equal ceilings are solved in the
/// order of its values on them. `switch` is then the case the plan scores
/// best on (the monitor's value on each φ_c).
///
/// `whole_search` (may be empty) plans the whole formula with the solver's
/// search within a node budget (branching on the switch first) in the time
/// it is given; it is called once, before a second case would be solved (or
/// before the first when the two highest ceilings are within the gap):
/// its bound B caps every case's ceiling and bound (a proven search prunes
/// them all), its plan is taken when better, and the cases left are ordered
/// again (`until_cases.whole_search`).
using WholeSearch = std::function<std::optional<PlanningResult>(double)>;
///
/// `case_bounds` (may be empty) gives, in the time it is handed, an upper
/// bound on every case's objective (out[i] for the case of switch a + i),
/// e.g. the LP relaxation of the whole model with the until kept to one
/// window (Encoding::switch_bounds, MilpSolver::relaxation_bounds), or
/// nullopt; called once, after the cases' ceilings are computed, it caps
/// them (`until_cases.lp_bounds`), so that cases whose relaxation is no
/// better than the best plan are not solved and the rest are solved in the
/// order of their bounds; with them `whole_search` is not called.
using CaseBounds = std::function<std::optional<std::vector<double>>(double)>;
std::optional<PlanningResult> plan_until_cases(
    const Scenario& scenario, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const PlannerOptions& options,
    MilpSolver& solver, const UntilCases& cases, const CaseRound& round,
    const PlanningResult* whole_start = nullptr,
    const WholeSearch& whole_search = {}, const CaseBounds& case_bounds = {});

}  // namespace catlas::detail
