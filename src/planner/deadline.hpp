// When a stage of a round must stop: a point on the steady clock and a stop
// request (Ctrl-C), handed down from plan_round to every stage of the round
// (the build included) as OMPL's PlannerTerminationCondition is handed to a
// planner; and a search's budget of work (WorkBudget), counted in the units
// the search does, with such a Deadline as its safety net.
//
// Users: planner (budget.hpp, encoder.hpp, encoder/builder.hpp,
// explore/accept.hpp, explore/explore.hpp, improve.hpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <limits>
#include <utility>

namespace catlas::detail {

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

/// Why searches stopped before they were done, the most telling kept: a cut
/// by the time limit (or a stop request) over a stop at a work budget.
enum class SearchStop { kNone, kWork, kTime };

/// What stopped the searches of one round (shared by its WorkBudgets).
class StopLog {
 public:
  void note(SearchStop s) {
    if (static_cast<int>(s) > static_cast<int>(worst_)) worst_ = s;
  }
  SearchStop worst() const { return worst_; }
  /// Back to `s` (an earlier worst()): for a solve whose node limit is what
  /// it is asked for, not a budget (the until cases' whole search).
  void reset_to(SearchStop s) { worst_ = s; }

 private:
  SearchStop worst_ = SearchStop::kNone;
};

/// A search's budget: `units` of the work it counts (moves tried, nodes),
/// spent one call at a time, so that where it stops depends on the model
/// and not on the machine's speed; the Deadline `net` stops it too (the
/// round's time limit, a stop request), and `log` (when not null) learns
/// which of the two stopped it.
class WorkBudget {
 public:
  /// Unlimited work and time.
  WorkBudget() = default;
  explicit WorkBudget(long long units, Deadline net = {},
                      StopLog* log = nullptr)
      : units_(std::max(0LL, units)), net_(std::move(net)), log_(log) {}

  /// Spends `n` units; false (from then on) once the budget was spent before
  /// this call or the net has passed.
  bool spend(long long n = 1) {
    if (stopped_ != SearchStop::kNone) return false;
    if (used_ >= units_) {
      stop(SearchStop::kWork);
      return false;
    }
    if (net_.passed()) {
      stop(SearchStop::kTime);
      return false;
    }
    used_ += n;
    return true;
  }
  /// A budget of at most `units` of what is left, with the same net and log;
  /// what it spends is this one's to take back (absorb).
  WorkBudget part(long long units) const {
    return WorkBudget(std::min(units, left()), net_, log_);
  }
  /// A budget of `units` beside this one (not taken from what is left), with
  /// the same net and log.
  WorkBudget sibling(long long units) const {
    return WorkBudget(units, net_, log_);
  }
  /// Takes the units `part` spent (and its stop by the net) as spent here.
  void absorb(const WorkBudget& part) {
    used_ = std::min(units_, used_ + part.used_);
    if (part.stopped_ == SearchStop::kTime) stop(SearchStop::kTime);
  }
  long long units() const { return units_; }
  long long used() const { return used_; }
  long long left() const { return std::max(0LL, units_ - used_); }
  /// What stopped it (kNone while it may go on).
  SearchStop stopped() const { return stopped_; }
  const Deadline& net() const { return net_; }

 private:
  void stop(SearchStop why) {
    stopped_ = why;
    if (log_) log_->note(why);
  }
  long long units_ = std::numeric_limits<long long>::max();
  long long used_ = 0;
  Deadline net_;
  StopLog* log_ = nullptr;
  SearchStop stopped_ = SearchStop::kNone;
};

/// Thrown by a stage that stopped at its deadline without a result (the
/// build of the model); plan_round catches it and reports the round.
struct DeadlinePassed : std::exception {
  explicit DeadlinePassed(const char* stage) : stage_(stage) {}
  const char* what() const noexcept override { return stage_; }

 private:
  const char* stage_;
};

}  // namespace catlas::detail
