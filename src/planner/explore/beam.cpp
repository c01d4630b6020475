#include "planner/explore/beam.hpp"

#include <algorithm>
#include <functional>
#include <optional>

#include "catlas/tolerance.hpp"

namespace catlas::detail {
namespace {

/// A partial walk of the beam: where and when it is, the stops done (a
/// bit per stop), the Ω it has gained and the states it observed that no
/// other step does (sorted), and how it got there (the arena index of its
/// parent and the edge taken; -1 for a stop done where the parent is).
struct BeamNode {
  int at = -1, t = 0;
  unsigned done = 0;
  double gain = 0;
  int parent = -1, edge = -1;
  std::vector<int> gained;
  size_t key = 0;  ///< hash of (at, done, gained)
};

size_t beam_key(const BeamNode& n) {
  size_t h = std::hash<int>()(n.at) * 31 + n.done;
  for (int o : n.gained) h = h * 1000003u ^ static_cast<size_t>(o);
  return h;
}

}  // namespace

bool beam_walk(const ExploreContext& ctx, Schedule& plan, size_t j,
               const Window& w, const std::vector<Stop>& stops, int width) {
  const Environment& env = ctx.env;
  const Distances& dist = ctx.dist;
  const int K = ctx.horizon;
  RobotRoute& rp = plan.robots[j];
  const int g = ctx.sc.robots[rp.robot].cls;
  const int home = state_at(rp, w.k0);
  const int goal = w.open ? -1 : state_at(rp, w.k1);
  const unsigned all = (1u << stops.size()) - 1u;
  std::optional<TravelTimes> to_goal;
  if (!w.open) to_goal = dist.to(goal);
  const StopTimes to_stops(dist, stops);
  // Time still needed from `at` with the stops `done`.
  auto need = [&](int at, unsigned done) {
    return time_through(to_stops, done, at, [&](int q) {
      return w.open ? ctx.wait_dist[q] : (*to_goal)(q);
    });
  };
  std::vector<char> seen = ctx.observed_without(plan, j, w.k0, w.k1);
  if (w.k0 < K)
    for (int o : ctx.sight[g][home]) seen[o] = 1;
  std::vector<BeamNode> arena{BeamNode{home, w.k0, 0, 0, -1, -1, {}, 0}};
  arena[0].key = beam_key(arena[0]);
  std::vector<std::vector<int>> by_time(w.k1 - w.k0 + 1);
  by_time[0].push_back(0);
  // The stops that can be done on arrival at the nodes of `level`, each
  // as a child node added to it.
  auto arrive = [&](std::vector<int>& level) {
    for (size_t at = 0; at < level.size(); ++at) {
      const int n = level[at];
      for (size_t s = 0; s < stops.size(); ++s) {
        if (arena[n].done >> s & 1u || stops[s].q != arena[n].at ||
            !can_do(ctx.sc, stops, arena[n].done, s, arena[n].t, g))
          continue;
        BeamNode child{arena[n].at,    arena[n].t, arena[n].done | 1u << s,
                       arena[n].gain,  n,          -1,
                       arena[n].gained};
        child.key = beam_key(child);
        level.push_back(static_cast<int>(arena.size()));
        arena.push_back(std::move(child));
      }
    }
  };
  if (!stops.empty()) arrive(by_time[0]);
  int best = -1;
  double best_gain = kTieTol;
  for (int dt = 0; dt <= w.k1 - w.k0; ++dt) {
    std::vector<int>& level = by_time[dt];
    std::stable_sort(level.begin(), level.end(), [&](int x, int y) {
      return arena[x].gain > arena[y].gain;
    });
    std::vector<int> kept;
    for (int id : level) {
      if (static_cast<int>(kept.size()) >= width) break;
      bool same = false;
      for (int k : kept)
        same = same ||
               (arena[k].key == arena[id].key && arena[k].at == arena[id].at &&
                arena[k].done == arena[id].done &&
                arena[k].gained == arena[id].gained);
      if (!same) kept.push_back(id);
    }
    for (int id : kept) {
      const int at = arena[id].at, t = arena[id].t;
      const bool can_end =
          arena[id].done == all &&
          (w.open ? (t == w.k1 || env.self_loop(at) >= 0)
                  : (at == goal && (t == w.k1 || env.self_loop(at) >= 0)));
      if (can_end && id > 0 && arena[id].gain > best_gain + kTieTol)
        best = id, best_gain = arena[id].gain;
      for (int e : env.out_edges(at)) {
        const Edge& edge = env.edge(e);
        if (edge.to == edge.from) continue;
        const int t2 = t + edge.weight;
        const int back = stops.empty() ? (w.open ? ctx.wait_dist[edge.to]
                                                 : (*to_goal)(edge.to))
                                       : need(edge.to, arena[id].done);
        if (back >= kUnreachable || t2 + back > w.k1) continue;
        BeamNode child{edge.to, t2, arena[id].done,  arena[id].gain,
                       id,      e,  arena[id].gained};
        if (t2 < K)
          for (int o : ctx.sight[g][edge.to]) {
            auto it =
                std::lower_bound(child.gained.begin(), child.gained.end(), o);
            if (seen[o] || (it != child.gained.end() && *it == o)) continue;
            child.gained.insert(it, o);
            child.gain += ctx.omega(o);
          }
        child.key = beam_key(child);
        std::vector<int>& next = by_time[t2 - w.k0];
        const size_t from = next.size();
        next.push_back(static_cast<int>(arena.size()));
        arena.push_back(std::move(child));
        if (!stops.empty()) {
          std::vector<int> added(next.begin() + from, next.end());
          arrive(added);
          next.insert(next.end(), added.begin() + 1, added.end());
        }
      }
    }
    // Only the parents and edges of expanded walks are needed from here.
    for (int id : level) std::vector<int>().swap(arena[id].gained);
  }
  if (best < 0) return false;
  // The moves back from the best walk's end, each with the load it had.
  std::vector<int> path_edges;
  std::vector<Move> moves;
  for (int id = best; arena[id].parent >= 0; id = arena[id].parent)
    if (arena[id].edge >= 0) {
      const int e = arena[id].edge;
      path_edges.push_back(e);
      moves.push_back(Move{0, e, arena[id].t - env.edge(e).weight,
                           arena[arena[id].parent].done});
    }
  std::reverse(path_edges.begin(), path_edges.end());
  std::reverse(moves.begin(), moves.end());
  stay(rp, write_path(rp, env, w.k0, path_edges), w.k1);
  rewrite_shipments(ctx, rp, w.k0, w.k1, stops, moves);
  return true;
}

}  // namespace catlas::detail
