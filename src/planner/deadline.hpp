// When a stage of a round must stop: a point on the steady clock and a stop
// request (Ctrl-C), handed down from plan_round to every stage of the round
// (the build included) as OMPL's PlannerTerminationCondition is handed to a
// planner. Users: planner.
#pragma once

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <utility>

namespace catlas {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never passes (and no stop request).
  Deadline() = default;
  Deadline(Clock::time_point at, std::function<bool()> stop = {})
      : at_(at), stop_(std::move(stop)) {}
  /// `seconds` from now.
  static Deadline in(double seconds, std::function<bool()> stop = {}) {
    return Deadline(Clock::now() + duration(seconds), std::move(stop));
  }

  /// The time is up, or a stop was requested.
  bool passed() const { return Clock::now() >= at_ || (stop_ && stop_()); }
  /// Seconds left (0 once the time is up; a stop request does not count).
  double left_s() const {
    return std::max(0.0,
                    std::chrono::duration<double>(at_ - Clock::now()).count());
  }
  /// `seconds` earlier (or later, for a negative value).
  Deadline earlier_by(double seconds) const {
    return Deadline(at_ - duration(seconds), stop_);
  }
  /// The earlier of the two, with this one's stop request.
  Deadline at_most(const Deadline& other) const {
    return Deadline(std::min(at_, other.at_), stop_);
  }
  Clock::time_point at() const { return at_; }

 private:
  static Clock::duration duration(double seconds) {
    // Within a clock's range: an "infinite" limit is far in the future.
    seconds = std::clamp(seconds, -1e9, 1e9);
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(seconds));
  }
  Clock::time_point at_ = Clock::time_point::max();
  std::function<bool()> stop_;
};

/// Thrown by a stage that stopped at its deadline without a result (the
/// build of the model); plan_round catches it and reports the round.
struct DeadlinePassed : std::exception {
  explicit DeadlinePassed(const char* stage) : stage_(stage) {}
  const char* what() const noexcept override { return stage_; }

 private:
  const char* stage_;
};

}  // namespace catlas
