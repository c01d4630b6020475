#include "catlas/execution.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "catlas/error.hpp"
#include "catlas/io.hpp"
#include "check/replay.hpp"

namespace catlas {

namespace {

namespace check = detail::check;

std::string describe(const MonitorReport& report) {
  std::string out;
  for (const Violation& v : report.violations) out += "\n  " + v.to_string();
  return out;
}

std::map<std::string, std::map<std::string, double>> stocks_by_name(
    const Scenario& scenario, const Eigen::MatrixXd& stocks) {
  std::map<std::string, std::map<std::string, double>> out;
  for (int h = 0; h < stocks.rows(); ++h)
    for (int q = 0; q < stocks.cols(); ++q)
      if (stocks(h, q) != 0)
        out[scenario.resources[h].name][scenario.env.state(q).id] =
            stocks(h, q);
  return out;
}

/// Replays the plan against the truth with the monitor's replay, clamping
/// (check/replay.hpp), and writes into `executed` the amounts really carried
/// and the credit really paid; returns what the plan leaves after step K.
Eigen::MatrixXd replay(const Scenario& scenario, Plan& executed,
                       const ExecutionHooks* hooks) {
  std::vector<Violation> problems;  // the monitor judges the executed plan
  const check::ResolvedPlan resolved =
      check::resolve_plan(scenario, executed, problems);
  for (const check::UnplacedCarry& u : resolved.unplaced) {
    const RobotPlan& robot = executed.robots[resolved.plan_robot[u.robot]];
    const Carry& c = robot.carry[u.carry];
    throw InternalError("plan robot " + robot.id + " carries along " + c.from +
                        "->" + c.to + " at t=" + std::to_string(c.t) +
                        ", which its timeline does not take then");
  }
  check::PickupHook pickup;
  if (hooks && hooks->pickup)
    pickup = [&](int robot, int t, int state, int h, double amount,
                 double available) {
      return hooks->pickup(
          Pickup{scenario.robots[robot].id, t, scenario.env.state(state).id,
                 scenario.resources[h].name, amount, available});
    };
  const check::StockReplay rep = check::replay_stocks(
      scenario, resolved, scenario.truth, check::PickupPolicy::kClamp, problems,
      /*record_after=*/false, pickup, /*record_stocks=*/false);

  // What each robot took, handed to its carries in their order.
  for (size_t i = 0; i < resolved.shipments.size(); ++i) {
    const check::Shipment& ship = resolved.shipments[i];
    RobotPlan& robot = executed.robots[resolved.plan_robot[ship.robot]];
    Eigen::VectorXd left = rep.taken[i];
    for (int index : ship.carries) {
      for (auto& [name, amount] : robot.carry[index].amounts) {
        const int h = scenario.find_resource(name);
        if (h < 0)
          throw InternalError("plan robot " + robot.id +
                              " carries unknown resource '" + name + "'");
        const double planned =
            std::isfinite(amount) && amount > 0 ? amount : 0.0;
        amount = std::min(planned, left[h]);
        left[h] -= amount;
      }
    }
  }

  // The credit each claim really got (0 for one the monitor rejects, such as
  // a claim naming no task); a repeat of an earlier claim for the same
  // instance got nothing and goes.
  std::vector<Claim> claims;
  for (size_t i = 0; i < executed.claims.size(); ++i) {
    if (rep.status[i] == check::ClaimStatus::kDuplicate) continue;
    claims.push_back(executed.claims[i]);
    claims.back().credit = rep.paid[i];
  }
  executed.claims = std::move(claims);
  return rep.final_stocks;
}

/// The stocks left, cleaned of rounding: never negative, whole numbers for
/// indivisible resources (claims and pickups move whole units of them, up to
/// rounding error).
Eigen::MatrixXd clean_stocks(const Scenario& scenario, Eigen::MatrixXd stocks) {
  stocks = stocks.cwiseMax(0.0);
  for (int h = 0; h < stocks.rows(); ++h)
    if (!scenario.resources.at(h).divisible)
      for (int q = 0; q < stocks.cols(); ++q)
        stocks(h, q) = std::max(0.0, std::round(stocks(h, q)));
  return stocks;
}

}  // namespace

Plan stop_robots(const Scenario& scenario, const Plan& plan,
                 const std::map<std::string, int>& stops,
                 const std::string& where) {
  Plan out = plan;
  for (const auto& [id, when] : stops) {
    const SourceLocation at{where, 0, 0, json_pointer_key(id)};
    auto robot = std::find_if(out.robots.begin(), out.robots.end(),
                              [&](const RobotPlan& r) { return r.id == id; });
    if (robot == out.robots.end())
      throw InputError("simulate.stop", at,
                       "the plan has no robot '" + id + "'");
    std::vector<PlanStep>& timeline = robot->timeline;
    const int last = static_cast<int>(timeline.size()) - 1;
    if (when < 0 || when > last)
      throw InputError("simulate.stop", at,
                       "expected a time in [0, " + std::to_string(last) +
                           "], found " + std::to_string(when));
    // On an edge then: it stops at the edge's end.
    int stop = when;
    while (stop < last && timeline[stop].on_edge()) ++stop;
    if (timeline[stop].on_edge()) continue;  // the monitor names this plan
    const std::string state = timeline[stop].state;
    const int q = scenario.env.find_state(state);
    if (stop < last && q >= 0 && scenario.env.self_loop(q) < 0)
      throw InputError("simulate.stop", at,
                       "robot '" + id + "' stops at '" + state +
                           "' at t=" + std::to_string(stop) +
                           ", which has no self-loop: a robot waits only on "
                           "self-loops");
    for (int t = stop; t <= last; ++t) timeline[t] = PlanStep::at(state);
    robot->carry.erase(
        std::remove_if(robot->carry.begin(), robot->carry.end(),
                       [&](const Carry& c) { return c.t >= stop; }),
        robot->carry.end());
  }
  return out;
}

Execution execute_plan(const Scenario& scenario, const Plan& plan) {
  return execute_plan(scenario, plan, ExecutionHooks{});
}

Execution execute_plan(const Scenario& scenario, const Plan& given,
                       const ExecutionHooks& hooks) {
  const Plan plan = hooks.stops.empty() ? given
                                        : stop_robots(scenario, given,
                                                      hooks.stops, hooks.where);
  Plan trajectories = plan;
  trajectories.claims.clear();
  trajectories.stocks.clear();
  for (RobotPlan& robot : trajectories.robots) robot.carry.clear();
  const MonitorReport moves =
      monitor_plan(scenario, trajectories, scenario.truth);
  if (!moves.feasible)
    throw InternalError(
        "execute_plan: the plan's trajectories are infeasible:" +
        describe(moves));

  Execution out;
  out.executed = plan;
  Plan& executed = out.executed;
  executed.status = "executed";
  executed.exploration.reset();
  executed.objective.reset();
  executed.stocks = stocks_by_name(scenario, scenario.truth);
  out.left = clean_stocks(scenario, replay(scenario, executed, &hooks));

  out.report = monitor_plan(scenario, executed, scenario.truth);
  if (!out.report.feasible)
    throw InternalError("execute_plan: the monitor rejects the executed plan:" +
                        describe(out.report));
  executed.satisfaction = out.report.satisfaction;

  std::vector<bool> seen(scenario.env.num_states(), false);
  for (int g = 0; g < scenario.num_classes(); ++g)
    for (int q : observed_states(scenario, executed, g)) seen[q] = true;
  for (int q = 0; q < scenario.env.num_states(); ++q)
    if (seen[q]) out.observed_states.push_back(q);
  return out;
}

std::vector<int> observed_states(const Scenario& scenario, const Plan& plan,
                                 int cls) {
  CATLAS_CHECK(cls >= 0 && cls < scenario.num_classes(), "bad class index");
  const int Q = scenario.env.num_states();
  const int radius = scenario.classes[cls].sensor.radius;
  // The plan read as the monitor reads it (the one resolver of plan files):
  // where each of the class's robots stands at each step.
  std::vector<Violation> problems;
  const check::ResolvedPlan resolved =
      check::resolve_plan(scenario, plan, problems);
  std::vector<bool> occupied(Q, false);
  for (size_t r = 0; r < scenario.robots.size(); ++r)
    if (scenario.robots[r].cls == cls)
      for (int q : resolved.trajectories[r].at)
        if (q >= 0) occupied[q] = true;
  std::vector<bool> seen(Q, false);
  for (int q = 0; q < Q; ++q)
    if (occupied[q])
      for (int p : states_within_hops(scenario.env, q, radius)) seen[p] = true;
  std::vector<int> out;
  for (int q = 0; q < Q; ++q)
    if (seen[q]) out.push_back(q);
  return out;
}

std::vector<Observation> observe(const Scenario& scenario, const Plan& executed,
                                 std::mt19937_64& rng) {
  return observe(scenario, executed, scenario.truth, rng);
}

std::vector<Observation> observe(const Scenario& scenario, const Plan& executed,
                                 const Eigen::MatrixXd& stocks,
                                 std::mt19937_64& rng) {
  CATLAS_CHECK(stocks.rows() == scenario.num_resources() &&
                   stocks.cols() == scenario.env.num_states(),
               "observed stocks must be H x Q");
  const int H = scenario.num_resources();
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Observation> out;
  for (int g = 0; g < scenario.num_classes(); ++g) {
    const auto& sigma = scenario.classes[g].sensor.sigma;
    CATLAS_CHECK(sigma.empty() || static_cast<int>(sigma.size()) == H,
                 "sensor sigma does not match the resources");
    for (int q : observed_states(scenario, executed, g)) {
      for (int h = 0; h < H; ++h) {
        const double s = sigma.empty() ? 0.0 : sigma[h];
        const double epsilon = noise(rng);
        const double truth = stocks(h, q);
        out.push_back(
            Observation{g, q, h, truth == 0 ? 0.0 : truth + s * epsilon, s});
      }
    }
  }
  return out;
}

void update_belief(Belief& belief,
                   const std::vector<Observation>& observations) {
  for (const Observation& o : observations)
    kalman_update(belief, o.resource, o.state, o.value, o.sigma);
}

}  // namespace catlas
