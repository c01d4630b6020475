#include "planner/exact_solve.hpp"

#include <algorithm>
#include <cmath>

#include "catlas/tolerance.hpp"
#include "planner/exploration_bound.hpp"

namespace catlas::detail {

double objective_ceiling(const Encoding& enc, std::optional<double> bound) {
  double ceiling = enc.satisfaction.is_constant() ? enc.satisfaction.constant
                                                  : bound.value_or(1.0);
  enc.for_each_exploration_column(
      [&](int y) { ceiling += enc.model.variable(y).obj; });
  return ceiling;
}

double objective_ceiling(const Scenario& scenario, const Encoding& enc,
                         std::optional<double> bound) {
  const double satisfaction = enc.satisfaction.is_constant()
                                  ? enc.satisfaction.constant
                                  : bound.value_or(1.0);
  return satisfaction + exploration_ceiling(scenario, enc);
}

std::optional<SolveResult> proof_by_start(const Candidate& start,
                                          double ceiling, double mip_gap,
                                          double travel_penalty) {
  const double obj = start.objective;
  if (travel_penalty != 0 || !within_gap(ceiling, obj, mip_gap))
    return std::nullopt;
  SolveResult r;
  r.status = SolveStatus::kOptimal;
  r.objective = obj;
  r.best_bound = std::max(ceiling, obj);
  r.gap = relative_gap(r.best_bound, obj);
  r.values = start.assignment;
  return r;
}

SolveResult start_as_incumbent(const Candidate& start, double ceiling) {
  SolveResult r;
  r.status = SolveStatus::kFeasible;
  r.objective = start.objective;
  r.best_bound = std::max(ceiling, start.objective);
  r.gap = relative_gap(r.best_bound, r.objective);
  r.values = start.assignment;
  return r;
}

// ---- the start beside CBC --------------------------------
// The start is not handed to CBC: as a cutoff it switched off CBC's cuts and
// feasibility pump, and even with them on the cutoff alone slowed the search
// (docs/cbc.md, "The round's start stays beside CBC"). CBC solves the model as
// without a start; the start replaces a result that is no better.
namespace {
SolveResult start_beside(SolveResult r, const Candidate& start, double mip_gap,
                         double ceiling) {
  if (r.status == SolveStatus::kUnbounded) return r;
  if (has_solution(r.status) && r.objective >= start.objective) return r;
  SolveResult out;
  out.values = start.assignment;
  out.objective = start.objective;
  out.nodes = r.nodes;
  out.seconds = r.seconds;
  out.message = r.message;
  out.time_cut = r.time_cut;
  // CBC's bound holds for every plan; a finished search proved the start too
  // (it is no worse than CBC's optimum).
  const bool known =
      has_solution(r.status) || r.status == SolveStatus::kNoSolutionAtLimit;
  out.best_bound = known && r.best_bound <= ceiling ? r.best_bound : ceiling;
  out.best_bound = std::max(out.best_bound, out.objective);
  out.gap = relative_gap(out.best_bound, out.objective);
  out.status = r.status == SolveStatus::kOptimal || out.gap <= mip_gap
                   ? SolveStatus::kOptimal
                   : SolveStatus::kFeasible;
  return out;
}
}  // namespace
// ---- end the start beside CBC -----------------------------------------------

SolveResult solve_exact(const Encoding& enc,
                        const std::optional<Candidate>& start,
                        const SolverOptions& options, const RoundBudget& budget,
                        double ceiling, MilpSolver& solver, StartUse use) {
  SolverOptions so = options;
  so.time_limit_s = budget.exact_solve_s(enc.model.num_variables());
  if (start && use == StartUse::kIncumbent)
    so.mip_start = start->assignment;
  else if (start)
    so.mip_start.clear();  // the start stays beside CBC
  // Presolve off, also for a start handed over: the solver falls back on
  // solving without it when it does not fit the model.
  if (so.mip_start.empty() || use == StartUse::kIncumbent)
    so.presolve = Presolve::kOff;
  SolveResult r = solver.solve(enc.model, so);
  // A failed solve is the caller's to handle (plan_round falls back).
  if (r.status == SolveStatus::kSolverFailed) return r;
  if (start) r = start_beside(std::move(r), *start, so.mip_gap, ceiling);
  if (has_solution(r.status) && !(r.best_bound <= ceiling)) {
    r.best_bound = std::max(ceiling, r.objective);
    r.gap = relative_gap(r.best_bound, r.objective);
  }
  return r;
}

}  // namespace catlas::detail
