// An upper bound on J_sat from the stocks alone (the resource bound).
#include <algorithm>
#include <cmath>
#include <optional>

#include "catlas/planner.hpp"
#include "catlas/tolerance.hpp"

namespace catlas {
namespace {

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
  SolveResult r = solver.solve(m, so);
  // The search is complete: its bound (≥ the best value) is the bound.
  if (r.status == SolveStatus::kOptimal)
    return std::min(1.0, std::max(r.objective, r.best_bound) + kSolverTol);
  return 1.0;  // no proof: the trivial bound
}

}  // namespace

std::optional<double> satisfaction_bound(const Scenario& sc,
                                         const Eigen::MatrixXd& stocks,
                                         MilpSolver& solver) {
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
  so.time_limit_s = 10;
  so.mip_gap = 0;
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

}  // namespace catlas
