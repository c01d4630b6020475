// The MILP encoder of docs/formulation.md sections 3-8. See encoder.hpp for the
// math of every constraint family.
#include "planner/encoder.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_map>

namespace catlas {
namespace {

/// The concatenation of `parts` in one allocation (model names are built
/// for every column and row).
template <class... Parts>
std::string cat(const Parts&... parts) {
  const std::string_view views[] = {std::string_view(parts)...};
  size_t size = 0;
  for (std::string_view v : views) size += v.size();
  std::string out;
  out.reserve(size);
  for (std::string_view v : views) out.append(v);
  return out;
}

constexpr double kEps = 1e-9;

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// Everything the encoder needs while it builds one model.
class Builder {
 public:
  Builder(const Scenario& sc, const Eigen::MatrixXd& stocks,
          const Eigen::VectorXd& omega, const EncoderOptions& options)
      : sc_(sc), env_(sc.env), K_(sc.horizon) {
    enc_.horizon = K_;
    enc_.num_states = env_.num_states();
    enc_.num_edges = env_.num_edges();
    enc_.num_classes = sc.num_classes();
    enc_.num_resources = sc.num_resources();
    enc_.stocks = stocks;
    enc_.omega = omega;
    enc_.options = options;
    CATLAS_CHECK(stocks.rows() == sc.num_resources() &&
                     stocks.cols() == env_.num_states(),
                 "stocks must be H x Q");
    CATLAS_CHECK(omega.size() == env_.num_states(),
                 "omega must have Q entries");
    class_size_.assign(sc.num_classes(), 0);
    for (const Robot& r : sc.robots) ++class_size_[r.cls];
  }

  Encoding build() {
    collect_instance_times(sc_.formula.get(), 0);
    robot_reachability();
    reserve_model();
    create_robot_flows();
    resource_reachability();
    create_resource_flows();
    enc_.satisfaction = encode(sc_.formula.get(), 0);
    robot_flow_rows();
    resource_rows();
    exploration();
    objective();
    enc_.model.set_sense(Sense::kMaximize);
    return std::move(enc_);
  }

 private:
  // ---- indexing helpers -------------------------------------------------
  int at_index(int g, int q, int k) const {
    return (g * env_.num_states() + q) * (K_ + 1) + k;
  }
  int rq_index(int h, int q, int k) const {
    return (h * env_.num_states() + q) * (K_ + 1) + k;
  }
  const std::string& qid(int q) const { return env_.state(q).id; }
  const std::string& edge_name(int e) {
    if (edge_names_.empty()) {
      edge_names_.reserve(env_.num_edges());
      for (const Edge& ed : env_.edges())
        edge_names_.push_back(cat(qid(ed.from), ">", qid(ed.to)));
    }
    return edge_names_[e];
  }

  // ---- task instance times ------------------------------------------------
  // Which (task, t) instances the formula evaluates; resources are only
  // useful where such an instance can consume them.
  void collect_instance_times(const FormulaNode* node, int t) {
    if (!visited_.insert({node, t}).second) return;
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, Task>) {
            if (instance_allowed(n.id, t)) instance_times_.insert({n.id, t});
          } else if constexpr (std::is_same_v<T, And> ||
                               std::is_same_v<T, Or>) {
            for (const auto& op : n.operands)
              collect_instance_times(op.get(), t);
          } else if constexpr (std::is_same_v<T, Eventually> ||
                               std::is_same_v<T, Always>) {
            for (int s = t + n.interval.a; s <= t + n.interval.b; ++s)
              collect_instance_times(n.operand.get(), s);
          } else if constexpr (std::is_same_v<T, Until>) {
            for (int s = t; s <= t + n.interval.b; ++s) {
              if (s < t + n.interval.b) collect_instance_times(n.left.get(), s);
              if (s >= t + n.interval.a)
                collect_instance_times(n.right.get(), s);
            }
          }
        },
        node->value);
  }
  bool instance_allowed(int task, int t) const {
    auto it = enc_.options.allowed_starts.find(task);
    if (it == enc_.options.allowed_starts.end()) return true;
    return std::find(it->second.begin(), it->second.end(), t) !=
           it->second.end();
  }

  // ---- robot flows ----------------------------------------------------------
  void robot_reachability() {
    const int Q = env_.num_states(), G = sc_.num_classes();
    // alive[q][k]: from q at k some walk ends at a state exactly at K.
    alive_.assign(Q * (K_ + 1), 0);
    for (int q = 0; q < Q; ++q) alive_[q * (K_ + 1) + K_] = 1;
    for (int k = K_ - 1; k >= 0; --k)
      for (int q = 0; q < Q; ++q)
        for (int e : env_.out_edges(q)) {
          const Edge& ed = env_.edge(e);
          if (k + ed.weight <= K_ && alive_[ed.to * (K_ + 1) + k + ed.weight]) {
            alive_[q * (K_ + 1) + k] = 1;
            break;
          }
        }
    // at[g][q][k]: some class-g robot can be at q at exactly k.
    at_.assign(G * Q * (K_ + 1), 0);
    for (const Robot& r : sc_.robots) at_[at_index(r.cls, r.start, 0)] = 1;
    for (int g = 0; g < G; ++g)
      for (int k = 0; k < K_; ++k)
        for (int q = 0; q < Q; ++q) {
          if (!at_[at_index(g, q, k)]) continue;
          for (int e : env_.out_edges(q)) {
            const Edge& ed = env_.edge(e);
            int arrive = k + ed.weight;
            if (arrive <= K_ && alive_[ed.to * (K_ + 1) + arrive])
              at_[at_index(g, ed.to, arrive)] = 1;
          }
        }
  }

  /// Room in the model for what it will get (over-estimated: untouched
  /// capacity costs address space only): the robot flows, a resource flow
  /// per robot flow and resource, a stock per state, resource and time, and
  /// rows of about the same number.
  void reserve_model() {
    const int E = env_.num_edges(), G = sc_.num_classes(),
              H = sc_.num_resources(), Q = env_.num_states();
    int moves = 0;
    for (int e = 0; e < E; ++e) {
      const Edge& ed = env_.edge(e);
      for (int g = 0; g < G; ++g)
        for (int k = 0; k + ed.weight <= K_; ++k)
          moves += class_size_[g] > 0 && at_[at_index(g, ed.from, k)] &&
                   alive_[ed.to * (K_ + 1) + k + ed.weight];
    }
    const int stocks = Q * H * (K_ + 1);
    enc_.model.reserve(moves * (1 + 2 * H) + stocks + 4 * Q,
                       2 * stocks + Q * G * (K_ + 1) + moves);
  }

  void create_robot_flows() {
    const int E = env_.num_edges(), G = sc_.num_classes();
    enc_.x.assign(E * G * (K_ + 1), -1);
    for (int e = 0; e < E; ++e) {
      const Edge& ed = env_.edge(e);
      for (int g = 0; g < G; ++g) {
        if (class_size_[g] == 0) continue;
        for (int k = 0; k + ed.weight <= K_; ++k) {
          if (!at_[at_index(g, ed.from, k)] ||
              !alive_[ed.to * (K_ + 1) + k + ed.weight])
            continue;
          enc_.x[enc_.x_index(e, g, k)] = enc_.model.add_variable(
              cat("x[e=", edge_name(e), ",g=", sc_.classes[g].name,
                  ",k=", std::to_string(k), "]"),
              VarType::kInteger, 0, class_size_[g]);
        }
      }
    }
  }

  /// n[q,g,k] as a sum of x columns: departures for k < K, arrivals at K.
  void add_occupancy(LinExpr& expr, int q, int g, int k, double coef) const {
    if (k < K_) {
      for (int e : env_.out_edges(q)) {
        int v = enc_.x[enc_.x_index(e, g, k)];
        if (v >= 0) expr.add(v, coef);
      }
    } else {
      for (int e : env_.in_edges(q)) {
        int k0 = k - env_.edge(e).weight;
        if (k0 < 0) continue;
        int v = enc_.x[enc_.x_index(e, g, k0)];
        if (v >= 0) expr.add(v, coef);
      }
    }
  }

  void robot_flow_rows() {
    const int Q = env_.num_states(), G = sc_.num_classes();
    std::vector<int> eta(G * Q, 0);
    for (const Robot& r : sc_.robots) ++eta[r.cls * Q + r.start];
    for (int g = 0; g < G; ++g) {
      if (class_size_[g] == 0) continue;
      for (int q = 0; q < Q; ++q)
        for (int k = 0; k < K_; ++k) {
          LinExpr expr;
          add_occupancy(expr, q, g, k, 1.0);
          for (int e : env_.in_edges(q)) {
            int k0 = k - env_.edge(e).weight;
            if (k0 < 0) continue;
            int v = enc_.x[enc_.x_index(e, g, k0)];
            if (v >= 0) expr.add(v, -1.0);
          }
          double rhs = k == 0 ? eta[g * Q + q] : 0.0;
          if (expr.terms.empty() && rhs == 0) continue;
          enc_.model.add_row(cat("flow[q=", qid(q), ",g=", sc_.classes[g].name,
                                 ",k=", std::to_string(k), "]"),
                             expr, rhs, rhs);
        }
    }
  }

  // ---- resources
  // -------------------------------------------------------------
  bool can_carry(int g, int h) const {
    return class_size_[g] > 0 && sc_.classes[g].capacity.of(h) > kEps;
  }
  /// Some class able to carry h has a flow column on (e, k).
  bool carrier_exists(int e, int h, int k) const {
    for (int g = 0; g < sc_.num_classes(); ++g)
      if (can_carry(g, h) && enc_.x[enc_.x_index(e, g, k)] >= 0) return true;
    return false;
  }

  void resource_reachability() {
    const int Q = env_.num_states(), H = sc_.num_resources();
    // need: (h, q, t) where an instance of a task requesting h may consume.
    need_.assign(H * Q * (K_ + 1), 0);
    for (const Task* task : tasks(sc_.formula)) {
      auto region = env_.states_with_label(task->label);
      for (const auto& [res, amount] : task->resources) {
        int h = sc_.find_resource(res);
        if (amount <= 0) continue;
        for (const auto& [id, t] : instance_times_)
          if (id == task->id)
            for (int q : region) need_[rq_index(h, q, t)] = 1;
      }
    }
    // useful: the stock at (q,k) can still reach a need.
    useful_.assign(H * Q * (K_ + 1), 0);
    for (int h = 0; h < H; ++h)
      for (int k = K_; k >= 0; --k)
        for (int q = 0; q < Q; ++q) {
          bool u = need_[rq_index(h, q, k)] ||
                   (k < K_ && useful_[rq_index(h, q, k + 1)]);
          for (int e : env_.out_edges(q)) {
            if (u) break;
            const Edge& ed = env_.edge(e);
            if (ed.from == ed.to || k + ed.weight > K_) continue;
            u = useful_[rq_index(h, ed.to, k + ed.weight)] &&
                carrier_exists(e, h, k);
          }
          useful_[rq_index(h, q, k)] = u;
        }
    // present: some amount of h can lie at q at k.
    present_.assign(H * Q * (K_ + 1), 0);
    total_.assign(H, 0.0);
    for (int h = 0; h < H; ++h) {
      for (int q = 0; q < Q; ++q) {
        total_[h] += enc_.stocks(h, q);
        if (enc_.stocks(h, q) > kEps) present_[rq_index(h, q, 0)] = 1;
      }
      for (int k = 0; k < K_; ++k)
        for (int q = 0; q < Q; ++q) {
          if (!present_[rq_index(h, q, k)]) continue;
          present_[rq_index(h, q, k + 1)] = 1;
          for (int e : env_.out_edges(q)) {
            const Edge& ed = env_.edge(e);
            if (ed.from == ed.to || k + ed.weight > K_) continue;
            if (carrier_exists(e, h, k))
              present_[rq_index(h, ed.to, k + ed.weight)] = 1;
          }
        }
    }
  }

  bool stock_matters(int h, int q, int k) const {
    return present_[rq_index(h, q, k)] && useful_[rq_index(h, q, k)];
  }

  void create_resource_flows() {
    const int Q = env_.num_states(), H = sc_.num_resources(),
              G = sc_.num_classes();
    // Stocks: constant B at k = 0 and wherever nothing can lie.
    enc_.s.assign(Q * H * (K_ + 1), -1);
    enc_.stock_constant.assign(Q * H * (K_ + 1), 0.0);
    for (int q = 0; q < Q; ++q)
      for (int h = 0; h < H; ++h) {
        enc_.stock_constant[enc_.s_index(q, h, 0)] = enc_.stocks(h, q);
        for (int k = 1; k <= K_; ++k) {
          if (!stock_matters(h, q, k)) continue;
          enc_.s[enc_.s_index(q, h, k)] = enc_.model.add_variable(
              cat("s[q=", qid(q), ",h=", sc_.resources[h].name,
                  ",k=", std::to_string(k), "]"),
              type_of(h), 0, total_[h]);
        }
      }
    // Flows per carrier group (uniform-capacity classes / per-resource ones).
    for (int e = 0; e < env_.num_edges(); ++e) {
      const Edge& ed = env_.edge(e);
      if (ed.from == ed.to) continue;
      for (int k = 0; k + ed.weight <= K_; ++k)
        for (int h = 0; h < H; ++h) {
          if (!stock_matters(h, ed.from, k) ||
              !useful_[rq_index(h, ed.to, k + ed.weight)])
            continue;
          for (int group = 0; group < 2; ++group) {
            bool uniform = group == 0;
            double cap = 0;
            for (int g = 0; g < G; ++g)
              if (sc_.classes[g].capacity.uniform == uniform &&
                  can_carry(g, h) && enc_.x[enc_.x_index(e, g, k)] >= 0)
                cap += capacity(g, h) * class_size_[g];
            if (cap <= kEps) continue;
            int var = enc_.model.add_variable(
                cat("r[e=", edge_name(e), ",h=", sc_.resources[h].name,
                    ",k=", std::to_string(k), uniform ? ",U]" : ",P]"),
                type_of(h), 0, std::min(total_[h], cap));
            enc_.flows.push_back({e, h, k, var, uniform});
          }
        }
    }
  }

  VarType type_of(int h) const {
    return sc_.resources[h].divisible ? VarType::kContinuous
                                      : VarType::kInteger;
  }
  double capacity(int g, int h) const { return effective_capacity(sc_, g, h); }

  /// Adds s[q,h,k] to expr with coefficient coef; returns the constant part.
  double add_stock(LinExpr& expr, int q, int h, int k, double coef) const {
    int v = enc_.s[enc_.s_index(q, h, k)];
    if (v >= 0) {
      expr.add(v, coef);
      return 0;
    }
    return coef * enc_.stock_constant[enc_.s_index(q, h, k)];
  }

  void resource_rows() {
    const int Q = env_.num_states(), H = sc_.num_resources();
    // Outflows and inflows per (q, h, k).
    std::vector<std::vector<int>> out(Q * H * (K_ + 1)), in(Q * H * (K_ + 1));
    for (const auto& f : enc_.flows) {
      const Edge& ed = env_.edge(f.edge);
      out[enc_.s_index(ed.from, f.resource, f.k)].push_back(f.var);
      in[enc_.s_index(ed.to, f.resource, f.k + ed.weight)].push_back(f.var);
    }
    for (int h = 0; h < H; ++h)
      for (int q = 0; q < Q; ++q)
        for (int k = 0; k <= K_; ++k) {
          LinExpr rest;  // s[k] - out(k) - use(k)
          double c = add_stock(rest, q, h, k, 1.0);
          bool has_outflow = false;
          for (int v : out[enc_.s_index(q, h, k)])
            rest.add(v, -1.0), has_outflow = true;
          if (auto it = uses_.find({q, h, k}); it != uses_.end())
            for (auto [v, coef] : it->second)
              rest.add(v, -coef), has_outflow = true;
          const bool balance = k < K_ && enc_.s[enc_.s_index(q, h, k + 1)] >= 0;
          if (!balance && !has_outflow) continue;
          const std::string tag =
              cat("[q=", qid(q), ",h=", sc_.resources[h].name,
                  ",k=", std::to_string(k), "]");
          if (balance) {
            // s[k+1] - rest - in(k+1) = 0
            LinExpr bal = rest;
            for (auto& term : bal.terms) term.second = -term.second;
            double cc = -c;
            cc += add_stock(bal, q, h, k + 1, 1.0);
            for (int v : in[enc_.s_index(q, h, k + 1)]) bal.add(v, -1.0);
            enc_.model.add_row(cat("stock", tag), bal, -cc, -cc);
          }
          if (has_outflow) enc_.model.add_row(cat("rest", tag), rest, -c, kInf);
        }
    // Capacity per (edge, time, group).
    std::map<std::tuple<int, int, bool>, std::vector<const Encoding::Flow*>>
        groups;
    for (const auto& f : enc_.flows)
      groups[{f.edge, f.k, f.uniform_group}].push_back(&f);
    for (const auto& [key, flows] : groups) {
      auto [e, k, uniform] = key;
      auto robots = [&](LinExpr& expr, int h) {
        for (int g = 0; g < sc_.num_classes(); ++g) {
          int v = enc_.x[enc_.x_index(e, g, k)];
          if (v >= 0 && sc_.classes[g].capacity.uniform == uniform &&
              can_carry(g, h))
            expr.add(v, -capacity(g, h));
        }
      };
      const std::string tag =
          cat("[e=", edge_name(e), ",k=", std::to_string(k));
      if (uniform) {
        LinExpr expr;
        for (const auto* f : flows) expr.add(f->var, 1.0);
        robots(expr, flows.front()->resource);
        enc_.model.add_row("cap" + tag + ",U]", expr, -kInf, 0);
        // Whole units: each robot takes at most ⌊κ⌋ of them.
        LinExpr whole;
        bool fractional = false, any_whole = false;
        for (const auto* f : flows)
          if (!sc_.resources[f->resource].divisible) {
            whole.add(f->var, 1.0);
            any_whole = true;
          }
        for (int g = 0; g < sc_.num_classes(); ++g) {
          int v = enc_.x[enc_.x_index(e, g, k)];
          if (v < 0 || !sc_.classes[g].capacity.uniform) continue;
          double kappa = sc_.classes[g].capacity.total;
          fractional = fractional || kappa != std::floor(kappa);
          whole.add(v, -std::floor(kappa + kEps));
        }
        if (fractional && any_whole)
          enc_.model.add_row("capwhole" + tag + "]", whole, -kInf, 0);
      } else {
        for (const auto* f : flows) {
          LinExpr expr;
          expr.add(f->var, 1.0);
          robots(expr, f->resource);
          enc_.model.add_row(
              "cap" + tag + ",h=" + sc_.resources[f->resource].name + "]", expr,
              -kInf, 0);
        }
      }
    }
  }

  // ---- formula --------------------------------------------------------------
  Value constant(double c) const { return Value{-1, c}; }

  /// z ≤ Σ w_i v_i (+ constant part); a fresh column unless constant.
  Value weighted_mean(const std::vector<std::pair<Value, double>>& parts,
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
    if (num_vars == 0) return constant(c);
    if (num_vars == 1 && parts.size() == 1 &&
        std::abs(parts[0].second - 1) < kEps)
      return parts[0].first;
    int z = enc_.model.add_variable(name, VarType::kContinuous, 0, 1);
    expr.add(z, 1.0);
    enc_.model.add_row(name, expr, -kInf, c);
    Derivation d;
    d.kind = Derivation::Kind::kMean;
    d.var = z;
    d.constant = c;
    for (const auto& [v, w] : parts)
      if (!v.is_constant()) d.operands.emplace_back(v, w);
    enc_.derivations.push_back(std::move(d));
    return Value{z, 0};
  }

  /// z ≤ max_i v_i: z ≤ Σ u_i, u_i ≤ v_i, u_i ≤ β_i, Σ β_i ≤ 1.
  Value max_of(std::vector<Value> operands, const std::string& name) {
    double best = 0;
    std::vector<Value> vars;
    for (const Value& v : operands) {
      if (v.is_constant()) {
        best = std::max(best, v.constant);
      } else {
        vars.push_back(v);
      }
    }
    if (best >= 1 - kEps || vars.empty()) return constant(best);
    if (vars.size() == 1 && best <= kEps) return vars[0];
    if (best > kEps) vars.push_back(constant(best));
    int z = enc_.model.add_variable(name, VarType::kContinuous, 0, 1);
    LinExpr zrow, pick;
    zrow.add(z, 1.0);
    Derivation d;
    d.kind = Derivation::Kind::kMax;
    d.var = z;
    for (size_t i = 0; i < vars.size(); ++i) {
      std::string suffix = name + "#" + std::to_string(i);
      int beta =
          enc_.model.add_variable("beta" + suffix, VarType::kBinary, 0, 1);
      double ub = vars[i].is_constant() ? vars[i].constant : 1.0;
      int u =
          enc_.model.add_variable("u" + suffix, VarType::kContinuous, 0, ub);
      if (!vars[i].is_constant()) {
        LinExpr le;
        le.add(u, 1.0).add(vars[i].var, -1.0);
        enc_.model.add_row("u_le_v" + suffix, le, -kInf, 0);
      }
      LinExpr lb;
      lb.add(u, 1.0).add(beta, -1.0);
      enc_.model.add_row("u_le_beta" + suffix, lb, -kInf, 0);
      zrow.add(u, -1.0);
      pick.add(beta, 1.0);
      d.operands.emplace_back(vars[i], 1.0);
      d.beta.push_back(beta);
      d.u.push_back(u);
    }
    enc_.derivations.push_back(std::move(d));
    enc_.model.add_row(name, zrow, -kInf, 0);
    enc_.model.add_row("pick" + name, pick, -kInf, 1);
    return Value{z, 0};
  }

  Value capability_predicate(const std::string& label, const std::string& cap,
                             int count, int t) {
    if (count <= 0) return constant(1);
    auto key = std::make_tuple(label, cap, count, t);
    if (auto it = cap_pred_.find(key); it != cap_pred_.end()) return it->second;
    auto region = env_.states_with_label(label);
    std::vector<LinExpr> rows;
    Value result = constant(0);
    bool possible = !region.empty();
    for (int q : region) {
      LinExpr expr;
      int reachable = 0;
      for (int g = 0; g < sc_.num_classes(); ++g) {
        if (!sc_.classes[g].has(cap)) continue;
        add_occupancy(expr, q, g, t, 1.0);
        if (at_[at_index(g, q, t)]) reachable += class_size_[g];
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
      Derivation d;
      d.kind = Derivation::Kind::kCapability;
      d.var = z;
      d.region = region;
      for (int g = 0; g < sc_.num_classes(); ++g)
        if (sc_.classes[g].has(cap)) d.classes.push_back(g);
      d.threshold = count;
      d.t = t;
      enc_.derivations.push_back(std::move(d));
    }
    cap_pred_[key] = result;
    return result;
  }

  Value resource_predicate(const std::string& label, int h, double amount,
                           int t) {
    if (amount <= 0) return constant(1);
    auto key = std::make_tuple(label, h, amount, t);
    if (auto it = res_pred_.find(key); it != res_pred_.end()) return it->second;
    auto region = env_.states_with_label(label);
    bool all_constant = true, possible = !region.empty();
    for (int q : region) {
      int v = enc_.s[enc_.s_index(q, h, t)];
      if (v >= 0) {
        all_constant = false;
      } else if (enc_.stock_constant[enc_.s_index(q, h, t)] < amount - kEps) {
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
      Derivation d;
      d.kind = Derivation::Kind::kResource;
      d.var = z;
      d.region = region;
      d.threshold = amount;
      d.resource = h;
      d.t = t;
      enc_.derivations.push_back(std::move(d));
    }
    res_pred_[key] = result;
    return result;
  }

  Value encode_task(const Task& task, int t) {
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
          children.emplace_back(
              capability_predicate(task.label, cap, count, tau), w);
    }
    auto region = env_.states_with_label(task.label);
    bool payable = true;
    for (const auto& [res, amount] : task.resources) {
      int h = sc_.find_resource(res);
      children.emplace_back(resource_predicate(task.label, h, amount, t),
                            1 / parts);
      if (amount <= 0) continue;
      for (int q : region)
        if (enc_.s[enc_.s_index(q, h, t)] < 0 &&
            enc_.stock_constant[enc_.s_index(q, h, t)] < kEps)
          payable = false;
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
      if (bound.is_constant() && bound.constant <= kEps) {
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
        Derivation d;
        d.kind = Derivation::Kind::kClaim;
        d.var = var;
        d.region = region;
        d.t = t;
        d.task = task.id;
        d.bound = bound;
        enc_.derivations.push_back(std::move(d));
        for (const auto& [res, amount] : task.resources) {
          if (amount <= 0) continue;
          int h = sc_.find_resource(res);
          for (int q : region) uses_[{q, h, t}].emplace_back(var, amount);
        }
      }
    }
    enc_.instances.push_back({task.id, t, z});
    return z;
  }

  Value encode(const FormulaNode* node, int t) {
    auto key = std::make_pair(node, t);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    auto [id_it, fresh] =
        node_ids_.emplace(node, static_cast<int>(node_ids_.size()));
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
              parts.emplace_back(encode(op.get(), t), 1.0 / n.operands.size());
            return weighted_mean(parts, "and" + tag);
          } else if constexpr (std::is_same_v<T, Or>) {
            std::vector<Value> ops;
            for (const auto& op : n.operands)
              ops.push_back(encode(op.get(), t));
            return max_of(ops, "or" + tag);
          } else if constexpr (std::is_same_v<T, Eventually>) {
            std::vector<Value> ops;
            for (int s = t + n.interval.a; s <= t + n.interval.b; ++s)
              ops.push_back(encode(n.operand.get(), s));
            return max_of(ops, "F" + tag);
          } else if constexpr (std::is_same_v<T, Always>) {
            std::vector<std::pair<Value, double>> parts;
            const double w = 1.0 / (n.interval.b - n.interval.a + 1);
            for (int s = t + n.interval.a; s <= t + n.interval.b; ++s)
              parts.emplace_back(encode(n.operand.get(), s), w);
            return weighted_mean(parts, "G" + tag);
          } else {  // Until
            std::vector<Value> ops;
            for (int s = t + n.interval.a; s <= t + n.interval.b; ++s) {
              std::vector<std::pair<Value, double>> parts;
              parts.emplace_back(encode(n.right.get(), s), 0.5);
              if (s == t) {
                parts.emplace_back(constant(1), 0.5);
              } else {
                for (int r = t; r < s; ++r)
                  parts.emplace_back(encode(n.left.get(), r), 0.5 / (s - t));
              }
              ops.push_back(
                  weighted_mean(parts, "Uw" + tag + "@" + std::to_string(s)));
            }
            return max_of(ops, "U" + tag);
          }
        },
        node->value);
    memo_[key] = result;
    return result;
  }

  // ---- exploration and objective
  // ---------------------------------------------
  void exploration() {
    const int Q = env_.num_states();
    enc_.y.assign(Q, -1);
    const double weight = enc_.options.exploration_weight * enc_.options.alpha;
    if (weight <= 0) return;
    for (int q = 0; q < Q; ++q) {
      if (enc_.omega(q) <= 0) continue;
      LinExpr expr;
      for (int g = 0; g < sc_.num_classes(); ++g) {
        if (class_size_[g] == 0) continue;
        for (int q2 : states_within_hops(env_, q, sc_.classes[g].sensor.radius))
          for (int k = 0; k < K_; ++k) add_occupancy(expr, q2, g, k, -1.0);
      }
      if (expr.terms.empty()) continue;
      std::string name = "y[q=" + qid(q) + "]";
      int y = enc_.model.add_variable(name, VarType::kContinuous, 0, 1,
                                      weight * enc_.omega(q));
      expr.add(y, 1.0);
      enc_.model.add_row(name, expr, -kInf, 0);
      enc_.y[q] = y;
    }
  }

  void objective() {
    if (enc_.satisfaction.is_constant()) {
      enc_.model.set_objective_offset(enc_.satisfaction.constant);
    } else {
      enc_.model.add_objective_coef(enc_.satisfaction.var, 1.0);
    }
    const double lambda = enc_.options.travel_penalty;
    if (lambda > 0)
      for (int e = 0; e < env_.num_edges(); ++e) {
        const Edge& ed = env_.edge(e);
        if (ed.from == ed.to) continue;
        for (int g = 0; g < sc_.num_classes(); ++g)
          for (int k = 0; k <= K_; ++k) {
            int v = enc_.x[enc_.x_index(e, g, k)];
            if (v >= 0) enc_.model.add_objective_coef(v, -lambda * ed.weight);
          }
      }
  }

  const Scenario& sc_;
  const Environment& env_;
  const int K_;
  Encoding enc_;
  std::vector<int> class_size_;
  std::vector<char> alive_, at_, need_, useful_, present_;
  std::vector<double> total_;
  std::set<std::pair<const FormulaNode*, int>> visited_;
  std::set<std::pair<int, int>> instance_times_;
  std::vector<std::string> edge_names_;  ///< "from>to", built on first use
  std::map<std::pair<const FormulaNode*, int>, Value> memo_;
  std::map<const FormulaNode*, int> node_ids_;
  std::map<std::tuple<std::string, std::string, int, int>, Value> cap_pred_;
  std::map<std::tuple<std::string, int, double, int>, Value> res_pred_;
  std::map<std::tuple<int, int, int>, std::vector<std::pair<int, double>>>
      uses_;
};

}  // namespace

Encoding encode(const Scenario& scenario, const Eigen::MatrixXd& stocks,
                const Eigen::VectorXd& omega, const EncoderOptions& options) {
  return Builder(scenario, stocks, omega, options).build();
}

void fix_robot_flows(const Scenario& sc, const Encoding& enc,
                     const std::vector<double>& values, MilpModel& model) {
  CATLAS_CHECK(
      values.size() == static_cast<size_t>(enc.model.num_variables()) &&
          model.num_variables() >= enc.model.num_variables(),
      "fix_robot_flows: values or model do not fit the encoding");
  for (int v : enc.x)
    if (v >= 0) model.set_bounds(v, values[v], values[v]);
  for (const auto& f : enc.flows) {
    bool carried = false;
    for (int g = 0; g < enc.num_classes && !carried; ++g) {
      const int v = enc.x[enc.x_index(f.edge, g, f.k)];
      carried = v >= 0 && values[v] > 0.5 &&
                sc.classes[g].capacity.uniform == f.uniform_group &&
                effective_capacity(sc, g, f.resource) > kEps;
    }
    if (!carried) model.set_bounds(f.var, 0, 0);
  }
  // A stock no open flow reaches or leaves and no claim can consume stays
  // what it was at 0 for the whole horizon.
  const int Q = enc.num_states, H = enc.num_resources, K = enc.horizon;
  std::vector<char> touched(Q * H, 0);
  for (const auto& f : enc.flows) {
    if (model.variable(f.var).ub <= 0) continue;
    const Edge& ed = sc.env.edge(f.edge);
    touched[ed.from * H + f.resource] = touched[ed.to * H + f.resource] = 1;
  }
  for (const Derivation& d : enc.derivations)
    if (d.kind == Derivation::Kind::kClaim)
      for (int q : d.region)
        for (int h = 0; h < H; ++h) touched[q * H + h] = 1;
  for (int q = 0; q < Q; ++q)
    for (int h = 0; h < H; ++h) {
      if (touched[q * H + h]) continue;
      for (int k = 1; k <= K; ++k) {
        const int v = enc.s[enc.s_index(q, h, k)];
        if (v >= 0) model.set_bounds(v, enc.stocks(h, q), enc.stocks(h, q));
      }
    }
}

}  // namespace catlas
