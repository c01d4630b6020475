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
/// candidate generator and of an improver gets max(1, L/10); the exact solve
/// gets max(1, L − the time the candidates took). The clock starts when the
/// budget is made.
class RoundBudget {
 public:
  explicit RoundBudget(double limit_s)
      : limit_s_(limit_s), start_(std::chrono::steady_clock::now()) {}

  double limit_s() const { return limit_s_; }
  /// Seconds since the budget was made.
  double elapsed_s() const { return seconds_since(start_); }
  /// One solve inside a candidate generator.
  double candidate_solve_s() const { return std::max(1.0, limit_s_ / 10); }
  /// One solve inside an improver.
  double improver_solve_s() const { return std::max(1.0, limit_s_ / 10); }
  /// The exact solve, after the candidates took `candidates_s`.
  double exact_solve_s(double candidates_s) const {
    return std::max(1.0, limit_s_ - candidates_s);
  }

 private:
  double limit_s_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace catlas
