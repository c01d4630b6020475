// The time of one planning round and the shares its stages get.
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <utility>

#include "planner/deadline.hpp"

namespace catlas {

/// Wall-clock seconds since `t0`.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

/// The round's time limit L (seconds), handed out once: every solve of a
/// candidate generator gets max(1, L/10), the earlier-starts search
/// max(1, L/2) in all; the exact solve gets max(1, L −
/// the time the round has taken so far (the build, the bound and the
/// candidates) − grace); an improver's solve max(1, L/10), but no
/// more than half of what is left of L + grace (grace = max(2 s, 5 % of L),
/// what a round may run past L), and at least 0.5 s. Past L no more
/// candidates are made and, with a start, the exact solve is skipped. The
/// clock starts when the budget is made.
class RoundBudget {
 public:
  explicit RoundBudget(double limit_s,
                       std::chrono::steady_clock::time_point start =
                           std::chrono::steady_clock::now(),
                       std::function<bool()> stop = {})
      : limit_s_(limit_s),
        start_(start),
        end_(Deadline(start, std::move(stop)).earlier_by(-limit_s)) {}

  /// L after the start (and the stop request): the build and the searches
  /// stop there.
  const Deadline& end() const { return end_; }
  /// L + grace after the start: past it the improvers after the exact
  /// solve are left out.
  Deadline hard_end() const { return end_.earlier_by(-grace_s()); }

  double limit_s() const { return limit_s_; }
  /// Seconds since the budget was made.
  double elapsed_s() const { return seconds_since(start_); }
  /// One solve inside a candidate generator.
  double candidate_solve_s() const { return std::max(1.0, limit_s_ / 10); }
  /// The earlier-starts search of the start, all its solves and walks:
  /// max(1, L/2). (It runs only when exploration is all that keeps the start
  /// from the ceiling, where CBC's bound is that ceiling and its search
  /// rarely moves.)
  double start_search_s() const { return std::max(1.0, limit_s_ / 2); }
  /// One solve inside an improver.
  double improver_solve_s() const {
    const double left = limit_s_ + grace_s() - elapsed_s();
    return std::max(0.5, std::min(std::max(1.0, limit_s_ / 10), left / 2));
  }
  /// How far past L a round may run: max(2 s, 5 % of L).
  double grace_s() const { return std::max(2.0, 0.05 * limit_s_); }
  /// Whether the limit L has passed (or a stop was requested).
  bool expired() const { return end_.passed(); }
  /// Seconds left of L (0 once it has passed).
  double left_s() const { return end_.left_s(); }
  /// A stage's share, but no more than what is left of L (at least
  /// `floor` seconds, the least a solve is given).
  double capped(double share, double floor = 0.05) const {
    return std::max(floor, std::min(share, left_s()));
  }
  /// The exact solve: what is left of L less the grace (kept for what
  /// follows the solve: CBC's own wind-down, which took 1.8 s on a model of
  /// 5.6·10⁶ columns, handing its result back, the margin LP, decoding and
  /// the checks), at least one second.
  /// A model of `columns` columns also keeps kWindDownPerColumn seconds a
  /// column: CBC's wind-down past its limit grows with the model (1.8 s at
  /// 5.6·10⁶ columns, 3.1 s at 9.7·10⁶).
  double exact_solve_s(long long columns = 0) const {
    const double wind_down = kWindDownPerColumn * static_cast<double>(columns);
    return std::max(1.0, limit_s_ - grace_s() - wind_down - elapsed_s());
  }
  static constexpr double kWindDownPerColumn = 0.35e-6;

 private:
  double limit_s_;
  std::chrono::steady_clock::time_point start_;
  Deadline end_;
};

}  // namespace catlas
