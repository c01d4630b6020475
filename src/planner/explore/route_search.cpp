#include "planner/explore/route_search.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <optional>
#include <utility>

#include "catlas/tolerance.hpp"
#include "planner/explore/stops.hpp"

namespace catlas::detail {
namespace {

/// A hash of a walk's moves (edge and step).
size_t walk_hash(const std::vector<Move>& moves) {
  size_t h = 1469598103934665603ull;
  for (const Move& m : moves)
    h = (h ^ (static_cast<size_t>(m.edge) * 1000003u + m.t)) * 1099511628211ull;
  return h;
}

/// A stretch of robot j's route for the exact route search: from its
/// state at k0 to `goal` at k1 (-1: anywhere, only for k1 = K) doing
/// `stops`, or `kept` as the route has it (its observations `kept_sees`).
/// `reach`: the states from which a walk over it can observe (at a step
/// before K).
struct Stretch {
  int k0 = 0, k1 = 0, goal = -1;
  bool kept = false;
  std::vector<Stop> stops;
  std::vector<int> kept_sees;
  std::vector<char> reach;
};

/// The depth-first search for one robot's whole route with the others'
/// fixed: over the stretches in order, at each step every edge out of the
/// robot's state (self-loops too) that leaves time to do the stretch's
/// stops left and reach its goal by k1, and each stop where it stands that
/// can_do allows. A branch is cut when its gain plus what it could still
/// observe cannot beat the best walk: the Ω of the states not yet observed
/// that some state the walk can still stand on sees (within the current
/// stretch's ellipse dist(at, p) + dist(p, goal) ≤ k1 − t, or any later
/// stretch's), at most the ⌊δ_g·(K − 1 − t)⌋ largest of them.
class RouteSearch {
 public:
  RouteSearch(const AcceptStep& step, int g, std::vector<Stretch> parts,
              std::vector<char> seen, double floor,
              const std::set<size_t>& tabu, long max_nodes)
      : ctx_(step.context()),
        routes_(ctx_.routes()),
        step_(step),
        g_(g),
        parts_(std::move(parts)),
        seen_(std::move(seen)),
        count_(ctx_.env.num_states(), 0),
        best_(floor - kZeroTol),
        floor_(floor),
        tabu_(tabu),
        max_nodes_(max_nodes) {
    later_.assign(parts_.size(), std::vector<char>(ctx_.env.num_states(), 0));
    for (size_t i = parts_.size(); i-- > 1;) {
      later_[i - 1] = later_[i];
      for (int p = 0; p < ctx_.env.num_states(); ++p)
        later_[i - 1][p] = later_[i - 1][p] || parts_[i].reach[p];
    }
    for (int o = 0; o < ctx_.env.num_states(); ++o)
      if (!seen_[o] && ctx_.omega(o) > kTieTol) open_.push_back(o);
    for (const Stretch& s : parts_) {
      to_stops_.emplace_back(ctx_.dist, s.stops);
      // (a stretch without a goal never reads its column)
      to_goal_.push_back(s.goal < 0 ? TravelTimes() : ctx_.dist.to(s.goal));
    }
  }

  /// Runs the search from `start` at step 0; the best walk's moves, or
  /// nullopt when none beats the floor.
  std::optional<std::vector<Move>> run(int start) {
    if (ctx_.horizon > 0) observe(start, +1);
    enter(0, start);
    if (!found_) return std::nullopt;
    return best_moves_;
  }

 private:
  const ExploreContext& ctx_;
  const RouteTables& routes_;
  const AcceptStep& step_;
  int g_;
  std::vector<Stretch> parts_;
  std::vector<char> seen_;
  std::vector<int> count_;  ///< times the walk observes each state
  std::vector<std::vector<char>> later_;  ///< reach of the stretches after i
  std::vector<int> open_;  ///< states with Ω that no other robot observes
  std::vector<StopTimes> to_stops_;   ///< by stretch: d(·, its stops)
  std::vector<TravelTimes> to_goal_;  ///< by stretch: d(·, its goal)
  double gain_ = 0, best_;
  double floor_;                  ///< the Ω the route observes now
  const std::set<size_t>& tabu_;  ///< walks not to return as good as it
  bool found_ = false;
  long nodes_ = 0, max_nodes_;
  bool stopped_ = false;
  std::vector<Move> moves_, best_moves_;
  std::vector<double> values_;  ///< potential's scratch
  /// step's edges to try, by depth (moves_.size()), kept between calls.
  std::deque<std::vector<std::pair<double, int>>> next_;

  void observe(int q, int sign) {
    for (int o : ctx_.sight[g_][q]) {
      if (seen_[o]) continue;
      if (sign > 0 && count_[o]++ == 0) gain_ += ctx_.omega(o);
      if (sign < 0 && --count_[o] == 0) gain_ -= ctx_.omega(o);
    }
  }

  /// Stretch i from its start `at`: kept (its observations, then the
  /// next) or searched.
  void enter(size_t i, int at) {
    const Stretch& s = parts_[i];
    if (!s.kept) return step(s.k0, at, i, 0);
    for (int q : s.kept_sees) observe(q, +1);
    finish(i, s.goal);
    for (int q : s.kept_sees) observe(q, -1);
  }

  /// The end of stretch i at `at`: the next stretch, or a complete walk.
  void finish(size_t i, int at) {
    if (i + 1 < parts_.size()) return enter(i + 1, at);
    if (gain_ > best_ + kTieTol &&
        (gain_ > floor_ + kZeroTol || !tabu_.count(walk_hash(moves_)))) {
      best_ = gain_;
      best_moves_ = moves_;
      found_ = true;
    }
  }

  /// Time still needed from `at` in stretch i with the stops `done`.
  int need(size_t i, int at, unsigned done) const {
    return time_through(to_stops_[i], done, at, [&](int q) {
      return parts_[i].goal < 0 ? 0 : to_goal_[i](q);
    });
  }

  /// What the walk could still observe from `at` at step t of stretch i.
  double potential(int t, int at, size_t i) {
    const Stretch& s = parts_[i];
    const int K = ctx_.horizon;
    std::vector<double>& values = values_;
    values.clear();
    const TravelTimes from_at = ctx_.dist.from(at);
    const TravelTimes& to_goal = to_goal_[i];
    for (int o : open_) {
      if (count_[o] > 0) continue;
      bool can = false;
      for (int p : routes_.seers[g_][o]) {
        if (later_[i][p]) can = true;
        const int d = from_at(p);
        if (!can && d < kUnreachable && t + d < K &&
            (s.goal < 0 ||
             (to_goal(p) < kUnreachable && t + d + to_goal(p) <= s.k1)))
          can = true;
        if (can) break;
      }
      if (can) values.push_back(ctx_.omega(o));
    }
    const double cap =
        std::floor(routes_.fresh_per_step[g_] * std::max(0, K - 1 - t) + 1e-9);
    if (values.size() > cap) {
      const size_t n = static_cast<size_t>(cap);
      std::nth_element(values.begin(), values.begin() + n, values.end(),
                       std::greater<double>());
      values.resize(n);
    }
    double sum = 0;
    for (double v : values) sum += v;
    return sum;
  }

  void step(int t, int at, size_t i, unsigned done) {
    if (stopped_) return;
    if (++nodes_ > max_nodes_ ||
        (nodes_ % ExploreTuning::kRouteNodesPerUnit == 0 &&
         step_.out_of_work())) {
      stopped_ = true;
      return;
    }
    const Stretch& s = parts_[i];
    // A stop where the robot stands (at most one per state), done or not.
    for (size_t k = 0; k < s.stops.size(); ++k)
      if (!(done >> k & 1u) && s.stops[k].q == at &&
          can_do(ctx_.sc, s.stops, done, k, t, g_))
        step(t, at, i, done | 1u << k);
    const unsigned all = (1u << s.stops.size()) - 1u;
    if (t == s.k1) {
      if (done == all && (s.goal < 0 || at == s.goal)) finish(i, at);
      return;
    }
    if (gain_ + potential(t, at, i) <= best_ + kTieTol) return;
    // Edges that keep the stretch possible, most fresh Ω first (in the
    // list of this depth: the calls below are deeper).
    if (next_.size() <= moves_.size()) next_.resize(moves_.size() + 1);
    std::vector<std::pair<double, int>>& next = next_[moves_.size()];
    next.clear();
    for (int e : ctx_.env.out_edges(at)) {
      const Edge& ed = ctx_.env.edge(e);
      const int t2 = t + ed.weight;
      if (t2 > s.k1 || t2 + need(i, ed.to, done) > s.k1) continue;
      double fresh = 0;
      if (t2 < ctx_.horizon)
        for (int o : ctx_.sight[g_][ed.to])
          if (!seen_[o] && count_[o] == 0) fresh += ctx_.omega(o);
      // Waits after moves of no gain.
      next.emplace_back(ed.from == ed.to ? fresh - 1 : fresh, e);
    }
    std::stable_sort(next.begin(), next.end(), [](auto a, auto b) {
      return a.first > b.first + kTieTol;
    });
    for (auto [score, e] : next) {
      const Edge& ed = ctx_.env.edge(e);
      const int t2 = t + ed.weight;
      if (t2 < ctx_.horizon) observe(ed.to, +1);
      moves_.push_back(Move{i, e, t, done});
      step(t2, ed.to, i, done);
      moves_.pop_back();
      if (t2 < ctx_.horizon) observe(ed.to, -1);
      if (stopped_) return;
    }
  }
};

/// The moves of route rp that depart in the searched stretches of
/// `parts` (edge and step), as the search writes them.
std::vector<Move> route_moves(const Environment& env, const RobotRoute& rp,
                              const std::vector<Stretch>& parts) {
  std::vector<Move> out;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].kept) continue;
    for (int k = parts[i].k0; k < parts[i].k1; ++k) {
      const int q = state_at(rp, k);
      if (q < 0) continue;
      const Step& next = rp.steps[k + 1];
      int e = next.on_edge() ? next.edge : -1;
      if (e < 0)
        for (int x : env.out_edges(q))
          if (env.edge(x).to == next.state && env.edge(x).weight == 1) e = x;
      out.push_back(Move{i, e, k, 0});
    }
  }
  return out;
}

/// The exact route search for robot j (the others fixed): its route cut at
/// its anchors (as reroute cuts it), each stretch with its stops searched
/// (kept when stops_of cannot say them), at most kRouteNodes nodes; the
/// best walk that observes more than the route does (its own Ω: what no
/// other robot observes) written into `plan` with its shipments. False
/// when none is found.
bool exact_route(Schedule& plan, size_t j, const AcceptStep& step,
                 std::set<size_t>& tabu) {
  const ExploreContext& ctx = step.context();
  const Environment& env = ctx.env;
  const int K = ctx.horizon;
  RobotRoute& rp = plan.robots[j];
  const int g = ctx.sc.robots[rp.robot].cls;
  std::vector<int> cuts = ctx.anchors(plan, j);
  const bool kept_at_K = std::binary_search(cuts.begin(), cuts.end(), K);
  cuts.insert(cuts.begin(), 0);
  cuts.push_back(K);
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<Stretch> parts;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    Stretch s;
    s.k0 = cuts[i];
    s.k1 = cuts[i + 1];
    s.goal = state_at(rp, s.k1);
    std::optional<std::vector<Stop>> st = stops_of(ctx, plan, j, s.k0, s.k1);
    const bool open = s.k1 == K && !kept_at_K;
    s.kept = !st || state_at(rp, s.k0) < 0 || (s.goal < 0 && !open);
    s.reach.assign(env.num_states(), 0);
    if (s.kept) {
      for (int k = s.k0 + 1; k <= s.k1 && k < K; ++k)
        if (state_at(rp, k) >= 0) {
          s.kept_sees.push_back(state_at(rp, k));
          s.reach[state_at(rp, k)] = 1;
        }
      if (s.goal < 0) return false;  // ends on an edge: cannot follow
    } else {
      s.stops = std::move(*st);
      if (open) s.goal = -1;
      const TravelTimes from = ctx.dist.from(state_at(rp, s.k0));
      std::optional<TravelTimes> to_goal;
      if (s.goal >= 0) to_goal = ctx.dist.to(s.goal);
      for (int p = 0; p < env.num_states(); ++p) {
        const int d = from(p);
        if (d >= kUnreachable || s.k0 + d >= K) continue;
        const int back = s.goal < 0 ? 0 : (*to_goal)(p);
        s.reach[p] = back < kUnreachable && s.k0 + d + back <= s.k1;
      }
    }
    parts.push_back(std::move(s));
  }
  if (parts.empty()) return false;
  // The floor: the Ω the route observes alone now (a walk as good as it
  // is kept too: the sweeps move sideways).
  std::vector<char> seen = ctx.observed_without(plan, j, 0, K + 1);
  std::vector<char> own(env.num_states(), 0);
  for (int k = 0; k < K; ++k)
    if (state_at(rp, k) >= 0)
      for (int o : ctx.sight[g][state_at(rp, k)]) own[o] = !seen[o];
  double floor = 0;
  for (int o = 0; o < env.num_states(); ++o)
    if (own[o]) floor += ctx.omega(o);
  tabu.insert(walk_hash(route_moves(env, rp, parts)));
  RouteSearch search(step, g, parts, std::move(seen), floor, tabu,
                     ExploreTuning::kRouteNodes);
  std::optional<std::vector<Move>> moves = search.run(state_at(rp, 0));
  if (moves) tabu.insert(walk_hash(*moves));
  if (!moves) return false;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Stretch& s = parts[i];
    if (s.kept) continue;
    std::vector<Move> mine;
    std::vector<int> edges;
    for (const Move& m : *moves)
      if (m.part == i) mine.push_back(m), edges.push_back(m.edge);
    if (write_path(rp, env, s.k0, edges) != s.k1) return false;
    rewrite_shipments(ctx, rp, s.k0, s.k1, s.stops, mine);
  }
  return true;
}

}  // namespace

bool exact_routes(Schedule& plan, AcceptStep& step, RouteTabu& tabu) {
  const ExploreContext& ctx = step.context();
  bool changed = false;
  for (int sweep = 0; sweep < ExploreTuning::kRouteSweeps; ++sweep) {
    if (step.rule().min_exploration() >= ctx.omega.sum() - kZeroTol) break;
    bool moved = false;
    for (size_t j = 0; j < plan.robots.size(); ++j) {
      if (step.out_of_work()) return changed;
      Schedule trial = plan;
      if (!exact_route(trial, j, step, tabu[j])) continue;
      if (step.offer(plan, trial, GainRule::kKeeps, "route", j))
        moved = changed = true;
    }
    if (!moved) break;
  }
  return changed;
}

bool slide_claims(Schedule& plan, AcceptStep& step) {
  const ExploreContext& ctx = step.context();
  const std::vector<const Task*>& tasks = ctx.tasks;
  bool moved = false;
  for (size_t c = 0; c < plan.claims.size(); ++c) {
    const Claim claim = plan.claims[c];
    if (claim.credit <= kZeroTol || claim.task < 0 ||
        claim.task >= static_cast<int>(tasks.size()) || !tasks[claim.task])
      continue;
    for (int t = ctx.horizon - tasks[claim.task]->duration; t > claim.t; --t) {
      if (step.out_of_work()) return moved;
      plan.claims[c].t = t;
      if (step.holds(plan, "slide_claim")) {
        moved = true;
        break;
      }
      plan.claims[c] = claim;
    }
  }
  return moved;
}

}  // namespace catlas::detail
