// The stops of a stretch of a route: the states where its shipments change
// the stock, which a walk that replaces the stretch must still do (the
// reroutes' beam and the exact route search).
//
// Users (besides stops.cpp, which defines it): planner/explore (beam.hpp,
// reroute.cpp, route_search.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "catlas/environment.hpp"
#include "catlas/error.hpp"
#include "plan/schedule.hpp"
#include "planner/explore/context.hpp"

namespace catlas::detail {

/// A state where robot j's shipments in a window change the stock: `net`
/// (by resource) is what the robot leaves there, negative where it takes.
/// A stop that leaves anything must be done by `latest`: the last step the
/// route arrived there, or later while the plan's stock there, less what
/// the stop leaves, stays non-negative; one that takes anything not before
/// `earliest`: the first step the route left it, or earlier while the
/// stock there already holds what it takes.
struct Stop {
  int q = -1;
  std::vector<double> net;
  int latest = 0;
  int earliest = 0;
};

/// A move of a walk that does stops: its stretch (the exact route's; 0 for
/// the beam), edge, departure step and the stretch's stops done before it.
struct Move {
  size_t part = 0;
  int edge = -1, t = 0;
  unsigned done = 0;
};

/// The travel times from every state to each of a stretch's stops (the
/// stops' columns of the distances, read once).
struct StopTimes {
  StopTimes(const Distances& dist, const std::vector<Stop>& stops) {
    for (const Stop& s : stops) {
      to.push_back(dist.to(s.q));
      at.push_back(s.q);
    }
  }
  std::vector<TravelTimes> to;  ///< to[s](q): d(q, stop s)
  std::vector<int> at;          ///< stop s's state
};

/// The least time from `at` through the stops not in `done` (in any
/// order) and then `back(q)` from the last one q; kUnreachable when none.
/// (At most ExploreTuning::kMaxStops stops, which stops_of keeps to: no
/// allocation, the searches call it for every edge they try.)
template <class Back>
int time_through(const StopTimes& stops, unsigned done, int at, Back back) {
  std::array<int, ExploreTuning::kMaxStops> left{};
  size_t n = 0;
  CATLAS_CHECK(stops.at.size() <= left.size(), "time_through: too many stops");
  for (size_t s = 0; s < stops.at.size(); ++s)
    if (!(done >> s & 1u)) left[n++] = static_cast<int>(s);
  int best = kUnreachable;
  do {
    int t = 0, q = at;
    for (size_t k = 0; k < n; ++k) {
      const int s = left[k];
      t += stops.to[s](q);
      q = stops.at[s];
      if (t >= kUnreachable) break;
    }
    const int rest = back(q);
    if (t < kUnreachable && rest < kUnreachable)
      best = std::min(best, t + rest);
  } while (std::next_permutation(left.begin(), left.begin() + n));
  return best;
}

/// What the robot carries after the stops in `done`: minus their nets.
std::vector<double> cargo(const Scenario& sc, const std::vector<Stop>& stops,
                          unsigned done);

/// Route rp's shipments departing in [k0, k1) replaced by those of the
/// walk's `moves` that carry a load (what the robot has after the stops
/// done before each, cargo), none along a self-loop (a waiting robot's load
/// lies in the state's stock); the shipments sorted by departure.
void rewrite_shipments(const ExploreContext& ctx, RobotRoute& rp, int k0,
                       int k1, const std::vector<Stop>& stops,
                       const std::vector<Move>& moves);

/// Whether robot class g can do stop s at step t after the stops `done`:
/// it carries what it leaves, can take along what it takes, in time.
bool can_do(const Scenario& sc, const std::vector<Stop>& stops, unsigned done,
            size_t s, int t, int g);

/// The stock of each resource the plan leaves at state q after each step
/// k = 0..K (out[k][h]): the stock relied on, each arrival added at its
/// step, each claim's credit times its request taken where q is in its
/// region, each shipment taken whole at its departure.
std::vector<std::vector<double>> leftovers_at(const ExploreContext& ctx,
                                              const Schedule& plan, int q);

/// The stops of robot j's shipments departing in [k0, k1): by state, what
/// they leave minus what they take, their times from the stock `plan`
/// leaves there. nullopt when one arrives after k1 or there are more than
/// ExploreTuning::kMaxStops.
std::optional<std::vector<Stop>> stops_of(const ExploreContext& ctx,
                                          const Schedule& plan, size_t j,
                                          int k0, int k1);

}  // namespace catlas::detail
