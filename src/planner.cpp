#include "catlas/planner.hpp"

#include <chrono>
#include <cmath>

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

/// Largest objective the model can reach: J_sat ≤ 1 and every y at 1.
double objective_ceiling(const Encoding& enc) {
  double ceiling =
      enc.satisfaction.is_constant() ? enc.satisfaction.constant : 1.0;
  for (int y : enc.y)
    if (y >= 0) ceiling += enc.model.variable(y).obj;
  return ceiling;
}

/// LP-guided fix-and-solve on `easy`: solve its LP relaxation, send every
/// robot along the time-expanded arcs with the most remaining LP flow (one
/// unit per robot), fix the robot flows to those paths and solve what is left
/// (resources, predicates, claims) as a MILP. Empty plan if a step fails.
Plan lp_guided_plan(const Scenario& sc, const Encoding& easy,
                    const SolverOptions& so, MilpSolver& solver) {
  MilpModel lp = easy.model;
  for (int j = 0; j < lp.num_variables(); ++j)
    lp.set_type(j, VarType::kContinuous);
  SolveResult relaxed = solver.solve(lp, so);
  if (!has_solution(relaxed.status)) return {};
  std::vector<double> residual = relaxed.values;
  const Environment& env = sc.env;
  const int K = easy.horizon;
  std::vector<double> count(easy.model.num_variables(), 0.0);
  for (const Robot& robot : sc.robots) {
    int q = robot.start, k = 0;
    while (k < K) {
      int best = -1, best_var = -1;
      for (int e : env.out_edges(q)) {
        int v = easy.x[easy.x_index(e, robot.cls, k)];
        if (v >= 0 && (best_var < 0 || residual[v] > residual[best_var] + 1e-9))
          best = e, best_var = v;
      }
      if (best_var < 0) return {};  // cannot happen on a feasible model
      residual[best_var] -= 1;
      count[best_var] += 1;
      k += env.edge(best).weight;
      q = env.edge(best).to;
    }
  }
  MilpModel fixed = easy.model;
  for (int e = 0; e < env.num_edges(); ++e)
    for (int g = 0; g < sc.num_classes(); ++g)
      for (int k = 0; k <= K; ++k) {
        int v = easy.x[easy.x_index(e, g, k)];
        if (v >= 0) fixed.set_bounds(v, count[v], count[v]);
      }
  SolveResult r = solver.solve(fixed, so);
  if (!has_solution(r.status)) return {};
  return decode(sc, easy, r.values);
}

/// A constructive plan for `enc`: the model restricted to the latest starts
/// and without exploration, solved by `solver`, or robots waiting; then the
/// exploration local search.
Plan heuristic_plan(const Scenario& sc, const Eigen::MatrixXd& stocks,
                    const Eigen::VectorXd& omega, const Encoding& enc,
                    const PlannerOptions& options, MilpSolver& solver) {
  Plan plan;
  auto fixed = latest_starts(sc.formula);
  if (!fixed.empty() && !enc.satisfaction.is_constant()) {
    EncoderOptions eo = options.encoder;
    eo.alpha = 0;
    eo.allowed_starts = fixed;
    Encoding easy = encode(sc, stocks, omega, eo);
    SolverOptions so = options.solver;
    so.mip_start.clear();
    so.time_limit_s = std::max(1.0, options.solver.time_limit_s / 6);
    plan = lp_guided_plan(sc, easy, so, solver);
    // Then CBC on the easy model, looking only for plans better than that.
    if (!plan.robots.empty())
      so.mip_start = assignment_from_plan(sc, easy, plan);
    so.time_limit_s = std::max(1.0, options.solver.time_limit_s / 3);
    SolveResult r = solver.solve(easy.model, so);
    if (has_solution(r.status)) plan = decode(sc, easy, r.values);
  }
  if (plan.robots.empty()) plan = waiting_plan(sc);
  if (!plan.robots.empty() &&
      options.encoder.alpha * options.encoder.exploration_weight > 0)
    plan = improve_exploration(sc, plan, stocks, omega);
  return plan;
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
      double obj = enc.model.objective_value(start);
      if (options.encoder.travel_penalty == 0 &&
          obj >= objective_ceiling(enc) - 1e-9) {
        proven_by_start = true;
        out.solve.status = SolveStatus::kOptimal;
        out.solve.objective = obj;
        out.solve.best_bound = objective_ceiling(enc);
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
  out.plan = decode(sc, enc, x);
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
