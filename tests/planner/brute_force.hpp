// Tiny planner instances as JSON, and an exhaustive search over their plans
// that shares nothing with the encoder: it enumerates trajectories, whole
// carried amounts and claims, and lets the executor (against a truth equal to
// the stocks) and the monitor score them.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "catlas/execution.hpp"
#include "catlas/formula.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/stocks.hpp"

namespace catlas::testing {

// ---------------------------------------------------------------------------
// Scenarios: every part is JSON text.

// a - b - c, edges both ways, every state can wait, every weight 1. Labels:
// a "left", b "mid", c "right".
inline const char* const kLineStates =
    R"([{"id": "a", "labels": ["left"]}, {"id": "b", "labels": ["mid"]},
        {"id": "c", "labels": ["right"]}])";
inline const char* const kLineEdges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "b", "to": "b", "weight": 1},
    {"from": "c", "to": "c", "weight": 1}, {"from": "a", "to": "b", "weight": 1},
    {"from": "b", "to": "a", "weight": 1}, {"from": "b", "to": "c", "weight": 1},
    {"from": "c", "to": "b", "weight": 1}])";

struct Setup {
  std::string states = kLineStates;
  std::string edges = kLineEdges;
  std::string resources = "[]";
  std::string classes =
      R"([{"name": "A", "capabilities": ["x"], "capacity": 0}])";
  std::string robots = R"([{"class": "A", "start": "a"}])";
  std::string truth = "{}";
  std::string spec;
  /// The "exchange" object of the scenario, or "" for none.
  std::string exchange;

  Scenario build() const {
    return parse_scenario(
        R"({"name": "planner-test", "environment": {"states": )" + states +
            R"(, "edges": )" + edges + R"(}, "resources": )" + resources +
            R"(, "classes": )" + classes + R"(, "robots": )" + robots +
            R"(, "truth": )" + truth + R"(, "specification": ")" + spec +
            R"(")" + (exchange.empty() ? "" : R"(, "exchange": )" + exchange) +
            "}",
        "test.json");
  }
};

/// A round of the case study's scenario (or `scenario` in `dir_name`),
/// replayed from the stocks and uncertainty map saved in tests/data/dir_name
/// at α `alpha` and weight `exploration_weight`, one thread, gap 0.001.
inline PlanningResult replay_round(const std::string& dir_name,
                                   const std::string& scenario, double alpha,
                                   double time_limit_s,
                                   double exploration_weight = 0.001) {
  const std::string dir =
      std::string(CATLAS_SOURCE_DIR) + "/tests/data/" + dir_name + "/";
  const Scenario sc =
      load_scenario(scenario.empty() ? std::string(CATLAS_SOURCE_DIR) +
                                           "/examples/planetary.json"
                                     : dir + scenario);
  PlannerOptions o;
  o.encoder.alpha = alpha;
  o.encoder.exploration_weight = exploration_weight;
  o.solver.threads = 1;
  o.solver.time_limit_s = time_limit_s;
  o.solver.mip_gap = 0.001;
  PlanningResult r;
  REQUIRE_NOTHROW(r = plan_round(sc, load_stocks(sc, dir + "stocks.json"),
                                 load_omega(sc, dir + "omega.json"), o));
  return r;
}

/// The planner as the brute-force comparisons call it: J_sat alone (α = 0),
/// one thread, MIP gap 0, with or without the constructive start.
inline PlannerOptions exact_planner(bool start, double time_limit_s = 20) {
  PlannerOptions o;
  o.encoder.alpha = 0;
  o.solver.threads = 1;
  o.solver.time_limit_s = time_limit_s;
  o.solver.mip_gap = 0;
  o.heuristic_start = start;
  return o;
}

// ---------------------------------------------------------------------------
// Brute force. It shares nothing with the encoder: it enumerates plans and
// lets the executor (against a truth equal to the stocks) and the monitor
// score them.

struct Move {
  int t = 0;
  int from = 0;
  int to = 0;
};

struct Trajectory {
  std::vector<PlanStep> timeline;  ///< K+1 entries
  std::vector<Move> moves;         ///< departures on non-self-loop edges
  std::vector<int> at;             ///< state at k, or -1 on an edge
};

// Every timeline of a robot starting at `start` (any out-edge at a state,
// the edge's weight respected, at a state at K).
inline std::vector<Trajectory> trajectories(const Scenario& sc, int start) {
  const Environment& env = sc.env;
  const int K = sc.horizon;
  std::vector<Trajectory> out;
  Trajectory cur;
  cur.timeline.push_back(PlanStep::at(env.state(start).id));
  cur.at.push_back(start);
  std::function<void(int, int)> walk = [&](int q, int k) {
    if (k == K) {
      out.push_back(cur);
      return;
    }
    for (const Edge& ed : env.edges()) {
      if (ed.from != q || k + ed.weight > K) continue;
      const size_t size = cur.timeline.size(), moves = cur.moves.size();
      for (int s = 1; s < ed.weight; ++s) {
        cur.timeline.push_back(
            PlanStep::edge(env.state(ed.from).id, env.state(ed.to).id));
        cur.at.push_back(-1);
      }
      cur.timeline.push_back(PlanStep::at(env.state(ed.to).id));
      cur.at.push_back(ed.to);
      if (ed.from != ed.to) cur.moves.push_back(Move{k, ed.from, ed.to});
      walk(ed.to, k + ed.weight);
      cur.timeline.resize(size);
      cur.at.resize(size);
      cur.moves.resize(moves);
    }
  };
  walk(start, 0);
  return out;
}

// Start times at which the formula evaluates each task (docs/formulation.md
// section 6), by task id.
inline void instance_times(const Formula& f, int t,
                           std::map<int, std::set<int>>& out) {
  std::visit(
      [&](const auto& n) {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, Task>) {
          out[n.id].insert(t);
        } else if constexpr (std::is_same_v<T, And> || std::is_same_v<T, Or>) {
          for (const auto& op : n.operands) instance_times(op, t, out);
        } else if constexpr (std::is_same_v<T, Eventually> ||
                             std::is_same_v<T, Always>) {
          for (int s = t + n.interval.a; s <= t + n.interval.b; ++s)
            instance_times(n.operand, s, out);
        } else if constexpr (std::is_same_v<T, Until>) {
          for (int s = t; s < t + n.interval.b; ++s)
            instance_times(n.left, s, out);
          for (int s = t + n.interval.a; s <= t + n.interval.b; ++s)
            instance_times(n.right, s, out);
        }
      },
      f->value);
}

// Σ Ω(q) over the states within ρ_g hops of a state a class-g robot occupies
// at some k < K (docs/formulation.md section 7).
inline double observed_uncertainty(const Scenario& sc, const Plan& plan,
                                   const Eigen::VectorXd& omega) {
  std::vector<char> seen(sc.env.num_states(), 0);
  for (const RobotPlan& rp : plan.robots) {
    const int g = sc.find_class(rp.cls);
    for (int k = 0; k < sc.horizon; ++k) {
      if (rp.timeline[k].on_edge()) continue;
      const int q = sc.env.find_state(rp.timeline[k].state);
      for (int o : states_within_hops(sc.env, q, sc.classes[g].sensor.radius))
        seen[o] = 1;
    }
  }
  double total = 0;
  for (int q = 0; q < sc.env.num_states(); ++q)
    if (seen[q]) total += omega(q);
  return total;
}

struct Best {
  double value = -1;        ///< J_sat + w·α·J_exp of `plan`
  double satisfaction = 0;  ///< J_sat of `plan` on the truth
  double carried = 0;       ///< total amount the plan carries
  Plan plan;                ///< the executed plan
  long long plans = 0;      ///< plans scored
  bool complete = true;     ///< every plan was scored
};

// Every joint trajectory; for robots that can carry, every whole amount
// 0..min(capacity, what can lie there) at each departure on a moving edge
// (more is the same plan: the executor takes what lies there); for every
// instance of a resource-requesting task, no claim or a claim of 1 (the
// executor pays min(claim, predicates, payable), so 1 pays what it can).
// The instances below have whole stocks, demands and capacities and are
// chosen so that neither fractional amounts nor fractional claims do better
// (a MILP finding more would show up as a failure). `weight` is w·α;
// `omega` is Ω.
/// How far the search goes.
struct BruteForceOptions {
  /// Claims of a task whose requests are whole numbers take every credit
  /// k/L, L the least common multiple of its requests (at most 6), instead
  /// of 0 and 1 only: what tasks sharing a stock need, and all an
  /// indivisible request allows.
  bool claim_grid = false;
  /// A search of more plans than this scores none (Best::complete is then
  /// false); the plans are counted before any is scored.
  long long max_plans = 1000000;
  /// Score the first max_plans plans of a larger search instead (an
  /// enumeration of plans for `accept` to look at).
  bool first_plans = false;
  /// Only plans this accepts compete (all when empty), e.g. those whose
  /// success probability is high enough (tests/loop/test_travel_risk.cpp).
  std::function<bool(const Plan&)> accept;
};

class BruteForce {
 public:
  BruteForce(const Scenario& sc, double weight, const Eigen::VectorXd& omega,
             BruteForceOptions options = {})
      : sc_(sc), weight_(weight), omega_(omega), search_(options) {
    for (const Robot& r : sc.robots)
      options_.push_back(trajectories(sc, r.start));
    std::map<int, std::set<int>> times;
    instance_times(sc.formula, 0, times);
    for (const Task* task : tasks(sc.formula)) {
      if (task->resources.empty()) continue;
      int grid = 1;
      if (search_.claim_grid) {
        for (const auto& [name, amount] : task->resources) {
          const int whole = static_cast<int>(std::lround(amount));
          if (whole > 0 && std::abs(amount - whole) < 1e-9)
            grid = std::lcm(grid, whole);
        }
        if (grid > 6) grid = 1;
      }
      for (int t : times[task->id]) {
        instances_.emplace_back(task->id, t);
        grid_.push_back(grid);
      }
    }
    total_.assign(sc.num_resources(), 0);
    for (int h = 0; h < sc.num_resources(); ++h)
      total_[h] = static_cast<int>(sc.truth.row(h).sum() + 1e-9);
  }

  Best run() {
    plan_.horizon = sc_.horizon;
    plan_.robots.resize(sc_.robots.size());
    // First count the plans (cheap: nothing is executed), so that a search
    // too large for max_plans is given up before any plan is scored.
    if (!search_.first_plans) {
      counting_ = true;
      choose_trajectory(0);
      counting_ = false;
      if (!best_.complete) return best_;
      best_.plans = 0;
    }
    choose_trajectory(0);
    return best_;
  }

 private:
  struct Departure {
    int robot;
    Move move;
  };

  void choose_trajectory(size_t j) {
    if (j == sc_.robots.size()) {
      departures_.clear();
      for (size_t i = 0; i < sc_.robots.size(); ++i) {
        const RobotClass& cls = sc_.classes[sc_.robots[i].cls];
        bool carries = false;
        for (int h = 0; h < sc_.num_resources(); ++h)
          carries = carries || (cls.capacity.of(h) >= 1 && total_[h] > 0);
        if (carries)
          for (const Move& m : chosen_[i]->moves)
            departures_.push_back({static_cast<int>(i), m});
      }
      std::stable_sort(departures_.begin(), departures_.end(),
                       [](const Departure& a, const Departure& b) {
                         return a.move.t < b.move.t;
                       });
      amounts_.assign(departures_.size(),
                      std::vector<int>(sc_.num_resources(), 0));
      choose_carry(0);
      return;
    }
    const Robot& r = sc_.robots[j];
    chosen_.resize(sc_.robots.size());
    for (const Trajectory& tr : options_[j]) {
      chosen_[j] = &tr;
      RobotPlan& rp = plan_.robots[j];
      rp.id = r.id;
      rp.cls = sc_.classes[r.cls].name;
      rp.start = sc_.env.state(r.start).id;
      rp.timeline = tr.timeline;
      choose_trajectory(j + 1);
    }
  }

  // What can lie at departure d's state (no claim paid): the truth, plus
  // what the earlier departures brought, minus what they took.
  int available(size_t d, int h) const {
    const Departure& dep = departures_[d];
    // At a state that is not an exchange state a robot leaves with exactly
    // what it brought there at that step (docs/formulation.md section 4).
    if (!sc_.exchanges_at(dep.move.from)) return brought(d, h);
    double s = sc_.truth(h, dep.move.from);
    for (size_t i = 0; i < d; ++i) {
      const Move& m = departures_[i].move;
      if (m.from == dep.move.from) s -= amounts_[i][h];
      int w = sc_.env.edge(sc_.env.find_edge(m.from, m.to)).weight;
      if (m.to == dep.move.from && m.t + w <= dep.move.t) s += amounts_[i][h];
    }
    return static_cast<int>(std::max(0.0, s) + 1e-9);
  }

  // What departure d's robot brought to its state at its time.
  int brought(size_t d, int h) const {
    const Departure& dep = departures_[d];
    for (size_t i = 0; i < d; ++i) {
      const Move& m = departures_[i].move;
      int w = sc_.env.edge(sc_.env.find_edge(m.from, m.to)).weight;
      if (departures_[i].robot == dep.robot && m.to == dep.move.from &&
          m.t + w == dep.move.t)
        return amounts_[i][h];
    }
    return 0;
  }

  // Every load that reaches a state that is not an exchange state before K
  // goes on along a move of its robot at once.
  bool loads_pass_through() const {
    for (size_t i = 0; i < departures_.size(); ++i) {
      const Move& m = departures_[i].move;
      const int w = sc_.env.edge(sc_.env.find_edge(m.from, m.to)).weight;
      if (sc_.exchanges_at(m.to) || m.t + w >= sc_.horizon) continue;
      bool loaded = false;
      for (int a : amounts_[i]) loaded = loaded || a > 0;
      if (!loaded) continue;
      bool goes_on = false;
      for (const Departure& next : departures_)
        goes_on = goes_on || (next.robot == departures_[i].robot &&
                              next.move.from == m.to && next.move.t == m.t + w);
      if (!goes_on) return false;
    }
    return true;
  }

  void choose_carry(size_t d) {
    if (d == departures_.size()) {
      if (!loads_pass_through()) return;
      if (counting_) {
        choose_claims(0, 0);
        return;
      }
      for (auto& rp : plan_.robots) rp.carry.clear();
      double carried = 0;
      for (size_t i = 0; i < departures_.size(); ++i) {
        Carry c{departures_[i].move.t,
                sc_.env.state(departures_[i].move.from).id,
                sc_.env.state(departures_[i].move.to).id,
                {}};
        for (int h = 0; h < sc_.num_resources(); ++h)
          if (amounts_[i][h] > 0) {
            c.amounts[sc_.resources[h].name] = amounts_[i][h];
            carried += amounts_[i][h];
          }
        if (!c.amounts.empty())
          plan_.robots[departures_[i].robot].carry.push_back(c);
      }
      plan_.claims.clear();
      choose_claims(0, carried);
      return;
    }
    const Capacity& cap =
        sc_.classes[sc_.robots[departures_[d].robot].cls].capacity;
    std::function<void(int, int)> resource = [&](int h, int budget) {
      if (h == sc_.num_resources()) {
        choose_carry(d + 1);
        return;
      }
      int most =
          std::min(available(d, h),
                   static_cast<int>((cap.uniform ? budget : cap.of(h)) + 1e-9));
      const int least = sc_.exchanges_at(departures_[d].move.from) ? 0 : most;
      for (int a = least; a <= most; ++a) {
        amounts_[d][h] = a;
        resource(h + 1, budget - a);
      }
      amounts_[d][h] = 0;
    };
    resource(0, static_cast<int>(cap.total + 1e-9));
  }

  void choose_claims(size_t i, double carried) {
    if (best_.plans >= search_.max_plans) {
      best_.complete = false;
      return;
    }
    if (i == instances_.size()) {
      if (counting_)
        ++best_.plans;
      else
        score(carried);
      return;
    }
    choose_claims(i + 1, carried);
    for (int k = 1; k <= grid_[i]; ++k) {
      plan_.claims.push_back(Claim{instances_[i].first, instances_[i].second,
                                   static_cast<double>(k) / grid_[i]});
      choose_claims(i + 1, carried);
      plan_.claims.pop_back();
    }
  }

  void score(double carried) {
    ++best_.plans;
    if (search_.accept && !search_.accept(plan_)) return;
    Execution ex = execute_plan(sc_, plan_);
    REQUIRE(ex.report.feasible);
    const double sat = ex.report.satisfaction;
    const double value =
        sat + (weight_ > 0 ? weight_ * observed_uncertainty(sc_, plan_, omega_)
                           : 0.0);
    if (value > best_.value + 1e-9 ||
        (value > best_.value - 1e-9 && carried < best_.carried - 1e-9)) {
      best_.value = value;
      best_.satisfaction = sat;
      best_.carried = carried;
      best_.plan = ex.executed;
    }
  }

  const Scenario& sc_;
  const double weight_;
  const Eigen::VectorXd omega_;
  std::vector<std::vector<Trajectory>> options_;
  const BruteForceOptions search_;
  std::vector<std::pair<int, int>> instances_;  ///< (task, t)
  std::vector<int> grid_;  ///< per instance: credits k / grid
  std::vector<int> total_;
  std::vector<const Trajectory*> chosen_;
  std::vector<Departure> departures_;
  std::vector<std::vector<int>> amounts_;  ///< per departure, per resource
  Plan plan_;
  Best best_;
  bool counting_ = false;  ///< the first pass: plans counted, not scored
};

inline Best brute_force(const Scenario& sc, double weight = 0,
                        Eigen::VectorXd omega = Eigen::VectorXd(),
                        BruteForceOptions options = {}) {
  if (omega.size() == 0) omega = uniform_omega(sc);
  return BruteForce(sc, weight, omega, options).run();
}

}  // namespace catlas::testing
