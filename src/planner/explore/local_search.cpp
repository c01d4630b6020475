#include "planner/explore/local_search.hpp"

#include <optional>
#include <vector>

#include "catlas/tolerance.hpp"
#include "planner/explore/walks.hpp"
#include "planner/explore/windows.hpp"

namespace catlas::detail {

bool window_passes(Schedule& plan, AcceptStep& step) {
  bool changed = false;
  for (int pass = 0; pass < ExploreTuning::kPasses; ++pass) {
    bool improved = false;
    for (size_t j = 0; j < plan.robots.size(); ++j)
      for (int n = 0;
           n < ExploreTuning::kChangesPerRobot && improve_robot(plan, j, step);
           ++n)
        improved = true;
    if (!improved) break;
    changed = true;
  }
  return changed;
}

bool local_search(Schedule& plan, AcceptStep& step, size_t last) {
  bool changed = false;
  for (int pass = 0; pass < ExploreTuning::kPasses; ++pass) {
    bool improved = false;
    for (size_t i = 0; i <= plan.robots.size(); ++i) {
      const size_t j = i == plan.robots.size() ? last : i;
      if (i < plan.robots.size() && i == last) continue;
      for (int n = 0;
           n < ExploreTuning::kChangesPerRobot && improve_robot(plan, j, step);
           ++n)
        improved = true;
    }
    changed = changed || improved;
    if (!improved || step.out_of_work()) break;
  }
  return changed;
}

bool kick(Schedule& plan, AcceptStep& step) {
  const ExploreContext& ctx = step.context();
  const Acceptance& rule = step.rule();
  bool changed = false;
  for (size_t j = 0; j < plan.robots.size(); ++j) {
    std::vector<Window> ws = windows(ctx, plan.robots[j]);
    int tried = 0;
    for (size_t i = 0; i < ws.size(); ++i) {
      const Window w = ws[i];
      if (step.out_of_work()) return changed;
      if (++tried > ExploreTuning::kKicks) break;
      Schedule trial = plan;
      if (!straight(ctx, trial, j, w)) continue;
      std::optional<Acceptance> r2 =
          Acceptance::no_worse_than(ctx.sc, ctx.stocks, ctx.omega, trial);
      if (!r2 || r2->min_satisfaction() < rule.min_satisfaction() - kTieTol)
        continue;
      r2->use_sight(ctx.sight);
      // The kicked plan's moves count only when the kick is kept.
      MoveCounts moves;
      AcceptStep kicked(ctx, *r2, step.work(),
                        step.counts() ? &moves : nullptr);
      local_search(trial, kicked, j);
      if (step.offer(plan, trial, GainRule::kRaises, "kick")) {
        for (const auto& [name, n] : moves) (*step.counts())[name] += n;
        changed = true;
        ws = windows(ctx, plan.robots[j]);
        i = static_cast<size_t>(-1);  // from the first window again
      }
    }
  }
  return changed;
}

}  // namespace catlas::detail
