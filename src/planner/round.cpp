#include "planner/round.hpp"

#include <chrono>

#include "planner/bound.hpp"

namespace catlas::detail {

SolveResult RoundSolver::solve(const MilpModel& model,
                               const SolverOptions& options) {
  SolveResult r = inner_.solve(model, options);
  if (r.status == SolveStatus::kSolverFailed) {
    if (failures_ == 0) first_ = r.message;
    ++failures_;
  }
  if (r.status == SolveStatus::kFeasible ||
      r.status == SolveStatus::kNoSolutionAtLimit)
    log_.note(r.time_cut ? SearchStop::kTime : SearchStop::kWork);
  return r;
}

Round::Round(const Scenario& scenario, const Eigen::MatrixXd& stocks_in,
             const Eigen::VectorXd& omega_in, const PlannerOptions& options_in,
             MilpSolver& backend, const std::optional<double>* known_bound)
    : sc(scenario),
      stocks(stocks_in),
      omega(omega_in),
      options(options_in),
      budget(options_in.solver.time_limit_s, std::chrono::steady_clock::now(),
             options_in.solver.stop_requested),
      solver(backend, budget.log()) {
  if (known_bound) bound_ = *known_bound;
}

std::optional<double> Round::satisfaction_bound() {
  if (!bound_)
    bound_ = detail::satisfaction_bound(sc, stocks, solver,
                                        budget.candidate_solve_s());
  return *bound_;
}

const ExploreContext& Round::explore() {
  if (!explore_) explore_.emplace(sc, stocks, omega);
  return *explore_;
}

}  // namespace catlas::detail
