#include "planner/explore/accept.hpp"

#include <algorithm>
#include <utility>

#include "catlas/tolerance.hpp"
#include "planner/decoder.hpp"

namespace catlas::detail {

bool AcceptStep::offer(Schedule& plan, Schedule& trial, GainRule gain,
                       const char* move, size_t robot) {
  const ExploreContext& ctx = context_;
  const double e = exploration_value(trial, ctx.sc, ctx.sight, ctx.omega);
  switch (gain) {
    case GainRule::kRaises:
      if (e <= rule_.min_exploration() + kTieTol) return false;
      break;
    case GainRule::kKeeps:
      if (e < rule_.min_exploration() - kTieTol ||
          trial.robots[robot].steps == plan.robots[robot].steps)
        return false;
      break;
  }
  if (!rule_.accepts(trial, e)) return false;
  plan = std::move(trial);
  rule_.raise_exploration(
      gain == GainRule::kRaises ? e : std::max(e, rule_.min_exploration()));
  count(move);
  return true;
}

bool AcceptStep::holds(const Schedule& plan, const char* move) {
  const ExploreContext& ctx = context_;
  if (!rule_.accepts(plan,
                     exploration_value(plan, ctx.sc, ctx.sight, ctx.omega)))
    return false;
  count(move);
  return true;
}

}  // namespace catlas::detail
