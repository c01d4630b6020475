// The time of one planning round and the shares its stages get.
#pragma once

#include <algorithm>
#include <chrono>

namespace catlas {

/// Wall-clock seconds since `t0`.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

/// The round's time limit L (seconds), handed out once: every solve of a
/// candidate generator gets max(1, L/10), the earlier-starts search
/// max(1, L/2) in all; the exact solve gets max(1, L −
/// the time the round has taken so far: the build, the bound and the
/// candidates); an improver's solve max(1, L/10), but no
/// more than half of what is left of L + grace (grace = max(2 s, 5 % of L),
/// what a round may run past L), and at least 0.5 s. Past L no more
/// candidates are made and, with a start, the exact solve is skipped. The
/// clock starts when the budget is made.
class RoundBudget {
 public:
  explicit RoundBudget(double limit_s,
                       std::chrono::steady_clock::time_point start =
                           std::chrono::steady_clock::now())
      : limit_s_(limit_s), start_(start) {}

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
  /// Whether the limit L has passed.
  bool expired() const { return elapsed_s() >= limit_s_; }
  /// The exact solve: what is left of L less half the grace (kept for what
  /// follows the solve: CBC's own wind-down, the margin LP, decoding and the
  /// checks), at least one second.
  double exact_solve_s() const {
    return std::max(1.0, limit_s_ - grace_s() / 2 - elapsed_s());
  }

 private:
  double limit_s_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace catlas
