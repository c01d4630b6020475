#include "catlas/environment.hpp"

#include <functional>
#include <queue>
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

std::vector<int> states_within_hops(const Environment& env, int source,
                                    int max_hops) {
  std::vector<int> hops(env.num_states(), -1);
  std::vector<int> frontier{source};
  hops.at(source) = 0;
  for (int h = 1; h <= max_hops && !frontier.empty(); ++h) {
    std::vector<int> next;
    auto visit = [&](int q) {
      if (hops[q] < 0) {
        hops[q] = h;
        next.push_back(q);
      }
    };
    for (int q : frontier) {
      for (int e : env.out_edges(q)) visit(env.edge(e).to);
      for (int e : env.in_edges(q)) visit(env.edge(e).from);
    }
    frontier = std::move(next);
  }
  std::vector<int> out;
  for (int q = 0; q < env.num_states(); ++q)
    if (hops[q] >= 0) out.push_back(q);
  return out;
}

}  // namespace catlas
