// The solver interface (CBC behind it; no Coin header here).
#pragma once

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
  kError,              ///< the solver failed
};
/// "optimal", "feasible", "infeasible", "unbounded", "no_solution", "error".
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
};

struct SolveResult {
  SolveStatus status = SolveStatus::kError;
  double objective = 0;   ///< of the incumbent, offset included
  double best_bound = 0;  ///< offset included
  double gap = 0;         ///< relative gap reported
  long long nodes = 0;
  double seconds = 0;          ///< wall time of the solve
  std::vector<double> values;  ///< one per variable when has_solution
  std::string message;         ///< solver message on error
};

/// A MILP solver backend.
class MilpSolver {
 public:
  virtual ~MilpSolver() = default;
  virtual std::string name() const = 0;
  virtual SolveResult solve(const MilpModel& model,
                            const SolverOptions& options) = 0;
};

/// COIN-OR CBC through its driver (CbcMain1). Solves are serialised by a
/// process-wide mutex: CBC's driver keeps global state.
std::unique_ptr<MilpSolver> make_cbc_solver();

}  // namespace catlas
