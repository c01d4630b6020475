#include "catlas/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "planner/decoder.hpp"
#include "planner/heuristic.hpp"

namespace catlas {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

/// For a formula whose top is F[a,b] T or an ∧/∨ of such operands, each of
/// those tasks mapped to its window [a,b]. Empty when the formula has
/// another shape.
std::map<int, Interval> eventually_windows(const Formula& f) {
  std::map<int, Interval> out;
  for (const Formula& op : top_level_operands(f)) {
    Interval window;
    if (const Task* task = eventually_task(op, &window)) out[task->id] = window;
  }
  return out;
}

/// Start-time variants that stagger the claims (the easy model otherwise
/// starts every task at its latest start b): for each task S that requests
/// resources and that `plan` claims below 1, and each other windowed task B
/// that requests one of the same resources, S starts at
/// min(b_S, b_B − the longest travel time from a state of S's region to one
/// of B's), if that is in S's window; the others keep their latest starts.
/// A robot bound for B can then lend its load to S at S's start and take
/// the rest on (delivery_routes' relays), so that S's resource predicate
/// holds while it consumes only its claim.
std::vector<std::map<int, int>> staggered_starts(
    const Scenario& sc, const std::map<int, Interval>& windows,
    const Plan& plan) {
  std::map<int, const Task*> by_id;
  for (const Task* task : tasks(sc.formula)) by_id[task->id] = task;
  auto requests = [&](int task, const std::string& h) {
    for (const auto& [name, amount] : by_id.at(task)->resources)
      if (name == h && amount > 0) return true;
    return false;
  };
  std::vector<std::map<int, int>> out;
  for (const auto& [s, window_s] : windows) {
    const Task& task_s = *by_id.at(s);
    if (task_s.resources.empty()) continue;
    double credit = 0;
    for (const Claim& c : plan.claims)
      if (c.task == s) credit = std::max(credit, c.credit);
    if (credit >= 1 - 1e-6) continue;
    std::vector<ShortestPathTree> from_s;
    for (int qs : sc.env.states_with_label(task_s.label))
      from_s.push_back(shortest_path_tree(sc.env, {qs}));
    for (const auto& [b, window_b] : windows) {
      if (b == s) continue;
      bool shared = false;
      for (const auto& [h, amount] : task_s.resources)
        shared = shared || (amount > 0 && requests(b, h));
      if (!shared) continue;
      int travel = 0;
      for (const ShortestPathTree& tree : from_s) {
        for (int qb : sc.env.states_with_label(by_id.at(b)->label))
          travel = tree.time[qb] < 0 ? std::numeric_limits<int>::max() / 2
                                     : std::max(travel, tree.time[qb]);
      }
      const int t = std::min(window_s.b, window_b.b - travel);
      if (t < window_s.a || t >= window_s.b) continue;
      std::map<int, int> starts;
      for (const auto& [task, window] : windows) starts[task] = window.b;
      starts[s] = t;
      if (std::find(out.begin(), out.end(), starts) == out.end())
        out.push_back(std::move(starts));
    }
  }
  return out;
}

/// Largest objective the model can reach: J_sat at its bound (1 without
/// one) and every y at 1.
double objective_ceiling(const Encoding& enc, std::optional<double> bound) {
  double ceiling = enc.satisfaction.is_constant() ? enc.satisfaction.constant
                                                  : bound.value_or(1.0);
  enc.for_each_exploration_column(
      [&](int y) { ceiling += enc.model.variable(y).obj; });
  return ceiling;
}

/// `enc` with every robot flow x fixed to its value in `flows` (a column
/// vector of the model's size), the rest (resources, predicates, claims,
/// exploration) solved as a MILP and decoded. Empty plan if that fails.
Plan plan_on_flows(const Scenario& sc, const Encoding& enc,
                   const std::vector<double>& flows, const SolverOptions& so,
                   MilpSolver& solver) {
  MilpModel fixed = enc.model;
  fix_robot_flows(sc, enc, flows, fixed);
  SolveResult r = solver.solve(fixed, so);
  if (!has_solution(r.status)) return {};
  return decode(sc, enc, r.values);
}

/// The best constructive plan for `enc` by its objective: for each variant
/// of the greedy delivery routes (latest starts, then staggered starts when
/// a task is left short), the robot flows fixed to the routes and the rest
/// of the easy model for those starts solved by CBC; robots waiting if none;
/// then the exploration local search. Stops trying routes once a plan is
/// within `gap` of `ceiling`.
Plan heuristic_plan(const Scenario& sc, const Eigen::MatrixXd& stocks,
                    const Eigen::VectorXd& omega, const Encoding& enc,
                    const PlannerOptions& options, double ceiling,
                    MilpSolver& solver) {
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
  auto reached_ceiling = [&] {
    return !best.robots.empty() &&
           ceiling - best_objective <=
               std::max(1e-9,
                        options.solver.mip_gap * std::abs(best_objective));
  };
  const auto windows = eventually_windows(sc.formula);
  if (!windows.empty() && !enc.satisfaction.is_constant()) {
    SolverOptions so = options.solver;
    so.mip_start.clear();
    so.time_limit_s = std::max(1.0, options.solver.time_limit_s / 10);
    auto try_starts = [&](const std::map<int, int>& starts) {
      EncoderOptions eo = options.encoder;
      eo.alpha = 0;
      for (const auto& [task, t] : starts) eo.allowed_starts[task] = {t};
      Encoding easy = encode(sc, stocks, omega, eo);
      for (const Plan& routes : delivery_routes(sc, stocks, starts)) {
        if (reached_ceiling()) return;
        std::vector<double> flows = assignment_from_plan(sc, easy, routes);
        if (!flows.empty())
          consider(plan_on_flows(sc, easy, flows, so, solver));
      }
    };
    std::map<int, int> latest;
    for (const auto& [task, window] : windows) latest[task] = window.b;
    try_starts(latest);
    if (!best.robots.empty())
      for (const auto& starts : staggered_starts(sc, windows, best))
        try_starts(starts);
  }
  if (best.robots.empty()) consider(waiting_plan(sc));
  if (!best.robots.empty() &&
      options.encoder.alpha * options.encoder.exploration_weight > 0)
    consider(improve_exploration(sc, best, stocks, omega));
  return best;
}

}  // namespace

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
    Plan start_plan = heuristic_plan(sc, stocks, omega, enc, options,
                                     objective_ceiling(enc, bound), solver);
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
  // Without a start, CBC's preprocessing with its feasibility pump has
  // called a plan optimal at the root with a better one feasible (3/4 where
  // 1 holds: the two-carrier test "margin spreads spare stock"); the search
  // then runs without preprocessing. (With a start it already does.)
  if (!proven_by_start && so.mip_start.empty())
    so.extra_args.insert(so.extra_args.begin(), {"-preprocess", "off"});
  if (!proven_by_start) out.solve = solver.solve(enc.model, so);
  out.solve_seconds = out.solve.seconds + out.heuristic_seconds;
  out.plan.status = to_string(out.solve.status);
  if (!has_solution(out.solve.status)) return out;

  const auto& x = out.solve.values;
  out.milp_satisfaction = value_of(enc.satisfaction, x);
  // The margin: spare belief stock spread over the claims along the robots'
  // paths (an LP), then top-ups and detours.
  auto tm = std::chrono::steady_clock::now();
  SolverOptions margin_options = options.solver;
  margin_options.time_limit_s = std::max(1.0, options.solver.time_limit_s / 10);
  const std::vector<double> spread =
      spread_margin(sc, enc, x, margin_options, solver);
  out.plan = add_margin(sc, decode(sc, enc, spread), stocks, omega);
  out.margin_seconds = seconds_since(tm);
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
      {"margin_seconds", out.margin_seconds},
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
