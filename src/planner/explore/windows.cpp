#include "planner/explore/windows.hpp"

#include <algorithm>

#include "catlas/environment.hpp"
#include "planner/explore/detours.hpp"

namespace catlas::detail {

std::vector<std::pair<int, int>> idle_stretches(const ExploreContext& ctx,
                                                const RobotRoute& rp) {
  const int K = ctx.horizon;
  std::vector<std::pair<int, int>> out;
  int k = 0;
  while (k <= K) {
    int q = state_at(rp, k);
    int end = k;
    while (q >= 0 && end + 1 <= K && state_at(rp, end + 1) == q) ++end;
    if (q >= 0 && end - k >= 2) out.emplace_back(k, end);
    k = end + 1;
  }
  // Longest first: they leave the most room.
  std::stable_sort(out.begin(), out.end(), [](auto a, auto b) {
    return a.second - a.first > b.second - b.first;
  });
  return out;
}

std::vector<Window> windows(const ExploreContext& ctx, const RobotRoute& rp) {
  const int K = ctx.horizon;
  const size_t steps = static_cast<size_t>(std::max(K, 0)) + 1;
  std::vector<char> ships(steps, 0), event(steps, 0);
  for (const Shipment& sh : rp.shipments) {
    if (sh.t >= 0 && sh.t <= K) ships[sh.t] = 1, event[sh.t] = 1;
    const int arrive = sh.t + ctx.env.edge(sh.edge).weight;
    if (arrive <= K) event[arrive] = 1;
  }
  event.front() = 1;
  event.back() = 1;
  std::vector<std::pair<int, int>> pairs;
  for (int k = 0; k <= K;) {
    const int q = state_at(rp, k);
    int end = k;
    while (q >= 0 && end + 1 <= K && state_at(rp, end + 1) == q) ++end;
    if (q >= 0 && end > k) {
      event[k] = event[end] = 1;
      for (int m = k + 1; m < end; ++m)
        pairs.emplace_back(k, m), pairs.emplace_back(m, end);
    }
    k = end + 1;
  }
  for (int a = 0; a <= K; ++a)
    for (int b = a + 1; b <= K; ++b)
      if (event[a] && event[b]) pairs.emplace_back(a, b);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<int> ship_before(K + 2, 0);  // shipments departing before k
  for (int k = 0; k <= K; ++k) ship_before[k + 1] = ship_before[k] + ships[k];
  std::vector<Window> out;
  for (auto [a, b] : pairs) {
    const int qa = state_at(rp, a), qb = state_at(rp, b);
    if (qa < 0 || qb < 0 || ship_before[b] - ship_before[a] > 0) continue;
    // Ending at K: back at the same state, or (open) anywhere it can wait.
    for (bool open : {false, true}) {
      if (open && b != K) continue;
      Window w{a, b, open, 0};
      const int need = open ? ctx.wait_dist[qa] : ctx.dist.at(qa, qb);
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

bool improve_stretches(Schedule& plan, AcceptStep& step) {
  const ExploreContext& ctx = step.context();
  bool changed = false;
  for (size_t j = 0; j < plan.robots.size(); ++j) {
    for (auto [k0, k1] : idle_stretches(ctx, plan.robots[j])) {
      Schedule trial = plan;
      if (!walk(ctx, trial, j, Window{k0, k1, k1 == ctx.horizon, 0},
                Strategy::kRatio))
        continue;
      if (step.offer(plan, trial, GainRule::kRaises, "stretch")) changed = true;
    }
  }
  return changed;
}

bool improve_robot(Schedule& plan, size_t j, AcceptStep& step) {
  const ExploreContext& ctx = step.context();
  static constexpr const char* kNames[] = {"window/ratio", "window/gain",
                                           "window/beam"};
  for (const Window& w : windows(ctx, plan.robots[j]))
    for (Strategy s : {Strategy::kRatio, Strategy::kGain, Strategy::kBeam}) {
      if (step.out_of_work()) return false;
      Schedule trial = plan;
      if (!walk(ctx, trial, j, w, s)) continue;
      if (step.offer(plan, trial, GainRule::kRaises,
                     kNames[static_cast<int>(s)]))
        return true;
    }
  return shift_detour(plan, j, step);
}

}  // namespace catlas::detail
