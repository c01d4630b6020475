// The independent monitor (docs/formulation.md sections 3-6). It reads only the
// scenario, the environment and the formula AST, never the MILP encoder.
#include "catlas/monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>
#include <utility>

#include "catlas/io.hpp"
#include "catlas/tolerance.hpp"
#include "check/replay.hpp"
#include "check/schedule_monitor.hpp"

namespace catlas {

std::string Violation::to_string() const {
  std::string where = robot.empty() ? "" : "robot " + robot;
  if (t >= 0) {
    if (!where.empty()) where += ", ";
    where += "t=" + std::to_string(t);
  }
  return (where.empty() ? "" : where + ": ") + message + " [" + id + "]";
}

namespace {

namespace check = detail::check;
using check::add;
using check::num;
using check::Signals;
using check::StockReplay;
using check::TaskInfo;

// ---------------------------------------------------------------------------
// Partial satisfaction (docs/formulation.md section 6)

class Evaluator {
 public:
  explicit Evaluator(const StockReplay& rep)
      : info_(rep.tasks), sig_(rep.signals), rep_(rep) {}

  double value(const Formula& f, int t) {
    if (!f) return 1;
    std::vector<double>& memo = memo_[f.get()];
    if (t < static_cast<int>(memo.size()) && !std::isnan(memo[t]))
      return memo[t];
    const double v = std::visit(
        Overloaded{[](const TrueFormula&) { return 1.0; },
                   [&](const Task& task) { return task_value(task, t); },
                   [&](const And& a) {
                     if (a.operands.empty()) return 1.0;
                     double sum = 0;
                     for (const auto& o : a.operands) sum += value(o, t);
                     return sum / a.operands.size();
                   },
                   [&](const Or& o) {
                     double best = 0;
                     for (const auto& x : o.operands)
                       best = std::max(best, value(x, t));
                     return best;
                   },
                   [&](const Eventually& e) {
                     double best = 0;
                     for (int s = t + e.interval.a; s <= t + e.interval.b; ++s)
                       best = std::max(best, value(e.operand, s));
                     return best;
                   },
                   [&](const Always& g) {
                     double sum = 0;
                     for (int s = t + g.interval.a; s <= t + g.interval.b; ++s)
                       sum += value(g.operand, s);
                     return sum / (g.interval.b - g.interval.a + 1);
                   },
                   [&](const Until& u) { return until_value(u, t); }},
        f->value);
    std::vector<double>& slot = memo_[f.get()];
    if (t >= static_cast<int>(slot.size()))
      slot.resize(t + 1, std::numeric_limits<double>::quiet_NaN());
    slot[t] = v;
    return v;
  }

 private:
  double task_value(const Task& task, int t) const {
    const TaskInfo& info = info_.at(task.id);
    if (info.needs.empty()) return sig_.task_predicates(info, t);
    auto it = rep_.credit.find({task.id, t});
    return it == rep_.credit.end() ? 0.0 : it->second;
  }

  // max over t' in t+[a,b] of ½(z2(t') + mean_{t'' in [t, t')} z1(t'')),
  // an empty mean being 1.
  double until_value(const Until& u, int t) {
    double best = 0;
    double sum = 0;
    for (int s = t; s <= t + u.interval.b; ++s) {
      if (s >= t + u.interval.a) {
        const double mean = s == t ? 1.0 : sum / (s - t);
        best = std::max(best, 0.5 * (value(u.right, s) + mean));
      }
      if (s < t + u.interval.b) sum += value(u.left, s);
    }
    return best;
  }

  const std::map<int, TaskInfo>& info_;
  const Signals& sig_;
  const StockReplay& rep_;
  std::unordered_map<const FormulaNode*, std::vector<double>> memo_;
};

void check_declared_stocks(const Scenario& sc, const Plan& plan,
                           std::vector<Violation>& out) {
  for (const auto& [name, by_state] : plan.stocks) {
    const int h = sc.find_resource(name);
    if (h < 0)
      add(out, "monitor.stocks", "", -1,
          "declared stocks name the unknown resource \"" + name + "\"");
    for (const auto& [state, a] : by_state) {
      const std::string what = "declared stock of " + name + " at " + state;
      if (sc.env.find_state(state) < 0)
        add(out, "monitor.stocks", "", -1, what + " names an unknown state");
      else if (!std::isfinite(a) || a < 0)
        add(out, "monitor.stocks", "", -1,
            what + " is " + num(a) + ", expected a non-negative amount");
      else if (h >= 0 && !sc.resources[h].divisible &&
               std::abs(a - std::round(a)) > feasibility_slack(a))
        add(out, "monitor.stocks", "", -1,
            what + " is " + num(a) + ", expected an integer (indivisible)");
    }
  }
}

// Replays a resolved plan from `initial` (strict: what it asks for and does
// not get is a violation) and scores it into `report` (with the stocks of
// every step when `stock_history`).
void score(const Scenario& scenario, const check::ResolvedPlan& resolved,
           const Eigen::MatrixXd& initial, bool stock_history,
           MonitorReport& report) {
  std::vector<Violation>& out = report.violations;
  StockReplay rep = check::replay_stocks(
      scenario, resolved, initial, check::PickupPolicy::kStrict, out,
      /*record_after=*/false, {}, stock_history);
  Evaluator evaluator(rep);
  report.satisfaction =
      std::clamp(evaluator.value(scenario.formula, 0), 0.0, 1.0);
  report.satisfied = report.satisfaction >= 1 - kZeroTol;
  report.claim_credit = rep.counted;
  report.stocks = std::move(rep.signals.stocks);
  report.feasible = out.empty();
}

}  // namespace

MonitorReport monitor_plan(const Scenario& scenario, const Plan& plan,
                           const Eigen::MatrixXd& initial) {
  CATLAS_CHECK(initial.rows() == scenario.num_resources() &&
                   initial.cols() == scenario.env.num_states(),
               "initial stocks must be H x Q");
  const int horizon = scenario.horizon;
  MonitorReport report;
  std::vector<Violation>& out = report.violations;

  if (plan.horizon != horizon)
    add(out, "monitor.horizon", "", -1,
        "plan horizon " + std::to_string(plan.horizon) +
            " differs from the scenario's K = " + std::to_string(horizon));
  check_declared_stocks(scenario, plan, out);

  const check::ResolvedPlan resolved = check::resolve_plan(scenario, plan, out);
  score(scenario, resolved, initial, /*stock_history=*/true, report);
  return report;
}

namespace detail {

MonitorReport monitor_schedule(const Scenario& scenario,
                               const Schedule& schedule,
                               const Eigen::MatrixXd& initial,
                               bool stock_history) {
  CATLAS_CHECK(initial.rows() == scenario.num_resources() &&
                   initial.cols() == scenario.env.num_states(),
               "initial stocks must be H x Q");
  MonitorReport report;
  std::vector<Violation>& out = report.violations;
  if (schedule.horizon != scenario.horizon)
    add(out, "monitor.horizon", "", -1,
        "plan horizon " + std::to_string(schedule.horizon) +
            " differs from the scenario's K = " +
            std::to_string(scenario.horizon));
  const check::ResolvedPlan resolved =
      check::resolve_schedule(scenario, schedule, out);
  score(scenario, resolved, initial, stock_history, report);
  return report;
}

}  // namespace detail

Eigen::MatrixXd declared_stocks(const Scenario& scenario, const Plan& plan) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(scenario.num_resources(),
                                            scenario.env.num_states());
  std::vector<Diagnostic> problems;
  auto problem = [&](std::string path, std::string message) {
    SourceLocation where;
    where.file = plan.file;
    where.json_path = std::move(path);
    problems.push_back(
        Diagnostic{"plan.stocks", std::move(where), std::move(message), {}});
  };
  for (const auto& [name, by_state] : plan.stocks) {
    const int h = scenario.find_resource(name);
    const std::string path = "/stocks" + json_pointer_key(name);
    if (h < 0) {
      problem(path, "unknown resource \"" + name + "\"");
      continue;
    }
    for (const auto& [state, a] : by_state) {
      const int q = scenario.env.find_state(state);
      if (q < 0)
        problem(path + json_pointer_key(state),
                "unknown state \"" + state + "\"");
      else
        s(h, q) = a;
    }
  }
  if (!problems.empty()) throw InputError(problems);
  return s;
}

}  // namespace catlas
