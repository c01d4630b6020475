// The walks a search writes into a window of a route: greedy ones through
// the states that add the most Ω, and the straight way back.
//
// Users (besides walks.cpp, which defines it): planner/explore (beam.hpp,
// detours.cpp, local_search.cpp, windows.hpp).
#pragma once

#include <cstddef>
#include <vector>

#include "plan/schedule.hpp"
#include "planner/explore/context.hpp"

namespace catlas::detail {

/// A stretch of a robot's route a walk may replace.
struct Window {
  int k0 = 0, k1 = 0;  ///< the robot is at states at both
  bool open = false;   ///< k1 = K: end at any state where it can wait
  int slack = 0;       ///< time beyond the shortest way from k0's to k1's
};

/// Walk strategies: most Ω per unit of time, or most Ω per target (both
/// greedy, to a target along a shortest path), or the beam over walks
/// (beam_walk).
enum class Strategy { kRatio, kGain, kBeam };

/// Replaces robot j's steps over window w by a greedy walk from its state
/// at k0 that is back at its state at k1 (or, open, ends where it can
/// wait) and waits there until k1. False when there is no walk.
bool walk(const ExploreContext& ctx, Schedule& plan, size_t j, const Window& w,
          Strategy strategy);

/// Moves from `at` to v along a shortest path, marking what a class-g robot
/// sees in `seen` and appending the edges to `edges`.
void go(const ExploreContext& ctx, int& at, int v, int& t,
        std::vector<int>& edges, std::vector<char>& seen, int g);

/// Robot j's steps over window w replaced by a shortest path from its
/// state at k0 to its state at k1 (open: it stays at k0's state), then a
/// wait until k1. False when that cannot be written.
bool straight(const ExploreContext& ctx, Schedule& plan, size_t j,
              const Window& w);

}  // namespace catlas::detail
