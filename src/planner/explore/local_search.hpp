// The window search's passes over the robots, and the kicks that undo a
// robot's walks for the others to search again.
//
// Users (besides local_search.cpp, which defines it): planner/explore
// (explore.cpp).
#pragma once

#include <cstddef>

#include "plan/schedule.hpp"
#include "planner/explore/accept.hpp"

namespace catlas::detail {

/// Passes over the robots (at most ExploreTuning::kPasses), each robot
/// changed by improve_robot at most kChangesPerRobot times, until a pass
/// changes nothing. Whether the plan changed.
bool window_passes(Schedule& plan, AcceptStep& step);

/// The passes of window_passes, robot `last` after the others in each
/// pass, stopping also once the work is spent. Whether the plan changed.
bool local_search(Schedule& plan, AcceptStep& step, size_t last);

/// The kicks, once the passes change nothing: for each robot j and each of
/// its kKicks windows of most slack, its walk there is undone (straight),
/// the others' routes searched again with j's last (a rule whose floors
/// are the kicked plan's own), and the result kept by GainRule::kRaises
/// ("kick"). Other robots can then take what j saw there, and j goes
/// elsewhere. A kept kick can change robot j's route too (the local search
/// moves every robot), so j's windows are made again from the new plan
/// after it. The moves of a kicked plan's local search are counted when the
/// kick is kept. Whether the plan changed.
bool kick(Schedule& plan, AcceptStep& step);

}  // namespace catlas::detail
