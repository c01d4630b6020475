// The CBC backend, driven through CBC's command-line driver (CbcMain1), which
// solves much better than a bare CbcModel::branchAndBound (docs/cbc.md).
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <ClpEventHandler.hpp>
#include <ClpSimplex.hpp>
#include <CoinError.hpp>
#include <CoinFinite.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>

#include "catlas/solver.hpp"
#include "catlas/tolerance.hpp"

namespace catlas {

namespace {

constexpr double kIntegerSnap = 1e-6;

// CBC spends much of its time handing memory back to the kernel. Keeping it
// (no trimming below 1 GiB, no mmap below 256 MiB; either alone does not
// help) cut the CPU time of a fixed 40-node solve of a 10k-row flow model
// from 20.4 s to 14.9 s and from 15.3 s to 13.4 s (system time 2.0 -> 0.5 s).
// But it makes every later solve memset a large zeroed block CBC allocates
// (RSS 13 -> 92 MB): a 2-row knapsack went from 0.1 to 0.46 s of CPU. So it
// is done once, at the first solve of a model with at least this many rows,
// and stays for the process.
constexpr int kTuneMallocRows = 10000;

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
  std::vector<double> scale;  ///< model column j = scale[j] · CBC column j
};

// The model's rows into `coin` (row-ordered), the free ones left out;
// `used[j]` set for every column in a kept row. false when a constant row
// (no column) cannot hold, so that the model is infeasible.
bool add_rows(const MilpModel& model, CoinModel& coin,
              std::vector<char>& used) {
  used.assign(model.num_variables(), 0);
  for (const Row& r : model.rows()) {
    if (r.index.empty()) {  // a constant row: 0 must lie in [lo, hi]
      if (r.lo > 1e-9 || r.hi < -1e-9) return false;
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
  return true;
}

// CBC 2.10's CbcModel::analyzeObjective() takes a continuous column with a
// cost, integral bounds and +-1 entries that lies in a single row to be
// integer-valued, even when that row holds other fractional columns. It then
// sets an objective increment of about 1 and prunes every node less than 1
// better than the incumbent: on a planner model a MIP start of value 0 came
// back "optimal" where 5/6 was feasible. Continuous columns with a cost are
// therefore scaled by a power of two (exact in floating point) chosen so that
// none of their entries becomes +-1.
void scale_cost_columns(const MilpModel& model, CoinModel& coin) {
  const int n = model.num_variables();
  std::vector<unsigned> unit_at(n, 0);  // bit k: an entry is +-2^-k
  for (size_t k = 0; k < coin.index.size(); ++k) {
    int e = 0;
    if (std::frexp(std::abs(coin.value[k]), &e) == 0.5 && e <= 0 && e > -31)
      unit_at[coin.index[k]] |= 1u << (1 - e);
  }
  coin.scale.assign(n, 1.0);
  for (int j = 0; j < n; ++j) {
    if (model.variable(j).type != VarType::kContinuous || coin.cost[j] == 0 ||
        coin.col_lo[j] == coin.col_hi[j])
      continue;
    int k = 1;
    while (k < 31 && (unit_at[j] & (1u << k))) ++k;
    const double s = std::ldexp(1.0, k);
    coin.scale[j] = s;
    coin.cost[j] *= s;
    if (std::abs(coin.col_lo[j]) < COIN_DBL_MAX) coin.col_lo[j] /= s;
    if (std::abs(coin.col_hi[j]) < COIN_DBL_MAX) coin.col_hi[j] /= s;
  }
  for (size_t k = 0; k < coin.index.size(); ++k)
    coin.value[k] *= coin.scale[coin.index[k]];
}

// CBC 2.10 asserts in OsiClpSolverInterface::crunch (during the search,
// with preprocessing off) on models of fewer than 3 rows, e.g. a single
// claim with its whole-units row. Such a model gets redundant rows that
// repeat the bounds of its first column until it has 3.
constexpr size_t kMinRows = 3;
void pad_rows(CoinModel& coin) {
  const int j = coin.index.front();
  while (coin.row_lo.size() < kMinRows) {
    coin.index.push_back(j);
    coin.value.push_back(1.0);
    coin.start.push_back(static_cast<CoinBigIndex>(coin.index.size()));
    coin.row_lo.push_back(coin.col_lo[j]);
    coin.row_hi.push_back(coin.col_hi[j]);
  }
}

// CBC's preprocessing can leave fewer than kMinRows rows, and the search on
// such a model trips the same assertion in crunch (Clp's crunch asserts
// that a problem has at least 3 rows, a known Clp bug; seen on a repair
// round of examples/tiny-carry.json whose 28 rows preprocess to 2). The
// callback is called with 3 just before the search on the preprocessed model:
// there it refuses the search (a non-zero return ends the driver), and the
// solve is run again without preprocessing, on the padded model. Solves are
// serialised by solve_mutex(), so one flag serves them all.
bool preprocessed_too_small = false;

int driver_callback(CbcModel* model, int where_from) {
  if (where_from == 3 && model->solver() &&
      model->solver()->getNumRows() < static_cast<int>(kMinRows)) {
    preprocessed_too_small = true;
    return 1;
  }
  return 0;
}

// The caller's options and the driver arguments the backend adds to them
// (placed before "-solve"): the only place catlas names CBC's flags.
struct CbcOptions : SolverOptions {
  explicit CbcOptions(const SolverOptions& o) : SolverOptions(o) {
    if (presolve == Presolve::kOff) driver_args = {"-preprocess", "off"};
  }
  std::vector<std::string> driver_args;
};

using Clock = std::chrono::steady_clock;

// When a solve must be over: CBC checks its time limit between
// branch-and-bound nodes, but not inside Clp's simplex, so the root LP of a
// large model (and the LPs of preprocessing and of the root cuts) ran for
// minutes past it. `passed` is set once a simplex was stopped for it.
struct Deadline {
  Clock::time_point at;
  std::atomic<bool> passed{false};
};

// Stops every simplex iteration loop once the deadline is over. Clp copies
// the handler with the solver, so each solver CBC derives from the root one
// (preprocessing, the search, its threads) carries a copy sharing the
// deadline. A stopped LP looks unsolved (or infeasible) to CBC; run_cbc then
// reports no solution, or the incumbent as feasible, never a proof.
class DeadlineHandler : public ClpEventHandler {
 public:
  explicit DeadlineHandler(std::shared_ptr<Deadline> deadline)
      : deadline_(std::move(deadline)) {}
  int event(Event which) override {
    if (which != endOfIteration) return -1;
    if (deadline_->passed.load(std::memory_order_relaxed)) return 0;
    if (Clock::now() < deadline_->at) return -1;
    deadline_->passed.store(true);
    return 0;  // Clp stops with status 5 ("stopped by event")
  }
  ClpEventHandler* clone() const override { return new DeadlineHandler(*this); }

 private:
  std::shared_ptr<Deadline> deadline_;
};

// Clp's random seed (its default): ties in degenerate LPs broken the same way
// on every run.
constexpr int kClpSeed = 1234567;

// How long after CBC's own time limit the deadline falls: CBC stops its
// search at the limit by itself (and post-processes its incumbent with
// working LPs); the deadline only cuts what CBC does not check.
double deadline_grace(double time_limit_s) {
  return std::max(0.5, 0.01 * time_limit_s);
}

// Runs CBC on `coin`; the caller fills objective, bound and gap.
// `too_small`: set (and the result empty) when the search was refused on a
// preprocessed model of fewer than kMinRows rows (driver_callback).
SolveResult run_cbc(const MilpModel& model, const CoinModel& coin,
                    const std::vector<double>& start, const CbcOptions& options,
                    Clock::time_point end, bool& too_small) {
  const int n = model.num_variables();
  const int m = static_cast<int>(coin.row_lo.size());
  std::lock_guard<std::mutex> lock(solve_mutex());
  if (m >= kTuneMallocRows) tune_malloc();
  StdoutToStderr redirect;
  SolveResult result;
  OsiClpSolverInterface solver;
  CoinPackedMatrix matrix(false, n, m, coin.start.back(), coin.value.data(),
                          coin.index.data(), coin.start.data(), nullptr);
  solver.loadProblem(matrix, coin.col_lo.data(), coin.col_hi.data(),
                     coin.cost.data(), coin.row_lo.data(), coin.row_hi.data());
  // The deadline a little after the solve's end; CBC's own limit is set
  // just before it starts (loading the model takes some of the time).
  auto deadline = std::make_shared<Deadline>();
  deadline->at =
      end +
      std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(deadline_grace(options.time_limit_s)));
  const DeadlineHandler stop(deadline);
  solver.getModelPtr()->passInEventHandler(&stop);
  for (int j = 0; j < n; ++j)
    if (model.variable(j).type != VarType::kContinuous) solver.setInteger(j);
  // The root LP by dual simplex: Clp's default for large models (an Idiot
  // crash and a primal cross-over) took minutes on planner models whose dual
  // solve takes seconds, and the time limit is not checked during it.
  solver.setHintParam(OsiDoDualInInitial, true, OsiHintDo);
  // The MIP start goes by column name: give the columns plain unique names.
  // The rows need names too: with column names only, Clp's presolve crashes
  // (null pointer) when CglPreProcess::postProcess re-solves a start.
  std::vector<std::pair<std::string, double>> mip_start;
  for (size_t j = 0; j < start.size(); ++j) {
    std::string name = "C";
    name += std::to_string(j);
    solver.setColName(static_cast<int>(j), name);
    mip_start.emplace_back(std::move(name), start[j]);
  }
  for (int i = 0; !start.empty() && i < m; ++i) {
    std::string name = "R";
    name += std::to_string(i);
    solver.setRowName(i, name);
  }

  CbcSolverUsefulData data;
  CbcModel cbc(solver);
  CbcMain0(cbc, data);
  if (!mip_start.empty()) cbc.setMIPStart(mip_start);
  // Branching priorities, one per integer column in column order (CBC's
  // default priority is 1000, after every one the model gives).
  if (model.has_priorities()) {
    cbc.findIntegers(true);
    std::vector<int> priorities;
    for (int j = 0; j < n; ++j) {
      const Variable& v = model.variable(j);
      if (v.type != VarType::kContinuous)
        priorities.push_back(v.priority > 0 ? v.priority : 1000);
    }
    cbc.passInPriorities(priorities.data(), false);
  }
  // CBC's limit: what is left of the solve's.
  const double seconds =
      std::max(0.01, std::chrono::duration<double>(end - Clock::now()).count());
  int threads = std::max(1, options.threads);
  if (threads > 1 && options.deterministic) threads += 100;
  std::vector<std::string> args = {
      "catlas",     "-log",      options.log ? "1" : "0",
      "-timeMode",  "elapsed",   "-sec",
      arg(seconds), "-ratioGap", arg(options.mip_gap)};
  if (threads > 1) {
    args.push_back("-threads");
    args.push_back(std::to_string(threads));
  }
  // Clp's seed fixed (its default; 0 would take the time of day); CBC's own
  // stays at its fixed default (-1). docs/cbc.md, "Reproducible solves".
  args.insert(args.end(), {"-randomSeed", std::to_string(kClpSeed)});
  if (options.node_limit >= 0) {
    args.push_back("-maxNodes");
    args.push_back(
        std::to_string(std::min<long long>(options.node_limit, 2147483647LL)));
  }
  args.insert(args.end(), options.driver_args.begin(),
              options.driver_args.end());
  args.push_back("-solve");
  args.push_back("-quit");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  // The driver calls the callback on pure LPs: it must not be null.
  preprocessed_too_small = false;
  CbcMain1(static_cast<int>(argv.size()), argv.data(), cbc, driver_callback,
           data);
  if (preprocessed_too_small) {
    too_small = true;
    return result;
  }

  const double* x = cbc.bestSolution();
  if (x && cbc.getNumCols() != n) x = nullptr;  // never seen; be safe
  int status = cbc.status(), secondary = cbc.secondaryStatus();
  if (deadline->passed) {
    // LPs were cut short: what CBC concluded from them proves nothing.
    result.status =
        x ? SolveStatus::kFeasible : SolveStatus::kNoSolutionAtLimit;
    result.message = "stopped at the time limit inside an LP";
  } else if (cbc.isContinuousUnbounded() || secondary == 7) {
    result.status = SolveStatus::kUnbounded;
  } else if (!x && (cbc.isProvenInfeasible() || secondary == 1)) {
    // Secondary status 1 also reports an LP made infeasible by the cutoff of
    // an incumbent (e.g. from a MIP start): with a solution, that is optimal.
    result.status = SolveStatus::kInfeasible;
  } else if (x && status == 0) {
    result.status = SolveStatus::kOptimal;  // also when stopped on the gap
  } else if (x) {
    result.status = SolveStatus::kFeasible;
  } else if (status == 1 || status == 5) {
    result.status = SolveStatus::kNoSolutionAtLimit;
  } else {
    result.status = SolveStatus::kSolverFailed;
    result.message = "CBC stopped with status " + std::to_string(status) + "/" +
                     std::to_string(secondary) + " and no solution";
  }
  // A stop at a limit is by time unless CBC says it was the node limit.
  result.time_cut = (result.status == SolveStatus::kFeasible ||
                     result.status == SolveStatus::kNoSolutionAtLimit) &&
                    (deadline->passed || secondary != 3);
  if (has_solution(result.status)) result.values.assign(x, x + n);
  // Minimised by CBC: an unknown bound is -infinity.
  result.best_bound =
      deadline->passed ? -kInf : from_coin(cbc.getBestPossibleObjValue());
  result.nodes = cbc.getNodeCount();
  return result;
}

class CbcSolver : public SolverBackend {
 public:
  std::string name() const override { return "cbc"; }

  std::optional<std::vector<double>> relaxation_bounds(
      const MilpModel& model, const std::vector<BoundChanges>& changes,
      const SolverOptions& options) override;

 protected:
  SolveResult do_solve(const MilpModel& model, const SolverOptions& options,
                       Clock::time_point end) override {
    try {
      const CbcOptions o(options);
      return o.mip_start.empty() ? solve_model(model, o, end)
                                 : solve_from_start(model, o, end);
    } catch (const CoinError& e) {
      SolveResult result;
      result.message =
          "CBC: " + e.className() + "::" + e.methodName() + ": " + e.message();
      return result;
    }
  }

 private:
  // `end`: when the solve must be over (begin + the time limit).
  static SolveResult solve_model(const MilpModel& model,
                                 const CbcOptions& options,
                                 Clock::time_point end);
  static SolveResult solve_from_start(const MilpModel& model,
                                      const CbcOptions& options,
                                      Clock::time_point end);
};

// A feasible MIP start is handed to CBC as an objective cutoff, not through
// CBC's MIP-start mechanism: on the planner's models that mechanism can spend
// minutes completing the start (ignoring the time limit) before the search
// begins. With the cutoff CBC looks only for solutions better than the start
// by the relative gap; if it proves there are none the start is optimal
// within the gap, and if it stops at a limit without one the start is the
// incumbent.
SolveResult CbcSolver::solve_from_start(const MilpModel& model,
                                        const CbcOptions& options,
                                        Clock::time_point end) {
  const std::vector<double>& start = options.mip_start;
  CbcOptions inner = options;
  inner.mip_start.clear();
  if (model.max_violation(start) > 1e-6) return solve_model(model, inner, end);
  const double sign = model.sense() == Sense::kMaximize ? -1.0 : 1.0;
  const double s = model.objective_value(start);
  const double delta = options.mip_gap * std::max(1e-6, std::abs(s));
  // In CBC's terms (minimise, no offset), solutions must beat this value.
  const double cutoff = sign * (s - model.objective_offset()) - delta;
  // The feasibility pump is of no use with an incumbent, and it aborted the
  // process (an assertion in OsiClpSolverInterface::crunch) on one model.
  // Preprocessing and root cuts are off: CBC does not check its time limit
  // inside them, and on the case study's partial rounds they overran a 60 s
  // limit by 26 s (10 s: by 7.6 s) without improving on the start; without
  // them the overrun is 3-4 s (under 1 s) with the same result.
  inner.driver_args.insert(inner.driver_args.begin(),
                           {"-cutoff", arg(cutoff), "-feas", "off",
                            "-preprocess", "off", "-cuts", "off"});
  SolveResult r = solve_model(model, inner, end);
  if (has_solution(r.status) && sign * r.objective < sign * s) return r;
  if (r.status == SolveStatus::kSolverFailed ||
      r.status == SolveStatus::kUnbounded)
    return r;
  SolveResult out;
  out.values = start;
  out.objective = s;
  out.nodes = r.nodes;
  // Only a finished search is a proof; a stop at a limit is not.
  if (r.status == SolveStatus::kInfeasible ||
      r.status == SolveStatus::kOptimal) {
    out.status = SolveStatus::kOptimal;  // nothing beats the start by the gap
    out.best_bound = s - sign * delta;
  } else {
    out.status = SolveStatus::kFeasible;
    out.time_cut = r.time_cut;
    // No bound from a search cut short is an unknown bound (infinite gap),
    // not the start's objective, which would read as a proof.
    out.best_bound = std::isfinite(r.best_bound) ? r.best_bound : -sign * kInf;
    if (sign * out.best_bound > sign * s) out.best_bound = s;
  }
  out.gap = relative_gap(-sign * out.best_bound, -sign * out.objective);
  return out;
}

SolveResult CbcSolver::solve_model(const MilpModel& model,
                                   const CbcOptions& options,
                                   Clock::time_point end) {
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
  std::vector<char> used;
  if (!add_rows(model, coin, used)) return result;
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
    pad_rows(coin);
    scale_cost_columns(model, coin);
    for (size_t j = 0; j < start.size(); ++j) start[j] /= coin.scale[j];
    bool too_small = false;
    result = run_cbc(model, coin, start, options, end, too_small);
    if (too_small) {
      CbcOptions plain = options;
      plain.driver_args.insert(plain.driver_args.begin(),
                               {"-preprocess", "off"});
      too_small = false;
      result = run_cbc(model, coin, start, plain, end, too_small);
      if (too_small) {
        result = SolveResult{};
        result.message = "CBC reduced the model to fewer than 3 rows";
      }
    }
    for (size_t j = 0; j < result.values.size(); ++j)
      result.values[j] *= coin.scale[j];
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
  snap_and_score(model, result);
  result.best_bound = coin.row_lo.empty() ? result.objective
                                          : sign * result.best_bound + offset;
  result.gap =
      relative_gap(-sign * result.best_bound, -sign * result.objective);
  return result;
}

}  // namespace

// The LP relaxation under each bound change set, by Clp's dual simplex:
// the model's own LP first, then each set applied to its bounds and solved
// from the last basis (a bound change leaves that basis dual feasible, so
// the dual simplex goes on from it), its bounds restored after. The
// deadline handler stops a simplex at the time limit (nullopt then).
std::optional<std::vector<double>> CbcSolver::relaxation_bounds(
    const MilpModel& model, const std::vector<BoundChanges>& changes,
    const SolverOptions& options) {
  std::lock_guard<std::mutex> lock(solve_mutex());
  StdoutToStderr quiet;
  const Clock::time_point begin = Clock::now();
  const int n = model.num_variables();
  const bool maximize = model.sense() == Sense::kMaximize;
  const double infeasible = maximize ? -kInf : kInf;
  CoinModel coin;
  std::vector<char> used;
  if (!add_rows(model, coin, used))
    return std::vector<double>(changes.size(), infeasible);
  for (int j = 0; j < n; ++j) {
    const Variable& v = model.variable(j);
    coin.col_lo.push_back(to_coin(v.lb));
    coin.col_hi.push_back(to_coin(v.ub));
    coin.cost.push_back(v.obj);
  }
  const int m = static_cast<int>(coin.row_lo.size());
  CoinPackedMatrix matrix(false, n, m, coin.start.back(), coin.value.data(),
                          coin.index.data(), coin.start.data(), nullptr);
  ClpSimplex lp;
  lp.loadProblem(matrix, coin.col_lo.data(), coin.col_hi.data(),
                 coin.cost.data(), coin.row_lo.data(), coin.row_hi.data());
  lp.setOptimizationDirection(maximize ? -1 : 1);
  lp.setLogLevel(options.log ? 1 : 0);
  lp.setRandomSeed(kClpSeed);
  auto deadline = std::make_shared<Deadline>();
  deadline->at =
      begin +
      std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(std::min(options.time_limit_s, 1e9)));
  DeadlineHandler stop(deadline);
  lp.passInEventHandler(&stop);
  const double offset = model.objective_offset();
  lp.dual();
  if (lp.status() != 0 || deadline->passed) return std::nullopt;
  std::vector<double> out;
  out.reserve(changes.size());
  const double* lo = lp.columnLower();
  const double* hi = lp.columnUpper();
  for (const BoundChanges& set : changes) {
    std::vector<std::pair<double, double>> saved;
    saved.reserve(set.size());
    for (const BoundChange& c : set) {
      CATLAS_CHECK(c.column >= 0 && c.column < n, "bound change off the model");
      saved.emplace_back(lo[c.column], hi[c.column]);
      lp.setColumnBounds(c.column, to_coin(c.lb), to_coin(c.ub));
    }
    lp.dual();
    if (deadline->passed) return std::nullopt;
    if (lp.status() == 0)
      out.push_back(lp.objectiveValue() + offset);
    else if (lp.status() == 1)  // primal infeasible
      out.push_back(infeasible);
    else
      return std::nullopt;
    // (restored in reverse: a column changed twice gets its first bounds)
    for (size_t i = set.size(); i-- > 0;)
      lp.setColumnBounds(set[i].column, saved[i].first, saved[i].second);
  }
  return out;
}

std::unique_ptr<MilpSolver> make_cbc_solver() {
  return std::make_unique<CbcSolver>();
}

}  // namespace catlas
