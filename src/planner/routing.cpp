// Delivery routes for tasks with fixed start times: the constructive part of
// a candidate generator (docs/formulation.md section 13).
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include "catlas/tolerance.hpp"
#include "planner/candidates.hpp"
#include "planner/graph_start.hpp"

namespace catlas::detail {
namespace {

/// One region state of one task instance: where robots must be and stocks
/// must arrive.
struct Slot {
  int task = 0;
  int state = 0;
  int t = 0;          ///< start time: deliveries must arrive by t
  int until = 0;      ///< robots assigned for capabilities stay until t + d
  double weight = 1;  ///< priority of the task in this variant
  std::vector<std::pair<std::string, int>> capabilities;  ///< counts left
  std::vector<double> need;     ///< by resource: amount still wanted
  std::vector<double> request;  ///< by resource: rs(h), 0 if not requested
  std::vector<double> lent;     ///< by resource: what relays bring through
};

struct Route {
  std::vector<int> stops;  ///< states: start, pickups..., destination
  /// By stop: the step the robot must be there by (a courier's drop at
  /// another slot's state), kUnreachable for none.
  std::vector<int> due;
  int slot = -1;       ///< destination slot, -1 while unassigned
  bool stays = false;  ///< assigned for its capabilities
  std::vector<double> load;
  /// By stop: what the robot picks up there (empty vector: nothing).
  std::vector<std::vector<double>> picked;
  /// A relay: the robot waits at stops[hold] until hold_until (it lends its
  /// load to the slot there and takes the rest on); -1 for none.
  int hold = -1;
  int hold_until = 0;
  bool courier = false;  ///< carries for a slot other than its own
};

/// One pickup of a plan's delivery routes: robot `robot` takes stock at
/// `state` for the slot with index `slot`.
struct RoutePickup {
  int robot = -1, state = -1, slot = -1;
};

class RouteBuilder {
 public:
  RouteBuilder(const Scenario& sc, const Eigen::MatrixXd& stocks,
               std::vector<Slot> slots,
               std::optional<RoutePickup> courier = std::nullopt,
               bool loads = false)
      : sc_(sc),
        env_(sc.env),
        avail_(stocks),
        slots_(std::move(slots)),
        courier_(courier),
        loads_(loads) {
    for (const Robot& r : sc_.robots) {
      Route route;
      route.stops = {r.start};
      route.due = {kUnreachable};
      route.load.assign(sc_.num_resources(), 0.0);
      route.picked.resize(1);
      routes_.push_back(std::move(route));
    }
  }

  /// The routes' timelines; empty (no robots) when they do not fit the
  /// horizon or the courier's pickup cannot be made.
  Schedule build() {
    assign_capabilities();
    if (courier_ && !insert_courier()) return Schedule{};
    while (insert_best_pickup()) {
    }
    while (insert_best_relay()) {
    }
    return timelines();
  }

  /// The pickups made, in robot order (after build()).
  std::vector<RoutePickup> pickups() const {
    std::vector<RoutePickup> out;
    for (int j = 0; j < static_cast<int>(routes_.size()); ++j)
      for (size_t i = 0; i < routes_[j].stops.size(); ++i)
        if (!routes_[j].picked[i].empty())
          out.push_back({j, routes_[j].stops[i], routes_[j].slot});
    return out;
  }

 private:
  const ShortestPathTree& tree(int q) {
    auto it = trees_.find(q);
    if (it == trees_.end())
      it = trees_.emplace(q, shortest_path_tree(env_, {q})).first;
    return it->second;
  }
  /// Travel time a→b, or a large number when b cannot be reached.
  int dist(int a, int b) {
    int t = tree(a).time[b];
    return t < 0 ? kUnreachable : t;
  }
  int route_time(const std::vector<int>& stops) {
    int total = 0;
    for (size_t i = 1; i < stops.size(); ++i)
      total = std::min(kUnreachable, total + dist(stops[i - 1], stops[i]));
    return total;
  }
  /// Whether every stop with a due step is reached by it.
  bool on_time(const std::vector<int>& stops, const std::vector<int>& due) {
    int total = 0;
    for (size_t i = 1; i < stops.size(); ++i) {
      total = std::min(kUnreachable, total + dist(stops[i - 1], stops[i]));
      if (total > due[i]) return false;
    }
    return true;
  }
  /// Puts `state` (picking up `take`, empty for nothing) into route r at
  /// position `pos`, due by `due`.
  static void insert_stop(Route& r, int pos, int state, int due,
                          std::vector<double> take) {
    r.stops.insert(r.stops.begin() + pos, state);
    r.due.insert(r.due.begin() + pos, due);
    r.picked.insert(r.picked.begin() + pos, std::move(take));
  }

  /// Every capability count of every slot, scarcest first, gets the nearest
  /// free robot that has the capability and can be there by t.
  void assign_capabilities() {
    for (int s = 0; s < static_cast<int>(slots_.size()); ++s) {
      Slot& slot = slots_[s];
      if (env_.self_loop(slot.state) < 0 && slot.until > slot.t) continue;
      for (auto& [capability, count] : slot.capabilities) {
        while (count > 0) {
          int best = -1, best_time = kUnreachable;
          for (int j = 0; j < static_cast<int>(routes_.size()); ++j) {
            const RobotClass& g = sc_.classes[sc_.robots[j].cls];
            if (routes_[j].slot >= 0 || !g.has(capability)) continue;
            int t = dist(sc_.robots[j].start, slot.state);
            if (t <= slot.t && t < best_time) best = j, best_time = t;
          }
          if (best < 0) break;
          routes_[best].slot = s;
          routes_[best].stays = true;
          routes_[best].stops.push_back(slot.state);
          routes_[best].due.push_back(kUnreachable);
          routes_[best].picked.emplace_back();
          // The robot counts for every capability of its class here.
          for (auto& [c, n] : slot.capabilities)
            if (n > 0 && sc_.classes[sc_.robots[best].cls].has(c)) --n;
        }
      }
    }
  }

  /// Amounts robot j can take at `cell` for slot s, within its capacity.
  std::vector<double> takeable(int j, int cell, int s) const {
    const Capacity& cap = sc_.classes[sc_.robots[j].cls].capacity;
    const Route& r = routes_[j];
    std::vector<double> take(sc_.num_resources(), 0.0);
    double room = cap.total;
    for (double l : r.load) room -= l;
    for (int h = 0; h < sc_.num_resources(); ++h) {
      double left = cap.uniform ? room : cap.of(h) - r.load[h];
      double a = std::min({avail_(h, cell), slots_[s].need[h], left});
      if (!sc_.resources[h].divisible) a = std::floor(a + kZeroTol);
      if (a <= kZeroTol) continue;
      take[h] = a;
      if (cap.uniform) room -= a;
    }
    return take;
  }

  double value(int s, const std::vector<double>& take) const {
    double v = 0;
    for (int h = 0; h < sc_.num_resources(); ++h)
      if (take[h] > 0) v += take[h] / slots_[s].request[h];
    return v * slots_[s].weight;
  }

  /// The pickup (robot, cell, position, destination) with the most value
  /// per unit of added travel time that keeps the robot on time; applied.
  bool insert_best_pickup() {
    struct Choice {
      int robot = -1, cell = -1, pos = -1, slot = -1;
      double score = 0;
      std::vector<double> take;
    } best;
    for (int j = 0; j < static_cast<int>(routes_.size()); ++j) {
      const Route& r = routes_[j];
      std::vector<int> targets;
      if (r.slot >= 0) {
        targets = {r.slot};
      } else {
        targets.resize(slots_.size());
        std::iota(targets.begin(), targets.end(), 0);
      }
      for (int cell = 0; cell < env_.num_states(); ++cell) {
        // Nothing can be picked up where exchanges are not allowed.
        if (!sc_.exchanges_at(cell)) continue;
        bool any = false;
        for (int h = 0; h < sc_.num_resources(); ++h)
          any = any || avail_(h, cell) > kZeroTol;
        if (!any) continue;
        for (int s : targets) {
          std::vector<double> take = takeable(j, cell, s);
          double v = value(s, take);
          if (v <= kZeroTol) continue;
          std::vector<int> stops = r.stops, due = r.due;
          if (r.slot < 0) stops.push_back(slots_[s].state);
          if (r.slot < 0) due.push_back(kUnreachable);
          const int base = r.slot < 0 ? route_time(r.stops) : route_time(stops);
          // Insert before the destination (the last stop).
          for (int pos = 1; pos < static_cast<int>(stops.size()); ++pos) {
            std::vector<int> trial = stops, trial_due = due;
            trial.insert(trial.begin() + pos, cell);
            trial_due.insert(trial_due.begin() + pos, kUnreachable);
            int time = route_time(trial);
            if (time > slots_[s].t) continue;
            if (r.courier && !on_time(trial, trial_due)) continue;
            double score = v / (1.0 + time - base);
            if (score > best.score + kZeroTol)
              best = Choice{j, cell, pos, s, score, take};
          }
        }
      }
    }
    if (best.robot < 0) return false;
    Route& r = routes_[best.robot];
    if (r.slot < 0) bind(r, best.slot);
    insert_stop(r, best.pos, best.cell, kUnreachable, best.take);
    take_stock(r, best.cell, best.slot, best.take);
    return true;
  }

  /// Route r, without a slot, bound for slot s: s's state becomes its
  /// destination.
  void bind(Route& r, int s) {
    r.slot = s;
    r.stops.push_back(slots_[s].state);
    r.due.push_back(kUnreachable);
    r.picked.emplace_back();
  }

  /// Route r takes `take` of the stock at `cell` for slot s.
  void take_stock(Route& r, int cell, int s, const std::vector<double>& take) {
    for (int h = 0; h < sc_.num_resources(); ++h) {
      avail_(h, cell) -= take[h];
      slots_[s].need[h] -= take[h];
      r.load[h] += take[h];
    }
  }

  /// The courier's pickup (courier_: robot j takes stock at a state for slot
  /// s) made before the greedy's: what j can take there for s (false when
  /// nothing), at the positions of least travel time that keep j on time. A
  /// robot bound for another slot then goes on through s's state, due there
  /// by s's start, to its own slot; a robot without one gets s as its
  /// destination.
  bool insert_courier() {
    const RoutePickup c = *courier_;
    Route& r = routes_[c.robot];
    std::vector<double> take = takeable(c.robot, c.state, c.slot);
    if (value(c.slot, take) <= kZeroTol) return false;
    if (r.slot < 0) bind(r, c.slot);
    const bool own = r.slot == c.slot;
    const int n = static_cast<int>(r.stops.size());
    int best_time = kUnreachable, best_pos = -1, best_drop = -1;
    for (int pos = 1; pos < n; ++pos) {
      std::vector<int> stops = r.stops, due = r.due;
      stops.insert(stops.begin() + pos, c.state);
      due.insert(due.begin() + pos, kUnreachable);
      // The drop goes after the pickup, before the destination (now at n).
      for (int drop = pos + 1; drop <= (own ? pos + 1 : n); ++drop) {
        std::vector<int> trial = stops, trial_due = due;
        if (!own) {
          trial.insert(trial.begin() + drop, slots_[c.slot].state);
          trial_due.insert(trial_due.begin() + drop, slots_[c.slot].t);
        }
        const int time = route_time(trial);
        if (time > slots_[r.slot].t || !on_time(trial, trial_due)) continue;
        if (time < best_time)
          best_time = time, best_pos = pos, best_drop = drop;
      }
    }
    if (best_pos < 0) return false;
    insert_stop(r, best_pos, c.state, kUnreachable, take);
    if (!own) {
      insert_stop(r, best_drop, slots_[c.slot].state, slots_[c.slot].t, {});
      r.courier = true;
    }
    take_stock(r, c.state, c.slot, take);
    return true;
  }

  /// A slot borrows, up to rs(h) in all, the load of a robot bound for a
  /// slot with a later start: the robot goes through the slot's state right
  /// after some of its pickups, is there at the slot's start t (the load
  /// counts toward the slot's resource predicate; only the claim is
  /// consumed) and takes the rest on, still arriving by its own slot's
  /// start. The (slot, robot, position) that lends the most requested amount
  /// (per rs(h)) per unit of added travel time; applied. CBC, solving the
  /// resource flows on the routes, decides what is dropped and taken on.
  bool insert_best_relay() {
    struct Choice {
      int robot = -1, pos = -1, slot = -1;
      double score = 0;
      std::vector<double> lent;
    } best;
    const int R = sc_.num_resources();
    for (int s = 0; s < static_cast<int>(slots_.size()); ++s) {
      const Slot& slot = slots_[s];
      // A relay puts the load down at the slot's state: an exchange state.
      if (env_.self_loop(slot.state) < 0 || !sc_.exchanges_at(slot.state))
        continue;
      for (int j = 0; j < static_cast<int>(routes_.size()); ++j) {
        const Route& r = routes_[j];
        if (r.hold >= 0 || r.slot < 0 || r.slot == s || r.courier) continue;
        const Slot& dest = slots_[r.slot];
        if (dest.t <= slot.t || env_.self_loop(r.stops.back()) < 0) continue;
        const int base = route_time(r.stops);
        std::vector<double> carried(R, 0.0);
        for (int pos = 1; pos < static_cast<int>(r.stops.size()); ++pos) {
          for (int h = 0; h < R && !r.picked[pos - 1].empty(); ++h)
            carried[h] += r.picked[pos - 1][h];
          std::vector<int> head(r.stops.begin(), r.stops.begin() + pos);
          head.push_back(slot.state);
          std::vector<int> tail(r.stops.begin() + pos, r.stops.end());
          tail.insert(tail.begin(), slot.state);
          const int arrive = route_time(head), rest = route_time(tail);
          if (arrive > slot.t || slot.t + rest > dest.t) continue;
          std::vector<double> lent(R, 0.0);
          double v = 0;
          for (int h = 0; h < R; ++h) {
            if (slot.request[h] <= 0) continue;
            lent[h] = std::min(carried[h],
                               std::max(0.0, slot.request[h] - slot.lent[h]));
            v += lent[h] / slot.request[h];
          }
          if (v <= kZeroTol) continue;
          double score = v / (1.0 + std::max(0, arrive + rest - base));
          if (score > best.score + kZeroTol)
            best = Choice{j, pos, s, score, std::move(lent)};
        }
      }
    }
    if (best.robot < 0) return false;
    Route& r = routes_[best.robot];
    insert_stop(r, best.pos, slots_[best.slot].state, kUnreachable, {});
    r.hold = best.pos;
    r.hold_until = slots_[best.slot].t;
    for (int h = 0; h < R; ++h) slots_[best.slot].lent[h] += best.lent[h];
    return true;
  }

  /// Shortest paths between the stops; a relay waits at its hold stop until
  /// the hold time, and all other waiting is at the last state of the route
  /// that can wait (after the hold). Robots without a route wait at the
  /// start. Empty (no robots) when a route does not fit the horizon. With
  /// loads_, every move after a pickup carries what the robot picked up so
  /// far (the stops' amounts summed).
  Schedule timelines() {
    Schedule plan;
    const int K = sc_.horizon;
    plan.horizon = K;
    for (int j = 0; j < static_cast<int>(routes_.size()); ++j) {
      const Robot& robot = sc_.robots[j];
      const Route& route = routes_[j];
      std::vector<int> edges;
      // By edge: the load it carries (with loads_).
      std::vector<std::vector<double>> edge_load;
      std::vector<double> load(sc_.num_resources(), 0.0);
      int hold_edge = -1, hold_wait = 0, travel = 0;
      for (size_t i = 1; i < route.stops.size(); ++i) {
        auto p = tree(route.stops[i - 1]).path_to(env_, route.stops[i]);
        edges.insert(edges.end(), p.begin(), p.end());
        for (size_t h = 0; h < route.picked[i - 1].size(); ++h)
          load[h] += route.picked[i - 1][h];
        if (loads_) edge_load.insert(edge_load.end(), p.size(), load);
        for (int e : p) travel += env_.edge(e).weight;
        if (static_cast<int>(i) == route.hold) {
          hold_edge = static_cast<int>(edges.size());
          hold_wait = std::max(0, route.hold_until - travel);
        }
      }
      // Where to wait: after the latest edge whose target can wait.
      int wait_after = -1;
      for (int i = static_cast<int>(edges.size());
           i >= std::max(0, hold_edge) && wait_after < 0; --i) {
        int q = i == 0 ? robot.start : env_.edge(edges[i - 1]).to;
        if (env_.self_loop(q) >= 0) wait_after = i;
      }
      if (travel + hold_wait > K || wait_after < 0) return Schedule{};
      RobotRoute out = start_route(sc_, j);
      for (int i = 0; i <= static_cast<int>(edges.size()); ++i) {
        const int already = static_cast<int>(out.steps.size()) - 1;
        if (i == hold_edge) wait_until(out, already + hold_wait);
        if (i == wait_after)
          wait_until(out, static_cast<int>(out.steps.size()) - 1 + K - travel -
                              hold_wait);
        if (i == static_cast<int>(edges.size())) break;
        if (loads_ && env_.edge(edges[i]).from != env_.edge(edges[i]).to &&
            std::any_of(edge_load[i].begin(), edge_load[i].end(),
                        [](double a) { return a > kZeroTol; }))
          out.shipments.push_back(Shipment{
              static_cast<int>(out.steps.size()) - 1, edges[i], edge_load[i]});
        append_path(out, env_, {edges[i]});
      }
      plan.robots.push_back(std::move(out));
    }
    return plan;
  }

  const Scenario& sc_;
  const Environment& env_;
  Eigen::MatrixXd avail_;
  std::vector<Slot> slots_;
  std::vector<Route> routes_;
  std::map<int, ShortestPathTree> trees_;
  std::optional<RoutePickup> courier_;
  bool loads_ = false;
};

/// The slots of the tasks `chosen` at `starts` (and `spans`), task i with
/// priority weights[i], the first ones first.
std::vector<Slot> make_slots(const Scenario& sc,
                             const std::vector<const Task*>& chosen,
                             const std::map<int, int>& starts,
                             const std::map<int, int>& spans,
                             const std::vector<double>& weights) {
  std::vector<Slot> slots;
  for (size_t i = 0; i < chosen.size(); ++i) {
    const Task& task = *chosen[i];
    const int t = starts.at(task.id);
    const auto span_it = spans.find(task.id);
    const int span = span_it == spans.end() ? 0 : span_it->second;
    for (int q : sc.env.states_with_label(task.label)) {
      Slot slot;
      slot.task = task.id;
      slot.state = q;
      slot.t = t;
      slot.until = t + span + task.duration;
      slot.weight = weights[i];
      slot.capabilities = task.capabilities;
      slot.need.assign(sc.num_resources(), 0.0);
      slot.request.assign(sc.num_resources(), 0.0);
      slot.lent.assign(sc.num_resources(), 0.0);
      for (const auto& [name, amount] : task.resources) {
        int h = sc.find_resource(name);
        // Every instance of the span consumes rs(h) here.
        slot.need[h] = slot.request[h] = amount * (span + 1);
      }
      slots.push_back(std::move(slot));
    }
  }
  // The task the weights put first gets its robots and stocks first.
  std::stable_sort(
      slots.begin(), slots.end(),
      [](const Slot& a, const Slot& b) { return a.weight > b.weight; });
  return slots;
}

std::vector<const Task*> tasks_at(const Scenario& sc,
                                  const std::map<int, int>& starts) {
  std::vector<const Task*> chosen;
  for (const Task* task : tasks(sc.formula))
    if (starts.count(task->id)) chosen.push_back(task);
  return chosen;
}

}  // namespace

namespace {

/// delivery_routes, with the loads on the moves when `loads`.
std::vector<Schedule> routes_of(const Scenario& sc,
                                const Eigen::MatrixXd& stocks,
                                const std::map<int, int>& starts,
                                const std::map<int, int>& spans, bool loads) {
  const std::vector<const Task*> chosen = tasks_at(sc, starts);
  // Variants: every task equally important, then each task first in turn
  // (the greedy then serves it before the others).
  std::vector<std::vector<double>> weights(
      1, std::vector<double>(chosen.size(), 1.0));
  if (chosen.size() > 1)
    for (size_t first = 0; first < chosen.size(); ++first) {
      std::vector<double> w(chosen.size(), 1.0);
      w[first] = 100.0;
      weights.push_back(w);
    }
  std::vector<Schedule> out;
  for (const auto& w : weights) {
    Schedule plan =
        RouteBuilder(sc, stocks, make_slots(sc, chosen, starts, spans, w),
                     std::nullopt, loads)
            .build();
    if (!plan.robots.empty()) out.push_back(std::move(plan));
  }
  return out;
}

}  // namespace

std::vector<Schedule> delivery_routes(const Scenario& sc,
                                      const Eigen::MatrixXd& stocks,
                                      const std::map<int, int>& starts,
                                      const std::map<int, int>& spans) {
  return routes_of(sc, stocks, starts, spans, false);
}

std::vector<Schedule> loaded_delivery_routes(const Scenario& sc,
                                             const Eigen::MatrixXd& stocks,
                                             const std::map<int, int>& starts,
                                             const std::map<int, int>& spans) {
  return routes_of(sc, stocks, starts, spans, true);
}

std::vector<Schedule> courier_routes(const Scenario& sc,
                                     const Eigen::MatrixXd& stocks,
                                     const std::map<int, int>& starts,
                                     const std::map<int, int>& spans) {
  const std::vector<const Task*> chosen = tasks_at(sc, starts);
  const std::vector<Slot> slots = make_slots(
      sc, chosen, starts, spans, std::vector<double>(chosen.size(), 1.0));
  RouteBuilder greedy(sc, stocks, slots);
  greedy.build();
  std::vector<Schedule> out;
  for (const RoutePickup& p : greedy.pickups())
    for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
      if (j == p.robot) continue;
      Schedule plan =
          RouteBuilder(sc, stocks, slots, RoutePickup{j, p.state, p.slot})
              .build();
      if (!plan.robots.empty()) out.push_back(std::move(plan));
    }
  return out;
}

}  // namespace catlas::detail
