// The independent CaTL monitor: checks a plan's feasibility and computes the
// partial satisfaction J_sat it achieves (docs/formulation.md sections 4-6). It
// shares no code with the MILP encoder: it is the referee.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"

namespace catlas {

/// One reason a plan is infeasible.
struct Violation {
  std::string id;     ///< stable id, e.g. "monitor.no_edge", "monitor.capacity"
  std::string robot;  ///< robot id, empty if not robot-specific
  int t = -1;         ///< time step, -1 if not time-specific
  std::string message;
  std::string to_string() const;
};

/// The monitor's verdict on a plan.
struct MonitorReport {
  bool feasible = true;
  std::vector<Violation> violations;
  double satisfaction = 0;  ///< J_sat = z_φ(0), in [0, 1]
  bool satisfied = false;   ///< Boolean semantics hold (J_sat == 1)
  /// Credit counted per claim, same order as plan.claims.
  std::vector<double> claim_credit;
  /// Stocks s[h, q, k] after replay: stocks[k] is H×Q.
  std::vector<Eigen::MatrixXd> stocks;
};

/// Checks `plan` against `scenario`, with the initial stocks `initial`
/// (H×Q: the truth, or the plan's own declared stocks).
MonitorReport monitor_plan(const Scenario& scenario, const Plan& plan,
                           const Eigen::MatrixXd& initial);

/// The plan's declared stocks as an H×Q matrix (unknown names are reported
/// as violations by monitor_plan; here they throw InputError "plan.stocks").
Eigen::MatrixXd declared_stocks(const Scenario& scenario, const Plan& plan);

}  // namespace catlas
