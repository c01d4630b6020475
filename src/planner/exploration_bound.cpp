// A bound on the exploration part of the objective: what the robots' steps
// can observe (docs/planner.md, "Exploration: the start and the bound").
#include "planner/exploration_bound.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "catlas/environment.hpp"

namespace catlas {

int observation_capacity(const Scenario& sc, int robot, int horizon) {
  const Environment& env = sc.env;
  const int radius = sc.classes[sc.robots[robot].cls].sensor.radius;
  // What a robot at p observes in the model: the states q with p within ρ
  // hops of q (the encoder's row of y[q]), in increasing order.
  std::vector<std::vector<int>> ball(env.num_states());
  for (int q = 0; q < env.num_states(); ++q)
    for (int p : states_within_hops(env, q, radius)) ball[p].push_back(q);
  double delta = 0;  // new states per step of travel, at most
  std::vector<int> fresh;
  for (int e = 0; e < env.num_edges(); ++e) {
    const Edge& ed = env.edge(e);
    if (ed.from == ed.to) continue;
    fresh.clear();
    std::set_difference(ball[ed.to].begin(), ball[ed.to].end(),
                        ball[ed.from].begin(), ball[ed.from].end(),
                        std::back_inserter(fresh));
    delta = std::max(delta, static_cast<double>(fresh.size()) / ed.weight);
  }
  const int steps = std::max(0, horizon - 1);
  // The floor with a little slack so that δ·steps = n exactly stays n.
  const double more = std::floor(delta * steps + 1e-9);
  const double cap =
      static_cast<double>(ball[sc.robots[robot].start].size()) + more;
  return static_cast<int>(std::min(cap, static_cast<double>(env.num_states())));
}

double exploration_ceiling(const Scenario& sc, const Encoding& enc) {
  std::vector<double> rewards;
  enc.for_each_exploration_column(
      [&](int y) { rewards.push_back(enc.model.variable(y).obj); });
  long long capacity = 0;
  for (int r = 0; r < static_cast<int>(sc.robots.size()); ++r)
    capacity += observation_capacity(sc, r, enc.horizon());
  std::sort(rewards.begin(), rewards.end(), std::greater<double>());
  double sum = 0;
  for (size_t i = 0; i < rewards.size() && static_cast<long long>(i) < capacity;
       ++i)
    sum += rewards[i];
  return sum;
}

}  // namespace catlas
