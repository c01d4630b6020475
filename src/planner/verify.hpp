// The referee of a round's final plan.
// Users: plan_round.cpp, until_cases.cpp.
#pragma once
#include <Eigen/Core>

#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"

namespace catlas::detail {

/// The monitor's verdict on a round's final plan: an infeasible plan, or one
/// it scores below the MILP's J_sat by more than kFeasibilityTol (1e-6), is
/// a bug (InternalError).
MonitorReport verify(const Scenario& scenario, const Plan& plan,
                     const Eigen::MatrixXd& stocks, double milp_satisfaction);

}  // namespace catlas::detail
