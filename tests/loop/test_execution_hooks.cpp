// The simulator with a user's model of the world (ExecutionHooks): pickups
// that take less than planned, robots that stop.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "catlas/execution.hpp"
#include "catlas/loop.hpp"
#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;

namespace {

// a (base) -> b -> c (site), b -> c of weight 2; d hangs off c without a
// self-loop. Two robots of class A at a. K = 5.
Scenario chain(const std::string& truth) {
  nlohmann::json j = nlohmann::json::parse(R"json({
    "name": "hooks-test",
    "environment": {
      "states": [{"id": "a", "labels": ["base"]}, {"id": "b"},
                 {"id": "c", "labels": ["site"]}, {"id": "d"}],
      "edges": [{"from": "a", "to": "a", "weight": 1},
                {"from": "b", "to": "b", "weight": 1},
                {"from": "c", "to": "c", "weight": 1},
                {"from": "a", "to": "b", "weight": 1},
                {"from": "b", "to": "a", "weight": 1},
                {"from": "b", "to": "c", "weight": 2},
                {"from": "c", "to": "b", "weight": 2},
                {"from": "c", "to": "d", "weight": 1},
                {"from": "d", "to": "c", "weight": 1}]
    },
    "resources": [{"name": "h1", "divisible": true},
                  {"name": "rock", "divisible": false}],
    "classes": [{"name": "A", "capabilities": ["x"], "capacity": 20}],
    "robots": [{"class": "A", "start": "a", "count": 2}],
    "specification": "F[0,4] T(1, site, {(x,1)}, {(h1,10)})"
  })json");
  j["truth"] = nlohmann::json::parse(truth);
  return parse_scenario(j.dump(), "<hooks-test>");
}

PlanStep step(const std::string& s) {
  const size_t arrow = s.find('>');
  return arrow == std::string::npos
             ? PlanStep::at(s)
             : PlanStep::edge(s.substr(0, arrow), s.substr(arrow + 1));
}

RobotPlan robot(const std::string& id, const std::vector<std::string>& steps,
                std::vector<Carry> carry = {}) {
  RobotPlan r;
  r.id = id;
  r.cls = "A";
  r.start = steps.front();
  for (const auto& s : steps) r.timeline.push_back(step(s));
  r.carry = std::move(carry);
  return r;
}

// A.1 takes `amount` of `resource` from a to b (t = 0), waits at b when
// `wait`, then takes it on to c (b -> c takes two steps); the task is
// claimed at c at t = 3 (4 with the wait). A.2 stays at a.
Plan delivery(double amount, bool wait = false,
              const std::string& resource = "h1") {
  Plan p;
  p.horizon = 5;
  if (wait)
    p.robots.push_back(robot("A.1", {"a", "b", "b", "b>c", "c", "c"},
                             {Carry{0, "a", "b", {{resource, amount}}},
                              Carry{2, "b", "c", {{resource, amount}}}}));
  else
    p.robots.push_back(robot("A.1", {"a", "b", "b>c", "c", "c", "c"},
                             {Carry{0, "a", "b", {{resource, amount}}},
                              Carry{1, "b", "c", {{resource, amount}}}}));
  p.robots.push_back(robot("A.2", {"a", "a", "a", "a", "a", "a"}));
  p.claims.push_back(Claim{0, wait ? 4 : 3, 1.0});
  return p;
}

std::vector<Pickup> g_seen;

ExecutionHooks half() {
  ExecutionHooks hooks;
  hooks.pickup = [](const Pickup& p) {
    g_seen.push_back(p);
    return p.amount / 2;
  };
  return hooks;
}

double carried(const Execution& ex, int robot, int carry,
               const std::string& resource = "h1") {
  return ex.executed.robots.at(robot).carry.at(carry).amounts.at(resource);
}

}  // namespace

TEST_CASE(
    "a pickup hook decides what a pickup from a pile takes, once per "
    "load",
    "[execution]") {
  const Scenario s = chain(R"({"h1": {"a": 10}})");
  for (bool wait : {false, true}) {
    INFO("wait " << wait);
    g_seen.clear();
    const Execution ex = execute_plan(s, delivery(10, wait), half());
    // The pile at a gives half; the robot takes that load on from b without
    // another pickup (it brought it), also after waiting at b.
    REQUIRE(g_seen.size() == 1);
    CHECK(g_seen[0].robot == "A.1");
    CHECK(g_seen[0].t == 0);
    CHECK(g_seen[0].state == "a");
    CHECK(g_seen[0].resource == "h1");
    CHECK(g_seen[0].amount == 10);
    CHECK(g_seen[0].available == 10);
    CHECK(carried(ex, 0, 0) == 5);
    CHECK(carried(ex, 0, 1) == 5);
    REQUIRE(ex.report.feasible);
    CHECK(ex.report.satisfaction == Approx(0.5));
    // The rest stays at a.
    CHECK(ex.left(0, s.env.find_state("a")) == Approx(5));
  }
  // Without the hook, the whole load.
  const Execution plain = execute_plan(s, delivery(10));
  CHECK(carried(plain, 0, 1) == 10);
  CHECK(plain.report.satisfaction == Approx(1.0));
}

TEST_CASE(
    "a pickup hook's amount is clamped and whole for indivisible "
    "resources",
    "[execution]") {
  const Scenario s = chain(R"({"rock": {"a": 3}, "h1": {"a": 4}})");
  ExecutionHooks hooks;
  hooks.pickup = [](const Pickup& p) { return p.amount / 2; };
  const Execution rock = execute_plan(s, delivery(3, false, "rock"), hooks);
  CHECK(carried(rock, 0, 0, "rock") == 1);  // 1.5 rounded down
  CHECK(carried(rock, 0, 1, "rock") == 1);
  hooks.pickup = [](const Pickup&) { return 1e9; };  // at most what is there
  const Execution more = execute_plan(s, delivery(10), hooks);
  CHECK(carried(more, 0, 0) == 4);
  hooks.pickup = [](const Pickup&) { return -1.0; };
  const Execution none = execute_plan(s, delivery(10), hooks);
  CHECK(carried(none, 0, 0) == 0);
  CHECK(none.report.satisfaction < 0.5);
}

TEST_CASE("a robot that stops stays where it is and carries nothing further",
          "[execution]") {
  const Scenario s = chain(R"({"h1": {"a": 10}})");
  ExecutionHooks hooks;
  hooks.stops["A.1"] = 1;  // at b: the load stays at b
  Execution ex = execute_plan(s, delivery(10), hooks);
  const RobotPlan& r = ex.executed.robots[0];
  for (int t = 1; t <= 5; ++t) CHECK(r.timeline[t] == PlanStep::at("b"));
  REQUIRE(r.carry.size() == 1);
  CHECK(ex.report.feasible);
  CHECK(ex.report.satisfaction == Approx(0.0));
  CHECK(ex.left(0, s.env.find_state("b")) == Approx(10));

  hooks.stops["A.1"] = 2;  // on the edge b -> c: stops at c, load delivered
  ex = execute_plan(s, delivery(10), hooks);
  CHECK(ex.executed.robots[0].timeline[2] == PlanStep::edge("b", "c"));
  CHECK(ex.executed.robots[0].timeline[5] == PlanStep::at("c"));
  CHECK(ex.report.satisfaction == Approx(1.0));

  hooks.stops["A.1"] = 0;  // before it leaves
  ex = execute_plan(s, delivery(10), hooks);
  CHECK(ex.executed.robots[0].carry.empty());
  CHECK(ex.report.satisfaction == Approx(0.0));
}

TEST_CASE("stops that cannot be are InputErrors simulate.stop", "[execution]") {
  const Scenario s = chain(R"({"h1": {"a": 10}})");
  Plan p = delivery(10);
  p.robots[1] = robot("A.2", {"a", "b", "b>c", "c", "d", "c"});
  auto id = [&](const std::map<std::string, int>& stops) {
    try {
      stop_robots(s, p, stops, "<stops>");
    } catch (const InputError& e) {
      return e.diagnostics().front().id + " " +
             e.diagnostics().front().location.to_string();
    }
    return std::string("none");
  };
  CHECK(id({{"A.9", 1}}) == "simulate.stop <stops> /A.9");
  CHECK(id({{"A.1", 6}}) == "simulate.stop <stops> /A.1");
  CHECK(id({{"A.1", -1}}) == "simulate.stop <stops> /A.1");
  CHECK(id({{"A.2", 4}}) == "simulate.stop <stops> /A.2");  // d: no self-loop
  CHECK(id({{"A.2", 5}}) == "none");  // at the end: no waiting
}

TEST_CASE("world_simulator takes the hooks", "[execution]") {
  const Scenario s = chain(R"({"h1": {"a": 10}})");
  std::mt19937_64 rng(1);
  ExecutionOutcome out =
      world_simulator(rng, half())(delivery(10), 0, make_prior(s), s);
  CHECK(out.executed.robots[0].carry[1].amounts.at("h1") == 5);
  CHECK(out.satisfaction == Approx(0.5));
}
