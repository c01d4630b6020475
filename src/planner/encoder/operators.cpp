#include "planner/encoder/operators.hpp"

#include <algorithm>
#include <cmath>

#include "catlas/tolerance.hpp"

namespace catlas::detail {

Emitted emit_mean(MilpModel& model,
                  const std::vector<std::pair<Value, double>>& parts,
                  const std::string& name) {
  double c = 0;
  LinExpr expr;
  int num_vars = 0;
  for (const auto& [v, w] : parts) {
    if (v.is_constant()) {
      c += w * v.constant;
    } else {
      expr.add(v.var, -w);
      ++num_vars;
    }
  }
  if (num_vars == 0) return Emitted{Value{kNoColumn, c}, false, c};
  if (num_vars == 1 && parts.size() == 1 &&
      std::abs(parts[0].second - 1) < kZeroTol)
    return Emitted{parts[0].first, false, c};
  const int z = model.add_variable(name, VarType::kContinuous, 0, 1);
  expr.add(z, 1.0);
  model.add_row(name, expr, -kInf, c);
  return Emitted{Value{z, 0}, true, c};
}

Emitted emit_max(MilpModel& model, const std::vector<Value>& operands,
                 const std::string& name, MaxColumns* columns) {
  double best = 0;
  std::vector<Value> vars;
  for (const Value& v : operands) {
    if (v.is_constant()) {
      best = std::max(best, v.constant);
    } else {
      vars.push_back(v);
    }
  }
  if (best >= 1 - kZeroTol || vars.empty())
    return Emitted{Value{kNoColumn, best}, false, 0};
  if (vars.size() == 1 && best <= kZeroTol) return Emitted{vars[0], false, 0};
  if (best > kZeroTol) vars.push_back(Value{kNoColumn, best});
  const int z = model.add_variable(name, VarType::kContinuous, 0, 1);
  LinExpr zrow, pick;
  zrow.add(z, 1.0);
  for (size_t i = 0; i < vars.size(); ++i) {
    const std::string suffix = name + "#" + std::to_string(i);
    const int beta =
        model.add_variable("beta" + suffix, VarType::kBinary, 0, 1);
    const double ub = vars[i].is_constant() ? vars[i].constant : 1.0;
    const int u = model.add_variable("u" + suffix, VarType::kContinuous, 0, ub);
    if (!vars[i].is_constant()) {
      LinExpr le;
      le.add(u, 1.0).add(vars[i].var, -1.0);
      model.add_row("u_le_v" + suffix, le, -kInf, 0);
    }
    LinExpr lb;
    lb.add(u, 1.0).add(beta, -1.0);
    model.add_row("u_le_beta" + suffix, lb, -kInf, 0);
    zrow.add(u, -1.0);
    pick.add(beta, 1.0);
    if (columns) {
      columns->operands.push_back(vars[i]);
      columns->beta.push_back(beta);
      columns->u.push_back(u);
    }
  }
  model.add_row(name, zrow, -kInf, 0);
  model.add_row("pick" + name, pick, -kInf, 1);
  return Emitted{Value{z, 0}, true, 0};
}

}  // namespace catlas::detail
