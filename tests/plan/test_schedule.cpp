// The index-based working plan: building routes, and the conversions to and
// from the plan file's names.
#include <catch2/catch.hpp>
#include <map>
#include <string>

#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "plan/schedule.hpp"

using namespace catlas;
using namespace catlas::detail;

namespace {

Scenario tiny_carry() {
  return load_scenario(std::string(CATLAS_SOURCE_DIR) +
                       "/examples/tiny-carry.json");
}

}  // namespace

TEST_CASE("schedule routes: paths respect weights, waits fill up",
          "[plan][schedule]") {
  const Scenario sc = tiny_carry();
  const Environment& env = sc.env;
  const int q1 = env.find_state("q1"), q2 = env.find_state("q2"),
            q3 = env.find_state("q3");
  RobotRoute route = start_route(sc, 0);  // the carrier, at q1
  REQUIRE(route.steps == std::vector<Step>{Step::at(q1)});
  const int e12 = env.find_edge(q1, q2), e23 = env.find_edge(q2, q3);
  append_path(route, env, {e12, e23});  // weights 1 and 2
  CHECK(route.steps == std::vector<Step>{Step::at(q1), Step::at(q2),
                                         Step::along(e23), Step::at(q3)});
  CHECK(route.state_at(2) == -1);
  CHECK(route.state_at(3) == q3);
  wait_until(route, 5);
  REQUIRE(route.steps.size() == 6);
  CHECK(route.steps[5] == Step::at(q3));
  wait_until(route, 2);  // already there: nothing changes
  CHECK(route.steps.size() == 6);
}

TEST_CASE("schedule and plan file: names round-trip exactly",
          "[plan][schedule]") {
  const Scenario sc = tiny_carry();
  PlannerOptions po;
  po.encoder.alpha = 0;
  const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), po);
  REQUIRE(r.satisfaction == Approx(1));
  std::optional<Schedule> s = resolve(sc, r.plan);
  REQUIRE(s);
  REQUIRE(s->robots.size() == sc.robots.size());
  bool carries = false;
  for (const RobotRoute& route : s->robots) {
    CHECK(static_cast<int>(route.steps.size()) == sc.horizon + 1);
    carries = carries || !route.shipments.empty();
  }
  CHECK(carries);
  CHECK(s->stocks.isApprox(sc.truth));
  const Plan back = to_plan(sc, *s);
  REQUIRE(back.robots.size() == r.plan.robots.size());
  for (size_t j = 0; j < back.robots.size(); ++j) {
    CHECK(back.robots[j].id == r.plan.robots[j].id);
    CHECK(back.robots[j].cls == r.plan.robots[j].cls);
    CHECK(back.robots[j].timeline == r.plan.robots[j].timeline);
    REQUIRE(back.robots[j].carry.size() == r.plan.robots[j].carry.size());
    for (size_t i = 0; i < back.robots[j].carry.size(); ++i) {
      CHECK(back.robots[j].carry[i].t == r.plan.robots[j].carry[i].t);
      CHECK(back.robots[j].carry[i].amounts ==
            r.plan.robots[j].carry[i].amounts);
    }
  }
  CHECK(back.claims.size() == r.plan.claims.size());
  CHECK(back.stocks == r.plan.stocks);
}

TEST_CASE("schedule to plan: carried amounts without solver noise",
          "[plan][schedule]") {
  CHECK(canonical_amount(0.49999999999999983) == 0.5);
  CHECK(canonical_amount(0.5000000000000002) == 0.5);
  CHECK(canonical_amount(2.0 - 4e-16) == 2.0);
  CHECK(canonical_amount(0.1 + 0.2) == 0.3);
  // Off the grid by more than noise: as it is.
  CHECK(canonical_amount(1.0 / 3) == 1.0 / 3);
  CHECK(canonical_amount(3.788794264880102) == 3.788794264880102);
  CHECK(canonical_amount(2.0000000004) == 2.0000000004);
  CHECK(canonical_amount(4e-10) == 4e-10);
  CHECK(canonical_amount(2.638661530998877) == 2.638661530998877);
  CHECK(canonical_amount(1e-15) == 0);
  CHECK(canonical_amount(1.5) == 1.5);
  CHECK(canonical_amount(-0.1 - 1e-17) == -0.1);
  CHECK(canonical_amount(1e7 + 0.1) == 1e7 + 0.1);  // past the grid: as is
  // A route carrying solver noise: the plan carries the amounts it meant,
  // and nothing for what is noise off 0.
  const Scenario sc = tiny_carry();
  const Environment& env = sc.env;
  Schedule s;
  s.horizon = sc.horizon;
  s.stocks = sc.truth;
  for (int j = 0; j < static_cast<int>(sc.robots.size()); ++j)
    s.robots.push_back(start_route(sc, j));
  const int q3 = env.find_state("q3"), q4 = env.find_state("q4");
  const int e34 = env.find_edge(q3, q4);
  append_path(s.robots[1], env, {e34});
  wait_until(s.robots[1], sc.horizon);
  wait_until(s.robots[0], sc.horizon);
  s.robots[1].shipments.push_back(
      Shipment{0, e34, {3e-15, 0.49999999999999983}});
  const Plan p = to_plan(sc, s);
  REQUIRE(p.robots[1].carry.size() == 1);
  CHECK(p.robots[1].carry[0].amounts ==
        std::map<std::string, double>{{"fuel", 0.5}});
}

TEST_CASE("schedule resolve refuses names it cannot place",
          "[plan][schedule]") {
  const Scenario sc = tiny_carry();
  Plan plan;
  plan.horizon = 2;
  for (const Robot& robot : sc.robots) {
    RobotPlan rp;
    rp.id = robot.id;
    rp.cls = sc.classes[robot.cls].name;
    rp.start = sc.env.state(robot.start).id;
    rp.timeline.assign(3, PlanStep::at(rp.start));
    plan.robots.push_back(rp);
  }
  REQUIRE(resolve(sc, plan));
  SECTION("unknown state") {
    plan.robots[0].timeline[1] = PlanStep::at("nowhere");
    CHECK_FALSE(resolve(sc, plan));
  }
  SECTION("on an edge the map lacks") {
    plan.robots[0].timeline[1] = PlanStep::edge("q1", "q4");
    CHECK_FALSE(resolve(sc, plan));
  }
  SECTION("a robot missing, or twice") {
    Plan one = plan;
    one.robots.pop_back();
    CHECK_FALSE(resolve(sc, one));
    plan.robots[1] = plan.robots[0];
    CHECK_FALSE(resolve(sc, plan));
  }
  SECTION("wrong class") {
    plan.robots[0].cls = "scout";
    CHECK_FALSE(resolve(sc, plan));
  }
  SECTION("unknown resource in a carry") {
    plan.robots[0].carry.push_back(Carry{0, "q1", "q2", {{"gold", 1}}});
    CHECK_FALSE(resolve(sc, plan));
  }
}
