#include "catlas/environment.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <queue>
#include <unordered_set>
#include <utility>

namespace catlas {

namespace {

/// Edge weights up to this are searched with buckets (Dial's algorithm: a
/// scan of at most this many empty buckets between two times reached);
/// above, with a binary heap.
constexpr int kBucketMaxWeight = 64;

/// Dijkstra from `sources` over the out-edges (forward) or the in-edges
/// (backward), visiting states in increasing (time, state index) order:
/// with a bucket per time (every weight is at least 1, so a bucket is
/// complete when it is reached) or a heap, the same order and the same
/// result. `via` (may be null) gets the edge a state was reached by.
void dijkstra(const Environment& env, const std::vector<int>& sources,
              bool forward, std::vector<int>& time, std::vector<int>* via) {
  time.assign(env.num_states(), -1);
  if (via) via->assign(env.num_states(), -1);
  auto relax = [&](int d, int q, auto&& push) {
    for (int e : forward ? env.out_edges(q) : env.in_edges(q)) {
      const Edge& ed = env.edge(e);
      const int v = forward ? ed.to : ed.from;
      const long long wide = static_cast<long long>(d) + ed.weight;
      if (wide > kMaxTravelTime) continue;  // beyond any horizon: unreached
      const int nd = static_cast<int>(wide);
      if (time[v] < 0 || nd < time[v]) {
        time[v] = nd;
        if (via) (*via)[v] = e;
        push(nd, v);
      }
    }
  };
  if (env.max_weight() <= kBucketMaxWeight) {
    // A ring of max_weight + 1 buckets holds every time still queued.
    const int ring = env.max_weight() + 1;
    std::vector<std::vector<int>> bucket(ring);
    long long queued = 0;
    auto push = [&](int t, int q) {
      bucket[t % ring].push_back(q);
      ++queued;
    };
    for (int s : sources) {
      time.at(s) = 0;
      push(0, s);
    }
    std::vector<int> now;
    for (int d = 0; queued > 0; ++d) {
      now.swap(bucket[d % ring]);
      if (now.empty()) continue;
      queued -= static_cast<long long>(now.size());
      std::sort(now.begin(), now.end());
      for (size_t i = 0; i < now.size(); ++i) {
        const int q = now[i];
        if (time[q] != d || (i > 0 && now[i - 1] == q)) continue;  // stale
        relax(d, q, push);
      }
      now.clear();
    }
    return;
  }
  using Item = std::pair<int, int>;  // (time, state)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  auto push = [&](int t, int q) { queue.emplace(t, q); };
  for (int s : sources) {
    time.at(s) = 0;
    push(0, s);
  }
  while (!queue.empty()) {
    auto [d, q] = queue.top();
    queue.pop();
    if (d > time[q]) continue;
    relax(d, q, push);
  }
}

}  // namespace

ShortestPathTree shortest_path_tree(const Environment& env,
                                    const std::vector<int>& sources) {
  ShortestPathTree tree;
  dijkstra(env, sources, /*forward=*/true, tree.time, &tree.via);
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
  std::vector<int> time;
  dijkstra(env, targets, /*forward=*/false, time, nullptr);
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
