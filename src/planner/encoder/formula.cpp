// The formula recursion of the encoder: operators, predicates, tasks and
// their claims (docs/formulation.md sections 5-6); builder.hpp states the
// math.
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "catlas/tolerance.hpp"
#include "planner/encoder/builder.hpp"
#include "planner/encoder/operators.hpp"

namespace catlas::detail {
namespace encoder {

// ---- task instance times ----------------------------------------------------

void Builder::collect_instance_times(const FormulaNode* node, int t) {
  if (!instance_walk_visited_.insert({node, t}).second) return;
  std::visit(
      [&](const auto& n) {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, Task>) {
          if (instance_allowed(n.id, t)) evaluated_instances_.insert({n.id, t});
        } else if constexpr (std::is_same_v<T, And> || std::is_same_v<T, Or>) {
          for (const auto& op : n.operands) collect_instance_times(op.get(), t);
        } else if constexpr (std::is_same_v<T, Eventually> ||
                             std::is_same_v<T, Always>) {
          for (int s = t + n.interval.a; s <= t + n.interval.b; ++s)
            collect_instance_times(n.operand.get(), s);
        } else if constexpr (std::is_same_v<T, Until>) {
          for (int s = t; s <= t + n.interval.b; ++s) {
            if (s < t + n.interval.b) collect_instance_times(n.left.get(), s);
            if (s >= t + n.interval.a) collect_instance_times(n.right.get(), s);
          }
        } else if constexpr (!std::is_same_v<T, TrueFormula>) {
          static_assert(kUnhandledNode<T>,
                        "a formula node kind this visitor does not handle");
        }
      },
      node->value);
}

bool Builder::instance_allowed(int task, int t) const {
  auto it = enc_.options.allowed_starts.find(task);
  if (it == enc_.options.allowed_starts.end()) return true;
  return std::find(it->second.begin(), it->second.end(), t) != it->second.end();
}

// ---- operators --------------------------------------------------------------

Value Builder::weighted_mean(const std::vector<std::pair<Value, double>>& parts,
                             const std::string& name) {
  const Emitted e = emit_mean(enc_.model, parts, name);
  if (!e.fresh) return e.value;
  MeanDerivation d;
  d.var = e.value.var;
  d.constant = e.constant;
  for (const auto& [v, w] : parts)
    if (!v.is_constant()) d.operands.emplace_back(v, w);
  enc_.derivations_.push_back(std::move(d));
  return e.value;
}

Value Builder::max_of(std::vector<Value> operands, const std::string& name,
                      int priority, MaxColumns* out) {
  MaxColumns columns;
  const Emitted e = emit_max(enc_.model, operands, name, &columns);
  if (!e.fresh) return e.value;
  if (out) *out = columns;
  if (priority > 0)
    for (int beta : columns.beta) enc_.model.set_priority(beta, priority);
  MaxDerivation d;
  d.var = e.value.var;
  d.operands = std::move(columns.operands);
  d.beta = std::move(columns.beta);
  d.u = std::move(columns.u);
  enc_.derivations_.push_back(std::move(d));
  return e.value;
}

// ---- predicates -------------------------------------------------------------

Value Builder::capability_predicate(const std::string& label,
                                    const std::string& cap, int count, int t) {
  if (count <= 0) return constant(1);
  auto key = std::make_tuple(label, cap, count, t);
  if (auto it = capability_predicates_.find(key);
      it != capability_predicates_.end())
    return it->second;
  auto region = env_.states_with_label(label);
  if (K_ == 0) {
    // No moves and no flow columns: every robot stays at its start.
    Value v = constant(region.empty() ? 0 : 1);
    for (int q : region) {
      int here = 0;
      for (const Robot& r : sc_.robots)
        if (r.start == q && sc_.classes[r.cls].has(cap)) ++here;
      if (here < count) v = constant(0);
    }
    capability_predicates_.emplace(key, v);
    return v;
  }
  std::vector<LinExpr> rows;
  Value result = constant(0);
  bool possible = !region.empty();
  for (int q : region) {
    LinExpr expr;
    int reachable = 0;
    for (int g = 0; g < sc_.num_classes(); ++g) {
      if (!sc_.classes[g].has(cap)) continue;
      add_occupancy(expr, q, g, t, 1.0);
      if (can_be_at_(g, q, t)) reachable += robots_in_class_[g];
    }
    if (reachable < count || expr.terms.empty()) possible = false;
    rows.push_back(std::move(expr));
  }
  if (possible) {
    std::string name = "zeta_c[pi=" + label + ",c=" + cap +
                       ",n=" + std::to_string(count) +
                       ",t=" + std::to_string(t) + "]";
    // With a threshold of 1 the integer count makes a continuous ζ exact.
    int z = enc_.model.add_variable(
        name, count == 1 ? VarType::kContinuous : VarType::kBinary, 0, 1);
    for (size_t i = 0; i < rows.size(); ++i) {
      rows[i].add(z, -count);
      enc_.model.add_row(name + "@" + qid(region[i]), rows[i], 0, kInf);
    }
    ++enc_.num_predicates;
    result = Value{z, 0};
    CapabilityDerivation d;
    d.var = z;
    d.region = region;
    for (int g = 0; g < sc_.num_classes(); ++g)
      if (sc_.classes[g].has(cap)) d.classes.push_back(g);
    d.count = count;
    d.t = t;
    enc_.derivations_.push_back(std::move(d));
  }
  capability_predicates_[key] = result;
  return result;
}

Value Builder::resource_predicate(const std::string& label, int h,
                                  double amount, int t) {
  if (amount <= 0) return constant(1);
  auto key = std::make_tuple(label, h, amount, t);
  if (auto it = resource_predicates_.find(key);
      it != resource_predicates_.end())
    return it->second;
  auto region = env_.states_with_label(label);
  bool all_constant = true, possible = !region.empty();
  for (int q : region) {
    const Value s = enc_.stock(q, h, t);
    if (!s.is_constant()) {
      all_constant = false;
    } else if (s.constant < amount - kZeroTol) {
      possible = false;
    }
  }
  Value result = constant(0);
  if (possible && all_constant) {
    result = constant(1);
  } else if (possible) {
    std::string name = "zeta_h[pi=" + label + ",h=" + sc_.resources[h].name +
                       ",n=" + fmt(amount) + ",t=" + std::to_string(t) + "]";
    int z = enc_.model.add_variable(name, VarType::kBinary, 0, 1);
    for (int q : region) {
      LinExpr expr;
      double c = add_stock(expr, q, h, t, 1.0);
      if (expr.terms.empty()) continue;  // constant stock already enough
      expr.add(z, -amount);
      enc_.model.add_row(name + "@" + qid(q), expr, -c, kInf);
    }
    ++enc_.num_predicates;
    result = Value{z, 0};
    ResourceDerivation d;
    d.var = z;
    d.region = region;
    d.resource = h;
    d.amount = amount;
    d.t = t;
    enc_.derivations_.push_back(std::move(d));
  }
  resource_predicates_[key] = result;
  return result;
}

// ---- tasks and claims -------------------------------------------------------

Value Builder::encode_task(const Task& task, int t) {
  if (!instance_allowed(task.id, t)) return constant(0);
  const double parts = 1.0 + static_cast<double>(task.resources.size());
  std::vector<std::pair<Value, double>> children;
  if (task.capabilities.empty()) {
    children.emplace_back(constant(1), 1 / parts);
  } else {
    const double w =
        1.0 / (parts * (task.duration + 1) * task.capabilities.size());
    for (int tau = t; tau <= t + task.duration; ++tau)
      for (const auto& [cap, count] : task.capabilities)
        children.emplace_back(capability_predicate(task.label, cap, count, tau),
                              w);
  }
  auto region = env_.states_with_label(task.label);
  bool payable = true;
  for (const auto& [res, amount] : task.resources) {
    int h = sc_.find_resource(res);
    children.emplace_back(resource_predicate(task.label, h, amount, t),
                          1 / parts);
    if (amount <= 0) continue;
    for (int q : region) {
      const Value s = enc_.stock(q, h, t);
      if (s.is_constant() && s.constant < kZeroTol) payable = false;
    }
  }
  std::string name =
      "z[task=" + std::to_string(task.id) + ",t=" + std::to_string(t) + "]";
  Value z;
  if (!payable) {
    z = constant(0);
  } else if (task.resources.empty()) {
    z = weighted_mean(children, name);
  } else {
    // A resource task's value is its claim: a column even when its bound
    // is constant, because the claim consumes what it is paid with.
    Value bound = weighted_mean(children, name + "/bound");
    if (bound.is_constant() && bound.constant <= kZeroTol) {
      z = constant(0);
    } else {
      int var =
          enc_.model.add_variable(name, VarType::kContinuous, 0,
                                  bound.is_constant() ? bound.constant : 1);
      if (!bound.is_constant()) {
        LinExpr le;
        le.add(var, 1).add(bound.var, -1);
        enc_.model.add_row(name, le, -kInf, 0);
      }
      z = Value{var, 0};
      ClaimDerivation d;
      d.var = var;
      d.region = region;
      d.t = t;
      d.task = task.id;
      d.bound = bound;
      enc_.derivations_.push_back(std::move(d));
      for (const auto& [res, amount] : task.resources) {
        if (amount <= 0) continue;
        int h = sc_.find_resource(res);
        for (int q : region)
          claims_on_stock_[{q, h, t}].emplace_back(var, amount);
      }
    }
  }
  enc_.instances.push_back({task.id, t, z});
  return z;
}

void Builder::whole_unit_claims() {
  const std::vector<const Task*> all = tasks(sc_.formula);
  std::vector<UnitsDerivation> units;  // added after the walk over claims
  enc_.for_each_derivation<ClaimDerivation>([&](const ClaimDerivation& d) {
    for (const auto& [res, amount] : all.at(d.task)->resources) {
      const int h = sc_.find_resource(res);
      if (amount <= 0 || sc_.resources[h].divisible) continue;
      bool implied = false;
      for (int q : d.region) {
        if (d.t >= K_ || enc_.stock_columns_(q, h, d.t + 1) == kNoColumn)
          continue;
        auto it = claims_on_stock_.find({q, h, d.t});
        implied =
            implied || (it != claims_on_stock_.end() && it->second.size() == 1);
      }
      if (implied) continue;
      const std::string name = "units[task=" + std::to_string(d.task) +
                               ",t=" + std::to_string(d.t) + ",h=" + res + "]";
      const int u = enc_.model.add_variable(name, VarType::kInteger, 0,
                                            std::floor(amount + kZeroTol));
      LinExpr row;
      row.add(d.var, amount).add(u, -1.0);
      enc_.model.add_row(name, row, 0, 0);
      units.push_back(UnitsDerivation{u, d.var, amount});
    }
  });
  for (UnitsDerivation& d : units) enc_.derivations_.push_back(std::move(d));
}

// The bounds that keep window i of a max alone (Encoding::switch_bounds):
// `ops` the windows' values in order, `columns` what emit_max made of them
// (their columns in order, a constant operand last with u ≤ the largest
// constant).
std::vector<BoundChanges> Builder::switch_bounds(const std::vector<Value>& ops,
                                                 const MaxColumns& columns) {
  std::vector<BoundChanges> out;
  const int m = static_cast<int>(columns.u.size());
  const bool has_constant = m > 0 && columns.operands.back().is_constant();
  int next = 0;  // the column operand of the next column window
  for (const Value& v : ops) {
    BoundChanges keep;
    const int own = v.is_constant() ? -1 : next++;
    for (int i = 0; i < m; ++i) {
      if (i == own) continue;
      const bool constant = has_constant && i == m - 1;
      const double ub = constant && v.is_constant() ? v.constant : 0.0;
      keep.push_back(BoundChange{columns.u[i], 0.0, ub});
    }
    out.push_back(std::move(keep));
  }
  CATLAS_CHECK(next == m - (has_constant ? 1 : 0),
               "switch bounds: the windows and the max's columns differ");
  return out;
}

// ---- the recursion ----------------------------------------------------------

Value Builder::formula_value(const FormulaNode* node, int t) {
  auto key = std::make_pair(node, t);
  if (auto it = formula_values_.find(key); it != formula_values_.end())
    return it->second;
  auto [id_it, fresh] =
      node_numbers_.emplace(node, static_cast<int>(node_numbers_.size()));
  (void)fresh;
  std::string tag =
      "[n=" + std::to_string(id_it->second) + ",t=" + std::to_string(t) + "]";
  Value result = std::visit(
      [&](const auto& n) -> Value {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, TrueFormula>) {
          return constant(1);
        } else if constexpr (std::is_same_v<T, Task>) {
          return encode_task(n, t);
        } else if constexpr (std::is_same_v<T, And>) {
          std::vector<std::pair<Value, double>> parts;
          for (const auto& op : n.operands)
            parts.emplace_back(formula_value(op.get(), t),
                               1.0 / n.operands.size());
          return weighted_mean(parts, "and" + tag);
        } else if constexpr (std::is_same_v<T, Or>) {
          std::vector<Value> ops;
          for (const auto& op : n.operands)
            ops.push_back(formula_value(op.get(), t));
          return max_of(ops, "or" + tag);
        } else if constexpr (std::is_same_v<T, Eventually>) {
          std::vector<Value> ops;
          for (int s = t + n.interval.a; s <= t + n.interval.b; ++s)
            ops.push_back(formula_value(n.operand.get(), s));
          return max_of(ops, "F" + tag);
        } else if constexpr (std::is_same_v<T, Always>) {
          std::vector<std::pair<Value, double>> parts;
          const double w = 1.0 / (n.interval.b - n.interval.a + 1);
          for (int s = t + n.interval.a; s <= t + n.interval.b; ++s)
            parts.emplace_back(formula_value(n.operand.get(), s), w);
          return weighted_mean(parts, "G" + tag);
        } else if constexpr (std::is_same_v<T, Until>) {
          std::vector<Value> ops;
          for (int s = t + n.interval.a; s <= t + n.interval.b; ++s) {
            std::vector<std::pair<Value, double>> parts;
            parts.emplace_back(formula_value(n.right.get(), s), 0.5);
            if (s == t) {
              parts.emplace_back(constant(1), 0.5);
            } else {
              for (int r = t; r < s; ++r)
                parts.emplace_back(formula_value(n.left.get(), r),
                                   0.5 / (s - t));
            }
            ops.push_back(
                weighted_mean(parts, "Uw" + tag + "@" + std::to_string(s)));
          }
          // (the switch first: its window's binaries branched on first)
          const int priority =
              t == 0 && enc_.options.until_switch_first ? 1 : 0;
          MaxColumns columns;
          const Value z = max_of(ops, "U" + tag, priority, &columns);
          if (t == 0 && !columns.u.empty())
            enc_.switch_bounds_[node] = switch_bounds(ops, columns);
          return z;
        } else {
          static_assert(kUnhandledNode<T>,
                        "a formula node kind this visitor does not handle");
        }
      },
      node->value);
  formula_values_[key] = result;
  return result;
}

}  // namespace encoder
}  // namespace catlas::detail
