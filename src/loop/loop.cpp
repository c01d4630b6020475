#include "catlas/loop.hpp"

#include <cmath>

#include "catlas/error.hpp"
#include "catlas/tolerance.hpp"

namespace catlas {

Executor simulator_executor(const Scenario& scenario, std::mt19937_64& rng) {
  return [&scenario, &rng](const Plan& plan, int) {
    Execution ex = execute_plan(scenario, plan);
    ExecutionOutcome out;
    out.satisfaction = ex.report.satisfaction;
    out.observations = observe(scenario, ex.executed, rng);
    out.states_observed = static_cast<int>(ex.observed_states.size());
    out.executed = std::move(ex.executed);
    return out;
  };
}

WorldExecutor world_simulator(std::mt19937_64& rng) {
  return [&rng](const Plan& plan, int, const Belief&, const Scenario& world) {
    Execution ex = execute_plan(world, plan);
    ExecutionOutcome out;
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
  return o;
}

LoopOptions loop_options(const Scenario& sc) {
  LoopOptions o;
  o.settings = sc.loop;
  o.planner = planner_options(sc);
  return o;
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
  LoopResult result;
  result.repair = options.repair;
  CATLAS_CHECK(valid_risk(options.settings.risk),
               "risk level outside [0, 0.5)");
  result.belief = make_prior(sc);
  const LoopSettings& settings = options.settings;
  const bool reset = sc.dynamics.reset;
  Scenario world = sc;  // its truth is the truth of the current iteration
  int stable = 0;
  for (int i = 0; i < settings.max_iterations; ++i) {
    if (options.stop_requested && options.stop_requested()) {
      result.interrupted = true;
      break;
    }
    const PlannerOptions po = round_planner_options(options, i);
    Eigen::MatrixXd stocks = risk_stocks(sc, result.belief, settings.risk);
    Eigen::VectorXd omega = uncertainty_map(sc, result.belief);
    PlanningResult planned = plan_round(sc, stocks, omega, po);
    IterationRecord rec;
    rec.iteration = i;
    rec.alpha = po.encoder.alpha;
    rec.status = planned.plan.status;
    rec.best_bound = planned.solve.best_bound;
    rec.gap = planned.solve.gap;
    rec.build_seconds = planned.build_seconds;
    rec.solve_seconds = planned.solve_seconds;
    rec.variables = planned.variables;
    rec.constraints = planned.rows;
    rec.truth_total = totals(world);
    rec.stocks = stocks;
    rec.omega = omega;
    if (!has_solution(planned.solve.status)) {
      // No plan this round: nothing is executed or observed.
      rec.estimation_error = estimation_error(world, result.belief);
      rec.uncertainty_total = uncertainty_total(result.belief);
      result.iterations.push_back(rec);
      if (observer) observer(result.iterations.back());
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
    rec.states_observed = outcome.states_observed;
    update_belief(result.belief, outcome.observations);
    if (!reset) world.truth = carried_over(world, outcome);
    // Against the truth the next iteration faces (the same truth with reset).
    rec.estimation_error = estimation_error(world, result.belief);
    rec.uncertainty_total = uncertainty_total(result.belief);
    predict(result.belief, sc.dynamics.process_variance);
    rec.plan = std::move(planned.plan);
    rec.executed = std::move(outcome.executed);
    if (!result.iterations.empty()) {
      double change = std::abs(rec.satisfaction_planned -
                               result.iterations.back().satisfaction_planned);
      stable = change < settings.tolerance ? stable + 1 : 0;
    }
    // A round whose solver failed planned on a fallback: no sign of
    // convergence.
    if (!planned.reason.empty()) stable = 0;
    // At least as planned: a plan on the risk stocks (or repaired) may
    // achieve more than it planned; on the mean without repair executed is
    // never above planned, so this is "equal" there.
    bool executed_as_planned =
        rec.satisfaction_executed > rec.satisfaction_planned - kFeasibilityTol;
    result.iterations.push_back(std::move(rec));
    if (observer) observer(result.iterations.back());
    // Without reset the world changes: a stable plan on it says nothing about
    // the next iteration, so the loop runs its iteration budget.
    if (reset && stable >= settings.patience && executed_as_planned) {
      result.converged = true;
      break;
    }
  }
  if (options.oracle && !result.interrupted) {
    PlannerOptions po = options.planner;
    po.encoder.alpha = 0;
    po.encoder.exploration_weight = settings.exploration_weight;
    PlanningResult oracle = plan_round(sc, sc.truth, uniform_omega(sc), po);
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

}  // namespace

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
    // risk-aware stocks and repair (issue 14): only when in use, so that
    // results without them are what they were.
    if (r.risk > 0) {
      it["risk"] = r.risk;
      it["satisfaction_planned_mean"] = r.satisfaction_planned_mean;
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
  if (result.oracle_satisfaction)
    out["oracle"] = {{"satisfaction", *result.oracle_satisfaction}};
  return out;
}

}  // namespace catlas
