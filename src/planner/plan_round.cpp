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
#include "plan/schedule.hpp"
#include "planner/bound.hpp"
#include "planner/budget.hpp"
#include "planner/candidates.hpp"
#include "planner/decoder.hpp"
#include "planner/exact_solve.hpp"
#include "planner/graph_start.hpp"
#include "planner/idle_robots.hpp"
#include "planner/improve.hpp"
#include "planner/margin_lp.hpp"
#include "planner/round.hpp"
#include "planner/start.hpp"
#include "planner/until_cases.hpp"
#include "planner/verify.hpp"

namespace catlas {
namespace {

using detail::add_margin;
using detail::add_top_ups;
using detail::Candidate;
using detail::DeadlinePassed;
using detail::decode_schedule;
using detail::encode;
using detail::Encoding;
using detail::exploration_value;
using detail::graph_ceiling;
using detail::graph_start;
using detail::GraphCandidate;
using detail::make_candidate;
using detail::monitor_schedule;
using detail::objective_ceiling;
using detail::proof_by_start;
using detail::Round;
using detail::round_start;
using detail::RoundSolver;
using detail::Schedule;
using detail::SearchStop;
using detail::seconds_since;
using detail::solve_exact;
using detail::spread_margin;
using detail::start_as_incumbent;
using detail::StartUse;
using detail::StopLog;
using detail::to_plan;
using detail::value_of;
using detail::verify;
using detail::waiting_plan;

/// The resource bound as a valid row z_φ ≤ bound: CBC's LP bound starts
/// there instead of near 1 when the stocks cannot pay for every task.
std::optional<double> add_satisfaction_bound(Round& round) {
  Encoding& enc = *round.built;
  if (enc.satisfaction.is_constant()) return std::nullopt;
  std::optional<double> bound = round.satisfaction_bound();
  if (bound && *bound < 1) {
    LinExpr row;
    row.add(enc.satisfaction.var, 1.0);
    enc.model.add_row("satisfaction_bound", row, -kInf, *bound);
  }
  return bound;
}

// ---- exchange states ---------------------------------------------
/// With exchange states the class-level model balances the loads at a state
/// that is not one only in total; a decoded plan whose robots would have to
/// hand loads over there (docs/formulation.md section 12) breaks the rule or
/// cannot pay its claims. Such a plan (infeasible for the monitor, or below
/// the MILP's J_sat) is replaced by the start, which the monitor accepted
/// (make_candidate), and the round is reported as the start's (status
/// feasible, the start's objective); without a start, the waiting plan's.
/// Without either the plan is kept and verify reports it. Returns where the
/// plan now comes from ("start", "waiting"), else `from`.
const char* fall_back_on_start(const Round& r,
                               const std::optional<Candidate>& start,
                               Schedule& plan, const char* from,
                               PlanningResult& out) {
  const Encoding& enc = r.enc();
  const MonitorReport check = monitor_schedule(r.sc, plan, r.stocks);
  if (check.feasible &&
      check.satisfaction >= out.milp_satisfaction - kFeasibilityTol)
    return from;
  // Without a start (no constructive start asked for): the waiting plan.
  const std::optional<Candidate> fallback =
      start ? start : make_candidate(r.sc, enc, waiting_plan(r.sc));
  if (!fallback) return from;
  plan = fallback->plan;
  out.milp_satisfaction = value_of(enc.satisfaction, fallback->assignment);
  out.solve.status = SolveStatus::kFeasible;
  out.solve.objective = fallback->objective;
  out.solve.values = fallback->assignment;
  out.solve.gap = relative_gap(out.solve.best_bound, fallback->objective);
  return start ? "start" : "waiting";
}
// ---- end exchange states ----------------------------------------------------

/// The exact solve failed: the round goes on with the start, else the
/// waiting plan, as a feasible incumbent, and is reported as
/// `solver_failed` with the solver's reason. false when there is neither.
bool fall_back_on_failure(const Round& r, const std::optional<Candidate>& start,
                          PlanningResult& out) {
  out.reason =
      out.solve.message.empty() ? "the solver failed" : out.solve.message;
  const std::optional<Candidate> fallback =
      start ? start : make_candidate(r.sc, r.enc(), waiting_plan(r.sc));
  if (!fallback) return false;
  const long long nodes = out.solve.nodes;
  const double seconds = out.solve.seconds;
  out.solve = start_as_incumbent(*fallback, r.ceiling);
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
void cut_short(const Round& r, const std::string& stage, PlanningResult& out) {
  out.reason = "the time limit passed while " + stage;
  const Schedule wait = waiting_plan(r.sc);
  Plan plan = to_plan(r.sc, wait);
  MonitorReport check = monitor_plan(r.sc, plan, r.stocks);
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
  out.exploration = exploration_value(r.sc, wait, r.omega);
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
                         {"gap", nullptr},
                         {"plan_from", "waiting"}};
}

/// What made a start: its generator, the improvers that raised its
/// objective and their accepted moves by name.
nlohmann::json made_by(const std::string& generator,
                       const std::vector<std::string>& improvers,
                       const detail::MoveCounts& moves) {
  return {{"generator", generator},
          {"improvers", improvers},
          {"moves", nlohmann::json(moves)}};
}

/// The plan file's figures of the round: `start` what made the round's start
/// (null without one), `plan_from` where the plan comes from (`start`, the
/// exact `solver`, or the `waiting` plan).
void report(Round& r, bool proven_by_start, bool failed_over, bool late,
            const nlohmann::json& start, const char* plan_from,
            PlanningResult& out) {
  const PlannerOptions& options = r.options;
  const RoundSolver& failures = r.solver;
  const SearchStop stops = r.budget.log().worst();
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
      {"start", start},
      {"plan_from", plan_from},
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
    out.plan.statistics["solver_failure"] = failures.first_failure();
}

/// The round proven on the graph: the start `graph` meets the ceiling, so
/// the model is never built. The plan gets the margin's top-ups (unless the
/// round is past its limit and grace; the detours' walks do not scale), is
/// checked by the monitor and reported optimal, with no columns and
/// `model_built` false. `start`: what made `graph`.
void proven_on_graph(Round& r, const GraphCandidate& graph, double ceiling,
                     const nlohmann::json& start, PlanningResult& out) {
  out.solve = SolveResult{};
  out.solve.status = SolveStatus::kOptimal;
  out.solve.objective = graph.objective;
  out.solve.best_bound = std::max(ceiling, graph.objective);
  out.solve.gap = relative_gap(out.solve.best_bound, graph.objective);
  out.milp_satisfaction = graph.satisfaction;
  const bool late = r.budget.hard_end().passed();
  auto tm = std::chrono::steady_clock::now();
  const Schedule plan =
      late ? graph.plan : add_top_ups(r.sc, graph.plan, r.stocks, r.omega);
  out.margin_seconds = seconds_since(tm);
  out.plan = to_plan(r.sc, plan);
  out.check = verify(r.sc, out.plan, r.stocks, out.milp_satisfaction);
  out.exploration = exploration_value(r.sc, plan, r.omega);
  report(r, true, false, late, start, "start", out);
  out.plan.statistics["model_built"] = false;
  out.plan.statistics["start_on_graph"] = true;
}

/// The round's start on the graph as its result when the model does not fit
/// the memory limit: explored (explored_on_graph; kept when its objective is
/// higher), `feasible`, its objective below the ceiling, the reason in the
/// statistics, no model built.
void start_without_model(Round& r, double ceiling, const std::string& reason,
                         PlanningResult& out) {
  const GraphCandidate& graph = *r.graph;
  // The start is the result: the exploration improvers on it first.
  auto th = std::chrono::steady_clock::now();
  detail::MoveCounts moves;
  const std::optional<GraphCandidate> explored = explored_on_graph(
      r.sc, r.stocks, r.omega, r.options.encoder, graph, r.budget, &moves);
  out.heuristic_seconds += seconds_since(th);
  out.solve_seconds = out.heuristic_seconds;
  const bool better =
      explored && explored->objective > graph.objective + kZeroTol;
  std::vector<std::string> improvers;
  if (better) improvers.push_back("explored_on_graph");
  proven_on_graph(
      r, better ? *explored : graph, ceiling,
      made_by("graph", improvers, better ? moves : detail::MoveCounts{}), out);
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

/// How far a whole round's exact solve goes: to its end, to the node budget
/// of the until cases' whole search (kUntilWholeNodes nodes, branching on
/// the until's switch first: the same work on every machine), or not at all
/// (a start the ceiling does not prove is the round's plan, `feasible` with
/// the ceiling as its bound; none: `no_solution`).
enum class ExactSolve { kFull, kWholeSearch, kNone };

/// The node budget of the until cases' whole search. Measured on the untils
/// and the shape suite's missions on maps with rooms (docs/results.md): the
/// whole model, branching on the switch first, proves those it proves in at
/// most 148 nodes, and 200 nodes of a model the cases settle cost them
/// 10–12 s (until-red-yellow, until-case-study-tasks).
constexpr long long kUntilWholeNodes = 200;

/// The round on the whole formula: the start on the graph (for a large
/// model) → build → bound → start (generators → improvers) → exact solve
/// (as far as `exact`) → polish (the margin) → verify → report. With
/// `start_plan` (a plan of the round made before) that plan is the start
/// when it is one of the model (else the generators run), and the start on
/// the graph is not made.
PlanningResult plan_whole_round(
    const Scenario& sc, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const PlannerOptions& options,
    MilpSolver& backend, const std::optional<double>* known = nullptr,
    ExactSolve exact = ExactSolve::kFull, const Plan* start_plan = nullptr) {
  PlanningResult out;
  Round r(sc, stocks, omega, options, backend, known);
  const double gap = r.gap();
  // The start on the graph first, for a large model: proven there, the
  // round builds nothing.
  double graph_ceiling_value = 0;
  if (!start_plan && graph_first(sc, options)) {
    auto th = std::chrono::steady_clock::now();
    std::optional<double> bound = r.satisfaction_bound();
    graph_ceiling_value = graph_ceiling(sc, omega, options.encoder, bound);
    out.satisfaction_bound = bound.value_or(1.0);
    r.graph =
        graph_start(sc, stocks, omega, options, graph_ceiling_value, r.budget);
    out.heuristic_seconds = seconds_since(th);
    if (r.graph) {
      out.heuristic_satisfaction = r.graph->satisfaction;
      if (within_gap(graph_ceiling_value, r.graph->objective, gap)) {
        out.solve_seconds = out.heuristic_seconds;
        proven_on_graph(r, *r.graph, graph_ceiling_value,
                        made_by("graph", {}, {}), out);
        return out;
      }
    }
  }
  // A model above the memory limit is not built: the graph's start is the
  // round's plan (without one, the limit's error).
  if (r.graph) {
    try {
      check_model_size(sc);
    } catch (const InputError& e) {
      out.solve_seconds = out.heuristic_seconds;
      start_without_model(r, graph_ceiling_value, e.what(), out);
      return out;
    }
  } else if (graph_first(sc, options)) {
    check_model_size(sc);
  }
  // Build (within the round's limit).
  auto t0 = std::chrono::steady_clock::now();
  try {
    r.built = encode(sc, stocks, omega, options.encoder, r.budget.end());
  } catch (const DeadlinePassed& stage) {
    out.build_seconds = seconds_since(t0);
    cut_short(r, stage.what(), out);
    return out;
  }
  const Encoding& enc = r.enc();
  out.build_seconds = seconds_since(t0);
  out.variables = enc.model.num_variables();
  out.rows = enc.model.num_rows();
  out.integers = enc.model.num_integer();
  // Bound.
  r.bound = add_satisfaction_bound(r);
  out.satisfaction_bound = r.bound.value_or(1.0);
  r.ceiling = objective_ceiling(sc, enc, r.bound);
  if (!options.write_lp.empty()) write_lp(enc.model, options.write_lp);
  if (!options.write_mps.empty()) write_mps(enc.model, options.write_mps);
  // The start: the generators and their improvers; the proof by it.
  std::optional<Candidate> start;
  std::optional<SolveResult> proof;
  if (options.heuristic_start) {
    auto th = std::chrono::steady_clock::now();
    if (start_plan)
      if (std::optional<Schedule> given = detail::resolve(sc, *start_plan))
        start = make_candidate(sc, enc, std::move(*given));
    if (!start) start = round_start(r);
    if (start) {
      out.heuristic_satisfaction =
          value_of(enc.satisfaction, start->assignment);
      proof = proof_by_start(*start, r.ceiling, gap,
                             options.encoder.travel_penalty);
    }
    out.heuristic_seconds += seconds_since(th);
  }
  // Exact solve (with a start and no time left: the start; settled at the
  // satisfaction bound: the start, a stop by work).
  const bool settled = options.settle_at_satisfaction_bound && start &&
                       value_of(enc.satisfaction, start->assignment) >=
                           r.bound.value_or(1.0) - kFeasibilityTol;
  const char* plan_from = "start";
  if (proof) {
    out.solve = *proof;
  } else if (exact == ExactSolve::kNone) {
    if (start) {
      out.solve = start_as_incumbent(*start, r.ceiling);
    } else {
      out.solve.status = SolveStatus::kNoSolutionAtLimit;
      out.solve.best_bound = r.ceiling;
    }
  } else if (start && r.budget.expired()) {
    out.solve = start_as_incumbent(*start, r.ceiling);
  } else if (settled) {
    out.solve = start_as_incumbent(*start, r.ceiling);
    r.budget.log().note(SearchStop::kWork);
  } else {
    SolverOptions so = options.solver;
    // A node of a model of n columns counts n (as the pinned rounds').
    if (options.start_as_incumbent && so.node_limit > 0)
      so.node_limit = detail::SearchWork::capped_by_columns(
          so.node_limit, static_cast<long long>(enc.model.num_variables()));
    if (exact == ExactSolve::kWholeSearch) so.node_limit = kUntilWholeNodes;
    const SearchStop before = r.budget.log().worst();
    out.solve = solve_exact(
        enc, start, so, r.budget, r.ceiling, r.solver,
        options.start_as_incumbent ? StartUse::kIncumbent : StartUse::kBeside);
    // The whole search's node budget is what was asked for: the cases go on
    // after it, so it is no stop of the round.
    if (exact == ExactSolve::kWholeSearch && !out.solve.time_cut)
      r.budget.log().reset_to(before);
    if (!start || out.solve.objective > start->objective + kZeroTol)
      plan_from = "solver";
  }
  out.solve_seconds = out.solve.seconds + out.heuristic_seconds;
  const bool failed_over = out.solve.status == SolveStatus::kSolverFailed;
  if (failed_over) {
    if (!fall_back_on_failure(r, start, out)) {
      out.plan.status = "solver_failed";
      return out;
    }
    plan_from = start ? "start" : "waiting";
  }
  out.plan.status = to_string(out.solve.status);
  if (!has_solution(out.solve.status)) return out;
  out.milp_satisfaction = value_of(enc.satisfaction, out.solve.values);
  // Polish: the margin LP on the model, then the plan-level margin; left
  // out when the round is past its limit and grace.
  auto tm = std::chrono::steady_clock::now();
  Schedule plan;
  const bool late = r.budget.hard_end().passed();
  if (late) {
    plan = decode_schedule(sc, enc, out.solve.values);
  } else {
    SolverOptions lp_options = options.solver;
    lp_options.time_limit_s = r.budget.improver_solve_s();
    const std::vector<double> spread =
        spread_margin(sc, enc, out.solve.values, lp_options, r.solver);
    plan = add_margin(sc, decode_schedule(sc, enc, spread), stocks, omega,
                      r.explore_if_made());
  }
  out.margin_seconds = seconds_since(tm);
  if (sc.exchange_restricted())
    plan_from = fall_back_on_start(r, start, plan, plan_from, out);
  // Verify and report: the plan file's plan, checked by the referee.
  out.plan = to_plan(sc, plan);
  out.check = verify(sc, out.plan, stocks, out.milp_satisfaction);
  out.exploration = exploration_value(sc, plan, omega);
  report(r, proof.has_value(), failed_over, late,
         start ? made_by(start->generator, start->improvers, start->moves)
               : nlohmann::json(nullptr),
         plan_from, out);
  return out;
}

/// The round with every robot of `sc` in the model: the until cases (when
/// the formula has them), else the whole formula's round.
PlanningResult plan_round_of_robots(const Scenario& sc,
                                    const Eigen::MatrixXd& stocks,
                                    const Eigen::VectorXd& omega,
                                    const PlannerOptions& options,
                                    MilpSolver& backend) {
  if (options.until_cases && options.write_lp.empty() &&
      options.write_mps.empty()) {
    if (const auto cases = detail::until_cases(sc.formula)) {
      auto whole = [&](const Scenario& s, const PlannerOptions& o,
                       const std::optional<double>* bound) {
        return plan_whole_round(s, stocks, omega, o, backend, bound);
      };
      // The whole formula's start first (its ceiling bounds every case's):
      // proven by it, no case is solved; otherwise it is the plan the cases
      // must beat.
      std::optional<PlanningResult> first;
      PlannerOptions rest = options;
      if (options.heuristic_start) {
        const auto t0 = std::chrono::steady_clock::now();
        first = plan_whole_round(sc, stocks, omega, options, backend, nullptr,
                                 ExactSolve::kNone);
        rest.solver.time_limit_s =
            std::max(1e-3, options.solver.time_limit_s - seconds_since(t0));
      }
      // The whole model's search from that start, branching on the switch
      // first, before a second case is solved (or the first, when the top
      // ceilings tie): proven, it settles the round; otherwise its bound
      // caps every case's.
      // (neither the search nor the LP bounds below for a model too large
      // to build: the whole start's was not)
      const bool model_fits =
          first ? first->plan.statistics.value("model_built", true)
                : !graph_first(sc, options);
      detail::WholeSearch search;
      if (first && options.until_whole_search &&
          has_solution(first->solve.status) && model_fits) {
        search = [&](double left_s) {
          PlannerOptions o = options;
          o.solver.time_limit_s = std::max(1e-3, left_s);
          o.encoder.until_switch_first = true;
          const std::optional<double> bound = first->satisfaction_bound;
          PlanningResult r =
              plan_whole_round(sc, stocks, omega, o, backend, &bound,
                               ExactSolve::kWholeSearch, &first->plan);
          // (its start is the whole formula's: what made that one)
          r.plan.statistics["start"] = first->plan.statistics["start"];
          return std::optional<PlanningResult>(std::move(r));
        };
      }
      // Each case's LP bound: the whole model's relaxation with the until
      // kept to the case's window, one LP after the other from the last
      // basis (half the time left at most).
      detail::CaseBounds case_bounds;
      if (options.until_lp_bounds && model_fits) {
        case_bounds = [&](double left_s) -> std::optional<std::vector<double>> {
          const detail::Deadline end =
              detail::Deadline::in(std::max(1e-3, left_s / 2));
          try {
            const detail::Encoding enc =
                detail::encode(sc, stocks, omega, options.encoder, end);
            const std::vector<BoundChanges> changes =
                enc.switch_bounds(cases->node);
            if (changes.size() != cases->formulas.size()) return std::nullopt;
            SolverOptions so = options.solver;
            so.time_limit_s = std::max(1e-3, end.left_s());
            return backend.relaxation_bounds(enc.model, changes, so);
          } catch (const detail::DeadlinePassed&) {
            return std::nullopt;
          }
        };
      }
      if (auto r = detail::plan_until_cases(
              sc, stocks, omega, rest, backend, *cases, whole,
              first ? &*first : nullptr, search, case_bounds))
        return std::move(*r);
    }
  }
  return plan_whole_round(sc, stocks, omega, options, backend);
}

}  // namespace

PlanningResult plan_round(const Scenario& sc, const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options, MilpSolver& backend) {
  // The robots the objective cannot see are planned without: their flows
  // leave the model, and they wait at their starts.
  if (options.leave_out_idle_robots && options.write_lp.empty() &&
      options.write_mps.empty()) {
    const std::vector<int> idle = detail::idle_robots(sc, options.encoder);
    if (!idle.empty() && idle.size() < sc.robots.size()) {
      PlanningResult out = plan_round_of_robots(
          detail::without_robots(sc, idle), stocks, omega, options, backend);
      if (out.plan.robots.empty()) return out;
      out.plan = detail::with_waiting_robots(sc, std::move(out.plan), idle);
      // The referee on the whole scenario (the same J_sat: they add none).
      out.check = verify(sc, out.plan, stocks, out.milp_satisfaction);
      out.satisfaction = out.check.satisfaction;
      out.plan.satisfaction = out.satisfaction;
      if (const auto schedule = detail::resolve(sc, out.plan)) {
        out.exploration = exploration_value(sc, *schedule, omega);
        out.plan.exploration = out.exploration;
      }
      nlohmann::json ids = nlohmann::json::array();
      for (int j : idle) ids.push_back(sc.robots[j].id);
      out.plan.statistics["idle_robots"] = std::move(ids);
      return out;
    }
  }
  return plan_round_of_robots(sc, stocks, omega, options, backend);
}

PlanningResult plan_round(const Scenario& sc, const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options) {
  auto solver = make_solver(options.solver);
  return plan_round(sc, stocks, omega, options, *solver);
}

}  // namespace catlas
