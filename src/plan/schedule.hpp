// The working plan of the library: indices, not names. The name-based Plan
// (catlas/plan.hpp) is made from it and read into it only where files are
// written and read (to_plan, resolve).
//
// Users: schedule.cpp defines it; the check stage (replay.hpp,
// schedule_monitor.hpp), the planner (most of its headers, mip_start.cpp,
// pinned_round.cpp) and the tests of check, plan, planner and report.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"

namespace catlas::detail {

/// Where a robot is at one time step: at a state, or on an edge between
/// its endpoints.
struct Step {
  int state = -1;  ///< the state, or -1 while on an edge
  int edge = -1;   ///< the edge, or -1 while at a state
  bool on_edge() const { return edge >= 0; }
  static Step at(int q) { return Step{q, -1}; }
  static Step along(int e) { return Step{-1, e}; }
  bool operator==(const Step& o) const {
    return state == o.state && edge == o.edge;
  }
};

/// Resources a robot takes along a moving edge, departing at t.
struct Shipment {
  int t = 0;
  int edge = -1;
  std::vector<double> amounts;  ///< by resource index
};

/// One robot's route.
struct RobotRoute {
  int robot = 0;                    ///< index into scenario.robots
  std::vector<Step> steps;          ///< K+1 entries once complete
  std::vector<Shipment> shipments;  ///< by departure time
  /// The state at step k, or -1 on an edge.
  int state_at(int k) const { return steps.at(k).state; }
};

/// A plan on indices: a route per robot in scenario order, the claims and
/// the stocks it relies on (H×Q; empty when none are declared).
struct Schedule {
  int horizon = 0;
  std::vector<RobotRoute> robots;
  std::vector<Claim> claims;
  Eigen::MatrixXd stocks;
};

/// A route for robot `robot` that is at its start at k = 0 (one step).
RobotRoute start_route(const Scenario& scenario, int robot);

/// Writes a walk along `edges` from step k, where the route is at the first
/// edge's source: for an edge (u, v) of weight w entered at k', steps
/// k'+1 … k'+w−1 are on the edge and step k'+w is at v. Steps are
/// overwritten, or added past the route's end. Each edge must leave the state
/// the walk is at. Returns the step of the last arrival (k without edges).
int write_path(RobotRoute& route, const Environment& env, int k,
               const std::vector<int>& edges);

/// The robot stays at its state of step k through step k_end (overwritten,
/// or added past the route's end).
void stay(RobotRoute& route, int k, int k_end);

/// write_path from the route's last step.
void append_path(RobotRoute& route, const Environment& env,
                 const std::vector<int>& edges);

/// Waits at the route's last state until step k (nothing when the route
/// already reaches k).
void wait_until(RobotRoute& route, int k);

/// The grid of canonical_amount: 10^9 steps per unit.
inline constexpr double kAmountGrid = 1e9;
/// How far off the grid, relative to max(1, |a|), an amount is solver noise:
/// some 45 units in the last place of a double.
inline constexpr double kAmountNoise = 1e-14;

/// Solver noise off an amount: a within kAmountNoise·max(1, |a|) of a number of
/// 9 decimals, round(a·10^9)/10^9, becomes that number (the double nearest
/// to it); any other a, and |a| >= 9·10^6, is kept as it is. So
/// 0.49999999999999983 for 1/2 leaves no trace in a plan, and the same plan
/// is written whichever path found it, while an amount the planner computed
/// from the stocks (3.788794264880102) is not moved, above a pile it takes
/// all of. Only exact IEEE operations: the same bits on every machine.
double canonical_amount(double a);

/// The schedule as a plan file: names for indices, carried amounts on the
/// canonical_amount and above 0 only, stocks above 0 only.
Plan to_plan(const Scenario& scenario, const Schedule& schedule);

/// The plan on indices. Robots are matched by id (a schedule lists them in
/// scenario order); nullopt when a robot, state, edge or resource name does
/// not resolve, a robot's class or start is not the scenario's, a robot is
/// missing or listed twice, a step is on
/// an edge the environment lacks, or a carry does not follow an edge (the
/// monitor reports those as violations). Timelines keep their length;
/// `stocks` is the plan's declared stocks (zero where it names none).
std::optional<Schedule> resolve(const Scenario& scenario, const Plan& plan);

}  // namespace catlas::detail
