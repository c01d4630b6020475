#include "planner/explore/stops.hpp"

#include <cmath>

#include "catlas/tolerance.hpp"

namespace catlas::detail {

std::vector<double> cargo(const Scenario& sc, const std::vector<Stop>& stops,
                          unsigned done) {
  std::vector<double> c(sc.resources.size(), 0.0);
  for (size_t s = 0; s < stops.size(); ++s)
    if (done >> s & 1u)
      for (size_t h = 0; h < c.size(); ++h) c[h] -= stops[s].net[h];
  return c;
}

void rewrite_shipments(const ExploreContext& ctx, RobotRoute& rp, int k0,
                       int k1, const std::vector<Stop>& stops,
                       const std::vector<Move>& moves) {
  auto& sh = rp.shipments;
  sh.erase(
      std::remove_if(sh.begin(), sh.end(),
                     [&](const Shipment& x) { return x.t >= k0 && x.t < k1; }),
      sh.end());
  for (const Move& m : moves) {
    std::vector<double> load = cargo(ctx.sc, stops, m.done);
    bool any = false;
    for (double& a : load) {
      if (a < kFeasibilityTol) a = 0;
      any = any || a > 0;
    }
    if (any && ctx.env.edge(m.edge).from != ctx.env.edge(m.edge).to)
      sh.push_back(Shipment{m.t, m.edge, load});
  }
  std::stable_sort(
      sh.begin(), sh.end(),
      [](const Shipment& a, const Shipment& b) { return a.t < b.t; });
}

bool can_do(const Scenario& sc, const std::vector<Stop>& stops, unsigned done,
            size_t s, int t, int g) {
  const Capacity& cap = sc.classes[g].capacity;
  std::vector<double> c = cargo(sc, stops, done | 1u << s);
  double sum = 0;
  bool leaves = false;
  for (size_t h = 0; h < c.size(); ++h) {
    if (c[h] < -kFeasibilityTol) return false;
    if (!cap.uniform && c[h] > cap.of(static_cast<int>(h)) + kFeasibilityTol)
      return false;
    sum += c[h];
    leaves = leaves || stops[s].net[h] > kFeasibilityTol;
  }
  if (cap.uniform && sum > cap.total + kFeasibilityTol) return false;
  return (!leaves || t <= stops[s].latest) && t >= stops[s].earliest;
}

std::vector<std::vector<double>> leftovers_at(const ExploreContext& ctx,
                                              const Schedule& plan, int q) {
  const Scenario& sc = ctx.sc;
  const Environment& env = ctx.env;
  const int K = ctx.horizon;
  const size_t nh = sc.resources.size();
  std::vector<std::vector<double>> out(K + 1, std::vector<double>(nh, 0));
  for (const RobotRoute& rp : plan.robots)
    for (const Shipment& sh : rp.shipments) {
      const Edge& e = env.edge(sh.edge);
      for (size_t h = 0; h < nh && h < sh.amounts.size(); ++h) {
        if (e.from == q && sh.t >= 0 && sh.t <= K)
          out[sh.t][h] -= sh.amounts[h];
        if (e.to == q && sh.t >= 0 && sh.t + e.weight <= K)
          out[sh.t + e.weight][h] += sh.amounts[h];
      }
    }
  for (const Claim& c : plan.claims) {
    if (c.t < 0 || c.t > K || c.credit <= 0 || c.task < 0 ||
        c.task >= static_cast<int>(ctx.tasks.size()) || !ctx.tasks[c.task])
      continue;
    const Task& task = *ctx.tasks[c.task];
    const std::vector<int> region = env.states_with_label(task.label);
    if (std::find(region.begin(), region.end(), q) == region.end()) continue;
    for (const auto& [name, amount] : task.resources)
      for (size_t h = 0; h < nh; ++h)
        if (sc.resources[h].name == name) out[c.t][h] -= c.credit * amount;
  }
  for (size_t h = 0; h < nh; ++h) {
    double level = ctx.stocks(static_cast<Eigen::Index>(h), q);
    for (int k = 0; k <= K; ++k) out[k][h] = level += out[k][h];
  }
  return out;
}

std::optional<std::vector<Stop>> stops_of(const ExploreContext& ctx,
                                          const Schedule& plan, size_t j,
                                          int k0, int k1) {
  const RobotRoute& rp = plan.robots[j];
  const size_t nh = ctx.sc.resources.size();
  std::vector<Stop> out;
  auto at = [&](int q) -> Stop& {
    for (Stop& s : out)
      if (s.q == q) return s;
    out.push_back(Stop{q, std::vector<double>(nh, 0.0), k0, k1});
    return out.back();
  };
  for (const Shipment& sh : rp.shipments) {
    if (sh.t < k0 || sh.t >= k1) continue;
    const Edge& e = ctx.env.edge(sh.edge);
    const int arrival = sh.t + e.weight;
    if (arrival > k1) return std::nullopt;
    for (size_t h = 0; h < nh && h < sh.amounts.size(); ++h) {
      at(e.from).net[h] -= sh.amounts[h];
      at(e.to).net[h] += sh.amounts[h];
    }
    Stop& to = at(e.to);
    to.latest = std::max(to.latest, arrival);
    Stop& from = at(e.from);
    from.earliest = std::min(from.earliest, sh.t);
  }
  // A stop may leave later while what it leaves is not needed there (the
  // stock left after each step stays above it), and take earlier while
  // what it takes is already there.
  for (Stop& s : out) {
    const std::vector<std::vector<double>> left = leftovers_at(ctx, plan, s.q);
    auto spare = [&](int k, bool leaves) {
      for (size_t h = 0; h < nh; ++h) {
        const double a = leaves ? s.net[h] : -s.net[h];
        if (a > kFeasibilityTol && left[k][h] < a - feasibility_slack(a))
          return false;
      }
      return true;
    };
    while (s.latest < k1 && spare(s.latest, true)) ++s.latest;
    while (s.earliest > k0 && spare(s.earliest - 1, false)) --s.earliest;
  }
  out.erase(std::remove_if(out.begin(), out.end(),
                           [](const Stop& s) {
                             for (double a : s.net)
                               if (std::abs(a) > kFeasibilityTol) return false;
                             return true;
                           }),
            out.end());
  if (out.size() > ExploreTuning::kMaxStops) return std::nullopt;
  return out;
}

}  // namespace catlas::detail
