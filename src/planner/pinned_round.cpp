// A round that keeps a prefix (pinned_round.hpp).
#include "planner/pinned_round.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "catlas/error.hpp"
#include "catlas/monitor.hpp"
#include "catlas/tolerance.hpp"
#include "plan/schedule.hpp"
#include "planner/bound.hpp"
#include "planner/budget.hpp"
#include "planner/candidates.hpp"
#include "planner/decoder.hpp"
#include "planner/encoder.hpp"
#include "planner/exact_solve.hpp"

namespace catlas::detail {

namespace {

// Fixes the model's columns as the pins say; `a` is the pins' plan as an
// assignment of the unpinned model.
void pin_columns(const Scenario& sc, const PrefixPins& pins,
                 const std::vector<double>& a, Encoding& enc) {
  MilpModel& m = enc.model;
  const int K = enc.horizon();
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j) {
    const int g = sc.robots[j].cls;
    const int until = std::min(pins.until.at(j), K + 1);
    for (int e = 0; e < enc.num_edges(); ++e)
      for (int t = 0; t < until; ++t) {
        const int v = enc.robot_flow(e, g, t);
        if (v != kNoColumn) m.set_bounds(v, a[v], a[v]);
      }
  }
  for (const ResourceFlow& f : enc.resource_flows()) {
    if (f.k < pins.k)
      m.set_bounds(f.var, a[f.var], a[f.var]);
    else if (a[f.var] > 0)
      m.set_bounds(f.var, std::min(a[f.var], m.variable(f.var).ub),
                   m.variable(f.var).ub);
  }
  std::map<int, int> duration;
  for_each_task(sc.formula,
                [&](const Task& t) { duration[t.id] = t.duration; });
  std::map<std::pair<int, int>, double> claimed;
  for (const Claim& c : pins.plan.claims)
    claimed[{c.task, c.t}] = std::max(claimed[{c.task, c.t}], c.credit);
  enc.for_each_derivation<ClaimDerivation>([&](const ClaimDerivation& d) {
    if (d.t >= pins.k) return;
    const double paid = a[d.var];
    if (d.t + duration[d.task] <= pins.k) {
      m.set_bounds(d.var, paid, paid);
    } else {
      auto it = claimed.find({d.task, d.t});
      const double claim = it == claimed.end() ? 0 : it->second;
      m.set_bounds(
          d.var, 0,
          std::min(m.variable(d.var).ub, std::max(paid, std::min(1.0, claim))));
    }
  });
}

}  // namespace

PlanningResult plan_pinned_round(const Scenario& sc,
                                 const Eigen::MatrixXd& stocks,
                                 const Eigen::VectorXd& omega,
                                 const PlannerOptions& options,
                                 MilpSolver& solver, const PrefixPins& pins) {
  CATLAS_CHECK(pins.until.size() == sc.robots.size(),
               "one pinned time per robot");
  PlanningResult out;
  const RoundBudget budget(options.solver.time_limit_s,
                           std::chrono::steady_clock::now(),
                           options.solver.stop_requested);
  auto t0 = std::chrono::steady_clock::now();
  std::optional<Encoding> built;
  try {
    built = encode(sc, stocks, omega, options.encoder, budget.end());
  } catch (const DeadlinePassed& stage) {
    out.build_seconds = seconds_since(t0);
    out.reason = std::string("the time limit passed while ") + stage.what();
    out.solve.status = SolveStatus::kNoSolutionAtLimit;
    out.plan.status = to_string(out.solve.status);
    return out;
  }
  Encoding& enc = *built;
  out.build_seconds = seconds_since(t0);
  out.variables = enc.model.num_variables();
  out.rows = enc.model.num_rows();
  out.integers = enc.model.num_integer();
  const std::optional<Schedule> prefix = resolve(sc, pins.plan);
  const std::vector<double> a = prefix
                                    ? assignment_from_schedule(sc, enc, *prefix)
                                    : std::vector<double>{};
  if (static_cast<int>(a.size()) != enc.model.num_variables()) {
    // The prefix is not a plan of the model: nothing to keep it by.
    out.reason = "the executed prefix is not a plan of the model";
    out.solve.status = SolveStatus::kInfeasible;
    out.plan.status = to_string(out.solve.status);
    return out;
  }
  pin_columns(sc, pins, a, enc);
  std::optional<Candidate> start = make_candidate(sc, enc, *prefix);
  for (const Plan& other : pins.starts) {
    const std::optional<Schedule> schedule = resolve(sc, other);
    if (!schedule) continue;
    std::optional<Candidate> c = make_candidate(sc, enc, *schedule);
    if (c && (!start || c->objective > start->objective)) start = std::move(c);
  }
  std::optional<double> bound = pins.satisfaction_bound;
  if (!bound && !enc.satisfaction.is_constant())
    bound = satisfaction_bound(sc, stocks, solver, budget.candidate_solve_s());
  if (bound && *bound < 1 && !enc.satisfaction.is_constant()) {
    // z_φ ≤ bound, a valid row: CBC's LP bound starts there.
    LinExpr row;
    row.add(enc.satisfaction.var, 1.0);
    enc.model.add_row("satisfaction_bound", row, -kInf, *bound);
  }
  const double ceiling = objective_ceiling(sc, enc, bound);
  // A start at the ceiling is the proof; else CBC from the start (its
  // incumbent), stopped by its node budget, scaled down for large models
  // (the same search on every machine), with the time limit as the safety
  // net.
  std::optional<SolveResult> proof =
      start ? proof_by_start(*start, ceiling, options.solver.mip_gap,
                             options.encoder.travel_penalty)
            : std::nullopt;
  // Settled at the satisfaction bound (a repair round): the start, a stop
  // by work.
  const bool settled = options.settle_at_satisfaction_bound && start &&
                       value_of(enc.satisfaction, start->assignment) >=
                           bound.value_or(1.0) - kFeasibilityTol;
  if (proof) {
    out.solve = *proof;
  } else if (settled) {
    out.solve = start_as_incumbent(*start, ceiling);
  } else {
    SolverOptions so = options.solver;
    so.node_limit = search_work(sc).repair_nodes_for(enc.model.num_variables());
    out.solve = solve_exact(enc, start, so, budget, ceiling, solver,
                            StartUse::kIncumbent);
  }
  out.solve_seconds = out.solve.seconds;
  // What stopped the search short of a proof: its node budget (the same on
  // every machine) or the time limit.
  const bool short_of_proof =
      out.solve.status == SolveStatus::kFeasible ||
      out.solve.status == SolveStatus::kNoSolutionAtLimit;
  const char* stopped_by = !short_of_proof      ? nullptr
                           : out.solve.time_cut ? "time_limit"
                                                : "work";
  if (!has_solution(out.solve.status) && start) {
    out.solve = start_as_incumbent(*start, ceiling);
  }
  out.plan.status = to_string(out.solve.status);
  if (stopped_by) out.plan.statistics["stopped_by"] = stopped_by;
  if (!has_solution(out.solve.status)) return out;
  out.milp_satisfaction = value_of(enc.satisfaction, out.solve.values);
  const Schedule plan = decode_schedule(sc, enc, out.solve.values);
  out.plan = to_plan(sc, plan);
  if (stopped_by) out.plan.statistics["stopped_by"] = stopped_by;
  out.check = monitor_plan(sc, out.plan, stocks);
  if (!out.check.feasible) {
    std::string msg = "the monitor finds the pinned round's plan infeasible:";
    for (const auto& v : out.check.violations) msg += "\n  " + v.to_string();
    throw InternalError(msg);
  }
  if (out.check.satisfaction < out.milp_satisfaction - kFeasibilityTol)
    throw InternalError("the monitor scores the pinned round's plan " +
                        std::to_string(out.check.satisfaction) +
                        " but the MILP claims " +
                        std::to_string(out.milp_satisfaction));
  out.satisfaction = out.check.satisfaction;
  out.exploration = exploration_value(sc, plan, omega);
  out.plan.status = to_string(out.solve.status);
  out.plan.satisfaction = out.satisfaction;
  out.plan.exploration = out.exploration;
  out.plan.objective = out.solve.objective;
  return out;
}

}  // namespace catlas::detail
