// The window moves: a robot's route cut into windows with slack (or its idle
// stretches), each replaced in turn by a walk until one is accepted.
//
// Users (besides windows.cpp, which defines it): planner/explore (explore.cpp,
// local_search.cpp).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "plan/schedule.hpp"
#include "planner/explore/accept.hpp"
#include "planner/explore/context.hpp"
#include "planner/explore/walks.hpp"

namespace catlas::detail {

/// Maximal [k0, k1] with the robot at one state throughout, k1 > k0 + 1,
/// longest first.
std::vector<std::pair<int, int>> idle_stretches(const ExploreContext& ctx,
                                                const RobotRoute& rp);

/// The windows a walk may replace: between two of the route's events
/// (k = 0, K, the ends of its waits, its shipments' departures and
/// arrivals) and inside every wait (to or from each of its steps), with no
/// shipment departing inside and at least two steps of slack; most slack
/// first.
std::vector<Window> windows(const ExploreContext& ctx, const RobotRoute& rp);

/// The idle-stretch pass: each maximal wait of each robot (longest first)
/// replaced once by a ratio walk, kept by GainRule::kRaises ("stretch").
/// Whether the plan changed.
bool improve_stretches(Schedule& plan, AcceptStep& step);

/// One accepted change of robot j's route: the first window (most slack
/// first) whose walk (ratio, gain, beam) passes GainRule::kRaises
/// ("window/ratio", "window/gain", "window/beam"); when none does, a
/// shifted detour (shift_detour). Whether the plan changed.
bool improve_robot(Schedule& plan, size_t j, AcceptStep& step);

}  // namespace catlas::detail
