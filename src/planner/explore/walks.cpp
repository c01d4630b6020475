#include "planner/explore/walks.hpp"

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "catlas/tolerance.hpp"
#include "planner/decoder.hpp"
#include "planner/explore/beam.hpp"

namespace catlas::detail {

namespace {

/// On distances made on demand: by state v, the Ω robot class g newly
/// observes (not in `seen`, each state once) along the shortest at→v path
/// that Distances::path follows, 0 at `at` and where unreachable. One pass
/// down Dijkstra's tree from `at` (O(Q + the sight sets)), where asking
/// each path apart costs O(Q · path length); the same sums, added in the
/// same order.
std::vector<double> tree_gains(const ExploreContext& ctx, int at, int g,
                               const std::vector<char>& seen,
                               std::vector<int>& count) {
  const Environment& env = ctx.env;
  const int n = env.num_states();
  const std::shared_ptr<const std::vector<int>> via = ctx.dist.tree(at);
  // The tree's children, in CSR form.
  std::vector<int> first(n + 1, 0), kids;
  for (int v = 0; v < n; ++v)
    if ((*via)[v] >= 0) ++first[env.edge((*via)[v]).from + 1];
  for (int v = 0; v < n; ++v) first[v + 1] += first[v];
  kids.resize(first[n]);
  std::vector<int> fill(first.begin(), first.end() - 1);
  for (int v = 0; v < n; ++v)
    if ((*via)[v] >= 0) kids[fill[env.edge((*via)[v]).from]++] = v;
  std::vector<double> gain(n, 0.0);
  // Depth first; count[o]: the states of the current path that see o.
  std::vector<std::pair<int, int>> stack{{at, first[at]}};
  while (!stack.empty()) {
    auto& [u, next] = stack.back();
    if (next == first[u + 1]) {
      if (u != at)
        for (int o : ctx.sight[g][u])
          if (!seen[o]) --count[o];
      stack.pop_back();
      continue;
    }
    const int v = kids[next++];
    double sum = gain[u];
    for (int o : ctx.sight[g][v])
      if (!seen[o] && count[o]++ == 0) sum += ctx.omega(o);
    gain[v] = sum;
    stack.emplace_back(v, first[v]);
  }
  return gain;
}

}  // namespace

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
  std::optional<TravelTimes> to_goal;
  if (!w.open) to_goal = dist.to(goal);
  std::vector<int> edges, count;
  std::vector<double> gains;
  while (true) {
    int best = -1;
    double best_score = 0;
    const TravelTimes from_at = dist.from(at);
    if (!dist.tabled()) {
      count.assign(env.num_states(), 0);
      gains = tree_gains(ctx, at, g, seen, count);
    }
    for (int v = 0; v < env.num_states(); ++v) {
      int d = from_at(v);
      if (v == at || d >= kUnreachable) continue;
      int back = w.open ? ctx.wait_dist[v] : (*to_goal)(v);
      if (back >= kUnreachable || t + d + back > k1) continue;
      // Gain along the shortest path to v.
      double gain = 0;
      if (!dist.tabled()) {
        gain = gains[v];
      } else {
        ++stamp;
        edges.clear();
        dist.path(at, v, edges);
        for (int e : edges) {
          const int u = env.edge(e).to;
          for (int o : ctx.sight[g][u])
            if (!seen[o] && mark[o] != stamp)
              gain += ctx.omega(o), mark[o] = stamp;
        }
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
    const TravelTimes from_at = dist.from(at);
    for (int q = 0; q < env.num_states(); ++q)
      if (env.self_loop(q) >= 0 && from_at(q) < best_wait)
        best_wait = from_at(q), target = q;
  }
  if (target >= 0 && target != at) go(ctx, at, target, t, path_edges, seen, g);
  if (path_edges.empty() || t > k1) return false;
  if (t < k1 && env.self_loop(at) < 0) return false;  // cannot wait there
  // Write the walk into the steps, then wait at its end until k1.
  stay(rp, write_path(rp, env, w.k0, path_edges), k1);
  return true;
}

void go(const ExploreContext& ctx, int& at, int v, int& t,
        std::vector<int>& edges, std::vector<char>& seen, int g) {
  const size_t first = edges.size();
  ctx.dist.path(at, v, edges);
  for (size_t i = first; i < edges.size(); ++i) {
    const Edge& e = ctx.env.edge(edges[i]);
    t += e.weight;
    at = e.to;
    for (int o : ctx.sight[g][at]) seen[o] = 1;
  }
}

bool straight(const ExploreContext& ctx, Schedule& plan, size_t j,
              const Window& w) {
  const Environment& env = ctx.env;
  RobotRoute& rp = plan.robots[j];
  const int home = state_at(rp, w.k0);
  const int goal = w.open ? home : state_at(rp, w.k1);
  if (ctx.dist.at(home, goal) >= kUnreachable) return false;
  std::vector<int> edges;
  ctx.dist.path(home, goal, edges);
  const int t = write_path(rp, env, w.k0, edges);
  if (t > w.k1 || (t < w.k1 && env.self_loop(goal) < 0)) return false;
  stay(rp, t, w.k1);
  return true;
}

}  // namespace catlas::detail
