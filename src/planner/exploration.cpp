// The exploration improver: idle stretches turned into greedy walks through
// uncertain states.
#include <algorithm>
#include <functional>
#include <limits>
#include <optional>

#include "catlas/tolerance.hpp"
#include "planner/decoder.hpp"
#include "planner/improve.hpp"

namespace catlas {
namespace {

/// All-pairs shortest travel times with first hops for path recovery.
struct Distances {
  int n = 0;
  std::vector<int> time;  ///< time[u·n+v]
  std::vector<int> next;  ///< first edge of a shortest u→v path
  int at(int u, int v) const { return time[u * n + v]; }
};

Distances all_pairs(const Environment& env) {
  Distances d;
  d.n = env.num_states();
  d.time.assign(d.n * d.n, kUnreachable);
  d.next.assign(d.n * d.n, -1);
  for (int src = 0; src < d.n; ++src) {
    const ShortestPathTree tree = shortest_path_tree(env, {src});
    int* first = &d.next[src * d.n];  // first edge of the tree's path to v
    std::vector<int> chain;
    for (int v = 0; v < d.n; ++v) {
      if (tree.time[v] < 0) continue;
      d.time[src * d.n + v] = tree.time[v];
      // Up the tree to the source or to a state whose first edge is known.
      for (int u = v; u != src && first[u] < 0; u = env.edge(tree.via[u]).from)
        chain.push_back(u);
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const int from = env.edge(tree.via[*it]).from;
        first[*it] = from == src ? tree.via[*it] : first[from];
      }
      chain.clear();
    }
  }
  return d;
}

class Explorer {
 public:
  Explorer(const Scenario& sc, const Eigen::MatrixXd& stocks,
           const Eigen::VectorXd& omega)
      : sc_(sc),
        env_(sc.env),
        stocks_(stocks),
        omega_(omega),
        K_(sc.horizon),
        dist_(all_pairs(sc.env)) {
    wait_dist_.assign(env_.num_states(), kUnreachable);
    for (int v = 0; v < env_.num_states(); ++v)
      for (int w = 0; w < env_.num_states(); ++w)
        if (env_.self_loop(w) >= 0)
          wait_dist_[v] = std::min(wait_dist_[v], dist_.at(v, w));
    sight_.resize(sc.num_classes());
    for (int g = 0; g < sc.num_classes(); ++g)
      for (int q = 0; q < env_.num_states(); ++q)
        sight_[g].push_back(
            states_within_hops(env_, q, sc.classes[g].sensor.radius));
  }

  Schedule run(Schedule plan) {
    std::optional<Acceptance> rule =
        Acceptance::no_worse_than(sc_, stocks_, omega_, plan);
    if (!rule) return plan;
    for (size_t j = 0; j < plan.robots.size(); ++j) {
      for (auto [k0, k1] : idle_stretches(plan.robots[j])) {
        Schedule trial = plan;
        if (!excursion(trial, j, k0, k1)) continue;
        const double e = exploration_value(sc_, trial, omega_);
        if (e <= rule->min_exploration() + kTieTol || !rule->accepts(trial))
          continue;
        plan = std::move(trial);
        rule->raise_exploration(e);
      }
    }
    return plan;
  }

 private:
  static int state_at(const RobotRoute& rp, int k) { return rp.state_at(k); }

  /// Maximal [k0, k1] with the robot at one state throughout, k1 > k0 + 1.
  std::vector<std::pair<int, int>> idle_stretches(const RobotRoute& rp) const {
    std::vector<std::pair<int, int>> out;
    int k = 0;
    while (k <= K_) {
      int q = state_at(rp, k);
      int end = k;
      while (q >= 0 && end + 1 <= K_ && state_at(rp, end + 1) == q) ++end;
      if (q >= 0 && end - k >= 2) out.emplace_back(k, end);
      k = end + 1;
    }
    // Longest first: they leave the most room.
    std::stable_sort(out.begin(), out.end(), [](auto a, auto b) {
      return a.second - a.first > b.second - b.first;
    });
    return out;
  }

  /// States observed by the plan without robot j's steps in [k0, k1).
  std::vector<char> observed_without(const Schedule& plan, size_t j, int k0,
                                     int k1) const {
    std::vector<char> seen(env_.num_states(), 0);
    for (size_t i = 0; i < plan.robots.size(); ++i) {
      const RobotRoute& rp = plan.robots[i];
      const int g = sc_.robots[rp.robot].cls;
      for (int k = 0; k < K_; ++k) {
        if (i == j && k >= k0 && k < k1) continue;
        int q = state_at(rp, k);
        if (q >= 0)
          for (int o : sight_[g][q]) seen[o] = 1;
      }
    }
    return seen;
  }

  /// Replaces robot j's wait at q over [k0, k1] by a greedy walk.
  bool excursion(Schedule& plan, size_t j, int k0, int k1) const {
    RobotRoute& rp = plan.robots[j];
    const int g = sc_.robots[rp.robot].cls;
    const int home = state_at(rp, k0);
    const bool open = k1 == K_;
    std::vector<char> seen = observed_without(plan, j, k0, k1);
    for (int o : sight_[g][home]) seen[o] = 1;
    std::vector<int> path_edges;
    int at = home, t = k0;
    while (true) {
      int best = -1;
      double best_ratio = 0;
      for (int v = 0; v < env_.num_states(); ++v) {
        int d = dist_.at(at, v);
        if (v == at || d >= kUnreachable) continue;
        int back = open ? wait_dist_[v] : dist_.at(v, home);
        if (back >= kUnreachable || t + d + back > k1) continue;
        // Gain along the shortest path to v.
        double gain = 0;
        std::vector<char> local = seen;
        for (int u = at; u != v;) {
          int e = dist_.next[u * dist_.n + v];
          u = env_.edge(e).to;
          for (int o : sight_[g][u])
            if (!local[o]) gain += omega_(o), local[o] = 1;
        }
        double ratio = gain / d;
        if (gain > kTieTol && ratio > best_ratio + kTieTol)
          best_ratio = ratio, best = v;
      }
      if (best < 0) break;
      go(at, best, t, path_edges, seen, g);
    }
    int target = home;
    if (open) {  // end at the nearest state where the robot can wait
      int best_wait = kUnreachable;
      for (int w = 0; w < env_.num_states(); ++w)
        if (env_.self_loop(w) >= 0 && dist_.at(at, w) < best_wait)
          best_wait = dist_.at(at, w), target = w;
    }
    if (target != at) go(at, target, t, path_edges, seen, g);
    if (path_edges.empty() || t > k1) return false;
    // Write the walk into the steps, then wait at its end until k1.
    stay(rp, write_path(rp, env_, k0, path_edges), k1);
    return true;
  }

  /// Moves from `at` to v along a shortest path, marking what it sees.
  void go(int& at, int v, int& t, std::vector<int>& edges,
          std::vector<char>& seen, int g) const {
    while (at != v) {
      int e = dist_.next[at * dist_.n + v];
      edges.push_back(e);
      t += env_.edge(e).weight;
      at = env_.edge(e).to;
      for (int o : sight_[g][at]) seen[o] = 1;
    }
  }

  const Scenario& sc_;
  const Environment& env_;
  const Eigen::MatrixXd& stocks_;
  const Eigen::VectorXd& omega_;
  const int K_;
  Distances dist_;
  std::vector<int> wait_dist_;
  std::vector<std::vector<std::vector<int>>> sight_;
};

}  // namespace

Schedule improve_exploration(const Scenario& scenario, const Schedule& plan,
                             const Eigen::MatrixXd& stocks,
                             const Eigen::VectorXd& omega) {
  return Explorer(scenario, stocks, omega).run(plan);
}

}  // namespace catlas
