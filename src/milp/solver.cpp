// What every backend shares: the status names and the factory make_solver,
// with the test-only fault hook (docs/cbc.md, "The fault hook").
#include "catlas/solver.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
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

 private:
  std::unique_ptr<MilpSolver> inner_;
};

}  // namespace

std::unique_ptr<MilpSolver> make_solver(const SolverOptions& options) {
  std::unique_ptr<MilpSolver> solver = make_cbc_solver();
  if (const char* fault = std::getenv(kFaultVariable); fault && *fault)
    solver = std::make_unique<FaultySolver>(std::move(solver),
                                            parse_fault(fault), fault);
  if (options.isolate) return make_isolated_solver(std::move(solver));
  return std::make_unique<CatchingSolver>(std::move(solver));
}

}  // namespace catlas
