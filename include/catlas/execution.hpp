// Executing a plan against the ground truth, and what the robots observe
// while doing so (docs/formulation.md sections 9 and 10). Only this stage and
// the scoring monitor ever look at scenario.truth.
#pragma once

#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "catlas/belief.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"

namespace catlas {

/// One measurement z of resource `resource` at state `state` taken by a
/// robot of class `cls`, with the class's noise σ_{g,h} = `sigma`.
struct Observation {
  int cls = 0;
  int state = 0;
  int resource = 0;
  double value = 0;
  double sigma = 0;
};

/// What really happened when a plan was executed.
struct Execution {
  /// The plan as executed: the same timelines; every carry holds what the
  /// robot really took along; every claim (in the input plan's order, a
  /// repeat of an earlier claim for the same instance left out) holds the
  /// credit really paid; stocks are the truth; status "executed";
  /// satisfaction is the J_sat achieved on the truth.
  Plan executed;
  /// monitor_plan(scenario, executed, scenario.truth): feasible by
  /// construction; its satisfaction is J_sat on the truth.
  MonitorReport report;
  /// States observed by at least one robot (union over classes), ascending.
  std::vector<int> observed_states;
  /// What the executed plan leaves after step K (H×Q): the truth less what
  /// the claims consumed, with what the robots carried at the states they
  /// dropped it (a plan's moves end by K, so nothing is on the way). Never
  /// negative; a whole number for an indivisible resource.
  Eigen::MatrixXd left;
};

/// One pickup from a pile during a simulation: robot `robot` departing
/// `state` at time `t` plans to take `amount` of `resource` from the pile
/// there (its planned load less what its previous move planned to bring
/// there, when it stayed at `state` since), and the pile holds `available`
/// then (beyond the load it really brought).
struct Pickup {
  std::string robot;
  int t = 0;
  std::string state;
  std::string resource;
  double amount = 0;
  double available = 0;
};

/// What a user's model of the world changes in a simulation (Python's
/// catlas.simulate(pickup=, stops=)): the pickups, and robots that stop.
struct ExecutionHooks {
  /// Returns what the robot really takes from the pile, clamped to
  /// [0, amount] (rounded down to whole units of an indivisible resource)
  /// and then to what is there; it departs with that and its own load (at
  /// most what it planned), nothing else. Empty: it takes what it planned,
  /// as far as there is. Not called at a state that is not an exchange state
  /// (nothing is taken there).
  std::function<double(const Pickup&)> pickup;
  /// By robot id: the time from which the robot stays where it is (a
  /// breakdown): at a state at that time it waits there to the end of the
  /// horizon; on an edge it stops at the edge's end. It departs no more and
  /// carries nothing further; the claims the plan made are paid by what the
  /// robots really do. Its stop state must have a self-loop (robots wait only
  /// on self-loops): otherwise InputError "simulate.stop" at `where`.
  std::map<std::string, int> stops;
  std::string where = "<stops>";  ///< names the stops in errors
  bool empty() const { return !pickup && stops.empty(); }
};

/// `plan` with its robots stopped as `stops` says (ExecutionHooks::stops).
/// InputError "simulate.stop" (at `where`, JSON path /ROBOT) for a robot the
/// plan does not have, a time outside [0, K], or a stop state without a
/// self-loop.
Plan stop_robots(const Scenario& scenario, const Plan& plan,
                 const std::map<std::string, int>& stops,
                 const std::string& where);

/// Simulates `plan` against the ground truth R = scenario.truth.
///
/// Robots follow their timelines. Stocks start at R and are replayed in time
/// order, by the monitor's own replay (the same events, order and
/// tolerances; only the pickups differ, step 3); at each time k:
///  1. predicates are evaluated on s[·,·,k] (arrivals at k included);
///  2. the claims made at k are paid in task-id order (claim order among
///     equal ids): an instance of a resource-requesting task counts
///     c = min(claim clamped to [0,1], value of its predicates,
///     min(1, min_{q∈region, h∈rs} rest[h,q]/rs(h))), rounded down to the
///     largest credit that consumes whole units of every indivisible h
///     (whole_unit_credit), and consumes c·rs(h) at every state of its
///     region; a task without resources counts the
///     value of its predicates (its executed claim is min(claim, value)); a
///     claim repeating an earlier one for the same (task, k) pays nothing
///     and is left out of the executed plan, as the monitor counts only the
///     first;
///  3. departing robots, in scenario robot order and resource by resource,
///     take min(planned amount, what truly remains at the state), rounded
///     down to an integer for indivisible resources;
///  4. what remains stays; the carried amounts arrive at k + W(e).
/// The executed plan is then scored by the monitor.
///
/// Throws InternalError when the plan's trajectories are infeasible (the
/// executor assumes a plan the monitor accepts), when a carry does not name
/// a known edge and resources that the robot's timeline takes at its time,
/// or when the monitor rejects the executed plan (e.g. a claim naming no
/// task, or above the capacity).
Execution execute_plan(const Scenario& scenario, const Plan& plan);
/// The same with a user's model of the world (ExecutionHooks): the robots
/// stopped first (stop_robots), then at step 3 every pickup from a pile
/// takes what `hooks.pickup` says (at most what it planned and what is
/// there). The executed plan's carries hold what was really taken.
Execution execute_plan(const Scenario& scenario, const Plan& plan,
                       const ExecutionHooks& hooks);

/// The states a class-`cls` robot observes during `plan`: every state within
/// the class's sensor radius ρ_g (hops ignoring edge direction,
/// states_within_hops) of some state one of its robots occupies at some
/// k = 0..K (timeline entries on an edge occupy no state), ascending. Note
/// that the planner's J_exp counts only k < K (docs/formulation.md section 7),
/// so this set contains the one the planner aimed at. Throws InternalError for
/// an unknown state or robot class in the plan.
std::vector<int> observed_states(const Scenario& scenario, const Plan& plan,
                                 int cls);

/// One measurement per (class, observed state, resource) for this iteration:
/// z = R[h,q] + σ_{g,h}·ε with ε ~ N(0, 1), and exactly z = 0 where
/// R[h,q] = 0 (presence is perfect); Observation::sigma is σ_{g,h} in both
/// cases. Draws happen in a fixed order (classes by index, states ascending,
/// resources by index), one ε per measurement, drawn also when it is not
/// used, so a given rng state always yields the same noise for the same
/// (class, state, resource) sequence. std::normal_distribution's algorithm
/// is implementation-defined: results are reproducible with one standard
/// library (libstdc++ here), not across libraries.
std::vector<Observation> observe(const Scenario& scenario, const Plan& executed,
                                 std::mt19937_64& rng);

/// The same, measuring `stocks` (H×Q) instead of scenario.truth (the loop
/// without reset measures what a round left, docs/formulation.md section 11).
std::vector<Observation> observe(const Scenario& scenario, const Plan& executed,
                                 const Eigen::MatrixXd& stocks,
                                 std::mt19937_64& rng);

/// Applies kalman_update for every observation, in order.
void update_belief(Belief& belief,
                   const std::vector<Observation>& observations);

}  // namespace catlas
