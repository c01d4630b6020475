#include "catlas/environment.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <queue>
#include <unordered_set>
#include <utility>

namespace catlas {

ShortestPathTree shortest_path_tree(const Environment& env,
                                    const std::vector<int>& sources) {
  ShortestPathTree tree;
  tree.time.assign(env.num_states(), -1);
  tree.via.assign(env.num_states(), -1);
  using Item = std::pair<int, int>;  // (time, state)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int s : sources) {
    tree.time.at(s) = 0;
    queue.emplace(0, s);
  }
  while (!queue.empty()) {
    auto [d, q] = queue.top();
    queue.pop();
    if (d > tree.time[q]) continue;
    for (int e : env.out_edges(q)) {
      const Edge& ed = env.edge(e);
      const long long wide = static_cast<long long>(d) + ed.weight;
      if (wide > kMaxTravelTime) continue;  // beyond any horizon: unreached
      const int nd = static_cast<int>(wide);
      if (tree.time[ed.to] < 0 || nd < tree.time[ed.to]) {
        tree.time[ed.to] = nd;
        tree.via[ed.to] = e;
        queue.emplace(nd, ed.to);
      }
    }
  }
  return tree;
}

std::vector<int> ShortestPathTree::path_to(const Environment& env,
                                           int target) const {
  std::vector<int> edges;
  for (int q = target; via.at(q) >= 0; q = env.edge(via[q]).from)
    edges.push_back(via[q]);
  return {edges.rbegin(), edges.rend()};
}

std::vector<int> shortest_times(const Environment& env,
                                const std::vector<int>& sources) {
  return shortest_path_tree(env, sources).time;
}

std::vector<int> shortest_times_to(const Environment& env,
                                   const std::vector<int>& targets) {
  std::vector<int> time(env.num_states(), -1);
  using Item = std::pair<int, int>;  // (time, state)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int s : targets) {
    time.at(s) = 0;
    queue.emplace(0, s);
  }
  while (!queue.empty()) {
    auto [d, q] = queue.top();
    queue.pop();
    if (d > time[q]) continue;
    for (int e : env.in_edges(q)) {
      const Edge& ed = env.edge(e);
      const long long wide = static_cast<long long>(d) + ed.weight;
      if (wide > kMaxTravelTime) continue;  // beyond any horizon: unreached
      const int nd = static_cast<int>(wide);
      if (time[ed.from] < 0 || nd < time[ed.from]) {
        time[ed.from] = nd;
        queue.emplace(nd, ed.from);
      }
    }
  }
  return time;
}

std::vector<int> states_within_hops(const Environment& env, int source,
                                    int max_hops) {
  CATLAS_CHECK(source >= 0 && source < env.num_states(),
               "states_within_hops: bad source");
  // Only the neighbourhood is touched (no array over every state): the
  // sight tables call this for every state of maps of 10⁵ states.
  std::vector<int> out{source};
  std::unordered_set<int> reached{source};
  std::vector<int> frontier{source};
  for (int h = 1; h <= max_hops && !frontier.empty(); ++h) {
    std::vector<int> next;
    auto visit = [&](int q) {
      if (reached.insert(q).second) {
        next.push_back(q);
        out.push_back(q);
      }
    };
    for (int q : frontier) {
      for (int e : env.out_edges(q)) visit(env.edge(e).to);
      for (int e : env.in_edges(q)) visit(env.edge(e).from);
    }
    frontier = std::move(next);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<bool> at_a_state_at(const Environment& env, int start, int k,
                                  long long max_work) {
  CATLAS_CHECK(start >= 0 && start < env.num_states() && k >= 0,
               "at_a_state_at: bad start or step");
  if (k == 0 || env.self_loop(start) >= 0) return true;
  const std::vector<int> time = shortest_times(env, {start});
  for (int q = 0; q < env.num_states(); ++q)
    if (time[q] >= 0 && time[q] <= k && env.self_loop(q) >= 0) return true;
  // No wait on the way: follow the steps at which walks are at states.
  std::map<int, std::vector<int>> at{{0, {start}}};
  long long work = 0;
  while (!at.empty() && at.begin()->first < k) {
    auto first = at.begin();
    const int t = first->first;
    std::vector<int> now = std::move(first->second);
    at.erase(first);
    std::sort(now.begin(), now.end());
    now.erase(std::unique(now.begin(), now.end()), now.end());
    for (int q : now)
      for (int e : env.out_edges(q)) {
        if (++work > max_work) return std::nullopt;
        const Edge& ed = env.edge(e);
        if (ed.weight <= k - t) at[t + ed.weight].push_back(ed.to);
      }
  }
  return !at.empty() && at.begin()->first == k;
}

}  // namespace catlas
