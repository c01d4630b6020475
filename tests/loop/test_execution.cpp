#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <utility>

#include "catlas/belief.hpp"
#include "catlas/execution.hpp"
#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;

namespace {

// a (base) <-> b (site), both with self-loops; c is isolated. Two robots of
// class A (capability x, capacity 20) start at a. `truth` is the truth
// object (JSON), `spec` the formula.
Scenario logistics(const std::string& truth, const std::string& spec,
                   bool rock_divisible = false) {
  nlohmann::json j = nlohmann::json::parse(R"json({
    "name": "execution-test",
    "environment": {
      "states": [{"id": "a", "labels": ["base"]}, {"id": "b", "labels": ["site"]},
                 {"id": "c", "labels": []}],
      "edges": [{"from": "a", "to": "a", "weight": 1},
                {"from": "b", "to": "b", "weight": 1},
                {"from": "a", "to": "b", "weight": 1},
                {"from": "b", "to": "a", "weight": 1}]
    },
    "resources": [{"name": "h1", "divisible": true},
                  {"name": "rock", "divisible": false}],
    "classes": [{"name": "A", "capabilities": ["x"], "capacity": 20,
                 "sensor": {"sigma": {"h1": 1.0, "rock": 1.0}, "radius": 0}}],
    "robots": [{"class": "A", "start": "a", "count": 2}]
  })json");
  j["resources"][1]["divisible"] = rock_divisible;
  j["truth"] = nlohmann::json::parse(truth);
  j["specification"] = spec;
  return parse_scenario(j.dump(), "<execution-test>");
}

// F[0,3] T(1, site, {(x,1)}, {(h1,10)}): K = 4.
const char* kSiteSpec = "F[0,3] T(1, site, {(x,1)}, {(h1,10)})";

RobotPlan robot(const std::string& id, const std::vector<std::string>& states,
                std::vector<Carry> carry = {}) {
  RobotPlan r;
  r.id = id;
  r.cls = id.substr(0, id.find('.'));
  r.start = states.front();
  for (const auto& q : states) r.timeline.push_back(PlanStep::at(q));
  r.carry = std::move(carry);
  return r;
}

// Robot A.1 takes `amount` of h1 from a to b at t = 0 and stays at b; A.2
// stays at a (or also goes, carrying `second`). The task is claimed at t = 1.
Plan delivery(double amount, double declared, double second = -1) {
  Plan p;
  p.horizon = 4;
  p.status = "optimal";
  p.satisfaction = 1.0;
  p.robots.push_back(robot("A.1", {"a", "b", "b", "b", "b"},
                           {Carry{0, "a", "b", {{"h1", amount}}}}));
  if (second < 0)
    p.robots.push_back(robot("A.2", {"a", "a", "a", "a", "a"}));
  else
    p.robots.push_back(robot("A.2", {"a", "b", "b", "b", "b"},
                             {Carry{0, "a", "b", {{"h1", second}}}}));
  p.claims.push_back(Claim{0, 1, 1.0});
  p.stocks["h1"]["a"] = declared;
  return p;
}

double planned_satisfaction(const Scenario& s, const Plan& p) {
  MonitorReport r = monitor_plan(s, p, declared_stocks(s, p));
  REQUIRE(r.feasible);
  return r.satisfaction;
}

}  // namespace

TEST_CASE("a plan relying on more than the truth delivers less",
          "[execution]") {
  Scenario s = logistics(R"({"h1": {"a": 6}})", kSiteSpec);
  Plan plan = delivery(10, 10);
  CHECK(planned_satisfaction(s, plan) == Approx(1.0));

  Execution ex = execute_plan(s, plan);
  REQUIRE(ex.report.feasible);
  CHECK(ex.executed.status == "executed");
  // Only 6 lie at a: the robot carries 6.
  CHECK(ex.executed.robots[0].carry[0].amounts.at("h1") == 6.0);
  // At t = 1: capability child 1, resource child [6 >= 10] = 0, so the
  // predicates give 1/2; the stock pays 6/10. Credit = min(1, 0.5, 0.6).
  REQUIRE(ex.executed.claims.size() == 1);
  CHECK(ex.executed.claims[0].credit == Approx(0.5));
  CHECK(ex.report.satisfaction == Approx(0.5));
  CHECK(ex.executed.satisfaction.value() == Approx(0.5));
  // Consumption 0.5 * 10 = 5 of the 6 at b.
  const int b = s.env.find_state("b");
  CHECK(ex.report.stocks.at(1)(0, b) == Approx(6.0));
  CHECK(ex.report.stocks.at(2)(0, b) == Approx(1.0));
  // Same timelines; the truth as declared stocks.
  CHECK(ex.executed.robots[0].timeline == plan.robots[0].timeline);
  CHECK(ex.executed.stocks.at("h1").at("a") == 6.0);
}

TEST_CASE("a plan relying on less than the truth executes as planned",
          "[execution]") {
  Scenario s = logistics(R"({"h1": {"a": 15}})", kSiteSpec);
  Plan plan = delivery(10, 10);
  const double planned = planned_satisfaction(s, plan);
  CHECK(planned == Approx(1.0));

  Execution ex = execute_plan(s, plan);
  CHECK(ex.executed.robots[0].carry[0].amounts.at("h1") == 10.0);
  CHECK(ex.executed.claims[0].credit == 1.0);
  CHECK(ex.report.satisfaction == Approx(planned));
  const int a = s.env.find_state("a");
  const int b = s.env.find_state("b");
  CHECK(ex.report.stocks.at(1)(0, a) == Approx(5.0));
  CHECK(ex.report.stocks.at(2)(0, b) == Approx(0.0));
}

TEST_CASE("pickup is limited by what truly remains, in robot order",
          "[execution]") {
  Scenario s = logistics(R"({"h1": {"a": 7}})", kSiteSpec);
  Plan plan = delivery(5, 10, 5);
  CHECK(planned_satisfaction(s, plan) == Approx(1.0));

  Execution ex = execute_plan(s, plan);
  CHECK(ex.executed.robots[0].carry[0].amounts.at("h1") == 5.0);
  CHECK(ex.executed.robots[1].carry[0].amounts.at("h1") == 2.0);
  // 7 at b: predicates 1/2, payable 0.7.
  CHECK(ex.executed.claims[0].credit == Approx(0.5));
  CHECK(ex.report.satisfaction == Approx(0.5));

  // Robot order is the scenario's, whatever order the plan lists them in.
  std::swap(plan.robots[0], plan.robots[1]);
  Execution swapped = execute_plan(s, plan);
  CHECK(swapped.executed.robots[1].id == "A.1");
  CHECK(swapped.executed.robots[1].carry[0].amounts.at("h1") == 5.0);
  CHECK(swapped.executed.robots[0].carry[0].amounts.at("h1") == 2.0);
}

TEST_CASE("indivisible pickups are whole after partial consumption",
          "[execution]") {
  // Truth: 2 rocks at a; the task at a asks for 3. A.1 waits at a, then
  // takes what it planned (2 rocks) to b at t = 1.
  const char* spec = "F[0,2] T(1, base, {(x,1)}, {(rock,3)})";
  auto run = [&](bool divisible) {
    Scenario s = logistics(R"({"rock": {"a": 2}})", spec, divisible);
    Plan p;
    p.horizon = 3;
    p.robots.push_back(robot("A.1", {"a", "a", "b", "b"},
                             {Carry{1, "a", "b", {{"rock", 2}}}}));
    p.robots.push_back(robot("A.2", {"a", "a", "a", "a"}));
    p.claims.push_back(Claim{0, 0, 1.0});
    p.stocks["rock"]["a"] = 3;
    return execute_plan(s, p);
  };
  // t = 0: predicates (1 + [2 >= 3]) / 2 = 0.5, payable 2/3. Rocks are
  // indivisible: the credit must consume whole rocks, so 0.5 (1.5 rocks) is
  // rounded down to 1/3 (1 rock); 1 rock remains, and A.1 takes it.
  Execution whole = run(false);
  CHECK(whole.executed.claims[0].credit == Approx(1.0 / 3));
  CHECK(whole.executed.robots[0].carry[0].amounts.at("rock") == 1.0);
  CHECK(whole.report.satisfaction == Approx(1.0 / 3));
  CHECK(whole.report.feasible);
  // Divisible: credit 0.5 consumes 1.5, and A.1 takes the 0.5 left.
  Execution part = run(true);
  CHECK(part.executed.claims[0].credit == Approx(0.5));
  CHECK(part.executed.robots[0].carry[0].amounts.at("rock") == Approx(0.5));
}

TEST_CASE("a repeated claim pays once and leaves the executed plan",
          "[execution]") {
  // 15 at a, 10 taken to b; the instance at t = 1 is claimed at 0.5 twice.
  Scenario s = logistics(R"({"h1": {"a": 15}})", kSiteSpec);
  Plan plan = delivery(10, 10);
  plan.claims = {Claim{0, 1, 0.5}, Claim{0, 1, 0.5}};
  // The monitor counts the first claim only (and reports the second).
  MonitorReport planned = monitor_plan(s, plan, declared_stocks(s, plan));
  CHECK_FALSE(planned.feasible);
  REQUIRE(planned.violations.size() == 1);
  CHECK(planned.violations[0].id == "monitor.claim_duplicate");
  CHECK(planned.satisfaction == Approx(0.5));

  // The executor pays like the monitor: once (it used to pay twice and
  // throw, the monitor rejecting the repeat in the executed plan).
  Execution ex = execute_plan(s, plan);
  REQUIRE(ex.report.feasible);
  REQUIRE(ex.executed.claims.size() == 1);
  CHECK(ex.executed.claims[0].t == 1);
  CHECK(ex.executed.claims[0].credit == Approx(0.5));
  CHECK(ex.report.satisfaction == Approx(0.5));
  const int b = s.env.find_state("b");
  CHECK(ex.report.stocks.at(2)(0, b) == Approx(5.0));  // 0.5 * 10 consumed
  // The same as executing the plan without the repeat.
  plan.claims.pop_back();
  Execution single = execute_plan(s, plan);
  CHECK(single.report.satisfaction == ex.report.satisfaction);
  CHECK(single.report.stocks.at(4) == ex.report.stocks.at(4));
}

TEST_CASE("the executor clamps a claim above 1 and rejects bad ones",
          "[execution]") {
  Scenario s = logistics(R"({"h1": {"a": 15}})", kSiteSpec);
  Plan plan = delivery(10, 10);
  plan.claims = {Claim{0, 1, 1.5}};
  Execution ex = execute_plan(s, plan);
  CHECK(ex.executed.claims[0].credit == 1.0);
  CHECK(ex.report.satisfaction == Approx(1.0));
  // A claim naming no task makes the executed plan infeasible.
  plan.claims = {Claim{7, 1, 1.0}};
  CHECK_THROWS_AS(execute_plan(s, plan), InternalError);
  // So does a carry along an edge the timeline does not take then.
  plan = delivery(10, 10);
  plan.robots[0].carry[0].t = 1;
  CHECK_THROWS_AS(execute_plan(s, plan), InternalError);
  plan = delivery(10, 10);
  plan.robots[0].carry[0].amounts = {{"h9", 1}};
  CHECK_THROWS_WITH(execute_plan(s, plan),
                    Catch::Contains("carries unknown resource 'h9'"));
}

TEST_CASE("execution rejects infeasible trajectories", "[execution]") {
  Scenario s = logistics(R"({"h1": {"a": 6}})", kSiteSpec);
  Plan plan = delivery(5, 10);
  plan.robots[0].timeline[2] = PlanStep::at("c");  // no edge b -> c
  CHECK_THROWS_AS(execute_plan(s, plan), InternalError);
}

namespace {

// s0 -> s1 <- s2, s1 -> s3 -> s4, s0 -> s4 (weight 2), self-loops on s0..s4;
// s5 isolated. Class near senses radius 0, class far radius 1.
Scenario sensing() {
  return parse_scenario(R"json({
    "name": "sensing-test",
    "environment": {
      "states": [{"id": "s0", "labels": []}, {"id": "s1", "labels": ["l1"]},
                 {"id": "s2", "labels": []}, {"id": "s3", "labels": []},
                 {"id": "s4", "labels": []}, {"id": "s5", "labels": []}],
      "edges": [{"from": "s0", "to": "s1", "weight": 1},
                {"from": "s2", "to": "s1", "weight": 1},
                {"from": "s1", "to": "s3", "weight": 1},
                {"from": "s3", "to": "s4", "weight": 1},
                {"from": "s0", "to": "s4", "weight": 2},
                {"from": "s0", "to": "s0", "weight": 1},
                {"from": "s1", "to": "s1", "weight": 1},
                {"from": "s2", "to": "s2", "weight": 1},
                {"from": "s3", "to": "s3", "weight": 1},
                {"from": "s4", "to": "s4", "weight": 1}]
    },
    "resources": [{"name": "h1", "divisible": true},
                  {"name": "h2", "divisible": true}],
    "classes": [{"name": "near", "capabilities": ["x"], "capacity": 5,
                 "sensor": {"sigma": {"h1": 0.5, "h2": 0.5}, "radius": 0}},
                {"name": "far", "capabilities": ["x"], "capacity": 5,
                 "sensor": {"sigma": {"h1": 2.4, "h2": 2.4}, "radius": 1}}],
    "robots": [{"class": "near", "start": "s0", "count": 1},
               {"class": "far", "start": "s1", "count": 1}],
    "truth": {"h1": {"s0": 2, "s1": 5}, "h2": {"s2": 4}},
    "specification": "F[0,1] T(1, l1, {(x,1)})"
  })json",
                        "<sensing-test>");
}

// near.1 travels s0 -> s4 over the weight-2 edge; far.1 waits at s1.
Plan sensing_plan() {
  Plan p;
  p.horizon = 2;
  RobotPlan near = robot("near.1", {"s0", "s0", "s4"});
  near.timeline[1] = PlanStep::edge("s0", "s4");
  p.robots.push_back(near);
  p.robots.push_back(robot("far.1", {"s1", "s1", "s1"}));
  return p;
}

}  // namespace

TEST_CASE("observed states follow the sensor radius both ways", "[execution]") {
  Scenario s = sensing();
  Plan p = sensing_plan();
  // Radius 0: the states stood on (the edge entry is no state).
  CHECK(observed_states(s, p, s.find_class("near")) == std::vector<int>{0, 4});
  // Radius 1 around s1: s0 and s2 (edges into s1), s3 (edge out of s1).
  CHECK(observed_states(s, p, s.find_class("far")) ==
        std::vector<int>{0, 1, 2, 3});
  Execution ex = execute_plan(s, p);
  CHECK(ex.observed_states == std::vector<int>{0, 1, 2, 3, 4});
  CHECK(ex.report.satisfaction == Approx(1.0));
}

TEST_CASE("observations are noisy, exact at zero, and seeded", "[execution]") {
  Scenario s = sensing();
  Plan p = sensing_plan();
  std::mt19937_64 rng(7);
  auto obs = observe(s, p, rng);
  // near: s0, s4; far: s0..s3; two resources each.
  REQUIRE(obs.size() == 12);
  CHECK(obs[0].cls == 0);
  CHECK(obs[0].state == 0);
  CHECK(obs[0].resource == 0);
  CHECK(obs[1].resource == 1);
  CHECK(obs[2].state == 4);
  CHECK(obs[4].cls == 1);
  CHECK(obs[4].state == 0);
  CHECK(obs[11].state == 3);
  for (const Observation& o : obs) {
    const double truth = s.truth(o.resource, o.state);
    CHECK(o.sigma == (o.cls == 0 ? 0.5 : 2.4));
    if (truth == 0)
      CHECK(o.value == 0.0);
    else
      CHECK(o.value != truth);
  }

  std::mt19937_64 same(7);
  auto again = observe(s, p, same);
  std::mt19937_64 other(8);
  auto different = observe(s, p, other);
  bool differs = false;
  for (size_t i = 0; i < obs.size(); ++i) {
    CHECK(again[i].value == obs[i].value);
    differs = differs || different[i].value != obs[i].value;
  }
  CHECK(differs);
}

TEST_CASE("belief update from observations", "[execution]") {
  Scenario s = sensing();
  Plan p = sensing_plan();
  std::mt19937_64 rng(3);
  Belief b = make_prior(s);  // P = 3 by default
  update_belief(b, observe(s, p, rng));
  // s4: one near update, P = 3 * 0.25 / 3.25.
  CHECK(b.variance(0, 4) == Approx(0.75 / 3.25));
  // s0: near then far: P' = P * 5.76 / (P + 5.76).
  const double p0 = 0.75 / 3.25;
  CHECK(b.variance(1, 0) == Approx(p0 * 5.76 / (p0 + 5.76)));
  // Zero truth stays at mean 0 (prior 0, z = 0).
  CHECK(b.mean(0, 3) == 0.0);
  // s5 was not observed: it keeps its prior and the most uncertainty.
  CHECK(b.variance(0, 5) == 3.0);
  Eigen::VectorXd omega = uncertainty_map(s, b);
  CHECK(omega.sum() == Approx(1.0));
  Eigen::Index most = 0;
  omega.maxCoeff(&most);
  CHECK(most == 5);
}
