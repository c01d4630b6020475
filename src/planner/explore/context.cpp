#include "planner/explore/context.hpp"

#include <algorithm>
#include <iterator>

#include "catlas/limits.hpp"
#include "catlas/tolerance.hpp"

namespace catlas::detail {

ExploreContext::ExploreContext(const Scenario& scenario,
                               const Eigen::MatrixXd& stocks_in,
                               const Eigen::VectorXd& omega_in)
    : sc(scenario),
      env(scenario.env),
      stocks(stocks_in),
      omega(omega_in),
      horizon(scenario.horizon),
      dist(scenario.env, memory_limit() / 4,
           std::min(Distances::kCacheBytes, memory_limit() / 16)),
      sight(sight_table(scenario)) {
  std::vector<int> waits;
  for (int w = 0; w < env.num_states(); ++w)
    if (env.self_loop(w) >= 0) waits.push_back(w);
  wait_dist = shortest_times_to(env, waits);
  for (int& t : wait_dist)
    if (t < 0) t = kUnreachable;
  for (const Task* task : catlas::tasks(scenario.formula)) {
    if (task->id >= static_cast<int>(tasks.size()))
      tasks.resize(task->id + 1, nullptr);
    tasks[task->id] = task;
  }
}

const RouteTables& ExploreContext::routes() const {
  if (routes_) return *routes_;
  RouteTables& r = routes_.emplace();
  r.seers.resize(sight.size());
  r.fresh_per_step.assign(sight.size(), 0.0);
  for (size_t g = 0; g < sight.size(); ++g) {
    r.seers[g].resize(env.num_states());
    for (int p = 0; p < env.num_states(); ++p)
      for (int o : sight[g][p]) r.seers[g][o].push_back(p);
    std::vector<int> from, fresh;
    for (int e = 0; e < env.num_edges(); ++e) {
      const Edge& ed = env.edge(e);
      if (ed.from == ed.to) continue;
      from = sight[g][ed.from];
      std::vector<int> to = sight[g][ed.to];
      std::sort(from.begin(), from.end());
      std::sort(to.begin(), to.end());
      fresh.clear();
      std::set_difference(to.begin(), to.end(), from.begin(), from.end(),
                          std::back_inserter(fresh));
      r.fresh_per_step[g] = std::max(
          r.fresh_per_step[g], static_cast<double>(fresh.size()) / ed.weight);
    }
  }
  return r;
}

std::vector<char> ExploreContext::observed_without(const Schedule& plan,
                                                   size_t j, int k0,
                                                   int k1) const {
  std::vector<char> seen(env.num_states(), 0);
  for (size_t i = 0; i < plan.robots.size(); ++i) {
    const RobotRoute& rp = plan.robots[i];
    const int g = sc.robots[rp.robot].cls;
    for (int k = 0; k < horizon; ++k) {
      if (i == j && k >= k0 && k < k1) continue;
      int q = state_at(rp, k);
      if (q >= 0)
        for (int o : sight[g][q]) seen[o] = 1;
    }
  }
  return seen;
}

std::vector<int> ExploreContext::anchors(const Schedule& plan, size_t j) const {
  const RobotRoute& rp = plan.robots[j];
  std::vector<int> out;
  for (const Claim& c : plan.claims) {
    if (c.credit <= kZeroTol || c.task < 0 ||
        c.task >= static_cast<int>(tasks.size()) || !tasks[c.task])
      continue;
    const Task& task = *tasks[c.task];
    const std::vector<int> region = env.states_with_label(task.label);
    for (int k = std::max(c.t, 0); k <= std::min(c.t + task.duration, horizon);
         ++k)
      if (std::find(region.begin(), region.end(), state_at(rp, k)) !=
          region.end())
        out.push_back(k);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace catlas::detail
