// The CBC backend, driven through CBC's command-line driver (CbcMain1), which
// solves much better than a bare CbcModel::branchAndBound (cbc-notes.md).
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <CoinError.hpp>
#include <CoinFinite.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>

#include "catlas/solver.hpp"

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
    case SolveStatus::kError:
      return "error";
  }
  return "error";
}

namespace {

constexpr double kIntegerSnap = 1e-6;

// CBC spends much of its time handing memory back to the kernel. Keeping it
// (no trimming below 1 GiB, no mmap below 256 MiB) cut the CPU time of a
// fixed 40-node solve of a 10k-row flow model from 20.4 s to 14.9 s and from
// 15.3 s to 13.4 s (system time 2.0 -> 0.5 s); small models are unaffected.
// Done once, at the first solve.
void tune_malloc() {
#ifdef __GLIBC__
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  });
#endif
}

std::mutex& solve_mutex() {
  static std::mutex mutex;
  return mutex;
}

// CBC prints to stdout even with -log 0 in places; while alive, whatever is
// written to file descriptor 1 goes to stderr (the CLI's stdout stays clean).
class StdoutToStderr {
 public:
  StdoutToStderr() {
    flush();
    saved_ = dup(1);
    if (saved_ >= 0) dup2(2, 1);
  }
  ~StdoutToStderr() {
    flush();
    if (saved_ >= 0) {
      dup2(saved_, 1);
      close(saved_);
    }
  }
  StdoutToStderr(const StdoutToStderr&) = delete;
  StdoutToStderr& operator=(const StdoutToStderr&) = delete;

 private:
  static void flush() {
    std::cout.flush();
    std::fflush(stdout);
  }
  int saved_ = -1;
};

double to_coin(double v) {
  return v == kInf ? COIN_DBL_MAX : v == -kInf ? -COIN_DBL_MAX : v;
}

double from_coin(double v) { return v >= 1e50 ? kInf : v <= -1e50 ? -kInf : v; }

std::string arg(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The value a column that appears in no row takes in an optimum when the
// objective `cost` is minimised: the bound the cost pushes towards, else the
// point of its domain nearest 0. `ray`: that bound is infinite (the value is
// then the point nearest 0); `feasible`: an integer column has an integer
// within its bounds.
struct LoneColumn {
  double value = 0;
  bool ray = false;
  bool feasible = true;
};

LoneColumn lone_column(const Variable& v, double cost) {
  double lo = v.lb;
  double hi = v.ub;
  if (v.type != VarType::kContinuous) {
    lo = std::ceil(lo - kIntegerSnap);
    hi = std::floor(hi + kIntegerSnap);
    if (lo > hi) return {0, false, false};
  }
  LoneColumn out;
  double target = cost > 0 ? lo : cost < 0 ? hi : 0;
  out.ray = std::isinf(target);
  out.value = std::clamp(out.ray ? 0.0 : target, lo, hi);
  return out;
}

// The model as handed to CBC: rows in CSR without free or empty rows,
// infinities as COIN_DBL_MAX, the objective minimised.
struct CoinModel {
  std::vector<CoinBigIndex> start{0};
  std::vector<int> index;
  std::vector<double> value;
  std::vector<double> row_lo, row_hi;
  std::vector<double> col_lo, col_hi, cost;
};

int no_op_callback(CbcModel*, int) { return 0; }

// Runs CBC on `coin`; the caller fills objective, bound and gap.
SolveResult run_cbc(const MilpModel& model, const CoinModel& coin,
                    const std::vector<double>& start,
                    const SolverOptions& options) {
  const int n = model.num_variables();
  const int m = static_cast<int>(coin.row_lo.size());
  std::lock_guard<std::mutex> lock(solve_mutex());
  tune_malloc();
  StdoutToStderr redirect;
  SolveResult result;
  OsiClpSolverInterface solver;
  CoinPackedMatrix matrix(false, n, m, coin.start.back(), coin.value.data(),
                          coin.index.data(), coin.start.data(), nullptr);
  solver.loadProblem(matrix, coin.col_lo.data(), coin.col_hi.data(),
                     coin.cost.data(), coin.row_lo.data(), coin.row_hi.data());
  for (int j = 0; j < n; ++j)
    if (model.variable(j).type != VarType::kContinuous) solver.setInteger(j);
  // The MIP start goes by column name: give the columns plain unique names.
  std::vector<std::pair<std::string, double>> mip_start;
  for (size_t j = 0; j < start.size(); ++j) {
    std::string name = "C";
    name += std::to_string(j);
    solver.setColName(static_cast<int>(j), name);
    mip_start.emplace_back(std::move(name), start[j]);
  }

  CbcSolverUsefulData data;
  CbcModel cbc(solver);
  CbcMain0(cbc, data);
  if (!mip_start.empty()) cbc.setMIPStart(mip_start);
  int threads = std::max(1, options.threads);
  if (threads > 1 && options.deterministic) threads += 100;
  std::vector<std::string> args = {"catlas",
                                   "-log",
                                   options.log ? "1" : "0",
                                   "-timeMode",
                                   "elapsed",
                                   "-sec",
                                   arg(options.time_limit_s),
                                   "-ratioGap",
                                   arg(options.mip_gap)};
  if (threads > 1) {
    args.push_back("-threads");
    args.push_back(std::to_string(threads));
  }
  args.push_back("-solve");
  args.push_back("-quit");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  // The driver calls the callback on pure LPs: it must not be null.
  CbcMain1(static_cast<int>(argv.size()), argv.data(), cbc, no_op_callback,
           data);

  const double* x = cbc.bestSolution();
  if (x && cbc.getNumCols() != n) x = nullptr;  // never seen; be safe
  int status = cbc.status(), secondary = cbc.secondaryStatus();
  if (cbc.isContinuousUnbounded() || secondary == 7) {
    result.status = SolveStatus::kUnbounded;
  } else if (cbc.isProvenInfeasible() || (status == 0 && secondary == 1)) {
    result.status = SolveStatus::kInfeasible;
  } else if (x && status == 0) {
    result.status = SolveStatus::kOptimal;  // also when stopped on the gap
  } else if (x) {
    result.status = SolveStatus::kFeasible;
  } else if (status == 1 || status == 5) {
    result.status = SolveStatus::kNoSolutionAtLimit;
  } else {
    result.status = SolveStatus::kError;
    result.message = "CBC stopped with status " + std::to_string(status) + "/" +
                     std::to_string(secondary) + " and no solution";
  }
  if (has_solution(result.status)) result.values.assign(x, x + n);
  result.best_bound = from_coin(cbc.getBestPossibleObjValue());
  result.nodes = cbc.getNodeCount();
  return result;
}

class CbcSolver : public MilpSolver {
 public:
  std::string name() const override { return "cbc"; }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    auto begin = std::chrono::steady_clock::now();
    SolveResult result;
    try {
      result = solve_model(model, options);
    } catch (const CoinError& e) {
      result = SolveResult{};
      result.message =
          "CBC: " + e.className() + "::" + e.methodName() + ": " + e.message();
    } catch (const std::exception& e) {
      result = SolveResult{};
      result.message = std::string("CBC: ") + e.what();
    }
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin)
            .count();
    return result;
  }

 private:
  static SolveResult solve_model(const MilpModel& model,
                                 const SolverOptions& options);
};

SolveResult CbcSolver::solve_model(const MilpModel& model,
                                   const SolverOptions& options) {
  const int n = model.num_variables();
  CATLAS_CHECK(options.mip_start.empty() ||
                   static_cast<int>(options.mip_start.size()) == n,
               "MIP start of the wrong size");
  CATLAS_CHECK(options.time_limit_s > 0 && options.mip_gap >= 0,
               "bad solver options");
  // CBC minimises; `sign` turns a maximisation into that.
  const double sign = model.sense() == Sense::kMaximize ? -1.0 : 1.0;
  SolveResult result;
  result.status = SolveStatus::kInfeasible;

  CoinModel coin;
  std::vector<char> used(n, 0);
  for (const Row& r : model.rows()) {
    if (r.index.empty()) {  // a constant row: 0 must lie in [lo, hi]
      if (r.lo > 1e-9 || r.hi < -1e-9) return result;
      continue;
    }
    if (r.lo == -kInf && r.hi == kInf) continue;
    coin.index.insert(coin.index.end(), r.index.begin(), r.index.end());
    coin.value.insert(coin.value.end(), r.coef.begin(), r.coef.end());
    coin.start.push_back(static_cast<CoinBigIndex>(coin.index.size()));
    coin.row_lo.push_back(to_coin(r.lo));
    coin.row_hi.push_back(to_coin(r.hi));
    for (int j : r.index) used[j] = 1;
  }
  // Columns in no row are fixed here at their optimal value (CBC calls an
  // unbounded such column infeasible); an unbounded one makes the model
  // unbounded once the rest is feasible.
  bool ray = false;
  std::vector<double> start = options.mip_start;
  for (int j = 0; j < n; ++j) {
    const Variable& v = model.variable(j);
    double cost = sign * v.obj;
    coin.cost.push_back(cost);
    if (used[j]) {
      coin.col_lo.push_back(to_coin(v.lb));
      coin.col_hi.push_back(to_coin(v.ub));
      continue;
    }
    LoneColumn lone = lone_column(v, cost);
    if (!lone.feasible) return result;
    ray = ray || lone.ray;
    coin.col_lo.push_back(lone.value);
    coin.col_hi.push_back(lone.value);
    if (!start.empty()) start[j] = lone.value;
  }

  if (coin.row_lo.empty()) {  // every column is fixed: no need for CBC
    result.status = SolveStatus::kOptimal;
    result.values = coin.col_lo;
  } else {
    result = run_cbc(model, coin, start, options);
  }
  if (ray && has_solution(result.status)) {
    result.status = SolveStatus::kUnbounded;
    result.values.clear();
  }
  const double offset = model.objective_offset();
  if (result.status == SolveStatus::kUnbounded) {
    result.objective = result.best_bound = -sign * kInf;
    result.gap = kInf;
    return result;
  }
  if (!has_solution(result.status)) {
    result.best_bound = result.status == SolveStatus::kNoSolutionAtLimit
                            ? sign * result.best_bound + offset
                            : 0;
    result.gap = kInf;
    return result;
  }
  // Integer columns are snapped to the nearest integer when within 1e-6.
  for (int j = 0; j < n; ++j) {
    double& x = result.values[j];
    if (model.variable(j).type != VarType::kContinuous &&
        std::abs(x - std::round(x)) <= kIntegerSnap)
      x = std::round(x) + 0.0;  // + 0.0 turns -0 into 0
  }
  result.objective = model.objective_value(result.values);
  result.best_bound = coin.row_lo.empty() ? result.objective
                                          : sign * result.best_bound + offset;
  result.gap = std::abs(result.objective - result.best_bound) /
               std::max(1e-10, std::abs(result.objective));
  return result;
}

}  // namespace

std::unique_ptr<MilpSolver> make_cbc_solver() {
  return std::make_unique<CbcSolver>();
}

}  // namespace catlas
