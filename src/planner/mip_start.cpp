// A plan as a complete assignment of an encoding's columns (a MIP start).
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <variant>

#include "catlas/plan.hpp"
#include "catlas/tolerance.hpp"
#include "plan/schedule.hpp"
#include "planner/encoder.hpp"

namespace catlas::detail {
namespace {

class StartBuilder {
 public:
  StartBuilder(const Scenario& sc, const Encoding& enc,
               const Schedule& schedule)
      : sc_(sc),
        env_(sc.env),
        enc_(enc),
        schedule_(schedule),
        K_(enc.horizon()) {
    vals_.assign(enc.model.num_variables(), 0.0);
    derived_of_.assign(enc.model.num_variables(), -1);
    done_.assign(enc.model.num_variables(), 0);
    for (int i = 0; i < static_cast<int>(enc.derivations().size()); ++i)
      derived_of_[column_of(enc.derivations()[i])] = i;
    // Carrier slots (exchange states): robot j of its class is slot j.
    for (const LoadSlot& ls : enc.load_slots()) {
      done_[ls.occupied] = 1;
      for (int l : ls.loads)
        if (l != kNoColumn) done_[l] = 1;
    }
    std::vector<int> seen(sc.num_classes(), 0);
    for (const Robot& r : sc.robots) slot_of_.push_back(seen[r.cls]++);
  }

  std::vector<double> build() {
    if (!robot_flows() || !resource_flows() || !replay_stocks()) return {};
    exploration();
    for (const Derivation& d : enc_.derivations()) eval(column_of(d));
    return vals_;
  }

 private:
  int occupancy(int q, int g, int k) const {
    double n = 0;
    if (k < K_) {
      for (int e : env_.out_edges(q)) {
        int v = enc_.robot_flow(e, g, k);
        if (v != kNoColumn) n += vals_[v];
      }
    } else {
      for (int e : env_.in_edges(q)) {
        int k0 = k - env_.edge(e).weight;
        if (k0 < 0) continue;
        int v = enc_.robot_flow(e, g, k0);
        if (v != kNoColumn) n += vals_[v];
      }
    }
    return static_cast<int>(std::lround(n));
  }

  bool robot_flows() {
    for (const RobotRoute& route : schedule_.robots) {
      const int g = sc_.robots.at(route.robot).cls;
      if (static_cast<int>(route.steps.size()) != K_ + 1) return false;
      for (int k = 0; k < K_; ++k) {
        const Step& now = route.steps[k];
        if (now.on_edge()) continue;
        const Step& next = route.steps[k + 1];
        const int e =
            next.on_edge() ? next.edge : env_.find_edge(now.state, next.state);
        if (e < 0 || env_.edge(e).from != now.state) return false;
        int var = enc_.robot_flow(e, g, k);
        if (var == kNoColumn) return false;
        vals_[var] += 1;
        done_[var] = 1;
        if (const LoadSlot* ls = slot(e, k, route.robot))
          vals_[ls->occupied] = 1;
      }
    }
    return true;
  }

  bool resource_flows() {
    std::map<std::tuple<int, int, int, bool, int>, int> index;
    for (const ResourceFlow& f : enc_.resource_flows()) {
      index[{f.edge, f.resource, f.k, f.uniform_group, f.cls}] = f.var;
      done_[f.var] = 1;
    }
    for (const RobotRoute& route : schedule_.robots) {
      const int g = sc_.robots.at(route.robot).cls;
      const bool uniform = sc_.classes[g].capacity.uniform;
      for (const Shipment& c : route.shipments) {
        for (int h = 0; h < static_cast<int>(c.amounts.size()); ++h) {
          if (c.amounts[h] <= kSolverTol) continue;
          auto it = index.find(
              {c.edge, h, c.t, uniform, sc_.exchange_restricted() ? g : -1});
          if (it == index.end()) return false;
          vals_[it->second] += c.amounts[h];
          if (const LoadSlot* ls = slot(c.edge, c.t, route.robot)) {
            if (ls->loads[h] == kNoColumn) return false;
            vals_[ls->loads[h]] += c.amounts[h];
          }
        }
      }
    }
    return true;
  }

  bool replay_stocks() {
    const int Q = env_.num_states(), H = sc_.num_resources();
    stock_ = StepTable<double>(Q, H, K_, 0.0);
    StepTable<double> out(Q, H, K_, 0.0), in(Q, H, K_, 0.0);
    for (const ResourceFlow& f : enc_.resource_flows()) {
      const Edge& ed = env_.edge(f.edge);
      out(ed.from, f.resource, f.k) += vals_[f.var];
      in(ed.to, f.resource, f.k + ed.weight) += vals_[f.var];
    }
    std::map<std::pair<int, int>, double> claimed;
    for (const Claim& c : schedule_.claims) claimed[{c.task, c.t}] = c.credit;
    std::vector<std::vector<const ClaimDerivation*>> claims_at(K_ + 1);
    enc_.for_each_derivation<ClaimDerivation>(
        [&](const ClaimDerivation& d) { claims_at[d.t].push_back(&d); });
    for (auto& list : claims_at)
      std::sort(list.begin(), list.end(),
                [](const auto* a, const auto* b) { return a->task < b->task; });
    auto all_tasks = tasks(sc_.formula);
    std::vector<double> used(Q * H, 0.0);
    for (int k = 0; k <= K_; ++k) {
      for (int q = 0; q < Q; ++q)
        for (int h = 0; h < H; ++h) {
          // Flows pass a state that is not an exchange state by.
          const double moved = sc_.exchanges_at(q) && k > 0
                                   ? in(q, h, k) - out(q, h, k - 1)
                                   : 0.0;
          double s = k == 0 ? enc_.stocks(h, q)
                            : stock_(q, h, k - 1) - used[q * H + h] + moved;
          stock_(q, h, k) = std::max(0.0, s);
          const Value column = enc_.stock(q, h, k);
          if (!column.is_constant()) {
            vals_[column.var] = std::max(0.0, s);
            done_[column.var] = 1;
          }
        }
      std::fill(used.begin(), used.end(), 0.0);
      stocks_known_ = k;
      for (const ClaimDerivation* d : claims_at[k]) {
        auto it = claimed.find({d->task, k});
        double credit = it == claimed.end() ? 0.0 : it->second;
        credit = std::min(credit, d->bound.is_constant() ? d->bound.constant
                                                         : eval(d->bound.var));
        const Task& task = *all_tasks.at(d->task);
        for (const auto& [name, amount] : task.resources) {
          if (amount <= 0) continue;
          int h = sc_.find_resource(name);
          for (int q : d->region)
            credit =
                std::min(credit, (stock_(q, h, k) - used[q * H + h]) / amount);
        }
        credit = whole_unit_credit(sc_, task, std::max(0.0, credit));
        for (const auto& [name, amount] : task.resources) {
          if (amount <= 0) continue;
          int h = sc_.find_resource(name);
          for (int q : d->region) used[q * H + h] += credit * amount;
        }
        vals_[d->var] = credit;
        done_[d->var] = 1;
      }
      for (int q = 0; q < Q; ++q)
        for (int h = 0; h < H; ++h) {
          if (!sc_.exchanges_at(q)) {  // pass[q,h,k]
            if (k < K_ && std::abs(out(q, h, k) - in(q, h, k)) >
                              kSolverTol * std::max(1.0, in(q, h, k)))
              return false;
            if (stock_(q, h, k) - used[q * H + h] <
                -kSolverTol * std::max(1.0, stock_(q, h, k)))
              return false;
            continue;
          }
          if (stock_(q, h, k) - out(q, h, k) - used[q * H + h] <
              -kSolverTol * std::max(1.0, stock_(q, h, k)))
            return false;
        }
    }
    return true;
  }

  /// The carrier slot of robot j on (e, k), or null.
  const LoadSlot* slot(int e, int k, int j) const {
    const int first = enc_.first_load_slot(e, k, sc_.robots.at(j).cls);
    return first < 0 ? nullptr : &enc_.load_slots()[first + slot_of_.at(j)];
  }

  void exploration() {
    for (int q = 0; q < env_.num_states(); ++q) {
      int y = enc_.exploration_column(q);
      if (y == kNoColumn) continue;
      int count = 0;
      for (int g = 0; g < sc_.num_classes() && count == 0; ++g)
        for (int q2 : states_within_hops(env_, q, sc_.classes[g].sensor.radius))
          for (int k = 0; k < K_; ++k) count += occupancy(q2, g, k);
      vals_[y] = count > 0 ? 1.0 : 0.0;
      done_[y] = 1;
    }
  }

  double value(const Value& v) {
    return v.is_constant() ? v.constant : eval(v.var);
  }

  double eval(int var) {
    if (done_[var]) return vals_[var];
    int di = derived_of_[var];
    CATLAS_CHECK(di >= 0, "start: column without a derivation");
    const double result = std::visit([&](const auto& d) { return derive(d); },
                                     enc_.derivations()[di]);
    vals_[var] = result;
    done_[var] = 1;
    return result;
  }

  double derive(const MeanDerivation& d) {
    double sum = d.constant;
    for (const auto& [v, w] : d.operands) sum += w * value(v);
    return std::min(1.0, sum);
  }
  double derive(const MaxDerivation& d) {
    size_t best = 0;
    double best_value = -1;
    for (size_t i = 0; i < d.operands.size(); ++i) {
      double v = value(d.operands[i]);
      if (v > best_value + kTieTol) best_value = v, best = i;
    }
    for (size_t i = 0; i < d.operands.size(); ++i) {
      vals_[d.beta[i]] = i == best ? 1.0 : 0.0;
      vals_[d.u[i]] = i == best ? best_value : 0.0;
      done_[d.beta[i]] = done_[d.u[i]] = 1;
    }
    return best_value;
  }
  double derive(const CapabilityDerivation& d) {
    double result = 1;
    for (int q : d.region) {
      int n = 0;
      for (int g : d.classes) n += occupancy(q, g, d.t);
      if (n < d.count) result = 0;
    }
    return result;
  }
  double derive(const ResourceDerivation& d) {
    CATLAS_CHECK(d.t <= stocks_known_, "start: stock read before replay");
    double result = 1;
    for (int q : d.region)
      if (stock_(q, d.resource, d.t) < d.amount - kZeroTol) result = 0;
    return result;
  }
  double derive(const ClaimDerivation&) {
    return 0;  // not reached by the replay: no claim
  }
  double derive(const UnitsDerivation& d) {
    return std::round(d.amount * eval(d.claim));
  }

  const Scenario& sc_;
  const Environment& env_;
  const Encoding& enc_;
  const Schedule& schedule_;
  const int K_;
  std::vector<double> vals_;
  std::vector<int> derived_of_;
  std::vector<char> done_;
  StepTable<double> stock_;  ///< (q, h, k), replayed
  int stocks_known_ = -1;
  std::vector<int> slot_of_;  ///< robot -> its rank in its class
};

}  // namespace

std::vector<double> assignment_from_schedule(const Scenario& scenario,
                                             const Encoding& encoding,
                                             const Schedule& schedule) {
  return StartBuilder(scenario, encoding, schedule).build();
}

std::vector<double> assignment_from_plan(const Scenario& scenario,
                                         const Encoding& encoding,
                                         const Plan& plan) {
  const std::optional<Schedule> schedule = resolve(scenario, plan);
  if (!schedule) return {};
  return assignment_from_schedule(scenario, encoding, *schedule);
}

}  // namespace catlas::detail
