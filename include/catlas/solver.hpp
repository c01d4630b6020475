// The solver interface (CBC behind it; no Coin header here).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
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
  /// make_solver: the backend's id ("cbc", "cbc-program"; available_solvers).
  std::string backend = "cbc";
  double time_limit_s = 60;  ///< wall-clock seconds
  /// Branch-and-bound nodes, a stop that does not depend on the machine's
  /// speed (-1: no limit).
  long long node_limit = -1;
  double mip_gap = 1e-3;  ///< relative gap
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
  /// Stopped by the time limit or a stop request (kFeasible or
  /// kNoSolutionAtLimit); false for a stop at the node limit.
  bool time_cut = false;
};

/// New bounds of one column: lb ≤ x_column ≤ ub.
struct BoundChange {
  int column = 0;
  double lb = 0;
  double ub = 0;
};
using BoundChanges = std::vector<BoundChange>;

/// A MILP solver: a backend (SolverBackend), or a wrapper around one (the
/// isolation of make_isolated_solver, a test's recorder).
class MilpSolver {
 public:
  virtual ~MilpSolver() = default;
  /// The backend's id (what make_backend takes).
  virtual std::string name() const = 0;
  virtual SolveResult solve(const MilpModel& model,
                            const SolverOptions& options) = 0;
  /// The optimum of the LP relaxation of `model` (integrality dropped,
  /// offset included) with each of `changes` applied alone to its column
  /// bounds, in `options.time_limit_s` for them all: out[i] for changes[i],
  /// −∞ (maximising; +∞ minimising) where those bounds leave the LP
  /// infeasible. nullopt when the solver does not offer it (the default),
  /// the LP of the model itself is not solved to optimality, or the time
  /// runs out. A backend may solve the LPs one after the other from the
  /// last one's basis (CBC's: docs/cbc.md, "LP bounds under bound changes").
  virtual std::optional<std::vector<double>> relaxation_bounds(
      const MilpModel& model, const std::vector<BoundChanges>& changes,
      const SolverOptions& options) {
    (void)model;
    (void)changes;
    (void)options;
    return std::nullopt;
  }
};

/// A solver backend. `solve` is the same for every backend (Drake's
/// SolverBase::Solve around DoSolve): it checks the options (time limit > 0,
/// gap >= 0, a start of the model's size), substitutes the fixed columns
/// (lb = ub) out of the model, hands the rest to `do_solve`, and checks what
/// comes back: a solution breaking a bound, row or integrality by more than
/// 1e-5 is solved again with Presolve::kOff, and if that one breaks the
/// model too the solve fails (kSolverFailed), so that no broken solution is
/// handed on. An exception out of `do_solve` fails the solve with its
/// message; `seconds` is the solve's wall time.
class SolverBackend : public MilpSolver {
 public:
  SolveResult solve(const MilpModel& model, const SolverOptions& options) final;

 protected:
  using Clock = std::chrono::steady_clock;
  /// Solves `model` (no fixed column; `options.mip_start` of its size or
  /// empty) by `end` (the solve's start + its time limit): status, values
  /// (one per column), objective and bound in the model's terms (offset
  /// included), gap (relative_gap of docs/cbc.md) and nodes.
  virtual SolveResult do_solve(const MilpModel& model,
                               const SolverOptions& options,
                               Clock::time_point end) = 0;
  /// For do_solve: integer columns within 1e-6 of an integer are snapped to
  /// it, and the objective is computed from the model.
  static void snap_and_score(const MilpModel& model, SolveResult& result);
};

/// COIN-OR CBC through its driver (CbcMain1), in the caller's process.
/// Solves are serialised by a process-wide mutex: CBC's driver keeps global
/// state. Id "cbc".
std::unique_ptr<MilpSolver> make_cbc_solver();

/// A command-line solver through model files: the model is written as MPS
/// (write_mps) into a temporary folder, `program` (CBC's `cbc`, by default
/// found on PATH) solves it with its time limit and gap, and its solution
/// file is read back. It proves no bound of its own (an optimum's bound is
/// its objective; a stop at the limit has an unknown bound) and takes no
/// start. Id "cbc-program".
std::unique_ptr<MilpSolver> make_cbc_program_solver(
    std::string program = "cbc");

/// The ids of the backends this build can make: "cbc", and "cbc-program"
/// when the `cbc` program is on PATH.
std::vector<std::string> available_solvers();

/// The backend of that id; InputError "solver.unknown" naming the
/// available ones for any other.
std::unique_ptr<MilpSolver> make_backend(std::string_view id);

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

/// The solver catlas plans with: make_backend(options.backend), isolated
/// (make_isolated_solver) when `options.isolate`. For tests only, the
/// environment variable CATLAS_TEST_SOLVER_FAULT makes solves fail on purpose
/// inside the solver (docs/cbc.md, "The fault hook").
std::unique_ptr<MilpSolver> make_solver(const SolverOptions& options);

}  // namespace catlas
