// A bound on the exploration part of the objective: what the robots' steps
// can observe (docs/planner.md, "Exploration: the start and the bound").
#include "planner/exploration_bound.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "catlas/environment.hpp"

namespace catlas::detail {

namespace {

/// What a class-g robot observes: |S_g(p)| for every state p, and δ_g.
struct ClassSight {
  std::vector<int> seen_from;  ///< |S_g(p)|
  double delta = 0;            ///< new states per step of travel, at most
};

ClassSight class_sight(const Environment& env, int radius) {
  // S_g(p): the states q with p within ρ hops of q (the encoder's row of
  // y[q]), in increasing order.
  std::vector<std::vector<int>> sees(env.num_states());
  for (int q = 0; q < env.num_states(); ++q)
    for (int p : states_within_hops(env, q, radius)) sees[p].push_back(q);
  ClassSight out;
  for (const std::vector<int>& s : sees)
    out.seen_from.push_back(static_cast<int>(s.size()));
  std::vector<int> fresh;
  for (int e = 0; e < env.num_edges(); ++e) {
    const Edge& ed = env.edge(e);
    if (ed.from == ed.to) continue;
    fresh.clear();
    std::set_difference(sees[ed.to].begin(), sees[ed.to].end(),
                        sees[ed.from].begin(), sees[ed.from].end(),
                        std::back_inserter(fresh));
    out.delta =
        std::max(out.delta, static_cast<double>(fresh.size()) / ed.weight);
  }
  return out;
}

int capacity(const ClassSight& sight, int start, int horizon, int states) {
  const int steps = std::max(0, horizon - 1);
  // The floor with a little slack so that δ·steps = n exactly stays n.
  const double more = std::floor(sight.delta * steps + 1e-9);
  const double cap = sight.seen_from[start] + more;
  return static_cast<int>(std::min(cap, static_cast<double>(states)));
}

}  // namespace

int observation_capacity(const Scenario& sc, int robot, int horizon) {
  const Robot& r = sc.robots[robot];
  return capacity(class_sight(sc.env, sc.classes[r.cls].sensor.radius), r.start,
                  horizon, sc.env.num_states());
}

double exploration_ceiling(const Scenario& sc, const Encoding& enc) {
  std::vector<double> rewards;
  enc.for_each_exploration_column(
      [&](int y) { rewards.push_back(enc.model.variable(y).obj); });
  if (rewards.empty()) return 0;
  std::vector<ClassSight> sight;
  for (const RobotClass& g : sc.classes)
    sight.push_back(class_sight(sc.env, g.sensor.radius));
  long long team = 0;
  for (const Robot& r : sc.robots)
    team += capacity(sight[r.cls], r.start, enc.horizon(), sc.env.num_states());
  std::sort(rewards.begin(), rewards.end(), std::greater<double>());
  double sum = 0;
  for (size_t i = 0; i < rewards.size() && static_cast<long long>(i) < team;
       ++i)
    sum += rewards[i];
  return sum;
}

}  // namespace catlas::detail
