#include "planner/verify.hpp"

#include <string>

#include "catlas/error.hpp"
#include "catlas/tolerance.hpp"

namespace catlas::detail {

MonitorReport verify(const Scenario& sc, const Plan& plan,
                     const Eigen::MatrixXd& stocks, double milp_satisfaction) {
  MonitorReport check = monitor_plan(sc, plan, stocks);
  if (!check.feasible) {
    std::string msg = "the monitor finds the decoded plan infeasible:";
    for (const auto& v : check.violations) msg += "\n  " + v.to_string();
    throw InternalError(msg);
  }
  if (check.satisfaction < milp_satisfaction - kFeasibilityTol)
    throw InternalError(
        "the monitor scores the plan " + std::to_string(check.satisfaction) +
        " but the MILP claims " + std::to_string(milp_satisfaction));
  return check;
}

}  // namespace catlas::detail
