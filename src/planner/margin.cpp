// The margin improver: loads topped up with stock no one uses, and detours
// through spare stock where a robot has time to spare.
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "catlas/monitor.hpp"
#include "catlas/tolerance.hpp"
#include "planner/decoder.hpp"
#include "planner/explore/explore.hpp"
#include "planner/improve.hpp"

namespace catlas::detail {
namespace {

// What the margin works with: the plan's replayed stocks on the belief, the
// resources requested at each region state and what the margin already took.
struct MarginState {
  const Scenario& sc;
  MonitorReport replay;               // of the input plan, on the belief
  std::vector<std::set<int>> wanted;  // state -> resources requested there
  Eigen::MatrixXd taken;              // H×Q, taken by the margin so far

  // Stock of h at q from k on that nothing in the plan uses:
  // min_{k' ≥ k} s[h, q, k'] minus what the margin took.
  double spare(int h, int q, int k) const {
    const int K = static_cast<int>(replay.stocks.size()) - 1;
    double m = replay.stocks[std::min(k, K)](h, q);
    for (int k2 = k + 1; k2 <= K; ++k2)
      m = std::min(m, replay.stocks[k2](h, q));
    return m - taken(h, q);
  }
};

// Load counted against the capacity for resource h: with a uniform capacity,
// every resource.
double load_of(const Capacity& cap, const std::vector<double>& load, int h) {
  if (!cap.uniform) return load[h];
  double sum = 0;
  for (double a : load) sum += a;
  return sum;
}

// Chains of shipments (indices, sorted by time), each leaving from where the
// previous one landed.
std::vector<std::pair<size_t, size_t>> chains(
    const Environment& env, const std::vector<Shipment>& carry) {
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t first = 0; first < carry.size();) {
    size_t last = first;
    while (last + 1 < carry.size() &&
           env.edge(carry[last + 1].edge).from == env.edge(carry[last].edge).to)
      ++last;
    out.push_back({first, last});
    first = last + 1;
  }
  return out;
}

// Phase 1: every chain ending at a region state takes along the spare stock
// of the requested resources at its departure states, within capacity.
void top_up(MarginState& st, Schedule& out) {
  const Scenario& sc = st.sc;
  const Environment& env = sc.env;
  for (RobotRoute& rp : out.robots) {
    const Capacity& cap = sc.classes[sc.robots[rp.robot].cls].capacity;
    auto& carry = rp.shipments;
    for (auto [first, last] : chains(env, carry)) {
      const int end = env.edge(carry[last].edge).to;
      for (size_t i = first; i <= last; ++i) {
        const int u = env.edge(carry[i].edge).from;
        if (!st.wanted[u].empty()) continue;  // never thin a region's stock
        for (int h : st.wanted[end]) {
          double room = st.spare(h, u, carry[i].t);
          for (size_t j = i; j <= last; ++j)
            room =
                std::min(room, cap.of(h) - load_of(cap, carry[j].amounts, h));
          if (!sc.resources[h].divisible) room = std::floor(room + kZeroTol);
          if (room <= kZeroTol) continue;
          st.taken(h, u) += room;
          for (size_t j = i; j <= last; ++j) carry[j].amounts[h] += room;
        }
      }
    }
  }
}

// Phase 2, for one robot: the stretch of a chain after its last pickup
// (leaving p at tp, landing at the region state r at ta, at r again at tw
// before its next shipment) is replaced by p → s → r through a state s with
// spare stock of a resource requested at r that arrives by tw, then a wait
// at r until tw. The best s takes the most; the changed schedule is returned
// if there is one.
std::optional<Schedule> detour(MarginState& st, const Schedule& plan,
                               int robot) {
  const Scenario& sc = st.sc;
  const Environment& env = sc.env;
  const int H = sc.num_resources();
  const RobotRoute& rp = plan.robots[robot];
  const Capacity& cap = sc.classes[sc.robots[rp.robot].cls].capacity;
  const int K = plan.horizon;
  for (auto [first, last] : chains(env, rp.shipments)) {
    const int r = env.edge(rp.shipments[last].edge).to;
    if (st.wanted[r].empty()) continue;
    // The last pickup: the last edge whose load grew.
    size_t i = first;
    for (size_t j = first + 1; j <= last; ++j)
      for (int h = 0; h < H; ++h) {
        const double a = rp.shipments[j].amounts[h];
        if (a > 0 && a > rp.shipments[j - 1].amounts[h] + kZeroTol) i = j;
      }
    const int p = env.edge(rp.shipments[i].edge).from;
    const int tp = rp.shipments[i].t;
    int ta = tp;  // arrival at r: the first k > tp at which the robot is at r
    while (ta <= K && !(ta > tp && rp.state_at(ta) == r)) ++ta;
    if (ta > K) continue;
    // The detour may arrive as late as tw: the last time the robot is at r
    // before its next shipment leaves (it may wander in between; the walk is
    // given up and the robot waits at r instead).
    int next = K;
    for (const Shipment& c : rp.shipments)
      if (c.t >= ta) next = std::min(next, c.t);
    int tw = ta;
    for (int k = ta + 1; k <= next; ++k)
      if (rp.state_at(k) == r) tw = k;
    const std::vector<double>& load = rp.shipments[i].amounts;

    const ShortestPathTree from_p = shortest_path_tree(env, {p});
    int best = -1;
    double best_gain = kZeroTol;
    std::vector<double> best_extra;
    for (int s = 0; s < env.num_states(); ++s) {
      if (s == p || s == r || !st.wanted[s].empty() || from_p.time[s] < 0 ||
          tp + from_p.time[s] >= tw)
        continue;
      const int ks = tp + from_p.time[s];
      std::vector<double> extra(H, 0.0);
      double gain = 0;
      std::vector<double> carried = load;
      for (int h : st.wanted[r]) {
        double take =
            std::min(st.spare(h, s, ks), cap.of(h) - load_of(cap, carried, h));
        if (!sc.resources[h].divisible) take = std::floor(take + kZeroTol);
        if (take <= kZeroTol) continue;
        extra[h] = take;
        carried[h] += take;
        gain += take;
      }
      if (gain <= best_gain + kZeroTol) continue;
      // The way on to r, only for a candidate that would take more.
      const ShortestPathTree from_s = shortest_path_tree(env, {s});
      if (from_s.time[r] < 0 || ks + from_s.time[r] > tw) continue;
      best = s;
      best_gain = gain;
      best_extra = extra;
    }
    if (best < 0) continue;

    Schedule out = plan;
    RobotRoute& nr = out.robots[robot];
    // Shipments leaving in [tp, tw) are replaced by the detour's.
    std::vector<Shipment> kept;
    for (const Shipment& c : nr.shipments)
      if (c.t < tp || c.t >= tw) kept.push_back(c);
    int k = tp;
    auto walk = [&](const std::vector<int>& edges,
                    const std::vector<double>& amounts) {
      for (int e : edges) {
        kept.push_back(Shipment{k, e, amounts});
        k = write_path(nr, env, k, {e});
      }
    };
    walk(from_p.path_to(env, best), load);
    std::vector<double> more = load;
    for (int h = 0; h < H; ++h) more[h] += best_extra[h];
    walk(shortest_path_tree(env, {best}).path_to(env, r), more);
    stay(nr, k, tw);
    std::sort(kept.begin(), kept.end(),
              [](const Shipment& a, const Shipment& b) { return a.t < b.t; });
    nr.shipments = std::move(kept);
    for (int h = 0; h < H; ++h) st.taken(h, best) += best_extra[h];
    return out;
  }
  return std::nullopt;
}

}  // namespace

namespace {

/// add_margin, with the detours when `detours` (on `context` when given).
Schedule margin_of(const Scenario& sc, const Schedule& plan,
                   const Eigen::MatrixXd& stocks, const Eigen::VectorXd& omega,
                   bool detours, const ExploreContext* context) {
  MarginState st{
      sc, monitor_schedule(sc, plan, stocks, /*stock_history=*/true), {}, {}};
  if (!st.replay.feasible || st.replay.stocks.empty()) return plan;
  // A change is kept only if, on the planning stocks, the plan stays
  // feasible with no less satisfaction and no less exploration.
  const Acceptance rule(sc, stocks, omega, st.replay.satisfaction,
                        exploration_value(sc, plan, omega));
  st.wanted.resize(sc.env.num_states());
  for (const Task* task : tasks(sc.formula))
    for (int q : sc.env.states_with_label(task->label))
      for (const auto& [name, amount] : task->resources)
        st.wanted[q].insert(sc.find_resource(name));
  st.taken = Eigen::MatrixXd::Zero(sc.num_resources(), sc.env.num_states());

  Schedule out = plan;
  for (RobotRoute& rp : out.robots)
    std::sort(rp.shipments.begin(), rp.shipments.end(),
              [](const Shipment& a, const Shipment& b) { return a.t < b.t; });
  top_up(st, out);
  if (!rule.accepts(out)) return plan;
  if (!detours) return out;
  // The exploration search's tables: the round's, else made at the first
  // detour and kept for the others.
  std::optional<ExploreContext> own;
  for (int j = 0; j < static_cast<int>(out.robots.size()); ++j) {
    const Eigen::MatrixXd taken = st.taken;
    std::optional<Schedule> changed = detour(st, out, j);
    // The wait at r may replace a walk: the exploration search gets it back.
    if (changed) {
      if (!context) context = &own.emplace(sc, stocks, omega);
      changed = improve_exploration(*context, *changed);
    }
    if (changed && rule.accepts(*changed)) {
      out = std::move(*changed);
    } else {
      st.taken = taken;
    }
  }
  return out;
}

}  // namespace

Schedule add_margin(const Scenario& sc, const Schedule& plan,
                    const Eigen::MatrixXd& stocks, const Eigen::VectorXd& omega,
                    const ExploreContext* context) {
  return margin_of(sc, plan, stocks, omega, true, context);
}

Schedule add_top_ups(const Scenario& sc, const Schedule& plan,
                     const Eigen::MatrixXd& stocks,
                     const Eigen::VectorXd& omega) {
  return margin_of(sc, plan, stocks, omega, false, nullptr);
}

}  // namespace catlas::detail
