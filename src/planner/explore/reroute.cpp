#include "planner/explore/reroute.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include "planner/explore/beam.hpp"
#include "planner/explore/stops.hpp"

namespace catlas::detail {

bool reroute(Schedule& plan, AcceptStep& step) {
  const ExploreContext& ctx = step.context();
  const int K = ctx.horizon;
  bool changed = false;
  for (size_t j = 0; j < plan.robots.size(); ++j) {
    std::vector<int> cuts = ctx.anchors(plan, j);
    const bool kept_at_K = std::binary_search(cuts.begin(), cuts.end(), K);
    cuts.insert(cuts.begin(), 0);
    cuts.push_back(K);
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      const int k0 = cuts[i], k1 = cuts[i + 1];
      const RobotRoute& rp = plan.robots[j];
      if (k1 - k0 < 2 || state_at(rp, k0) < 0) continue;
      std::optional<std::vector<Stop>> st = stops_of(ctx, plan, j, k0, k1);
      if (!st) continue;
      for (bool open : {false, true}) {
        if (open ? (k1 != K || kept_at_K) : state_at(rp, k1) < 0) continue;
        if (step.out_of_work()) return changed;
        Schedule trial = plan;
        if (!beam_walk(ctx, trial, j, Window{k0, k1, open, 0}, *st,
                       ExploreTuning::kRerouteWidth))
          continue;
        if (step.offer(plan, trial, GainRule::kKeeps, "reroute", j)) {
          changed = true;
          break;
        }
      }
    }
  }
  return changed;
}

}  // namespace catlas::detail
