#include "planner/explore/detours.hpp"

#include <algorithm>
#include <vector>

#include "planner/explore/walks.hpp"

namespace catlas::detail {
namespace {

/// Whether a shipment of route rp departs at step k.
bool departs(const RobotRoute& rp, int k) {
  for (const Shipment& sh : rp.shipments)
    if (sh.t == k) return true;
  return false;
}

/// Robot route rp waits `delta` steps at its state of step k0; its steps
/// and shipments from k0 up to s (the start of a wait at least delta long)
/// happen delta steps later.
void shift(RobotRoute& rp, int k0, int s, int delta) {
  const std::vector<Step> old = rp.steps;
  for (int k = k0 + 1; k <= k0 + delta; ++k) rp.steps[k] = old[k0];
  for (int k = k0 + delta + 1; k <= s + delta; ++k)
    rp.steps[k] = old[k - delta];
  for (Shipment& sh : rp.shipments)
    if (sh.t >= k0 && sh.t < s) sh.t += delta;
}

/// The detours of base (plan with robot j's route, perhaps with a loop
/// flattened into a wait at `only`, then only that wait), the first one
/// accepted written into plan.
bool shift_detour_from(Schedule& plan, const Schedule& base, size_t j,
                       AcceptStep& step, int only) {
  const ExploreContext& ctx = step.context();
  const Environment& env = ctx.env;
  const int K = ctx.horizon;
  // First detours back at their state (m = 0), then detours that rejoin
  // the route m steps later (the robot's steps k0 … k0 + m replaced by a
  // walk of Δ + m steps, no shipment of it departing in between).
  for (bool rejoin : {false, true}) {
    const RobotRoute& rp = base.robots[j];
    for (int s = 1; s < K; ++s) {
      const int b = state_at(rp, s);
      if (b < 0 || state_at(rp, s - 1) == b) continue;  // a wait starts at s
      int e = s;
      while (e + 1 <= K && state_at(rp, e + 1) == b) ++e;
      if (only >= 0 && (only < s || only > e)) continue;
      const int room = std::min(e - s, ExploreTuning::kMaxShift);
      if (room < 2) continue;
      for (int k0 = s - 1; k0 >= 0; --k0) {
        const int a = state_at(rp, k0);
        if (a < 0 || (!rejoin && env.self_loop(a) < 0)) continue;
        for (int m = rejoin ? 1 : 0; m <= (rejoin ? s - k0 : 0); ++m) {
          if (m > 0 && departs(rp, k0 + m - 1)) break;
          if (state_at(rp, k0 + m) < 0) continue;
          for (int delta = room; delta >= 2; --delta) {
            if (step.out_of_work()) return false;
            Schedule trial = base;
            shift(trial.robots[j], k0, s, delta);
            if (!walk(ctx, trial, j, Window{k0, k0 + delta + m, false, 0},
                      Strategy::kRatio))
              continue;
            if (step.offer(plan, trial, GainRule::kRaises, "detour"))
              return true;
          }
        }
      }
    }
  }
  return false;
}

}  // namespace

bool shift_detour(Schedule& plan, size_t j, AcceptStep& step) {
  if (shift_detour_from(plan, plan, j, step, -1)) return true;
  const int K = step.context().horizon;
  const Environment& env = step.context().env;
  // A loop of the route (out from a state and back, no shipment of the
  // robot departing inside) counts as a wait there: flattened into one,
  // its steps may pay for a detour earlier in the route.
  const RobotRoute& rp = plan.robots[j];
  std::vector<char> ships(static_cast<size_t>(std::max(K, 0)) + 1, 0);
  for (const Shipment& sh : rp.shipments)
    if (sh.t >= 0 && sh.t <= K) ships[sh.t] = 1;
  for (int s = 1; s < K; ++s) {
    const int b = state_at(rp, s);
    if (b < 0 || env.self_loop(b) < 0 || ships[s]) continue;
    for (int e = s + 2; e <= K && !ships[e - 1]; ++e) {
      if (state_at(rp, e) != b) continue;
      bool moves = false;
      for (int k = s + 1; k < e; ++k) moves = moves || state_at(rp, k) != b;
      if (!moves) continue;  // already a wait
      Schedule flat = plan;
      stay(flat.robots[j], s, e);
      if (shift_detour_from(plan, flat, j, step, s)) return true;
      if (step.out_of_work()) return false;
    }
  }
  return false;
}

}  // namespace catlas::detail
