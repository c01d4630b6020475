#include "planner/improve.hpp"

#include "catlas/monitor.hpp"
#include "catlas/tolerance.hpp"
#include "check/schedule_monitor.hpp"
#include "planner/decoder.hpp"

namespace catlas::detail {
namespace {

// Slack of the floors: solver-free changes reproduce values up to rounding.
constexpr double kFloorTolerance = kZeroTol;

}  // namespace

Acceptance::Acceptance(const Scenario& scenario, const Eigen::MatrixXd& stocks,
                       const Eigen::VectorXd& omega, double min_satisfaction,
                       double min_exploration)
    : scenario_(scenario),
      stocks_(stocks),
      omega_(omega),
      min_satisfaction_(min_satisfaction),
      min_exploration_(min_exploration) {}

std::optional<Acceptance> Acceptance::no_worse_than(
    const Scenario& scenario, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const Schedule& plan) {
  const MonitorReport base = monitor_schedule(scenario, plan, stocks);
  if (!base.feasible) return std::nullopt;
  return Acceptance(scenario, stocks, omega, base.satisfaction,
                    exploration_value(scenario, plan, omega));
}

bool Acceptance::accepts(const Schedule& plan) const {
  const double exploration =
      sight_ ? exploration_value(plan, scenario_, *sight_, omega_)
             : exploration_value(scenario_, plan, omega_);
  return accepts(plan, exploration);
}

bool Acceptance::accepts(const Schedule& plan, double exploration) const {
  if (exploration < min_exploration_ - kFloorTolerance) return false;
  const MonitorReport r = monitor_schedule(scenario_, plan, stocks_);
  return r.feasible && r.satisfaction >= min_satisfaction_ - kFloorTolerance;
}

}  // namespace catlas::detail
