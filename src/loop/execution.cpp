#include "catlas/execution.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "catlas/error.hpp"
#include "catlas/formula.hpp"
#include "catlas/tolerance.hpp"

namespace catlas {

namespace {

int resolve_class(const Scenario& scenario, const RobotPlan& robot) {
  int g = scenario.find_class(robot.cls);
  if (g < 0)
    throw InternalError("plan robot " + robot.id + " has unknown class '" +
                        robot.cls + "'");
  return g;
}

int resolve_state(const Scenario& scenario, const std::string& id,
                  const std::string& robot) {
  int q = scenario.env.find_state(id);
  if (q < 0)
    throw InternalError("plan robot " + robot + " names unknown state '" + id +
                        "'");
  return q;
}

/// Per robot (plan order), per time step: the state index, or -1 on an edge.
std::vector<std::vector<int>> resolve_timelines(const Scenario& scenario,
                                                const Plan& plan) {
  std::vector<std::vector<int>> out;
  for (const RobotPlan& robot : plan.robots) {
    std::vector<int> states;
    for (const PlanStep& step : robot.timeline)
      states.push_back(
          step.on_edge() ? -1 : resolve_state(scenario, step.state, robot.id));
    out.push_back(std::move(states));
  }
  return out;
}

std::string describe(const MonitorReport& report) {
  std::string out;
  for (const Violation& v : report.violations) out += "\n  " + v.to_string();
  return out;
}

/// counts[k](g, q): class-g robots at state q at time k.
using Occupancy = std::vector<Eigen::MatrixXi>;

Occupancy occupancy(const Scenario& scenario, const Plan& plan) {
  const int K = scenario.horizon;
  Occupancy counts(K + 1, Eigen::MatrixXi::Zero(scenario.num_classes(),
                                                scenario.env.num_states()));
  auto timelines = resolve_timelines(scenario, plan);
  for (size_t j = 0; j < plan.robots.size(); ++j) {
    int g = resolve_class(scenario, plan.robots[j]);
    for (int k = 0; k <= K && k < static_cast<int>(timelines[j].size()); ++k)
      if (timelines[j][k] >= 0) ++counts[k](g, timelines[j][k]);
  }
  return counts;
}

/// The value of a task's predicates at start time t (docs/formulation.md
/// section 6): the mean of its capability child and its resource children.
double task_value(const Scenario& scenario, const Task& task,
                  const std::vector<int>& region, int t,
                  const Occupancy& counts, const Eigen::MatrixXd& stock) {
  double capability = 1;
  if (!task.capabilities.empty()) {
    double sum = 0;
    for (int tau = t; tau <= t + task.duration; ++tau) {
      for (const auto& [c, need] : task.capabilities) {
        bool holds = true;
        for (int q : region) {
          int n = 0;
          for (int g = 0; g < scenario.num_classes(); ++g)
            if (scenario.classes[g].has(c)) n += counts.at(tau)(g, q);
          holds = holds && n >= need;
        }
        sum += holds ? 1 : 0;
      }
    }
    capability = sum / ((task.duration + 1.0) * task.capabilities.size());
  }
  double resources = 0;
  for (const auto& [name, need] : task.resources) {
    int h = scenario.find_resource(name);
    CATLAS_CHECK(h >= 0, "task requests unknown resource " + name);
    bool holds = true;
    for (int q : region)
      holds = holds && stock(h, q) >= need - feasibility_slack(need);
    resources += holds ? 1 : 0;
  }
  return (capability + resources) / (1.0 + task.resources.size());
}

/// Fraction of the task's request that `rest` can still pay at every state
/// of its region, at most 1 (an amount within the tolerance of the request
/// pays it in full, as the monitor counts it).
double payable_fraction(const Scenario& scenario, const Task& task,
                        const std::vector<int>& region,
                        const Eigen::MatrixXd& rest) {
  double fraction = 1;
  for (const auto& [name, need] : task.resources) {
    if (need <= 0) continue;
    int h = scenario.find_resource(name);
    for (int q : region) {
      const double left = std::max(0.0, rest(h, q));
      if (left < need - feasibility_slack(need))
        fraction = std::min(fraction, left / need);
    }
  }
  return fraction;
}

/// One departure: plan robot `robot` takes its carry `index`.
struct Departure {
  int robot = 0;
  int index = 0;
  int from = 0;
  int to = 0;
  int arrival = 0;
};

/// Departures by time, in scenario robot order (the order the monitor picks
/// up in); plan robots the scenario does not have are left out.
std::vector<std::vector<Departure>> departures(const Scenario& scenario,
                                               const Plan& plan) {
  std::vector<std::vector<Departure>> by_time(scenario.horizon + 1);
  for (const Robot& scenario_robot : scenario.robots) {
    auto it = std::find_if(
        plan.robots.begin(), plan.robots.end(),
        [&](const RobotPlan& r) { return r.id == scenario_robot.id; });
    if (it == plan.robots.end()) continue;
    const int j = static_cast<int>(it - plan.robots.begin());
    const RobotPlan& robot = *it;
    for (size_t i = 0; i < robot.carry.size(); ++i) {
      const Carry& c = robot.carry[i];
      int u = resolve_state(scenario, c.from, robot.id);
      int v = resolve_state(scenario, c.to, robot.id);
      int e = scenario.env.find_edge(u, v);
      if (e < 0 || u == v || c.t < 0 || c.t > scenario.horizon)
        throw InternalError("plan robot " + robot.id +
                            " carries along no edge " + c.from + "->" + c.to +
                            " at t=" + std::to_string(c.t));
      for (const auto& entry : c.amounts)
        if (scenario.find_resource(entry.first) < 0)
          throw InternalError("plan robot " + robot.id +
                              " carries unknown resource '" + entry.first +
                              "'");
      by_time[c.t].push_back(Departure{j, static_cast<int>(i), u, v,
                                       c.t + scenario.env.edge(e).weight});
    }
  }
  return by_time;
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

/// Replays the plan against the truth, writing the credit really paid into
/// executed.claims and the amounts really carried into executed's carries.
void replay(const Scenario& scenario, Plan& executed) {
  const int K = scenario.horizon;
  const int H = scenario.num_resources();
  const int Q = scenario.env.num_states();
  const auto all_tasks = tasks(scenario.formula);
  const Occupancy counts = occupancy(scenario, executed);
  const auto leaving = departures(scenario, executed);

  // Claims in task-id order (stable: claim order among equal ids).
  std::vector<int> claim_order(executed.claims.size());
  for (size_t i = 0; i < claim_order.size(); ++i)
    claim_order[i] = static_cast<int>(i);
  std::stable_sort(claim_order.begin(), claim_order.end(), [&](int a, int b) {
    return executed.claims[a].task < executed.claims[b].task;
  });

  std::vector<Eigen::MatrixXd> arrivals(K + 1, Eigen::MatrixXd::Zero(H, Q));
  Eigen::MatrixXd stock = scenario.truth;
  for (int k = 0; k <= K; ++k) {
    stock += arrivals[k];
    const Eigen::MatrixXd at_k = stock;  // what the predicates see
    for (int i : claim_order) {
      Claim& claim = executed.claims[i];
      if (claim.t != k) continue;
      const bool known = claim.task >= 0 &&
                         claim.task < static_cast<int>(all_tasks.size()) &&
                         k + all_tasks[claim.task]->duration <= K;
      if (!known) {
        claim.credit = 0;  // the monitor reports it
        continue;
      }
      const Task& task = *all_tasks[claim.task];
      const auto region = scenario.env.states_with_label(task.label);
      claim.credit =
          std::min({std::clamp(claim.credit, 0.0, 1.0),
                    task_value(scenario, task, region, k, counts, at_k),
                    payable_fraction(scenario, task, region, stock)});
      for (const auto& [name, need] : task.resources) {
        int h = scenario.find_resource(name);
        for (int q : region)
          stock(h, q) = std::max(0.0, stock(h, q) - claim.credit * need);
      }
    }
    for (const Departure& d : leaving[k]) {
      Carry& carry = executed.robots[d.robot].carry[d.index];
      for (auto& [name, amount] : carry.amounts) {
        int h = scenario.find_resource(name);
        double there = std::max(0.0, stock(h, d.from));
        if (!scenario.resources[h].divisible)
          there = std::floor(there + feasibility_slack(there));
        amount = std::max(0.0, std::min(amount, there));
        stock(h, d.from) = std::max(0.0, stock(h, d.from) - amount);
        if (d.arrival <= K) arrivals[d.arrival](h, d.to) += amount;
      }
    }
  }
}

}  // namespace

Execution execute_plan(const Scenario& scenario, const Plan& plan) {
  Plan trajectories = plan;
  trajectories.claims.clear();
  trajectories.stocks.clear();
  for (RobotPlan& robot : trajectories.robots) robot.carry.clear();
  MonitorReport check = monitor_plan(scenario, trajectories, scenario.truth);
  if (!check.feasible)
    throw InternalError(
        "execute_plan: the plan's trajectories are infeasible:" +
        describe(check));

  Execution out;
  out.executed = plan;
  Plan& executed = out.executed;
  executed.status = "executed";
  executed.exploration.reset();
  executed.objective.reset();
  executed.stocks = stocks_by_name(scenario, scenario.truth);
  replay(scenario, executed);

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
  const auto timelines = resolve_timelines(scenario, plan);
  std::vector<bool> occupied(Q, false);
  for (size_t j = 0; j < plan.robots.size(); ++j)
    if (resolve_class(scenario, plan.robots[j]) == cls)
      for (int q : timelines[j])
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
        const double truth = scenario.truth(h, q);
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
