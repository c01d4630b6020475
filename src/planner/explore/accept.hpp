// The exploration searches' one accept step: a trial plan offered, its J_exp
// computed once, kept by one of two gain rules and Acceptance, the move that
// made it counted by name.
//
// Users (besides accept.cpp, which defines it): planner/explore (detours.hpp,
// explore.hpp, local_search.hpp, reroute.hpp, route_search.hpp, windows.hpp).
#pragma once

#include <cstddef>
#include <map>
#include <string>

#include "plan/schedule.hpp"
#include "planner/deadline.hpp"
#include "planner/explore/context.hpp"
#include "planner/improve.hpp"

namespace catlas::detail {

/// How much J_exp an offered plan must gain.
enum class GainRule {
  /// More than kTieTol above the floor; the floor rises to it.
  kRaises,
  /// Within kTieTol of the floor or above it, with the offered robot's steps
  /// changed (a walk as good as the old one, elsewhere, frees states for the
  /// other robots); the floor rises to it when it is higher.
  kKeeps,
};

/// The accept step of a running search: its context, its rule (the floors,
/// J_exp by the context's sight table), its budget `work` (none: unlimited)
/// and the counts of the moves it accepted (none: not counted).
class AcceptStep {
 public:
  AcceptStep(const ExploreContext& context, Acceptance& rule, WorkBudget* work,
             MoveCounts* counts)
      : context_(context), rule_(rule), work_(work), counts_(counts) {}

  /// `trial` moved into `plan` when its J_exp passes `gain` (kKeeps: robot
  /// `robot`'s steps differ from plan's) and the rule accepts it, the rule's
  /// floor raised and `move` counted. Whether it was kept.
  bool offer(Schedule& plan, Schedule& trial, GainRule gain, const char* move,
             size_t robot = 0);

  /// Whether the rule accepts `plan` at its floors as they are; `move`
  /// counted when it does.
  bool holds(const Schedule& plan, const char* move);

  /// Spends a unit of the search's budget (a move about to be tried, or
  /// kRouteNodesPerUnit nodes of the route search): true once it is spent.
  bool out_of_work() const { return work_ && !work_->spend(1); }

  const ExploreContext& context() const { return context_; }
  Acceptance& rule() { return rule_; }
  const Acceptance& rule() const { return rule_; }
  WorkBudget* work() const { return work_; }
  MoveCounts* counts() const { return counts_; }

 private:
  void count(const char* move) {
    if (counts_) ++(*counts_)[move];
  }

  const ExploreContext& context_;
  Acceptance& rule_;
  WorkBudget* work_;
  MoveCounts* counts_;
};

}  // namespace catlas::detail
