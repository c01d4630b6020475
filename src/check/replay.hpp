// The monitor's replay of a plan (docs/formulation.md sections 3-6): the
// plan resolved against the scenario (timelines, carries) and its stocks and
// claims replayed in time order. One replay serves the monitor (strict: what
// a plan asks for and does not get is a violation) and the simulator
// (clamping: a robot takes what is there). Private to the check stage and
// its users; like the monitor it shares no code with the MILP encoder.
//
// Users (besides replay.cpp, which defines it): check (monitor.cpp); loop
// (execution.cpp, travel.cpp); planner (graph_start.cpp); report (frames.cpp);
// tests: check/test_replay.cpp, planner/test_graph_start.cpp.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "plan/schedule.hpp"

namespace catlas::detail::check {

/// An amount as the monitor prints it ("%g").
std::string num(double x);

/// Appends Violation{id, robot, t, message} to `out`.
void add(std::vector<Violation>& out, std::string id, std::string robot, int t,
         std::string message);

/// A move of a robot: at `from` at time t, at `to` at time t + weight. A
/// move that does not arrive (`arrives` false: the robot is still on the
/// edge at K, or broke down on it) delivers nothing; its weight is then the
/// edge's longest duration (for drawing).
struct Move {
  int t = 0;
  int from = -1;
  int to = -1;
  int weight = 1;
  bool arrives = true;
};

/// A checked timeline: the state of the robot at every step (-1 while on an
/// edge or where the entry is unusable) and its valid moves. A robot that
/// broke down (RobotPlan::failed) stays where it was at `failed`
/// and counts at no state from then on (`at` still shows where it stands).
struct Trajectory {
  std::vector<int> at;
  std::vector<Move> moves;
  int failed = -1;  ///< the step of the breakdown, -1 for none
  /// Whether the robot counts at its state at step k.
  bool working(int k) const { return failed < 0 || k < failed; }
};

/// What one robot takes along one move: its carries departing then, summed.
struct Shipment {
  int robot = -1;  ///< scenario robot index
  Move move;
  Eigen::VectorXd amounts;   ///< by resource index (bad amounts left out)
  std::vector<int> carries;  ///< the carries summed, indices into the
                             ///< robot's RobotPlan::carry, ascending
};

/// A carry that names no departure of its robot's timeline (unknown state,
/// self-loop, or the timeline does not leave along that edge then).
struct UnplacedCarry {
  int robot = -1;  ///< scenario robot index
  int carry = -1;  ///< index into the robot's RobotPlan::carry
};

/// A plan resolved against the scenario.
struct ResolvedPlan {
  const Plan* plan = nullptr;  ///< the plan file's plan resolved, if any
  const std::vector<Claim>* claims = nullptr;  ///< the claims replayed
  /// By scenario robot: the index of its RobotPlan in plan->robots, -1 when
  /// the plan has none.
  std::vector<int> plan_robot;
  /// By scenario robot: its checked timeline (empty when plan_robot is -1).
  std::vector<Trajectory> trajectories;
  /// In scenario robot order, then in the order of the robot's carries.
  std::vector<Shipment> shipments;
  std::vector<UnplacedCarry> unplaced;
};

/// Matches the plan's robots to the scenario's by id and reads their
/// timelines and carries; every problem goes to `out` (monitor.unknown_robot,
/// .duplicate_robot, .missing_robot, .robot_class, .robot_start, the
/// timeline ids, the carry ids, .capacity). `plan` must outlive the result.
ResolvedPlan resolve_plan(const Scenario& sc, const Plan& plan,
                          std::vector<Violation>& out);

/// The same for a schedule (indices, nothing to look up): its timelines and
/// shipments are checked as a plan file's are (the moves, the departures of
/// the shipments, whole units, capacity). plan_robot[j] is the index of
/// robot j's route. `schedule` must outlive the result.
ResolvedPlan resolve_schedule(const Scenario& sc, const Schedule& schedule,
                              std::vector<Violation>& out);

/// A task resolved against the scenario.
struct TaskInfo {
  const Task* task = nullptr;
  std::vector<int> region;                    ///< L^{-1}(π)
  std::vector<std::pair<int, int>> caps;      ///< (capability index, cp)
  std::vector<std::pair<int, double>> needs;  ///< (resource index or -1, rs)
};

/// Robots per capability, state and time, and the replayed stocks: the
/// signals the predicates read. The predicates read only the states of the
/// tasks' regions (the watched states), so only theirs are kept by time:
/// O(K·(C + H)·W) for W watched states, not O(K·(C + H)·Q).
struct Signals {
  int horizon = 0;
  int num_states = 0;
  /// By state: its index among the watched states, -1 when in no region.
  std::vector<int> watch;
  int num_watched = 0;                   ///< W
  std::vector<std::vector<int>> counts;  ///< [capability][t * W + watch[q]]
  /// [t]: s[h, q, t] of the watched states, H×W, filled by the replay.
  std::vector<Eigen::MatrixXd> watched_stocks;
  /// [t]: s[h, q, t] of every state, H×Q; filled by the replay only when it
  /// is asked to record them (the monitor's report).
  std::vector<Eigen::MatrixXd> stocks;

  bool capability_holds(int c, int required, const std::vector<int>& region,
                        int t) const;
  bool resource_holds(int h, double required, const std::vector<int>& region,
                      int t) const;
  /// Mean of the 1 + |rs| children of the task at t (docs/formulation.md 6).
  double task_predicates(const TaskInfo& info, int t) const;
};

/// What a departing robot takes of what it planned to carry.
enum class PickupPolicy {
  /// The monitor's: min(planned, what remains); asking for more than
  /// remains (beyond the feasibility slack) is a monitor.overdraw violation.
  /// A claim outside [0, 1] (beyond the slack) is a monitor.claim_credit
  /// violation and counts nothing.
  kStrict,
  /// The simulator's: min(planned, what remains), rounded down to an integer
  /// for indivisible resources (an amount within the slack of the next
  /// integer counts as it), never an overdraw. A claim outside [0, 1] is
  /// clamped into it (a NaN counts nothing).
  kClamp,
};

/// How the replay took a claim.
enum class ClaimStatus {
  kCounted,    ///< paid in the replay
  kInvalid,    ///< names no task, its instance leaves [0, K], or its credit
               ///< is bad (monitor.claim_task, .claim_time, .claim_credit)
  kDuplicate,  ///< repeats an earlier counted claim for the same (task, t)
               ///< (monitor.claim_duplicate)
};

/// The replayed plan.
struct StockReplay {
  std::map<int, TaskInfo> tasks;  ///< by task id
  Signals signals;                ///< occupancy and the stocks s[., ., k]
  /// By plan claim: how the replay took it.
  std::vector<ClaimStatus> status;
  /// By plan claim: min(claim clamped to [0,1], value of the predicates,
  /// what the stock could pay), what the instance really got; 0 for a claim
  /// not counted.
  std::vector<double> paid;
  /// By plan claim: the credit J_sat counts, `paid` except for a task
  /// without resources, whose predicates count whatever it claims.
  std::vector<double> counted;
  /// (task id, t) -> counted, for the instances claimed.
  std::map<std::pair<int, int>, double> credit;
  /// By resolved.shipments index: the amounts really picked up.
  std::vector<Eigen::VectorXd> taken;
  /// The stocks after the last step K (its claims paid, its pickups made):
  /// what the plan leaves at every state, H×Q.
  Eigen::MatrixXd final_stocks;
  /// after[k]: the stocks after the events of step k (arrivals, claims,
  /// pickups), H×Q, k = 0..K (after[K] = final_stocks); filled only when
  /// replay_stocks is asked to record them (the viewer's stocks).
  std::vector<Eigen::MatrixXd> after;
};

/// Under PickupPolicy::kClamp, what a departing robot (scenario index
/// `robot`) at time `t` takes from the pile of resource `h` at `state`:
/// called when it plans to take more than its previous move planned to bring
/// there (when it stayed at `state` since), with `amount`, that difference,
/// and `available`, what the pile holds then beyond the load it really
/// brought; returns what it takes from the pile, clamped to [0, amount]
/// (whole units of an indivisible resource). The robot departs with its own
/// load (at most what it plans) plus that, at most what is there: nothing
/// else from the pile. The simulator's hooks (ExecutionHooks::pickup).
using PickupHook = std::function<double(int robot, int t, int state, int h,
                                        double amount, double available)>;

/// Replays the stocks from `initial` (H×Q) in time order (docs/formulation.md
/// section 4): at each k, (1) the arrivals at k join the stock, which the
/// predicates read; (2) the claims made at k are paid in task-id order
/// (claim order among equal ids), each consuming its credit times its
/// request at every state of its region; (3) departing robots, in scenario
/// robot order and resource by resource, pick up under `policy`; (4) what
/// they take arrives at k + W(e). Problems with the claims (monitor.claim_*,
/// monitor.claim: more credit than the predicates or the stock give) and
/// overdraws go to `out` under either policy. With `record_after` the
/// stocks after every step are kept in StockReplay::after. `pickup` (kClamp
/// only; may be empty) decides the pickups from piles. With `record_stocks`
/// the stocks of every state at every step are kept in
/// StockReplay::signals.stocks ((K + 1)·H·Q numbers).
StockReplay replay_stocks(const Scenario& sc, const ResolvedPlan& resolved,
                          const Eigen::MatrixXd& initial, PickupPolicy policy,
                          std::vector<Violation>& out,
                          bool record_after = false,
                          const PickupHook& pickup = {},
                          bool record_stocks = true);

}  // namespace catlas::detail::check
