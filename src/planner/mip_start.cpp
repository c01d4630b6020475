// A plan as a complete assignment of an encoding's columns (a MIP start).
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "catlas/plan.hpp"
#include "planner/encoder.hpp"

namespace catlas {
namespace {

constexpr double kTol = 1e-7;

class StartBuilder {
 public:
  StartBuilder(const Scenario& sc, const Encoding& enc, const Plan& plan)
      : sc_(sc), env_(sc.env), enc_(enc), plan_(plan), K_(enc.horizon) {
    vals_.assign(enc.model.num_variables(), 0.0);
    derived_of_.assign(enc.model.num_variables(), -1);
    done_.assign(enc.model.num_variables(), 0);
    for (int i = 0; i < static_cast<int>(enc.derivations.size()); ++i)
      derived_of_[enc.derivations[i].var] = i;
  }

  std::vector<double> build() {
    if (!robot_flows() || !resource_flows() || !replay_stocks()) return {};
    exploration();
    for (const auto& d : enc_.derivations) eval(d.var);
    return vals_;
  }

 private:
  int occupancy(int q, int g, int k) const {
    double n = 0;
    if (k < K_) {
      for (int e : env_.out_edges(q)) {
        int v = enc_.x[enc_.x_index(e, g, k)];
        if (v >= 0) n += vals_[v];
      }
    } else {
      for (int e : env_.in_edges(q)) {
        int k0 = k - env_.edge(e).weight;
        if (k0 < 0) continue;
        int v = enc_.x[enc_.x_index(e, g, k0)];
        if (v >= 0) n += vals_[v];
      }
    }
    return static_cast<int>(std::lround(n));
  }

  bool robot_flows() {
    for (const RobotPlan& rp : plan_.robots) {
      int g = sc_.find_class(rp.cls);
      if (g < 0 || static_cast<int>(rp.timeline.size()) != K_ + 1) return false;
      for (int k = 0; k < K_; ++k) {
        const PlanStep& now = rp.timeline[k];
        if (now.on_edge()) continue;
        const PlanStep& next = rp.timeline[k + 1];
        int q = env_.find_state(now.state);
        int v = env_.find_state(next.on_edge() ? next.to : next.state);
        if (q < 0 || v < 0 || (next.on_edge() && next.from != now.state))
          return false;
        int e = env_.find_edge(q, v);
        if (e < 0) return false;
        int var = enc_.x[enc_.x_index(e, g, k)];
        if (var < 0) return false;
        vals_[var] += 1;
        done_[var] = 1;
      }
    }
    return true;
  }

  bool resource_flows() {
    std::map<std::tuple<int, int, int, bool>, int> index;
    for (const auto& f : enc_.flows) {
      index[{f.edge, f.resource, f.k, f.uniform_group}] = f.var;
      done_[f.var] = 1;
    }
    for (const RobotPlan& rp : plan_.robots) {
      int g = sc_.find_class(rp.cls);
      bool uniform = sc_.classes[g].capacity.uniform;
      for (const Carry& c : rp.carry) {
        int e = env_.find_edge(env_.find_state(c.from), env_.find_state(c.to));
        for (const auto& [name, amount] : c.amounts) {
          if (amount <= kTol) continue;
          int h = sc_.find_resource(name);
          auto it = index.find({e, h, c.t, uniform});
          if (e < 0 || h < 0 || it == index.end()) return false;
          vals_[it->second] += amount;
        }
      }
    }
    return true;
  }

  int sidx(int q, int h, int k) const {
    return (q * sc_.num_resources() + h) * (K_ + 1) + k;
  }

  bool replay_stocks() {
    const int Q = env_.num_states(), H = sc_.num_resources();
    stock_.assign(Q * H * (K_ + 1), 0.0);
    std::vector<double> out(Q * H * (K_ + 1), 0.0), in(Q * H * (K_ + 1), 0.0);
    for (const auto& f : enc_.flows) {
      const Edge& ed = env_.edge(f.edge);
      out[sidx(ed.from, f.resource, f.k)] += vals_[f.var];
      in[sidx(ed.to, f.resource, f.k + ed.weight)] += vals_[f.var];
    }
    std::map<std::pair<int, int>, double> claimed;
    for (const Claim& c : plan_.claims) claimed[{c.task, c.t}] = c.credit;
    std::vector<std::vector<const Derivation*>> claims_at(K_ + 1);
    for (const auto& d : enc_.derivations)
      if (d.kind == Derivation::Kind::kClaim) claims_at[d.t].push_back(&d);
    for (auto& list : claims_at)
      std::sort(list.begin(), list.end(),
                [](const auto* a, const auto* b) { return a->task < b->task; });
    auto all_tasks = tasks(sc_.formula);
    std::vector<double> used(Q * H, 0.0);
    for (int k = 0; k <= K_; ++k) {
      for (int q = 0; q < Q; ++q)
        for (int h = 0; h < H; ++h) {
          double s = k == 0
                         ? enc_.stocks(h, q)
                         : stock_[sidx(q, h, k - 1)] - out[sidx(q, h, k - 1)] -
                               used[q * H + h] + in[sidx(q, h, k)];
          stock_[sidx(q, h, k)] = std::max(0.0, s);
          int var = enc_.s[enc_.s_index(q, h, k)];
          if (var >= 0) {
            vals_[var] = std::max(0.0, s);
            done_[var] = 1;
          }
        }
      std::fill(used.begin(), used.end(), 0.0);
      stocks_known_ = k;
      for (const Derivation* d : claims_at[k]) {
        auto it = claimed.find({d->task, k});
        double credit = it == claimed.end() ? 0.0 : it->second;
        credit = std::min(credit, d->bound.is_constant() ? d->bound.constant
                                                         : eval(d->bound.var));
        const Task& task = *all_tasks.at(d->task);
        for (const auto& [name, amount] : task.resources) {
          if (amount <= 0) continue;
          int h = sc_.find_resource(name);
          for (int q : d->region)
            credit = std::min(
                credit, (stock_[sidx(q, h, k)] - used[q * H + h]) / amount);
        }
        credit = std::max(0.0, credit);
        for (const auto& [name, amount] : task.resources) {
          if (amount <= 0) continue;
          int h = sc_.find_resource(name);
          for (int q : d->region) used[q * H + h] += credit * amount;
        }
        vals_[d->var] = credit;
        done_[d->var] = 1;
      }
      for (int q = 0; q < Q; ++q)
        for (int h = 0; h < H; ++h)
          if (stock_[sidx(q, h, k)] - out[sidx(q, h, k)] - used[q * H + h] <
              -kTol * std::max(1.0, stock_[sidx(q, h, k)]))
            return false;
    }
    return true;
  }

  void exploration() {
    for (int q = 0; q < env_.num_states(); ++q) {
      int y = enc_.y[q];
      if (y < 0) continue;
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
    const Derivation& d = enc_.derivations[di];
    double result = 0;
    switch (d.kind) {
      case Derivation::Kind::kMean: {
        double sum = d.constant;
        for (const auto& [v, w] : d.operands) sum += w * value(v);
        result = std::min(1.0, sum);
        break;
      }
      case Derivation::Kind::kMax: {
        size_t best = 0;
        double best_value = -1;
        for (size_t i = 0; i < d.operands.size(); ++i) {
          double v = value(d.operands[i].first);
          if (v > best_value + 1e-12) best_value = v, best = i;
        }
        for (size_t i = 0; i < d.operands.size(); ++i) {
          vals_[d.beta[i]] = i == best ? 1.0 : 0.0;
          vals_[d.u[i]] = i == best ? best_value : 0.0;
          done_[d.beta[i]] = done_[d.u[i]] = 1;
        }
        result = best_value;
        break;
      }
      case Derivation::Kind::kCapability: {
        result = 1;
        for (int q : d.region) {
          int n = 0;
          for (int g : d.classes) n += occupancy(q, g, d.t);
          if (n < d.threshold) result = 0;
        }
        break;
      }
      case Derivation::Kind::kResource: {
        CATLAS_CHECK(d.t <= stocks_known_, "start: stock read before replay");
        result = 1;
        for (int q : d.region)
          if (stock_[sidx(q, d.resource, d.t)] < d.threshold - 1e-9) result = 0;
        break;
      }
      case Derivation::Kind::kClaim:
        result = 0;  // not reached by the replay: no claim
        break;
    }
    vals_[var] = result;
    done_[var] = 1;
    return result;
  }

  const Scenario& sc_;
  const Environment& env_;
  const Encoding& enc_;
  const Plan& plan_;
  const int K_;
  std::vector<double> vals_;
  std::vector<int> derived_of_;
  std::vector<char> done_;
  std::vector<double> stock_;
  int stocks_known_ = -1;
};

}  // namespace

std::vector<double> assignment_from_plan(const Scenario& scenario,
                                         const Encoding& encoding,
                                         const Plan& plan) {
  return StartBuilder(scenario, encoding, plan).build();
}

}  // namespace catlas
