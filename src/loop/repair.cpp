// Repair during execution (docs/formulation.md section 11,
// "Repair"): when a pickup finds less than the plan expected, the robots
// replan the rest of the horizon from where they stand.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "catlas/error.hpp"
#include "catlas/limits.hpp"
#include "catlas/loop.hpp"
#include "catlas/tolerance.hpp"
#include "catlas/travel.hpp"
#include "planner/bound.hpp"
#include "planner/candidates.hpp"
#include "planner/pinned_round.hpp"

namespace catlas {

namespace {

using detail::plan_pinned_round;
using detail::PrefixPins;
using detail::satisfaction_bound;
using detail::search_work;

// The first pickup of `planned` at a departure time >= `from` that took less
// than planned in `executed` (the same robots and carries, in order), and
// found a pile short: a robot that arrived with less than the plan had it
// carry and leaves again short by no more than that (its previous carry ended
// where this one starts) learned nothing new there; its deficit was the
// trigger of the pickup where it was found, and going on (or that pickup's
// repair) already accounts for it.
struct Shortfall {
  int t = -1;
  int robot = -1;  ///< index in the plan
  int state = -1;
  std::vector<int> resources;
  std::string first_resource;
  double expected = 0;
  double found = 0;
};

std::optional<Shortfall> first_shortfall(const Scenario& world,
                                         const Plan& planned,
                                         const Plan& executed, int from) {
  std::optional<Shortfall> best;
  // What carry c of a robot wanted of `name` and lacked in `executed`.
  auto wanted = [](const Carry& carry, const std::string& name) {
    auto it = carry.amounts.find(name);
    const double a = it == carry.amounts.end() ? 0 : it->second;
    return std::isfinite(a) && a > 0 ? a : 0;
  };
  auto lacked = [&](const Carry& p, const Carry& e, const std::string& name) {
    auto it = e.amounts.find(name);
    const double got = it == e.amounts.end() ? 0 : it->second;
    return wanted(p, name) - got;
  };
  for (size_t j = 0; j < planned.robots.size(); ++j) {
    const RobotPlan& p = planned.robots[j];
    const RobotPlan& e = executed.robots.at(j);
    CATLAS_CHECK(p.carry.size() == e.carry.size(),
                 "executed plan lost a carry");
    for (size_t c = 0; c < p.carry.size(); ++c) {
      const Carry& carry = p.carry[c];
      if (carry.t < from || (best && carry.t >= best->t)) continue;
      // The robot's carry before this one, when it ended where this starts
      // (-1: none).
      int before = -1;
      for (size_t b = 0; b < p.carry.size(); ++b)
        if (p.carry[b].t < carry.t &&
            (before < 0 || p.carry[b].t > p.carry[before].t))
          before = static_cast<int>(b);
      if (before >= 0 && p.carry[before].to != carry.from) before = -1;
      Shortfall s;
      bool new_pile = false;
      for (const auto& [name, amount] : carry.amounts) {
        const double want = std::isfinite(amount) && amount > 0 ? amount : 0;
        const double tol = kFeasibilityTol * std::max(1.0, want);
        const double lack = lacked(carry, e.carry[c], name);
        if (lack <= tol) continue;
        const double got = want - lack;
        new_pile = new_pile || before < 0 ||
                   lack > lacked(p.carry[before], e.carry[before], name) + tol;
        const int h = world.find_resource(name);
        if (h < 0) continue;
        if (s.resources.empty()) {
          s.first_resource = name;
          s.expected = want;
          s.found = got;
        }
        s.resources.push_back(h);
      }
      if (s.resources.empty() || !new_pile) continue;
      s.t = carry.t;
      s.robot = static_cast<int>(j);
      s.state = world.env.find_state(carry.from);
      best = s;
    }
  }
  return best;
}

int task_duration(const Formula& f, int id) {
  int d = 0;
  for_each_task(f, [&](const Task& t) {
    if (t.id == id) d = t.duration;
  });
  return d;
}

// The first time k in [from, K) at which every robot stands at a state and
// no claimed task instance is still running (t <= k < t + d); -1 if none.
int repair_time(const Scenario& world, const Plan& plan, int from) {
  for (int k = from; k < world.horizon; ++k) {
    bool ok = true;
    for (const RobotPlan& r : plan.robots)
      if (k >= static_cast<int>(r.timeline.size()) || r.timeline[k].on_edge())
        ok = false;
    for (const Claim& c : plan.claims)
      if (c.credit > 0 && c.t <= k &&
          k < c.t + task_duration(world.formula, c.task))
        ok = false;
    if (ok) return k;
  }
  return -1;
}

// The plan's robots wait from k on at their state at k; only carries leaving
// before k and claims made by k remain. nullopt if some robot cannot wait.
std::optional<Plan> prefix_plan(const Scenario& world, const Plan& plan,
                                int k) {
  Plan p = plan;
  for (RobotPlan& r : p.robots) {
    const PlanStep at = r.timeline[k];
    const int q = world.env.find_state(at.state);
    if (q < 0 || (k < world.horizon && world.env.self_loop(q) < 0))
      return std::nullopt;
    for (int t = k + 1; t < static_cast<int>(r.timeline.size()); ++t)
      r.timeline[t] = at;
    std::vector<Carry> kept;
    for (const Carry& c : r.carry)
      if (c.t < k) kept.push_back(c);
    r.carry = std::move(kept);
  }
  std::vector<Claim> claims;
  for (const Claim& c : p.claims)
    if (c.t <= k) claims.push_back(c);
  p.claims = std::move(claims);
  return p;
}

// The rest of the mission after k: the operands F[a,b] T of a top-level ∧ or
// ∨ (or the single operand) whose window is still open after k and whose
// task the prefix did not fully pay, windows shifted by k, tasks numbered
// anew (original_id maps back). nullopt for another shape, or nothing left.
std::optional<Formula> rest_of_mission(const Formula& f, int k,
                                       const std::vector<Claim>& paid,
                                       std::vector<int>& original_id) {
  original_id.clear();
  if (!f) return std::nullopt;
  const bool is_and = std::holds_alternative<And>(f->value);
  const bool is_or = std::holds_alternative<Or>(f->value);
  std::vector<Formula> kept;
  for (const Formula& op : top_level_operands(f)) {
    if (std::holds_alternative<TrueFormula>(op->value)) continue;
    Interval w;
    const Task* task = eventually_task(op, &w);
    if (!task) return std::nullopt;
    double credit = 0;
    for (const Claim& c : paid)
      if (c.task == task->id) credit = std::max(credit, c.credit);
    if (credit >= 1 - kFeasibilityTol) continue;  // done
    const int a = std::max(w.a, k + 1) - k;
    const int b = w.b - k;
    if (b < a) continue;  // its window closed
    Task t = *task;
    t.id = static_cast<int>(original_id.size());
    original_id.push_back(task->id);
    kept.push_back(make_formula(Eventually{Interval{a, b}, make_formula(t)}));
  }
  if (kept.empty()) return std::nullopt;
  if (kept.size() == 1) return kept.front();
  if (is_or) return make_formula(Or{std::move(kept)});
  if (is_and) return make_formula(And{std::move(kept)});
  return std::nullopt;
}

const RobotPlan* find_robot(const Plan& plan, const std::string& id) {
  for (const RobotPlan& r : plan.robots)
    if (r.id == id) return &r;
  return nullptr;
}

// The plan's prefix [0, k] followed by the repair round's plan (its time 0 is
// k), waiting at the end up to K. nullopt if a robot cannot wait there.
std::optional<Plan> concatenate(const Scenario& world, const Plan& plan, int k,
                                const Plan& rest,
                                const std::vector<int>& original_id) {
  Plan out = plan;
  out.satisfaction.reset();
  out.exploration.reset();
  out.objective.reset();
  const int K = world.horizon;
  for (RobotPlan& r : out.robots) {
    const RobotPlan* s = find_robot(rest, r.id);
    CATLAS_CHECK(s && !s->timeline.empty(), "repair round lost robot " + r.id);
    r.timeline.resize(k + 1);
    for (size_t t = 1; t < s->timeline.size() && k + static_cast<int>(t) <= K;
         ++t)
      r.timeline.push_back(s->timeline[t]);
    const PlanStep last = r.timeline.back();
    if (static_cast<int>(r.timeline.size()) < K + 1) {
      const int q = world.env.find_state(last.state);
      if (last.on_edge() || q < 0 || world.env.self_loop(q) < 0)
        return std::nullopt;
      r.timeline.resize(K + 1, last);
    }
    std::vector<Carry> carries;
    for (const Carry& c : r.carry)
      if (c.t < k) carries.push_back(c);
    for (Carry c : s->carry) {
      c.t += k;
      carries.push_back(std::move(c));
    }
    r.carry = std::move(carries);
  }
  std::vector<Claim> claims;
  for (const Claim& c : plan.claims)
    if (c.t <= k) claims.push_back(c);
  for (Claim c : rest.claims) {
    CATLAS_CHECK(c.task >= 0 && c.task < static_cast<int>(original_id.size()),
                 "repair round claims an unknown task");
    c.task = original_id[c.task];
    c.t += k;
    claims.push_back(c);
  }
  out.claims = std::move(claims);
  return out;
}

// --- repair on the whole horizon with the executed prefix pinned ---

// A moving traversal of a timeline: departure t0 along edge e, arrival t1
// (-1 when still on the edge at K).
struct Move {
  int t0 = 0;
  int e = -1;
  int t1 = -1;
};

std::vector<Move> moves_of(const Scenario& world,
                           const std::vector<PlanStep>& tl) {
  const Environment& env = world.env;
  std::vector<Move> out;
  const int last = static_cast<int>(tl.size()) - 1;
  for (int t = 0; t < last; ++t) {
    if (tl[t].on_edge()) continue;
    const int u = env.find_state(tl[t].state);
    const PlanStep& b = tl[t + 1];
    const int v = env.find_state(b.on_edge() ? b.to : b.state);
    if (!b.on_edge() && v == u) continue;  // a wait
    Move m;
    m.t0 = t;
    m.e = u >= 0 && v >= 0 ? env.find_edge(u, v) : -1;
    int t1 = t + 1;
    while (t1 <= last && tl[t1].on_edge()) ++t1;
    m.t1 = t1 <= last ? t1 : -1;
    out.push_back(m);
  }
  return out;
}

// What departed from the plan first, at a time >= from, as the robots see
// it: a traversal late (known when the plan's duration has passed since its
// departure), an edge found closed (known at the next step, the robot still
// at its source), a breakdown (at its step).
struct Deviation {
  int t = -1;
  int robot = -1;
  std::string cause;
  std::string state;
};

std::optional<Deviation> first_deviation(const Realisation& real, int from) {
  std::optional<Deviation> best;
  auto consider = [&](int t, int robot, const char* cause) {
    if (t < from || (best && t >= best->t)) return;
    Deviation d;
    d.t = t;
    d.robot = robot;
    d.cause = cause;
    best = d;
  };
  for (const Traversal& tr : real.events.traversals)
    if (tr.late) consider(tr.t + tr.planned, tr.robot, "late");
  for (const TravelEvents::Closed& c : real.events.closed)
    consider(c.t + 1, c.robot, "closed");
  for (const auto& [robot, t] : real.events.breakdowns)
    consider(t, robot, "breakdown");
  if (best) {
    const std::vector<PlanStep>& tl = real.plan.robots.at(best->robot).timeline;
    for (int k = std::min(best->t, static_cast<int>(tl.size()) - 1); k >= 0;
         --k)
      if (!tl[k].on_edge()) {
        best->state = tl[k].state;
        break;
      }
  }
  return best;
}

// How robot j stands at the repair time k in the realised prefix.
struct Standing {
  std::vector<Move> made;  ///< its moves departed before k
  bool on_edge = false;    ///< on the last of `made` at k
  int arrival = -1;        ///< assumed arrival of that move (on an edge)
  bool held = false;       ///< broken down, or not arriving by K
  bool lost = false;       ///< on an edge it does not leave by K
};

// The robots assume the edge they are on takes the shortest duration it
// allows that is still possible: the smallest of W(e) and the support
// greater than the time already spent.
int assumed_arrival(const Scenario& world, const Move& m, int k) {
  const int e = m.e;
  int best = -1;
  auto consider = [&](int d) {
    if (m.t0 + d > k && (best < 0 || d < best)) best = d;
  };
  consider(world.env.edge(e).weight);
  for (const DurationOutcome& o : world.env.travel(e).durations)
    consider(o.steps);
  return best < 0 ? -1 : m.t0 + best;
}

// The lowest initial amount of each (resource, state) that the executed
// prefix (carries leaving before k, claims before k) needs: at each time
// the arrivals, then the claims and departures.
Eigen::MatrixXd prefix_need(const Scenario& world, const Plan& executed,
                            const std::vector<std::vector<Move>>& moves,
                            int k) {
  const int H = world.num_resources(), Q = world.env.num_states();
  const int K = world.horizon;
  // flow[t](h, q): + arrivals, then − outflows, per step.
  std::vector<Eigen::MatrixXd> in(K + 2, Eigen::MatrixXd::Zero(H, Q));
  std::vector<Eigen::MatrixXd> out(K + 2, Eigen::MatrixXd::Zero(H, Q));
  for (size_t j = 0; j < executed.robots.size(); ++j)
    for (const Carry& c : executed.robots[j].carry) {
      if (c.t >= k) continue;
      const int u = world.env.find_state(c.from);
      const int v = world.env.find_state(c.to);
      int arrive = -1;
      for (const Move& m : moves[j])
        if (m.t0 == c.t) arrive = m.t1;
      for (const auto& [name, amount] : c.amounts) {
        const int h = world.find_resource(name);
        if (h < 0 || u < 0) continue;
        out[c.t](h, u) += amount;
        if (arrive >= 0 && v >= 0) in[arrive](h, v) += amount;
      }
    }
  std::map<int, const Task*> tasks;
  for_each_task(world.formula, [&](const Task& t) { tasks[t.id] = &t; });
  for (const Claim& c : executed.claims) {
    if (c.t >= k || !tasks.count(c.task)) continue;
    const Task& task = *tasks[c.task];
    for (int q = 0; q < Q; ++q) {
      if (!world.env.has_label(q, task.label)) continue;
      for (const auto& [name, amount] : task.resources) {
        const int h = world.find_resource(name);
        if (h >= 0) out[c.t](h, q) += c.credit * amount;
      }
    }
  }
  Eigen::MatrixXd level = Eigen::MatrixXd::Zero(H, Q);
  Eigen::MatrixXd need = Eigen::MatrixXd::Zero(H, Q);
  for (int t = 0; t <= K + 1; ++t) {
    level += in[t] - out[t];
    need = need.cwiseMax(-level);
  }
  return need;
}

// The plan going on after k as the robots expect it: the realised prefix,
// the robot on an edge arriving at its assumed time, then the plan's
// remaining moves in order, each departing at its time or on arrival if
// later and taking the plan's duration; a robot stopped at a closed edge or
// broken down stays as realised. nullopt when a timeline cannot be built.
Plan going_on(const Scenario& world, const Plan& plan, const Realisation& real,
              const Plan& executed, const std::vector<Standing>& at, int k) {
  const Environment& env = world.env;
  const int K = world.horizon;
  Plan out = plan;
  out.satisfaction.reset();
  out.exploration.reset();
  out.objective.reset();
  for (size_t j = 0; j < out.robots.size(); ++j) {
    RobotPlan& r = out.robots[j];
    const RobotPlan& rr = real.plan.robots[j];
    std::vector<Carry> carries;
    for (const Carry& c : executed.robots[j].carry)
      if (c.t < k) carries.push_back(c);
    r.failed = rr.failed && *rr.failed <= k ? rr.failed : std::nullopt;
    bool stuck = at[j].held;
    for (const TravelEvents::Closed& c : real.events.closed)
      if (c.robot == static_cast<int>(j) && c.t < k) stuck = true;
    std::vector<PlanStep> tl(rr.timeline.begin(), rr.timeline.begin() + k + 1);
    if (stuck) {
      r.timeline = rr.timeline;
      r.carry = std::move(carries);
      continue;
    }
    int ready = k;
    if (at[j].on_edge) {
      const Edge& e = env.edge(at[j].made.back().e);
      for (int t = k + 1; t < at[j].arrival; ++t)
        tl.push_back(PlanStep::edge(env.state(e.from).id, env.state(e.to).id));
      tl.push_back(PlanStep::at(env.state(e.to).id));
      ready = at[j].arrival;
    }
    const std::vector<Move> planned = moves_of(world, r.timeline);
    for (size_t i = at[j].made.size(); i < planned.size() && ready <= K; ++i) {
      const Move& m = planned[i];
      const Edge& e = env.edge(m.e);
      const int tau = std::max(m.t0, ready);
      const int steps = (m.t1 < 0 ? K + 1 : m.t1) - m.t0;
      for (int t = ready + 1; t <= tau && t <= K; ++t) tl.push_back(tl.back());
      if (tau >= K) break;
      for (const Carry& c : r.carry)
        if (c.t == m.t0 && c.from == env.state(e.from).id &&
            c.to == env.state(e.to).id) {
          Carry moved = c;
          moved.t = tau;
          carries.push_back(std::move(moved));
        }
      for (int t = tau + 1; t < tau + steps && t <= K; ++t)
        tl.push_back(PlanStep::edge(env.state(e.from).id, env.state(e.to).id));
      if (tau + steps <= K) tl.push_back(PlanStep::at(env.state(e.to).id));
      ready = tau + steps;
    }
    while (static_cast<int>(tl.size()) < K + 1) tl.push_back(tl.back());
    r.timeline = std::move(tl);
    r.carry = std::move(carries);
  }
  return out;
}

// The repair scenario and the prefix it keeps (see repair_plan).
struct PinnedProblem {
  Scenario world;
  PrefixPins pins;
};

std::optional<PinnedProblem> pinned_problem(const Scenario& world,
                                            const Realisation& real,
                                            const Plan& executed,
                                            const std::vector<Standing>& at,
                                            int k) {
  const Environment& env = world.env;
  const int K = world.horizon;
  // The model's durations: of an edge the prefix took, the shortest of its
  // traversals (every traversal made then fits, waiting first, and the
  // rest is planned on what was seen); of another, W(e); closed edges left
  // out.
  std::vector<int> steps(env.num_edges(), 0);
  std::vector<char> seen(env.num_edges(), 0);
  for (int e = 0; e < env.num_edges(); ++e) steps[e] = env.edge(e).weight;
  auto take = [&](int e, int d) {
    steps[e] = seen[e] ? std::min(steps[e], d) : d;
    seen[e] = 1;
  };
  for (size_t j = 0; j < at.size(); ++j)
    for (size_t i = 0; i < at[j].made.size(); ++i) {
      const Move& m = at[j].made[i];
      if (m.e < 0) return std::nullopt;
      const bool last = i + 1 == at[j].made.size();
      if (last && at[j].lost) continue;
      const int arrive = last && at[j].on_edge ? at[j].arrival : m.t1;
      take(m.e, arrive - m.t0);
    }
  for (const TravelEvents::Closed& c : real.events.closed)
    if (c.t < k) steps[c.edge] = 0;
  PinnedProblem out;
  out.world = travel_scenario(world, steps);
  Scenario& rest = out.world;
  // One class per robot: a class's flows are its robot's. A robot that is
  // held (broken down, or on an edge past K) has no capability left.
  rest.classes.clear();
  for (size_t j = 0; j < world.robots.size(); ++j) {
    RobotClass c = world.classes.at(world.robots[j].cls);
    c.name = world.robots[j].id;
    if (at[j].held) c.capabilities.clear();
    rest.classes.push_back(std::move(c));
    rest.robots[j].cls = static_cast<int>(j);
  }
  Plan& p = out.pins.plan;
  p.horizon = K;
  out.pins.k = k;
  for (size_t j = 0; j < world.robots.size(); ++j) {
    const RobotPlan& rr = real.plan.robots.at(j);
    RobotPlan rp;
    rp.id = world.robots[j].id;
    rp.cls = rest.classes[j].name;
    rp.start = env.state(world.robots[j].start).id;
    std::vector<PlanStep>& tl = rp.timeline;
    tl.push_back(rr.timeline.at(0));
    int until = k;
    for (size_t i = 0; i < at[j].made.size(); ++i) {
      const Move& m = at[j].made[i];
      const bool last = i + 1 == at[j].made.size();
      if (last && at[j].lost) break;
      const int arrive = last && at[j].on_edge ? at[j].arrival : m.t1;
      const Edge& e = rest.env.edge(
          rest.env.find_edge(env.edge(m.e).from, env.edge(m.e).to));
      const int depart = arrive - e.weight;
      while (static_cast<int>(tl.size()) <= depart) tl.push_back(tl.back());
      for (int t = depart + 1; t < arrive; ++t)
        tl.push_back(PlanStep::edge(env.state(e.from).id, env.state(e.to).id));
      tl.push_back(PlanStep::at(env.state(e.to).id));
      for (const Carry& c : executed.robots.at(j).carry)
        if (c.t == m.t0) {
          Carry moved = c;
          moved.t = depart;
          rp.carry.push_back(std::move(moved));
        }
      until = std::max(until, arrive);
    }
    while (static_cast<int>(tl.size()) < K + 1) tl.push_back(tl.back());
    if (at[j].held) until = K + 1;
    out.pins.until.push_back(until);
    p.robots.push_back(std::move(rp));
  }
  for (const Claim& c : real.plan.claims)
    if (c.t < k) p.claims.push_back(c);
  return out;
}

// `plan` (a plan of `world` that follows the realised prefix up to k and the
// robots on an edge to their assumed arrival) in the pinned problem's
// terms: the pinned plan up to each robot's pinned time, `plan` after.
Plan in_model(const PinnedProblem& problem, const Plan& plan) {
  Plan out = problem.pins.plan;
  for (size_t j = 0; j < out.robots.size(); ++j) {
    RobotPlan& r = out.robots[j];
    const int until = problem.pins.until[j];
    const RobotPlan& p = plan.robots.at(j);
    if (until > static_cast<int>(p.timeline.size()) - 1) continue;
    for (size_t t = until + 1; t < p.timeline.size(); ++t)
      r.timeline[t] = p.timeline[t];
    std::vector<Carry> carries;
    for (const Carry& c : r.carry)
      if (c.t < until) carries.push_back(c);
    for (const Carry& c : p.carry)
      if (c.t >= until) carries.push_back(c);
    r.carry = std::move(carries);
  }
  out.claims = plan.claims;
  return out;
}

// The realised prefix [0, k], the robots on an edge arriving as assumed,
// and the pinned round's plan after; the carries taken before k and the
// round's after; the claims before k and the round's.
std::optional<Plan> splice(const Scenario& world, const Plan& plan,
                           const Realisation& real, const Plan& executed,
                           const std::vector<Standing>& at, int k,
                           const Plan& round) {
  const Environment& env = world.env;
  const int K = world.horizon;
  Plan out = plan;
  out.satisfaction.reset();
  out.exploration.reset();
  out.objective.reset();
  for (size_t j = 0; j < out.robots.size(); ++j) {
    RobotPlan& r = out.robots[j];
    const RobotPlan& rr = real.plan.robots.at(j);
    const RobotPlan* s = find_robot(round, r.id);
    CATLAS_CHECK(s && static_cast<int>(s->timeline.size()) == K + 1,
                 "repair round lost robot " + r.id);
    r.failed = rr.failed && *rr.failed <= k ? rr.failed : std::nullopt;
    std::vector<Carry> carries;
    for (const Carry& c : executed.robots.at(j).carry)
      if (c.t < k) carries.push_back(c);
    if (at[j].held) {
      r.timeline = rr.timeline;
      r.carry = std::move(carries);
      continue;
    }
    std::vector<PlanStep> tl(rr.timeline.begin(), rr.timeline.begin() + k + 1);
    int from = k;
    if (at[j].on_edge) {
      const Edge& e = env.edge(at[j].made.back().e);
      for (int t = k + 1; t < at[j].arrival; ++t)
        tl.push_back(PlanStep::edge(env.state(e.from).id, env.state(e.to).id));
      tl.push_back(PlanStep::at(env.state(e.to).id));
      from = at[j].arrival;
    }
    if (!(s->timeline[from] == tl.back())) return std::nullopt;
    for (int t = from + 1; t <= K; ++t) tl.push_back(s->timeline[t]);
    for (const Carry& c : s->carry)
      if (c.t >= from) carries.push_back(c);
    r.timeline = std::move(tl);
    r.carry = std::move(carries);
  }
  std::vector<Claim> claims;
  for (const Claim& c : real.plan.claims)
    if (c.t < k) claims.push_back(c);
  for (const Claim& c : round.claims)
    if (c.t >= k) claims.push_back(c);
  out.claims = std::move(claims);
  return out;
}

}  // namespace

namespace {

// The syntactic repair is exact (and kept, so that its results stay what
// they were) for a top-level ∧ / ∨ of F[a,b] T operands without exchange
// states and with stocks that reset, when the trigger is a shortfall and the
// travel is certain.
bool syntactic_repair_applies(const Scenario& world) {
  if (world.exchange_restricted() || !world.dynamics.reset ||
      world.has_travel_uncertainty())
    return false;
  for (const Formula& op : top_level_operands(world.formula))
    if (!std::holds_alternative<TrueFormula>(op->value) &&
        !eventually_task(op, nullptr))
      return false;
  return true;
}

std::vector<Standing> standing_at(const Scenario& world,
                                  const Realisation& real, int k) {
  std::vector<Standing> out;
  for (const RobotPlan& rr : real.plan.robots) {
    Standing s;
    for (const Move& m : moves_of(world, rr.timeline))
      if (m.t0 < k) s.made.push_back(m);
    s.held = rr.failed && *rr.failed <= k;
    if (rr.timeline.at(k).on_edge() && !s.made.empty() &&
        s.made.back().e >= 0) {
      s.on_edge = true;
      s.arrival = assumed_arrival(world, s.made.back(), k);
      if (s.arrival < 0 || s.arrival > world.horizon) {
        s.lost = true;
        s.held = true;
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

// The executed plan as seen up to k: every robot stays after k where it is
// at k (on an edge it occupies no state), for the observations of [0, k].
Plan seen_until(const Plan& executed, int k) {
  Plan p = executed;
  for (RobotPlan& r : p.robots)
    for (int t = k + 1; t < static_cast<int>(r.timeline.size()); ++t)
      r.timeline[t] = r.timeline[k];
  return p;
}

// Whether the model of `world` fits the memory limit (check_model_size).
bool model_fits(const Scenario& world) {
  try {
    check_model_size(world);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace

std::optional<std::string> repair_unsupported(const Scenario& world) {
  (void)world;
  return std::nullopt;
}

RepairedPlan repair_plan(const Scenario& world, const Plan& plan,
                         const Belief& belief, const RepairOptions& options,
                         const std::mt19937_64& rng) {
  // The iteration's travel, as the simulator will draw it from the same
  // state of rng: the repaired plan meets the same closed edges, breakdowns
  // and, traversal by traversal, the same durations.
  std::mt19937_64 travel_rng = rng;
  const TravelDraw draw = world.has_travel_uncertainty()
                              ? draw_travel(world, true_law(world), travel_rng)
                              : TravelDraw{};
  return repair_plan(world, plan, belief, options, rng, draw);
}

RepairedPlan repair_plan(const Scenario& world, const Plan& plan,
                         const Belief& belief, const RepairOptions& options,
                         const std::mt19937_64& rng, const TravelDraw& draw) {
  RepairedPlan out;
  out.plan = plan;
  if (!world.formula) return out;
  const bool travelling = world.has_travel_uncertainty();
  auto realise = [&](const Plan& p) {
    if (travelling) return realise_plan(world, p, draw);
    Realisation r;
    r.plan = p;
    return r;
  };
  // The piles found short so far: their initial amount is known exactly
  // (what was found plus what the plan's own events there took before).
  std::vector<std::pair<int, int>> known_piles;
  // The robots' view of the initial stocks: `base` with the piles found
  // short set to what they are.
  auto view = [&](const Eigen::MatrixXd& base) {
    Eigen::MatrixXd v = base;
    for (const auto& [h, q] : known_piles) v(h, q) = world.truth(h, q);
    return v;
  };
  auto expect = [&](const Eigen::MatrixXd& initial, const Plan& p) {
    Scenario believed = world;
    believed.truth = initial;
    return execute_plan(believed, p).report.satisfaction;
  };
  const bool syntactic = syntactic_repair_applies(world);
  // A repair is taken for its J_sat: a round whose start reaches the
  // satisfaction bound settles there.
  RepairOptions settling = options;
  settling.planner.settle_at_satisfaction_bound = true;
  int from = 0;
  int made = 0;
  while (made < options.max_repairs) {
    const Realisation real = realise(out.plan);
    const Execution ex = execute_plan(world, real.plan);
    const std::optional<Shortfall> short_pickup =
        first_shortfall(world, real.plan, ex.executed, from);
    const std::optional<Deviation> deviation =
        travelling ? first_deviation(real, from) : std::nullopt;
    if (!short_pickup && !deviation) break;
    const bool by_shortfall =
        short_pickup && (!deviation || short_pickup->t <= deviation->t);
    const int trigger = by_shortfall ? short_pickup->t : deviation->t;
    if (trigger >= world.horizon) break;
    from = trigger + 1;
    if (by_shortfall && short_pickup->state >= 0)
      for (int h : short_pickup->resources)
        known_piles.emplace_back(h, short_pickup->state);
    RepairRecord rec;
    rec.trigger_time = trigger;
    if (by_shortfall) {
      rec.robot = out.plan.robots[short_pickup->robot].id;
      rec.state = short_pickup->state >= 0
                      ? world.env.state(short_pickup->state).id
                      : std::string();
      rec.resource = short_pickup->first_resource;
      rec.expected = short_pickup->expected;
      rec.found = short_pickup->found;
    } else {
      rec.cause = deviation->cause;
      rec.robot = out.plan.robots[deviation->robot].id;
      rec.state = deviation->state;
    }
    rec.satisfaction_before = ex.report.satisfaction;
    rec.satisfaction_after = ex.report.satisfaction;

    const int k0 = syntactic ? repair_time(world, out.plan, trigger) : -1;
    const std::optional<Plan> prefix =
        k0 >= 0 ? prefix_plan(world, out.plan, k0) : std::nullopt;
    std::optional<Execution> pre;
    std::vector<int> original_id;
    std::optional<Formula> rest;
    if (prefix) {
      pre = execute_plan(world, *prefix);
      rest =
          rest_of_mission(world.formula, k0, pre->executed.claims, original_id);
    }
    if (rest) {
      // The syntactic repair (the rest of an ∧ / ∨ of F tasks after k).
      const int k = k0;
      // What the robots know at k: the belief with the prefix's
      // observations, its risk stocks, the known net changes of the prefix,
      // and the piles found short as they are.
      // (Drawn from a copy of rng: the loop's random stream, and so the
      // observations the executor reports, do not depend on the repairs.)
      Belief known = belief;
      std::mt19937_64 sensing = rng;
      update_belief(known, observe(world, pre->executed, sensing));
      const Eigen::MatrixXd known_view =
          view(risk_stocks(world, known, options.risk));
      Belief now{known_view + (pre->left - world.truth),
                 Eigen::MatrixXd::Zero(world.truth.rows(), world.truth.cols())};
      const Eigen::MatrixXd stocks = planning_stocks(world, now);

      Scenario rest_world = world;
      rest_world.formula = *rest;
      rest_world.specification = to_string(*rest);
      rest_world.horizon = bound(*rest);
      rest_world.truth = pre->left;
      for (Robot& robot : rest_world.robots) {
        const RobotPlan* r = find_robot(out.plan, robot.id);
        CATLAS_CHECK(r != nullptr, "plan lacks robot " + robot.id);
        robot.start = world.env.find_state(r->timeline[k].state);
      }
      // The exact solve within a node budget, as the pinned round's: the
      // same repair on every machine, the time limit the safety net.
      PlannerOptions planner = settling.planner;
      planner.solver.node_limit = search_work(rest_world).repair_nodes;
      planner.start_as_incumbent = true;
      const PlanningResult round =
          options.solver
              ? plan_round(rest_world, stocks, uncertainty_map(world, known),
                           planner, *options.solver)
              : plan_round(rest_world, stocks, uncertainty_map(world, known),
                           planner);
      rec.time = k;
      rec.status = round.plan.status;
      rec.stopped_by =
          round_stopped_by(round.plan.status, round.plan.statistics);
      rec.solve_seconds = round.solve_seconds;
      ++made;
      std::optional<Plan> repaired;
      if (has_solution(round.solve.status)) {
        rec.satisfaction_planned = round.satisfaction;
        repaired = concatenate(world, out.plan, k, round.plan, original_id);
      }
      // Taken when the robots expect more from it than from going on.
      if (repaired) {
        rec.expected_before = expect(known_view, out.plan);
        rec.expected_after = expect(known_view, *repaired);
        rec.accepted = rec.expected_after >= rec.expected_before - 1e-9;
      }
      if (rec.accepted) {
        rec.satisfaction_after =
            execute_plan(world, *repaired).report.satisfaction;
        repaired->status = "repaired";
        out.plan = std::move(*repaired);
        from = k;
      }
      out.repairs.push_back(std::move(rec));
      continue;
    }

    // The repair on the whole horizon: the executed prefix [0, k] pinned,
    // robots on an edge until they arrive (as they assume), robots broken
    // down where they stay; the formula itself counts what is done.
    const int k = trigger;
    rec.time = k;
    const std::vector<Standing> at = standing_at(world, real, k);
    Belief known = belief;
    std::mt19937_64 sensing = rng;
    update_belief(known, observe(world, seen_until(ex.executed, k), sensing));
    std::vector<std::vector<Move>> moves;
    for (const RobotPlan& r : real.plan.robots)
      moves.push_back(moves_of(world, r.timeline));
    // What the robots know of the initial stocks: the risk stocks of the
    // belief, the piles found short as they are, and at least what the
    // prefix took.
    const Eigen::MatrixXd known_view =
        view(risk_stocks(world, known, options.risk))
            .cwiseMax(prefix_need(world, ex.executed, moves, k));
    std::optional<PinnedProblem> problem =
        pinned_problem(world, real, ex.executed, at, k);
    ++made;
    // The pinned round builds its model (one class per robot) in full: not
    // past the memory limit.
    if (problem && !model_fits(problem->world)) problem.reset();
    if (!problem) {
      rec.status = "unsupported";
      out.repairs.push_back(std::move(rec));
      continue;
    }
    problem->world.truth = known_view;
    // Going on with the plan as the robots expect it, executed on what they
    // know (its loads and claims as they would be paid): the start to beat.
    // Should that not be a plan (a load that cannot wait at a state that is
    // not an exchange state), going on as it happens.
    Scenario believed = world;
    believed.truth = known_view;
    std::optional<Execution> before;
    try {
      before = execute_plan(
          believed, going_on(world, out.plan, real, ex.executed, at, k));
    } catch (const InternalError&) {
      before = execute_plan(believed, real.plan);
    }
    std::shared_ptr<MilpSolver> own;
    MilpSolver* solver = options.solver;
    if (!solver) {
      own = make_solver(options.planner.solver);
      solver = own.get();
    }
    // Going on already reaches the round's satisfaction bound on what the
    // robots know: no plan can be taken over it (the rule asks for a higher
    // J_sat), so none is solved.
    // (1 without one: J_sat's own bound, and the round need not look again.)
    const double bound =
        satisfaction_bound(problem->world, known_view, *solver,
                           std::max(1.0, options.planner.solver.time_limit_s))
            .value_or(1.0);
    problem->pins.satisfaction_bound = bound;
    if (before->report.satisfaction >= bound - 1e-9) {
      rec.status = "skipped";
      rec.expected_before = before->report.satisfaction;
      rec.expected_after = before->report.satisfaction;
      out.repairs.push_back(std::move(rec));
      continue;
    }
    problem->pins.starts.push_back(in_model(*problem, before->executed));
    const PlanningResult round = plan_pinned_round(
        problem->world, known_view, uncertainty_map(world, known),
        settling.planner, *solver, problem->pins);
    rec.status = round.plan.status;
    rec.stopped_by = round.plan.statistics.value("stopped_by", "");
    rec.solve_seconds = round.solve_seconds;
    std::optional<Plan> repaired;
    if (has_solution(round.solve.status)) {
      rec.satisfaction_planned = round.satisfaction;
      repaired = splice(world, out.plan, real, ex.executed, at, k, round.plan);
    }
    if (repaired) {
      rec.expected_before = before->report.satisfaction;
      rec.expected_after = expect(known_view, *repaired);
      // The round starts from going on: a tie is going on with the loads
      // the robots expect to find, no reason to change the plan.
      rec.accepted = rec.expected_after > rec.expected_before + 1e-9;
    }
    if (rec.accepted) {
      repaired->status = "repaired";
      rec.satisfaction_after =
          execute_plan(world, realise(*repaired).plan).report.satisfaction;
      out.plan = std::move(*repaired);
    }
    out.repairs.push_back(std::move(rec));
  }
  return out;
}

WorldExecutor repairing_simulator(std::mt19937_64& rng, const LoopOptions& loop,
                                  int max_repairs) {
  // One solver for every repair round of the run (with isolation, one
  // child process serves them).
  std::shared_ptr<MilpSolver> solver = make_solver(loop.planner.solver);
  return [&rng, loop, max_repairs, solver](const Plan& plan, int iteration,
                                           const Belief& belief,
                                           const Scenario& world) {
    RepairOptions ro;
    ro.planner = round_planner_options(loop, iteration);
    ro.risk = loop.settings.risk;
    ro.max_repairs = max_repairs;
    ro.solver = solver.get();
    RepairedPlan repaired = repair_plan(world, plan, belief, ro, rng);
    ExecutionOutcome out =
        world_simulator(rng)(repaired.plan, iteration, belief, world);
    out.repairs = std::move(repaired.repairs);
    return out;
  };
}

}  // namespace catlas
