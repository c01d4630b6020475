#include "planner/explore/explore.hpp"

#include <optional>

#include "planner/explore/local_search.hpp"
#include "planner/explore/reroute.hpp"
#include "planner/explore/route_search.hpp"
#include "planner/explore/windows.hpp"
#include "planner/improve.hpp"

namespace catlas::detail {
namespace {

/// The rule of a search from `plan` (its floors, J_exp by the context's
/// sight table); nullopt when the monitor finds `plan` infeasible.
std::optional<Acceptance> rule_from(const ExploreContext& ctx,
                                    const Schedule& plan) {
  std::optional<Acceptance> rule =
      Acceptance::no_worse_than(ctx.sc, ctx.stocks, ctx.omega, plan);
  if (rule) rule->use_sight(ctx.sight);
  return rule;
}

}  // namespace

Schedule improve_exploration(const ExploreContext& context,
                             const Schedule& plan, MoveCounts* moves) {
  std::optional<Acceptance> rule = rule_from(context, plan);
  if (!rule) return plan;
  Schedule out = plan;
  AcceptStep step(context, *rule, nullptr, moves);
  improve_stretches(out, step);
  return out;
}

Schedule explore_windows(const ExploreContext& context, const Schedule& plan,
                         WorkBudget& work, bool kicks, MoveCounts* moves) {
  std::optional<Acceptance> rule = rule_from(context, plan);
  if (!rule) return plan;
  Schedule out = plan;
  AcceptStep step(context, *rule, &work, moves);
  window_passes(out, step);
  if (kicks) {
    for (int round = 0; round < ExploreTuning::kReroutes && reroute(out, step);
         ++round)
      local_search(out, step, out.robots.size() - 1);
    kick(out, step);
  }
  return out;
}

Schedule explore_routes(const ExploreContext& context, const Schedule& plan,
                        WorkBudget& work, MoveCounts* moves) {
  std::optional<Acceptance> rule = rule_from(context, plan);
  if (!rule || context.horizon > ExploreTuning::kRouteMaxHorizon) return plan;
  Schedule out = plan;
  AcceptStep step(context, *rule, &work, moves);
  RouteTabu tabu(out.robots.size());
  for (int round = 0;
       round < ExploreTuning::kRouteRounds && !step.out_of_work(); ++round) {
    const bool slid = slide_claims(out, step);
    if (!exact_routes(out, step, tabu) && !slid) break;
    local_search(out, step, out.robots.size() - 1);
  }
  return out;
}

Schedule improve_exploration(const Scenario& scenario, const Schedule& plan,
                             const Eigen::MatrixXd& stocks,
                             const Eigen::VectorXd& omega) {
  return improve_exploration(ExploreContext(scenario, stocks, omega), plan);
}

Schedule explore_windows(const Scenario& scenario, const Schedule& plan,
                         const Eigen::MatrixXd& stocks,
                         const Eigen::VectorXd& omega, WorkBudget& work,
                         bool kicks) {
  return explore_windows(ExploreContext(scenario, stocks, omega), plan, work,
                         kicks);
}

Schedule explore_routes(const Scenario& scenario, const Schedule& plan,
                        const Eigen::MatrixXd& stocks,
                        const Eigen::VectorXd& omega, WorkBudget& work) {
  return explore_routes(ExploreContext(scenario, stocks, omega), plan, work);
}

}  // namespace catlas::detail
