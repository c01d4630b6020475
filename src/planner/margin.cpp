// A safety margin on deliveries: spare belief stock spread over the claims by
// an LP, loads topped up with stock no one uses, and detours through spare
// stock where a robot has time to spare.
#include <algorithm>
#include <cmath>
#include <set>

#include "catlas/monitor.hpp"
#include "planner/decoder.hpp"
#include "planner/heuristic.hpp"

namespace catlas {
namespace {

constexpr double kEps = 1e-9;

// What the margin works with: the plan's replayed stocks on the belief, the
// resources requested at each region state and what the margin already took.
struct MarginState {
  const Scenario& sc;
  MonitorReport replay;               // of the input plan, on the belief
  std::vector<std::set<int>> wanted;  // state -> resources requested there
  Eigen::MatrixXd taken;              // H×Q, taken by the margin so far

  // Stock of h at q from k on that nothing in the plan uses:
  // min_{k' ≥ k} s[h, q, k'] minus what the margin took.
  double spare(int h, int q, int k) const {
    const int K = static_cast<int>(replay.stocks.size()) - 1;
    double m = replay.stocks[std::min(k, K)](h, q);
    for (int k2 = k + 1; k2 <= K; ++k2)
      m = std::min(m, replay.stocks[k2](h, q));
    return m - taken(h, q);
  }
};

// Load counted against the capacity for resource `name`: with a uniform
// capacity, every resource.
double load_of(const Capacity& cap, const std::map<std::string, double>& load,
               const std::string& name) {
  double sum = 0;
  for (const auto& [r, a] : load)
    if (cap.uniform || r == name) sum += a;
  return sum;
}

// Chains of carries (indices into carry, sorted by time), each leaving from
// where the previous one landed.
std::vector<std::pair<size_t, size_t>> chains(const std::vector<Carry>& carry) {
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t first = 0; first < carry.size();) {
    size_t last = first;
    while (last + 1 < carry.size() && carry[last + 1].from == carry[last].to)
      ++last;
    out.push_back({first, last});
    first = last + 1;
  }
  return out;
}

// Phase 1: every chain ending at a region state takes along the spare stock
// of the requested resources at its departure states, within capacity.
void top_up(MarginState& st, Plan& out) {
  const Scenario& sc = st.sc;
  const Environment& env = sc.env;
  for (RobotPlan& rp : out.robots) {
    const Capacity& cap = sc.classes[sc.find_class(rp.cls)].capacity;
    auto& carry = rp.carry;
    for (auto [first, last] : chains(carry)) {
      const int end = env.find_state(carry[last].to);
      for (size_t i = first; i <= last; ++i) {
        const int u = env.find_state(carry[i].from);
        if (!st.wanted[u].empty()) continue;  // never thin a region's stock
        for (int h : st.wanted[end]) {
          const std::string& name = sc.resources[h].name;
          double room = st.spare(h, u, carry[i].t);
          for (size_t j = i; j <= last; ++j)
            room = std::min(room,
                            cap.of(h) - load_of(cap, carry[j].amounts, name));
          if (!sc.resources[h].divisible) room = std::floor(room + kEps);
          if (room <= kEps) continue;
          st.taken(h, u) += room;
          for (size_t j = i; j <= last; ++j) carry[j].amounts[name] += room;
        }
      }
    }
  }
}

// Phase 2, for one robot: the stretch of a chain after its last pickup
// (leaving p at tp, landing at the region state r at ta, at r again at tw
// before its next carry) is replaced by p → s → r through a state s with
// spare stock of a resource requested at r that arrives by tw, then a wait
// at r until tw. The best s takes the most; the changed plan is returned if
// there is one.
std::optional<Plan> detour(MarginState& st, const Plan& plan, int robot) {
  const Scenario& sc = st.sc;
  const Environment& env = sc.env;
  const RobotPlan& rp = plan.robots[robot];
  const Capacity& cap = sc.classes[sc.find_class(rp.cls)].capacity;
  const int K = plan.horizon;
  for (auto [first, last] : chains(rp.carry)) {
    const int r = env.find_state(rp.carry[last].to);
    if (st.wanted[r].empty()) continue;
    // The last pickup: the last edge whose load grew.
    size_t i = first;
    for (size_t j = first + 1; j <= last; ++j)
      for (const auto& [name, a] : rp.carry[j].amounts) {
        auto prev = rp.carry[j - 1].amounts.find(name);
        if (prev == rp.carry[j - 1].amounts.end() || a > prev->second + kEps)
          i = j;
      }
    const int p = env.find_state(rp.carry[i].from);
    const int tp = rp.carry[i].t;
    int ta = tp;  // arrival at r: the first k > tp at which the robot is at r
    while (ta <= K && !(ta > tp && rp.timeline[ta].state == env.state(r).id))
      ++ta;
    if (ta > K) continue;
    // The detour may arrive as late as tw: the last time the robot is at r
    // before its next carry leaves (it may wander in between; the walk is
    // given up and the robot waits at r instead).
    int next = K;
    for (const Carry& c : rp.carry)
      if (c.t >= ta) next = std::min(next, c.t);
    int tw = ta;
    for (int k = ta + 1; k <= next; ++k)
      if (rp.timeline[k].state == env.state(r).id) tw = k;
    const auto& load = rp.carry[i].amounts;

    const ShortestPathTree from_p = shortest_path_tree(env, {p});
    int best = -1;
    double best_gain = kEps;
    std::map<std::string, double> best_extra;
    for (int s = 0; s < env.num_states(); ++s) {
      if (s == p || s == r || !st.wanted[s].empty() || from_p.time[s] < 0 ||
          tp + from_p.time[s] >= tw)
        continue;
      const int ks = tp + from_p.time[s];
      std::map<std::string, double> extra;
      double gain = 0;
      std::map<std::string, double> carried = load;
      for (int h : st.wanted[r]) {
        const std::string& name = sc.resources[h].name;
        double take = std::min(st.spare(h, s, ks),
                               cap.of(h) - load_of(cap, carried, name));
        if (!sc.resources[h].divisible) take = std::floor(take + kEps);
        if (take <= kEps) continue;
        extra[name] = take;
        carried[name] += take;
        gain += take;
      }
      if (gain <= best_gain + kEps) continue;
      // The way on to r, only for a candidate that would take more.
      const ShortestPathTree from_s = shortest_path_tree(env, {s});
      if (from_s.time[r] < 0 || ks + from_s.time[r] > tw) continue;
      best = s;
      best_gain = gain;
      best_extra = extra;
    }
    if (best < 0) continue;

    Plan out = plan;
    RobotPlan& nr = out.robots[robot];
    // Carries leaving in [tp, tw) are replaced by the detour's.
    std::vector<Carry> kept;
    for (const Carry& c : nr.carry)
      if (c.t < tp || c.t >= tw) kept.push_back(c);
    int k = tp;
    auto walk = [&](const std::vector<int>& edges,
                    const std::map<std::string, double>& amounts) {
      for (int e : edges) {
        const Edge& ed = env.edge(e);
        kept.push_back(
            Carry{k, env.state(ed.from).id, env.state(ed.to).id, amounts});
        for (int j = k + 1; j < k + ed.weight; ++j)
          nr.timeline[j] =
              PlanStep::edge(env.state(ed.from).id, env.state(ed.to).id);
        k += ed.weight;
        nr.timeline[k] = PlanStep::at(env.state(ed.to).id);
      }
    };
    walk(from_p.path_to(env, best), load);
    std::map<std::string, double> more = load;
    for (const auto& [name, a] : best_extra) more[name] += a;
    walk(shortest_path_tree(env, {best}).path_to(env, r), more);
    for (; k <= tw; ++k) nr.timeline[k] = PlanStep::at(env.state(r).id);
    std::sort(kept.begin(), kept.end(),
              [](const Carry& a, const Carry& b) { return a.t < b.t; });
    nr.carry = std::move(kept);
    for (const auto& [name, a] : best_extra)
      st.taken(sc.find_resource(name), best) += a;
    return out;
  }
  return std::nullopt;
}

}  // namespace

Plan add_margin(const Scenario& sc, const Plan& plan,
                const Eigen::MatrixXd& stocks, const Eigen::VectorXd& omega) {
  MarginState st{sc, monitor_plan(sc, plan, stocks), {}, {}};
  if (!st.replay.feasible || st.replay.stocks.empty()) return plan;
  const double satisfaction = st.replay.satisfaction;
  const double exploration = exploration_value(sc, plan, omega);
  st.wanted.resize(sc.env.num_states());
  for (const Task* task : tasks(sc.formula))
    for (int q : sc.env.states_with_label(task->label))
      for (const auto& [name, amount] : task->resources)
        st.wanted[q].insert(sc.find_resource(name));
  st.taken = Eigen::MatrixXd::Zero(sc.num_resources(), sc.env.num_states());
  // A change is kept only if, on the planning stocks, the plan stays
  // feasible with no less satisfaction and no less exploration.
  auto holds = [&](const Plan& p) {
    const MonitorReport m = monitor_plan(sc, p, stocks);
    return m.feasible && m.satisfaction >= satisfaction - kEps &&
           exploration_value(sc, p, omega) >= exploration - kEps;
  };

  Plan out = plan;
  for (RobotPlan& rp : out.robots)
    std::sort(rp.carry.begin(), rp.carry.end(),
              [](const Carry& a, const Carry& b) { return a.t < b.t; });
  top_up(st, out);
  if (!holds(out)) return plan;
  for (int j = 0; j < static_cast<int>(out.robots.size()); ++j) {
    const Eigen::MatrixXd taken = st.taken;
    std::optional<Plan> changed = detour(st, out, j);
    // The wait at r may replace a walk: the exploration search gets it back.
    if (changed) changed = improve_exploration(sc, *changed, stocks, omega);
    if (changed && holds(*changed)) {
      out = std::move(*changed);
    } else {
      st.taken = taken;
    }
  }
  return out;
}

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
    if (solution[d.var] > kEps) claimed.insert({d.region, d.t});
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
    lp.add_row("margin_keeps_satisfaction", keep, solution[z] - 1e-9, kInf);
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
  if (model.max_violation(r.values) > 1e-6) return solution;
  return r.values;
}

}  // namespace catlas
