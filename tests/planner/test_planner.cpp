// The planner (encode, solve, decode, re-score) against an independent brute
// force on tiny instances, hand-computed values, solver statuses and the
// structure of the model.
#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "catlas/execution.hpp"
#include "catlas/formula.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "planner/bound.hpp"
#include "planner/brute_force.hpp"
#include "planner/candidates.hpp"
#include "planner/decoder.hpp"
#include "planner/encoder.hpp"
#include "planner/tiny_setups.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;

namespace {

// ---------------------------------------------------------------------------
// The planner.

PlannerOptions pure_satisfaction(bool heuristic) {
  return exact_planner(heuristic, 10);
}

// Plans `sc` on its truth and checks the result: the monitor finds the plan
// feasible and scores it like the MILP; both equal `expected`.
PlanningResult check_round(const Scenario& sc, double expected,
                           const PlannerOptions& options) {
  PlanningResult r;
  REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, uniform_omega(sc), options));
  REQUIRE(r.solve.status == SolveStatus::kOptimal);
  REQUIRE(r.plan.status == "optimal");
  MonitorReport check = monitor_plan(sc, r.plan, sc.truth);
  INFO(check.violations.size() << " violations");
  REQUIRE(check.feasible);
  REQUIRE(r.check.feasible);
  CHECK(check.satisfaction == Approx(r.satisfaction).margin(1e-9));
  CHECK(r.satisfaction == Approx(expected).margin(1e-6));
  CHECK(r.milp_satisfaction == Approx(expected).margin(1e-6));
  if (options.heuristic_start) CHECK(r.heuristic_satisfaction >= 0);
  return r;
}

// The planner's J_sat (with and without the heuristic MIP start) equals the
// brute force's, and the brute force's optimal plan is a valid assignment of
// the model with that objective. Returns the brute-force optimum.
double check_against_brute_force(const Scenario& sc, bool claim_grid = false) {
  BruteForceOptions search;
  search.claim_grid = claim_grid;
  Best best = brute_force(sc, 0, Eigen::VectorXd(), search);
  INFO("brute force scored " << best.plans << " plans");
  REQUIRE(best.plans < 100000);
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    check_round(sc, best.satisfaction, pure_satisfaction(heuristic));
  }
  // The resource bound is valid: no plan beats it.
  auto cbc = make_cbc_solver();
  if (auto bound = satisfaction_bound(sc, sc.truth, *cbc))
    CHECK(*bound >= best.satisfaction - 1e-6);
  EncoderOptions eo;
  eo.alpha = 0;
  Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  REQUIRE_NOTHROW(enc.model.validate_names());
  std::vector<double> v = assignment_from_plan(sc, enc, best.plan);
  REQUIRE(v.size() == static_cast<size_t>(enc.model.num_variables()));
  CHECK(enc.model.max_violation(v) <= 1e-6);
  CHECK(enc.model.objective_value(v) == Approx(best.satisfaction).margin(1e-6));
  return best.satisfaction;
}

}  // namespace

// ---------------------------------------------------------------------------
// Operators, on a line a - b - c, against the brute force and by hand.

TEST_CASE("planner F over a task with duration reaches the best window",
          "[planner]") {
  Setup s;
  // K = 3; the robot reaches c at 2 at the earliest: the instance at 1 holds
  // at 2 and 3 of {1, 2, 3}.
  s.spec = "F[0,1] T(2, right, {(x,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(2.0 / 3));
}

TEST_CASE("planner G with one sample that cannot hold gives two thirds",
          "[planner]") {
  Setup s;
  s.robots = R"([{"class": "A", "start": "b"}])";
  s.spec = "G[0,2] T(0, right, {(x,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(2.0 / 3));
}

TEST_CASE("planner conjunction of three operands is their mean", "[planner]") {
  Setup s;
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0},
                  {"name": "B", "capabilities": ["y"], "capacity": 0}])";
  s.robots = R"([{"class": "A", "start": "b"}, {"class": "B", "start": "b"}])";
  // A goes left (1, and G mid keeps 1/2) and B goes right (1): 5/6.
  s.spec =
      "F[0,1] T(0, left, {(x,1)}) && F[0,1] T(0, right, {(y,1)}) && G[0,1] "
      "T(0, mid, {(x,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(5.0 / 6));
}

TEST_CASE("planner disjunction takes the best partial operand", "[planner]") {
  Setup s;
  s.robots = R"([{"class": "A", "start": "b", "count": 2}])";
  // Left: both robots at a at 1 and 2 of {0, 1, 2} = 2/3; right: 1/2.
  s.spec = "T(2, left, {(x,2)}) || G[0,1] T(0, right, {(x,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(2.0 / 3));
}

TEST_CASE("planner until waits on the left operand", "[planner]") {
  Setup s;
  // a, b, b, c: max at t' = 3 of (1 + mean(0, 1, 1)) / 2 = 5/6.
  s.spec = "T(0, mid, {(x,1)}) U[1,3] T(0, right, {(x,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(5.0 / 6));
}

TEST_CASE("planner true in a conjunction counts as one", "[planner]") {
  Setup s;
  s.robots = R"([{"class": "A", "start": "b"}])";
  s.spec = "true && G[0,2] T(0, right, {(x,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(5.0 / 6));
}

TEST_CASE("planner three robots of two classes share one task", "[planner]") {
  Setup s;
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0},
                  {"name": "B", "capabilities": ["x", "y"], "capacity": 0}])";
  s.robots = R"([{"class": "A", "start": "a", "count": 2},
                 {"class": "B", "start": "c"}])";
  // B at b for the task makes it hold at 1 (value 1) but leaves the G at
  // 1/3: 2/3. Better: B stays at c (G = 1) and the two A robots make the
  // x half of the task hold at 1 and 2: (1/2 + 1)/2 = 3/4.
  s.spec = "F[0,1] T(1, mid, {(x,2),(y,1)}) && G[0,2] T(0, right, {(y,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(0.75));
}

TEST_CASE("planner edges of weight two delay the task", "[planner]") {
  Setup s;
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": 2}, {"from": "b", "to": "c", "weight": 2},
    {"from": "a", "to": "c", "weight": 3}, {"from": "c", "to": "a", "weight": 1}])";
  // b cannot be waited at; c is reached at 3 at the earliest (a>c, or
  // a>b>c at 4), so T(1, right) at 2 holds at 3 only: 1/2.
  s.spec = "F[0,2] T(1, right, {(x,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(0.5));
}

// ---------------------------------------------------------------------------
// Resources.

TEST_CASE("planner a robot carries an indivisible resource to the region",
          "[planner]") {
  Setup s = carry_setup(R"({"box": 2})", kBox, R"({"box": {"a": 2}})",
                        "F[2,3] T(0, depot, {(carry,1)}, {(box,2)})");
  CHECK(check_against_brute_force(s.build()) == Approx(1.0));
}

TEST_CASE("planner infeasible by capacity pays what one trip brings",
          "[planner]") {
  // One box per trip: at 2 the depot holds 1 of 2; the instance's value is
  // (1 + 0)/2 and the stock pays half: 1/2.
  Setup s = carry_setup(R"({"box": 1})", kBox, R"({"box": {"a": 2}})",
                        "F[2,3] T(0, depot, {(carry,1)}, {(box,2)})");
  CHECK(check_against_brute_force(s.build()) == Approx(0.5));
}

TEST_CASE("planner nothing to pay with gives no credit", "[planner]") {
  // Without stock the capability part (1/2) is not paid: the claim is 0.
  Setup s = carry_setup(R"({"box": 2})", kBox, "{}",
                        "F[2,3] T(0, depot, {(carry,1)}, {(box,2)})");
  CHECK(check_against_brute_force(s.build()) == Approx(0.0));
}

TEST_CASE("planner uniform capacity shared by two divisible resources",
          "[planner]") {
  const char* truth = R"({"fuel": {"a": 2}, "water": {"a": 2}})";
  const char* spec = "F[2,3] T(0, depot, {}, {(fuel,2),(water,1)})";
  SECTION("capacity 3 carries both") {
    Setup s = carry_setup("3", kFuelWater, truth, spec);
    CHECK(check_against_brute_force(s.build()) == Approx(1.0));
  }
  SECTION("capacity 2: one fuel and one water are paid half") {
    // fuel 1 + water 1: value (1 + 0 + 1)/3, the stock pays 1/2.
    Setup s = carry_setup("2", kFuelWater, truth, spec);
    CHECK(check_against_brute_force(s.build()) == Approx(0.5));
  }
}

TEST_CASE("planner per-resource capacity", "[planner]") {
  const char* truth = R"({"fuel": {"a": 2}, "water": {"a": 2}})";
  const char* spec = "F[2,3] T(0, depot, {}, {(fuel,2),(water,1)})";
  SECTION("enough of each") {
    Setup s =
        carry_setup(R"({"fuel": 2, "water": 1})", kFuelWater, truth, spec);
    CHECK(check_against_brute_force(s.build()) == Approx(1.0));
  }
  SECTION("a resource the class cannot carry") {
    // Fuel arrives, water cannot: value 2/3, nothing of water to pay.
    Setup s = carry_setup(R"({"fuel": 2})", kFuelWater, truth, spec);
    CHECK(check_against_brute_force(s.build()) == Approx(0.0));
  }
}

TEST_CASE("planner resource on the spot and a second robot for the task",
          "[planner]") {
  Setup s;
  s.edges = kPassEdges;
  s.resources = kBox;
  s.classes = R"([{"name": "C", "capabilities": ["carry"], "capacity": 1},
                  {"name": "S", "capabilities": ["look"], "capacity": 0}])";
  s.robots = R"([{"class": "C", "start": "a"}, {"class": "S", "start": "a"}])";
  // One box lies at the goal already, one must be brought (capacity 1);
  // the scout must watch for two steps.
  s.truth = R"({"box": {"c": 1, "a": 1}})";
  s.spec = "F[1,2] T(1, right, {(look,1)}, {(box,2)})";
  CHECK(check_against_brute_force(s.build()) == Approx(1.0));
}

TEST_CASE("planner weights above one on the way of a carry", "[planner]") {
  Setup s = carry_setup(R"({"box": 2})", kBox, R"({"box": {"a": 2}})",
                        "F[2,4] T(0, depot, {(carry,1)}, {(box,2)})");
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "b", "to": "b", "weight": 1},
    {"from": "c", "to": "c", "weight": 1}, {"from": "a", "to": "b", "weight": 2},
    {"from": "b", "to": "a", "weight": 2}, {"from": "b", "to": "c", "weight": 1},
    {"from": "c", "to": "b", "weight": 1}])";
  CHECK(check_against_brute_force(s.build()) == Approx(1.0));
}

TEST_CASE("planner uniform capacity 2.5 takes two boxes and half a fuel",
          "[planner]") {
  // docs/formulation.md section 4: Σ_h r ≤ κ·x. Whole boxes only need
  // Σ_{indivisible} r ≤ floor(κ)·x; flooring κ for every resource as soon as
  // one is indivisible (effective_capacity) loses this plan.
  const char* resources = R"([{"name": "box", "divisible": false},
                              {"name": "fuel", "divisible": true}])";
  Setup s =
      carry_setup("2.5", resources, R"({"box": {"a": 2}, "fuel": {"a": 0.5}})",
                  "F[2,3] T(0, depot, {}, {(box,2),(fuel,0.5)})");
  s.edges = kLineEdges;
  const Scenario sc = s.build();
  Plan hand;
  hand.horizon = sc.horizon;
  RobotPlan rp = robot_at({"a", "b", "c", "c"});
  rp.carry = {Carry{0, "a", "b", {{"box", 2}, {"fuel", 0.5}}},
              Carry{1, "b", "c", {{"box", 2}, {"fuel", 0.5}}}};
  hand.robots = {rp};
  hand.claims = {Claim{0, 2, 1}};
  MonitorReport m = monitor_plan(sc, hand, sc.truth);
  REQUIRE(m.feasible);
  REQUIRE(m.satisfaction == Approx(1));
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    PlanningResult r;
    REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, uniform_omega(sc),
                                   pure_satisfaction(heuristic)));
    CHECK(r.satisfaction == Approx(1).margin(1e-6));
  }
}

TEST_CASE("planner two robots of capacity 1.5 split whole and divisible units",
          "[planner]") {
  // Σ = 3 = 2·1.5 and 2 whole units ≤ 2·⌊1.5⌋: each robot takes one whole
  // unit and half the fuel.
  const char* resources = R"([{"name": "box", "divisible": false},
                              {"name": "crate", "divisible": false},
                              {"name": "fuel", "divisible": true}])";
  Setup s = carry_setup("1.5", resources,
                        R"({"box": {"a": 1}, "crate": {"a": 1},
                            "fuel": {"a": 1}})",
                        "F[2,3] T(0, depot, {}, {(box,1),(crate,1),(fuel,1)})");
  s.robots = R"([{"class": "C", "start": "a", "count": 2}])";
  const Scenario sc = s.build();
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    PlanningResult r = check_round(sc, 1.0, pure_satisfaction(heuristic));
    for (const RobotPlan& rp : r.plan.robots)
      for (const Carry& c : rp.carry) {
        double sum = 0;
        for (const auto& [name, amount] : c.amounts) sum += amount;
        CHECK(sum <= 1.5 + 1e-9);
      }
  }
}

TEST_CASE("planner two robots of one class split a load", "[planner]") {
  // Each carrier holds one box; both boxes must reach c by 2.
  Setup s = carry_setup("1", kBox, R"({"box": {"a": 2}})",
                        "F[2,2] T(0, depot, {}, {(box,2)})");
  s.robots = R"([{"class": "C", "start": "a", "count": 2}])";
  CHECK(check_against_brute_force(s.build()) == Approx(1.0));
}

TEST_CASE("planner uniform and per-resource carriers on one edge",
          "[planner]") {
  Setup s = carry_setup("1", kBox, R"({"box": {"a": 2}})",
                        "F[2,2] T(0, depot, {}, {(box,2)})");
  s.classes = R"([{"name": "U", "capabilities": ["u"], "capacity": 1},
                  {"name": "P", "capabilities": ["p"],
                   "capacity": {"box": 1}}])";
  s.robots = R"([{"class": "U", "start": "a"}, {"class": "P", "start": "a"}])";
  CHECK(check_against_brute_force(s.build()) == Approx(1.0));
}

TEST_CASE("planner two tasks share the stock of one state", "[planner]") {
  // One box at c: the first task (in id order) is paid, the second finds
  // the stock empty; with two boxes both are paid.
  Setup s;
  s.resources = kBox;
  s.spec =
      "F[0,1] T(0, right, {}, {(box,1)}) && F[0,1] T(0, right, {}, "
      "{(box,1)})";
  s.truth = R"({"box": {"c": 1}})";
  CHECK(check_against_brute_force(s.build()) == Approx(0.5));
  s.truth = R"({"box": {"c": 2}})";
  CHECK(check_against_brute_force(s.build()) == Approx(1.0));
}

TEST_CASE("planner a region of two states needs robots and stock at both",
          "[planner]") {
  // goal = {a, c}. Two robots at b: one goes to a, the other carries the box
  // from b to c; a already holds one.
  Setup s;
  s.states = R"([{"id": "a", "labels": ["goal"]}, {"id": "b"},
                 {"id": "c", "labels": ["goal"]}])";
  s.resources = kBox;
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 1}])";
  s.robots = R"([{"class": "A", "start": "b", "count": 2}])";
  s.truth = R"({"box": {"a": 1, "b": 1}})";
  s.spec = "F[1,2] T(0, goal, {(x,1)}, {(box,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(1.0));
}

TEST_CASE("planner two instances compete for one stock", "[planner]") {
  // 3 boxes at the depot, each instance of the G needs 2: the first is paid
  // in full, the second half (or the other way round): 3/4.
  Setup s;
  s.resources = kBox;
  s.truth = R"({"box": {"c": 3}})";
  s.spec = "G[0,1] T(0, right, {}, {(box,2)})";
  CHECK(check_against_brute_force(s.build()) == Approx(0.75));
}

// ---------------------------------------------------------------------------
// Exploration.

TEST_CASE(
    "planner exploration trades against satisfaction like the brute "
    "force",
    "[planner]") {
  // s0 - s1 - s2 - s3 - s4; A (x, radius 0) at s2, B (y, radius 1) at s0.
  // The task wants A at s0 by 2; the uncertainty lies to the right.
  Setup s;
  s.states = R"([{"id": "s0", "labels": ["home"]}, {"id": "s1"}, {"id": "s2"},
                 {"id": "s3"}, {"id": "s4"}])";
  s.edges = "[";
  for (int i = 0; i < 5; ++i) {
    auto e = [](int u, int v) {
      return R"({"from": "s)" + std::to_string(u) + R"(", "to": "s)" +
             std::to_string(v) + R"(", "weight": 1})";
    };
    s.edges += (i ? ", " : "") + e(i, i);
    if (i + 1 < 5) s.edges += ", " + e(i, i + 1) + ", " + e(i + 1, i);
  }
  s.edges += "]";
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0},
                  {"name": "B", "capabilities": ["y"], "capacity": 0,
                   "sensor": {"radius": 1}}])";
  s.robots =
      R"([{"class": "A", "start": "s2"}, {"class": "B", "start": "s0"}])";
  s.spec = "F[0,2] T(0, home, {(x,1)})";
  const Scenario sc = s.build();
  Eigen::VectorXd omega(5);
  omega << 0.05, 0.05, 0.1, 0.4, 0.4;

  // Going home: J_sat 1, s0..s2 seen (0.2); going right: J_sat 0, s0..s3
  // seen (0.6). Weight 1 prefers home (1.2), weight 3 the right (1.8).
  auto [weight, sat, exp] = GENERATE(
      table<double, double, double>({{1.0, 1.0, 0.2}, {3.0, 0.0, 0.6}}));
  INFO("exploration weight " << weight);
  Best best = brute_force(sc, weight, omega);
  REQUIRE(best.value == Approx(sat + weight * exp));
  CHECK(exploration_value(sc, *resolve(sc, best.plan), omega) ==
        Approx(observed_uncertainty(sc, best.plan, omega)));
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    PlannerOptions o = pure_satisfaction(heuristic);
    o.encoder.alpha = 1;
    o.encoder.exploration_weight = weight;
    PlanningResult r;
    REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, omega, o));
    REQUIRE(r.solve.status == SolveStatus::kOptimal);
    REQUIRE(monitor_plan(sc, r.plan, sc.truth).feasible);
    CHECK(r.satisfaction == Approx(sat).margin(1e-6));
    CHECK(r.exploration == Approx(exp).margin(1e-6));
    CHECK(r.exploration ==
          Approx(observed_uncertainty(sc, r.plan, omega)).margin(1e-9));
    CHECK(r.satisfaction + weight * r.exploration ==
          Approx(best.value).margin(1e-6));
    CHECK(r.solve.objective == Approx(best.value).margin(1e-6));
    if (heuristic) CHECK(r.heuristic_satisfaction >= 0);
  }
  EncoderOptions eo;
  eo.exploration_weight = weight;
  Encoding enc = encode(sc, sc.truth, omega, eo);
  REQUIRE_NOTHROW(enc.model.validate_names());
  std::vector<double> v = assignment_from_plan(sc, enc, best.plan);
  REQUIRE(v.size() == static_cast<size_t>(enc.model.num_variables()));
  CHECK(enc.model.max_violation(v) <= 1e-6);
  CHECK(enc.model.objective_value(v) == Approx(best.value).margin(1e-6));
}

// ---------------------------------------------------------------------------
// Solver statuses.

namespace {

// A solver that answers what the test scripts, and counts its calls.
class ScriptedSolver : public MilpSolver {
 public:
  using Script =
      std::function<SolveResult(const MilpModel&, const SolverOptions&)>;
  explicit ScriptedSolver(Script script) : script_(std::move(script)) {}
  std::string name() const override { return "scripted"; }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    ++calls;
    return script_(model, options);
  }
  int calls = 0;

 private:
  Script script_;
};

// Same columns (names, types, bounds) and rows.
bool same_model(const MilpModel& a, const MilpModel& b) {
  if (a.num_variables() != b.num_variables() || a.num_rows() != b.num_rows())
    return false;
  for (int j = 0; j < a.num_variables(); ++j) {
    const Variable &u = a.variable(j), &v = b.variable(j);
    if (u.name != v.name || u.type != v.type || u.lb != v.lb || u.ub != v.ub)
      return false;
  }
  return true;
}

// The robot at a waits; the task wants it at c.
Scenario waiting_is_not_optimal() {
  Setup s;
  s.spec = "F[0,3] T(0, right, {(x,1)})";
  return s.build();
}

}  // namespace

TEST_CASE("planner with an infeasible model reports it without a plan",
          "[planner]") {
  // a > b only: the robot cannot wait and is stuck at b from 1, before K.
  Setup s;
  s.states = R"([{"id": "a"}, {"id": "b", "labels": ["right"]}])";
  s.edges = R"([{"from": "a", "to": "b", "weight": 1}])";
  s.spec = "F[0,2] T(0, right, {(x,1)})";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 2);
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    PlanningResult r;
    REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, uniform_omega(sc),
                                   pure_satisfaction(heuristic)));
    CHECK(r.solve.status == SolveStatus::kInfeasible);
    CHECK(r.plan.status == "infeasible");
    CHECK(r.plan.robots.empty());
    CHECK(r.satisfaction == 0);
  }
}

TEST_CASE("planner with the empty model of true", "[planner]") {
  Setup s;
  s.robots = R"([{"class": "A", "start": "b", "count": 2}])";
  s.spec = "true";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 0);
  Encoding enc = encode(sc, sc.truth, uniform_omega(sc), EncoderOptions{});
  CHECK(enc.model.num_variables() == 0);
  CHECK(enc.model.num_rows() == 0);
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    PlannerOptions o = pure_satisfaction(heuristic);
    o.encoder.alpha = 1;
    PlanningResult r;
    REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, uniform_omega(sc), o));
    REQUIRE(r.solve.status == SolveStatus::kOptimal);
    CHECK(r.satisfaction == 1);
    CHECK(r.milp_satisfaction == 1);
    CHECK(r.exploration == 0);
    CHECK(r.solve.objective == Approx(1));
    REQUIRE(r.plan.robots.size() == 2);
    for (const RobotPlan& rp : r.plan.robots)
      CHECK(rp.timeline == std::vector<PlanStep>{PlanStep::at("b")});
    CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
  }
}

TEST_CASE("planner at the time limit without an incumbent", "[planner]") {
  const Scenario sc = waiting_is_not_optimal();
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    ScriptedSolver solver([](const MilpModel&, const SolverOptions&) {
      SolveResult r;
      r.status = SolveStatus::kNoSolutionAtLimit;
      r.best_bound = std::numeric_limits<double>::infinity();  // unknown
      return r;
    });
    PlanningResult r;
    REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, uniform_omega(sc),
                                   pure_satisfaction(heuristic), solver));
    CHECK(solver.calls >= 1);
    CHECK(r.satisfaction == 0);
    if (heuristic) {
      // The start (here the waiting plan: the heuristic's models found
      // nothing) stays beside the solver and is the round's plan, unproven.
      CHECK(r.solve.status == SolveStatus::kFeasible);
      CHECK(r.plan.status == "feasible");
      CHECK(r.solve.best_bound == Approx(r.satisfaction_bound));
      REQUIRE(r.plan.robots.size() == 1);
      CHECK(r.plan.robots[0].timeline ==
            std::vector<PlanStep>(4, PlanStep::at("a")));
    } else {
      CHECK(r.solve.status == SolveStatus::kNoSolutionAtLimit);
      CHECK(r.plan.status == "no_solution");
      CHECK(r.plan.robots.empty());
    }
  }
}

TEST_CASE("planner at the time limit with an incumbent", "[planner]") {
  const Scenario sc = waiting_is_not_optimal();
  // The incumbent: the robot waits at a (J_sat 0), or the MIP start.
  Encoding enc =
      encode(sc, sc.truth, uniform_omega(sc), pure_satisfaction(false).encoder);
  const std::vector<double> waiting =
      assignment_from_schedule(sc, enc, waiting_plan(sc));
  REQUIRE(enc.model.max_violation(waiting) <= 1e-6);
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    bool full_model_solved = false;
    std::vector<double> start;
    ScriptedSolver solver([&](const MilpModel& model,
                              const SolverOptions& options) {
      SolveResult r;
      r.status = SolveStatus::kNoSolutionAtLimit;
      // The heuristic's own models (restricted, relaxed) find nothing.
      if (!same_model(model, enc.model)) return r;
      full_model_solved = true;
      start = options.mip_start;
      r.status = SolveStatus::kFeasible;
      r.values = start.empty() ? waiting : start;
      REQUIRE(r.values.size() == static_cast<size_t>(model.num_variables()));
      r.objective = model.objective_value(r.values);
      return r;
    });
    PlanningResult r;
    REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, uniform_omega(sc),
                                   pure_satisfaction(heuristic), solver));
    REQUIRE(full_model_solved);
    if (!heuristic) CHECK(solver.calls == 1);
    CHECK(r.solve.status == SolveStatus::kFeasible);
    CHECK(r.plan.status == "feasible");
    REQUIRE(r.check.feasible);
    CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
    // The start is never handed to the solver (it stays beside it).
    CHECK(start.empty());
    // The heuristic's models gave nothing: the start is the waiting plan.
    if (heuristic) CHECK(r.heuristic_satisfaction == 0);
    CHECK(r.satisfaction == 0);
    CHECK(r.milp_satisfaction == 0);
    REQUIRE(r.plan.robots.size() == 1);
    CHECK(r.plan.robots[0].timeline ==
          std::vector<PlanStep>(4, PlanStep::at("a")));
  }
}

// ---------------------------------------------------------------------------
// The structure of the model.

TEST_CASE("encoder creates x exactly on the moves of complete trajectories",
          "[encoder]") {
  // p <-> q, q > r (weight 2), r > q, r > s, s waits; nothing else waits.
  // A starts at p, B at s. Parity and the weight-2 edge leave many (state,
  // time) pairs unreachable, and a robot stuck at the wrong time is dead.
  Setup s;
  s.states = R"([{"id": "p"}, {"id": "q"}, {"id": "r"},
                 {"id": "s", "labels": ["goal"]}, {"id": "t"}])";
  s.edges = R"([{"from": "p", "to": "q", "weight": 1},
                {"from": "q", "to": "p", "weight": 1},
                {"from": "q", "to": "r", "weight": 2},
                {"from": "r", "to": "q", "weight": 1},
                {"from": "r", "to": "s", "weight": 1},
                {"from": "s", "to": "s", "weight": 1},
                {"from": "p", "to": "t", "weight": 1}])";
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0},
                  {"name": "B", "capabilities": ["x"], "capacity": 0}])";
  s.robots = R"([{"class": "A", "start": "p"}, {"class": "B", "start": "s"}])";
  s.spec = "F[0,5] T(0, goal, {(x,2)})";
  const Scenario sc = s.build();
  const int K = sc.horizon;
  Encoding enc = encode(sc, sc.truth, uniform_omega(sc), EncoderOptions{});
  REQUIRE_NOTHROW(enc.model.validate_names());
  for (int g = 0; g < sc.num_classes(); ++g) {
    std::set<std::pair<int, int>> used;  // (edge, k) on complete trajectories
    for (const Robot& robot : sc.robots) {
      if (robot.cls != g) continue;
      for (const Trajectory& tr : trajectories(sc, robot.start)) {
        for (int k = 0; k < K; ++k) {
          if (tr.at[k] < 0) continue;
          int next = k + 1;
          while (tr.at[next] < 0) ++next;
          used.emplace(sc.env.find_edge(tr.at[k], tr.at[next]), k);
        }
      }
    }
    std::set<std::pair<int, int>> columns;
    for (int e = 0; e < sc.env.num_edges(); ++e)
      for (int k = 0; k <= K; ++k)
        if (enc.robot_flow(e, g, k) != kNoColumn) columns.emplace(e, k);
    INFO("class " << sc.classes[g].name);
    CHECK(columns == used);
  }
  // In particular the dead end t can only be entered at K, and no A robot
  // is at p at an odd time.
  const int pt = sc.env.find_edge(0, 4), pq = sc.env.find_edge(0, 1);
  REQUIRE(K == 5);
  for (int k = 0; k <= K; ++k) {
    CHECK((enc.robot_flow(pt, 0, k) != kNoColumn) == (k == K - 1));
    if (k % 2) CHECK(enc.robot_flow(pq, 0, k) == kNoColumn);
  }
}

TEST_CASE("encoder model names are unique on the case study", "[encoder]") {
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  Encoding enc = encode(sc, sc.truth, uniform_omega(sc), EncoderOptions{});
  CHECK(enc.model.num_variables() > 0);
  REQUIRE_NOTHROW(enc.model.validate_names());
}

// ---------------------------------------------------------------------------
// The paper's case study.

TEST_CASE("planner oracle round of the case study reaches satisfaction one",
          "[planner][slow]") {
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  PlannerOptions o = pure_satisfaction(true);
  o.solver.time_limit_s = 60;
  o.solver.mip_gap = 1e-3;
  PlanningResult r;
  REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, uniform_omega(sc), o));
  REQUIRE(has_solution(r.solve.status));
  CHECK(r.satisfaction == Approx(1).margin(1e-6));
  CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
  // The plan trusted the truth: executing it loses nothing.
  CHECK(execute_plan(sc, r.plan).report.satisfaction == Approx(1).margin(1e-6));
}

TEST_CASE("planner first round of the case study on an empty belief explores",
          "[planner][slow]") {
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  PlannerOptions o = pure_satisfaction(true);
  o.encoder.alpha = 1;
  o.solver.time_limit_s = 20;
  o.solver.mip_gap = 1e-3;
  const Eigen::MatrixXd zero =
      Eigen::MatrixXd::Zero(sc.num_resources(), sc.env.num_states());
  PlanningResult r;
  REQUIRE_NOTHROW(r = plan_round(sc, zero, uniform_omega(sc), o));
  REQUIRE(has_solution(r.solve.status));
  CHECK(r.satisfaction == 0);
  CHECK(r.milp_satisfaction == 0);
  CHECK(r.exploration > 0);
  CHECK(r.exploration ==
        Approx(observed_uncertainty(sc, r.plan, uniform_omega(sc))));
  CHECK(monitor_plan(sc, r.plan, zero).feasible);
}

// ---------------------------------------------------------------------------
// Fixed robot flows and relays, by hand.

namespace {

// enc's model with the robot flows of the first delivery-routes plan for
// `starts` fixed: by hand (only x) and by fix_robot_flows (closed).
struct FixedFlows {
  std::vector<double> values;
  MilpModel only_x, closed;
};
FixedFlows fixed_flows(const Scenario& sc, const Encoding& enc,
                       const std::map<int, int>& starts) {
  auto plans = route_plans(sc, sc.truth, starts);
  REQUIRE_FALSE(plans.empty());
  FixedFlows out{assignment_from_plan(sc, enc, plans[0]), enc.model, enc.model};
  REQUIRE_FALSE(out.values.empty());
  enc.for_each_robot_flow(
      [&](int v) { out.only_x.set_bounds(v, out.values[v], out.values[v]); });
  fix_robot_flows(sc, enc, out.values, out.closed);
  return out;
}

}  // namespace

TEST_CASE("encoder fix_robot_flows closes the flows no robot carries",
          "[encoder]") {
  const Scenario sc = relay_setup().build();
  EncoderOptions eo;
  eo.alpha = 0;
  Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  const auto [values, only_x, closed] = fixed_flows(sc, enc, {{0, 3}, {1, 4}});
  int zeroed = 0;
  for (const ResourceFlow& f : enc.resource_flows()) {
    const Variable& v = closed.variable(f.var);
    if (v.ub == 0) {
      ++zeroed;
      // No robot on that edge at that time.
      for (int g = 0; g < sc.num_classes(); ++g) {
        const int x = enc.robot_flow(f.edge, g, f.k);
        CHECK((x == kNoColumn || values[x] < 0.5));
      }
    }
  }
  CHECK(zeroed > 0);
  CHECK(zeroed < static_cast<int>(enc.resource_flows().size()));
  // The same optimum either way.
  auto cbc = make_cbc_solver();
  SolverOptions so;
  so.mip_gap = 0;
  SolveResult a = cbc->solve(only_x, so), b = cbc->solve(closed, so);
  REQUIRE(a.status == SolveStatus::kOptimal);
  REQUIRE(b.status == SolveStatus::kOptimal);
  CHECK(a.objective == Approx(b.objective).margin(1e-9));
  CHECK(b.objective == Approx(0.875).margin(1e-6));
}

TEST_CASE("encoder fix_robot_flows fixes the stocks nothing can move",
          "[encoder]") {
  // The case study's oracle with every task at 30, on the routes' flows:
  // cells no robot visits keep their stock; the optimum is unchanged.
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  EncoderOptions eo;
  eo.alpha = 0;
  eo.allowed_starts = {{0, {30}}, {1, {30}}, {2, {30}}};
  Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  const auto [values, only_x, closed] =
      fixed_flows(sc, enc, {{0, 30}, {1, 30}, {2, 30}});
  int fixed = 0, open = 0;
  for (int q = 0; q < sc.env.num_states(); ++q)
    for (int h = 0; h < sc.num_resources(); ++h)
      for (int k = 1; k <= sc.horizon; ++k) {
        const Value s = enc.stock(q, h, k);
        if (s.is_constant()) continue;
        const Variable& col = closed.variable(s.var);
        if (col.lb == col.ub) {
          ++fixed;
          CHECK(col.lb == Approx(sc.truth(h, q)));
        } else {
          ++open;
        }
      }
  CHECK(fixed > 0);
  CHECK(open > 0);
  auto cbc = make_cbc_solver();
  SolverOptions so;
  so.threads = 1;
  SolveResult a = cbc->solve(only_x, so), b = cbc->solve(closed, so);
  REQUIRE(has_solution(a.status));
  REQUIRE(has_solution(b.status));
  CHECK(a.objective == Approx(b.objective).margin(1e-6));
}

TEST_CASE("planner a short task claims part of a stock a relay takes on",
          "[planner]") {
  const Scenario sc = relay_setup().build();
  auto cbc = make_cbc_solver();
  REQUIRE(satisfaction_bound(sc, sc.truth, *cbc).value_or(0) ==
          Approx(0.875).margin(1e-6));
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    PlanningResult r = check_round(sc, 0.875, pure_satisfaction(heuristic));
    // The claims: first 3/4 (at b, while 7 lie there), later 1 (at c).
    std::vector<std::pair<int, double>> claims;
    for (const Claim& c : r.plan.claims)
      if (c.credit > 1e-9) claims.emplace_back(c.t, c.credit);
    std::sort(claims.begin(), claims.end());
    REQUIRE(claims.size() == 2);
    CHECK(claims[0].first < claims[1].first);
    CHECK(claims[0].second == Approx(0.75));
    CHECK(claims[1].second == Approx(1));
    if (heuristic) CHECK(r.heuristic_satisfaction == Approx(0.875));
  }
}

TEST_CASE("planner case-study round short of h2 is proven optimal by a relay",
          "[planner]") {
  // Round 2 of the case study's loop (seed 1), replayed: the belief has
  // 38.46 h2 where the tasks want 40. With every task at its latest start
  // the best is 0.889 (one task without its h2 predicate); yellow claimed
  // at 20 while a robot bound for red or green lends it its load reaches the
  // resource bound 0.9656, so the start is optimal without a search.
  // (600 s: a safety net; the round stops at the start's proof.)
  const PlanningResult r = replay_round("relay-round", "", 0.64, 600);
  REQUIRE(r.solve.status == SolveStatus::kOptimal);
  CHECK(r.plan.statistics.at("proven_by_start").get<bool>());
  CHECK(r.satisfaction_bound < 0.966);
  CHECK(r.satisfaction >= r.satisfaction_bound - 1e-3);
  CHECK(r.satisfaction == Approx(r.milp_satisfaction).margin(1e-6));
  bool staggered = false;
  for (const Claim& c : r.plan.claims) staggered = staggered || c.t < 30;
  CHECK(staggered);
}

TEST_CASE("planner margin spreads spare stock evenly over the claims",
          "[planner]") {
  // A star: the store a with the regions b (mid) and c (right) one step
  // away each, K = 2: a robot serves one region. Two carriers at a, 10 fuel
  // there; b and c want 4 each. The 2 spare units go half to each region
  // (5 and 5: a relative surplus of 1/4 for both), not both to the first
  // robot that can take them.
  Setup s = relay_setup();
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "b", "to": "b", "weight": 1},
    {"from": "c", "to": "c", "weight": 1}, {"from": "a", "to": "b", "weight": 1},
    {"from": "b", "to": "a", "weight": 1}, {"from": "a", "to": "c", "weight": 1},
    {"from": "c", "to": "a", "weight": 1}])";
  s.truth = R"({"fuel": {"a": 10}})";
  s.spec =
      "F[0,2] T(0, mid, {(x,1)}, {(fuel,4)}) && "
      "F[0,2] T(0, right, {(x,1)}, {(fuel,4)})";
  const Scenario sc = s.build();
  for (bool heuristic : {false, true}) {
    INFO("heuristic_start = " << heuristic);
    PlanningResult r = check_round(sc, 1.0, pure_satisfaction(heuristic));
    // The stock at each region state when its claim is paid.
    MonitorReport replay = monitor_plan(sc, r.plan, sc.truth);
    std::map<int, double> present;
    for (const Claim& c : r.plan.claims) {
      if (c.credit <= 1e-9) continue;
      const int q = sc.env.find_state(c.task == 0 ? "b" : "c");
      present[c.task] = replay.stocks.at(c.t)(0, q);
    }
    CHECK(present[0] == Approx(5).margin(1e-6));
    CHECK(present[1] == Approx(5).margin(1e-6));
  }
}

TEST_CASE("planner never hands on a solution CBC's preprocessing broke",
          "[planner][solver]") {
  // A round of the sweep cell n6-m1-s2 (6x6 grid, one robot per class),
  // replayed from its stocks and uncertainty map: CBC's preprocessing
  // returned "optimal" with a solution that carried 10 h1 on an edge no robot
  // takes ("Postprocessed model is infeasible - possible tolerance issue").
  // The solver wrapper checks every solution and solves such a model again
  // without preprocessing.
  const PlanningResult r =
      replay_round("preprocess-trap", "scenario.json", 0.8, 60);
  REQUIRE(has_solution(r.solve.status));
  CHECK(r.check.feasible);
  CHECK(r.satisfaction == Approx(r.milp_satisfaction).margin(1e-6));
}

TEST_CASE("planner at horizon 0 counts the robots at their starts",
          "[planner]") {
  Setup s;
  s.spec = "T(0, left, {(x,1)})";  // the robot starts in `left`: J_sat 1
  CHECK(check_against_brute_force(s.build()) == Approx(1));
  s.spec = "T(0, right, {(x,1)}) && T(0, left, {(x,1)})";
  CHECK(check_against_brute_force(s.build()) == Approx(0.5));
}

TEST_CASE("planner omega_from_json normalises and names bad entries",
          "[planner]") {
  Setup setup;
  setup.spec = "F[0,2] T(1, right, {(x,1)})";
  const Scenario sc = setup.build();
  const Eigen::VectorXd omega =
      omega_from_json(sc, nlohmann::json{{"a", 1}, {"c", 3}}, "omega.json");
  REQUIRE(omega.size() == 3);
  CHECK(omega(0) == Approx(0.25));
  CHECK(omega(1) == 0);
  CHECK(omega(2) == Approx(0.75));
  try {
    omega_from_json(sc, nlohmann::json{{"a", 1}, {"zz", 1}, {"b", -1}},
                    "omega.json");
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 2);
    CHECK(e.diagnostics()[0].id == "omega.type");
    CHECK(e.diagnostics()[0].location.json_path == "/b");
    CHECK(e.diagnostics()[1].id == "omega.unknown_state");
    CHECK(e.diagnostics()[1].location.to_string() == "omega.json /zz");
  }
  CHECK_THROWS_AS(omega_from_json(sc, nlohmann::json{{"a", 0}}, "o"),
                  InputError);
  CHECK_THROWS_AS(omega_from_json(sc, nlohmann::json::array(), "o"),
                  InputError);
}

// ---------------------------------------------------------------------------
// Indivisible resources: a claim consumes whole units (docs/formulation.md
// section 4, "Claims").

TEST_CASE("planner indivisible claim of a short stock pays whole units",
          "[planner][indivisible]") {
  // 2 boxes at the depot c, which asks for 3; the robot is there from 2 on.
  // Predicates (1 + [2 >= 3]) / 2 = 1/2; the credit must be a multiple of
  // 1/3 (whole boxes): 1/3. (Fractional use would allow 1/2.)
  Setup s = carry_setup(R"({"box": 2})", kBox, R"({"box": {"c": 2}})",
                        "F[2,3] T(0, depot, {(carry,1)}, {(box,3)})");
  CHECK(check_against_brute_force(s.build(), true) == Approx(1.0 / 3));
}

TEST_CASE("planner indivisible requests of 2 to 4 share a partial stock",
          "[planner][indivisible]") {
  for (int request : {2, 3, 4}) {
    for (int stock = 1; stock < request; ++stock) {
      INFO("request " << request << ", stock " << stock);
      const std::string rs = std::to_string(request);
      // Two tasks at the depot share the stock there, one at 2 and one at 3:
      // the first consumes what the second then lacks.
      Setup s =
          carry_setup(R"({"box": 2})", kBox,
                      R"({"box": {"c": )" + std::to_string(stock) + "}}",
                      "F[2,2] T(0, depot, {(carry,1)}, {(box," + rs +
                          ")}) && F[3,3] T(0, depot, {(carry,1)}, {(box,1)})");
      check_against_brute_force(s.build(), true);
    }
  }
}

TEST_CASE("planner two tasks on a 7-state map claim whole crates",
          "[planner][indivisible]") {
  // lab - q1 - ... - q5 - out; the mule waits at the lab, the gripper starts
  // next to out. 2 crates at the lab, 1 at out. The lab task (t <= 1) wants
  // 3 crates: the third is 6 steps away, so its resource predicate fails and
  // its predicates give 1/2; whole crates make its credit 1/3 (1 crate), not
  // 1/2 (1.5 crates). The out task gets its crate: J_sat = (1/3 + 1)/2.
  Setup s;
  s.states = R"([{"id": "lab", "labels": ["lab"]}, {"id": "q1"}, {"id": "q2"},
                 {"id": "q3"}, {"id": "q4"}, {"id": "q5"},
                 {"id": "out", "labels": ["out"]}])";
  std::string edges = "[";
  const char* ids[] = {"lab", "q1", "q2", "q3", "q4", "q5", "out"};
  for (int i = 0; i < 7; ++i) {
    if (i > 0) edges += ",";
    edges += std::string(R"({"from": ")") + ids[i] + R"(", "to": ")" + ids[i] +
             R"(", "weight": 1})";
    if (i + 1 < 7)
      edges += std::string(R"(,{"from": ")") + ids[i] + R"(", "to": ")" +
               ids[i + 1] + R"(", "weight": 1},{"from": ")" + ids[i + 1] +
               R"(", "to": ")" + ids[i] + R"(", "weight": 1})";
  }
  s.edges = edges + "]";
  s.resources = R"([{"name": "crate", "divisible": false}])";
  s.classes = R"([{"name": "mule", "capabilities": ["carry"], "capacity": 3},
                  {"name": "hand", "capabilities": ["grip"], "capacity": 1}])";
  s.robots = R"([{"class": "mule", "start": "lab"},
                 {"class": "hand", "start": "q5"}])";
  s.truth = R"({"crate": {"lab": 2, "out": 1}})";
  s.spec =
      "F[0,1] T(0, lab, {(carry,1)}, {(crate,3)}) && "
      "F[4,6] T(0, out, {(grip,1)}, {(crate,1)})";
  const Scenario sc = s.build();
  for (bool start : {false, true}) {
    INFO("constructive start " << start);
    const PlanningResult r = check_round(sc, 2.0 / 3, pure_satisfaction(start));
    for (const Claim& c : r.plan.claims)
      if (c.task == 0) CHECK(c.credit * 3 == Approx(std::round(c.credit * 3)));
  }
  // The hand-written plan of half a claim: the monitor rejects it (1.5
  // crates), and the executor pays it as 1/3.
  Plan hand = to_plan(sc, waiting_plan(sc));
  hand.claims = {Claim{0, 0, 0.5}};
  const MonitorReport m = monitor_plan(sc, hand, sc.truth);
  CHECK_FALSE(m.feasible);
  bool units = false;
  for (const Violation& v : m.violations)
    units = units || v.id == "monitor.claim_units";
  CHECK(units);
  const Execution ex = execute_plan(sc, hand);
  CHECK(ex.report.feasible);
  REQUIRE(ex.executed.claims.size() == 1);
  CHECK(ex.executed.claims[0].credit == Approx(1.0 / 3));
}
