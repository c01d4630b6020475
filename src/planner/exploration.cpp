// The exploration improvers: idle stretches, then any window of a route with
// slack, turned into greedy walks through uncertain states.
#include <algorithm>
#include <functional>
#include <limits>
#include <optional>
#include <set>

#include "catlas/limits.hpp"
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
        dist_(all_pairs(sc.env)),
        sight_(sight_table(sc)) {
    wait_dist_.assign(env_.num_states(), kUnreachable);
    for (int v = 0; v < env_.num_states(); ++v)
      for (int w = 0; w < env_.num_states(); ++w)
        if (env_.self_loop(w) >= 0)
          wait_dist_[v] = std::min(wait_dist_[v], dist_.at(v, w));
    for (const Task* task : tasks(sc.formula)) {
      if (task->id >= static_cast<int>(tasks_.size()))
        tasks_.resize(task->id + 1, nullptr);
      tasks_[task->id] = task;
    }
  }

  /// The idle-stretch pass: each maximal wait of each robot (longest
  /// first) replaced once by a ratio walk.
  Schedule run_stretches(Schedule plan) const {
    std::optional<Acceptance> rule =
        Acceptance::no_worse_than(sc_, stocks_, omega_, plan);
    if (!rule) return plan;
    rule->use_sight(sight_);
    for (size_t j = 0; j < plan.robots.size(); ++j) {
      for (auto [k0, k1] : idle_stretches(plan.robots[j])) {
        Schedule trial = plan;
        if (!walk(trial, j, Window{k0, k1, k1 == K_, 0}, Strategy::kRatio))
          continue;
        const double e = exploration_value(trial, sc_, sight_, omega_);
        if (e <= rule->min_exploration() + kTieTol || !rule->accepts(trial))
          continue;
        plan = std::move(trial);
        rule->raise_exploration(e);
      }
    }
    return plan;
  }

  /// The window search: passes over the robots, each change the best walk
  /// of the first window (most slack first) that raises J_exp and passes
  /// the rule, until a pass changes nothing.
  Schedule run_windows(Schedule plan, WorkBudget& work, bool kicks) {
    std::optional<Acceptance> rule = start_search(plan, work);
    if (!rule) return plan;
    for (int pass = 0; pass < kPasses; ++pass) {
      bool improved = false;
      for (size_t j = 0; j < plan.robots.size(); ++j)
        for (int n = 0; n < kChangesPerRobot && improve_robot(plan, j, *rule);
             ++n)
          improved = true;
      if (!improved) break;
    }
    if (kicks) {
      for (int round = 0; round < kReroutes && reroute(plan, *rule); ++round)
        local_search(plan, *rule, plan.robots.size() - 1);
      kick(plan, *rule);
    }
    return plan;
  }

  /// Rounds of the exact route sweeps (exact_routes), each followed by the
  /// window search's passes, while a round changes the plan and `work`
  /// lasts.
  Schedule run_routes(Schedule plan, WorkBudget& work) {
    std::optional<Acceptance> rule = start_search(plan, work);
    if (!rule || K_ > kRouteMaxHorizon) return plan;
    prepare_routes();
    tabu_.assign(plan.robots.size(), {});
    for (int round = 0; round < kRouteRounds && !out_of_work(); ++round) {
      const bool slid = slide_claims(plan, *rule);
      if (!exact_routes(plan, *rule) && !slid) break;
      local_search(plan, *rule, plan.robots.size() - 1);
    }
    return plan;
  }

 private:
  /// The search's budget `work`, and the rule of a search from `plan` (its
  /// floors, J_exp by the sight table); nullopt when the monitor finds
  /// `plan` infeasible.
  std::optional<Acceptance> start_search(const Schedule& plan,
                                         WorkBudget& work) {
    work_ = &work;
    std::optional<Acceptance> rule =
        Acceptance::no_worse_than(sc_, stocks_, omega_, plan);
    if (rule) rule->use_sight(sight_);
    return rule;
  }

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

  // Passes over all robots, and accepted changes per robot and pass.
  static constexpr int kPasses = 4;
  static constexpr int kChangesPerRobot = 12;
  // Windows per robot undone by the kicks.
  static constexpr int kKicks = 6;
  // The longest wait a detour earlier in the route may take from a later one.
  static constexpr int kMaxShift = 6;
  // Walk strategies: most Ω per unit of time, or most Ω per target (both
  // greedy, to a target along a shortest path), or the beam over walks.
  enum class Strategy { kRatio, kGain, kBeam };
  // Partial walks kept per arrival time by the beam.
  static constexpr int kBeamWidth = 48;
  // The reroutes' beam, and the most stops a rerouted stretch may have.
  static constexpr int kRerouteWidth = 256;
  static constexpr int kMaxStops = 4;
  // Rounds of reroutes (each followed by the passes) while one changes.
  static constexpr int kReroutes = 4;
  // The exact route search: nodes per robot, and sweeps over the robots.
  static constexpr long kRouteNodes = 300000;
  static constexpr int kRouteSweeps = 10;
  // The route search's nodes that count as one unit of a search's work.
  static constexpr long kRouteNodesPerUnit = 1024;
  // Rounds of route sweeps and passes.
  static constexpr int kRouteRounds = 8;
  // The longest horizon the route search (one level of recursion a step)
  // takes on.
  static constexpr int kRouteMaxHorizon = 500;

  struct Window {
    int k0 = 0, k1 = 0;  ///< the robot is at states at both
    bool open = false;   ///< k1 = K: end at any state where it can wait
    int slack = 0;       ///< time beyond the shortest way from k0's to k1's
  };

  /// One accepted change of robot j's route: the first window (most slack
  /// first) whose walk raises J_exp and passes the rule.
  bool improve_robot(Schedule& plan, size_t j, Acceptance& rule) const {
    for (const Window& w : windows(plan.robots[j]))
      for (Strategy s : {Strategy::kRatio, Strategy::kGain, Strategy::kBeam}) {
        if (out_of_work()) return false;
        Schedule trial = plan;
        if (!walk(trial, j, w, s)) continue;
        const double e = exploration_value(trial, sc_, sight_, omega_);
        if (e <= rule.min_exploration() + kTieTol || !rule.accepts(trial))
          continue;
        plan = std::move(trial);
        rule.raise_exploration(e);
        return true;
      }
    return shift_detour(plan, j, rule);
  }

  /// A detour from an earlier state paid for by a later wait: the robot
  /// waits Δ steps at its state of step k0 (everything it does from k0 to
  /// the start s of a later wait, shipments included, Δ steps later; the
  /// wait Δ shorter), and the Δ steps become a walk back to that state.
  bool shift_detour(Schedule& plan, size_t j, Acceptance& rule) const {
    if (shift_detour_from(plan, plan, j, rule, -1)) return true;
    // A loop of the route (out from a state and back, no shipment of the
    // robot departing inside) counts as a wait there: flattened into one,
    // its steps may pay for a detour earlier in the route.
    const RobotRoute& rp = plan.robots[j];
    std::vector<char> ships(static_cast<size_t>(std::max(K_, 0)) + 1, 0);
    for (const Shipment& sh : rp.shipments)
      if (sh.t >= 0 && sh.t <= K_) ships[sh.t] = 1;
    for (int s = 1; s < K_; ++s) {
      const int b = state_at(rp, s);
      if (b < 0 || env_.self_loop(b) < 0 || ships[s]) continue;
      for (int e = s + 2; e <= K_ && !ships[e - 1]; ++e) {
        if (state_at(rp, e) != b) continue;
        bool moves = false;
        for (int k = s + 1; k < e; ++k) moves = moves || state_at(rp, k) != b;
        if (!moves) continue;  // already a wait
        Schedule flat = plan;
        stay(flat.robots[j], s, e);
        if (shift_detour_from(plan, flat, j, rule, s)) return true;
        if (out_of_work()) return false;
      }
    }
    return false;
  }

  /// The detours of base (plan with robot j's route, perhaps with a loop
  /// flattened into a wait at `only`, then only that wait), the first one
  /// accepted written into plan.
  bool shift_detour_from(Schedule& plan, const Schedule& base, size_t j,
                         Acceptance& rule, int only) const {
    // First detours back at their state (m = 0), then detours that rejoin
    // the route m steps later (the robot's steps k0 … k0 + m replaced by a
    // walk of Δ + m steps, no shipment of it departing in between).
    for (bool rejoin : {false, true}) {
      const RobotRoute& rp = base.robots[j];
      for (int s = 1; s < K_; ++s) {
        const int b = state_at(rp, s);
        if (b < 0 || state_at(rp, s - 1) == b) continue;  // a wait starts at s
        int e = s;
        while (e + 1 <= K_ && state_at(rp, e + 1) == b) ++e;
        if (only >= 0 && (only < s || only > e)) continue;
        const int room = std::min(e - s, kMaxShift);
        if (room < 2) continue;
        for (int k0 = s - 1; k0 >= 0; --k0) {
          const int a = state_at(rp, k0);
          if (a < 0 || (!rejoin && env_.self_loop(a) < 0)) continue;
          for (int m = rejoin ? 1 : 0; m <= (rejoin ? s - k0 : 0); ++m) {
            if (m > 0 && departs(rp, k0 + m - 1)) break;
            if (state_at(rp, k0 + m) < 0) continue;
            for (int delta = room; delta >= 2; --delta) {
              if (out_of_work()) return false;
              Schedule trial = base;
              shift(trial.robots[j], k0, s, delta);
              if (!walk(trial, j, Window{k0, k0 + delta + m, false, 0},
                        Strategy::kRatio))
                continue;
              const double gain = exploration_value(trial, sc_, sight_, omega_);
              if (gain <= rule.min_exploration() + kTieTol ||
                  !rule.accepts(trial))
                continue;
              plan = std::move(trial);
              rule.raise_exploration(gain);
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  /// Whether a shipment of route rp departs at step k.
  static bool departs(const RobotRoute& rp, int k) {
    for (const Shipment& sh : rp.shipments)
      if (sh.t == k) return true;
    return false;
  }

  /// Robot route rp waits `delta` steps at its state of step k0; its steps
  /// and shipments from k0 up to s (the start of a wait at least delta long)
  /// happen delta steps later.
  static void shift(RobotRoute& rp, int k0, int s, int delta) {
    const std::vector<Step> old = rp.steps;
    for (int k = k0 + 1; k <= k0 + delta; ++k) rp.steps[k] = old[k0];
    for (int k = k0 + delta + 1; k <= s + delta; ++k)
      rp.steps[k] = old[k - delta];
    for (Shipment& sh : rp.shipments)
      if (sh.t >= k0 && sh.t < s) sh.t += delta;
  }

  /// The windows a walk may replace: between two of the route's events
  /// (k = 0, K, the ends of its waits, its shipments' departures and
  /// arrivals) and inside every wait (to or from each of its steps), with no
  /// shipment departing inside and at least two steps of slack.
  std::vector<Window> windows(const RobotRoute& rp) const {
    const size_t steps = static_cast<size_t>(std::max(K_, 0)) + 1;
    std::vector<char> ships(steps, 0), event(steps, 0);
    for (const Shipment& sh : rp.shipments) {
      if (sh.t >= 0 && sh.t <= K_) ships[sh.t] = 1, event[sh.t] = 1;
      const int arrive = sh.t + env_.edge(sh.edge).weight;
      if (arrive <= K_) event[arrive] = 1;
    }
    event.front() = 1;
    event.back() = 1;
    std::vector<std::pair<int, int>> pairs;
    for (int k = 0; k <= K_;) {
      const int q = state_at(rp, k);
      int end = k;
      while (q >= 0 && end + 1 <= K_ && state_at(rp, end + 1) == q) ++end;
      if (q >= 0 && end > k) {
        event[k] = event[end] = 1;
        for (int m = k + 1; m < end; ++m)
          pairs.emplace_back(k, m), pairs.emplace_back(m, end);
      }
      k = end + 1;
    }
    for (int a = 0; a <= K_; ++a)
      for (int b = a + 1; b <= K_; ++b)
        if (event[a] && event[b]) pairs.emplace_back(a, b);
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    std::vector<int> ship_before(K_ + 2, 0);  // shipments departing before k
    for (int k = 0; k <= K_; ++k)
      ship_before[k + 1] = ship_before[k] + ships[k];
    std::vector<Window> out;
    for (auto [a, b] : pairs) {
      const int qa = state_at(rp, a), qb = state_at(rp, b);
      if (qa < 0 || qb < 0 || ship_before[b] - ship_before[a] > 0) continue;
      // Ending at K: back at the same state, or (open) anywhere it can wait.
      for (bool open : {false, true}) {
        if (open && b != K_) continue;
        Window w{a, b, open, 0};
        const int need = open ? wait_dist_[qa] : dist_.at(qa, qb);
        if (need >= kUnreachable) continue;
        w.slack = b - a - need;
        if (w.slack >= 2) out.push_back(w);
      }
    }
    std::stable_sort(
        out.begin(), out.end(),
        [](const Window& x, const Window& y) { return x.slack > y.slack; });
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

  /// Replaces robot j's steps over window w by a greedy walk from its state
  /// at k0 that is back at its state at k1 (or, open, ends where it can
  /// wait) and waits there until k1. False when there is no walk.
  bool walk(Schedule& plan, size_t j, const Window& w,
            Strategy strategy) const {
    if (strategy == Strategy::kBeam) return beam_walk(plan, j, w);
    RobotRoute& rp = plan.robots[j];
    const int g = sc_.robots[rp.robot].cls;
    const int home = state_at(rp, w.k0);
    const int goal = w.open ? -1 : state_at(rp, w.k1);
    const int k1 = w.k1;
    std::vector<char> seen = observed_without(plan, j, w.k0, w.k1);
    for (int o : sight_[g][home]) seen[o] = 1;
    std::vector<int> path_edges;
    int at = home, t = w.k0;
    std::vector<int> mark(env_.num_states(), 0);
    int stamp = 0;
    while (true) {
      int best = -1;
      double best_score = 0;
      for (int v = 0; v < env_.num_states(); ++v) {
        int d = dist_.at(at, v);
        if (v == at || d >= kUnreachable) continue;
        int back = w.open ? wait_dist_[v] : dist_.at(v, goal);
        if (back >= kUnreachable || t + d + back > k1) continue;
        // Gain along the shortest path to v.
        double gain = 0;
        ++stamp;
        for (int u = at; u != v;) {
          int e = dist_.next[u * dist_.n + v];
          u = env_.edge(e).to;
          for (int o : sight_[g][u])
            if (!seen[o] && mark[o] != stamp)
              gain += omega_(o), mark[o] = stamp;
        }
        double score = strategy == Strategy::kRatio ? gain / d : gain;
        if (gain > kTieTol && score > best_score + kTieTol)
          best_score = score, best = v;
      }
      if (best < 0) break;
      go(at, best, t, path_edges, seen, g);
    }
    int target = goal;
    if (w.open) {  // end at the nearest state where the robot can wait
      int best_wait = kUnreachable;
      for (int q = 0; q < env_.num_states(); ++q)
        if (env_.self_loop(q) >= 0 && dist_.at(at, q) < best_wait)
          best_wait = dist_.at(at, q), target = q;
    }
    if (target != at) go(at, target, t, path_edges, seen, g);
    if (path_edges.empty() || t > k1) return false;
    if (t < k1 && env_.self_loop(at) < 0) return false;  // cannot wait there
    // Write the walk into the steps, then wait at its end until k1.
    stay(rp, write_path(rp, env_, w.k0, path_edges), k1);
    return true;
  }

  /// A state where robot j's shipments in a window change the stock: `net`
  /// (by resource) is what the robot leaves there, negative where it takes.
  /// A stop that leaves anything must be done by `latest`: the last step the
  /// route arrived there, or later while the plan's stock there, less what
  /// the stop leaves, stays non-negative; one that takes anything not before
  /// `earliest`: the first step the route left it, or earlier while the
  /// stock there already holds what it takes.
  struct Stop {
    int q = -1;
    std::vector<double> net;
    int latest = 0;
    int earliest = 0;
  };

  /// A move of a walk that does stops: its stretch (the exact route's; 0 for
  /// the beam), edge, departure step and the stretch's stops done before it.
  struct Move {
    size_t part = 0;
    int edge = -1, t = 0;
    unsigned done = 0;
  };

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

  static size_t beam_key(const BeamNode& n) {
    size_t h = std::hash<int>()(n.at) * 31 + n.done;
    for (int o : n.gained) h = h * 1000003u ^ static_cast<size_t>(o);
    return h;
  }

  /// The least time from `at` through the stops not in `done` (in any
  /// order) and then `back(q)` from the last one q; kUnreachable when none.
  template <class Back>
  int time_through(const std::vector<Stop>& stops, unsigned done, int at,
                   Back back) const {
    std::vector<int> left;
    for (size_t s = 0; s < stops.size(); ++s)
      if (!(done >> s & 1u)) left.push_back(static_cast<int>(s));
    int best = kUnreachable;
    do {
      int t = 0, q = at;
      for (int s : left) {
        t += dist_.at(q, stops[s].q);
        q = stops[s].q;
        if (t >= kUnreachable) break;
      }
      const int rest = back(q);
      if (t < kUnreachable && rest < kUnreachable)
        best = std::min(best, t + rest);
    } while (std::next_permutation(left.begin(), left.end()));
    return best;
  }

  /// What the robot carries after the stops in `done`: minus their nets.
  std::vector<double> cargo(const std::vector<Stop>& stops,
                            unsigned done) const {
    std::vector<double> c(sc_.resources.size(), 0.0);
    for (size_t s = 0; s < stops.size(); ++s)
      if (done >> s & 1u)
        for (size_t h = 0; h < c.size(); ++h) c[h] -= stops[s].net[h];
    return c;
  }

  /// Route rp's shipments departing in [k0, k1) replaced by those of the
  /// walk's `moves` that carry a load (what the robot has after the stops
  /// done before each, cargo), none along a self-loop (a waiting robot's load
  /// lies in the state's stock); the shipments sorted by departure.
  void rewrite_shipments(RobotRoute& rp, int k0, int k1,
                         const std::vector<Stop>& stops,
                         const std::vector<Move>& moves) const {
    auto& sh = rp.shipments;
    sh.erase(std::remove_if(
                 sh.begin(), sh.end(),
                 [&](const Shipment& x) { return x.t >= k0 && x.t < k1; }),
             sh.end());
    for (const Move& m : moves) {
      std::vector<double> load = cargo(stops, m.done);
      bool any = false;
      for (double& a : load) {
        if (a < kFeasibilityTol) a = 0;
        any = any || a > 0;
      }
      if (any && env_.edge(m.edge).from != env_.edge(m.edge).to)
        sh.push_back(Shipment{m.t, m.edge, load});
    }
    std::stable_sort(
        sh.begin(), sh.end(),
        [](const Shipment& a, const Shipment& b) { return a.t < b.t; });
  }

  /// Whether robot class g can do stop s at step t after the stops `done`:
  /// it carries what it leaves, can take along what it takes, in time.
  bool can_do(const std::vector<Stop>& stops, unsigned done, size_t s, int t,
              int g) const {
    const Capacity& cap = sc_.classes[g].capacity;
    std::vector<double> c = cargo(stops, done | 1u << s);
    double sum = 0;
    bool leaves = false;
    for (size_t h = 0; h < c.size(); ++h) {
      if (c[h] < -kFeasibilityTol) return false;
      if (!cap.uniform && c[h] > cap.of(static_cast<int>(h)) + kFeasibilityTol)
        return false;
      sum += c[h];
      leaves = leaves || stops[s].net[h] > kFeasibilityTol;
    }
    if (cap.uniform && sum > cap.total + kFeasibilityTol) return false;
    return (!leaves || t <= stops[s].latest) && t >= stops[s].earliest;
  }

  /// The beam walk over window w of robot j: partial walks by arrival time
  /// (edges other than self-loops; only those that can still reach k1's
  /// state, or a state where the robot can wait, by k1), at each time the
  /// `width` of most gain (one per state, stops done and observed set)
  /// expanded; the complete walk (every stop done) of most gain written as
  /// in walk(). A stop is done on arrival at its state (or at k0's), when
  /// the robot can carry the load it then has; the robot's shipments
  /// departing in [k0, k1) are replaced by the walk's moves with a load.
  /// Observations count at steps before K only. False when no walk gains.
  bool beam_walk(Schedule& plan, size_t j, const Window& w,
                 const std::vector<Stop>& stops = {},
                 int width = kBeamWidth) const {
    RobotRoute& rp = plan.robots[j];
    const int g = sc_.robots[rp.robot].cls;
    const int home = state_at(rp, w.k0);
    const int goal = w.open ? -1 : state_at(rp, w.k1);
    const unsigned all = (1u << stops.size()) - 1u;
    // Time still needed from `at` with the stops `done`.
    auto need = [&](int at, unsigned done) {
      return time_through(stops, done, at, [&](int q) {
        return w.open ? wait_dist_[q] : dist_.at(q, goal);
      });
    };
    std::vector<char> seen = observed_without(plan, j, w.k0, w.k1);
    if (w.k0 < K_)
      for (int o : sight_[g][home]) seen[o] = 1;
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
              !can_do(stops, arena[n].done, s, arena[n].t, g))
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
          same = same || (arena[k].key == arena[id].key &&
                          arena[k].at == arena[id].at &&
                          arena[k].done == arena[id].done &&
                          arena[k].gained == arena[id].gained);
        if (!same) kept.push_back(id);
      }
      for (int id : kept) {
        const int at = arena[id].at, t = arena[id].t;
        const bool can_end =
            arena[id].done == all &&
            (w.open ? (t == w.k1 || env_.self_loop(at) >= 0)
                    : (at == goal && (t == w.k1 || env_.self_loop(at) >= 0)));
        if (can_end && id > 0 && arena[id].gain > best_gain + kTieTol)
          best = id, best_gain = arena[id].gain;
        for (int e : env_.out_edges(at)) {
          const Edge& edge = env_.edge(e);
          if (edge.to == edge.from) continue;
          const int t2 = t + edge.weight;
          const int back = stops.empty() ? (w.open ? wait_dist_[edge.to]
                                                   : dist_.at(edge.to, goal))
                                         : need(edge.to, arena[id].done);
          if (back >= kUnreachable || t2 + back > w.k1) continue;
          BeamNode child{edge.to, t2, arena[id].done,  arena[id].gain,
                         id,      e,  arena[id].gained};
          if (t2 < K_)
            for (int o : sight_[g][edge.to]) {
              auto it =
                  std::lower_bound(child.gained.begin(), child.gained.end(), o);
              if (seen[o] || (it != child.gained.end() && *it == o)) continue;
              child.gained.insert(it, o);
              child.gain += omega_(o);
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
        moves.push_back(Move{0, e, arena[id].t - env_.edge(e).weight,
                             arena[arena[id].parent].done});
      }
    std::reverse(path_edges.begin(), path_edges.end());
    std::reverse(moves.begin(), moves.end());
    stay(rp, write_path(rp, env_, w.k0, path_edges), w.k1);
    rewrite_shipments(rp, w.k0, w.k1, stops, moves);
    return true;
  }

  /// The steps robot j must keep, sorted: every step at which it stands in
  /// the region of a task claimed (with credit) at t, during the task's
  /// steps t … t + d.
  std::vector<int> anchors(const Schedule& plan, size_t j) const {
    const RobotRoute& rp = plan.robots[j];
    std::vector<int> out;
    for (const Claim& c : plan.claims) {
      if (c.credit <= kZeroTol || c.task < 0 ||
          c.task >= static_cast<int>(tasks_.size()) || !tasks_[c.task])
        continue;
      const Task& task = *tasks_[c.task];
      const std::vector<int> region = env_.states_with_label(task.label);
      for (int k = std::max(c.t, 0); k <= std::min(c.t + task.duration, K_);
           ++k)
        if (std::find(region.begin(), region.end(), state_at(rp, k)) !=
            region.end())
          out.push_back(k);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /// The stock of each resource the plan leaves at state q after each step
  /// k = 0..K (out[k][h]): the stock relied on, each arrival added at its
  /// step, each claim's credit times its request taken where q is in its
  /// region, each shipment taken whole at its departure.
  std::vector<std::vector<double>> leftovers_at(const Schedule& plan,
                                                int q) const {
    const size_t nh = sc_.resources.size();
    std::vector<std::vector<double>> out(K_ + 1, std::vector<double>(nh, 0));
    for (const RobotRoute& rp : plan.robots)
      for (const Shipment& sh : rp.shipments) {
        const Edge& e = env_.edge(sh.edge);
        for (size_t h = 0; h < nh && h < sh.amounts.size(); ++h) {
          if (e.from == q && sh.t >= 0 && sh.t <= K_)
            out[sh.t][h] -= sh.amounts[h];
          if (e.to == q && sh.t >= 0 && sh.t + e.weight <= K_)
            out[sh.t + e.weight][h] += sh.amounts[h];
        }
      }
    for (const Claim& c : plan.claims) {
      if (c.t < 0 || c.t > K_ || c.credit <= 0 || c.task < 0 ||
          c.task >= static_cast<int>(tasks_.size()) || !tasks_[c.task])
        continue;
      const Task& task = *tasks_[c.task];
      const std::vector<int> region = env_.states_with_label(task.label);
      if (std::find(region.begin(), region.end(), q) == region.end()) continue;
      for (const auto& [name, amount] : task.resources)
        for (size_t h = 0; h < nh; ++h)
          if (sc_.resources[h].name == name) out[c.t][h] -= c.credit * amount;
    }
    for (size_t h = 0; h < nh; ++h) {
      double level = stocks_(static_cast<Eigen::Index>(h), q);
      for (int k = 0; k <= K_; ++k) out[k][h] = level += out[k][h];
    }
    return out;
  }

  /// The stops of robot j's shipments departing in [k0, k1): by state, what
  /// they leave minus what they take, their times from the stock `plan`
  /// leaves there. nullopt when one arrives after k1 or there are more than
  /// kMaxStops.
  std::optional<std::vector<Stop>> stops_of(const Schedule& plan, size_t j,
                                            int k0, int k1) const {
    const RobotRoute& rp = plan.robots[j];
    const size_t nh = sc_.resources.size();
    std::vector<Stop> out;
    auto at = [&](int q) -> Stop& {
      for (Stop& s : out)
        if (s.q == q) return s;
      out.push_back(Stop{q, std::vector<double>(nh, 0.0), k0, k1});
      return out.back();
    };
    for (const Shipment& sh : rp.shipments) {
      if (sh.t < k0 || sh.t >= k1) continue;
      const Edge& e = env_.edge(sh.edge);
      const int arrival = sh.t + e.weight;
      if (arrival > k1) return std::nullopt;
      for (size_t h = 0; h < nh && h < sh.amounts.size(); ++h) {
        at(e.from).net[h] -= sh.amounts[h];
        at(e.to).net[h] += sh.amounts[h];
      }
      Stop& to = at(e.to);
      to.latest = std::max(to.latest, arrival);
      Stop& from = at(e.from);
      from.earliest = std::min(from.earliest, sh.t);
    }
    // A stop may leave later while what it leaves is not needed there (the
    // stock left after each step stays above it), and take earlier while
    // what it takes is already there.
    for (Stop& s : out) {
      const std::vector<std::vector<double>> left = leftovers_at(plan, s.q);
      auto spare = [&](int k, bool leaves) {
        for (size_t h = 0; h < nh; ++h) {
          const double a = leaves ? s.net[h] : -s.net[h];
          if (a > kFeasibilityTol && left[k][h] < a - feasibility_slack(a))
            return false;
        }
        return true;
      };
      while (s.latest < k1 && spare(s.latest, true)) ++s.latest;
      while (s.earliest > k0 && spare(s.earliest - 1, false)) --s.earliest;
    }
    out.erase(std::remove_if(out.begin(), out.end(),
                             [](const Stop& s) {
                               for (double a : s.net)
                                 if (std::abs(a) > kFeasibilityTol)
                                   return false;
                               return true;
                             }),
              out.end());
    if (out.size() > kMaxStops) return std::nullopt;
    return out;
  }

  /// The reroutes: for each robot and each stretch between consecutive
  /// anchors (and 0 and K), a beam walk (kRerouteWidth wide) that does the
  /// stretch's stops in any order and at any time the Stop allows; kept
  /// when J_exp does not fall, the route changed and `rule` accepts it.
  /// Moving a pickup or the order of two frees the rest of the stretch,
  /// which the window search, bound to the shipments' times, cannot.
  /// Whether anything changed.
  bool reroute(Schedule& plan, Acceptance& rule) const {
    bool changed = false;
    for (size_t j = 0; j < plan.robots.size(); ++j) {
      std::vector<int> cuts = anchors(plan, j);
      const bool kept_at_K = std::binary_search(cuts.begin(), cuts.end(), K_);
      cuts.insert(cuts.begin(), 0);
      cuts.push_back(K_);
      cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
      for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        const int k0 = cuts[i], k1 = cuts[i + 1];
        const RobotRoute& rp = plan.robots[j];
        if (k1 - k0 < 2 || state_at(rp, k0) < 0) continue;
        std::optional<std::vector<Stop>> st = stops_of(plan, j, k0, k1);
        if (!st) continue;
        for (bool open : {false, true}) {
          if (open ? (k1 != K_ || kept_at_K) : state_at(rp, k1) < 0) continue;
          if (out_of_work()) return changed;
          Schedule trial = plan;
          if (!beam_walk(trial, j, Window{k0, k1, open, 0}, *st, kRerouteWidth))
            continue;
          const double e = exploration_value(trial, sc_, sight_, omega_);
          // A walk that gains as much as the old one, elsewhere, is kept
          // too: it frees states for the other robots.
          if (e < rule.min_exploration() - kTieTol ||
              trial.robots[j].steps == plan.robots[j].steps ||
              !rule.accepts(trial))
            continue;
          plan = std::move(trial);
          rule.raise_exploration(std::max(e, rule.min_exploration()));
          changed = true;
          break;
        }
      }
    }
    return changed;
  }

  // ---- the exact route ------------------------------------------------------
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
    RouteSearch(const Explorer& ex, int g, std::vector<Stretch> parts,
                std::vector<char> seen, double floor,
                const std::set<size_t>& tabu, long max_nodes)
        : ex_(ex),
          g_(g),
          parts_(std::move(parts)),
          seen_(std::move(seen)),
          count_(ex.env_.num_states(), 0),
          best_(floor - kZeroTol),
          floor_(floor),
          tabu_(tabu),
          max_nodes_(max_nodes) {
      later_.assign(parts_.size(), std::vector<char>(ex_.env_.num_states(), 0));
      for (size_t i = parts_.size(); i-- > 1;) {
        later_[i - 1] = later_[i];
        for (int p = 0; p < ex_.env_.num_states(); ++p)
          later_[i - 1][p] = later_[i - 1][p] || parts_[i].reach[p];
      }
      for (int o = 0; o < ex_.env_.num_states(); ++o)
        if (!seen_[o] && ex_.omega_(o) > kTieTol) open_.push_back(o);
    }

    /// Runs the search from `start` at step 0; the best walk's moves, or
    /// nullopt when none beats the floor.
    std::optional<std::vector<Move>> run(int start) {
      if (ex_.K_ > 0) observe(start, +1);
      enter(0, start);
      if (!found_) return std::nullopt;
      return best_moves_;
    }

   private:
    const Explorer& ex_;
    int g_;
    std::vector<Stretch> parts_;
    std::vector<char> seen_;
    std::vector<int> count_;  ///< times the walk observes each state
    std::vector<std::vector<char>> later_;  ///< reach of the stretches after i
    std::vector<int> open_;  ///< states with Ω that no other robot observes
    double gain_ = 0, best_;
    double floor_;                  ///< the Ω the route observes now
    const std::set<size_t>& tabu_;  ///< walks not to return as good as it
    bool found_ = false;
    long nodes_ = 0, max_nodes_;
    bool stopped_ = false;
    std::vector<Move> moves_, best_moves_;

    void observe(int q, int sign) {
      for (int o : ex_.sight_[g_][q]) {
        if (seen_[o]) continue;
        if (sign > 0 && count_[o]++ == 0) gain_ += ex_.omega_(o);
        if (sign < 0 && --count_[o] == 0) gain_ -= ex_.omega_(o);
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

    /// Time still needed from `at` in stretch s with the stops `done`.
    int need(const Stretch& s, int at, unsigned done) const {
      return ex_.time_through(s.stops, done, at, [&](int q) {
        return s.goal < 0 ? 0 : ex_.dist_.at(q, s.goal);
      });
    }

    /// What the walk could still observe from `at` at step t of stretch i.
    double potential(int t, int at, size_t i) const {
      const Stretch& s = parts_[i];
      const int K = ex_.K_;
      std::vector<double> values;
      for (int o : open_) {
        if (count_[o] > 0) continue;
        bool can = false;
        for (int p : ex_.seers_[g_][o]) {
          if (later_[i][p]) can = true;
          const int d = ex_.dist_.at(at, p);
          if (!can && d < kUnreachable && t + d < K &&
              (s.goal < 0 || (ex_.dist_.at(p, s.goal) < kUnreachable &&
                              t + d + ex_.dist_.at(p, s.goal) <= s.k1)))
            can = true;
          if (can) break;
        }
        if (can) values.push_back(ex_.omega_(o));
      }
      const double cap =
          std::floor(ex_.fresh_per_step_[g_] * std::max(0, K - 1 - t) + 1e-9);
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
          (nodes_ % kRouteNodesPerUnit == 0 && ex_.out_of_work())) {
        stopped_ = true;
        return;
      }
      const Stretch& s = parts_[i];
      // A stop where the robot stands (at most one per state), done or not.
      for (size_t k = 0; k < s.stops.size(); ++k)
        if (!(done >> k & 1u) && s.stops[k].q == at &&
            ex_.can_do(s.stops, done, k, t, g_))
          step(t, at, i, done | 1u << k);
      const unsigned all = (1u << s.stops.size()) - 1u;
      if (t == s.k1) {
        if (done == all && (s.goal < 0 || at == s.goal)) finish(i, at);
        return;
      }
      if (gain_ + potential(t, at, i) <= best_ + kTieTol) return;
      // Edges that keep the stretch possible, most fresh Ω first.
      std::vector<std::pair<double, int>> next;
      for (int e : ex_.env_.out_edges(at)) {
        const Edge& ed = ex_.env_.edge(e);
        const int t2 = t + ed.weight;
        if (t2 > s.k1 || t2 + need(s, ed.to, done) > s.k1) continue;
        double fresh = 0;
        if (t2 < ex_.K_)
          for (int o : ex_.sight_[g_][ed.to])
            if (!seen_[o] && count_[o] == 0) fresh += ex_.omega_(o);
        // Waits after moves of no gain.
        next.emplace_back(ed.from == ed.to ? fresh - 1 : fresh, e);
      }
      std::stable_sort(next.begin(), next.end(), [](auto a, auto b) {
        return a.first > b.first + kTieTol;
      });
      for (auto [score, e] : next) {
        const Edge& ed = ex_.env_.edge(e);
        const int t2 = t + ed.weight;
        if (t2 < ex_.K_) observe(ed.to, +1);
        moves_.push_back(Move{i, e, t, done});
        step(t2, ed.to, i, done);
        moves_.pop_back();
        if (t2 < ex_.K_) observe(ed.to, -1);
        if (stopped_) return;
      }
    }
  };

  /// Each claim moved to the latest step at which `rule` still accepts the
  /// plan (the robots already stand in its region then, and the stock is
  /// still there): the steps before it become free for the route search.
  /// Whether a claim moved.
  bool slide_claims(Schedule& plan, const Acceptance& rule) const {
    bool moved = false;
    for (size_t c = 0; c < plan.claims.size(); ++c) {
      const Claim claim = plan.claims[c];
      if (claim.credit <= kZeroTol || claim.task < 0 ||
          claim.task >= static_cast<int>(tasks_.size()) || !tasks_[claim.task])
        continue;
      for (int t = K_ - tasks_[claim.task]->duration; t > claim.t; --t) {
        if (out_of_work()) return moved;
        plan.claims[c].t = t;
        if (rule.accepts(plan)) {
          moved = true;
          break;
        }
        plan.claims[c] = claim;
      }
    }
    return moved;
  }

  /// What the route search reads besides the window search's tables: who
  /// sees each state (seers_) and δ_g (fresh_per_step_).
  void prepare_routes() {
    if (!seers_.empty()) return;
    seers_.resize(sight_.size());
    fresh_per_step_.assign(sight_.size(), 0.0);
    for (size_t g = 0; g < sight_.size(); ++g) {
      seers_[g].resize(env_.num_states());
      for (int p = 0; p < env_.num_states(); ++p)
        for (int o : sight_[g][p]) seers_[g][o].push_back(p);
      std::vector<int> from, fresh;
      for (int e = 0; e < env_.num_edges(); ++e) {
        const Edge& ed = env_.edge(e);
        if (ed.from == ed.to) continue;
        from = sight_[g][ed.from];
        std::vector<int> to = sight_[g][ed.to];
        std::sort(from.begin(), from.end());
        std::sort(to.begin(), to.end());
        fresh.clear();
        std::set_difference(to.begin(), to.end(), from.begin(), from.end(),
                            std::back_inserter(fresh));
        fresh_per_step_[g] = std::max(
            fresh_per_step_[g], static_cast<double>(fresh.size()) / ed.weight);
      }
    }
  }

  /// The moves of route rp that depart in the searched stretches of
  /// `parts` (edge and step), as the search writes them.
  std::vector<Move> route_moves(const RobotRoute& rp,
                                const std::vector<Stretch>& parts) const {
    std::vector<Move> out;
    for (size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].kept) continue;
      for (int k = parts[i].k0; k < parts[i].k1; ++k) {
        const int q = state_at(rp, k);
        if (q < 0) continue;
        const Step& next = rp.steps[k + 1];
        int e = next.on_edge() ? next.edge : -1;
        if (e < 0)
          for (int x : env_.out_edges(q))
            if (env_.edge(x).to == next.state && env_.edge(x).weight == 1)
              e = x;
        out.push_back(Move{i, e, k, 0});
      }
    }
    return out;
  }

  /// A hash of a walk's moves (edge and step).
  static size_t walk_hash(const std::vector<Move>& moves) {
    size_t h = 1469598103934665603ull;
    for (const Move& m : moves)
      h = (h ^ (static_cast<size_t>(m.edge) * 1000003u + m.t)) *
          1099511628211ull;
    return h;
  }

  /// The exact route search for robot j (the others fixed): its route cut at
  /// its anchors (as reroute cuts it), each stretch with its stops searched
  /// (kept when stops_of cannot say them), at most kRouteNodes nodes; the
  /// best walk that observes more than the route does (its own Ω: what no
  /// other robot observes) written into `plan` with its shipments. False
  /// when none is found.
  bool exact_route(Schedule& plan, size_t j) const {
    RobotRoute& rp = plan.robots[j];
    const int g = sc_.robots[rp.robot].cls;
    std::vector<int> cuts = anchors(plan, j);
    const bool kept_at_K = std::binary_search(cuts.begin(), cuts.end(), K_);
    cuts.insert(cuts.begin(), 0);
    cuts.push_back(K_);
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    std::vector<Stretch> parts;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      Stretch s;
      s.k0 = cuts[i];
      s.k1 = cuts[i + 1];
      s.goal = state_at(rp, s.k1);
      std::optional<std::vector<Stop>> st = stops_of(plan, j, s.k0, s.k1);
      const bool open = s.k1 == K_ && !kept_at_K;
      s.kept = !st || state_at(rp, s.k0) < 0 || (s.goal < 0 && !open);
      s.reach.assign(env_.num_states(), 0);
      if (s.kept) {
        for (int k = s.k0 + 1; k <= s.k1 && k < K_; ++k)
          if (state_at(rp, k) >= 0) {
            s.kept_sees.push_back(state_at(rp, k));
            s.reach[state_at(rp, k)] = 1;
          }
        if (s.goal < 0) return false;  // ends on an edge: cannot follow
      } else {
        s.stops = std::move(*st);
        if (open) s.goal = -1;
        const int from = state_at(rp, s.k0);
        for (int p = 0; p < env_.num_states(); ++p) {
          const int d = dist_.at(from, p);
          if (d >= kUnreachable || s.k0 + d >= K_) continue;
          const int back = s.goal < 0 ? 0 : dist_.at(p, s.goal);
          s.reach[p] = back < kUnreachable && s.k0 + d + back <= s.k1;
        }
      }
      parts.push_back(std::move(s));
    }
    if (parts.empty()) return false;
    // The floor: the Ω the route observes alone now (a walk as good as it
    // is kept too: the sweeps move sideways).
    std::vector<char> seen = observed_without(plan, j, 0, K_ + 1);
    std::vector<char> own(env_.num_states(), 0);
    for (int k = 0; k < K_; ++k)
      if (state_at(rp, k) >= 0)
        for (int o : sight_[g][state_at(rp, k)]) own[o] = !seen[o];
    double floor = 0;
    for (int o = 0; o < env_.num_states(); ++o)
      if (own[o]) floor += omega_(o);
    std::set<size_t>& tabu = tabu_[j];
    tabu.insert(walk_hash(route_moves(rp, parts)));
    RouteSearch search(*this, g, parts, std::move(seen), floor, tabu,
                       kRouteNodes);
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
      if (write_path(rp, env_, s.k0, edges) != s.k1) return false;
      rewrite_shipments(rp, s.k0, s.k1, s.stops, mine);
    }
    return true;
  }

  /// Sweeps of the exact route search over the robots (at most
  /// kRouteSweeps, while one changes a route): a walk is kept when J_exp
  /// does not fall, the route changed and `rule` accepts it. Whether
  /// anything changed.
  bool exact_routes(Schedule& plan, Acceptance& rule) const {
    bool changed = false;
    for (int sweep = 0; sweep < kRouteSweeps; ++sweep) {
      if (rule.min_exploration() >= omega_.sum() - kZeroTol) break;
      bool moved = false;
      for (size_t j = 0; j < plan.robots.size(); ++j) {
        if (out_of_work()) return changed;
        Schedule trial = plan;
        if (!exact_route(trial, j)) continue;
        const double e = exploration_value(trial, sc_, sight_, omega_);
        if (e < rule.min_exploration() - kTieTol ||
            trial.robots[j].steps == plan.robots[j].steps ||
            !rule.accepts(trial))
          continue;
        plan = std::move(trial);
        rule.raise_exploration(std::max(e, rule.min_exploration()));
        moved = changed = true;
      }
      if (!moved) break;
    }
    return changed;
  }
  // ---- end the exact route --------------------------------------------------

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

  /// The passes of run_windows on `plan` under `rule`, robot `last` after
  /// the others in each pass.
  void local_search(Schedule& plan, Acceptance& rule, size_t last) const {
    for (int pass = 0; pass < kPasses; ++pass) {
      bool improved = false;
      for (size_t i = 0; i <= plan.robots.size(); ++i) {
        const size_t j = i == plan.robots.size() ? last : i;
        if (i < plan.robots.size() && i == last) continue;
        for (int n = 0; n < kChangesPerRobot && improve_robot(plan, j, rule);
             ++n)
          improved = true;
      }
      if (!improved || out_of_work()) break;
    }
  }

  /// Robot j's steps over window w replaced by a shortest path from its
  /// state at k0 to its state at k1 (open: it stays at k0's state), then a
  /// wait until k1. False when that cannot be written.
  bool straight(Schedule& plan, size_t j, const Window& w) const {
    RobotRoute& rp = plan.robots[j];
    const int home = state_at(rp, w.k0);
    const int goal = w.open ? home : state_at(rp, w.k1);
    std::vector<int> edges;
    for (int at = home; at != goal;) {
      const int e = dist_.next[at * dist_.n + goal];
      if (e < 0) return false;
      edges.push_back(e);
      at = env_.edge(e).to;
    }
    const int t = write_path(rp, env_, w.k0, edges);
    if (t > w.k1 || (t < w.k1 && env_.self_loop(goal) < 0)) return false;
    stay(rp, t, w.k1);
    return true;
  }

  /// The kicks, once the passes change nothing: for each robot j and each of
  /// its kKicks windows of most slack, its walk there is undone (straight),
  /// the others' routes searched again with j's last (a rule whose floors
  /// are the kicked plan's own), and the result kept when its J_exp is
  /// above the plan's and `rule` accepts it. Other robots can then take what
  /// j saw there, and j goes elsewhere.
  /// A kept kick can change robot j's route too (the local search moves
  /// every robot), so j's windows are made again from the new plan after it.
  void kick(Schedule& plan, Acceptance& rule) const {
    for (size_t j = 0; j < plan.robots.size(); ++j) {
      std::vector<Window> ws = windows(plan.robots[j]);
      int tried = 0;
      for (size_t i = 0; i < ws.size(); ++i) {
        const Window w = ws[i];
        if (out_of_work()) return;
        if (++tried > kKicks) break;
        Schedule trial = plan;
        if (!straight(trial, j, w)) continue;
        std::optional<Acceptance> r2 =
            Acceptance::no_worse_than(sc_, stocks_, omega_, trial);
        if (!r2 || r2->min_satisfaction() < rule.min_satisfaction() - kTieTol)
          continue;
        r2->use_sight(sight_);
        local_search(trial, *r2, j);
        const double e = exploration_value(trial, sc_, sight_, omega_);
        if (e > rule.min_exploration() + kTieTol && rule.accepts(trial)) {
          plan = std::move(trial);
          rule.raise_exploration(e);
          ws = windows(plan.robots[j]);
          i = static_cast<size_t>(-1);  // from the first window again
        }
      }
    }
  }

  static int state_at(const RobotRoute& rp, int k) { return rp.state_at(k); }

  /// Spends a unit of the search's budget (a move about to be tried, or
  /// kRouteNodesPerUnit nodes of the route search): true once it is spent.
  bool out_of_work() const { return work_ && !work_->spend(1); }

  const Scenario& sc_;
  const Environment& env_;
  const Eigen::MatrixXd& stocks_;
  const Eigen::VectorXd& omega_;
  const int K_;
  Distances dist_;
  std::vector<int> wait_dist_;
  SightTable sight_;
  /// seers_[g][o]: the states from which a class-g robot observes o.
  std::vector<std::vector<std::vector<int>>> seers_;
  /// δ_g: the most states a class-g robot newly observes per unit of travel.
  std::vector<double> fresh_per_step_;
  std::vector<const Task*> tasks_;  ///< the formula's tasks by id
  /// By robot: the walks the exact route sweeps have written or left.
  mutable std::vector<std::set<size_t>> tabu_;
  WorkBudget* work_ = nullptr;  ///< the running search's budget
};

}  // namespace

bool explorer_fits(const Scenario& scenario) {
  const double q = scenario.env.num_states();
  return kExplorerBytesPerPair * q * q <= memory_limit() / 4;
}

Schedule improve_exploration(const Scenario& scenario, const Schedule& plan,
                             const Eigen::MatrixXd& stocks,
                             const Eigen::VectorXd& omega) {
  if (!explorer_fits(scenario)) return plan;
  return Explorer(scenario, stocks, omega).run_stretches(plan);
}

Schedule explore_windows(const Scenario& scenario, const Schedule& plan,
                         const Eigen::MatrixXd& stocks,
                         const Eigen::VectorXd& omega, WorkBudget& work,
                         bool kicks) {
  if (!explorer_fits(scenario)) return plan;
  return Explorer(scenario, stocks, omega).run_windows(plan, work, kicks);
}

Schedule explore_routes(const Scenario& scenario, const Schedule& plan,
                        const Eigen::MatrixXd& stocks,
                        const Eigen::VectorXd& omega, WorkBudget& work) {
  if (!explorer_fits(scenario)) return plan;
  return Explorer(scenario, stocks, omega).run_routes(plan, work);
}

}  // namespace catlas
