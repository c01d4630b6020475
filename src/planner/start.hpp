// The round's start (docs/planner.md, "The round"): its generators, in the
// order they run, each with the improvers run on what it makes; the start
// is the best of them.
//
// Users (besides start.cpp, which defines it): planner (plan_round.cpp);
// tests: planner/test_start.cpp.
#pragma once

#include <optional>
#include <vector>

#include "planner/candidates.hpp"
#include "planner/round.hpp"

namespace catlas::detail {

/// An improver of a generator's candidate: its name, whether it runs on the
/// candidate so far, and the candidate after it (kept by the improver only
/// when its objective is higher).
struct StartImprover {
  const char* name;
  bool (*applies)(Round& round, const Candidate& candidate);
  Candidate (*run)(Round& round, Candidate candidate);
};

/// A generator of the round's start: its name, whether it runs given the
/// start kept so far (null: none), what it makes (its best candidate;
/// nullopt: none) and its improvers, run in turn on that candidate.
struct StartGenerator {
  const char* name;
  bool (*applies)(Round& round, const Candidate* kept);
  std::optional<Candidate> (*make)(Round& round);
  std::vector<StartImprover> improvers;
};

/// The round's generators in the order they run:
/// - `graph`: the round's start on the graph (Round::graph) as a candidate
///   of the model; explored (improve_exploration, then explore_windows
///   within SearchWork::window_moves) when it suffices, that is when the
///   model is large (estimate_model_size ≥ kGraphFirstColumns columns) or
///   it is within the solver's gap of the ceiling;
/// - `delivery_routes`: best_candidate (the delivery routes of the start
///   variants, the waiting plan when none), unless the start so far
///   suffices; explored as above, then, when its J_sat is at the
///   satisfaction bound and it is not within the gap (and the round does
///   not settle at the bound), search_earlier_starts within
///   SearchWork::start_search_moves.
/// The improvers run only when exploration has weight (α·w > 0) and the
/// round's limit has not passed.
const std::vector<StartGenerator>& start_generators();

/// The round's start from `generators` (on the built model): each that
/// applies makes its candidate and runs its improvers; a later generator's
/// candidate replaces the one kept unless its objective is lower by more
/// than kZeroTol. nullopt when none made one.
std::optional<Candidate> round_start(
    Round& round,
    const std::vector<StartGenerator>& generators = start_generators());

}  // namespace catlas::detail
