#include "plan/schedule.hpp"

#include <algorithm>
#include <cmath>

#include "catlas/error.hpp"
#include "catlas/tolerance.hpp"

namespace catlas::detail {

RobotRoute start_route(const Scenario& sc, int robot) {
  RobotRoute route;
  route.robot = robot;
  route.steps.push_back(Step::at(sc.robots.at(robot).start));
  return route;
}

namespace {

void set_step(RobotRoute& route, int k, Step step) {
  CATLAS_CHECK(k >= 0 && k <= static_cast<int>(route.steps.size()),
               "schedule: a step past the end of the route");
  if (k == static_cast<int>(route.steps.size())) {
    route.steps.push_back(step);
  } else {
    route.steps[k] = step;
  }
}

}  // namespace

double canonical_amount(double a) {
  // 2^53 / 10^9: beyond it the grid is finer than a double's spacing.
  constexpr double kLargest = 9.0e6;
  if (!std::isfinite(a) || std::abs(a) >= kLargest) return a;
  const double on_grid = std::round(a * kAmountGrid) / kAmountGrid;
  return std::abs(a - on_grid) <= kAmountNoise * std::max(1.0, std::abs(a))
             ? on_grid
             : a;
}

int write_path(RobotRoute& route, const Environment& env, int k,
               const std::vector<int>& edges) {
  CATLAS_CHECK(k >= 0 && k < static_cast<int>(route.steps.size()),
               "write_path: no step to start from");
  for (int e : edges) {
    const Edge& ed = env.edge(e);
    CATLAS_CHECK(route.steps[k].state == ed.from,
                 "write_path: the edge does not leave the route's state");
    for (int s = 1; s < ed.weight; ++s) set_step(route, k + s, Step::along(e));
    k += ed.weight;
    set_step(route, k, Step::at(ed.to));
  }
  return k;
}

void stay(RobotRoute& route, int k, int k_end) {
  CATLAS_CHECK(k >= 0 && k < static_cast<int>(route.steps.size()) &&
                   !route.steps[k].on_edge(),
               "stay: the route is not at a state at that step");
  const Step here = route.steps[k];
  for (int s = k + 1; s <= k_end; ++s) set_step(route, s, here);
}

void append_path(RobotRoute& route, const Environment& env,
                 const std::vector<int>& edges) {
  write_path(route, env, static_cast<int>(route.steps.size()) - 1, edges);
}

void wait_until(RobotRoute& route, int k) {
  stay(route, static_cast<int>(route.steps.size()) - 1, k);
}

Plan to_plan(const Scenario& sc, const Schedule& schedule) {
  const Environment& env = sc.env;
  Plan plan;
  plan.horizon = schedule.horizon;
  for (const RobotRoute& route : schedule.robots) {
    const Robot& robot = sc.robots.at(route.robot);
    RobotPlan rp;
    rp.id = robot.id;
    rp.cls = sc.classes.at(robot.cls).name;
    rp.start = env.state(robot.start).id;
    rp.timeline.reserve(route.steps.size());
    for (const Step& step : route.steps) {
      if (step.on_edge()) {
        const Edge& ed = env.edge(step.edge);
        rp.timeline.push_back(
            PlanStep::edge(env.state(ed.from).id, env.state(ed.to).id));
      } else {
        rp.timeline.push_back(PlanStep::at(env.state(step.state).id));
      }
    }
    for (const Shipment& s : route.shipments) {
      const Edge& ed = env.edge(s.edge);
      Carry c{s.t, env.state(ed.from).id, env.state(ed.to).id, {}};
      for (size_t h = 0; h < s.amounts.size(); ++h) {
        const double a = canonical_amount(s.amounts[h]);
        if (a > 0) c.amounts[sc.resources.at(h).name] = a;
      }
      rp.carry.push_back(std::move(c));
    }
    plan.robots.push_back(std::move(rp));
  }
  plan.claims = schedule.claims;
  for (int h = 0; h < schedule.stocks.rows(); ++h)
    for (int q = 0; q < schedule.stocks.cols(); ++q)
      if (schedule.stocks(h, q) != 0)
        plan.stocks[sc.resources.at(h).name][env.state(q).id] =
            schedule.stocks(h, q);
  return plan;
}

std::optional<Schedule> resolve(const Scenario& sc, const Plan& plan) {
  const Environment& env = sc.env;
  Schedule out;
  out.horizon = plan.horizon;
  out.robots.resize(sc.robots.size());
  std::vector<char> seen(sc.robots.size(), 0);
  for (const RobotPlan& rp : plan.robots) {
    int j = -1;
    for (size_t i = 0; i < sc.robots.size(); ++i)
      if (sc.robots[i].id == rp.id) j = static_cast<int>(i);
    if (j < 0 || seen[j]) return std::nullopt;
    const Robot& robot = sc.robots[j];
    if (rp.cls != sc.classes.at(robot.cls).name ||
        rp.start != env.state(robot.start).id)
      return std::nullopt;
    seen[j] = 1;
    RobotRoute& route = out.robots[j];
    route.robot = j;
    for (const PlanStep& step : rp.timeline) {
      if (step.on_edge()) {
        const int e =
            env.find_edge(env.find_state(step.from), env.find_state(step.to));
        if (e < 0) return std::nullopt;
        route.steps.push_back(Step::along(e));
      } else {
        const int q = env.find_state(step.state);
        if (q < 0) return std::nullopt;
        route.steps.push_back(Step::at(q));
      }
    }
    for (const Carry& c : rp.carry) {
      const int e = env.find_edge(env.find_state(c.from), env.find_state(c.to));
      if (e < 0) return std::nullopt;
      Shipment s{c.t, e, std::vector<double>(sc.num_resources(), 0.0)};
      for (const auto& [name, amount] : c.amounts) {
        const int h = sc.find_resource(name);
        if (h < 0) return std::nullopt;
        s.amounts[h] += amount;
      }
      route.shipments.push_back(std::move(s));
    }
  }
  for (char s : seen)
    if (!s) return std::nullopt;
  out.claims = plan.claims;
  out.stocks = Eigen::MatrixXd::Zero(sc.num_resources(), env.num_states());
  for (const auto& [name, by_state] : plan.stocks) {
    const int h = sc.find_resource(name);
    if (h < 0) return std::nullopt;
    for (const auto& [state, amount] : by_state) {
      const int q = env.find_state(state);
      if (q < 0) return std::nullopt;
      out.stocks(h, q) = amount;
    }
  }
  return out;
}

}  // namespace catlas::detail
