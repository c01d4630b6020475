// Upper bounds on J_sat: the resource bound of a flat formula and the
// formula bound of any shape (docs/planner.md, "Bounds").
#include "planner/bound.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "catlas/planner.hpp"
#include "catlas/tolerance.hpp"
#include "planner/encoder.hpp"
#include "planner/encoder/operators.hpp"

namespace catlas::detail {
namespace {

/// The bound models' node limit: kBoundNodesPerColumn a column, at least
/// kMinBoundNodes (a search stopped there keeps the bound it proved).
constexpr long long kBoundNodesPerColumn = 10;
constexpr long long kMinBoundNodes = 1000;
long long bound_nodes(const MilpModel& m) {
  return std::max(kMinBoundNodes, kBoundNodesPerColumn * m.num_variables());
}
/// The bounds are proofs, solved without CBC's preprocessing: with it (and
/// the feasibility pump) CBC called a solution of 0.25 optimal on a formula
/// bound model whose optimum is 0.5 (docs/cbc.md, "Preprocessing off
/// without a start"), and a bound below the optimum cuts the optimum off.
constexpr Presolve kBoundPresolve = Presolve::kOff;

/// The resource bound of the tasks in `group` (their values averaged), or 1
/// when none requests a resource.
double group_bound(const Scenario& sc, const Eigen::MatrixXd& stocks,
                   const std::vector<const Task*>& group,
                   const SolverOptions& so, MilpSolver& solver) {
  const int n = static_cast<int>(group.size());
  const int H = sc.num_resources();
  MilpModel m;
  m.set_sense(Sense::kMaximize);
  std::vector<int> z(n);
  // zeta[i][h]: task i's resource predicate for h holds (-1: not requested).
  std::vector<std::vector<int>> zeta(n, std::vector<int>(H, -1));
  // use[i][h] = rs(h)·|R|: what z = 1 consumes, and what ζ = 1 needs present.
  std::vector<std::vector<double>> use(n, std::vector<double>(H, 0.0));
  for (int i = 0; i < n; ++i) {
    const Task& task = *group[i];
    const double states =
        static_cast<double>(sc.env.states_with_label(task.label).size());
    z[i] = m.add_variable("z[" + std::to_string(i) + "]", VarType::kContinuous,
                          0, 1, 1.0 / n);
    LinExpr mean;
    mean.add(z[i], 1.0 + task.resources.size());
    for (const auto& [name, amount] : task.resources) {
      int h = sc.find_resource(name);
      use[i][h] = amount * states;
      zeta[i][h] =
          m.add_variable("zeta[" + std::to_string(i) + "," + name + "]",
                         VarType::kBinary, 0, 1, 0);
      mean.add(zeta[i][h], -1.0);
      if (!sc.resources[h].divisible && amount > 0) {
        // A claim consumes whole units of an indivisible resource.
        const int units = m.add_variable(
            "units[" + std::to_string(i) + "," + name + "]", VarType::kInteger,
            0, std::floor(amount + kZeroTol), 0);
        LinExpr whole;
        whole.add(z[i], amount).add(units, -1.0);
        m.add_row("units[" + std::to_string(i) + "," + name + "]", whole, 0, 0);
      }
    }
    // z ≤ (1 + Σ_h ζ_h) / (1 + |rs|): the capability child is at most 1.
    m.add_row("value[" + std::to_string(i) + "]", mean, -kInf, 1.0);
  }
  for (int h = 0; h < H; ++h) {
    const double total = stocks.row(h).sum();
    LinExpr consumed;  // Σ_i z_i·use_ih ≤ S_h
    bool any = false;
    for (int i = 0; i < n; ++i) {
      if (zeta[i][h] < 0) continue;
      any = true;
      consumed.add(z[i], use[i][h]);
      // ζ_ih = 1 needs use_ih in the region at once.
      if (use[i][h] > total) m.set_bounds(zeta[i][h], 0, 0);
    }
    if (any)
      m.add_row("consumed[" + sc.resources[h].name + "]", consumed, -kInf,
                total);
  }
  SolverOptions limited = so;
  limited.node_limit = bound_nodes(m);
  SolveResult r = solver.solve(m, limited);
  // The search is complete: its bound (≥ the best value) is the bound.
  if (r.status == SolveStatus::kOptimal)
    return std::min(1.0, std::max(r.objective, r.best_bound) + kSolverTol);
  return 1.0;  // no proof: the trivial bound
}

/// The formula bound's model (see formula_bound): every evaluated instance
/// (ψ, t) of the formula gets the value the monitor's rules give it, with the
/// predicates replaced by what reachability and the stock totals allow.
class FormulaBound {
 public:
  FormulaBound(const Scenario& sc, const Eigen::MatrixXd& stocks)
      : sc_(sc), total_(stocks.rowwise().sum()), use_(sc.num_resources()) {
    model_.set_sense(Sense::kMaximize);
    // Earliest arrivals: one tree per robot start.
    for (const Robot& r : sc.robots)
      if (!trees_.count(r.start))
        trees_.emplace(r.start, shortest_path_tree(sc.env, {r.start}));
  }

  /// The bound, or nullopt when the model grows past kMaxColumns or the
  /// search proves nothing.
  std::optional<double> solve(MilpSolver& solver, double time_limit_s) {
    Value root;
    if (!value(sc_.formula, 0, root)) return std::nullopt;
    if (root.is_constant()) return std::min(1.0, root.constant + kSolverTol);
    for (int h = 0; h < sc_.num_resources(); ++h)
      if (!use_[h].terms.empty())
        model_.add_row("consumed[" + sc_.resources[h].name + "]", use_[h],
                       -kInf, total_(h));
    model_.set_objective_coef(root.var, 1.0);
    SolverOptions so;
    so.time_limit_s = time_limit_s;
    so.node_limit = bound_nodes(model_);
    so.mip_gap = 0;
    so.threads = 1;
    so.presolve = kBoundPresolve;
    const SolveResult r = solver.solve(model_, so);
    double b = kInf;
    if (r.status == SolveStatus::kOptimal)
      b = std::max(r.objective, r.best_bound);
    else if (has_solution(r.status) ||
             r.status == SolveStatus::kNoSolutionAtLimit)
      b = r.best_bound;  // an unfinished search: its bound still holds
    if (!std::isfinite(b)) return std::nullopt;
    return std::min(1.0, b + kSolverTol);
  }

  static constexpr int kMaxColumns = 20000;
  /// Values (ψ, t) looked up at most (constants need no column, so the
  /// columns alone do not bound the work).
  static constexpr int kMaxEvaluations = 2000000;

 private:
  bool value(const Formula& f, int t, Value& out) {
    // Every lookup counts: windows of windows repeat them.
    if (++evaluations_ > kMaxEvaluations) return false;
    const auto key = std::make_pair(f.get(), t);
    auto it = memo_.find(key);
    if (it != memo_.end()) {
      out = it->second;
      return true;
    }
    if (model_.num_variables() > kMaxColumns) return false;
    const bool ok = std::visit(
        Overloaded{
            [&](const TrueFormula&) {
              out = Value{kNoColumn, 1.0};
              return true;
            },
            [&](const Task& task) { return task_value(task, t, out); },
            [&](const And& a) {
              // (An ∧ without operands, made only in code: 1, as the monitor.)
              if (a.operands.empty()) {
                out = Value{kNoColumn, 1.0};
                return true;
              }
              std::vector<std::pair<Value, double>> parts;
              for (const Formula& op : a.operands) {
                Value v;
                if (!value(op, t, v)) return false;
                parts.emplace_back(v, 1.0 / a.operands.size());
              }
              out = mean(parts);
              return true;
            },
            [&](const Or& o) {
              std::vector<Value> ops;
              for (const Formula& op : o.operands) {
                Value v;
                if (!value(op, t, v)) return false;
                ops.push_back(v);
              }
              out = max(ops);
              return true;
            },
            [&](const Eventually& e) {
              std::vector<Value> ops;
              for (int s = t + e.interval.a; s <= t + e.interval.b; ++s) {
                Value v;
                if (!value(e.operand, s, v)) return false;
                ops.push_back(v);
              }
              out = max(ops);
              return true;
            },
            [&](const Always& g) {
              std::vector<std::pair<Value, double>> parts;
              const double w = 1.0 / (g.interval.b - g.interval.a + 1);
              for (int s = t + g.interval.a; s <= t + g.interval.b; ++s) {
                Value v;
                if (!value(g.operand, s, v)) return false;
                parts.emplace_back(v, w);
              }
              out = mean(parts);
              return true;
            },
            [&](const Until& u) {
              std::vector<Value> windows;
              for (int s = t + u.interval.a; s <= t + u.interval.b; ++s) {
                std::vector<std::pair<Value, double>> parts;
                Value right;
                if (!value(u.right, s, right)) return false;
                parts.emplace_back(right, 0.5);
                if (s == t) parts.emplace_back(Value{kNoColumn, 1.0}, 0.5);
                for (int r = t; r < s; ++r) {
                  Value left;
                  if (!value(u.left, r, left)) return false;
                  parts.emplace_back(left, 0.5 / (s - t));
                }
                windows.push_back(mean(parts));
              }
              out = max(windows);
              return true;
            },
        },
        f->value);
    if (ok) memo_.emplace(key, out);
    return ok;
  }

  /// The first τ at which the capability predicate (c, m) of `task` can
  /// hold: every region state can host m robots with c by then (their m-th
  /// earliest arrival); kUnreachable when some state never can. Computed
  /// once per task and capability.
  int capability_from(const Task& task, const std::string& capability, int m) {
    if (m <= 0) return 0;
    const auto key = std::make_pair(task.id, capability);
    auto it = earliest_.find(key);
    if (it != earliest_.end()) return it->second;
    int from = 0;
    std::vector<int> arrivals;
    for (int q : sc_.env.states_with_label(task.label)) {
      arrivals.clear();
      for (const Robot& r : sc_.robots) {
        if (!sc_.classes[r.cls].has(capability)) continue;
        const int arrival = trees_.at(r.start).time[q];
        if (arrival >= 0) arrivals.push_back(arrival);
      }
      if (static_cast<int>(arrivals.size()) < m) {
        from = kUnreachable;
        break;
      }
      std::nth_element(arrivals.begin(), arrivals.begin() + (m - 1),
                       arrivals.end());
      from = std::max(from, arrivals[m - 1]);
    }
    earliest_.emplace(key, from);
    return from;
  }

  bool task_value(const Task& task, int t, Value& out) {
    const std::vector<int>& region = sc_.env.states_with_label(task.label);
    // The predicate value with every predicate at its largest.
    double cap = 1;
    if (!task.capabilities.empty()) {
      double held = 0;
      for (int tau = t; tau <= t + task.duration; ++tau)
        for (const auto& [c, m] : task.capabilities)
          held += tau >= capability_from(task, c, m) ? 1 : 0;
      cap = held / ((task.duration + 1) * task.capabilities.size());
    }
    double present = 0;
    for (const auto& [name, amount] : task.resources) {
      const int h = sc_.find_resource(name);
      present += amount * region.size() <= total_(h) + kZeroTol ? 1 : 0;
    }
    const double p = (cap + present) / (1.0 + task.resources.size());
    if (task.resources.empty()) {
      out = Value{kNoColumn, p};
      return true;
    }
    // A resource task is its claim: at most p, paid from the stock totals.
    const std::string name =
        "c[" + std::to_string(task.id) + "," + std::to_string(t) + "]";
    out.var = model_.add_variable(name, VarType::kContinuous, 0, p, 0);
    for (const auto& [rname, amount] : task.resources) {
      const int h = sc_.find_resource(rname);
      if (amount <= 0) continue;
      use_[h].add(out.var, amount * region.size());
      if (!sc_.resources[h].divisible) {
        const int units =
            model_.add_variable("units" + name + "," + rname, VarType::kInteger,
                                0, std::floor(amount + kZeroTol), 0);
        LinExpr whole;
        whole.add(out.var, amount).add(units, -1.0);
        model_.add_row("units" + name + "," + rname, whole, 0, 0);
      }
    }
    return true;
  }

  /// z ≤ Σ w_i v_i and z ≤ max_i v_i, as the encoder writes them.
  Value mean(const std::vector<std::pair<Value, double>>& parts) {
    return emit_mean(model_, parts, "mean" + std::to_string(next_++)).value;
  }
  Value max(const std::vector<Value>& ops) {
    return emit_max(model_, ops, "max" + std::to_string(next_++)).value;
  }

  const Scenario& sc_;
  Eigen::VectorXd total_;
  std::vector<LinExpr> use_;
  MilpModel model_;
  std::map<int, ShortestPathTree> trees_;
  std::map<std::pair<const FormulaNode*, int>, Value> memo_;
  std::map<std::pair<int, std::string>, int> earliest_;
  int evaluations_ = 0;
  int next_ = 0;
};

/// Whether `f` is an ∧ or ∨ of F[a,b] T operands (or one such operand): the
/// shape the resource bound reads.
bool flat(const Formula& f) {
  for (const Formula& op : top_level_operands(f))
    if (!eventually_task(op)) return false;
  return true;
}

}  // namespace

std::optional<double> formula_bound(const Scenario& sc,
                                    const Eigen::MatrixXd& stocks,
                                    MilpSolver& solver, double time_limit_s) {
  return FormulaBound(sc, stocks).solve(solver, time_limit_s);
}

std::optional<double> satisfaction_bound(const Scenario& sc,
                                         const Eigen::MatrixXd& stocks,
                                         MilpSolver& solver,
                                         double time_limit_s) {
  if (!flat(sc.formula)) return formula_bound(sc, stocks, solver, time_limit_s);
  const std::vector<Formula> operands = top_level_operands(sc.formula);
  const bool mean = !std::holds_alternative<Or>(sc.formula->value);
  std::vector<const Task*> group;
  for (const Formula& op : operands) {
    const Task* task = eventually_task(op);
    if (task && !task->resources.empty()) group.push_back(task);
  }
  if (group.empty()) return std::nullopt;
  const int others = static_cast<int>(operands.size() - group.size());
  SolverOptions so;
  so.time_limit_s = time_limit_s;
  so.mip_gap = 0;
  so.presolve = kBoundPresolve;
  if (mean) {
    double b = group_bound(sc, stocks, group, so, solver);
    return (b * group.size() + others) / operands.size();
  }
  if (others > 0) return 1.0;
  double best = 0;
  for (const Task* task : group)
    best = std::max(best, group_bound(sc, stocks, {task}, so, solver));
  return best;
}

}  // namespace catlas::detail
