// The beam over walks: the widest of the walk strategies, and the one that
// does a stretch's stops (the reroutes).
//
// Users (besides beam.cpp, which defines it): planner/explore (reroute.cpp,
// walks.cpp).
#pragma once

#include <cstddef>
#include <vector>

#include "plan/schedule.hpp"
#include "planner/explore/context.hpp"
#include "planner/explore/stops.hpp"
#include "planner/explore/walks.hpp"

namespace catlas::detail {

/// The beam walk over window w of robot j: partial walks by arrival time
/// (edges other than self-loops; only those that can still reach k1's
/// state, or a state where the robot can wait, by k1), at each time the
/// `width` of most gain (one per state, stops done and observed set)
/// expanded; the complete walk (every stop done) of most gain written as
/// in walk(). A stop is done on arrival at its state (or at k0's), when
/// the robot can carry the load it then has; the robot's shipments
/// departing in [k0, k1) are replaced by the walk's moves with a load.
/// Observations count at steps before K only. False when no walk gains.
bool beam_walk(const ExploreContext& ctx, Schedule& plan, size_t j,
               const Window& w, const std::vector<Stop>& stops = {},
               int width = ExploreTuning::kBeamWidth);

}  // namespace catlas::detail
