// The solver interface (CBC behind it; no Coin header here).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "catlas/milp.hpp"

namespace catlas {

/// What the solver achieved.
enum class SolveStatus {
  kOptimal,            ///< proven optimal (within the gap)
  kFeasible,           ///< stopped at a limit with an incumbent
  kInfeasible,         ///< proven infeasible
  kUnbounded,          ///< LP relaxation unbounded
  kNoSolutionAtLimit,  ///< stopped at a limit, no incumbent
  /// The solver failed: it crashed (an assertion, abort or segfault in its
  /// process), threw, or returned a solution that breaks the model;
  /// `SolveResult::message` says why.
  kSolverFailed,
  kError = kSolverFailed,  ///< the former name of kSolverFailed
};
/// "optimal", "feasible", "infeasible", "unbounded", "no_solution",
/// "solver_failed".
const char* to_string(SolveStatus s);
/// Whether `values` hold a usable solution.
inline bool has_solution(SolveStatus s) {
  return s == SolveStatus::kOptimal || s == SolveStatus::kFeasible;
}

/// Whether the solver may presolve (CBC: preprocess) the model.
enum class Presolve {
  kAuto,  ///< the solver's default
  kOff,   ///< solve the model as given
};

struct SolverOptions {
  double time_limit_s = 60;  ///< wall-clock seconds
  double mip_gap = 1e-3;     ///< relative gap
  int threads = 1;
  bool log = false;           ///< solver log to stderr
  bool deterministic = true;  ///< deterministic parallel mode when threads > 1
  std::vector<double> mip_start;  ///< full assignment or empty
  Presolve presolve = Presolve::kAuto;
  /// make_solver: run every solve in a child process, so that a crash inside
  /// the solver fails that solve instead of the caller (docs/cbc.md).
  bool isolate = true;
  /// Polled during an isolated solve (every 0.1 s): true stops it, with no
  /// solution (kNoSolutionAtLimit). Empty: never.
  std::function<bool()> stop_requested;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kSolverFailed;
  double objective = 0;   ///< of the incumbent, offset included
  double best_bound = 0;  ///< offset included
  double gap = 0;         ///< relative gap reported
  long long nodes = 0;
  double seconds = 0;          ///< wall time of the solve
  std::vector<double> values;  ///< one per variable when has_solution
  std::string message;         ///< why, when the solver failed or stopped early
};

/// A MILP solver backend.
class MilpSolver {
 public:
  virtual ~MilpSolver() = default;
  virtual std::string name() const = 0;
  virtual SolveResult solve(const MilpModel& model,
                            const SolverOptions& options) = 0;
};

/// COIN-OR CBC through its driver (CbcMain1), in the caller's process.
/// Solves are serialised by a process-wide mutex: CBC's driver keeps global
/// state.
std::unique_ptr<MilpSolver> make_cbc_solver();

/// `inner` with every solve run in a child process (a fork of the caller,
/// which shares the model without copying it; the result comes back through
/// a pipe). A child that dies by a signal (an assertion, abort, segfault),
/// exits without a result or throws gives a kSolverFailed result whose
/// message names the signal and the solver's last line of output; a child
/// still running max(2 s, 5 %) past the time limit, or one stopped by
/// `stop_requested`, is killed (kNoSolutionAtLimit). Where no child can be
/// made (fork fails), the solve runs in the caller's process.
std::unique_ptr<MilpSolver> make_isolated_solver(
    std::unique_ptr<MilpSolver> inner);

/// The solver catlas plans with: CBC, isolated (make_isolated_solver) when
/// `options.isolate`. For tests only, the environment variable
/// CATLAS_TEST_SOLVER_FAULT makes solves fail on purpose inside the solver
/// (docs/cbc.md, "The fault hook").
std::unique_ptr<MilpSolver> make_solver(const SolverOptions& options);

}  // namespace catlas
