// A safety margin on deliveries: loads topped up with stock no one uses.
#include <algorithm>
#include <cmath>
#include <set>

#include "catlas/heuristic.hpp"
#include "catlas/monitor.hpp"

namespace catlas {

Plan add_margin(const Scenario& sc, const Plan& plan,
                const Eigen::MatrixXd& stocks) {
  const MonitorReport before = monitor_plan(sc, plan, stocks);
  if (!before.feasible || before.stocks.empty()) return plan;
  const Environment& env = sc.env;
  const int H = sc.num_resources();
  const int K = static_cast<int>(before.stocks.size()) - 1;
  // Region states, and the resources requested at each.
  std::vector<std::set<int>> wanted(env.num_states());
  for (const Task* task : tasks(sc.formula))
    for (int q : env.states_with_label(task->label))
      for (const auto& [name, amount] : task->resources)
        wanted[q].insert(sc.find_resource(name));
  // Stock at q from k on that nothing in the plan uses: min_{k' ≥ k} s.
  auto spare = [&](int h, int q, int k) {
    double m = before.stocks[k](h, q);
    for (int k2 = k + 1; k2 <= K; ++k2)
      m = std::min(m, before.stocks[k2](h, q));
    return m;
  };
  Eigen::MatrixXd taken = Eigen::MatrixXd::Zero(H, env.num_states());
  Plan out = plan;
  for (RobotPlan& rp : out.robots) {
    const Capacity& cap = sc.classes[sc.find_class(rp.cls)].capacity;
    auto& carry = rp.carry;
    std::sort(carry.begin(), carry.end(),
              [](const Carry& a, const Carry& b) { return a.t < b.t; });
    // Chains of carries, each leaving from where the previous one landed.
    for (size_t first = 0; first < carry.size();) {
      size_t last = first;
      while (last + 1 < carry.size() && carry[last + 1].from == carry[last].to)
        ++last;
      const int end = env.find_state(carry[last].to);
      for (size_t i = first; i <= last; ++i) {
        const int u = env.find_state(carry[i].from);
        if (!wanted[u].empty()) continue;  // never thin a region's stock
        for (int h : wanted[end]) {
          const std::string& name = sc.resources[h].name;
          // Room on every later edge of the chain.
          double room = spare(h, u, carry[i].t) - taken(h, u);
          for (size_t j = i; j <= last; ++j) {
            double load = 0;
            for (const auto& [r, a] : carry[j].amounts)
              if (cap.uniform || r == name) load += a;
            room = std::min(room, cap.of(h) - load);
          }
          if (!sc.resources[h].divisible) room = std::floor(room + 1e-9);
          if (room <= 1e-9) continue;
          taken(h, u) += room;
          for (size_t j = i; j <= last; ++j) carry[j].amounts[name] += room;
        }
      }
      first = last + 1;
    }
  }
  const MonitorReport after = monitor_plan(sc, out, stocks);
  if (!after.feasible || after.satisfaction < before.satisfaction - 1e-9)
    return plan;
  return out;
}

}  // namespace catlas
