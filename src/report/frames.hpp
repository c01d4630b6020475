// A plan step by step, for pictures over time (the SVG frame at a time step
// and the HTML viewer): where every robot is, what it carries and what lies
// at every state at each time step k = 0..K, and which task claims run.
// Computed by the monitor's own replay (check/replay.hpp), so that the
// numbers drawn are those `catlas check` replays. Private to the report
// stage.
//
// Users (besides frames.cpp, which defines it): report (map.cpp, viewer.cpp);
// tests: report/test_viewer.cpp.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "report/map_geometry.hpp"

namespace catlas::detail::report {

/// Where a robot is at one time step: at a state, or on the edge from→to,
/// `fraction` of the way along it (0 < fraction < 1).
struct FramePosition {
  int state = -1;
  int from = -1;
  int to = -1;
  double fraction = 0;
  bool on_edge() const { return state < 0 && from >= 0; }
  bool known() const { return state >= 0 || from >= 0; }
  bool operator==(const FramePosition& o) const {
    return state == o.state && from == o.from && to == o.to;
  }
};

/// One robot over time.
struct RobotFrames {
  int robot = -1;                     ///< scenario robot index
  int plan_robot = -1;                ///< index into Plan::robots
  std::vector<FramePosition> at;      ///< k = 0..K
  std::vector<Eigen::VectorXd> load;  ///< k = 0..K: by resource, what it
                                      ///< carries away from k (taken at a
                                      ///< departure at or before k, arriving
                                      ///< after k)
};

/// One claim of the plan as the replay took it.
struct ClaimFrames {
  int claim = -1;  ///< index into Plan::claims
  int task = 0;
  int t = 0;
  int duration = 0;   ///< the instance runs over [t, t + duration]
  std::string label;  ///< the task's label π
  std::vector<int> region;
  double claimed = 0;  ///< the credit the plan claims
  double counted = 0;  ///< the credit J_sat counts (the monitor's)
  bool valid = false;  ///< the replay counted it (not invalid, no repeat)
};

/// A plan step by step.
struct PlanFrames {
  int horizon = 0;
  std::vector<RobotFrames> robots;      ///< in scenario robot order
  std::vector<Eigen::MatrixXd> stocks;  ///< k = 0..K: H×Q after step k
  std::vector<ClaimFrames> claims;      ///< in plan order
  MonitorReport report;                 ///< monitor_plan's verdict
};

/// Throws InputError "render.plan" (the JSON path in `file`) for every state
/// the plan's timelines name that the scenario does not have.
void check_plan_states(const Environment& env, const Plan& plan,
                       const std::string& file);

/// The plan replayed from `initial` (H×Q) by the monitor's replay (strict
/// pickups, as `catlas check`): positions from the timelines (an edge entry
/// of a valid move gets its fraction, any other one 1/2), loads from what
/// each departure really took, stocks after every step. Robots the scenario
/// does not have, or that the plan lacks, are left out. Throws as
/// check_plan_states.
PlanFrames plan_frames(const Scenario& sc, const Plan& plan,
                       const Eigen::MatrixXd& initial,
                       const std::string& file = "");

/// Where robot `robot` (scenario index) of the executed frames first differs
/// from the planned ones: its position or its load.
struct Parting {
  int robot = -1;
  int t = -1;
  std::string what;  ///< e.g. "at q3, planned on q2->q5" or "carries 2 h1,
                     ///< planned 3 h1"
};

/// Every robot of both whose position or load differ at some step, at the
/// first such step, in scenario robot order.
std::vector<Parting> partings(const Scenario& sc, const PlanFrames& planned,
                              const PlanFrames& executed);

/// The radius in pixels of a robot's dot on the map.
double robot_radius(const MapGeometry& geo);

/// Every robot's pixel position at every step (by PlanFrames::robots, then
/// k): at a state, its slot in a small grid of the robots standing there
/// (in robot order) around the state's centre; on an edge, its point along
/// the edge, robots at the same point side by side across it.
std::vector<std::vector<Point>> robot_pixels(const MapGeometry& geo,
                                             const PlanFrames& frames);

/// A load or a stock column as text: "2 h1, 0.5 h2" ("nothing" if empty).
std::string amounts_text(const Scenario& sc, const Eigen::VectorXd& v);

}  // namespace catlas::detail::report
