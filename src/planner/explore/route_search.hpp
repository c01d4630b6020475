// The exact route search (docs/planner.md, "The exact route"): each robot's
// whole route searched again depth-first with the others' fixed, and the
// claims slid late to free the steps before them.
//
// Users (besides route_search.cpp, which defines it): planner/explore
// (explore.cpp).
#pragma once

#include <cstddef>
#include <set>
#include <vector>

#include "plan/schedule.hpp"
#include "planner/explore/accept.hpp"

namespace catlas::detail {

/// By robot: the walks the exact route sweeps have written or left.
using RouteTabu = std::vector<std::set<size_t>>;

/// Sweeps of the exact route search over the robots (at most
/// kRouteSweeps, while one changes a route): robot j's route cut at its
/// anchors (as reroute cuts it), each stretch with its stops searched
/// depth-first (at most kRouteNodes nodes), the best walk that observes
/// more than the route does kept by GainRule::kKeeps ("route"). `tabu`
/// holds a slot per robot. Whether the plan changed.
bool exact_routes(Schedule& plan, AcceptStep& step, RouteTabu& tabu);

/// Each claim moved to the latest step at which the rule still accepts the
/// plan (the robots already stand in its region then, and the stock is
/// still there; "slide_claim"): the steps before it become free for the
/// route search. Whether a claim moved.
bool slide_claims(Schedule& plan, AcceptStep& step);

}  // namespace catlas::detail
