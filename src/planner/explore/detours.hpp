// The shifted detours: a later wait pays for a walk earlier in the route.
//
// Users (besides detours.cpp, which defines it): planner/explore (windows.cpp).
#pragma once

#include <cstddef>

#include "plan/schedule.hpp"
#include "planner/explore/accept.hpp"

namespace catlas::detail {

/// A detour from an earlier state paid for by a later wait: the robot
/// waits Δ ≤ ExploreTuning::kMaxShift steps at its state of step k0
/// (everything it does from k0 to the start s of a later wait, shipments
/// included, Δ steps later; the wait Δ shorter), and the Δ steps become a
/// walk back to that state; a loop of the route (out from a state and back)
/// counts as a wait there. The first detour that GainRule::kRaises keeps
/// ("detour"). Whether the plan changed.
bool shift_detour(Schedule& plan, size_t j, AcceptStep& step);

}  // namespace catlas::detail
