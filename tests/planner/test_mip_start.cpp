// The MIP start (src/planner/mip_start.cpp: assignment_from_plan and
// assignment_from_schedule): a plan as a complete assignment of the round
// model's columns. For every plan of tiny instances (enumerated by the brute
// force's search) the assignment keeps every bound and row of the MilpModel
// and its objective is the plan's, J_sat + w·α·J_exp − λ·travel, scored by
// the monitor; by hand, its columns; and plans the model cannot represent
// give none.
#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "catlas/environment.hpp"
#include "catlas/execution.hpp"
#include "catlas/formula.hpp"
#include "catlas/milp.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/stocks.hpp"
#include "plan/schedule.hpp"
#include "planner/brute_force.hpp"
#include "planner/decoder.hpp"
#include "planner/encoder.hpp"
#include "planner/tiny_setups.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;

namespace {

// The worst breach of a bound, of integrality or of a row by `x`, and what
// it breaches (checked here, column by column and row by row, not by
// MilpModel::max_violation).
struct Breach {
  double amount = 0;
  std::string where;
};
Breach worst_breach(const MilpModel& m, const std::vector<double>& x) {
  Breach worst;
  auto note = [&](double amount, const std::string& where) {
    if (amount > worst.amount) worst = {amount, where};
  };
  for (int j = 0; j < m.num_variables(); ++j) {
    const Variable& v = m.variable(j);
    note(v.lb - x[j], "lower bound of " + v.name);
    note(x[j] - v.ub, "upper bound of " + v.name);
    if (v.type != VarType::kContinuous)
      note(std::abs(x[j] - std::round(x[j])), "integrality of " + v.name);
  }
  for (const Row& r : m.rows()) {
    double activity = 0;
    for (size_t i = 0; i < r.index.size(); ++i)
      activity += r.coef[i] * x[r.index[i]];
    note(r.lo - activity, "row " + r.name + " (below)");
    note(activity - r.hi, "row " + r.name + " (above)");
  }
  return worst;
}

// Σ W(e) over the moves (edges between two states) of every robot.
double travel_of(const Scenario& sc, const Plan& plan) {
  double total = 0;
  for (const RobotPlan& rp : plan.robots)
    for (size_t k = 0; k + 1 < rp.timeline.size(); ++k) {
      const PlanStep& now = rp.timeline[k];
      const PlanStep& next = rp.timeline[k + 1];
      if (now.on_edge()) continue;
      const std::string to = next.on_edge() ? next.to : next.state;
      if (to == now.state) continue;
      const int e =
          sc.env.find_edge(sc.env.find_state(now.state), sc.env.find_state(to));
      total += sc.env.edge(e).weight;
    }
  return total;
}

// Whether every carry of `plan` can still reach a request in time: some
// instance (q, t) of a task requesting the resource, q in its region, with
// the carry's arrival + the travel time to q ≤ t. The model has no flow for
// a load that cannot (docs/formulation.md section 12: such a plan gives no
// assignment); on these tiny maps the carrier can go wherever the shortest
// path goes.
bool carries_reach_requests(const Scenario& sc, const Plan& plan) {
  const Environment& env = sc.env;
  std::map<int, std::set<int>> times;
  instance_times(sc.formula, 0, times);
  for (const RobotPlan& rp : plan.robots)
    for (const Carry& c : rp.carry) {
      const int v = env.find_state(c.to);
      const int arrival =
          c.t + env.edge(env.find_edge(env.find_state(c.from), v)).weight;
      const ShortestPathTree from_v = shortest_path_tree(env, {v});
      for (const auto& [name, amount] : c.amounts) {
        if (amount <= 0) continue;
        bool reaches = false;
        for (const Task* task : tasks(sc.formula)) {
          bool requests = false;
          for (const auto& [wanted, rs] : task->resources)
            requests = requests || (wanted == name && rs > 0);
          if (!requests) continue;
          for (int q : env.states_with_label(task->label))
            for (int t : times[task->id])
              reaches = reaches ||
                        (from_v.time[q] >= 0 && arrival + from_v.time[q] <= t);
        }
        if (!reaches) return false;
      }
    }
  return true;
}

// Every plan of the brute force's search on `sc` (each trajectory, whole
// load and claim of 0 or 1), executed against the truth (claims cut to what
// is paid), whose carries can all reach a request: its assignment exists,
// keeps every bound and row, and has the objective J_sat + w·α·J_exp −
// λ·travel of the monitor's replay. Returns the number of plans checked.
long long check_every_plan(const Scenario& sc, const EncoderOptions& eo) {
  const Eigen::VectorXd omega = uniform_omega(sc);
  const Encoding enc = encode(sc, sc.truth, omega, eo);
  long long checked = 0;
  double worst = 0, off = 0;
  BruteForceOptions search;
  search.max_plans = 20000;
  search.accept = [&](const Plan& plan) {
    const Execution ex = execute_plan(sc, plan);
    REQUIRE(ex.report.feasible);
    if (!carries_reach_requests(sc, ex.executed)) return false;
    const std::vector<double> x = assignment_from_plan(sc, enc, ex.executed);
    REQUIRE(x.size() == static_cast<size_t>(enc.model.num_variables()));
    const Breach b = worst_breach(enc.model, x);
    if (b.amount > 1e-6) {
      INFO("plan " << checked << ": " << b.where << " by " << b.amount);
      CHECK(b.amount <= 1e-6);
    }
    worst = std::max(worst, b.amount);
    const MonitorReport replay = monitor_plan(sc, ex.executed, sc.truth);
    REQUIRE(replay.feasible);
    const double expected = replay.satisfaction +
                            eo.exploration_weight * eo.alpha *
                                observed_uncertainty(sc, ex.executed, omega) -
                            eo.travel_penalty * travel_of(sc, ex.executed);
    const double got = enc.model.objective_value(x);
    if (std::abs(got - expected) > 1e-6) {
      INFO("plan " << checked << ": objective " << got << ", the plan's "
                   << expected);
      CHECK(got == Approx(expected).margin(1e-6));
    }
    off = std::max(off, std::abs(got - expected));
    ++checked;
    return false;  // nothing to score: the search only enumerates
  };
  const Best best = brute_force(sc, 0, omega, search);
  CHECK(best.complete);
  CHECK(worst <= 1e-6);
  CHECK(off <= 1e-6);
  return checked;
}

}  // namespace

TEST_CASE("mip start: every plan of a tiny instance is a feasible start",
          "[planner][mip_start]") {
  EncoderOptions eo;
  eo.alpha = 0;
  SECTION("one carrier, whole boxes, a claim paid in part") {
    // 1 box per trip of the 2 wanted, one trip by 3: a claim is paid 1/2
    // at most (the predicate false), or nothing.
    const Scenario sc =
        carry_setup(R"({"box": 1})", kBox, R"({"box": {"a": 2}})",
                    "F[2,3] T(0, depot, {(carry,1)}, {(box,2)})")
            .build();
    CHECK(check_every_plan(sc, eo) > 50);
  }
  SECTION("two robots, an until beside an or: max columns and their beta") {
    Setup s;
    s.robots =
        R"([{"class": "A", "start": "a"}, {"class": "A", "start": "c"}])";
    s.spec =
        "(T(0, left, {(x,1)}) U[1,2] T(0, right, {(x,2)})) || "
        "F[0,2] G[0,1] T(0, mid, {(x,1)})";
    const Scenario sc = s.build();
    CHECK(check_every_plan(sc, eo) > 50);
  }
  SECTION("exploration and a travel penalty in the objective") {
    // Two classes, sensor radii 1 and 0, and an edge of weight 2.
    Setup s;
    s.edges = R"([
      {"from": "a", "to": "a", "weight": 1}, {"from": "b", "to": "b", "weight": 1},
      {"from": "c", "to": "c", "weight": 1}, {"from": "a", "to": "b", "weight": 2},
      {"from": "b", "to": "a", "weight": 1}, {"from": "b", "to": "c", "weight": 1},
      {"from": "c", "to": "b", "weight": 1}])";
    s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0,
                     "sensor": {"radius": 1}},
                    {"name": "B", "capabilities": ["y"], "capacity": 0}])";
    s.robots =
        R"([{"class": "A", "start": "a"}, {"class": "B", "start": "c"}])";
    s.spec = "F[0,3] T(0, right, {(x,1)}) && F[2,3] T(0, left, {(y,1)})";
    const Scenario sc = s.build();
    eo.alpha = 0.5;
    eo.exploration_weight = 1;
    eo.travel_penalty = 0.01;
    CHECK(check_every_plan(sc, eo) > 50);
  }
  SECTION("two carriers of a class through a closed state (carrier slots)") {
    Setup s = carry_setup(R"({"box": 1})", kBox, R"({"box": {"a": 2}})",
                          "F[2,2] T(0, depot, {(carry,1)}, {(box,2)})");
    s.robots = R"([{"class": "C", "start": "a", "count": 2}])";
    s.exchange = R"({"states": ["a", "c"]})";
    const Scenario sc = s.build();
    REQUIRE_FALSE(sc.exchanges_at(sc.env.find_state("b")));
    CHECK(check_every_plan(sc, eo) > 40);
  }
}

TEST_CASE("mip start: the columns of a plan, by hand", "[planner][mip_start]") {
  // store a - b - depot c, one carrier; 1 fuel at a, the depot wants 2 at 2.
  // The plan carries the 1 fuel a → b → c and claims 1 at 2: the stock at c
  // at 2 is 1, so the claim is paid 1/2 (and the predicate s ≥ 2 is false:
  // the value bound is (1 + 0)/2, also 1/2).
  const Scenario sc = carry_setup("5", kFuelWater, R"({"fuel": {"a": 1}})",
                                  "F[2,2] T(0, depot, {(carry,1)}, {(fuel,2)})")
                          .build();
  EncoderOptions eo;
  eo.alpha = 0;
  const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  Plan plan;
  plan.horizon = sc.horizon;
  plan.robots = {robot_at({"a", "b", "c"})};
  plan.robots[0].carry = {Carry{0, "a", "b", {{"fuel", 1}}},
                          Carry{1, "b", "c", {{"fuel", 1}}}};
  plan.claims = {Claim{0, 2, 1}};
  const std::vector<double> x = assignment_from_plan(sc, enc, plan);
  REQUIRE_FALSE(x.empty());
  CHECK(worst_breach(enc.model, x).amount <= 1e-9);
  const int a = 0, b = 1, c = 2, fuel = sc.find_resource("fuel");
  // The robot flows: one robot on a → b at 0 and b → c at 1, none waiting.
  CHECK(x[enc.robot_flow(sc.env.find_edge(a, b), 0, 0)] == 1);
  CHECK(x[enc.robot_flow(sc.env.find_edge(b, c), 0, 1)] == 1);
  CHECK(x[enc.robot_flow(sc.env.find_edge(a, a), 0, 0)] == 0);
  // The stocks replayed: 0 left at a from 1 on, 1 at c at 2.
  CHECK(value_of(enc.stock(a, fuel, 1), x) == Approx(0));
  CHECK(value_of(enc.stock(c, fuel, 2), x) == Approx(1));
  // The claim column and J_sat.
  int claims = 0;
  enc.for_each_derivation<ClaimDerivation>([&](const ClaimDerivation& d) {
    ++claims;
    CHECK(d.t == 2);
    CHECK(x[d.var] == Approx(0.5));
  });
  CHECK(claims == 1);
  CHECK(value_of(enc.satisfaction, x) == Approx(0.5));
  CHECK(enc.model.objective_value(x) == Approx(0.5));
  // A claim of 1/4 is paid 1/4: J_sat 1/4.
  plan.claims = {Claim{0, 2, 0.25}};
  const std::vector<double> quarter = assignment_from_plan(sc, enc, plan);
  REQUIRE_FALSE(quarter.empty());
  CHECK(worst_breach(enc.model, quarter).amount <= 1e-9);
  CHECK(value_of(enc.satisfaction, quarter) == Approx(0.25));
}

TEST_CASE("mip start: plans the model cannot hold give no assignment",
          "[planner][mip_start]") {
  const Scenario sc = carry_setup("5", kFuelWater, R"({"fuel": {"a": 1}})",
                                  "F[2,2] T(0, depot, {(carry,1)}, {(fuel,2)})")
                          .build();
  EncoderOptions eo;
  eo.alpha = 0;
  const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  Plan plan;
  plan.horizon = sc.horizon;
  plan.robots = {robot_at({"a", "b", "c"})};
  REQUIRE_FALSE(assignment_from_plan(sc, enc, plan).empty());
  // A jump a → c (no such edge).
  Plan jump = plan;
  jump.robots[0] = robot_at({"a", "c", "c"});
  CHECK(assignment_from_plan(sc, enc, jump).empty());
  // A wait at b, which has no self-loop.
  Plan wait = plan;
  wait.robots[0] = robot_at({"a", "b", "b"});
  CHECK(assignment_from_plan(sc, enc, wait).empty());
  // A timeline one step short of K.
  Plan short_plan = plan;
  short_plan.robots[0] = robot_at({"a", "b"});
  CHECK(assignment_from_plan(sc, enc, short_plan).empty());
  // 2 fuel picked up where 1 lies.
  Plan greedy = plan;
  greedy.robots[0].carry = {Carry{0, "a", "b", {{"fuel", 2}}},
                            Carry{1, "b", "c", {{"fuel", 2}}}};
  CHECK(assignment_from_plan(sc, enc, greedy).empty());
  // A robot name the scenario does not have.
  Plan stranger = plan;
  stranger.robots[0].id = "Z.9";
  CHECK(assignment_from_plan(sc, enc, stranger).empty());
}

TEST_CASE("mip start: the decoded optimum is a start of the same objective",
          "[planner][mip_start]") {
  // Solve, decode, and turn the plan back into an assignment: it keeps every
  // row and has the optimum's objective (the round's start and its exact
  // solve compare plans by this objective).
  struct Case {
    const char* what;
    Setup setup;
    double alpha;
  };
  std::vector<Case> cases;
  cases.push_back({"the relay", relay_setup(), 0});
  {
    Setup s = carry_setup("1", kBox, R"({"box": {"a": 2}})",
                          "F[2,2] T(0, depot, {(carry,1)}, {(box,2)})");
    s.robots = R"([{"class": "C", "start": "a", "count": 2}])";
    s.exchange = R"({"states": ["a", "c"]})";
    cases.push_back({"two carriers through a closed state", s, 0});
  }
  {
    Setup s;
    s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0,
                     "sensor": {"radius": 1}}])";
    s.robots =
        R"([{"class": "A", "start": "a"}, {"class": "A", "start": "c"}])";
    s.spec = "F[0,3] T(0, right, {(x,1)}) && G[2,3] T(0, left, {(x,1)})";
    cases.push_back({"two robots of a class, exploration", s, 0.5});
  }
  auto cbc = make_cbc_solver();
  SolverOptions so;
  so.mip_gap = 0;
  so.presolve = Presolve::kOff;  // as the planner solves (docs/cbc.md)
  so.time_limit_s = 60;          // a safety net
  for (const Case& c : cases) {
    INFO(c.what);
    const Scenario sc = c.setup.build();
    EncoderOptions eo;
    eo.alpha = c.alpha;
    const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
    const SolveResult r = cbc->solve(enc.model, so);
    REQUIRE(r.status == SolveStatus::kOptimal);
    const Schedule plan = decode_schedule(sc, enc, r.values);
    const std::vector<double> x = assignment_from_schedule(sc, enc, plan);
    REQUIRE(x.size() == r.values.size());
    const Breach b = worst_breach(enc.model, x);
    INFO(b.where);
    CHECK(b.amount <= 1e-6);
    CHECK(enc.model.objective_value(x) == Approx(r.objective).margin(1e-6));
  }
}
