// The margin LP on an optimal solution's robot flows.
#include "planner/margin_lp.hpp"

#include <set>
#include <string>
#include <utility>

#include "catlas/tolerance.hpp"

namespace catlas::detail {
namespace {}  // namespace

std::vector<double> spread_margin(const Scenario& sc, const Encoding& enc,
                                  const std::vector<double>& solution,
                                  const SolverOptions& options,
                                  MilpSolver& solver) {
  const MilpModel& model = enc.model;
  CATLAS_CHECK(solution.size() == static_cast<size_t>(model.num_variables()),
               "spread_margin: the solution does not fit the model");
  // The resource predicates a positive claim relies on: same region and
  // start time as a claim with credit, and true in the solution.
  std::set<std::pair<std::vector<int>, int>> claimed;
  enc.for_each_derivation<ClaimDerivation>([&](const ClaimDerivation& d) {
    if (solution[d.var] > kZeroTol) claimed.insert({d.region, d.t});
  });
  struct Protected {
    int stock;  // s[q,h,t] column
    double amount;
  };
  std::vector<Protected> rows;
  enc.for_each_derivation<ResourceDerivation>([&](const ResourceDerivation& d) {
    if (solution[d.var] < 0.5 || !claimed.count({d.region, d.t})) return;
    for (int q : d.region) {
      const Value s = enc.stock(q, d.resource, d.t);
      if (!s.is_constant()) rows.push_back({s.var, d.amount});
    }
  });
  if (rows.empty()) return solution;
  // Robot flows, binaries and integers (window choices, predicates with a
  // threshold above 1) and exploration fixed at the solution; resource flows,
  // stocks, claims and the continuous formula columns free, with J_sat kept:
  // a claim on an instance the formula does not count can drop to 0.
  MilpModel lp = model;
  std::vector<char> free_column(model.num_variables(), 0);
  for (int j = 0; j < model.num_variables(); ++j)
    free_column[j] = model.variable(j).type == VarType::kContinuous;
  enc.for_each_exploration_column([&](int y) { free_column[y] = 0; });
  for (const ResourceFlow& f : enc.resource_flows()) free_column[f.var] = 1;
  for (const LoadSlot& ls : enc.load_slots())
    for (int l : ls.loads)
      if (l != kNoColumn) free_column[l] = 1;
  enc.for_each_stock_column([&](int s) { free_column[s] = 1; });
  for (int j = 0; j < model.num_variables(); ++j) {
    lp.set_objective_coef(j, 0);
    if (!free_column[j]) lp.set_bounds(j, solution[j], solution[j]);
  }
  fix_robot_flows(sc, enc, solution, lp);  // and no flow where no robot goes
  if (!enc.satisfaction.is_constant()) {
    // J_sat no lower, and worth far more than any margin (m, e ≤ 1).
    const int z = enc.satisfaction.var;
    LinExpr keep;
    keep.add(z, 1.0);
    lp.add_row("margin_keeps_satisfaction", keep, solution[z] - kZeroTol, kInf);
    lp.set_objective_coef(z, 1e4);
  }
  lp.set_objective_offset(0);
  lp.set_sense(Sense::kMaximize);
  // m: the least relative surplus; e_i: each one's, capped at 1.
  const int m = lp.add_variable("margin", VarType::kContinuous, 0, 1, 1.0);
  for (size_t i = 0; i < rows.size(); ++i) {
    const Protected& p = rows[i];
    const std::string tag = "[" + std::to_string(i) + "]";
    const int e = lp.add_variable("surplus" + tag, VarType::kContinuous, 0, 1,
                                  0.01 / static_cast<double>(rows.size()));
    LinExpr least, own;
    least.add(p.stock, 1.0).add(m, -p.amount);
    own.add(p.stock, 1.0).add(e, -p.amount);
    lp.add_row("margin" + tag, least, p.amount, kInf);
    lp.add_row("surplus" + tag, own, p.amount, kInf);
  }
  SolverOptions so = options;
  so.mip_start.clear();
  SolveResult r = solver.solve(lp, so);
  if (!has_solution(r.status)) return solution;
  r.values.resize(model.num_variables());
  if (model.max_violation(r.values) > kFeasibilityTol) return solution;
  return r.values;
}

}  // namespace catlas::detail
