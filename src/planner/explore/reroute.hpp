// The reroutes: each stretch of a route between its anchors walked again by
// the beam, its stops done in any order.
//
// Users (besides reroute.cpp, which defines it): planner/explore (explore.cpp).
#pragma once

#include "plan/schedule.hpp"
#include "planner/explore/accept.hpp"

namespace catlas::detail {

/// For each robot and each stretch between consecutive anchors (and 0 and
/// K), a beam walk (kRerouteWidth wide) that does the stretch's stops in
/// any order and at any time the Stop allows; kept by GainRule::kKeeps
/// ("reroute"). Moving a pickup or the order of two frees the rest of the
/// stretch, which the window search, bound to the shipments' times,
/// cannot. Whether the plan changed.
bool reroute(Schedule& plan, AcceptStep& step);

}  // namespace catlas::detail
