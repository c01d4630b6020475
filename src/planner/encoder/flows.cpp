// Robot and resource flows, reachability, capacity and stocks of the encoder
// (docs/formulation.md sections 3-4); builder.hpp states the math.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "catlas/tolerance.hpp"
#include "planner/encoder/builder.hpp"

namespace catlas::detail {
namespace encoder {

// ---- robot flows ------------------------------------------------------------

void Builder::robot_reachability() {
  const int Q = env_.num_states(), G = sc_.num_classes();
  reaches_horizon_ = StepTable<char>(Q, 1, K_, 0);
  for (int q = 0; q < Q; ++q) reaches_horizon_(q, 0, K_) = 1;
  for (int k = K_ - 1; k >= 0; --k)
    for (int q = 0; q < Q; ++q)
      for (int e : env_.out_edges(q)) {
        const Edge& ed = env_.edge(e);
        if (k + ed.weight <= K_ && reaches_horizon_(ed.to, 0, k + ed.weight)) {
          reaches_horizon_(q, 0, k) = 1;
          break;
        }
      }
  can_be_at_ = StepTable<char>(G, Q, K_, 0);
  for (const Robot& r : sc_.robots) can_be_at_(r.cls, r.start, 0) = 1;
  for (int g = 0; g < G; ++g)
    for (int k = 0; k < K_; ++k)
      for (int q = 0; q < Q; ++q) {
        if (!can_be_at_(g, q, k)) continue;
        for (int e : env_.out_edges(q)) {
          const Edge& ed = env_.edge(e);
          int arrive = k + ed.weight;
          if (arrive <= K_ && reaches_horizon_(ed.to, 0, arrive))
            can_be_at_(g, ed.to, arrive) = 1;
        }
      }
}

bool Builder::robot_move_possible(int e, int g, int k) const {
  const Edge& ed = env_.edge(e);
  return robots_in_class_[g] > 0 && can_be_at_(g, ed.from, k) &&
         reaches_horizon_(ed.to, 0, k + ed.weight);
}

void Builder::reserve_model() {
  const int E = env_.num_edges(), G = sc_.num_classes(),
            H = sc_.num_resources(), Q = env_.num_states();
  int moves = 0;
  for (int e = 0; e < E; ++e) {
    const Edge& ed = env_.edge(e);
    for (int g = 0; g < G; ++g)
      for (int k = 0; k + ed.weight <= K_; ++k)
        moves += robot_move_possible(e, g, k);
  }
  const int stocks = Q * H * (K_ + 1);
  enc_.model.reserve(moves * (1 + 2 * H) + stocks + 4 * Q,
                     2 * stocks + Q * G * (K_ + 1) + moves);
}

void Builder::create_robot_flows() {
  const int E = env_.num_edges(), G = sc_.num_classes();
  enc_.robot_flows_ = StepTable<int>(E, G, K_, kNoColumn);
  for (int e = 0; e < E; ++e) {
    const Edge& ed = env_.edge(e);
    if (e % 256 == 0) check_deadline();
    for (int g = 0; g < G; ++g) {
      if (robots_in_class_[g] == 0) continue;
      for (int k = 0; k + ed.weight <= K_; ++k) {
        if (!robot_move_possible(e, g, k)) continue;
        enc_.robot_flows_(e, g, k) = enc_.model.add_variable(
            cat("x[e=", edge_name(e), ",g=", sc_.classes[g].name,
                ",k=", std::to_string(k), "]"),
            VarType::kInteger, 0, robots_in_class_[g]);
      }
    }
  }
}

void Builder::add_occupancy(LinExpr& expr, int q, int g, int k,
                            double coef) const {
  if (k < K_) {
    for (int e : env_.out_edges(q)) {
      int v = enc_.robot_flow(e, g, k);
      if (v != kNoColumn) expr.add(v, coef);
    }
  } else {
    for (int e : env_.in_edges(q)) {
      int k0 = k - env_.edge(e).weight;
      if (k0 < 0) continue;
      int v = enc_.robot_flow(e, g, k0);
      if (v != kNoColumn) expr.add(v, coef);
    }
  }
}

void Builder::robot_flow_rows() {
  const int Q = env_.num_states(), G = sc_.num_classes();
  std::vector<int> eta(G * Q, 0);
  for (const Robot& r : sc_.robots) ++eta[r.cls * Q + r.start];
  for (int g = 0; g < G; ++g) {
    if (robots_in_class_[g] == 0) continue;
    for (int q = 0; q < Q; ++q) {
      if (q % 256 == 0) check_deadline();
      for (int k = 0; k < K_; ++k) {
        LinExpr expr;
        add_occupancy(expr, q, g, k, 1.0);
        for (int e : env_.in_edges(q)) {
          int k0 = k - env_.edge(e).weight;
          if (k0 < 0) continue;
          int v = enc_.robot_flow(e, g, k0);
          if (v != kNoColumn) expr.add(v, -1.0);
        }
        double rhs = k == 0 ? eta[g * Q + q] : 0.0;
        if (expr.terms.empty() && rhs == 0) continue;
        enc_.model.add_row(cat("flow[q=", qid(q), ",g=", sc_.classes[g].name,
                               ",k=", std::to_string(k), "]"),
                           expr, rhs, rhs);
      }
    }
  }
}

// ---- resources --------------------------------------------------------------

bool Builder::can_carry(int g, int h) const {
  return robots_in_class_[g] > 0 && sc_.classes[g].capacity.of(h) > kZeroTol;
}

bool Builder::carrier_exists(int e, int h, int k) const {
  for (int g = 0; g < sc_.num_classes(); ++g)
    if (can_carry(g, h) && enc_.robot_flow(e, g, k) != kNoColumn) return true;
  return false;
}

void Builder::resource_reachability() {
  const int Q = env_.num_states(), H = sc_.num_resources();
  requested_at_ = StepTable<char>(H, Q, K_, 0);
  for (const Task* task : tasks(sc_.formula)) {
    auto region = env_.states_with_label(task->label);
    for (const auto& [res, amount] : task->resources) {
      int h = sc_.find_resource(res);
      if (amount <= 0) continue;
      for (const auto& [id, t] : evaluated_instances_)
        if (id == task->id)
          for (int q : region) requested_at_(h, q, t) = 1;
    }
  }
  reaches_request_ = StepTable<char>(H, Q, K_, 0);
  for (int h = 0; h < H; ++h)
    for (int k = K_; k >= 0; --k)
      for (int q = 0; q < Q; ++q) {
        bool u =
            requested_at_(h, q, k) || (k < K_ && reaches_request_(h, q, k + 1));
        for (int e : env_.out_edges(q)) {
          if (u) break;
          const Edge& ed = env_.edge(e);
          if (ed.from == ed.to || k + ed.weight > K_) continue;
          u = reaches_request_(h, ed.to, k + ed.weight) &&
              carrier_exists(e, h, k);
        }
        reaches_request_(h, q, k) = u;
      }
  can_be_present_ = StepTable<char>(H, Q, K_, 0);
  total_stock_.assign(H, 0.0);
  for (int h = 0; h < H; ++h) {
    for (int q = 0; q < Q; ++q) {
      total_stock_[h] += enc_.stocks(h, q);
      if (enc_.stocks(h, q) > kZeroTol) can_be_present_(h, q, 0) = 1;
    }
    for (int k = 0; k < K_; ++k)
      for (int q = 0; q < Q; ++q) {
        if (!can_be_present_(h, q, k)) continue;
        can_be_present_(h, q, k + 1) = 1;
        for (int e : env_.out_edges(q)) {
          const Edge& ed = env_.edge(e);
          if (ed.from == ed.to || k + ed.weight > K_) continue;
          if (carrier_exists(e, h, k))
            can_be_present_(h, ed.to, k + ed.weight) = 1;
        }
      }
  }
}

bool Builder::stock_matters(int h, int q, int k) const {
  return can_be_present_(h, q, k) && reaches_request_(h, q, k);
}

void Builder::create_resource_flows() {
  const int Q = env_.num_states(), H = sc_.num_resources(),
            G = sc_.num_classes();
  // Stocks: constant B at k = 0 and wherever nothing can lie.
  enc_.stock_columns_ = StepTable<int>(Q, H, K_, kNoColumn);
  for (int q = 0; q < Q; ++q)
    for (int h = 0; h < H; ++h)
      for (int k = 1; k <= K_; ++k) {
        if (!stock_matters(h, q, k)) continue;
        enc_.stock_columns_(q, h, k) = enc_.model.add_variable(
            cat("s[q=", qid(q), ",h=", sc_.resources[h].name,
                ",k=", std::to_string(k), "]"),
            type_of(h), 0, total_stock_[h]);
      }
  // Flows per carrier group (uniform-capacity classes / per-resource ones).
  for (int e = 0; e < env_.num_edges(); ++e) {
    const Edge& ed = env_.edge(e);
    if (ed.from == ed.to) continue;
    for (int k = 0; k + ed.weight <= K_; ++k)
      for (int h = 0; h < H; ++h) {
        if (!stock_matters(h, ed.from, k) ||
            !reaches_request_(h, ed.to, k + ed.weight))
          continue;
        if (sc_.exchange_restricted()) {  // one flow per class
          class_resource_flows(e, h, k);
          continue;
        }
        for (int group = 0; group < 2; ++group) {
          bool uniform = group == 0;
          double cap = 0;
          for (int g = 0; g < G; ++g)
            if (sc_.classes[g].capacity.uniform == uniform && can_carry(g, h) &&
                enc_.robot_flow(e, g, k) != kNoColumn)
              cap += capacity(g, h) * robots_in_class_[g];
          if (cap <= kZeroTol) continue;
          int var = enc_.model.add_variable(
              cat("r[e=", edge_name(e), ",h=", sc_.resources[h].name,
                  ",k=", std::to_string(k), uniform ? ",U]" : ",P]"),
              type_of(h), 0, std::min(total_stock_[h], cap));
          enc_.resource_flows_.push_back({e, h, k, var, uniform});
        }
      }
  }
}

// ---- exchange states ---------------------------------------------
void Builder::class_resource_flows(int e, int h, int k) {
  for (int g = 0; g < sc_.num_classes(); ++g) {
    if (!can_carry(g, h) || enc_.robot_flow(e, g, k) == kNoColumn) continue;
    const double cap = capacity(g, h) * robots_in_class_[g];
    if (cap <= kZeroTol) continue;
    const bool uniform = sc_.classes[g].capacity.uniform;
    int var = enc_.model.add_variable(
        cat("r[e=", edge_name(e), ",h=", sc_.resources[h].name,
            ",k=", std::to_string(k), ",g=", sc_.classes[g].name, "]"),
        type_of(h), 0, std::min(total_stock_[h], cap));
    enc_.resource_flows_.push_back({e, h, k, var, uniform, g});
  }
}

void Builder::pass_through_row(int q, int h, int k, int g,
                               const std::vector<int>& out,
                               const std::vector<int>& in) {
  if (k >= K_ || (out.empty() && in.empty())) return;
  LinExpr expr;
  for (int v : out) expr.add(v, 1.0);
  for (int v : in) expr.add(v, -1.0);
  enc_.model.add_row(cat("pass[q=", qid(q), ",h=", sc_.resources[h].name, ",k=",
                         std::to_string(k), ",g=", sc_.classes[g].name, "]"),
                     expr, 0, 0);
}

void Builder::create_load_slots() {
  if (!sc_.exchange_restricted()) return;
  const int H = sc_.num_resources();
  // The class flows of each (e, k, g) that touches a closed state, by h.
  std::map<std::tuple<int, int, int>, std::vector<int>> moves;
  for (const ResourceFlow& f : enc_.resource_flows_) {
    if (f.cls < 0 || robots_in_class_[f.cls] < 2) continue;
    const Edge& ed = env_.edge(f.edge);
    const bool from_closed = !sc_.exchanges_at(ed.from);
    const bool to_closed = !sc_.exchanges_at(ed.to) && f.k + ed.weight < K_;
    if (!from_closed && !to_closed) continue;
    std::vector<int>& per_h = moves[{f.edge, f.k, f.cls}];
    if (per_h.empty()) per_h.assign(H, kNoColumn);
    per_h[f.resource] = f.var;
  }
  for (const auto& [key, per_h] : moves) {
    const auto [e, k, g] = key;
    enc_.first_slot_[enc_.slot_key(e, k, g)] =
        static_cast<int>(enc_.load_slots_.size());
    const std::string tag = cat("e=", edge_name(e), ",k=", std::to_string(k),
                                ",g=", sc_.classes[g].name);
    for (int s = 0; s < robots_in_class_[g]; ++s) {
      const std::string slot = cat(",s=", std::to_string(s + 1), "]");
      LoadSlot ls{e,
                  k,
                  g,
                  s,
                  enc_.model.add_variable(cat("slot[", tag, slot),
                                          VarType::kBinary, 0, 1),
                  std::vector<int>(H, kNoColumn)};
      for (int h = 0; h < H; ++h)
        if (per_h[h] != kNoColumn)
          ls.loads[h] = enc_.model.add_variable(
              cat("l[e=", edge_name(e), ",h=", sc_.resources[h].name,
                  ",k=", std::to_string(k), ",g=", sc_.classes[g].name, slot),
              type_of(h), 0, std::min(total_stock_[h], capacity(g, h)));
      enc_.load_slots_.push_back(std::move(ls));
    }
  }
}

void Builder::load_slot_rows() {
  const auto& slots = enc_.load_slots_;
  if (slots.empty()) return;
  const int H = sc_.num_resources();
  // The class flow column of each (e, h, k, g).
  std::map<std::tuple<int, int, int, int>, int> flow_of;
  for (const ResourceFlow& f : enc_.resource_flows_)
    if (f.cls >= 0) flow_of[{f.edge, f.resource, f.k, f.cls}] = f.var;
  // Per (e, k, g): the link to the robots and the sum of the loads.
  for (size_t first = 0; first < slots.size();) {
    const LoadSlot& a = slots[first];
    const int g = a.cls, n = robots_in_class_[g];
    const std::string tag =
        cat("[e=", edge_name(a.edge), ",k=", std::to_string(a.k),
            ",g=", sc_.classes[g].name);
    LinExpr link;
    for (int s = 0; s < n; ++s) link.add(slots[first + s].occupied, 1.0);
    link.add(enc_.robot_flow(a.edge, g, a.k), -1.0);
    enc_.model.add_row(cat("slotlink", tag, "]"), link, -kInf, 0);
    for (int h = 0; h < H; ++h) {
      if (a.loads[h] == kNoColumn) continue;
      LinExpr sum;
      sum.add(flow_of.at({a.edge, h, a.k, g}), 1.0);
      for (int s = 0; s < n; ++s) sum.add(slots[first + s].loads[h], -1.0);
      enc_.model.add_row(cat("slotsum", tag, ",h=", sc_.resources[h].name, "]"),
                         sum, 0, 0);
    }
    first += n;
  }
  // Per slot: its robot's capacity.
  for (const LoadSlot& ls : slots) {
    const Capacity& cap = sc_.classes[ls.cls].capacity;
    const std::string tag = cat(
        "[e=", edge_name(ls.edge), ",k=", std::to_string(ls.k),
        ",g=", sc_.classes[ls.cls].name, ",s=", std::to_string(ls.slot + 1));
    if (cap.uniform) {
      LinExpr total, whole;
      bool any_whole = false;
      for (int h = 0; h < H; ++h) {
        if (ls.loads[h] == kNoColumn) continue;
        total.add(ls.loads[h], 1.0);
        if (!sc_.resources[h].divisible) {
          whole.add(ls.loads[h], 1.0);
          any_whole = true;
        }
      }
      total.add(ls.occupied, -cap.total);
      enc_.model.add_row(cat("slotcap", tag, ",U]"), total, -kInf, 0);
      if (any_whole && cap.total != std::floor(cap.total)) {
        whole.add(ls.occupied, -std::floor(cap.total + kZeroTol));
        enc_.model.add_row(cat("slotwhole", tag, "]"), whole, -kInf, 0);
      }
    } else {
      for (int h = 0; h < H; ++h) {
        if (ls.loads[h] == kNoColumn) continue;
        LinExpr expr;
        expr.add(ls.loads[h], 1.0).add(ls.occupied, -capacity(ls.cls, h));
        enc_.model.add_row(
            cat("slotcap", tag, ",h=", sc_.resources[h].name, "]"), expr, -kInf,
            0);
      }
    }
  }
  // Per closed state, step, class and slot: one robot in, one robot out,
  // the same load.
  struct Passage {
    std::vector<int> in, out;               // y columns
    std::vector<std::vector<int>> in_load;  // per h: l columns
    std::vector<std::vector<int>> out_load;
  };
  std::map<std::tuple<int, int, int, int>, Passage> at;  // (q, k, g, s)
  auto passage = [&](int q, int k, const LoadSlot& ls) -> Passage& {
    Passage& p = at[{q, k, ls.cls, ls.slot}];
    if (p.in_load.empty()) p.in_load.resize(H), p.out_load.resize(H);
    return p;
  };
  for (const LoadSlot& ls : slots) {
    const Edge& ed = env_.edge(ls.edge);
    if (!sc_.exchanges_at(ed.from)) {
      Passage& p = passage(ed.from, ls.k, ls);
      p.out.push_back(ls.occupied);
      for (int h = 0; h < H; ++h)
        if (ls.loads[h] != kNoColumn) p.out_load[h].push_back(ls.loads[h]);
    }
    const int arrive = ls.k + ed.weight;
    if (!sc_.exchanges_at(ed.to) && arrive < K_) {
      Passage& p = passage(ed.to, arrive, ls);
      p.in.push_back(ls.occupied);
      for (int h = 0; h < H; ++h)
        if (ls.loads[h] != kNoColumn) p.in_load[h].push_back(ls.loads[h]);
    }
  }
  for (const auto& [key, p] : at) {
    const auto [q, k, g, s] = key;
    const std::string tag =
        cat("[q=", qid(q), ",k=", std::to_string(k), ",g=", sc_.classes[g].name,
            ",s=", std::to_string(s + 1));
    auto at_most_one = [&](const char* name, const std::vector<int>& ys) {
      if (ys.size() < 2) return;  // the column's bound says it
      LinExpr expr;
      for (int y : ys) expr.add(y, 1.0);
      enc_.model.add_row(cat(name, tag, "]"), expr, -kInf, 1);
    };
    at_most_one("slotin", p.in);
    at_most_one("slotout", p.out);
    for (int h = 0; h < H; ++h) {
      if (p.in_load[h].empty() && p.out_load[h].empty()) continue;
      LinExpr expr;
      for (int v : p.out_load[h]) expr.add(v, 1.0);
      for (int v : p.in_load[h]) expr.add(v, -1.0);
      enc_.model.add_row(
          cat("slotpass", tag, ",h=", sc_.resources[h].name, "]"), expr, 0, 0);
    }
  }
}
// ---- end exchange states ----------------------------------------------------

VarType Builder::type_of(int h) const {
  return sc_.resources[h].divisible ? VarType::kContinuous : VarType::kInteger;
}

double Builder::capacity(int g, int h) const {
  return effective_capacity(sc_, g, h);
}

double Builder::add_stock(LinExpr& expr, int q, int h, int k,
                          double coef) const {
  const Value s = enc_.stock(q, h, k);
  if (!s.is_constant()) {
    expr.add(s.var, coef);
    return 0;
  }
  return coef * s.constant;
}

void Builder::resource_rows() {
  const int Q = env_.num_states(), H = sc_.num_resources();
  // Outflows and inflows per (q, h, k).
  StepTable<std::vector<int>> out(Q, H, K_, {}), in(Q, H, K_, {});
  // By column: the class of a per-class flow (exchange states), else -1.
  std::map<int, int> flow_class;
  for (const ResourceFlow& f : enc_.resource_flows_)
    if (f.cls >= 0) flow_class[f.var] = f.cls;
  for (const ResourceFlow& f : enc_.resource_flows_) {
    const Edge& ed = env_.edge(f.edge);
    out(ed.from, f.resource, f.k).push_back(f.var);
    in(ed.to, f.resource, f.k + ed.weight).push_back(f.var);
  }
  for (int h = 0; h < H; ++h)
    for (int q = 0; q < Q; ++q) {
      if (q % 256 == 0) check_deadline();
      for (int k = 0; k <= K_; ++k) {
        LinExpr rest;  // s[k] - out(k) - use(k)
        double c = add_stock(rest, q, h, k, 1.0);
        bool has_outflow = false;
        // At a state that is not an exchange state the flows pass through
        // and never touch the stock (docs/formulation.md section 4).
        const bool exchange = sc_.exchanges_at(q);
        if (!exchange)
          for (int g = 0; g < sc_.num_classes(); ++g) {
            auto of_class = [&](const std::vector<int>& vars) {
              std::vector<int> mine;
              for (int v : vars)
                if (flow_class.at(v) == g) mine.push_back(v);
              return mine;
            };
            pass_through_row(q, h, k, g, of_class(out(q, h, k)),
                             of_class(in(q, h, k)));
          }
        if (exchange)
          for (int v : out(q, h, k)) rest.add(v, -1.0), has_outflow = true;
        if (auto it = claims_on_stock_.find({q, h, k});
            it != claims_on_stock_.end())
          for (auto [v, coef] : it->second)
            rest.add(v, -coef), has_outflow = true;
        const bool balance =
            k < K_ && enc_.stock_columns_(q, h, k + 1) != kNoColumn;
        if (!balance && !has_outflow) continue;
        const std::string tag = cat("[q=", qid(q), ",h=", sc_.resources[h].name,
                                    ",k=", std::to_string(k), "]");
        if (balance) {
          // s[k+1] - rest - in(k+1) = 0
          LinExpr bal = rest;
          for (auto& term : bal.terms) term.second = -term.second;
          double cc = -c;
          cc += add_stock(bal, q, h, k + 1, 1.0);
          if (exchange)
            for (int v : in(q, h, k + 1)) bal.add(v, -1.0);
          enc_.model.add_row(cat("stock", tag), bal, -cc, -cc);
        }
        if (has_outflow) enc_.model.add_row(cat("rest", tag), rest, -c, kInf);
      }
    }
  // Capacity per (edge, time, group).
  std::map<std::tuple<int, int, bool, int>, std::vector<const ResourceFlow*>>
      groups;
  for (const ResourceFlow& f : enc_.resource_flows_)
    groups[{f.edge, f.k, f.uniform_group, f.cls}].push_back(&f);
  for (const auto& [key, flows] : groups) {
    auto [e, k, uniform, cls] = key;
    // The classes of the group (of a per-class flow: that class).
    auto in_group = [&, uniform = uniform, cls = cls](int g) {
      return cls < 0 ? sc_.classes[g].capacity.uniform == uniform : g == cls;
    };
    auto robots = [&, e = e, k = k](LinExpr& expr, int h) {
      for (int g = 0; g < sc_.num_classes(); ++g) {
        int v = enc_.robot_flow(e, g, k);
        if (v != kNoColumn && in_group(g) && can_carry(g, h))
          expr.add(v, -capacity(g, h));
      }
    };
    const std::string tag =
        cat("[e=", edge_name(e), ",k=", std::to_string(k),
            cls < 0 ? "" : cat(",g=", sc_.classes[cls].name));
    if (uniform) {
      LinExpr expr;
      for (const ResourceFlow* f : flows) expr.add(f->var, 1.0);
      robots(expr, flows.front()->resource);
      enc_.model.add_row("cap" + tag + ",U]", expr, -kInf, 0);
      // Whole units: each robot takes at most ⌊κ⌋ of them.
      LinExpr whole;
      bool fractional = false, any_whole = false;
      for (const ResourceFlow* f : flows)
        if (!sc_.resources[f->resource].divisible) {
          whole.add(f->var, 1.0);
          any_whole = true;
        }
      for (int g = 0; g < sc_.num_classes(); ++g) {
        int v = enc_.robot_flow(e, g, k);
        if (v == kNoColumn || !sc_.classes[g].capacity.uniform || !in_group(g))
          continue;
        double kappa = sc_.classes[g].capacity.total;
        fractional = fractional || kappa != std::floor(kappa);
        whole.add(v, -std::floor(kappa + kZeroTol));
      }
      if (fractional && any_whole)
        enc_.model.add_row("capwhole" + tag + "]", whole, -kInf, 0);
    } else {
      for (const ResourceFlow* f : flows) {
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

}  // namespace encoder
}  // namespace catlas::detail
