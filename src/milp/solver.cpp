// What every backend shares: the status names and the factory make_solver,
// with the test-only fault hook (docs/cbc.md, "The fault hook").
#include "catlas/solver.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

#include "catlas/error.hpp"

namespace catlas {

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::kOptimal:
      return "optimal";
    case SolveStatus::kFeasible:
      return "feasible";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kUnbounded:
      return "unbounded";
    case SolveStatus::kNoSolutionAtLimit:
      return "no_solution";
    case SolveStatus::kSolverFailed:
      return "solver_failed";
  }
  return "solver_failed";
}

// ---- the template method of every backend ----------------------------------

namespace {

/// Largest row or bound violation accepted in a solution a backend returns.
constexpr double kSolutionTolerance = 1e-5;
constexpr double kIntegerSnap = 1e-6;

}  // namespace

void SolverBackend::snap_and_score(const MilpModel& model,
                                   SolveResult& result) {
  for (int j = 0; j < model.num_variables(); ++j) {
    double& x = result.values[j];
    if (model.variable(j).type != VarType::kContinuous &&
        std::abs(x - std::round(x)) <= kIntegerSnap)
      x = std::round(x) + 0.0;  // + 0.0 turns -0 into 0
  }
  result.objective = model.objective_value(result.values);
}

SolveResult SolverBackend::solve(const MilpModel& model,
                                 const SolverOptions& options) {
  const Clock::time_point begin = Clock::now();
  CATLAS_CHECK(options.time_limit_s > 0 && options.mip_gap >= 0,
               "bad solver options");
  CATLAS_CHECK(
      options.mip_start.empty() ||
          static_cast<int>(options.mip_start.size()) == model.num_variables(),
      "MIP start of the wrong size");
  const double limit = std::min(options.time_limit_s, 1e9);  // fits a clock
  const Clock::time_point end =
      begin + std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(limit));
  // Columns whose bounds fix them (lb == ub) are substituted out before the
  // backend sees the model: CBC's preprocessing aborted the process (an
  // assertion in OsiClpSolverInterface::crunch) on planner models with many
  // fixed columns, which the fixed-flow solves of the planner make.
  auto without_fixed = [&](const SolverOptions& o) {
    const int n = model.num_variables();
    bool any_fixed = false;
    for (int j = 0; j < n && !any_fixed; ++j)
      any_fixed = model.variable(j).lb == model.variable(j).ub;
    if (!any_fixed) return do_solve(model, o, end);
    std::vector<int> new_index(n, -1);
    MilpModel reduced;
    reduced.set_sense(model.sense());
    double offset = model.objective_offset();
    SolverOptions ro = o;
    ro.mip_start.clear();
    for (int j = 0; j < n; ++j) {
      const Variable& v = model.variable(j);
      if (v.lb == v.ub) {
        offset += v.obj * v.lb;
        continue;
      }
      new_index[j] = reduced.add_variable(v.name, v.type, v.lb, v.ub, v.obj);
      if (v.priority > 0) reduced.set_priority(new_index[j], v.priority);
      if (!o.mip_start.empty()) ro.mip_start.push_back(o.mip_start[j]);
    }
    reduced.set_objective_offset(offset);
    for (const Row& r : model.rows()) {
      LinExpr expr;
      double constant = 0;
      for (size_t i = 0; i < r.index.size(); ++i) {
        const int j = r.index[i];
        if (new_index[j] >= 0)
          expr.add(new_index[j], r.coef[i]);
        else
          constant += r.coef[i] * model.variable(j).lb;
      }
      reduced.add_row(r.name, expr, r.lo - constant, r.hi - constant);
    }
    SolveResult out = do_solve(reduced, ro, end);
    // (A model whose columns are all fixed reduces to none: its solution is
    // empty and still one.)
    if (!out.values.empty() || has_solution(out.status)) {
      std::vector<double> full(n);
      for (int j = 0; j < n; ++j)
        full[j] =
            new_index[j] >= 0 ? out.values[new_index[j]] : model.variable(j).lb;
      out.values = std::move(full);
    }
    return out;
  };
  SolveResult result;
  try {
    result = without_fixed(options);
    // CBC's preprocessing can return a "solution" that breaks rows of the
    // model (log: "Postprocessed model is infeasible - possible tolerance
    // issue"). Every solution is checked here; a broken one is solved again
    // without presolve, and never handed on.
    if (has_solution(result.status) &&
        model.max_violation(result.values) > kSolutionTolerance) {
      SolverOptions no_presolve = options;
      no_presolve.presolve = Presolve::kOff;
      result = without_fixed(no_presolve);
      if (has_solution(result.status) &&
          model.max_violation(result.values) > kSolutionTolerance) {
        const double violation = model.max_violation(result.values);
        result = SolveResult{};
        result.message = name() +
                         " returned a solution that violates the model by " +
                         std::to_string(violation) + ", also without presolve";
      }
    }
  } catch (const std::exception& e) {
    result = SolveResult{};
    result.message = name() + ": " + e.what();
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return result;
}

// ---- the fault hook
// -----------------------------------------------------------

namespace {

constexpr const char* kFaultVariable = "CATLAS_TEST_SOLVER_FAULT";

/// CATLAS_TEST_SOLVER_FAULT=KIND[@N[-]]: the N-th solve of the process since
/// the variable took this value (and
/// with "-" every later one; without @N every solve) fails inside the
/// solver: `abort` (as a failed assertion does), `segv`, `throw`, `exit`
/// (the process ends without a result) or `hang` (never returns, ignoring
/// its time limit).
struct Fault {
  enum Kind { kAbort, kSegv, kThrow, kExit, kHang } kind = kAbort;
  long first = 1;
  bool onwards = true;
};

Fault parse_fault(const std::string& text) {
  const auto bad = [&] {
    return InputError("solver.fault_hook",
                      SourceLocation{kFaultVariable, 0, 0, ""},
                      "'" + printable(text) +
                          "': expected abort, segv, throw, exit or hang, "
                          "optionally followed by @N (the N-th solve) or "
                          "@N- (the N-th and every later one)");
  };
  Fault f;
  const size_t at = text.find('@');
  const std::string kind = text.substr(0, at);
  if (kind == "abort") {
    f.kind = Fault::kAbort;
  } else if (kind == "segv") {
    f.kind = Fault::kSegv;
  } else if (kind == "throw") {
    f.kind = Fault::kThrow;
  } else if (kind == "exit") {
    f.kind = Fault::kExit;
  } else if (kind == "hang") {
    f.kind = Fault::kHang;
  } else {
    throw bad();
  }
  if (at == std::string::npos) return f;
  std::string n = text.substr(at + 1);
  f.onwards = !n.empty() && n.back() == '-';
  if (f.onwards) n.pop_back();
  if (n.empty() || n.size() > 9 ||
      n.find_first_not_of("0123456789") != std::string::npos)
    throw bad();
  f.first = std::stol(n);
  if (f.first < 1) throw bad();
  return f;
}

/// The solves of this process and of its isolated children since the
/// variable took its present value, counted in memory they share (a child's
/// solve counts for the parent).
std::atomic<long>& solve_counter(const std::string& value) {
  static std::atomic<long>* counter = [] {
    void* p = ::mmap(nullptr, sizeof(std::atomic<long>), PROT_READ | PROT_WRITE,
                     MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return new std::atomic<long>(0);
    return new (p) std::atomic<long>(0);
  }();
  static std::string counted;
  if (value != counted) {
    counted = value;
    counter->store(0);
  }
  return *counter;
}

class FaultySolver : public MilpSolver {
 public:
  // The counter is made here, in the caller's process, so that its
  // isolated children share it.
  FaultySolver(std::unique_ptr<MilpSolver> inner, Fault fault,
               const std::string& value)
      : inner_(std::move(inner)),
        fault_(fault),
        counter_(solve_counter(value)) {}
  std::string name() const override { return inner_->name(); }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    const long n = ++counter_;
    if (n == fault_.first || (fault_.onwards && n > fault_.first)) fail(n);
    return inner_->solve(model, options);
  }

  // (LP bounds are no solve: they pass through without a fault)
  std::optional<std::vector<double>> relaxation_bounds(
      const MilpModel& model, const std::vector<BoundChanges>& changes,
      const SolverOptions& options) override {
    return inner_->relaxation_bounds(model, changes, options);
  }

 private:
  [[noreturn]] void fail(long n) const {
    std::fprintf(stderr, "catlas: injected solver fault at solve %ld\n", n);
    std::fflush(stderr);
    switch (fault_.kind) {
      case Fault::kAbort:
        std::abort();
      case Fault::kSegv:
        std::raise(SIGSEGV);
        std::abort();
      case Fault::kThrow:
        throw std::runtime_error("injected solver fault at solve " +
                                 std::to_string(n));
      case Fault::kExit:
        ::_exit(9);
      case Fault::kHang:
        for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
    }
    std::abort();
  }
  std::unique_ptr<MilpSolver> inner_;
  Fault fault_;
  std::atomic<long>& counter_;
};

/// Exceptions out of the solver (Coin code throws CoinError; a bug may throw
/// anything) fail the solve, in the caller's process.
class CatchingSolver : public MilpSolver {
 public:
  explicit CatchingSolver(std::unique_ptr<MilpSolver> inner)
      : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    try {
      return inner_->solve(model, options);
    } catch (const std::exception& e) {
      SolveResult r;
      r.status = SolveStatus::kSolverFailed;
      r.message = std::string("the solver threw: ") + e.what();
      return r;
    }
  }
  std::optional<std::vector<double>> relaxation_bounds(
      const MilpModel& model, const std::vector<BoundChanges>& changes,
      const SolverOptions& options) override {
    try {
      return inner_->relaxation_bounds(model, changes, options);
    } catch (const std::exception&) {
      return std::nullopt;  // no bounds, as from a backend without them
    }
  }

 private:
  std::unique_ptr<MilpSolver> inner_;
};

}  // namespace

namespace {

/// Whether `program` is an executable file on PATH (or a path to one).
bool on_path(const std::string& program) {
  if (program.find('/') != std::string::npos)
    return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  size_t from = 0;
  while (from <= dirs.size()) {
    const size_t to = std::min(dirs.find(':', from), dirs.size());
    const std::string dir = dirs.substr(from, to - from);
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0)
      return true;
    from = to + 1;
  }
  return false;
}

}  // namespace

std::vector<std::string> available_solvers() {
  std::vector<std::string> out = {"cbc"};
  if (on_path("cbc")) out.push_back("cbc-program");
  return out;
}

std::unique_ptr<MilpSolver> make_backend(std::string_view id) {
  if (id == "cbc") return make_cbc_solver();
  if (id == "cbc-program") return make_cbc_program_solver();
  std::string known;
  for (const std::string& s : available_solvers())
    known += (known.empty() ? "" : ", ") + s;
  throw InputError("solver.unknown", SourceLocation{},
                   "unknown solver '" + printable(std::string(id)) +
                       "'; the solvers of this build: " + known);
}

std::unique_ptr<MilpSolver> make_solver(const SolverOptions& options) {
  std::unique_ptr<MilpSolver> solver = make_backend(options.backend);
  if (const char* fault = std::getenv(kFaultVariable); fault && *fault)
    solver = std::make_unique<FaultySolver>(std::move(solver),
                                            parse_fault(fault), fault);
  if (options.isolate) return make_isolated_solver(std::move(solver));
  return std::make_unique<CatchingSolver>(std::move(solver));
}

}  // namespace catlas
