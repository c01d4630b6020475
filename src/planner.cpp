#include "catlas/planner.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "catlas/decoder.hpp"
#include "catlas/heuristic.hpp"

namespace catlas {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

/// For a formula whose top is F[a,b] T or an ∧/∨ of such operands, each of
/// those tasks mapped to its latest start b: the easy model the heuristic
/// solves first. Empty when the formula has another shape.
std::unordered_map<int, std::vector<int>> latest_starts(const Formula& f) {
  std::unordered_map<int, std::vector<int>> out;
  std::vector<Formula> operands;
  if (const auto* a = std::get_if<And>(&f->value)) {
    operands = a->operands;
  } else if (const auto* o = std::get_if<Or>(&f->value)) {
    operands = o->operands;
  } else {
    operands = {f};
  }
  for (const Formula& op : operands) {
    const auto* ev = std::get_if<Eventually>(&op->value);
    if (!ev) continue;
    if (const auto* task = std::get_if<Task>(&ev->operand->value))
      out[task->id] = {ev->interval.b};
  }
  return out;
}

/// Largest objective the model can reach: J_sat at its bound (1 without
/// one) and every y at 1.
double objective_ceiling(const Encoding& enc, std::optional<double> bound) {
  double ceiling = enc.satisfaction.is_constant() ? enc.satisfaction.constant
                                                  : bound.value_or(1.0);
  for (int y : enc.y)
    if (y >= 0) ceiling += enc.model.variable(y).obj;
  return ceiling;
}

/// `enc` with every robot flow x fixed to its value in `flows` (a column
/// vector of the model's size), the rest (resources, predicates, claims,
/// exploration) solved as a MILP and decoded. Empty plan if that fails.
Plan plan_on_flows(const Scenario& sc, const Encoding& enc,
                   const std::vector<double>& flows, const SolverOptions& so,
                   MilpSolver& solver) {
  MilpModel fixed = enc.model;
  for (int v : enc.x)
    if (v >= 0) fixed.set_bounds(v, flows[v], flows[v]);
  SolveResult r = solver.solve(fixed, so);
  if (!has_solution(r.status)) return {};
  return decode(sc, enc, r.values);
}

/// The best constructive plan for `enc` by its objective: for each variant
/// of the greedy delivery routes (latest starts), the robot flows fixed to
/// the routes and the rest of the latest-start model solved by CBC; robots
/// waiting if none; then the exploration local search.
Plan heuristic_plan(const Scenario& sc, const Eigen::MatrixXd& stocks,
                    const Eigen::VectorXd& omega, const Encoding& enc,
                    const PlannerOptions& options, MilpSolver& solver) {
  Plan best;
  double best_objective = -std::numeric_limits<double>::infinity();
  auto consider = [&](Plan plan) {
    if (plan.robots.empty()) return;
    std::vector<double> a = assignment_from_plan(sc, enc, plan);
    if (a.empty() || enc.model.max_violation(a) > 1e-6) return;
    double objective = enc.model.objective_value(a);
    if (objective > best_objective + 1e-9)
      best = std::move(plan), best_objective = objective;
  };
  auto fixed = latest_starts(sc.formula);
  if (!fixed.empty() && !enc.satisfaction.is_constant()) {
    SolverOptions so = options.solver;
    so.mip_start.clear();
    so.time_limit_s = std::max(1.0, options.solver.time_limit_s / 10);
    std::map<int, int> starts;
    for (const auto& [task, times] : fixed) starts[task] = times.front();
    EncoderOptions eo = options.encoder;
    eo.alpha = 0;
    eo.allowed_starts = fixed;
    Encoding easy = encode(sc, stocks, omega, eo);
    for (const Plan& routes : delivery_routes(sc, stocks, starts)) {
      std::vector<double> flows = assignment_from_plan(sc, easy, routes);
      if (!flows.empty()) consider(plan_on_flows(sc, easy, flows, so, solver));
    }
  }
  if (best.robots.empty()) consider(waiting_plan(sc));
  if (!best.robots.empty() &&
      options.encoder.alpha * options.encoder.exploration_weight > 0)
    consider(improve_exploration(sc, best, stocks, omega));
  return best;
}

}  // namespace

Eigen::VectorXd uniform_omega(const Scenario& scenario) {
  const int Q = scenario.env.num_states();
  return Eigen::VectorXd::Constant(Q, Q > 0 ? 1.0 / Q : 0.0);
}

PlanningResult plan_round(const Scenario& sc, const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options, MilpSolver& solver) {
  PlanningResult out;
  auto t0 = std::chrono::steady_clock::now();
  Encoding enc = encode(sc, stocks, omega, options.encoder);
  out.build_seconds = seconds_since(t0);
  out.variables = enc.model.num_variables();
  out.rows = enc.model.num_rows();
  out.integers = enc.model.num_integer();
  // The resource bound as a valid row z_φ ≤ bound: CBC's LP bound starts
  // there instead of near 1 when the stocks cannot pay for every task.
  std::optional<double> bound;
  if (!enc.satisfaction.is_constant())
    bound = satisfaction_bound(sc, stocks, solver);
  if (bound && *bound < 1) {
    LinExpr row;
    row.add(enc.satisfaction.var, 1.0);
    enc.model.add_row("satisfaction_bound", row, -kInf, *bound);
  }
  out.satisfaction_bound = bound.value_or(1.0);
  if (!options.write_lp.empty()) write_lp(enc.model, options.write_lp);
  if (!options.write_mps.empty()) write_mps(enc.model, options.write_mps);

  SolverOptions so = options.solver;
  bool proven_by_start = false;
  if (options.heuristic_start) {
    auto th = std::chrono::steady_clock::now();
    Plan start_plan = heuristic_plan(sc, stocks, omega, enc, options, solver);
    std::vector<double> start = start_plan.robots.empty()
                                    ? std::vector<double>{}
                                    : assignment_from_plan(sc, enc, start_plan);
    if (!start.empty() && enc.model.max_violation(start) <= 1e-6) {
      so.mip_start = start;
      out.heuristic_satisfaction = value_of(enc.satisfaction, start);
      // The start reaches the ceiling of the objective: it is optimal.
      // The start is within the gap of the ceiling: optimal, as CBC would
      // call it, without a search.
      const double obj = enc.model.objective_value(start);
      const double ceiling = objective_ceiling(enc, bound);
      if (options.encoder.travel_penalty == 0 &&
          ceiling - obj <= std::max(1e-9, so.mip_gap * std::abs(obj))) {
        proven_by_start = true;
        out.solve.status = SolveStatus::kOptimal;
        out.solve.objective = obj;
        out.solve.best_bound = std::max(ceiling, obj);
        out.solve.gap =
            (out.solve.best_bound - obj) / std::max(1e-9, std::abs(obj));
        out.solve.values = start;
      }
    }
    out.heuristic_seconds = seconds_since(th);
  }
  // One time budget for the round: the full model gets what is left.
  so.time_limit_s =
      std::max(1.0, options.solver.time_limit_s - out.heuristic_seconds);
  if (!proven_by_start) out.solve = solver.solve(enc.model, so);
  out.solve_seconds = out.solve.seconds + out.heuristic_seconds;
  out.plan.status = to_string(out.solve.status);
  if (!has_solution(out.solve.status)) return out;

  const auto& x = out.solve.values;
  out.milp_satisfaction = value_of(enc.satisfaction, x);
  out.plan = add_margin(sc, decode(sc, enc, x), stocks, omega);
  out.plan.status = to_string(out.solve.status);
  out.check = monitor_plan(sc, out.plan, stocks);
  if (!out.check.feasible) {
    std::string msg = "the monitor finds the decoded plan infeasible:";
    for (const auto& v : out.check.violations) msg += "\n  " + v.to_string();
    throw InternalError(msg);
  }
  if (out.check.satisfaction < out.milp_satisfaction - 1e-6)
    throw InternalError("the monitor scores the plan " +
                        std::to_string(out.check.satisfaction) +
                        " but the MILP claims " +
                        std::to_string(out.milp_satisfaction));
  out.satisfaction = out.check.satisfaction;
  out.exploration = exploration_value(sc, out.plan, omega);
  out.plan.satisfaction = out.satisfaction;
  out.plan.exploration = out.exploration;
  out.plan.objective = out.solve.objective;
  out.plan.statistics = {
      {"milp_satisfaction", out.milp_satisfaction},
      {"objective", out.solve.objective},
      {"best_bound", out.solve.best_bound},
      {"gap", out.solve.gap},
      {"nodes", out.solve.nodes},
      {"variables", out.variables},
      {"constraints", out.rows},
      {"integer_variables", out.integers},
      {"build_seconds", out.build_seconds},
      {"solve_seconds", out.solve_seconds},
      {"heuristic_seconds", out.heuristic_seconds},
      {"heuristic_satisfaction", out.heuristic_satisfaction},
      {"proven_by_start", proven_by_start},
      {"satisfaction_bound", out.satisfaction_bound},
      {"alpha", options.encoder.alpha},
      {"exploration_weight", options.encoder.exploration_weight},
  };
  return out;
}

PlanningResult plan_round(const Scenario& sc, const Eigen::MatrixXd& stocks,
                          const Eigen::VectorXd& omega,
                          const PlannerOptions& options) {
  auto solver = make_cbc_solver();
  return plan_round(sc, stocks, omega, options, *solver);
}

}  // namespace catlas
