// Repair during execution (issue 14; docs/formulation.md section 11,
// "Repair"): when a pickup finds less than the plan expected, the robots
// replan the rest of the horizon from where they stand.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "catlas/error.hpp"
#include "catlas/loop.hpp"
#include "catlas/tolerance.hpp"

namespace catlas {

namespace {

// The first pickup of `planned` at a departure time >= `from` that took less
// than planned in `executed` (the same robots and carries, in order).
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
  for (size_t j = 0; j < planned.robots.size(); ++j) {
    const RobotPlan& p = planned.robots[j];
    const RobotPlan& e = executed.robots.at(j);
    CATLAS_CHECK(p.carry.size() == e.carry.size(),
                 "executed plan lost a carry");
    for (size_t c = 0; c < p.carry.size(); ++c) {
      const Carry& carry = p.carry[c];
      if (carry.t < from || (best && carry.t >= best->t)) continue;
      Shortfall s;
      for (const auto& [name, amount] : carry.amounts) {
        const double want = std::isfinite(amount) && amount > 0 ? amount : 0;
        auto it = e.carry[c].amounts.find(name);
        const double got = it == e.carry[c].amounts.end() ? 0 : it->second;
        if (want - got <= kFeasibilityTol * std::max(1.0, want)) continue;
        const int h = world.find_resource(name);
        if (h < 0) continue;
        if (s.resources.empty()) {
          s.first_resource = name;
          s.expected = want;
          s.found = got;
        }
        s.resources.push_back(h);
      }
      if (s.resources.empty()) continue;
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

}  // namespace

std::optional<std::string> repair_unsupported(const Scenario& world) {
  if (world.exchange_restricted())
    return std::string("the scenario has exchange states");
  if (!world.dynamics.reset)
    return std::string(
        "the resources carry over between iterations (dynamics.reset false)");
  if (!world.formula) return std::nullopt;
  for (const Formula& op : top_level_operands(world.formula))
    if (!std::holds_alternative<TrueFormula>(op->value) &&
        !eventually_task(op, nullptr))
      return std::string(
          "the mission is not a conjunction or disjunction of F[a,b] T "
          "operands");
  return std::nullopt;
}

RepairedPlan repair_plan(const Scenario& world, const Plan& plan,
                         const Belief& belief, const RepairOptions& options,
                         const std::mt19937_64& rng) {
  RepairedPlan out;
  out.plan = plan;
  if (repair_unsupported(world)) return out;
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
  int from = 0;
  int made = 0;
  while (made < options.max_repairs) {
    const Execution ex = execute_plan(world, out.plan);
    const std::optional<Shortfall> short_pickup =
        first_shortfall(world, out.plan, ex.executed, from);
    if (!short_pickup) break;
    from = short_pickup->t + 1;
    if (short_pickup->state >= 0)
      for (int h : short_pickup->resources)
        known_piles.emplace_back(h, short_pickup->state);
    const int k = repair_time(world, out.plan, short_pickup->t);
    if (k < 0) break;
    const std::optional<Plan> prefix = prefix_plan(world, out.plan, k);
    if (!prefix) break;
    const Execution pre = execute_plan(world, *prefix);
    std::vector<int> original_id;
    const std::optional<Formula> rest =
        rest_of_mission(world.formula, k, pre.executed.claims, original_id);
    if (!rest) break;

    // What the robots know at k: the belief with the prefix's observations,
    // its risk stocks, the known net changes of the prefix, and the piles
    // found short as they are.
    // (Drawn from a copy of rng: the loop's random stream, and so the
    // observations the executor reports, do not depend on the repairs.)
    Belief known = belief;
    std::mt19937_64 sensing = rng;
    update_belief(known, observe(world, pre.executed, sensing));
    const Eigen::MatrixXd known_view =
        view(risk_stocks(world, known, options.risk));
    Belief now{known_view + (pre.left - world.truth),
               Eigen::MatrixXd::Zero(world.truth.rows(), world.truth.cols())};
    const Eigen::MatrixXd stocks = planning_stocks(world, now);

    Scenario rest_world = world;
    rest_world.formula = *rest;
    rest_world.specification = to_string(*rest);
    rest_world.horizon = bound(*rest);
    rest_world.truth = pre.left;
    for (Robot& robot : rest_world.robots) {
      const RobotPlan* r = find_robot(out.plan, robot.id);
      CATLAS_CHECK(r != nullptr, "plan lacks robot " + robot.id);
      robot.start = world.env.find_state(r->timeline[k].state);
    }
    const PlanningResult round =
        options.solver
            ? plan_round(rest_world, stocks, uncertainty_map(world, known),
                         options.planner, *options.solver)
            : plan_round(rest_world, stocks, uncertainty_map(world, known),
                         options.planner);
    RepairRecord rec;
    rec.time = k;
    rec.trigger_time = short_pickup->t;
    rec.robot = out.plan.robots[short_pickup->robot].id;
    rec.state = short_pickup->state >= 0
                    ? world.env.state(short_pickup->state).id
                    : std::string();
    rec.resource = short_pickup->first_resource;
    rec.expected = short_pickup->expected;
    rec.found = short_pickup->found;
    rec.satisfaction_before = ex.report.satisfaction;
    rec.satisfaction_after = ex.report.satisfaction;
    rec.status = round.plan.status;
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
