#include "planner/explore/walks.hpp"

#include "catlas/tolerance.hpp"
#include "planner/decoder.hpp"
#include "planner/explore/beam.hpp"

namespace catlas::detail {

bool walk(const ExploreContext& ctx, Schedule& plan, size_t j, const Window& w,
          Strategy strategy) {
  if (strategy == Strategy::kBeam) return beam_walk(ctx, plan, j, w);
  const Environment& env = ctx.env;
  const Distances& dist = ctx.dist;
  RobotRoute& rp = plan.robots[j];
  const int g = ctx.sc.robots[rp.robot].cls;
  const int home = state_at(rp, w.k0);
  const int goal = w.open ? -1 : state_at(rp, w.k1);
  const int k1 = w.k1;
  std::vector<char> seen = ctx.observed_without(plan, j, w.k0, w.k1);
  for (int o : ctx.sight[g][home]) seen[o] = 1;
  std::vector<int> path_edges;
  int at = home, t = w.k0;
  std::vector<int> mark(env.num_states(), 0);
  int stamp = 0;
  while (true) {
    int best = -1;
    double best_score = 0;
    for (int v = 0; v < env.num_states(); ++v) {
      int d = dist.at(at, v);
      if (v == at || d >= kUnreachable) continue;
      int back = w.open ? ctx.wait_dist[v] : dist.at(v, goal);
      if (back >= kUnreachable || t + d + back > k1) continue;
      // Gain along the shortest path to v.
      double gain = 0;
      ++stamp;
      for (int u = at; u != v;) {
        int e = dist.next[u * dist.n + v];
        u = env.edge(e).to;
        for (int o : ctx.sight[g][u])
          if (!seen[o] && mark[o] != stamp)
            gain += ctx.omega(o), mark[o] = stamp;
      }
      double score = strategy == Strategy::kRatio ? gain / d : gain;
      if (gain > kTieTol && score > best_score + kTieTol)
        best_score = score, best = v;
    }
    if (best < 0) break;
    go(ctx, at, best, t, path_edges, seen, g);
  }
  int target = goal;
  if (w.open) {  // end at the nearest state where the robot can wait
    int best_wait = kUnreachable;
    for (int q = 0; q < env.num_states(); ++q)
      if (env.self_loop(q) >= 0 && dist.at(at, q) < best_wait)
        best_wait = dist.at(at, q), target = q;
  }
  if (target != at) go(ctx, at, target, t, path_edges, seen, g);
  if (path_edges.empty() || t > k1) return false;
  if (t < k1 && env.self_loop(at) < 0) return false;  // cannot wait there
  // Write the walk into the steps, then wait at its end until k1.
  stay(rp, write_path(rp, env, w.k0, path_edges), k1);
  return true;
}

void go(const ExploreContext& ctx, int& at, int v, int& t,
        std::vector<int>& edges, std::vector<char>& seen, int g) {
  while (at != v) {
    int e = ctx.dist.next[at * ctx.dist.n + v];
    edges.push_back(e);
    t += ctx.env.edge(e).weight;
    at = ctx.env.edge(e).to;
    for (int o : ctx.sight[g][at]) seen[o] = 1;
  }
}

bool straight(const ExploreContext& ctx, Schedule& plan, size_t j,
              const Window& w) {
  const Environment& env = ctx.env;
  RobotRoute& rp = plan.robots[j];
  const int home = state_at(rp, w.k0);
  const int goal = w.open ? home : state_at(rp, w.k1);
  std::vector<int> edges;
  for (int at = home; at != goal;) {
    const int e = ctx.dist.next[at * ctx.dist.n + goal];
    if (e < 0) return false;
    edges.push_back(e);
    at = env.edge(e).to;
  }
  const int t = write_path(rp, env, w.k0, edges);
  if (t > w.k1 || (t < w.k1 && env.self_loop(goal) < 0)) return false;
  stay(rp, t, w.k1);
  return true;
}

}  // namespace catlas::detail
