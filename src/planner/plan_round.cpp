// One planning round as a pipeline (docs/planner.md, "The round"):
// build → bound → best candidate → exact solve → improve → verify → report.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "catlas/error.hpp"
#include "catlas/limits.hpp"
#include "catlas/planner.hpp"
#include "catlas/tolerance.hpp"
#include "planner/bound.hpp"
#include "planner/budget.hpp"
#include "planner/candidates.hpp"
#include "planner/decoder.hpp"
#include "planner/exact_solve.hpp"
#include "planner/graph_start.hpp"
#include "planner/improve.hpp"
#include "planner/margin_lp.hpp"
#include "planner/until_cases.hpp"
#include "planner/verify.hpp"

namespace catlas {
namespace {

using detail::add_margin;
using detail::add_top_ups;
using detail::best_candidate;
using detail::Candidate;
using detail::DeadlinePassed;
using detail::decode_schedule;
using detail::encode;
using detail::Encoding;
using detail::exploration_value;
using detail::explored;
using detail::graph_ceiling;
using detail::graph_start;
using detail::GraphCandidate;
using detail::make_candidate;
using detail::monitor_schedule;
using detail::objective_ceiling;
using detail::proof_by_start;
using detail::RoundBudget;
using detail::satisfaction_bound;
using detail::Schedule;
using detail::search_earlier_starts;
using detail::search_work;
using detail::SearchStop;
using detail::SearchWork;
using detail::seconds_since;
using detail::solve_exact;
using detail::spread_margin;
using detail::start_as_incumbent;
using detail::StopLog;
using detail::to_plan;
using detail::value_of;
using detail::verify;
using detail::waiting_plan;
using detail::WorkBudget;

/// The round's satisfaction_bound, computed at its first use (its solves
/// stop at their node limits, the round's limit the net) or handed over by
/// the caller (the until cases compute it for every case first).
class RoundBound {
 public:
  RoundBound(const Scenario& sc, const Eigen::MatrixXd& stocks,
             const RoundBudget& budget, MilpSolver& solver,
             const std::optional<double>* known)
      : sc_(sc), stocks_(stocks), budget_(budget), solver_(solver) {
    if (known) value_ = *known;
  }
  std::optional<double> get() {
    if (!value_)
      value_ = satisfaction_bound(sc_, stocks_, solver_,
                                  budget_.candidate_solve_s());
    return *value_;
  }

 private:
  const Scenario& sc_;
  const Eigen::MatrixXd& stocks_;
  const RoundBudget& budget_;
  MilpSolver& solver_;
  std::optional<std::optional<double>> value_;
};

/// The resource bound as a valid row z_φ ≤ bound: CBC's LP bound starts
/// there instead of near 1 when the stocks cannot pay for every task.
std::optional<double> add_satisfaction_bound(Encoding& enc,
                                             RoundBound& round_bound) {
  if (enc.satisfaction.is_constant()) return std::nullopt;
  std::optional<double> bound = round_bound.get();
  if (bound && *bound < 1) {
    LinExpr row;
    row.add(enc.satisfaction.var, 1.0);
    enc.model.add_row("satisfaction_bound", row, -kInf, *bound);
  }
  return bound;
}

/// The start of the exact solve: the best candidate, then, when exploration
/// has weight, the exploration improvers on it and, if its satisfaction is
/// at the bound but the start is not yet within the gap of the ceiling, the
/// earlier-starts search (kept if their objective is higher).
std::optional<Candidate> start_of(
    const Scenario& sc, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const Encoding& enc,
    const PlannerOptions& options, double ceiling, std::optional<double> bound,
    const RoundBudget& budget, MilpSolver& solver) {
  std::optional<Candidate> best =
      best_candidate(sc, stocks, omega, enc, options, ceiling, budget, solver);
  if (!best || options.encoder.alpha * options.encoder.exploration_weight <= 0)
    return best;
  // Each search gets its work budget, the round's limit the net.
  if (budget.expired()) return best;
  const double gap = options.solver.mip_gap;
  const SearchWork units = search_work(sc);
  WorkBudget windows = budget.work(units.window_moves);
  best =
      explored(sc, stocks, omega, enc, std::move(*best), ceiling, gap, windows);
  const double satisfaction = value_of(enc.satisfaction, best->assignment);
  if (!budget.expired() && !within_gap(ceiling, best->objective, gap) &&
      !options.settle_at_satisfaction_bound &&
      satisfaction >= bound.value_or(1.0) - kFeasibilityTol) {
    WorkBudget search = budget.work(units.start_search_moves);
    best =
        search_earlier_starts(sc, stocks, omega, enc, options, std::move(*best),
                              ceiling, search, budget, solver);
  }
  return best;
}

// ---- exchange states ---------------------------------------------
/// With exchange states the class-level model balances the loads at a state
/// that is not one only in total; a decoded plan whose robots would have to
/// hand loads over there (docs/formulation.md section 12) breaks the rule or
/// cannot pay its claims. Such a plan (infeasible for the monitor, or below
/// the MILP's J_sat) is replaced by the start, which the monitor accepted
/// (make_candidate), and the round is reported as the start's (status
/// feasible, the start's objective); without a start, the waiting plan's.
/// Without either the plan is kept and verify reports it.
void fall_back_on_start(const Scenario& sc, const Eigen::MatrixXd& stocks,
                        const Encoding& enc,
                        const std::optional<Candidate>& start, Schedule& plan,
                        PlanningResult& out) {
  const MonitorReport check = monitor_schedule(sc, plan, stocks);
  if (check.feasible &&
      check.satisfaction >= out.milp_satisfaction - kFeasibilityTol)
    return;
  // Without a start (no constructive start asked for): the waiting plan.
  const std::optional<Candidate> fallback =
      start ? start : make_candidate(sc, enc, waiting_plan(sc));
  if (!fallback) return;
  plan = fallback->plan;
  out.milp_satisfaction = value_of(enc.satisfaction, fallback->assignment);
  out.solve.status = SolveStatus::kFeasible;
  out.solve.objective = fallback->objective;
  out.solve.values = fallback->assignment;
  out.solve.gap = relative_gap(out.solve.best_bound, fallback->objective);
}
// ---- end exchange states ----------------------------------------------------

/// Counts the solves of a round that failed (kSolverFailed) and keeps the
/// first reason: a failed candidate or bound solve costs that candidate or
/// bound, and the round says so in its statistics. A solve stopped at a
/// limit goes to the round's log: by time, or at its node limit (work).
class FailureRecorder : public MilpSolver {
 public:
  FailureRecorder(MilpSolver& inner, StopLog& log) : inner_(inner), log_(log) {}
  std::string name() const override { return inner_.name(); }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    SolveResult r = inner_.solve(model, options);
    if (r.status == SolveStatus::kSolverFailed) {
      if (failures_ == 0) first_ = r.message;
      ++failures_;
    }
    if (r.status == SolveStatus::kFeasible ||
        r.status == SolveStatus::kNoSolutionAtLimit)
      log_.note(r.time_cut ? SearchStop::kTime : SearchStop::kWork);
    return r;
  }
  int failures() const { return failures_; }
  const std::string& first() const { return first_; }

 private:
  MilpSolver& inner_;
  StopLog& log_;
  int failures_ = 0;
  std::string first_;
};

/// The exact solve failed: the round goes on with the start, else the
/// waiting plan, as a feasible incumbent, and is reported as
/// `solver_failed` with the solver's reason. false when there is neither.
bool fall_back_on_failure(const Scenario& sc, const Encoding& enc,
                          const std::optional<Candidate>& start, double ceiling,
                          PlanningResult& out) {
  out.reason =
      out.solve.message.empty() ? "the solver failed" : out.solve.message;
  const std::optional<Candidate> fallback =
      start ? start : make_candidate(sc, enc, waiting_plan(sc));
  if (!fallback) return false;
  const long long nodes = out.solve.nodes;
  const double seconds = out.solve.seconds;
  out.solve = start_as_incumbent(*fallback, ceiling);
  out.solve.nodes = nodes;
  out.solve.seconds = seconds;
  out.solve.message = out.reason;
  return true;
}

nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// The round's limit passed during `stage` (the build): the plan is the
/// waiting plan, scored by the monitor, `feasible` with the reason; without
/// a plan the monitor accepts, `no_solution`.
void cut_short(const Scenario& sc, const Eigen::MatrixXd& stocks,
               const Eigen::VectorXd& omega, const std::string& stage,
               PlanningResult& out) {
  out.reason = "the time limit passed while " + stage;
  const Schedule wait = waiting_plan(sc);
  Plan plan = to_plan(sc, wait);
  MonitorReport check = monitor_plan(sc, plan, stocks);
  out.solve = SolveResult{};
  out.solve.message = out.reason;
  out.solve.best_bound = kInf;
  out.solve.gap = kInf;
  if (!check.feasible) {
    out.solve.status = SolveStatus::kNoSolutionAtLimit;
    out.plan.status = to_string(out.solve.status);
    out.plan.statistics = {{"reason", out.reason}};
    return;
  }
  out.solve.status = SolveStatus::kFeasible;
  out.exploration = exploration_value(sc, wait, omega);
  out.satisfaction = out.milp_satisfaction = check.satisfaction;
  out.solve.objective = check.satisfaction;
  out.plan = std::move(plan);
  out.check = std::move(check);
  out.plan.status = to_string(out.solve.status);
  out.plan.satisfaction = out.satisfaction;
  out.plan.exploration = out.exploration;
  out.plan.objective = out.solve.objective;
  out.plan.statistics = {{"reason", out.reason},
                         {"build_seconds", out.build_seconds},
                         {"best_bound", nullptr},
                         {"gap", nullptr}};
}

/// The plan file's figures of the round.
void report(const PlannerOptions& options, bool proven_by_start,
            bool failed_over, bool late, SearchStop stops,
            const FailureRecorder& failures, PlanningResult& out) {
  out.satisfaction = out.check.satisfaction;
  out.plan.status = failed_over ? "solver_failed" : to_string(out.solve.status);
  out.plan.satisfaction = out.satisfaction;
  out.plan.exploration = out.exploration;
  out.plan.objective = out.solve.objective;
  out.plan.statistics = {
      {"milp_satisfaction", out.milp_satisfaction},
      {"objective", out.solve.objective},
      // A relative gap that cannot be stated (an objective of 0 below its
      // bound) is infinite: null, as in result files (docs/plan-format.md).
      {"best_bound", finite_or_null(out.solve.best_bound)},
      {"gap", finite_or_null(out.solve.gap)},
      {"nodes", out.solve.nodes},
      {"variables", out.variables},
      {"constraints", out.rows},
      {"integer_variables", out.integers},
      {"build_seconds", out.build_seconds},
      {"solve_seconds", out.solve_seconds},
      {"heuristic_seconds", out.heuristic_seconds},
      {"margin_seconds", out.margin_seconds},
      {"heuristic_satisfaction", out.heuristic_satisfaction},
      {"proven_by_start", proven_by_start},
      {"satisfaction_bound", out.satisfaction_bound},
      {"alpha", options.encoder.alpha},
      {"exploration_weight", options.encoder.exploration_weight},
      {"solver", failures.name()},
      {"solver_failures", failures.failures()},
  };
  if (!out.reason.empty()) out.plan.statistics["reason"] = out.reason;
  // Past the limit and grace after the exact solve: no margin improvers.
  if (late) out.plan.statistics["margin_skipped"] = true;
  // What stopped a search of the round before it was done: its work budget
  // (the same on every machine) or the time limit (round_stopped_by).
  if (stops == SearchStop::kWork) out.plan.statistics["stopped_by"] = "work";
  if (stops == SearchStop::kTime || late)
    out.plan.statistics["stopped_by"] = "time_limit";
  if (failures.failures() > 0)
    out.plan.statistics["solver_failure"] = failures.first();
}

/// The round proven on the graph: the start `graph` meets the ceiling, so
/// the model is never built. The plan gets the margin's top-ups (unless the
/// round is past its limit and grace; the detours' walks do not scale), is
/// checked by the monitor and reported optimal, with no columns and
/// `model_built` false.
void proven_on_graph(const Scenario& sc, const Eigen::MatrixXd& stocks,
                     const Eigen::VectorXd& omega,
                     const PlannerOptions& options, const RoundBudget& budget,
                     const GraphCandidate& graph, double ceiling,
                     const FailureRecorder& failures, PlanningResult& out) {
  out.solve = SolveResult{};
  out.solve.status = SolveStatus::kOptimal;
  out.solve.objective = graph.objective;
  out.solve.best_bound = std::max(ceiling, graph.objective);
  out.solve.gap = relative_gap(out.solve.best_bound, graph.objective);
  out.milp_satisfaction = graph.satisfaction;
  const bool late = budget.hard_end().passed();
  auto tm = std::chrono::steady_clock::now();
  const Schedule plan =
      late ? graph.plan : add_top_ups(sc, graph.plan, stocks, omega);
  out.margin_seconds = seconds_since(tm);
  out.plan = to_plan(sc, plan);
  out.check = verify(sc, out.plan, stocks, out.milp_satisfaction);
  out.exploration = exploration_value(sc, plan, omega);
  report(options, true, false, late, budget.log().worst(), failures, out);
  out.plan.statistics["model_built"] = false;
  out.plan.statistics["start_on_graph"] = true;
}

/// The round's start on the graph as its result when the model does not fit
/// the memory limit: explored (explored_on_graph; kept when its objective is
/// higher), `feasible`, its objective below the ceiling, the reason in the
/// statistics, no model built.
void start_without_model(const Scenario& sc, const Eigen::MatrixXd& stocks,
                         const Eigen::VectorXd& omega,
                         const PlannerOptions& options,
                         const RoundBudget& budget, const GraphCandidate& graph,
                         double ceiling, const std::string& reason,
                         const FailureRecorder& failures, PlanningResult& out) {
  // The start is the result: the exploration improvers on it first.
  auto th = std::chrono::steady_clock::now();
  const std::optional<GraphCandidate> explored =
      explored_on_graph(sc, stocks, omega, options.encoder, graph, budget);
  out.heuristic_seconds += seconds_since(th);
  out.solve_seconds = out.heuristic_seconds;
  const GraphCandidate& start =
      explored && explored->objective > graph.objective + kZeroTol ? *explored
                                                                   : graph;
  proven_on_graph(sc, stocks, omega, options, budget, start, ceiling, failures,
                  out);
  out.solve.status = SolveStatus::kFeasible;
  out.reason = reason;
  out.plan.status = to_string(out.solve.status);
  out.plan.statistics["proven_by_start"] = false;
  out.plan.statistics["reason"] = reason;
  // Short of a proof because of the memory limit (by default a share of
  // the machine's memory), unless the time limit cut it first.
  if (out.plan.statistics.value("stopped_by", "") != "time_limit")
    out.plan.statistics["stopped_by"] = "memory_limit";
}

/// The round on the whole formula: build → bound → best candidate → exact
/// solve → improve → verify → report.
PlanningResult plan_whole_round(const Scenario& sc,
                                const Eigen::MatrixXd& stocks,
                                const Eigen::VectorXd& omega,
                                const PlannerOptions& options,
                                MilpSolver& backend,
                                const std::optional<double>* known = nullptr) {
  PlanningResult out;
  const RoundBudget budget(options.solver.time_limit_s,
                           std::chrono::steady_clock::now(),
                           options.solver.stop_requested);
  FailureRecorder solver(backend, budget.log());
  RoundBound round_bound(sc, stocks, budget, solver, known);
  // The start on the graph first, for a large model: proven there, the
  // round builds nothing.
  std::optional<GraphCandidate> graph;
  double graph_ceiling_value = 0;
  if (graph_first(sc, options)) {
    auto th = std::chrono::steady_clock::now();
    std::optional<double> bound = round_bound.get();
    graph_ceiling_value = graph_ceiling(sc, omega, options.encoder, bound);
    out.satisfaction_bound = bound.value_or(1.0);
    graph =
        graph_start(sc, stocks, omega, options, graph_ceiling_value, budget);
    out.heuristic_seconds = seconds_since(th);
    if (graph) {
      out.heuristic_satisfaction = graph->satisfaction;
      if (within_gap(graph_ceiling_value, graph->objective,
                     options.solver.mip_gap)) {
        out.solve_seconds = out.heuristic_seconds;
        proven_on_graph(sc, stocks, omega, options, budget, *graph,
                        graph_ceiling_value, solver, out);
        return out;
      }
    }
  }
  // A model above the memory limit is not built: the graph's start is the
  // round's plan (without one, the limit's error).
  if (graph) {
    try {
      check_model_size(sc);
    } catch (const InputError& e) {
      out.solve_seconds = out.heuristic_seconds;
      start_without_model(sc, stocks, omega, options, budget, *graph,
                          graph_ceiling_value, e.what(), solver, out);
      return out;
    }
  } else if (graph_first(sc, options)) {
    check_model_size(sc);
  }
  // Build (within the round's limit).
  auto t0 = std::chrono::steady_clock::now();
  std::optional<Encoding> built;
  try {
    built = encode(sc, stocks, omega, options.encoder, budget.end());
  } catch (const DeadlinePassed& stage) {
    out.build_seconds = seconds_since(t0);
    cut_short(sc, stocks, omega, stage.what(), out);
    return out;
  }
  Encoding& enc = *built;
  out.build_seconds = seconds_since(t0);
  out.variables = enc.model.num_variables();
  out.rows = enc.model.num_rows();
  out.integers = enc.model.num_integer();
  // Bound.
  const std::optional<double> bound = add_satisfaction_bound(enc, round_bound);
  out.satisfaction_bound = bound.value_or(1.0);
  const double ceiling = objective_ceiling(sc, enc, bound);
  if (!options.write_lp.empty()) write_lp(enc.model, options.write_lp);
  if (!options.write_mps.empty()) write_mps(enc.model, options.write_mps);
  // Best candidate, and the proof by it.
  std::optional<Candidate> start;
  std::optional<SolveResult> proof;
  if (options.heuristic_start) {
    auto th = std::chrono::steady_clock::now();
    // For a large model the graph's start is the start (the candidates'
    // easy models would each cost a build of the whole model); for a small
    // one, the better of it and the candidates'.
    std::optional<Candidate> from_graph;
    if (graph) from_graph = make_candidate(sc, enc, graph->plan);
    const bool large =
        from_graph && estimate_model_size(sc).columns >= kGraphFirstColumns;
    if (from_graph && (large || within_gap(ceiling, from_graph->objective,
                                           options.solver.mip_gap))) {
      start = std::move(from_graph);
      if (options.encoder.alpha * options.encoder.exploration_weight > 0 &&
          !budget.expired()) {
        WorkBudget windows = budget.work(search_work(sc).window_moves);
        start = explored(sc, stocks, omega, enc, std::move(*start), ceiling,
                         options.solver.mip_gap, windows);
      }
    } else {
      start = start_of(sc, stocks, omega, enc, options, ceiling, bound, budget,
                       solver);
      if (from_graph &&
          (!start || from_graph->objective > start->objective + kZeroTol))
        start = std::move(from_graph);
    }
    if (start) {
      out.heuristic_satisfaction =
          value_of(enc.satisfaction, start->assignment);
      proof = proof_by_start(*start, ceiling, options.solver.mip_gap,
                             options.encoder.travel_penalty);
    }
    out.heuristic_seconds += seconds_since(th);
  }
  // Exact solve (with a start and no time left: the start; settled at the
  // satisfaction bound: the start, a stop by work).
  const bool settled = options.settle_at_satisfaction_bound && start &&
                       value_of(enc.satisfaction, start->assignment) >=
                           bound.value_or(1.0) - kFeasibilityTol;
  if (proof) {
    out.solve = *proof;
  } else if (start && budget.expired()) {
    out.solve = start_as_incumbent(*start, ceiling);
  } else if (settled) {
    out.solve = start_as_incumbent(*start, ceiling);
    budget.log().note(SearchStop::kWork);
  } else {
    out.solve =
        solve_exact(enc, start, options.solver, budget, ceiling, solver);
  }
  out.solve_seconds = out.solve.seconds + out.heuristic_seconds;
  const bool failed_over = out.solve.status == SolveStatus::kSolverFailed;
  if (failed_over && !fall_back_on_failure(sc, enc, start, ceiling, out)) {
    out.plan.status = "solver_failed";
    return out;
  }
  out.plan.status = to_string(out.solve.status);
  if (!has_solution(out.solve.status)) return out;
  out.milp_satisfaction = value_of(enc.satisfaction, out.solve.values);
  // Improve: the margin LP on the model, then the plan-level margin; left
  // out when the round is past its limit and grace.
  auto tm = std::chrono::steady_clock::now();
  Schedule plan;
  const bool late = budget.hard_end().passed();
  if (late) {
    plan = decode_schedule(sc, enc, out.solve.values);
  } else {
    SolverOptions lp_options = options.solver;
    lp_options.time_limit_s = budget.improver_solve_s();
    const std::vector<double> spread =
        spread_margin(sc, enc, out.solve.values, lp_options, solver);
    plan = add_margin(sc, decode_schedule(sc, enc, spread), stocks, omega);
  }
  out.margin_seconds = seconds_since(tm);
  if (sc.exchange_restricted())
    fall_back_on_start(sc, stocks, enc, start, plan, out);
  // Verify and report: the plan file's plan, checked by the referee.
  out.plan = to_plan(sc, plan);
  out.check = verify(sc, out.plan, stocks, out.milp_satisfaction);
  out.exploration = exploration_value(sc, plan, omega);
  report(options, proof.has_value(), failed_over, late, budget.log().worst(),
         solver, out);
  return out;
}

}  // namespace

PlanningResult plan_round(const Scenario& sc, const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options, MilpSolver& backend) {
  if (options.until_cases && options.write_lp.empty() &&
      options.write_mps.empty()) {
    if (const auto cases = detail::until_cases(sc.formula)) {
      auto whole = [&](const Scenario& s, const PlannerOptions& o,
                       const std::optional<double>* bound) {
        return plan_whole_round(s, stocks, omega, o, backend, bound);
      };
      if (auto r = detail::plan_until_cases(sc, stocks, omega, options, backend,
                                            *cases, whole))
        return std::move(*r);
    }
  }
  return plan_whole_round(sc, stocks, omega, options, backend);
}

PlanningResult plan_round(const Scenario& sc, const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options) {
  auto solver = make_solver(options.solver);
  return plan_round(sc, stocks, omega, options, *solver);
}

}  // namespace catlas
