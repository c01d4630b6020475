#include "planner/exact_solve.hpp"

#include <algorithm>
#include <cmath>

#include "catlas/tolerance.hpp"
#include "planner/exploration_bound.hpp"

namespace catlas {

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
  if (travel_penalty != 0 ||
      ceiling - obj > std::max(kZeroTol, mip_gap * std::abs(obj)))
    return std::nullopt;
  SolveResult r;
  r.status = SolveStatus::kOptimal;
  r.objective = obj;
  r.best_bound = std::max(ceiling, obj);
  r.gap = (r.best_bound - obj) / std::max(kZeroTol, std::abs(obj));
  r.values = start.assignment;
  return r;
}

SolveResult start_as_incumbent(const Candidate& start, double ceiling) {
  SolveResult r;
  r.status = SolveStatus::kFeasible;
  r.objective = start.objective;
  r.best_bound = std::max(ceiling, start.objective);
  r.gap =
      (r.best_bound - r.objective) / std::max(kZeroTol, std::abs(r.objective));
  r.values = start.assignment;
  return r;
}

SolveResult solve_exact(const Encoding& enc,
                        const std::optional<Candidate>& start,
                        const SolverOptions& options, const RoundBudget& budget,
                        double ceiling, MilpSolver& solver) {
  SolverOptions so = options;
  so.time_limit_s = budget.exact_solve_s();
  if (start) so.mip_start = start->assignment;
  if (so.mip_start.empty()) so.presolve = Presolve::kOff;
  SolveResult r = solver.solve(enc.model, so);
  if (has_solution(r.status) && !(r.best_bound <= ceiling)) {
    r.best_bound = std::max(ceiling, r.objective);
    r.gap = (r.best_bound - r.objective) /
            std::max(kZeroTol, std::abs(r.objective));
  }
  return r;
}

}  // namespace catlas
