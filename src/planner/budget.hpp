// The time of one planning round and the shares its stages get.
//
// Users: planner (candidates.hpp, exact_solve.hpp, graph_start.hpp,
// pinned_round.cpp, plan_round.cpp); tests: planner/test_pipeline.cpp.
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <utility>

#include "planner/deadline.hpp"

namespace catlas::detail {

/// Wall-clock seconds since `t0`.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

/// The round's time limit L (seconds), handed out once, and the log of what
/// stopped its searches (StopLog, shared by copies). The searches below the
/// exact solve stop on work budgets (SearchWork), with L as their safety
/// net: a solve of a candidate generator or of the bound is given what is
/// left of L (at least 1 s) beside its node limit. The exact solve gets
/// max(1, L − the time the round has taken so far (the build, the bound and
/// the candidates) − grace); an improver's solve max(1, L/10), but no
/// more than half of what is left of L + grace (grace = max(2 s, 5 % of L),
/// what a round may run past L), and at least 0.5 s. Past L no more
/// candidates are made and, with a start, the exact solve is skipped (the
/// log notes a cut by time). The clock starts when the budget is made.
class RoundBudget {
 public:
  explicit RoundBudget(double limit_s,
                       std::chrono::steady_clock::time_point start =
                           std::chrono::steady_clock::now(),
                       std::function<bool()> stop = {})
      : limit_s_(limit_s),
        start_(start),
        end_(Deadline(start, std::move(stop)).earlier_by(-limit_s)),
        log_(std::make_shared<StopLog>()) {}

  /// L after the start (and the stop request): the build and the searches
  /// stop there.
  const Deadline& end() const { return end_; }
  /// L + grace after the start: past it the improvers after the exact
  /// solve are left out.
  Deadline hard_end() const { return end_.earlier_by(-grace_s()); }

  double limit_s() const { return limit_s_; }
  /// Seconds since the budget was made.
  double elapsed_s() const { return seconds_since(start_); }
  /// The safety net of one solve inside a candidate generator or of the
  /// bound (which stop at their node limits): what is left of L, at least
  /// 1 s.
  double candidate_solve_s() const { return std::max(1.0, left_s()); }
  /// A search's budget of `units`, with L (and the stop request) as its
  /// safety net, reporting to the round's log.
  WorkBudget work(long long units) const {
    return WorkBudget(units, end_, log_.get());
  }
  /// What stopped the round's searches so far.
  StopLog& log() const { return *log_; }
  /// One solve inside an improver.
  double improver_solve_s() const {
    const double left = limit_s_ + grace_s() - elapsed_s();
    return std::max(0.5, std::min(std::max(1.0, limit_s_ / 10), left / 2));
  }
  /// How far past L a round may run: max(2 s, 5 % of L).
  double grace_s() const { return std::max(2.0, 0.05 * limit_s_); }
  /// Whether the limit L has passed (or a stop was requested); the log
  /// notes a cut by time when it has.
  bool expired() const {
    if (!end_.passed()) return false;
    log_->note(SearchStop::kTime);
    return true;
  }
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
  std::shared_ptr<StopLog> log_;
};

/// The work budgets of a round's searches, from the size of its problem
/// (R robots, T tasks, horizon K; docs/planner.md, "Work budgets"), never
/// from the clock: the same scenario, stocks and Ω give the same searches
/// on every machine.
struct SearchWork {
  SearchWork(int robots, int tasks, int horizon) {
    const long long r = std::max(1, robots), t = std::max(1, tasks);
    const long long k = std::max(1, horizon);
    window_moves = kWindowMovesPerRobotStep * r * (k + 1);
    variant_moves = kVariantWindows * window_moves;
    start_search_moves = kStartSearchWindows * window_moves * (t + 1);
    candidate_nodes = kCandidateNodesPerRobotTask * r * t;
    repair_nodes = kRepairNodesPerRobotTask * r * t;
    robots_ = r;
  }
  /// The window search of the start (improving the best candidate):
  /// kWindowMovesPerRobotStep·R·(K + 1) moves.
  long long window_moves = 0;
  /// The earlier-starts search, its candidates, windows, kicks and route
  /// searches: kStartSearchWindows·(T + 1) window searches' worth.
  long long start_search_moves = 0;
  /// One variant of the earlier-starts search (its candidates and their
  /// window searches with the kicks), each variant its own:
  /// kVariantWindows window searches' worth.
  long long variant_moves = 0;
  /// CBC's nodes in one candidate's fixed-flow solve:
  /// kCandidateNodesPerRobotTask·R·T.
  long long candidate_nodes = 0;
  /// CBC's nodes in the exact solve of a repair's pinned round:
  /// kRepairNodesPerRobotTask·R·T (repair_nodes_for caps it by the model's
  /// size).
  long long repair_nodes = 0;

  /// The node budget of a pinned round's exact solve on a model of
  /// `columns` columns: repair_nodes, but at most kRepairColumnNodes /
  /// columns (a node of a model of n columns counts n: its LP re-solves
  /// grow with the model), and at least 1.
  long long repair_nodes_for(long long columns) const {
    return capped_by_columns(repair_nodes, columns);
  }

  /// A node budget `nodes` on a model of `columns` columns capped as the
  /// repair rounds' are: min(nodes, kRepairColumnNodes / columns), at
  /// least 1.
  static long long capped_by_columns(long long nodes, long long columns) {
    const long long cap = kRepairColumnNodes / std::max(1LL, columns);
    return std::max(1LL, std::min(nodes, cap));
  }

  /// The window search of the start on the graph when it is the round's
  /// result (a model above the memory limit): each move's walk reads every
  /// state, so its moves are window_moves capped at kGraphStateMoves / Q,
  /// and at least R.
  long long graph_window_moves(int states) const {
    const long long cap = kGraphStateMoves / std::max(1, states);
    return std::max(robots_, std::min(window_moves, cap));
  }

  static constexpr long long kWindowMovesPerRobotStep = 100;
  static constexpr long long kGraphStateMoves = 10000000;
  static constexpr long long kStartSearchWindows = 4;
  static constexpr long long kVariantWindows = 10;
  static constexpr long long kCandidateNodesPerRobotTask = 100;
  static constexpr long long kRepairNodesPerRobotTask = 2;
  static constexpr long long kRepairColumnNodes = 200000;

 private:
  long long robots_ = 1;
};

}  // namespace catlas::detail
