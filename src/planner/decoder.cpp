#include "planner/decoder.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "catlas/tolerance.hpp"

namespace catlas::detail {
namespace {

/// Snaps solver noise: values within 1e-9 of an integer become that integer.
double clean(double v) {
  double r = std::round(v);
  return std::abs(v - r) < kZeroTol ? r : v;
}

// ---- exchange states ---------------------------------------------
// At a state q that is not an exchange state, the robots there at k leave
// with what they brought (docs/formulation.md section 12): robots are
// matched to the departing robot flows so that, edge by edge, the loads they
// bring add up to the resource flows. Moving edges with a flow come first;
// each slot takes a loaded robot whose load still fits what the edge's flow
// has left, else an empty one; the other edges take empty robots first.
// This is for the classes of one robot (the class-level pass rows are their
// rule); the moves of a class with carrier slots are decoded by
// slot_departures, and the monitor stays the referee (plan_round).
template <class Depart, class Ship>
void pass_through(const Scenario& sc, const Encoding& enc,
                  const std::vector<double>& values, int q, int k,
                  std::vector<int>& robots,
                  const std::map<int, std::vector<double>>& brought,
                  const std::map<std::pair<int, int>,
                                 std::vector<const ResourceFlow*>>& flows,
                  Depart depart, Ship ship) {
  const Environment& env = sc.env;
  const int H = sc.num_resources();
  auto load_of = [&](int j) -> const std::vector<double>* {
    auto it = brought.find(j);
    if (it == brought.end()) return nullptr;
    for (double a : it->second)
      if (a > kSolverTol) return &it->second;
    return nullptr;
  };
  std::vector<int> order;  // moving edges with a flow, then the others
  for (int e : env.out_edges(q))
    if (flows.count({e, k})) order.push_back(e);
  for (int e : env.out_edges(q))
    if (!flows.count({e, k})) order.push_back(e);
  for (int e : order) {
    const bool moving = env.edge(e).from != env.edge(e).to;
    for (int g = 0; g < sc.num_classes(); ++g) {
      int var = enc.robot_flow(e, g, k);
      if (var == kNoColumn || enc.first_load_slot(e, k, g) >= 0) continue;
      std::vector<double> left(H, 0.0);  // the class's flows on e at k
      if (auto it = flows.find({e, k}); it != flows.end())
        for (const ResourceFlow* f : it->second)
          if (f->cls == g) left[f->resource] += values[f->var];
      long m = std::lround(values.at(var));
      auto fits = [&](const std::vector<double>* load) {
        if (!load || !moving) return false;
        for (int h = 0; h < H; ++h)
          if ((*load)[h] > left[h] + feasibility_slack(left[h])) return false;
        return true;
      };
      // Pass 0: loaded robots that fit; 1: empty robots; 2: any.
      for (int pass = 0; pass < 3 && m > 0; ++pass)
        for (size_t i = 0; i < robots.size() && m > 0; ++i) {
          int j = robots[i];
          if (j < 0 || sc.robots[j].cls != g) continue;
          const std::vector<double>* load = load_of(j);
          if ((pass == 0 && !fits(load)) || (pass == 1 && load)) continue;
          robots[i] = -1;
          --m;
          depart(j, q, e, k);
          if (load && moving) {
            for (int h = 0; h < H; ++h) left[h] -= (*load)[h];
            ship(j, e, k, *load);
          }
        }
      if (m != 0)
        throw InternalError("decode: flow of class " + sc.classes[g].name +
                            " leaving " + env.state(q).id + " at k=" +
                            std::to_string(k) + " exceeds the robots there");
    }
  }
}

/// The moves with carrier slots (Encoding::load_slots) leaving q at k: each
/// occupied slot takes one robot of its class and ships the slot's loads.
/// At a state that is not an exchange state the robot that came in as slot
/// s leaves as slot s (the model gives it the same load), and the other
/// occupied slots take robots without a load; then the rest of each move's
/// robot flow takes robots of the class, those without a load first. What
/// a robot leaves with as slot s is recorded in `slot_next` (robot -> s at
/// its arrival).
template <class Depart, class Ship>
void slot_departures(const Scenario& sc, const Encoding& enc,
                     const std::vector<double>& values, int q, int k,
                     std::vector<int>& robots,
                     const std::map<int, std::vector<double>>& brought,
                     const std::map<int, int>& slot_now,
                     std::vector<std::map<int, int>>& slot_next, Depart depart,
                     Ship ship) {
  const Environment& env = sc.env;
  const int H = sc.num_resources();
  const bool closed = !sc.exchanges_at(q);
  auto loaded = [&](int j) {
    auto it = brought.find(j);
    if (it == brought.end()) return false;
    for (double a : it->second)
      if (a > kSolverTol) return true;
    return false;
  };
  // (e, g, first slot) of the moves with slots, and the slots' robots.
  std::vector<std::tuple<int, int, int>> moves;
  for (int e : env.out_edges(q))
    for (int g = 0; g < sc.num_classes(); ++g)
      if (const int first = enc.first_load_slot(e, k, g); first >= 0)
        moves.emplace_back(e, g, first);
  if (moves.empty()) return;
  std::map<int, int> robot_of;  // slot index -> robot
  auto take = [&](size_t i) {
    const int j = robots[i];
    robots[i] = -1;
    return j;
  };
  auto slot_count = [&](int g) {
    return static_cast<int>(
        std::count_if(sc.robots.begin(), sc.robots.end(),
                      [g](const Robot& r) { return r.cls == g; }));
  };
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [e, g, first] : moves) {
      const int n = slot_count(g);
      for (int s = 0; s < n; ++s) {
        const LoadSlot& ls = enc.load_slots()[first + s];
        if (values.at(ls.occupied) < 0.5 || robot_of.count(first + s)) continue;
        // Pass 0: the robot that came in as this slot (closed q only);
        // pass 1: a robot of the class, one without a load first.
        for (int empty_first = 1;
             empty_first >= 0 && !robot_of.count(first + s); --empty_first)
          for (size_t i = 0; i < robots.size(); ++i) {
            const int j = robots[i];
            if (j < 0 || sc.robots[j].cls != g) continue;
            auto it = slot_now.find(j);
            const bool came_as_s = it != slot_now.end() && it->second == s;
            if (pass == 0 ? !(closed && came_as_s)
                          : (closed && empty_first && loaded(j)))
              continue;
            robot_of[first + s] = take(i);
            break;
          }
      }
    }
  for (const auto& [e, g, first] : moves) {
    const int n = slot_count(g);
    long m = std::lround(values.at(enc.robot_flow(e, g, k)));
    for (int s = 0; s < n; ++s) {
      auto it = robot_of.find(first + s);
      if (it == robot_of.end()) continue;
      const LoadSlot& ls = enc.load_slots()[first + s];
      const int j = it->second;
      --m;
      depart(j, q, e, k);
      slot_next[k + env.edge(e).weight][j] = s;
      std::vector<double> amounts(H, 0.0);
      bool any = false;
      for (int h = 0; h < H; ++h)
        if (ls.loads[h] != kNoColumn) {
          double a = values.at(ls.loads[h]);
          if (!sc.resources[h].divisible) a = std::round(a);
          if (a > kSolverTol) amounts[h] = a, any = true;
        }
      if (any) ship(j, e, k, std::move(amounts));
    }
    for (int empty_first = 1; empty_first >= 0 && m > 0; --empty_first)
      for (size_t i = 0; i < robots.size() && m > 0; ++i) {
        const int j = robots[i];
        if (j < 0 || sc.robots[j].cls != g ||
            (closed && empty_first && loaded(j)))
          continue;
        take(i);
        --m;
        depart(j, q, e, k);
      }
    if (m != 0)
      throw InternalError("decode: flow of class " + sc.classes[g].name +
                          " leaving " + env.state(q).id + " at k=" +
                          std::to_string(k) + " exceeds the robots there");
  }
}
// ---- end exchange states ----------------------------------------------------

}  // namespace

Schedule decode_schedule(const Scenario& sc, const Encoding& enc,
                         const std::vector<double>& values) {
  const Environment& env = sc.env;
  const int K = enc.horizon();
  const int num_robots = static_cast<int>(sc.robots.size());
  Schedule plan;
  plan.horizon = K;
  plan.robots.resize(num_robots);
  for (int j = 0; j < num_robots; ++j) {
    plan.robots[j].robot = j;
    plan.robots[j].steps.assign(K + 1, Step{});
  }
  // free[k][q] = robots that are at q at time k, in id order.
  std::vector<std::map<int, std::vector<int>>> free(K + 1);
  for (int j = 0; j < num_robots; ++j) free[0][sc.robots[j].start].push_back(j);
  // departures[(e,k)] = robots taking e at k.
  std::map<std::pair<int, int>, std::vector<int>> departures;
  // Resource flows above the tolerance, by (e, k).
  std::map<std::pair<int, int>, std::vector<const ResourceFlow*>> flows;
  for (const ResourceFlow& f : enc.resource_flows())
    if (values.at(f.var) > kSolverTol) flows[{f.edge, f.k}].push_back(&f);
  // What each robot brings to a state at k (robot -> amounts), kept only
  // where exchange states restrict the loads (docs/formulation.md 12).
  const bool restricted = sc.exchange_restricted();
  std::vector<std::map<int, std::vector<double>>> brought(K + 1);
  // The carrier slot each robot arrives in (robot -> s), by arrival time.
  std::vector<std::map<int, int>> slot_at(K + 1);
  auto ship = [&](int j, int e, int k, std::vector<double> amounts) {
    for (double& a : amounts) a = clean(a);
    if (restricted) brought[k + env.edge(e).weight][j] = amounts;
    plan.robots[j].shipments.push_back(Shipment{k, e, std::move(amounts)});
  };
  auto depart = [&](int j, int q, int e, int k) {
    const Edge& ed = env.edge(e);
    plan.robots[j].steps[k] = Step::at(q);
    write_path(plan.robots[j], env, k, {e});
    free[k + ed.weight][ed.to].push_back(j);
    departures[{e, k}].push_back(j);
  };
  auto flow_error = [&](int g, int q, int k) {
    return InternalError("decode: flow of class " + sc.classes[g].name +
                         " leaving " + env.state(q).id + " at k=" +
                         std::to_string(k) + " exceeds the robots there");
  };
  // Split carried resources among the robots that took e at k.
  auto split = [&](int e, int k, std::vector<const ResourceFlow*> list) {
    const Edge& ed = env.edge(e);
    const auto& robots = departures[{e, k}];
    std::map<int, std::vector<double>> load;  // robot -> amounts
    std::map<int, double> budget;             // uniform robots
    for (int j : robots) {
      int g = sc.robots[j].cls;
      if (sc.classes[g].capacity.uniform)
        budget[j] = effective_capacity(sc, g, 0);
    }
    // Indivisible resources first, so whole units fill whole capacities.
    std::stable_sort(list.begin(), list.end(),
                     [&](const auto* a, const auto* b) {
                       return !sc.resources[a->resource].divisible &&
                              sc.resources[b->resource].divisible;
                     });
    for (const auto* f : list) {
      const int h = f->resource;
      const bool whole = !sc.resources[h].divisible;
      double left = whole ? std::round(values[f->var]) : clean(values[f->var]);
      for (int j : robots) {
        if (left <= kSolverTol) break;
        int g = sc.robots[j].cls;
        const Capacity& cap = sc.classes[g].capacity;
        if (cap.uniform != f->uniform_group || (f->cls >= 0 && f->cls != g))
          continue;
        double room = cap.uniform ? budget[j] : effective_capacity(sc, g, h);
        double take = std::min(left, room);
        if (whole) take = std::floor(take + kZeroTol);
        if (take <= kSolverTol) continue;
        auto& amounts = load[j];
        amounts.resize(sc.num_resources(), 0.0);
        amounts[h] += take;
        if (cap.uniform) budget[j] -= take;
        left -= take;
      }
      if (left > feasibility_slack(values[f->var])) {
        std::string flows_text;
        for (int g = 0; g < sc.num_classes(); ++g) {
          int var = enc.robot_flow(e, g, k);
          if (var != kNoColumn)
            flows_text +=
                " " + sc.classes[g].name + "=" + std::to_string(values.at(var));
        }
        throw InternalError(
            "decode: " + std::to_string(values[f->var]) + " of " +
            sc.resources[h].name + " on " + env.state(ed.from).id + ">" +
            env.state(ed.to).id + " at k=" + std::to_string(k) +
            " exceeds the robots' capacity (robot flows:" + flows_text + ")");
      }
    }
    for (auto& [j, amounts] : load) ship(j, e, k, std::move(amounts));
  };
  for (int k = 0; k < K; ++k) {
    for (auto& [q, robots] : free[k]) {
      std::sort(robots.begin(), robots.end());
      if (restricted)
        slot_departures(sc, enc, values, q, k, robots, brought[k], slot_at[k],
                        slot_at, depart, ship);
      if (restricted && !sc.exchanges_at(q)) {
        pass_through(sc, enc, values, q, k, robots, brought[k], flows, depart,
                     ship);
      } else {
        for (int e : env.out_edges(q))
          for (int g = 0; g < sc.num_classes(); ++g) {
            int var = enc.robot_flow(e, g, k);
            if (var == kNoColumn || enc.first_load_slot(e, k, g) >= 0) continue;
            long m = std::lround(values.at(var));
            // Take m robots of class g from the free list.
            for (size_t i = 0; i < robots.size() && m > 0; ++i) {
              int j = robots[i];
              if (j < 0 || sc.robots[j].cls != g) continue;
              robots[i] = -1;
              --m;
              depart(j, q, e, k);
            }
            if (m != 0) throw flow_error(g, q, k);
          }
        for (int e : env.out_edges(q))
          if (auto it = flows.find({e, k}); it != flows.end()) {
            // The flows of classes with slots are shipped slot by slot.
            std::vector<const ResourceFlow*> list;
            for (const ResourceFlow* f : it->second)
              if (f->cls < 0 || enc.first_load_slot(e, k, f->cls) < 0)
                list.push_back(f);
            if (!list.empty()) split(e, k, std::move(list));
          }
      }
      for (int j : robots)
        if (j >= 0)
          throw InternalError("decode: robot " + sc.robots[j].id + " at " +
                              env.state(q).id + " at k=" + std::to_string(k) +
                              " has no departing flow");
    }
  }
  for (auto& [q, robots] : free[K])
    for (int j : robots) plan.robots[j].steps[K] = Step::at(q);
  for (int j = 0; j < num_robots; ++j)
    for (int k = 0; k <= K; ++k)
      if (plan.robots[j].steps[k] == Step{})
        throw InternalError("decode: robot " + sc.robots[j].id +
                            " has no position at k=" + std::to_string(k));
  for (auto& route : plan.robots)
    std::stable_sort(
        route.shipments.begin(), route.shipments.end(),
        [](const Shipment& a, const Shipment& b) { return a.t < b.t; });

  // Claims of resource-requesting task instances.
  auto all_tasks = tasks(sc.formula);
  for (const auto& inst : enc.instances) {
    const Task& task = *all_tasks.at(inst.task);
    if (task.resources.empty()) continue;
    double z = clean(value_of(inst.value, values));
    // The model makes z·rs(h) whole for an indivisible h (up to the solver's
    // integrality tolerance): the credit written is exactly that multiple.
    for (const auto& [name, amount] : task.resources) {
      const int h = sc.find_resource(name);
      if (amount <= 0 || sc.resources[h].divisible) continue;
      const double units = z * amount;
      if (std::abs(units - std::round(units)) <= kFeasibilityTol)
        z = std::round(units) / amount;
    }
    if (z > kSolverTol)
      plan.claims.push_back(Claim{inst.task, inst.t, std::min(1.0, z)});
  }
  std::sort(plan.claims.begin(), plan.claims.end(),
            [](const Claim& a, const Claim& b) {
              return std::tie(a.task, a.t) < std::tie(b.task, b.t);
            });
  plan.stocks = enc.stocks;
  return plan;
}

double exploration_value(const Scenario& sc, const Schedule& schedule,
                         const Eigen::VectorXd& omega) {
  const Environment& env = sc.env;
  std::vector<char> seen(env.num_states(), 0);
  for (const RobotRoute& route : schedule.robots) {
    const int g = sc.robots.at(route.robot).cls;
    for (int k = 0; k + 1 < static_cast<int>(route.steps.size()); ++k) {
      const int q = route.steps[k].state;
      if (q < 0) continue;
      for (int o : states_within_hops(env, q, sc.classes[g].sensor.radius))
        seen[o] = 1;
    }
  }
  double total = 0;
  for (int q = 0; q < env.num_states(); ++q)
    if (seen[q]) total += omega(q);
  return total;
}

SightTable sight_table(const Scenario& sc) {
  SightTable sight(sc.num_classes());
  for (int g = 0; g < sc.num_classes(); ++g)
    for (int q = 0; q < sc.env.num_states(); ++q)
      sight[g].push_back(
          states_within_hops(sc.env, q, sc.classes[g].sensor.radius));
  return sight;
}

double exploration_value(const Schedule& schedule, const Scenario& sc,
                         const SightTable& sight,
                         const Eigen::VectorXd& omega) {
  std::vector<char> seen(sc.env.num_states(), 0);
  for (const RobotRoute& route : schedule.robots) {
    const auto& from = sight[sc.robots.at(route.robot).cls];
    for (int k = 0; k + 1 < static_cast<int>(route.steps.size()); ++k) {
      const int q = route.steps[k].state;
      if (q >= 0)
        for (int o : from[q]) seen[o] = 1;
    }
  }
  // Summed in state order, as exploration_value does: the same value.
  double total = 0;
  for (int q = 0; q < sc.env.num_states(); ++q)
    if (seen[q]) total += omega(q);
  return total;
}

}  // namespace catlas::detail
