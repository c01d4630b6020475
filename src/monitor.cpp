// The independent monitor (formulation.md sections 3-6). It reads only the
// scenario, the environment and the formula AST, never the MILP encoder.
#include "catlas/monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <unordered_map>
#include <utility>

#include "catlas/io.hpp"

namespace catlas {

std::string Violation::to_string() const {
  std::string where = robot.empty() ? "" : "robot " + robot;
  if (t >= 0) {
    if (!where.empty()) where += ", ";
    where += "t=" + std::to_string(t);
  }
  return (where.empty() ? "" : where + ": ") + message + " [" + id + "]";
}

namespace {

constexpr double kTolerance = 1e-6;

// Absolute tolerance scaled by max(1, |x|) (helper-context: feasibility
// checks).
double slack(double x) { return kTolerance * std::max(1.0, std::abs(x)); }

std::string num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

void add(std::vector<Violation>& out, std::string id, std::string robot, int t,
         std::string message) {
  out.push_back(
      Violation{std::move(id), std::move(robot), t, std::move(message)});
}

// ---------------------------------------------------------------------------
// Trajectories

/// A move of a robot: at `from` at time t, at `to` at time t + weight.
struct Move {
  int t = 0;
  int from = -1;
  int to = -1;
  int weight = 1;
};

/// A checked timeline: the state of the robot at every step (-1 while on an
/// edge or where the entry is unusable) and its valid moves.
struct Trajectory {
  std::vector<int> at;
  std::vector<Move> moves;
};

/// A timeline entry resolved to indices.
struct Position {
  bool known = false;  ///< every id resolved
  bool on_edge = false;
  int state = -1;
  int from = -1;
  int to = -1;
  bool same_edge(const Position& o) const {
    return on_edge && o.on_edge && from == o.from && to == o.to;
  }
};

std::string edge_name(const Environment& env, int u, int v) {
  return "(" + env.state(u).id + ", " + env.state(v).id + ")";
}

Position resolve(const Environment& env, const PlanStep& step,
                 const std::string& robot, int k, std::vector<Violation>& out) {
  Position p;
  p.on_edge = step.on_edge();
  auto lookup = [&](const std::string& id) {
    int q = env.find_state(id);
    if (q < 0)
      add(out, "monitor.unknown_state", robot, k,
          "timeline entry names the unknown state \"" + id + "\"");
    return q;
  };
  if (p.on_edge) {
    p.from = lookup(step.from);
    p.to = lookup(step.to);
    p.known = p.from >= 0 && p.to >= 0;
  } else {
    p.state = lookup(step.state);
    p.known = p.state >= 0;
  }
  return p;
}

// Walks the timeline (helper-context "Timeline"): a robot at u at k taking
// (u, v) of weight w shows the edge at k+1..k+w-1 and is at v at k+w.
Trajectory read_timeline(const Environment& env, const Robot& robot,
                         const RobotPlan& rp, int horizon,
                         std::vector<Violation>& out) {
  const std::string& id = robot.id;
  const int len = std::min<int>(rp.timeline.size(), horizon + 1);
  if (static_cast<int>(rp.timeline.size()) != horizon + 1)
    add(out, "monitor.timeline_length", id, -1,
        "timeline has " + std::to_string(rp.timeline.size()) +
            " entries, expected K+1 = " + std::to_string(horizon + 1));
  std::vector<Position> pos;
  for (int k = 0; k < len; ++k)
    pos.push_back(resolve(env, rp.timeline[k], id, k, out));

  Trajectory traj;
  traj.at.assign(horizon + 1, -1);
  for (int k = 0; k < len; ++k)
    if (pos[k].known && !pos[k].on_edge) traj.at[k] = pos[k].state;

  if (len > 0 &&
      !(pos[0].known && !pos[0].on_edge && pos[0].state == robot.start))
    add(out, "monitor.timeline_start", id, 0,
        "timeline must start at the robot's start state " +
            env.state(robot.start).id);
  if (len == horizon + 1 && rp.timeline[len - 1].on_edge())
    add(out, "monitor.timeline_end", id, len - 1,
        "the last timeline entry must be a state, not an edge");

  int k = 0;
  while (k + 1 < len) {
    const Position& here = pos[k];
    const Position& next = pos[k + 1];
    if (!here.known || here.on_edge || !next.known) {
      ++k;  // unusable entry (already reported): resynchronise
      continue;
    }
    const int u = here.state;
    if (!next.on_edge) {
      const int v = next.state;
      const int e = env.find_edge(u, v);
      if (e < 0 && u == v) {
        add(out, "monitor.no_self_loop", id, k,
            "waits at " + env.state(u).id + " from t=" + std::to_string(k) +
                " but the state has no self-loop");
      } else if (e < 0) {
        add(out, "monitor.no_edge", id, k,
            "moves from " + env.state(u).id + " to " + env.state(v).id +
                " but there is no edge " + edge_name(env, u, v));
      } else if (env.edge(e).weight != 1) {
        add(out, "monitor.travel_time", id, k,
            "takes 1 step along " + edge_name(env, u, v) + " of weight " +
                std::to_string(env.edge(e).weight));
      } else {
        traj.moves.push_back(Move{k, u, v, 1});
      }
      ++k;
      continue;
    }
    if (next.from != u) {
      add(out, "monitor.edge_mismatch", id, k + 1,
          "is on edge " + edge_name(env, next.from, next.to) + " but was at " +
              env.state(u).id + " at t=" + std::to_string(k));
      ++k;
      continue;
    }
    const int v = next.to;
    const int e = env.find_edge(u, v);
    if (e < 0)
      add(out, "monitor.no_edge", id, k,
          "moves along the non-existent edge " + edge_name(env, u, v));
    int end = k + 1;
    while (end < len && pos[end].same_edge(next)) ++end;
    if (end >= len) break;  // ends on an edge: reported above
    const Position& arrival = pos[end];
    if (!arrival.known) {
      k = end;
      continue;
    }
    if (arrival.on_edge || arrival.state != v) {
      add(out, "monitor.edge_mismatch", id, end,
          "leaves edge " + edge_name(env, u, v) + " at t=" +
              std::to_string(end) + " without arriving at " + env.state(v).id);
    } else if (e >= 0 && end - k != env.edge(e).weight) {
      add(out, "monitor.travel_time", id, k,
          "takes " + std::to_string(end - k) + " steps along " +
              edge_name(env, u, v) + " of weight " +
              std::to_string(env.edge(e).weight));
    } else if (e >= 0) {
      traj.moves.push_back(Move{k, u, v, end - k});
    }
    k = end;
  }
  return traj;
}

// ---------------------------------------------------------------------------
// Carried resources

/// What one robot takes along one move.
struct Shipment {
  std::string robot;
  Move move;
  Eigen::VectorXd amounts;  ///< by resource index
};

std::vector<Shipment> read_carries(const Scenario& sc, const Robot& robot,
                                   const RobotPlan& rp, const Trajectory& traj,
                                   std::vector<Violation>& out) {
  const Environment& env = sc.env;
  const std::string& id = robot.id;
  std::vector<Shipment> shipments;
  // The move departing at each time, the shipment of each departure time.
  std::unordered_map<int, size_t> move_at, shipment_at;
  for (size_t i = 0; i < traj.moves.size(); ++i)
    move_at.emplace(traj.moves[i].t, i);
  for (const Carry& c : rp.carry) {
    const int u = env.find_state(c.from);
    const int v = env.find_state(c.to);
    if (u < 0 || v < 0) {
      add(out, "monitor.unknown_state", id, c.t,
          "carry names the unknown state \"" + (u < 0 ? c.from : c.to) + "\"");
      continue;
    }
    if (u == v) {
      add(out, "monitor.carry_self_loop", id, c.t,
          "carry along the self-loop at " + c.from +
              ": resources move only along edges between different states");
      continue;
    }
    auto at = move_at.find(c.t);  // a timeline departs at most once at t
    const Move* move = at == move_at.end() ? nullptr : &traj.moves[at->second];
    if (!move || move->from != u || move->to != v) {
      add(out, "monitor.carry_departure", id, c.t,
          "carries along " + edge_name(env, u, v) +
              " from t=" + std::to_string(c.t) +
              " but its timeline does not depart along that edge then");
      continue;
    }
    Eigen::VectorXd amounts = Eigen::VectorXd::Zero(sc.num_resources());
    for (const auto& [name, a] : c.amounts) {
      const int h = sc.find_resource(name);
      if (h < 0) {
        add(out, "monitor.unknown_resource", id, c.t,
            "carries the unknown resource \"" + name + "\"");
      } else if (!std::isfinite(a) || a < 0) {
        add(out, "monitor.carry_amount", id, c.t,
            "carries " + num(a) + " of " + name +
                ": amounts must be finite and non-negative");
      } else {
        if (!sc.resources[h].divisible &&
            std::abs(a - std::round(a)) > slack(a))
          add(out, "monitor.indivisible", id, c.t,
              "carries " + num(a) + " of the indivisible resource " + name +
                  ": amounts must be integers");
        amounts[h] += a;
      }
    }
    auto [same, fresh] = shipment_at.emplace(c.t, shipments.size());
    if (fresh)
      shipments.push_back(Shipment{id, *move, amounts});
    else
      shipments[same->second].amounts += amounts;
  }

  const Capacity& cap = sc.classes[robot.cls].capacity;
  for (const Shipment& s : shipments) {
    const std::string along =
        " along " + edge_name(env, s.move.from, s.move.to);
    if (cap.uniform) {
      const double total = s.amounts.sum();
      if (total > cap.total + slack(cap.total))
        add(out, "monitor.capacity", id, s.move.t,
            "carries " + num(total) + " in total" + along +
                ", above its capacity " + num(cap.total));
    } else {
      for (int h = 0; h < sc.num_resources(); ++h)
        if (s.amounts[h] > cap.of(h) + slack(cap.of(h)))
          add(out, "monitor.capacity", id, s.move.t,
              "carries " + num(s.amounts[h]) + " of " + sc.resources[h].name +
                  along + ", above its capacity " + num(cap.of(h)) +
                  " for that resource");
    }
  }
  return shipments;
}

// ---------------------------------------------------------------------------
// Tasks and predicates

/// A task resolved against the scenario.
struct TaskInfo {
  const Task* task = nullptr;
  std::vector<int> region;                    ///< L^{-1}(π)
  std::vector<std::pair<int, int>> caps;      ///< (capability index, cp)
  std::vector<std::pair<int, double>> needs;  ///< (resource index or -1, rs)
};

void collect_tasks(const Formula& f, std::vector<const Task*>& out) {
  if (!f) return;
  std::visit(
      Overloaded{[](const TrueFormula&) {},
                 [&](const Task& t) { out.push_back(&t); },
                 [&](const And& a) {
                   for (const auto& o : a.operands) collect_tasks(o, out);
                 },
                 [&](const Or& o) {
                   for (const auto& x : o.operands) collect_tasks(x, out);
                 },
                 [&](const Eventually& e) { collect_tasks(e.operand, out); },
                 [&](const Always& g) { collect_tasks(g.operand, out); },
                 [&](const Until& u) {
                   collect_tasks(u.left, out);
                   collect_tasks(u.right, out);
                 }},
      f->value);
}

/// Robots per capability, state and time, and the replayed stocks: the
/// signals the predicates read.
struct Signals {
  int horizon = 0;
  int num_states = 0;
  std::vector<std::vector<int>> counts;  ///< [capability][t * Q + q]
  std::vector<Eigen::MatrixXd> stocks;   ///< s[h, q, t], filled by the replay

  bool capability_holds(int c, int required, const std::vector<int>& region,
                        int t) const {
    if (required <= 0) return true;
    if (t > horizon) return false;
    for (int q : region)
      if (counts[c][t * num_states + q] < required) return false;
    return true;
  }
  bool resource_holds(int h, double required, const std::vector<int>& region,
                      int t) const {
    if (required <= 0) return true;
    if (h < 0) return false;
    const Eigen::MatrixXd& s = stocks.at(std::min(t, horizon));
    for (int q : region)
      if (s(h, q) < required - slack(required)) return false;
    return true;
  }
  /// Mean of the 1 + |rs| children of the task at t (formulation.md 6).
  double task_predicates(const TaskInfo& info, int t) const {
    double capability = 1;
    if (!info.caps.empty()) {
      const int d = info.task->duration;
      double sum = 0;
      for (int tau = t; tau <= t + d; ++tau)
        for (const auto& [c, required] : info.caps)
          sum += capability_holds(c, required, info.region, tau) ? 1 : 0;
      capability = sum / ((d + 1.0) * info.caps.size());
    }
    double total = capability;
    for (const auto& [h, required] : info.needs)
      total += resource_holds(h, required, info.region, t) ? 1 : 0;
    return total / (1.0 + info.needs.size());
  }
};

Signals occupancy(const Scenario& sc, const std::vector<Trajectory*>& trajs,
                  const std::map<std::string, int>& capability_index) {
  Signals sig;
  sig.horizon = sc.horizon;
  sig.num_states = sc.env.num_states();
  sig.counts.assign(capability_index.size(),
                    std::vector<int>((sc.horizon + 1) * sig.num_states, 0));
  for (size_t j = 0; j < sc.robots.size(); ++j) {
    if (!trajs[j]) continue;
    const RobotClass& cls = sc.classes[sc.robots[j].cls];
    for (const auto& [name, c] : capability_index) {
      if (!cls.has(name)) continue;
      for (int k = 0; k <= sc.horizon; ++k)
        if (trajs[j]->at[k] >= 0)
          ++sig.counts[c][k * sig.num_states + trajs[j]->at[k]];
    }
  }
  return sig;
}

// ---------------------------------------------------------------------------
// Stock replay (helper-context: order of events at a time step)

struct Replay {
  std::vector<double> claim_credit;              ///< by plan.claims index
  std::map<std::pair<int, int>, double> credit;  ///< (task id, t) -> counted
};

std::vector<std::vector<int>> claims_by_time(
    const Plan& plan, int horizon, const std::map<int, TaskInfo>& info,
    std::vector<Violation>& out) {
  std::vector<std::vector<int>> by_time(horizon + 1);
  std::map<std::pair<int, int>, int> seen;
  for (int i = 0; i < static_cast<int>(plan.claims.size()); ++i) {
    const Claim& c = plan.claims[i];
    const std::string what = "claim " + std::to_string(i) + " (task " +
                             std::to_string(c.task) +
                             ", t=" + std::to_string(c.t) + ")";
    if (!info.count(c.task)) {
      add(out, "monitor.claim_task", "", c.t,
          what +
              " names no task of the formula (tasks are numbered from 0 "
              "in text order, " +
              std::to_string(info.size()) + " tasks)");
    } else if (const long long end =  // wide: t may be INT_MAX
               static_cast<long long>(c.t) + info.at(c.task).task->duration;
               c.t < 0 || end > horizon) {
      add(out, "monitor.claim_time", "", c.t,
          what + ": the instance [t, t+d] = [" + std::to_string(c.t) + ", " +
              std::to_string(end) + "] must lie within [0, K] = [0, " +
              std::to_string(horizon) + "]");
    } else if (!std::isfinite(c.credit) || c.credit < -kTolerance ||
               c.credit > 1 + kTolerance) {
      add(out, "monitor.claim_credit", "", c.t,
          what + " has credit " + num(c.credit) +
              ", expected a value in [0, 1]");
    } else if (!seen.emplace(std::make_pair(c.task, c.t), i).second) {
      add(out, "monitor.claim_duplicate", "", c.t,
          what + " repeats claim " + std::to_string(seen.at({c.task, c.t})) +
              " for the same instance");
    } else {
      by_time[c.t].push_back(i);
    }
  }
  for (auto& list : by_time)
    std::stable_sort(list.begin(), list.end(), [&](int a, int b) {
      return plan.claims[a].task < plan.claims[b].task;
    });
  return by_time;
}

// Pays one claim from the remaining stock `s`; returns the credit counted.
double pay_claim(const Scenario& sc, const Claim& claim, const TaskInfo& info,
                 const Signals& sig, Eigen::MatrixXd& s,
                 std::vector<Violation>& out) {
  const std::string what = "task " + std::to_string(claim.task) + " claims " +
                           num(claim.credit) +
                           " at t=" + std::to_string(claim.t);
  const double predicates = sig.task_predicates(info, claim.t);
  const double credit = std::clamp(claim.credit, 0.0, 1.0);
  if (credit > predicates + kTolerance)
    add(out, "monitor.claim", "", claim.t,
        what + " but its predicates give only " + num(predicates));
  if (info.needs.empty()) return predicates;

  double payable = 1;
  std::string binding;
  for (const auto& [h, required] : info.needs) {
    if (required <= 0) continue;
    for (int q : info.region) {
      const double left = h < 0 ? 0 : std::max(0.0, s(h, q));
      const double fraction =
          left >= required - slack(required) ? 1 : left / required;
      if (fraction < payable) {
        payable = fraction;
        binding = (h < 0 ? std::string("?") : sc.resources[h].name) + " at " +
                  sc.env.state(q).id + ": " + num(left) + " left of " +
                  num(required) + " needed";
      }
    }
  }
  if (credit > payable + kTolerance)
    add(out, "monitor.claim", "", claim.t,
        what + " but the stock can pay only " + num(payable) + " (" + binding +
            ")");
  const double counted = std::min({credit, predicates, payable});
  for (const auto& [h, required] : info.needs)
    if (h >= 0 && counted * required > 0)
      for (int q : info.region)
        s(h, q) = std::max(0.0, s(h, q) - counted * required);
  return counted;
}

Replay replay(const Scenario& sc, const Plan& plan,
              const Eigen::MatrixXd& initial,
              const std::map<int, TaskInfo>& info,
              const std::vector<Shipment>& shipments, Signals& sig,
              std::vector<Violation>& out) {
  const int horizon = sc.horizon;
  Replay result;
  result.claim_credit.assign(plan.claims.size(), 0.0);
  const auto claims = claims_by_time(plan, horizon, info, out);
  std::vector<std::vector<const Shipment*>> departing(horizon + 1);
  for (const Shipment& s : shipments) departing[s.move.t].push_back(&s);

  const Eigen::MatrixXd zero =
      Eigen::MatrixXd::Zero(initial.rows(), initial.cols());
  std::vector<Eigen::MatrixXd> arriving(horizon + 1, zero);
  Eigen::MatrixXd s = initial;
  sig.stocks.assign(horizon + 1, zero);
  for (int k = 0; k <= horizon; ++k) {
    s += arriving[k];
    sig.stocks[k] = s;         // (1) the predicates read s[., ., k]
    for (int i : claims[k]) {  // (2) claims, in task-id order
      const Claim& c = plan.claims[i];
      const double counted = pay_claim(sc, c, info.at(c.task), sig, s, out);
      result.claim_credit[i] = counted;
      result.credit[{c.task, k}] = counted;
    }
    for (const Shipment* ship : departing[k]) {  // (3) pickups
      const int u = ship->move.from;
      for (int h = 0; h < sc.num_resources(); ++h) {
        const double want = ship->amounts[h];
        if (want <= 0) continue;
        const double left = std::max(0.0, s(h, u));
        if (want > left + slack(left))
          add(out, "monitor.overdraw", ship->robot, k,
              "picks up " + num(want) + " of " + sc.resources[h].name + " at " +
                  sc.env.state(u).id + " but only " + num(left) +
                  " is left there");
        const double taken = std::min(want, left);
        s(h, u) -= taken;
        arriving[k + ship->move.weight](h, ship->move.to) += taken;  // (4)
      }
    }
  }
  return result;
}

// ---------------------------------------------------------------------------
// Partial satisfaction (formulation.md section 6)

class Evaluator {
 public:
  Evaluator(const std::map<int, TaskInfo>& info, const Signals& sig,
            const Replay& rep)
      : info_(info), sig_(sig), rep_(rep) {}

  double value(const Formula& f, int t) {
    if (!f) return 1;
    std::vector<double>& memo = memo_[f.get()];
    if (t < static_cast<int>(memo.size()) && !std::isnan(memo[t]))
      return memo[t];
    const double v = std::visit(
        Overloaded{[](const TrueFormula&) { return 1.0; },
                   [&](const Task& task) { return task_value(task, t); },
                   [&](const And& a) {
                     if (a.operands.empty()) return 1.0;
                     double sum = 0;
                     for (const auto& o : a.operands) sum += value(o, t);
                     return sum / a.operands.size();
                   },
                   [&](const Or& o) {
                     double best = 0;
                     for (const auto& x : o.operands)
                       best = std::max(best, value(x, t));
                     return best;
                   },
                   [&](const Eventually& e) {
                     double best = 0;
                     for (int s = t + e.interval.a; s <= t + e.interval.b; ++s)
                       best = std::max(best, value(e.operand, s));
                     return best;
                   },
                   [&](const Always& g) {
                     double sum = 0;
                     for (int s = t + g.interval.a; s <= t + g.interval.b; ++s)
                       sum += value(g.operand, s);
                     return sum / (g.interval.b - g.interval.a + 1);
                   },
                   [&](const Until& u) { return until_value(u, t); }},
        f->value);
    std::vector<double>& slot = memo_[f.get()];
    if (t >= static_cast<int>(slot.size()))
      slot.resize(t + 1, std::numeric_limits<double>::quiet_NaN());
    slot[t] = v;
    return v;
  }

 private:
  double task_value(const Task& task, int t) const {
    const TaskInfo& info = info_.at(task.id);
    if (info.needs.empty()) return sig_.task_predicates(info, t);
    auto it = rep_.credit.find({task.id, t});
    return it == rep_.credit.end() ? 0.0 : it->second;
  }

  // max over t' in t+[a,b] of ½(z2(t') + mean_{t'' in [t, t')} z1(t'')),
  // an empty mean being 1.
  double until_value(const Until& u, int t) {
    double best = 0;
    double sum = 0;
    for (int s = t; s <= t + u.interval.b; ++s) {
      if (s >= t + u.interval.a) {
        const double mean = s == t ? 1.0 : sum / (s - t);
        best = std::max(best, 0.5 * (value(u.right, s) + mean));
      }
      if (s < t + u.interval.b) sum += value(u.left, s);
    }
    return best;
  }

  const std::map<int, TaskInfo>& info_;
  const Signals& sig_;
  const Replay& rep_;
  std::unordered_map<const FormulaNode*, std::vector<double>> memo_;
};

// ---------------------------------------------------------------------------

std::map<int, TaskInfo> resolve_tasks(
    const Scenario& sc, std::map<std::string, int>& capability_index) {
  std::vector<const Task*> list;
  collect_tasks(sc.formula, list);
  std::map<int, TaskInfo> info;
  for (const Task* task : list) {
    TaskInfo ti;
    ti.task = task;
    ti.region = sc.env.states_with_label(task->label);
    for (const auto& [name, count] : task->capabilities) {
      auto it = capability_index.emplace(name, capability_index.size()).first;
      ti.caps.emplace_back(it->second, count);
    }
    for (const auto& [name, amount] : task->resources)
      ti.needs.emplace_back(sc.find_resource(name), amount);
    info.emplace(task->id, std::move(ti));
  }
  return info;
}

void check_declared_stocks(const Scenario& sc, const Plan& plan,
                           std::vector<Violation>& out) {
  for (const auto& [name, by_state] : plan.stocks) {
    const int h = sc.find_resource(name);
    if (h < 0)
      add(out, "monitor.stocks", "", -1,
          "declared stocks name the unknown resource \"" + name + "\"");
    for (const auto& [state, a] : by_state) {
      const std::string what = "declared stock of " + name + " at " + state;
      if (sc.env.find_state(state) < 0)
        add(out, "monitor.stocks", "", -1, what + " names an unknown state");
      else if (!std::isfinite(a) || a < 0)
        add(out, "monitor.stocks", "", -1,
            what + " is " + num(a) + ", expected a non-negative amount");
      else if (h >= 0 && !sc.resources[h].divisible &&
               std::abs(a - std::round(a)) > slack(a))
        add(out, "monitor.stocks", "", -1,
            what + " is " + num(a) + ", expected an integer (indivisible)");
    }
  }
}

}  // namespace

MonitorReport monitor_plan(const Scenario& scenario, const Plan& plan,
                           const Eigen::MatrixXd& initial) {
  CATLAS_CHECK(initial.rows() == scenario.num_resources() &&
                   initial.cols() == scenario.env.num_states(),
               "initial stocks must be H x Q");
  const int horizon = scenario.horizon;
  MonitorReport report;
  std::vector<Violation>& out = report.violations;

  if (plan.horizon != horizon)
    add(out, "monitor.horizon", "", -1,
        "plan horizon " + std::to_string(plan.horizon) +
            " differs from the scenario's K = " + std::to_string(horizon));
  check_declared_stocks(scenario, plan, out);

  // Match plan robots to scenario robots by id.
  std::unordered_map<std::string, int> robot_index;
  for (int j = 0; j < static_cast<int>(scenario.robots.size()); ++j)
    robot_index.emplace(scenario.robots[j].id, j);
  std::vector<const RobotPlan*> assigned(scenario.robots.size(), nullptr);
  for (const RobotPlan& rp : plan.robots) {
    auto it = robot_index.find(rp.id);
    if (it == robot_index.end())
      add(out, "monitor.unknown_robot", rp.id, -1,
          "the plan names a robot the scenario does not have");
    else if (assigned[it->second])
      add(out, "monitor.duplicate_robot", rp.id, -1,
          "the plan lists this robot more than once");
    else
      assigned[it->second] = &rp;
  }

  std::vector<Trajectory> trajectories(scenario.robots.size());
  std::vector<Trajectory*> present(scenario.robots.size(), nullptr);
  std::vector<Shipment> shipments;
  for (size_t j = 0; j < scenario.robots.size(); ++j) {
    const Robot& robot = scenario.robots[j];
    const RobotPlan* rp = assigned[j];
    if (!rp) {
      add(out, "monitor.missing_robot", robot.id, -1,
          "the plan has no timeline for this robot");
      continue;
    }
    const std::string& cls = scenario.classes[robot.cls].name;
    if (rp->cls != cls)
      add(out, "monitor.robot_class", robot.id, -1,
          "plan gives class \"" + rp->cls + "\", the scenario " + cls);
    const std::string& start = scenario.env.state(robot.start).id;
    if (rp->start != start)
      add(out, "monitor.robot_start", robot.id, -1,
          "plan gives start \"" + rp->start + "\", the scenario " + start);
    trajectories[j] = read_timeline(scenario.env, robot, *rp, horizon, out);
    present[j] = &trajectories[j];
    for (Shipment& s : read_carries(scenario, robot, *rp, trajectories[j], out))
      shipments.push_back(std::move(s));
  }

  std::map<std::string, int> capability_index;
  const std::map<int, TaskInfo> info =
      resolve_tasks(scenario, capability_index);
  Signals sig = occupancy(scenario, present, capability_index);
  const Replay rep = replay(scenario, plan, initial, info, shipments, sig, out);

  Evaluator evaluator(info, sig, rep);
  report.satisfaction =
      std::clamp(evaluator.value(scenario.formula, 0), 0.0, 1.0);
  report.satisfied = report.satisfaction >= 1 - 1e-9;
  report.claim_credit = rep.claim_credit;
  report.stocks = std::move(sig.stocks);
  report.feasible = out.empty();
  return report;
}

Eigen::MatrixXd declared_stocks(const Scenario& scenario, const Plan& plan) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(scenario.num_resources(),
                                            scenario.env.num_states());
  std::vector<Diagnostic> problems;
  auto problem = [&](std::string path, std::string message) {
    SourceLocation where;
    where.file = plan.file;
    where.json_path = std::move(path);
    problems.push_back(
        Diagnostic{"plan.stocks", std::move(where), std::move(message), {}});
  };
  for (const auto& [name, by_state] : plan.stocks) {
    const int h = scenario.find_resource(name);
    const std::string path = "/stocks" + json_pointer_key(name);
    if (h < 0) {
      problem(path, "unknown resource \"" + name + "\"");
      continue;
    }
    for (const auto& [state, a] : by_state) {
      const int q = scenario.env.find_state(state);
      if (q < 0)
        problem(path + json_pointer_key(state),
                "unknown state \"" + state + "\"");
      else
        s(h, q) = a;
    }
  }
  if (!problems.empty()) throw InputError(problems);
  return s;
}

}  // namespace catlas
