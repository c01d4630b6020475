// The monitor on the library's index-based plans: the same referee as
// monitor_plan, without the names to look up (for the planner's improvers,
// which check every trial).
//
// Defined in check/monitor.cpp. Users: planner (candidates.cpp,
// graph_start.cpp, improve.cpp, improve.hpp); tests:
// check/test_schedule_monitor.cpp, planner/test_graph_start.cpp.
#pragma once

#include <Eigen/Core>

#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"
#include "plan/schedule.hpp"

namespace catlas::detail {

/// monitor_plan for a schedule: every check of the plan file's (horizon,
/// moves and travel times, shipments on departures, whole units, capacity,
/// claims, overdraws) but the name lookups, with the same J_sat. The
/// report's stocks by step ((K + 1)·H·Q numbers) are filled only with
/// `stock_history`; without, the replay keeps the stocks of the tasks'
/// regions alone.
MonitorReport monitor_schedule(const Scenario& scenario,
                               const Schedule& schedule,
                               const Eigen::MatrixXd& initial,
                               bool stock_history = false);

}  // namespace catlas::detail
