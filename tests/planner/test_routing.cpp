// The delivery routes (src/planner/routing.cpp: delivery_routes,
// loaded_delivery_routes, courier_routes) on tiny maps with integer travel
// times, against timelines and loads computed by hand from the shortest
// paths; every route is also replayed by the monitor.
#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <string>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "catlas/stocks.hpp"
#include "plan/schedule.hpp"
#include "planner/brute_force.hpp"
#include "planner/candidates.hpp"
#include "planner/graph_start.hpp"
#include "planner/tiny_setups.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;

namespace {

using Timeline = std::vector<std::string>;

// Every robot's timeline has K + 1 entries, starts at its start and moves
// along edges of the map, showing an edge of weight w for w − 1 steps (a
// check of its own, beside the monitor's).
void check_travel_times(const Scenario& sc, const Plan& plan) {
  const Environment& env = sc.env;
  REQUIRE(plan.robots.size() == sc.robots.size());
  for (size_t j = 0; j < plan.robots.size(); ++j) {
    const RobotPlan& rp = plan.robots[j];
    INFO("robot " << rp.id);
    REQUIRE(rp.timeline.size() == static_cast<size_t>(sc.horizon + 1));
    REQUIRE(rp.timeline[0].state == env.state(sc.robots[j].start).id);
    size_t k = 0;
    while (k + 1 < rp.timeline.size()) {
      const std::string& from = rp.timeline[k].state;
      REQUIRE_FALSE(from.empty());
      const PlanStep& next = rp.timeline[k + 1];
      const std::string to = next.on_edge() ? next.to : next.state;
      if (next.on_edge()) REQUIRE(next.from == from);
      const int e = env.find_edge(env.find_state(from), env.find_state(to));
      REQUIRE(e >= 0);
      const int w = env.edge(e).weight;
      for (int s = 1; s < w; ++s) {
        REQUIRE(k + s < rp.timeline.size());
        CHECK(rp.timeline[k + s] == PlanStep::edge(from, to));
      }
      REQUIRE(k + w < rp.timeline.size());
      CHECK(rp.timeline[k + w].state == to);
      k += w;
    }
  }
}

// The plan's loads: (t, from, to, amount of `resource`) of every carry.
struct Load {
  int t;
  std::string from, to;
  double amount;
};
std::vector<Load> loads_of(const RobotPlan& rp, const std::string& resource) {
  std::vector<Load> out;
  for (const Carry& c : rp.carry)
    if (c.amounts.count(resource))
      out.push_back({c.t, c.from, c.to, c.amounts.at(resource)});
  return out;
}

}  // namespace

TEST_CASE("planner delivery route fetches the stock before the deadline",
          "[planner][routing]") {
  // The carrier starts at the depot; the box lies at the store, 2 steps
  // away; the task starts at 4: out and back, just in time.
  Setup s = carry_setup(R"({"box": 1})", kBox, R"({"box": {"a": 1}})",
                        "F[0,4] T(0, depot, {(carry,1)}, {(box,1)})");
  s.robots = R"([{"class": "C", "start": "c"}])";
  const Scenario sc = s.build();
  auto plans = route_plans(sc, sc.truth, {{0, 4}});
  REQUIRE(plans.size() == 1);
  std::vector<std::string> at;
  for (const auto& step : plans[0].robots.at(0).timeline)
    at.push_back(step.on_edge() ? "-" : step.state);
  CHECK(at == std::vector<std::string>{"c", "b", "a", "b", "c"});
  CHECK(monitor_plan(sc, plans[0], sc.truth).feasible);
  // One step less and the store is out of reach: the robot waits.
  auto late = route_plans(sc, sc.truth, {{0, 3}});
  REQUIRE(late.size() == 1);
  CHECK(late[0].robots.at(0).timeline.at(1).state == "c");
}

TEST_CASE("planner delivery routes of the case study are feasible plans",
          "[planner][routing]") {
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  auto plans = route_plans(sc, sc.truth, {{0, 30}, {1, 30}, {2, 30}});
  // All tasks equal, then each task first.
  REQUIRE(plans.size() == 4);
  for (const Plan& p : plans) {
    REQUIRE(p.robots.size() == sc.robots.size());
    for (const auto& r : p.robots)
      CHECK(r.timeline.size() == static_cast<size_t>(sc.horizon + 1));
    CHECK(monitor_plan(sc, p, sc.truth).feasible);
  }
}

TEST_CASE("planner delivery route lends a later task's load to a short task",
          "[planner][routing]") {
  const Scenario sc = relay_setup().build();
  // mid at 3, right at 4: the robot bound for right brings its 3 fuel
  // through b, is there at 3 and goes on to c.
  auto plans = route_plans(sc, sc.truth, {{0, 3}, {1, 4}});
  REQUIRE_FALSE(plans.empty());
  const std::vector<std::string> relay{"a", "b", "b", "b", "c"};
  for (const Plan& p : plans) {
    CHECK(monitor_plan(sc, p, sc.truth).feasible);
    bool found = false;
    for (const auto& rp : p.robots) found = found || states_of(rp) == relay;
    CHECK(found);
  }
  // Both at 4: a robot at b at 4 cannot be at c by 4; no relay.
  for (const Plan& p : route_plans(sc, sc.truth, {{0, 4}, {1, 4}}))
    for (const auto& rp : p.robots) CHECK(states_of(rp) != relay);
}

namespace {

// a - b - c (left, mid, right) with a shortcut a → c of weight 3; b cannot
// be waited at. `ab` is the weight of a → b.
Setup shortcut(int ab) {
  Setup s;
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": )" +
            std::to_string(ab) + R"(}, {"from": "b", "to": "c", "weight": 1},
    {"from": "a", "to": "c", "weight": 3}])";
  s.spec = "F[0,3] T(0, right, {(x,1)})";
  return s;
}

}  // namespace

TEST_CASE("routing: the earliest path to the task, each edge its weight",
          "[planner][routing]") {
  // a → b → c takes 1 + 1 = 2 < 3 (the shortcut): at c at 2, then the robot
  // waits there (K = 3).
  const Scenario fast = shortcut(1).build();
  auto plans = route_plans(fast, fast.truth, {{0, 3}});
  REQUIRE(plans.size() == 1);
  CHECK(states_of(plans[0].robots.at(0)) == Timeline{"a", "b", "c", "c"});
  check_travel_times(fast, plans[0]);
  CHECK(monitor_plan(fast, plans[0], fast.truth).satisfaction == Approx(1));
  // With a → b of weight 3, a → b → c takes 4 and the shortcut 3: two steps
  // on the edge a → c, at c at 3, just in time.
  const Scenario slow = shortcut(3).build();
  plans = route_plans(slow, slow.truth, {{0, 3}});
  REQUIRE(plans.size() == 1);
  CHECK(states_of(plans[0].robots.at(0)) == Timeline{"a", "-", "-", "c"});
  CHECK(plans[0].robots[0].timeline[1] == PlanStep::edge("a", "c"));
  check_travel_times(slow, plans[0]);
  CHECK(monitor_plan(slow, plans[0], slow.truth).satisfaction == Approx(1));
}

TEST_CASE("routing: the nearest robot with the capability is sent",
          "[planner][routing]") {
  // On the line (every state can wait): A.1 at a (2 steps from c), A.2 at
  // b (1 step), B.1 at c without the capability x. The task at c at 2 gets
  // A.2; the others have no route and wait at their starts.
  Setup s;
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0},
                  {"name": "B", "capabilities": ["y"], "capacity": 0}])";
  s.robots = R"([{"class": "A", "start": "a"}, {"class": "A", "start": "b"},
                 {"class": "B", "start": "c"}])";
  s.spec = "F[0,2] T(0, right, {(x,1)})";
  Scenario sc = s.build();
  auto plans = route_plans(sc, sc.truth, {{0, 2}});
  REQUIRE(plans.size() == 1);
  CHECK(states_of(plans[0].robots[0]) == Timeline{"a", "a", "a"});
  CHECK(states_of(plans[0].robots[1]) == Timeline{"b", "c", "c"});
  CHECK(states_of(plans[0].robots[2]) == Timeline{"c", "c", "c"});
  check_travel_times(sc, plans[0]);
  CHECK(monitor_plan(sc, plans[0], sc.truth).satisfaction == Approx(1));
  // Two robots with x wanted: both A robots go, A.1 arriving at 2.
  s.spec = "F[0,2] T(0, right, {(x,2)})";
  sc = s.build();
  plans = route_plans(sc, sc.truth, {{0, 2}});
  REQUIRE(plans.size() == 1);
  CHECK(states_of(plans[0].robots[0]) == Timeline{"a", "b", "c"});
  CHECK(states_of(plans[0].robots[1]) == Timeline{"b", "c", "c"});
  CHECK(monitor_plan(sc, plans[0], sc.truth).satisfaction == Approx(1));
  // At 1 only A.2 can be there: it goes, A.1 is not sent (it cannot be on
  // time), and the task holds half its capability: 1/2.
  s.spec = "F[0,1] T(0, right, {(x,2)})";
  sc = s.build();
  plans = route_plans(sc, sc.truth, {{0, 1}});
  REQUIRE(plans.size() == 1);
  CHECK(states_of(plans[0].robots[0]) == Timeline{"a", "a"});
  CHECK(states_of(plans[0].robots[1]) == Timeline{"b", "c"});
}

TEST_CASE("routing: pickups on the way, within capacity, loads on the moves",
          "[planner][routing]") {
  // store a - b - depot c; the carrier at a; 3 fuel at a, the depot wants 2
  // by 2. The pickup is at a (the start), then a → b → c: the loads of both
  // moves are min(3 there, 2 wanted, capacity).
  const char* spec = "F[0,2] T(0, depot, {(carry,1)}, {(fuel,2)})";
  for (double capacity : {5.0, 1.0}) {
    INFO("capacity " << capacity);
    const double load = std::min(2.0, capacity);
    const Scenario sc = carry_setup(std::to_string(capacity), kFuelWater,
                                    R"({"fuel": {"a": 3}})", spec)
                            .build();
    const std::vector<Schedule> routes =
        loaded_delivery_routes(sc, sc.truth, {{0, 2}});
    REQUIRE(routes.size() == 1);
    const Plan plan = to_plan(sc, routes[0]);
    CHECK(states_of(plan.robots[0]) == Timeline{"a", "b", "c"});
    const std::vector<Load> loads = loads_of(plan.robots[0], "fuel");
    REQUIRE(loads.size() == 2);
    CHECK(loads[0].t == 0);
    CHECK(loads[0].from == "a");
    CHECK(loads[0].amount == Approx(load));
    CHECK(loads[1].t == 1);
    CHECK(loads[1].to == "c");
    CHECK(loads[1].amount == Approx(load));
    // The same timelines as delivery_routes', without the loads.
    const std::vector<Schedule> bare = delivery_routes(sc, sc.truth, {{0, 2}});
    REQUIRE(bare.size() == 1);
    CHECK(bare[0].robots[0].steps == routes[0].robots[0].steps);
    CHECK(bare[0].robots[0].shipments.empty());
    // The monitor replays the loads: at 2 the depot holds what came.
    const MonitorReport replay = monitor_plan(sc, plan, sc.truth);
    REQUIRE(replay.feasible);
    CHECK(replay.stocks.at(2)(sc.find_resource("fuel"),
                              sc.env.find_state("c")) == Approx(load));
  }
}

TEST_CASE("routing: a span brings every instance's stock by the first start",
          "[planner][routing]") {
  // The task held at 2 and 3 (span 1): (1 + 1)·1 fuel must be at the depot
  // by 2, so the carrier takes 2 of the 3 at a; without the span, 1.
  const Scenario sc =
      carry_setup("5", kFuelWater, R"({"fuel": {"a": 3}})",
                  "F[2,2] G[0,1] T(0, depot, {(carry,1)}, {(fuel,1)})")
          .build();
  REQUIRE(sc.horizon == 3);
  for (int span : {1, 0}) {
    INFO("span " << span);
    const std::vector<Schedule> routes =
        loaded_delivery_routes(sc, sc.truth, {{0, 2}}, {{0, span}});
    REQUIRE(routes.size() == 1);
    const Plan plan = to_plan(sc, routes[0]);
    CHECK(states_of(plan.robots[0]) == Timeline{"a", "b", "c", "c"});
    const std::vector<Load> loads = loads_of(plan.robots[0], "fuel");
    REQUIRE(loads.size() == 2);
    CHECK(loads[1].amount == Approx(span + 1));
    CHECK(monitor_plan(sc, plan, sc.truth).feasible);
  }
}

TEST_CASE("routing: a courier takes the pickup of another robot",
          "[planner][routing]") {
  // The line (every state can wait); X.1 at c, X.2 at b, capacity 2; 2 fuel
  // at a; right wants x and the 2 fuel by 4. The greedy sends X.1 (0 steps
  // from c) to the task and gives the pickup to X.2: b → a → c takes 3
  // (score 1/(1 + 3)), X.1's c → a → c 4 (score 1/(1 + 4)).
  Setup s;
  s.resources = R"([{"name": "fuel", "divisible": true}])";
  s.classes = R"([{"name": "X", "capabilities": ["x"], "capacity": 2}])";
  s.robots = R"([{"class": "X", "start": "c"}, {"class": "X", "start": "b"}])";
  s.truth = R"({"fuel": {"a": 2}})";
  s.spec = "F[0,4] T(0, right, {(x,1)}, {(fuel,2)})";
  const Scenario sc = s.build();
  const std::vector<Schedule> greedy = delivery_routes(sc, sc.truth, {{0, 4}});
  REQUIRE(greedy.size() == 1);
  const Plan g = to_plan(sc, greedy[0]);
  CHECK(states_of(g.robots[0]) == Timeline{"c", "c", "c", "c", "c"});
  CHECK(states_of(g.robots[1]) == Timeline{"b", "a", "b", "c", "c"});
  // The courier variant: X.1 itself takes the pickup first (c → a → c in
  // 4, on time), so nothing is left for X.2, which waits at b.
  const std::vector<Schedule> couriers = courier_routes(sc, sc.truth, {{0, 4}});
  REQUIRE(couriers.size() == 1);
  const Plan c = to_plan(sc, couriers[0]);
  CHECK(states_of(c.robots[0]) == Timeline{"c", "b", "a", "b", "c"});
  CHECK(states_of(c.robots[1]) == Timeline{"b", "b", "b", "b", "b"});
  check_travel_times(sc, c);
  CHECK(monitor_plan(sc, c, sc.truth).feasible);
  // One step less: c → a → c no longer fits, and there is no courier
  // variant; the greedy's X.2 (3 steps) still makes it.
  s.spec = "F[0,3] T(0, right, {(x,1)}, {(fuel,2)})";
  const Scenario short_sc = s.build();
  CHECK(courier_routes(short_sc, short_sc.truth, {{0, 3}}).empty());
  const std::vector<Schedule> on_time =
      delivery_routes(short_sc, short_sc.truth, {{0, 3}});
  REQUIRE(on_time.size() == 1);
  CHECK(states_of(to_plan(short_sc, on_time[0]).robots[1]) ==
        Timeline{"b", "a", "b", "c"});
}

TEST_CASE("routing: one variant per task first, each of them feasible",
          "[planner][routing]") {
  // Two tasks: the greedy's variants are all tasks equal, then each task
  // first (3 plans). One robot at b, tasks at a and at c at 1: it can serve
  // one; the equal variant serves the first slot (left), "right first"
  // sends it to c.
  Setup s;
  s.robots = R"([{"class": "A", "start": "b"}])";
  s.spec = "F[0,1] T(0, left, {(x,1)}) && F[0,1] T(0, right, {(x,1)})";
  const Scenario sc = s.build();
  auto plans = route_plans(sc, sc.truth, {{0, 1}, {1, 1}});
  REQUIRE(plans.size() == 3);
  CHECK(states_of(plans[0].robots[0]) == Timeline{"b", "a"});
  CHECK(states_of(plans[1].robots[0]) == Timeline{"b", "a"});
  CHECK(states_of(plans[2].robots[0]) == Timeline{"b", "c"});
  for (const Plan& p : plans) {
    check_travel_times(sc, p);
    CHECK(monitor_plan(sc, p, sc.truth).satisfaction == Approx(0.5));
  }
}
