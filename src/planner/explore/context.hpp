// What the exploration improvers precompute once for a scenario, stocks and
// Ω (docs/planner.md, "Exploration: the start and the bound"), and their
// tuning.
//
// Users (besides context.cpp, which defines it): planner (candidates.hpp,
// graph_start.hpp, round.hpp); planner/explore (accept.hpp, beam.hpp,
// explore.hpp, stops.hpp, walks.hpp, windows.hpp).
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "catlas/formula.hpp"
#include "catlas/scenario.hpp"
#include "plan/schedule.hpp"
#include "planner/decoder.hpp"
#include "planner/explore/distances.hpp"

namespace catlas::detail {

/// Accepted moves by name (AcceptStep::offer's `move`), over the searches
/// given the counts.
using MoveCounts = std::map<std::string, long>;

/// The exploration improvers' tuning constants.
struct ExploreTuning {
  /// Passes of the window search over all robots.
  static constexpr int kPasses = 4;
  /// Accepted changes per robot and pass of the window search.
  static constexpr int kChangesPerRobot = 12;
  /// Windows per robot undone by the kicks.
  static constexpr int kKicks = 6;
  /// The longest wait a detour earlier in the route may take from a later one.
  static constexpr int kMaxShift = 6;
  /// Partial walks kept per arrival time by the window search's beam.
  static constexpr int kBeamWidth = 48;
  /// Partial walks kept per arrival time by the reroutes' beam.
  static constexpr int kRerouteWidth = 256;
  /// The most stops a rerouted or route-searched stretch may have.
  static constexpr int kMaxStops = 4;
  /// Rounds of reroutes (each followed by the passes) while one changes.
  static constexpr int kReroutes = 4;
  /// Nodes of the exact route search per robot.
  static constexpr long kRouteNodes = 300000;
  /// Sweeps of the exact route search over the robots.
  static constexpr int kRouteSweeps = 10;
  /// The route search's nodes that count as one unit of a search's work.
  static constexpr long kRouteNodesPerUnit = 1024;
  /// Rounds of route sweeps and passes.
  static constexpr int kRouteRounds = 8;
  /// The longest horizon the route search (a recursion level a step) takes.
  static constexpr int kRouteMaxHorizon = 500;
};

/// What the exact route search reads besides the window search's tables.
struct RouteTables {
  /// seers[g][o]: the states from which a class-g robot observes o.
  std::vector<std::vector<std::vector<int>>> seers;
  /// δ_g: the most states a class-g robot newly observes per unit of travel.
  std::vector<double> fresh_per_step;
};

/// The tables every exploration search of one scenario, stocks and Ω reads:
/// made once and shared by the searches of a call site (the distances tabled
/// when their table fits a quarter of memory_limit() and
/// Distances::kMaxTableBytes, else on demand with at most
/// min(Distances::kCacheBytes, memory_limit() / 16) kept). The scenario,
/// stocks and Ω must outlive it; not safe to share between threads.
struct ExploreContext {
  ExploreContext(const Scenario& scenario, const Eigen::MatrixXd& stocks,
                 const Eigen::VectorXd& omega);

  /// The route search's tables, made at the first call.
  const RouteTables& routes() const;

  /// States observed by the plan without robot j's steps in [k0, k1).
  std::vector<char> observed_without(const Schedule& plan, size_t j, int k0,
                                     int k1) const;

  /// The steps robot j must keep, sorted: every step at which it stands in
  /// the region of a task claimed (with credit) at t, during the task's
  /// steps t … t + d.
  std::vector<int> anchors(const Schedule& plan, size_t j) const;

  const Scenario& sc;
  const Environment& env;
  const Eigen::MatrixXd& stocks;
  const Eigen::VectorXd& omega;
  const int horizon;  ///< K
  const Distances dist;
  /// By state: the least time to a state where a robot can wait
  /// (kUnreachable when none).
  std::vector<int> wait_dist;
  const SightTable sight;
  std::vector<const Task*> tasks;  ///< the formula's tasks by id

 private:
  mutable std::optional<RouteTables> routes_;
};

/// Robot route rp's state at step k (-1 on an edge).
inline int state_at(const RobotRoute& rp, int k) { return rp.state_at(k); }

}  // namespace catlas::detail
