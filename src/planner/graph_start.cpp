// The start on the graph: delivery routes with their loads, completed by a
// replay of the stocks and scored by the monitor, without the model.
#include "planner/graph_start.hpp"

#include <algorithm>
#include <functional>
#include <utility>

#include "catlas/limits.hpp"
#include "catlas/tolerance.hpp"
#include "check/replay.hpp"
#include "check/schedule_monitor.hpp"
#include "planner/candidates.hpp"
#include "planner/decoder.hpp"
#include "planner/exploration_bound.hpp"
#include "planner/explore/explore.hpp"

namespace catlas::detail {

Schedule complete_on_graph(const Scenario& sc, const Eigen::MatrixXd& stocks,
                           Schedule plan, const std::map<int, int>& starts,
                           const std::map<int, int>& spans) {
  plan.stocks = stocks;
  plan.claims.clear();
  for (const Task* task : tasks(sc.formula)) {
    const auto start = starts.find(task->id);
    if (start == starts.end() || task->resources.empty()) continue;
    const auto span = spans.find(task->id);
    const int last = start->second + (span == spans.end() ? 0 : span->second);
    for (int t = start->second; t <= last; ++t)
      if (t >= 0 && t + task->duration <= sc.horizon)
        plan.claims.push_back(Claim{task->id, t, 1.0});
  }
  std::vector<Violation> ignored;
  const check::ResolvedPlan resolved =
      check::resolve_schedule(sc, plan, ignored);
  const check::StockReplay replay = check::replay_stocks(
      sc, resolved, stocks, check::PickupPolicy::kClamp, ignored,
      /*record_after=*/false, {}, /*record_stocks=*/false);
  // What each departure really took (one shipment per departure: the route
  // builder's moves, in time order).
  std::map<std::pair<int, int>, const Eigen::VectorXd*> taken;
  for (size_t i = 0; i < resolved.shipments.size(); ++i)
    taken[{resolved.shipments[i].robot, resolved.shipments[i].move.t}] =
        &replay.taken[i];
  for (RobotRoute& route : plan.robots) {
    std::vector<Shipment> kept;
    for (Shipment& ship : route.shipments) {
      const auto it = taken.find({route.robot, ship.t});
      if (it == taken.end()) continue;
      bool any = false;
      for (int h = 0; h < sc.num_resources(); ++h) {
        ship.amounts[h] = (*it->second)(h);
        any = any || ship.amounts[h] > 0;
      }
      if (any) kept.push_back(std::move(ship));
    }
    route.shipments = std::move(kept);
  }
  std::vector<Claim> claims;
  for (size_t i = 0; i < plan.claims.size(); ++i)
    if (replay.counted[i] > 0)
      claims.push_back(Claim{plan.claims[i].task, plan.claims[i].t,
                             std::min(1.0, replay.counted[i])});
  plan.claims = std::move(claims);
  return plan;
}

double graph_ceiling(const Scenario& sc, const Eigen::VectorXd& omega,
                     const EncoderOptions& options,
                     std::optional<double> bound) {
  double ceiling = bound.value_or(1.0);
  const double weight = options.exploration_weight * options.alpha;
  if (weight <= 0) return ceiling;
  std::vector<double> rewards;
  for (int q = 0; q < omega.size(); ++q)
    if (omega(q) > 0) rewards.push_back(weight * omega(q));
  if (rewards.empty()) return ceiling;
  // What the team can observe: one capacity per class and start.
  std::map<std::pair<int, int>, int> capacity;
  long long team = 0;
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
    const auto key = std::make_pair(sc.robots[j].cls, sc.robots[j].start);
    auto it = capacity.find(key);
    if (it == capacity.end())
      it = capacity.emplace(key, observation_capacity(sc, j, sc.horizon)).first;
    team += it->second;
  }
  std::sort(rewards.begin(), rewards.end(), std::greater<double>());
  for (size_t i = 0; i < rewards.size() && static_cast<long long>(i) < team;
       ++i)
    ceiling += rewards[i];
  return ceiling;
}

namespace {

/// `plan` scored by the monitor: J_sat, J_exp (with exploration weight)
/// and the objective; nullopt when the monitor finds it infeasible.
std::optional<GraphCandidate> rated(const Scenario& sc,
                                    const Eigen::MatrixXd& stocks,
                                    const Eigen::VectorXd& omega,
                                    const EncoderOptions& options,
                                    Schedule plan) {
  const MonitorReport check = monitor_schedule(sc, plan, stocks);
  if (!check.feasible) return std::nullopt;
  GraphCandidate c;
  c.satisfaction = check.satisfaction;
  const double weight = options.exploration_weight * options.alpha;
  c.exploration = weight > 0 ? exploration_value(sc, plan, omega) : 0.0;
  c.objective = c.satisfaction + weight * c.exploration;
  c.plan = std::move(plan);
  return c;
}

/// `plan` completed for `starts` and rated; nullopt when it has no robots
/// or the monitor finds it infeasible.
std::optional<GraphCandidate> scored(
    const Scenario& sc, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const EncoderOptions& options, Schedule plan,
    const std::map<int, int>& starts, const std::map<int, int>& spans) {
  if (plan.robots.empty()) return std::nullopt;
  return rated(sc, stocks, omega, options,
               complete_on_graph(sc, stocks, std::move(plan), starts, spans));
}

}  // namespace

std::optional<GraphCandidate> graph_start(const Scenario& sc,
                                          const Eigen::MatrixXd& stocks,
                                          const Eigen::VectorXd& omega,
                                          const PlannerOptions& options,
                                          double ceiling,
                                          const RoundBudget& budget) {
  std::optional<GraphCandidate> best;
  const double gap = options.solver.mip_gap;
  auto reached = [&] {
    return best && within_gap(ceiling, best->objective, gap);
  };
  auto consider = [&](std::optional<GraphCandidate> c) {
    if (c && (!best || c->objective > best->objective + kZeroTol))
      best = std::move(c);
  };
  std::vector<std::pair<std::map<int, int>, std::map<int, int>>> tried;
  auto try_starts = [&](const std::map<int, int>& starts,
                        const std::map<int, int>& spans) {
    if (reached() || budget.expired()) return;
    auto variant = std::make_pair(starts, spans);
    if (std::find(tried.begin(), tried.end(), variant) != tried.end()) return;
    tried.push_back(std::move(variant));
    for (Schedule& routes : loaded_delivery_routes(sc, stocks, starts, spans)) {
      consider(scored(sc, stocks, omega, options.encoder, std::move(routes),
                      starts, spans));
      if (reached() || budget.expired()) return;
    }
  };
  const auto windows = eventually_windows(sc.formula);
  std::optional<std::map<int, TaskDemand>> demands = task_demands(sc.formula);
  if (demands) {
    std::map<int, TaskDemand> flat;
    for (const auto& [task, window] : windows) flat[task] = {window, 0};
    if (*demands == flat) demands.reset();
  }
  if (!windows.empty()) {
    std::map<int, int> latest;
    for (const auto& [task, window] : windows) latest[task] = window.b;
    try_starts(latest, {});
    if (best && !reached())
      for (const auto& starts : staggered_starts(sc, windows, best->plan))
        try_starts(starts, {});
  }
  auto try_demands = [&](const std::map<int, TaskDemand>& asked, bool latest) {
    std::map<int, int> starts, spans;
    for (const auto& [task, d] : asked) {
      starts[task] = latest ? d.first.b : d.first.a;
      spans[task] = d.span;
    }
    try_starts(starts, spans);
  };
  if (demands && !demands->empty()) {
    try_demands(*demands, true);
    try_demands(*demands, false);
    const auto late = task_demands(sc.formula, true);
    if (late && *late != *demands) try_demands(*late, true);
  }
  if (!best)
    consider(
        scored(sc, stocks, omega, options.encoder, waiting_plan(sc), {}, {}));
  return best;
}

std::optional<GraphCandidate> explored_on_graph(
    const Scenario& sc, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const EncoderOptions& options,
    const GraphCandidate& start, const RoundBudget& budget, MoveCounts* moves) {
  if (budget.expired()) return std::nullopt;
  const double weight = options.exploration_weight * options.alpha;
  if (weight <= 0 || omega.size() == 0 || omega.maxCoeff() <= 0)
    return std::nullopt;
  const ExploreContext context(sc, stocks, omega);
  WorkBudget work =
      budget.work(search_work(sc).graph_window_moves(sc.env.num_states()));
  std::optional<GraphCandidate> c = rated(
      sc, stocks, omega, options,
      explore_windows(context, improve_exploration(context, start.plan, moves),
                      work, false, moves));
  if (c && c->satisfaction < start.satisfaction - kFeasibilityTol)
    return std::nullopt;
  return c;
}

}  // namespace catlas::detail

namespace catlas {

bool graph_first(const Scenario& sc, const PlannerOptions& options) {
  if (!options.heuristic_start || options.encoder.travel_penalty != 0 ||
      sc.exchange_restricted() || options.graph_first == GraphFirst::kNever ||
      !options.write_lp.empty() || !options.write_mps.empty())
    return false;
  // The round on the graph must fit the memory limit itself.
  if (estimate_graph_round_bytes(sc) > memory_limit()) return false;
  if (options.graph_first == GraphFirst::kAlways) return true;
  return estimate_model_size(sc).columns >= kGraphFirstColumns;
}

}  // namespace catlas
