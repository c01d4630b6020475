#include "planner/start.hpp"

#include <utility>

#include "catlas/limits.hpp"
#include "catlas/tolerance.hpp"
#include "planner/decoder.hpp"

namespace catlas::detail {
namespace {

/// Whether `kept` is the start by itself: the model is large (the candidates'
/// easy models would each cost a build of the whole model) or it is within
/// the gap of the ceiling.
bool suffices(Round& r, const Candidate& kept) {
  return estimate_model_size(r.sc).columns >= kGraphFirstColumns ||
         within_gap(r.ceiling, kept.objective, r.gap());
}

bool may_explore(Round& r) { return r.exploring() && !r.budget.expired(); }

Candidate explore(Round& r, Candidate c) {
  WorkBudget windows = r.budget.work(search_work(r.sc).window_moves);
  return explored(r.explore(), r.enc(), std::move(c), r.ceiling, r.gap(),
                  windows);
}

/// The earlier starts pay when the start's exploration is what keeps it from
/// the ceiling: its J_sat at the satisfaction bound.
bool at_bound_below_ceiling(Round& r, const Candidate& c) {
  return may_explore(r) && !within_gap(r.ceiling, c.objective, r.gap()) &&
         !r.options.settle_at_satisfaction_bound &&
         value_of(r.enc().satisfaction, c.assignment) >=
             r.bound.value_or(1.0) - kFeasibilityTol;
}

Candidate earlier_starts(Round& r, Candidate c) {
  WorkBudget search = r.budget.work(search_work(r.sc).start_search_moves);
  return search_earlier_starts(r.explore(), r.enc(), r.options, std::move(c),
                               r.ceiling, search, r.budget, r.solver);
}

std::optional<Candidate> from_graph(Round& r) {
  std::optional<Candidate> c = make_candidate(r.sc, r.enc(), r.graph->plan);
  if (c) c->generator = "graph";
  return c;
}

std::optional<Candidate> routes(Round& r) {
  return best_candidate(r.sc, r.stocks, r.omega, r.enc(), r.options, r.ceiling,
                        r.budget, r.solver);
}

}  // namespace

const std::vector<StartGenerator>& start_generators() {
  static const std::vector<StartGenerator> kGenerators = {
      {"graph",
       [](Round& r, const Candidate*) { return r.graph.has_value(); },
       from_graph,
       {{"explore",
         [](Round& r, const Candidate& c) {
           return suffices(r, c) && may_explore(r);
         },
         explore}}},
      {"delivery_routes",
       [](Round& r, const Candidate* kept) {
         return !kept || !suffices(r, *kept);
       },
       routes,
       {{"explore", [](Round& r, const Candidate&) { return may_explore(r); },
         explore},
        {"earlier_starts", at_bound_below_ceiling, earlier_starts}}},
  };
  return kGenerators;
}

std::optional<Candidate> round_start(
    Round& round, const std::vector<StartGenerator>& generators) {
  std::optional<Candidate> kept;
  for (const StartGenerator& g : generators) {
    if (!g.applies(round, kept ? &*kept : nullptr)) continue;
    std::optional<Candidate> c = g.make(round);
    if (!c) continue;
    for (const StartImprover& improver : g.improvers)
      if (improver.applies(round, *c)) *c = improver.run(round, std::move(*c));
    if (!kept || c->objective >= kept->objective - kZeroTol)
      kept = std::move(c);
  }
  return kept;
}

}  // namespace catlas::detail
