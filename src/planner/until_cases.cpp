#include "planner/until_cases.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "catlas/error.hpp"
#include "catlas/monitor.hpp"
#include "catlas/tolerance.hpp"
#include "plan/schedule.hpp"
#include "planner/bound.hpp"
#include "planner/budget.hpp"
#include "planner/graph_start.hpp"
#include "planner/verify.hpp"

namespace catlas::detail {
namespace {

/// The first until φ reaches through ∧ and ∨ only that can be split.
const FormulaNode* split_until(const Formula& f) {
  auto first_of = [](const std::vector<Formula>& operands) {
    for (const Formula& op : operands)
      if (const FormulaNode* n = split_until(op)) return n;
    return static_cast<const FormulaNode*>(nullptr);
  };
  return std::visit(
      Overloaded{
          [](const TrueFormula&) -> const FormulaNode* { return nullptr; },
          [](const Task&) -> const FormulaNode* { return nullptr; },
          [&](const And& a) { return first_of(a.operands); },
          [&](const Or& o) { return first_of(o.operands); },
          // Below F and G an until is evaluated at several times, each with
          // its own switch: one switch for all of them is not exact.
          [](const Eventually&) -> const FormulaNode* { return nullptr; },
          [](const Always&) -> const FormulaNode* { return nullptr; },
          [&](const Until& u) -> const FormulaNode* {
            const int n = u.interval.b - u.interval.a + 1;
            return n > 1 && n <= kMaxUntilCases ? f.get() : nullptr;
          },
      },
      f->value);
}

/// φ with the until `target` switching at c.
Formula with_switch(const Formula& f, const FormulaNode* target, int c) {
  if (f.get() == target) {
    const Until& u = std::get<Until>(f->value);
    return make_formula(Until{{c, c}, u.left, u.right});
  }
  auto mapped = [&](const std::vector<Formula>& operands) {
    std::vector<Formula> out;
    out.reserve(operands.size());
    for (const Formula& op : operands)
      out.push_back(with_switch(op, target, c));
    return out;
  };
  return std::visit(
      Overloaded{
          [&](const TrueFormula&) { return f; },
          [&](const Task&) { return f; },
          [&](const And& a) { return make_formula(And{mapped(a.operands)}); },
          [&](const Or& o) { return make_formula(Or{mapped(o.operands)}); },
          [&](const Eventually&) { return f; },
          [&](const Always&) { return f; },
          [&](const Until&) { return f; },
      },
      f->value);
}

/// The horizon a case may be planned on, exactly: with no exploration
/// reward and no travel penalty the objective looks at no step past
/// bound(φ_c); with a self-loop of weight 1 at every state, a plan on K cut
/// there has each robot at a state by bound(φ_c) + W_max − 1 (it ends the
/// edge it is on, then waits), and a plan on that horizon waits on to K. So
/// the case's optimum is the same on min(K, bound(φ_c) + W_max − 1);
/// otherwise (or where that is K) the case is planned on K.
int case_horizon(const Scenario& sc, const PlannerOptions& options,
                 const Formula& formula) {
  if (options.encoder.alpha * options.encoder.exploration_weight != 0 ||
      options.encoder.travel_penalty != 0)
    return sc.horizon;
  const Environment& env = sc.env;
  int longest = 1;
  for (int q = 0; q < env.num_states(); ++q) {
    const int e = env.self_loop(q);
    if (e < 0 || env.edge(e).weight != 1) return sc.horizon;
  }
  for (int e = 0; e < env.num_edges(); ++e)
    longest = std::max(longest, env.edge(e).weight);
  return std::min(sc.horizon, bound(formula) + longest - 1);
}

/// The plan of a case planned on the shorter horizon of `sub`, on horizon
/// K: each robot walks on, a wait first where it can, so as to be at a
/// state at K (ok[k][q]: a walk from q at k is at a state at K; with
/// case_horizon's self-loops, it waits). nullopt when a robot cannot (the
/// caller then plans the case on K).
std::optional<Plan> walked_out(const Scenario& sub, const Plan& plan, int K) {
  std::optional<Schedule> s = resolve(sub, plan);
  if (!s) return std::nullopt;
  const Environment& env = sub.env;
  const int Q = env.num_states();
  std::vector<std::vector<char>> ok(K + 1, std::vector<char>(Q, 0));
  std::fill(ok[K].begin(), ok[K].end(), 1);
  for (int k = K - 1; k >= 0; --k)
    for (int q = 0; q < Q; ++q)
      for (int e : env.out_edges(q)) {
        const Edge& ed = env.edge(e);
        if (k + ed.weight <= K && ok[k + ed.weight][ed.to]) ok[k][q] = 1;
      }
  for (RobotRoute& route : s->robots) {
    int k = static_cast<int>(route.steps.size()) - 1;
    if (k > K || route.steps.back().on_edge() ||
        !ok[k][route.steps.back().state])
      return std::nullopt;
    while (k < K) {
      const int q = route.steps.back().state;
      int next = -1;
      const int loop = env.self_loop(q);
      auto fits = [&](int e) {
        const Edge& ed = env.edge(e);
        return k + ed.weight <= K && ok[k + ed.weight][ed.to];
      };
      if (loop >= 0 && fits(loop)) next = loop;
      for (int e : env.out_edges(q))
        if (next < 0 && fits(e)) next = e;
      CATLAS_CHECK(next >= 0, "until cases: no step on from a state ok at k");
      k = write_path(route, env, k, {next});
    }
  }
  s->horizon = K;
  Plan out = to_plan(sub, *s);
  out.status = plan.status;
  out.satisfaction = plan.satisfaction;
  out.exploration = plan.exploration;
  out.objective = plan.objective;
  out.statistics = plan.statistics;
  return out;
}

}  // namespace

std::optional<UntilCases> until_cases(const Formula& formula) {
  const FormulaNode* target = split_until(formula);
  if (!target) return std::nullopt;
  UntilCases out;
  out.node = target;
  out.interval = std::get<Until>(target->value).interval;
  for (int c = out.interval.a; c <= out.interval.b; ++c)
    out.formulas.push_back(with_switch(formula, target, c));
  return out;
}

std::optional<PlanningResult> plan_until_cases(
    const Scenario& sc, const Eigen::MatrixXd& stocks,
    const Eigen::VectorXd& omega, const PlannerOptions& options,
    MilpSolver& solver, const UntilCases& cases, const CaseRound& round,
    const PlanningResult* whole_start, const WholeSearch& whole_search,
    const CaseBounds& case_bounds) {
  const auto begin = std::chrono::steady_clock::now();
  auto left_s = [&] {
    return options.solver.time_limit_s -
           std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         begin)
               .count();
  };
  auto stopped = [&] {
    return left_s() <= 0 ||
           (options.solver.stop_requested && options.solver.stop_requested());
  };
  const int n = static_cast<int>(cases.formulas.size());
  Scenario sub = sc;  // one copy: its formula is each case's in turn
  auto set_case = [&](int i, bool own_horizon) {
    sub.formula = cases.formulas[i];
    sub.horizon =
        own_horizon ? case_horizon(sc, options, sub.formula) : sc.horizon;
  };
  // A plan of the whole formula scored by the monitor on every case.
  auto values_on_cases = [&](const Plan& plan) {
    std::vector<double> values(n);
    for (int i = 0; i < n; ++i) {
      set_case(i, false);
      values[i] = monitor_plan(sub, plan, stocks).satisfaction;
    }
    return values;
  };
  // The switch a plan of the whole formula takes: the case it scores best on.
  auto switch_of = [&](const Plan& plan) {
    const std::vector<double> values = values_on_cases(plan);
    int at = 0;
    for (int i = 1; i < n; ++i)
      if (values[i] > values[at] + kZeroTol) at = i;
    return cases.interval.a + at;
  };
  // The whole formula's start: its ceiling caps every case's (each case's
  // value is at most the whole formula's), and proven by it, no case is
  // solved.
  double cap = std::numeric_limits<double>::infinity();
  const bool first_counts =
      whole_start &&
      (has_solution(whole_start->solve.status) ||
       whole_start->solve.status == SolveStatus::kNoSolutionAtLimit);
  if (first_counts && std::isfinite(whole_start->solve.best_bound))
    cap = whole_start->solve.best_bound;
  if (first_counts && whole_start->solve.status == SolveStatus::kOptimal) {
    PlanningResult out = *whole_start;
    out.plan.statistics["until_cases"] = {
        {"interval", {cases.interval.a, cases.interval.b}},
        {"switch", switch_of(out.plan)},
        {"solved", 0},
        {"pruned", n},
        {"cut", 0},
        {"by_whole_start", true},
    };
    return out;
  }
  // Every case's ceiling.
  std::vector<double> sat_bound(n, 1.0), ceiling(n);
  std::vector<std::optional<double>> bound(n);  // on the scenario's horizon
  for (int i = 0; i < n; ++i) {
    set_case(i, false);
    bound[i] = satisfaction_bound(sub, stocks, solver, std::max(1.0, left_s()));
    sat_bound[i] = bound[i].value_or(1.0);
    ceiling[i] =
        std::min(cap, graph_ceiling(sub, omega, options.encoder, bound[i]));
  }
  // The cases' LP bounds cap their ceilings (a margin of 1e-6 for the LP's
  // tolerances).
  // (LP bounds cut by their time, half of what is left, make this round
  // one the time limit shaped: it says so, as a search cut by time does)
  bool lp_bounds = false, lp_cut = false;
  double lp_s = 0;
  if (case_bounds && !stopped()) {
    const auto t_lp = std::chrono::steady_clock::now();
    const double given_s = left_s();
    const auto lp = case_bounds(given_s);
    lp_s = seconds_since(t_lp);
    lp_cut = !lp && lp_s >= 0.49 * given_s;
    if (lp && static_cast<int>(lp->size()) == n) {
      lp_bounds = true;
      for (int i = 0; i < n; ++i)
        ceiling[i] = std::min(
            ceiling[i], (*lp)[i] + 1e-6 * std::max(1.0, std::abs((*lp)[i])));
    }
  }
  // Equal ceilings (the whole bound capping them all, say) in the order of
  // the whole formula's plan's values on them: the case it is closest to
  // first.
  const std::vector<double> whole_value =
      first_counts && has_solution(whole_start->solve.status)
          ? values_on_cases(whole_start->plan)
          : std::vector<double>(n, 0.0);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto higher = [&](int x, int y) {
    if (ceiling[x] != ceiling[y]) return ceiling[x] > ceiling[y];
    return whole_value[x] > whole_value[y];
  };
  std::stable_sort(order.begin(), order.end(), higher);
  // Solve them, best ceiling first.
  std::optional<PlanningResult> best;
  int best_case = -1, solved = 0, pruned = 0;
  // (with the cases' LP bounds the whole search is not made: its bounds are
  // those LPs, which now prune the cases before any is solved)
  bool all_by_start = true, cut = false,
       search_done = !whole_search || lp_bounds, searched = false;
  std::vector<double> upper(n, -std::numeric_limits<double>::infinity());
  long long nodes = 0;
  double build_s = 0, solve_s = 0, heuristic_s = 0, margin_s = 0;
  double best_start = -1;  // the best J_sat of a case's start
  std::string stopped_by;
  // The times of a round of the whole formula or of a case, and what
  // stopped its searches.
  auto count_round = [&](const PlanningResult& r) {
    build_s += r.build_seconds;
    solve_s += r.solve_seconds;
    heuristic_s += r.heuristic_seconds;
    margin_s += r.margin_seconds;
    stopped_by = stronger_stopped_by(stopped_by,
                                     r.plan.statistics.value("stopped_by", ""));
  };
  const bool tied_top =
      n >= 2 &&
      within_gap(ceiling[order[0]], ceiling[order[1]], options.solver.mip_gap);
  if (first_counts && has_solution(whole_start->solve.status)) {
    best = *whole_start;  // best_case −1: the whole formula's start
    count_round(*whole_start);
    best_start = whole_start->heuristic_satisfaction;
  }
  for (int at = 0; at < n; ++at) {
    const int i = order[at];
    if (best &&
        within_gap(ceiling[i], best->solve.objective, options.solver.mip_gap)) {
      upper[i] = ceiling[i];
      ++pruned;
      continue;
    }
    if (stopped()) {
      upper[i] = ceiling[i];
      cut = true;
      continue;
    }
    // Before a second case: the whole formula's search (the switch first,
    // a node budget). Its bound B holds for every plan, so it caps every
    // case (proven, B is its objective and every case is pruned); the cases
    // left are ordered again.
    // (before the first already when the top ceiling is shared: a first
    // case then prunes the others only at that ceiling, which the whole
    // start did not reach)
    if (!search_done && (solved >= 1 || tied_top)) {
      search_done = searched = true;
      std::optional<PlanningResult> r = whole_search(left_s());
      if (r) {
        count_round(*r);
        nodes += r->solve.nodes;
        all_by_start = false;
        // (a search cut by the time limit states no bound)
        const bool known =
            (has_solution(r->solve.status) ||
             r->solve.status == SolveStatus::kNoSolutionAtLimit) &&
            !r->solve.time_cut;
        if (known && std::isfinite(r->solve.best_bound)) {
          const double b = r->solve.best_bound;
          for (int k = 0; k < n; ++k) {
            ceiling[k] = std::min(ceiling[k], b);
            upper[k] = std::min(upper[k], b);
          }
        }
        if (has_solution(r->solve.status) &&
            (!best || r->solve.objective > best->solve.objective + kZeroTol)) {
          best = std::move(*r);
          best_case = -1;
        }
        std::stable_sort(order.begin() + at, order.end(), higher);
        --at;  // the case at `at` again
        continue;
      }
    }
    PlannerOptions o = options;
    o.solver.time_limit_s = left_s();
    set_case(i, true);
    // (the bound was computed on the scenario's horizon: handed over only
    // for a round on it)
    PlanningResult r =
        round(sub, o, sub.horizon == sc.horizon ? &bound[i] : nullptr);
    if (sub.horizon < sc.horizon && has_solution(r.solve.status)) {
      if (std::optional<Plan> p = walked_out(sub, r.plan, sc.horizon)) {
        r.plan = std::move(*p);
      } else {
        set_case(i, false);
        o.solver.time_limit_s = std::max(1e-3, left_s());
        r = round(sub, o, &bound[i]);
      }
    }
    ++solved;
    nodes += r.solve.nodes;
    count_round(r);
    best_start = std::max(best_start, r.heuristic_satisfaction);
    all_by_start =
        all_by_start && r.plan.statistics.value("proven_by_start", false);
    if (r.solve.status == SolveStatus::kInfeasible) continue;
    const bool proven = r.solve.status == SolveStatus::kOptimal;
    upper[i] = proven || std::isfinite(r.solve.best_bound)
                   ? std::min(ceiling[i],
                              std::max(r.solve.best_bound, r.solve.objective))
                   : ceiling[i];
    if (r.plan.status == "solver_failed") upper[i] = ceiling[i];
    if (has_solution(r.solve.status) &&
        (!best || r.solve.objective > best->solve.objective + kZeroTol)) {
      best = std::move(r);
      best_case = i;
    }
  }
  if (!best) return std::nullopt;
  PlanningResult out = std::move(*best);
  const double best_bound = std::max(
      out.solve.objective, *std::max_element(upper.begin(), upper.end()));
  out.solve.best_bound = best_bound;
  out.solve.gap = relative_gap(best_bound, out.solve.objective);
  out.solve.nodes = nodes;
  out.solve.status = !cut && within_gap(best_bound, out.solve.objective,
                                        options.solver.mip_gap)
                         ? SolveStatus::kOptimal
                         : SolveStatus::kFeasible;
  out.build_seconds = build_s;
  out.solve_seconds = solve_s;
  out.heuristic_seconds = heuristic_s;
  out.margin_seconds = margin_s;
  out.satisfaction_bound =
      *std::max_element(sat_bound.begin(), sat_bound.end());
  // The referee on the scenario's own formula (at least the case's value).
  out.check = verify(sc, out.plan, stocks, out.milp_satisfaction);
  out.satisfaction = out.check.satisfaction;
  out.plan.satisfaction = out.satisfaction;
  if (out.plan.status != "solver_failed")
    out.plan.status = to_string(out.solve.status);
  nlohmann::json& st = out.plan.statistics;
  st["best_bound"] = best_bound;
  st["gap"] = std::isfinite(out.solve.gap) ? nlohmann::json(out.solve.gap)
                                           : nlohmann::json(nullptr);
  st["nodes"] = nodes;
  st["build_seconds"] = build_s;
  st["solve_seconds"] = solve_s;
  st["heuristic_seconds"] = heuristic_s;
  st["margin_seconds"] = margin_s;
  st["satisfaction_bound"] = out.satisfaction_bound;
  st["heuristic_satisfaction"] = best_start;
  st["proven_by_start"] = all_by_start && !cut;
  if (cut || lp_cut) stopped_by = "time_limit";
  if (!stopped_by.empty()) st["stopped_by"] = stopped_by;
  st["until_cases"] = {
      {"interval", {cases.interval.a, cases.interval.b}},
      {"switch",
       best_case >= 0 ? cases.interval.a + best_case : switch_of(out.plan)},
      {"solved", solved},
      {"pruned", pruned},
      {"cut", n - solved - pruned},
  };
  if (searched) st["until_cases"]["whole_search"] = true;
  if (lp_bounds) {
    st["until_cases"]["lp_bounds"] = true;
    st["until_cases"]["lp_seconds"] = lp_s;
  }
  return out;
}

}  // namespace catlas::detail
