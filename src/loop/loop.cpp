#include "catlas/loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>

#include "catlas/error.hpp"
#include "catlas/io.hpp"
#include "catlas/tolerance.hpp"
#include "catlas/travel.hpp"
#include "io/json_reader.hpp"

namespace catlas {

namespace {

namespace json_reader = detail::json_reader;

// The plan as it happens on the way (travel uncertainty): drawn
// from `rng` once per execution, nothing drawn without travel uncertainty.
Plan on_the_way(const Scenario& world, const Plan& plan, std::mt19937_64& rng,
                TravelEvents& events) {
  if (!world.has_travel_uncertainty()) return plan;
  const TravelDraw draw = draw_travel(world, true_law(world), rng);
  Realisation real = realise_plan(world, plan, draw);
  events = std::move(real.events);
  return std::move(real.plan);
}

}  // namespace

Executor simulator_executor(const Scenario& scenario, std::mt19937_64& rng) {
  return [&scenario, &rng](const Plan& plan, int) {
    TravelEvents events;
    Execution ex =
        execute_plan(scenario, on_the_way(scenario, plan, rng, events));
    ExecutionOutcome out;
    if (scenario.has_travel_uncertainty()) {
      ex.executed.statistics["travel"] = travel_events_json(scenario, events);
      out.travel = std::move(events);
    }
    out.satisfaction = ex.report.satisfaction;
    out.observations = observe(scenario, ex.executed, rng);
    out.states_observed = static_cast<int>(ex.observed_states.size());
    out.executed = std::move(ex.executed);
    return out;
  };
}

WorldExecutor world_simulator(std::mt19937_64& rng) {
  return world_simulator(rng, ExecutionHooks{});
}

WorldExecutor world_simulator(std::mt19937_64& rng, ExecutionHooks hooks) {
  return [&rng, hooks = std::move(hooks)](const Plan& plan, int, const Belief&,
                                          const Scenario& world) {
    // The travel the world draws (durations, closed edges, breakdowns), then
    // the pickups.
    TravelEvents events;
    const Plan realised = on_the_way(world, plan, rng, events);
    Execution ex = hooks.empty() ? execute_plan(world, realised)
                                 : execute_plan(world, realised, hooks);
    ExecutionOutcome out;
    if (world.has_travel_uncertainty()) {
      ex.executed.statistics["travel"] = travel_events_json(world, events);
      out.travel = std::move(events);
    }
    out.satisfaction = ex.report.satisfaction;
    // Without reset the robots report what they leave: the next truth,
    // before production (docs/formulation.md section 11).
    out.observations = observe(
        world, ex.executed, world.dynamics.reset ? world.truth : ex.left, rng);
    // A reading of 0 is exact (presence is perfect): without reset it goes
    // to the filter as exact, so a pile seen consumed is known to be gone
    // (with reset the filter weighs it with σ, as it always has).
    if (!world.dynamics.reset)
      for (Observation& o : out.observations)
        if (o.value == 0) o.sigma = 0;
    out.states_observed = static_cast<int>(ex.observed_states.size());
    out.executed = std::move(ex.executed);
    out.left = std::move(ex.left);
    return out;
  };
}

PlannerOptions planner_options(const Scenario& sc) {
  PlannerOptions o;
  o.encoder.exploration_weight = sc.loop.exploration_weight;
  o.solver.time_limit_s = sc.solver.time_limit_s;
  o.solver.mip_gap = sc.solver.mip_gap;
  o.solver.threads = sc.solver.threads;
  o.solver.isolate = sc.solver.isolate;
  o.solver.backend = sc.solver.backend;
  o.heuristic_start = sc.solver.heuristic;
  o.until_cases = sc.solver.until_cases;
  o.until_whole_search = sc.solver.until_search;
  return o;
}

LoopOptions loop_options(const Scenario& sc) {
  LoopOptions o;
  o.settings = sc.loop;
  o.planner = planner_options(sc);
  return o;
}

SettingField planner_field(PlannerOptions& po, Setting id) {
  switch (id) {
    case Setting::kTimeLimit:
      return SettingField::of(po.solver.time_limit_s);
    case Setting::kGap:
      return SettingField::of(po.solver.mip_gap);
    case Setting::kThreads:
      return SettingField::of(po.solver.threads);
    case Setting::kIsolate:
      return SettingField::of(po.solver.isolate);
    case Setting::kHeuristic:
      return SettingField::of(po.heuristic_start);
    case Setting::kUntilCases:
      return SettingField::of(po.until_cases);
    case Setting::kUntilSearch:
      return SettingField::of(po.until_whole_search);
    case Setting::kAlpha:
      return SettingField::of(po.encoder.alpha);
    case Setting::kExplorationWeight:
      return SettingField::of(po.encoder.exploration_weight);
    case Setting::kTravelPenalty:
      return SettingField::of(po.encoder.travel_penalty);
    default:
      return {};
  }
}

SettingField loop_field(LoopOptions& lo, Setting id) {
  LoopSettings& s = lo.settings;
  switch (id) {
    case Setting::kAlpha:
      return SettingField::of(s.alpha);  // α0; each round's is derived
    case Setting::kDecay:
      return SettingField::of(s.decay);
    case Setting::kExplorationWeight:
      return SettingField::of(s.exploration_weight);
    case Setting::kMaxIterations:
      return SettingField::of(s.max_iterations);
    case Setting::kPatience:
      return SettingField::of(s.patience);
    case Setting::kTolerance:
      return SettingField::of(s.tolerance);
    case Setting::kSeed:
      return SettingField::of(s.seed);
    case Setting::kRisk:
      return SettingField::of(s.risk);
    case Setting::kRepair:
      return SettingField::of(lo.repair);
    case Setting::kOracle:
      return SettingField::of(lo.oracle);
    default:
      return planner_field(lo.planner, id);
  }
}

void apply_settings(const SettingValues& values, LoopOptions& options) {
  for (const auto& [id, v] : values) loop_field(options, id).set(v.value);
}

void apply_settings(const SettingValues& values, PlannerOptions& options) {
  for (const auto& [id, v] : values) planner_field(options, id).set(v.value);
}

LoopOptions loop_options(const Scenario& sc, const std::string& command,
                         const SettingValues& given, SettingValues* in_force) {
  const SettingValues values = settings_in_force(sc, command, given);
  LoopOptions o = loop_options(sc);
  apply_settings(values, o);
  if (in_force) *in_force = values;
  return o;
}

std::string round_stopped_by(const std::string& status,
                             const nlohmann::json& statistics) {
  const bool skipped = statistics.is_object() &&
                       statistics.contains("margin_skipped") &&
                       statistics["margin_skipped"] == true;
  // The planner's own word on its searches ("work" or "time_limit").
  const std::string searches = statistics.is_object() &&
                                       statistics.contains("stopped_by") &&
                                       statistics["stopped_by"].is_string()
                                   ? statistics["stopped_by"].get<std::string>()
                                   : "";
  if (skipped || searches == "time_limit") return "time_limit";
  if (searches == "memory_limit") return "memory_limit";
  // A round short of a proof whose searches, its exact solve among them,
  // stopped at their budgets only (a repair round's node budget).
  if (searches == "work") return "work";
  if (status == "feasible" || status == "no_solution") return "time_limit";
  return "";
}

Provenance make_provenance(const std::string& command, const std::string& file,
                           const SettingValues& in_force) {
  Provenance p;
  p.command = command;
  p.scenario_file = file;
  if (!file.empty()) p.scenario_hash = content_hash(file);
  p.settings = in_force;
  return p;
}

PlannerOptions round_planner_options(const LoopOptions& loop, int iteration) {
  PlannerOptions po = loop.planner;
  double alpha = loop.settings.alpha;
  for (int i = 0; i < iteration; ++i) alpha *= loop.settings.decay;
  po.encoder.alpha = alpha;
  po.encoder.exploration_weight = loop.settings.exploration_weight;
  return po;
}

LoopResult run_loop(
    const Scenario& sc, const LoopOptions& options, const Executor& execute,
    const std::function<void(const IterationRecord&)>& observer) {
  return run_loop(sc, options,
                  BeliefExecutor([&execute](const Plan& plan, int iteration,
                                            const Belief&) {
                    return execute(plan, iteration);
                  }),
                  observer);
}

LoopResult run_loop(
    const Scenario& sc, const LoopOptions& options,
    const BeliefExecutor& execute,
    const std::function<void(const IterationRecord&)>& observer) {
  return run_loop(
      sc, options,
      WorldExecutor([&execute](const Plan& plan, int iteration,
                               const Belief& belief, const Scenario&) {
        return execute(plan, iteration, belief);
      }),
      observer);
}

namespace {

std::map<std::string, double> totals(const Scenario& world) {
  std::map<std::string, double> out;
  for (int h = 0; h < world.num_resources(); ++h)
    out[world.resources[h].name] = world.truth.row(h).sum();
  return out;
}

// The truth of the next iteration without reset: what the round left plus
// the production (docs/formulation.md section 11).
Eigen::MatrixXd carried_over(const Scenario& world,
                             const ExecutionOutcome& outcome) {
  if (outcome.left.rows() != world.truth.rows() ||
      outcome.left.cols() != world.truth.cols())
    throw InputError(
        "loop.dynamics", SourceLocation{world.file, 0, 0, "/dynamics/reset"},
        "the truth carries over between iterations (\"reset\": false), but "
        "the executor did not report what the plan left (H x Q stocks)");
  Eigen::MatrixXd next = outcome.left.cwiseMax(0.0);
  if (world.dynamics.production.size() > 0) next += world.dynamics.production;
  return next;
}

}  // namespace

LoopResult run_loop(
    const Scenario& sc, const LoopOptions& options,
    const WorldExecutor& execute,
    const std::function<void(const IterationRecord&)>& observer) {
  const LoopSettings& settings = options.settings;
  const bool reset = sc.dynamics.reset;
  CATLAS_CHECK(valid_risk(settings.risk), "risk level outside [0, 0.5)");
  CATLAS_CHECK(
      settings.travel_risk < 0 || valid_travel_risk(settings.travel_risk),
      "travel risk outside [0, 1)");
  const bool travelling = sc.has_travel_uncertainty();
  LoopResult result;
  if (options.resume) {
    result = *options.resume;
    result.interrupted = false;
    if (result.stop_reason == "interrupted") result.stop_reason.clear();
  } else {
    result.belief = make_prior(sc);
    result.truth = sc.truth;
  }
  result.repair = options.repair;
  Scenario world = sc;  // its truth is the truth of the current iteration
  if (result.truth.size() > 0) world.truth = result.truth;
  result.truth = world.truth;
  // One solver for every round: with isolation, one child process serves
  // them all (docs/cbc.md).
  const std::unique_ptr<MilpSolver> solver =
      make_solver(options.planner.solver);
  // Records the iteration just made and tells the journal.
  const auto done = [&](IterationRecord rec) {
    result.iterations.push_back(std::move(rec));
    result.truth = world.truth;
    if (observer) observer(result.iterations.back());
  };
  for (int i = static_cast<int>(result.iterations.size());
       result.stop_reason.empty() && i < settings.max_iterations; ++i) {
    if (options.stop_requested && options.stop_requested()) {
      result.interrupted = true;
      result.stop_reason = "interrupted";
      break;
    }
    const PlannerOptions po = round_planner_options(options, i);
    Eigen::MatrixXd stocks = risk_stocks(sc, result.belief, settings.risk);
    Eigen::VectorXd omega = uncertainty_map(sc, result.belief);
    // With travel uncertainty: the nominal plan or the plan with
    // a travel risk, and its success probability; without, plan_round.
    std::optional<TravelPlanning> travel;
    if (travelling) {
      TravelRiskOptions tro;
      tro.eps = settings.travel_risk;
      travel = plan_with_travel_risk(sc, stocks, omega, po, *solver,
                                     travel_mean(sc, result.belief), tro);
    }
    PlanningResult planned = travel
                                 ? std::move(travel->round)
                                 : plan_round(sc, stocks, omega, po, *solver);
    IterationRecord rec;
    rec.iteration = i;
    rec.alpha = po.encoder.alpha;
    rec.status = planned.plan.status;
    rec.best_bound = planned.solve.best_bound;
    rec.gap = planned.solve.gap;
    rec.build_seconds = planned.build_seconds;
    rec.solve_seconds = planned.solve_seconds;
    if (travel) {
      // Every round of the search counts.
      rec.solve_seconds = travel->seconds - planned.build_seconds;
      rec.success_probability = travel->success_probability;
      rec.travel_rounds = travel->rounds;
    }
    rec.variables = planned.variables;
    rec.constraints = planned.rows;
    rec.truth_total = totals(world);
    rec.stocks = stocks;
    rec.omega = omega;
    if (!has_solution(planned.solve.status)) {
      // No plan this round: nothing is executed or observed.
      rec.estimation_error = estimation_error(world, result.belief);
      rec.uncertainty_total = uncertainty_total(result.belief);
      result.stop_reason = "no_plan";
      done(std::move(rec));
      if (options.on_progress) options.on_progress(result);
      break;
    }
    rec.satisfaction_planned = planned.satisfaction;
    rec.exploration = planned.exploration;
    rec.risk = settings.risk;
    rec.satisfaction_planned_mean =
        settings.risk == 0
            ? planned.satisfaction
            : monitor_plan(sc, planned.plan, planning_stocks(sc, result.belief))
                  .satisfaction;
    ExecutionOutcome outcome = execute(planned.plan, i, result.belief, world);
    rec.satisfaction_executed = outcome.satisfaction;
    rec.repairs = std::move(outcome.repairs);
    if (travelling && outcome.executed.statistics.contains("travel"))
      rec.travel = outcome.executed.statistics["travel"];
    rec.states_observed = outcome.states_observed;
    update_belief(result.belief, outcome.observations);
    // The travel belief learns the durations seen.
    for (const Traversal& t : outcome.travel.traversals)
      observe_duration(result.belief, sc, t.edge, t.steps);
    if (!reset) world.truth = carried_over(world, outcome);
    // Against the truth the next iteration faces (the same truth with reset).
    rec.estimation_error = estimation_error(world, result.belief);
    rec.uncertainty_total = uncertainty_total(result.belief);
    rec.travel_error = travel_error(sc, result.belief);
    predict(result.belief, sc.dynamics.process_variance);
    rec.plan = std::move(planned.plan);
    rec.executed = std::move(outcome.executed);
    if (!result.iterations.empty()) {
      double change = std::abs(rec.satisfaction_planned -
                               result.iterations.back().satisfaction_planned);
      result.stable = change < settings.tolerance ? result.stable + 1 : 0;
    }
    // A round whose solver failed planned on a fallback: no sign of
    // convergence.
    if (!planned.reason.empty()) result.stable = 0;
    // At least as planned: a plan on the risk stocks (or repaired) may
    // achieve more than it planned; on the mean without repair executed is
    // never above planned, so this is "equal" there.
    bool executed_as_planned =
        rec.satisfaction_executed > rec.satisfaction_planned - kFeasibilityTol;
    done(std::move(rec));
    // Without reset the world changes: a stable plan on it says nothing about
    // the next iteration, so the loop runs its iteration budget.
    if (reset && result.stable >= settings.patience && executed_as_planned) {
      result.converged = true;
      result.stop_reason = "converged";
    } else if (i + 1 >= settings.max_iterations) {
      result.stop_reason = "max_iterations";
    }
    if (options.on_progress) options.on_progress(result);
  }
  if (result.stop_reason.empty())  // no iteration to make
    result.stop_reason = result.converged ? "converged" : "max_iterations";
  if (options.oracle && !result.interrupted) {
    PlannerOptions po = options.planner;
    po.encoder.alpha = 0;
    po.encoder.exploration_weight = settings.exploration_weight;
    PlanningResult oracle =
        plan_round(sc, sc.truth, uniform_omega(sc), po, *solver);
    if (has_solution(oracle.solve.status)) {
      result.oracle_satisfaction = oracle.satisfaction;
      result.oracle_plan = std::move(oracle.plan);
    }
  }
  return result;
}

namespace {

nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string progress_line(const IterationRecord& r) {
  std::string line = "iter " + std::to_string(r.iteration) + "  alpha " +
                     fixed(r.alpha, 3) + "  planned " +
                     fixed(r.satisfaction_planned, 3) + "  executed " +
                     fixed(r.satisfaction_executed, 3) + "  explored " +
                     fixed(r.exploration, 2);
  if (!r.estimation_error.empty()) {  // none without resources
    line += "  error";
    for (const auto& [h, e] : r.estimation_error)
      line += " " + h + " " + fixed(e, 2);
  }
  if (r.risk > 0)
    line += "  (mean " + fixed(r.satisfaction_planned_mean, 3) + ")";
  if (r.travel.is_object()) {  // a scenario with travel uncertainty
    line += "  success " + fixed(r.success_probability, 3);
    if (!r.travel.value("as_planned", true)) line += " (deviated)";
    line += "  travel error " + fixed(r.travel_error, 3);
  }
  line += "  solve " + fixed(r.solve_seconds, 1) + "s";
  // What the robots expected, on what they knew at t, from going on with the
  // plan and from the repaired one: the decision's figures.
  for (const RepairRecord& x : r.repairs) {
    line += "  repair t=" + std::to_string(x.time);
    if (x.status == "skipped") {
      line += " not needed";
      continue;
    }
    if (x.status != "optimal" && x.status != "feasible") {
      line += " no plan (" + x.status + ")";
      continue;
    }
    line += " expected " + fixed(x.expected_before, 3) + "->" +
            fixed(x.expected_after, 3) + (x.accepted ? "" : " declined");
  }
  if (r.status == "feasible" && std::isfinite(r.gap)) {
    line += "  (feasible, gap " + fixed(100 * r.gap, 1) + "%)";
  } else if (r.status != "optimal") {
    line += "  (" + r.status + ")";
  }
  return line;
}

nlohmann::json to_json(const Scenario& sc, unsigned long long seed,
                       const LoopResult& result, bool with_timings) {
  nlohmann::json iterations = nlohmann::json::array();
  for (const auto& r : result.iterations) {
    nlohmann::json it = {
        {"iteration", r.iteration},
        {"alpha", r.alpha},
        {"status", r.status},
        {"best_bound", finite_or_null(r.best_bound)},
        {"gap", finite_or_null(r.gap)},
        {"satisfaction_planned", r.satisfaction_planned},
        {"satisfaction_executed", r.satisfaction_executed},
        {"exploration", r.exploration},
        {"estimation_error", r.estimation_error},
        {"uncertainty_total", r.uncertainty_total},
        {"states_observed", r.states_observed},
        {"truth_total", r.truth_total},
        {"variables", r.variables},
        {"constraints", r.constraints},
    };
    if (with_timings) {
      it["solve_seconds"] = r.solve_seconds;
      it["build_seconds"] = r.build_seconds;
    }
    // Only when it was, so that results without a cut are what they were:
    // the round's, or its repair rounds' (a cut by time in either makes
    // the iteration one that may differ between machines).
    // The strongest word wins: time_limit, then memory_limit, then work.
    std::string stopped_by = round_stopped_by(r.status, r.plan.statistics);
    for (const RepairRecord& x : r.repairs)
      stopped_by = stronger_stopped_by(stopped_by, x.stopped_by);
    if (!stopped_by.empty()) it["stopped_by"] = stopped_by;
    // risk-aware stocks and repair: only when in use, so that
    // results without them are what they were.
    if (r.risk > 0) {
      it["risk"] = r.risk;
      it["satisfaction_planned_mean"] = r.satisfaction_planned_mean;
    }
    // travel uncertainty: only in scenarios with it.
    if (sc.has_travel_uncertainty()) {
      it["success_probability"] = r.success_probability;
      it["travel_rounds"] = r.travel_rounds;
      it["travel_error"] = r.travel_error;
      if (!r.travel.is_null()) it["travel"] = r.travel;
    }
    if (result.repair) {
      nlohmann::json repairs = nlohmann::json::array();
      for (const RepairRecord& x : r.repairs) {
        nlohmann::json one = {
            {"time", x.time},
            {"trigger",
             {{"time", x.trigger_time},
              {"robot", x.robot},
              {"state", x.state},
              {"resource", x.resource},
              {"expected", x.expected},
              {"found", x.found}}},
            {"status", x.status},
            {"accepted", x.accepted},
            {"expected_before", x.expected_before},
            {"expected_after", x.expected_after},
            {"satisfaction_before", x.satisfaction_before},
            {"satisfaction_after", x.satisfaction_after},
            {"satisfaction_planned_rest", x.satisfaction_planned}};
        // Only for a travel trigger, so that results with shortfalls alone
        // are what they were.
        if (x.cause != "shortfall") one["trigger"]["cause"] = x.cause;
        if (!x.stopped_by.empty()) one["stopped_by"] = x.stopped_by;
        if (with_timings) one["solve_seconds"] = x.solve_seconds;
        repairs.push_back(std::move(one));
      }
      it["repairs"] = std::move(repairs);
    }
    iterations.push_back(std::move(it));
  }
  nlohmann::json out = {{"scenario", sc.name},
                        {"seed", seed},
                        {"converged", result.converged},
                        {"interrupted", result.interrupted},
                        {"iterations", std::move(iterations)}};
  if (!result.stop_reason.empty()) out["stop_reason"] = result.stop_reason;
  if (result.oracle_satisfaction)
    out["oracle"] = {{"satisfaction", *result.oracle_satisfaction}};
  return out;
}

}  // namespace catlas

// ---- the loop's state in a journal ------------------------------------------

namespace catlas {
namespace {

using json_reader::Reader;
using OJson = json_reader::Json;

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string rng_text(const std::mt19937_64& rng) {
  std::ostringstream out;
  out << rng;
  return out.str();
}

/// Reads the state's parts, collecting every problem (ids "resume.*").
class StateReader {
 public:
  StateReader(const Scenario& sc, const std::string& file)
      : sc_(sc), r_(file, "resume", json_reader::Dialect::kRecord) {}

  LoopState read(const OJson& root) {
    LoopState out;
    if (!root.is_object()) {
      r_.type_error("", "a result object (catlas run -o)", root);
      r_.throw_if_any();
    }
    const OJson* resume = member(root, "resume", "");
    const OJson* iterations = member(root, "iterations", "");
    if (!resume || !iterations) {
      if (!resume)
        r_.error("resume.finished", "",
                 "the run is not resumable: the file has no \"resume\" "
                 "object (the run ended, or it was written without one)");
      r_.throw_if_any();
    }
    const std::string rp = "/resume";
    out.result.converged = boolean(root, "converged", "");
    if (const OJson* s = member(root, "stop_reason", "", false))
      if (auto text = json_reader::read_string(r_, *s, "/stop_reason"))
        out.result.stop_reason = *text;
    const int H = sc_.num_resources(), Q = sc_.env.num_states();
    out.result.belief.mean = matrix(*resume, "mean", rp, H, Q);
    out.result.belief.variance = matrix(*resume, "variance", rp, H, Q);
    out.result.truth = matrix(*resume, "truth", rp, H, Q);
    // The travel belief: its counts as written.
    out.result.belief.travel = make_prior(sc_).travel;
    if (!out.result.belief.travel.empty())
      if (const OJson* t = member(*resume, "travel", rp))
        travel_counts(*t, rp + "/travel", out.result.belief.travel);
    if (const OJson* s = member(*resume, "stable", rp))
      out.result.stable =
          json_reader::read_integer(r_, *s, rp + "/stable", 0).value_or(0);
    if (const OJson* g = member(*resume, "rng", rp)) {
      std::istringstream in(g->is_string() ? g->get<std::string>() : "");
      in >> out.rng;
      if (!g->is_string() || in.fail())
        r_.error("resume.rng", rp + "/rng",
                 "expected the state of the run's random source, as written");
    }
    const OJson* rounds = member(*resume, "rounds", rp);
    if (!iterations->is_array())
      r_.type_error("/iterations", "an array", *iterations);
    if (rounds && !rounds->is_array())
      r_.type_error(rp + "/rounds", "an array", *rounds);
    r_.throw_if_any();
    if (rounds->size() != iterations->size())
      r_.error("resume.rounds", rp + "/rounds",
               "expected one round per iteration (" +
                   std::to_string(iterations->size()) + "), found " +
                   std::to_string(rounds->size()));
    r_.throw_if_any();
    for (size_t i = 0; i < iterations->size(); ++i) {
      IterationRecord rec =
          iteration((*iterations)[i], "/iterations/" + std::to_string(i));
      round((*rounds)[i], rp + "/rounds/" + std::to_string(i), rec);
      if (rec.iteration != static_cast<int>(i))
        r_.error("resume.iteration", "/iterations/" + std::to_string(i),
                 "expected iteration " + std::to_string(i));
      out.result.iterations.push_back(std::move(rec));
    }
    r_.throw_if_any();
    return out;
  }

 private:
  const OJson* member(const OJson& j, const std::string& key,
                      const std::string& path, bool required = true) {
    if (j.is_object()) {
      const auto it = j.find(key);
      if (it != j.end() && !it->is_null()) return &*it;
    }
    if (required)
      r_.error("resume.missing", path,
               "expected the member '" + key + "' (as catlas run writes it)");
    return nullptr;
  }
  double number(const OJson& j, const std::string& key, const std::string& path,
                double absent = 0, bool required = true) {
    const OJson* v = member(j, key, path, required);
    if (!v) return absent;
    return json_reader::read_number(r_, *v, path + "/" + key,
                                    json_reader::Bound::any())
        .value_or(0);
  }
  bool boolean(const OJson& j, const std::string& key,
               const std::string& path) {
    const OJson* v = member(j, key, path);
    return v ? json_reader::read_bool(r_, *v, path + "/" + key).value_or(false)
             : false;
  }
  std::string text(const OJson& j, const std::string& key,
                   const std::string& path) {
    const OJson* v = member(j, key, path);
    return v ? json_reader::read_string(r_, *v, path + "/" + key).value_or("")
             : "";
  }
  std::map<std::string, double> table(const OJson& j, const std::string& key,
                                      const std::string& path) {
    std::map<std::string, double> out;
    const OJson* v = member(j, key, path);
    if (!v) return out;
    if (!v->is_object()) {
      r_.type_error(path + "/" + key, "an object", *v);
      return out;
    }
    for (auto it = v->begin(); it != v->end(); ++it)
      out[it.key()] = json_reader::read_number(
                          r_, it.value(), path + "/" + key + "/" + it.key(),
                          json_reader::Bound::any())
                          .value_or(0);
    return out;
  }
  // A number, or null for an infinite bound or gap.
  double bound(const OJson& j, const std::string& key,
               const std::string& path) {
    if (j.is_object() && j.contains(key) && j.at(key).is_null()) return kInf;
    return number(j, key, path);
  }
  Eigen::MatrixXd matrix(const OJson& j, const std::string& key,
                         const std::string& path, Eigen::Index rows,
                         Eigen::Index cols) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
    const OJson* v = member(j, key, path);
    if (!v) return m;
    const std::string p = path + "/" + key;
    const bool shaped =
        v->is_array() && static_cast<Eigen::Index>(v->size()) == rows &&
        std::all_of(v->begin(), v->end(), [&](const OJson& row) {
          return row.is_array() &&
                 static_cast<Eigen::Index>(row.size()) == cols;
        });
    if (!shaped) {
      r_.error("resume.shape", p,
               "expected " + std::to_string(rows) + " rows of " +
                   std::to_string(cols) +
                   " numbers (resources x states of the scenario)");
      return m;
    }
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index c = 0; c < cols; ++c)
        m(i, c) = json_reader::read_number(
                      r_, (*v)[i][c],
                      p + "/" + std::to_string(i) + "/" + std::to_string(c),
                      json_reader::Bound::any())
                      .value_or(0);
    return m;
  }

  // Counts of the travel belief, one list per edge of the shape of
  // `counts` (the prior's).
  void travel_counts(const OJson& j, const std::string& p,
                     std::vector<std::vector<double>>& counts) {
    bool shaped = j.is_array() && j.size() == counts.size();
    for (size_t e = 0; shaped && e < counts.size(); ++e)
      shaped = j[e].is_array() && j[e].size() == counts[e].size();
    if (!shaped)
      return r_.error("resume.shape", p,
                      "expected the travel belief's counts, one list per "
                      "edge over its durations");
    for (size_t e = 0; e < counts.size(); ++e)
      for (size_t i = 0; i < counts[e].size(); ++i)
        counts[e][i] = json_reader::read_number(r_, j[e][i],
                                                p + "/" + std::to_string(e) +
                                                    "/" + std::to_string(i),
                                                json_reader::Bound::any())
                           .value_or(0);
  }

  IterationRecord iteration(const OJson& j, const std::string& p) {
    IterationRecord rec;
    if (!j.is_object()) {
      r_.type_error(p, "an iteration record", j);
      return rec;
    }
    rec.iteration = static_cast<int>(number(j, "iteration", p));
    rec.alpha = number(j, "alpha", p);
    rec.status = text(j, "status", p);
    rec.best_bound = bound(j, "best_bound", p);
    rec.gap = bound(j, "gap", p);
    rec.satisfaction_planned = number(j, "satisfaction_planned", p);
    rec.satisfaction_executed = number(j, "satisfaction_executed", p);
    rec.exploration = number(j, "exploration", p);
    rec.estimation_error = table(j, "estimation_error", p);
    rec.uncertainty_total = number(j, "uncertainty_total", p);
    rec.states_observed = static_cast<int>(number(j, "states_observed", p));
    rec.truth_total = table(j, "truth_total", p);
    rec.variables = static_cast<int>(number(j, "variables", p));
    rec.constraints = static_cast<int>(number(j, "constraints", p));
    rec.solve_seconds = number(j, "solve_seconds", p, 0, false);
    rec.build_seconds = number(j, "build_seconds", p, 0, false);
    rec.risk = number(j, "risk", p, 0, false);
    rec.success_probability = number(j, "success_probability", p, 1, false);
    rec.travel_rounds =
        static_cast<int>(number(j, "travel_rounds", p, 0, false));
    rec.travel_error = number(j, "travel_error", p, 0, false);
    if (j.is_object() && j.contains("travel"))
      rec.travel = nlohmann::json::parse(j.at("travel").dump());
    rec.satisfaction_planned_mean =
        j.contains("satisfaction_planned_mean")
            ? number(j, "satisfaction_planned_mean", p)
            : rec.satisfaction_planned;
    if (const OJson* list = member(j, "repairs", p, false)) {
      if (!list->is_array()) r_.type_error(p + "/repairs", "an array", *list);
      for (size_t k = 0; list->is_array() && k < list->size(); ++k)
        rec.repairs.push_back(
            repair((*list)[k], p + "/repairs/" + std::to_string(k)));
    }
    return rec;
  }

  RepairRecord repair(const OJson& j, const std::string& p) {
    RepairRecord x;
    x.time = static_cast<int>(number(j, "time", p));
    if (const OJson* t = member(j, "trigger", p)) {
      const std::string tp = p + "/trigger";
      x.trigger_time = static_cast<int>(number(*t, "time", tp));
      x.robot = text(*t, "robot", tp);
      x.state = text(*t, "state", tp);
      x.resource = text(*t, "resource", tp);
      x.expected = number(*t, "expected", tp);
      x.found = number(*t, "found", tp);
      if (t->is_object() && t->contains("cause"))
        x.cause = text(*t, "cause", tp);
    }
    x.status = text(j, "status", p);
    if (j.is_object() && j.contains("stopped_by"))
      x.stopped_by = text(j, "stopped_by", p);
    x.accepted = boolean(j, "accepted", p);
    x.expected_before = number(j, "expected_before", p);
    x.expected_after = number(j, "expected_after", p);
    x.satisfaction_before = number(j, "satisfaction_before", p);
    x.satisfaction_after = number(j, "satisfaction_after", p);
    x.satisfaction_planned = number(j, "satisfaction_planned_rest", p);
    x.solve_seconds = number(j, "solve_seconds", p, 0, false);
    return x;
  }

  void round(const OJson& j, const std::string& p, IterationRecord& rec) {
    if (!j.is_object()) return r_.type_error(p, "an object", j);
    const int H = sc_.num_resources(), Q = sc_.env.num_states();
    rec.stocks = matrix(j, "stocks", p, H, Q);
    const Eigen::MatrixXd omega = matrix(j, "omega", p, 1, Q);
    rec.omega = omega.row(0).transpose();
    for (auto [key, plan] :
         {std::pair{"plan", &rec.plan}, std::pair{"executed", &rec.executed}}) {
      const OJson* v = member(j, key, p, false);
      if (!v) continue;
      try {
        *plan = plan_from_json(nlohmann::json::parse(v->dump()),
                               r_.file() + " " + p + "/" + key);
      } catch (const InputError& e) {
        for (const Diagnostic& d : e.diagnostics())
          r_.diagnostics().push_back(d);
      }
    }
  }

  const Scenario& sc_;
  Reader r_;
};

}  // namespace

namespace {

// The settings a run's journal keeps: those catlas run takes that the loop
// options hold (the input limits are the command line's).
bool journaled(const SettingRecord& s) {
  LoopOptions probe;
  return s.in("run") && !loop_field(probe, s.id).empty();
}

}  // namespace

nlohmann::json loop_settings_to_json(const LoopOptions& lo) {
  LoopOptions copy = lo;
  nlohmann::json out = nlohmann::json::object();
  for (const SettingRecord& s : user_settings())
    if (journaled(s)) out[s.name] = loop_field(copy, s.id).get();
  out["backend"] = lo.planner.solver.backend;
  // (Only when set, so that the journals of runs without it are unchanged.)
  if (lo.settings.travel_risk >= 0)
    out["travel_risk"] = lo.settings.travel_risk;
  return out;
}

void apply_loop_settings(const nlohmann::json& j, const std::string& file,
                         LoopOptions& lo) {
  const auto fail = [&file](const std::string& path,
                            const std::string& message) {
    throw InputError(
        "resume.settings",
        SourceLocation{file, 0, 0, "/resume/settings" + path},
        "expected the settings catlas run wrote (" + message + ")");
  };
  if (!j.is_object()) fail("", "an object");
  for (const SettingRecord& s : user_settings()) {
    if (!journaled(s)) continue;
    const auto it = j.find(s.name);
    // The search switches came after the first journals: those had them
    // at their defaults (on).
    const bool later = s.id == Setting::kHeuristic ||
                       s.id == Setting::kUntilCases ||
                       s.id == Setting::kUntilSearch;
    if (it == j.end() && later) {
      loop_field(lo, s.id).set(s.default_value);
      continue;
    }
    if (it == j.end()) fail("", "missing '" + s.name + "'");
    const std::string problem = s.check(*it);
    if (!problem.empty()) fail("/" + s.name, s.name + ": " + problem);
    loop_field(lo, s.id).set(*it);
  }
  // The backend is not a number of the table: journals before it had none.
  const auto backend = j.find("backend");
  if (backend == j.end()) {
    lo.planner.solver.backend = "cbc";
  } else if (!backend->is_string() ||
             (*backend != "cbc" && *backend != "cbc-program")) {
    fail("/backend", "backend: expected \"cbc\" or \"cbc-program\"");
  } else {
    lo.planner.solver.backend = backend->get<std::string>();
  }
  // The travel risk: absent when the run planned on the nominal weights.
  const auto travel = j.find("travel_risk");
  if (travel == j.end()) {
    lo.settings.travel_risk = -1;
  } else if (!travel->is_number() ||
             !valid_travel_risk(travel->get<double>())) {
    fail("/travel_risk", "travel_risk: expected a number >= 0 and < 1");
  } else {
    lo.settings.travel_risk = travel->get<double>();
  }
}

nlohmann::json loop_state_to_json(const Scenario& sc, const LoopResult& so_far,
                                  const std::mt19937_64& rng,
                                  nlohmann::json settings) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const IterationRecord& r : so_far.iterations) {
    nlohmann::json round = {{"stocks", matrix_json(r.stocks)},
                            {"omega", matrix_json(r.omega.transpose())}};
    if (!r.plan.robots.empty()) round["plan"] = to_json(r.plan);
    if (!r.executed.robots.empty()) round["executed"] = to_json(r.executed);
    rounds.push_back(std::move(round));
  }
  (void)sc;
  nlohmann::json out = {{"settings", std::move(settings)},
                        {"rng", rng_text(rng)},
                        {"stable", so_far.stable},
                        {"mean", matrix_json(so_far.belief.mean)},
                        {"variance", matrix_json(so_far.belief.variance)},
                        {"truth", matrix_json(so_far.truth)},
                        {"rounds", std::move(rounds)}};
  // The travel belief's counts, only when there is one.
  if (!so_far.belief.travel.empty()) out["travel"] = so_far.belief.travel;
  return out;
}

LoopState read_loop_state(const Scenario& sc, const nlohmann::json& file,
                          const std::string& file_name) {
  return StateReader(sc, file_name).read(OJson::parse(file.dump()));
}

}  // namespace catlas
