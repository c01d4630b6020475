// The monitor with travel uncertainty: moves that take a duration
// of the edge's distribution, a robot still on an edge at K, robots that
// broke down.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;

namespace {

// a (base) -> b (site): weight 2, durations 2 or 4; b -> a weight 1; waits
// at both. One robot A.1 (capability x, capacity 20) at a, 6 units of h at
// a. The task: a robot at the site at 5, 6 or 7 (K = 7).
Scenario scenario(const std::string& extra_class = "") {
  return parse_scenario(
      R"J({"environment": {"states": [{"id": "a", "labels": ["base"]},
                                     {"id": "b", "labels": ["site"]}],
          "edges": [{"from": "a", "to": "a", "weight": 1},
                    {"from": "b", "to": "b", "weight": 1},
                    {"from": "a", "to": "b", "weight": 2,
                     "durations": [{"steps": 2, "p": 0.5}, {"steps": 4, "p": 0.5}]},
                    {"from": "b", "to": "a", "weight": 1}]},
          "resources": [{"name": "h", "divisible": true}],
          "classes": [{"name": "A", "capabilities": ["x"], "capacity": 20)J" +
          extra_class + R"J(}],
          "robots": [{"class": "A", "start": "a"}],
          "truth": {"h": {"a": 6}},
          "specification": "F[5,7] T(0, site, {(x,1)}, {})"})J",
      "travel.json");
}

RobotPlan robot(const std::vector<std::string>& entries,
                std::vector<Carry> carry = {}) {
  RobotPlan r;
  r.id = "A.1";
  r.cls = "A";
  r.start = entries.front();
  for (const auto& e : entries) {
    auto arrow = e.find('>');
    r.timeline.push_back(
        arrow == std::string::npos
            ? PlanStep::at(e)
            : PlanStep::edge(e.substr(0, arrow), e.substr(arrow + 1)));
  }
  r.carry = std::move(carry);
  return r;
}

MonitorReport check(const Scenario& s, const RobotPlan& r) {
  Plan p;
  p.horizon = s.horizon;
  p.robots = {r};
  return monitor_plan(s, p, s.truth);
}

std::vector<std::string> ids(const MonitorReport& r) {
  std::vector<std::string> out;
  for (const auto& v : r.violations) out.push_back(v.id);
  return out;
}

using Ids = std::vector<std::string>;

}  // namespace

TEST_CASE("a move may take any duration of its edge's distribution",
          "[monitor][travel]") {
  const Scenario s = scenario();
  REQUIRE(s.horizon == 7);
  // 2 steps (the weight and a duration), 4 steps (a duration).
  MonitorReport r = check(s, robot({"a", "a", "a", "a>b", "b", "b", "b", "b"}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == 1);
  r = check(s, robot({"a", "a>b", "a>b", "a>b", "b", "b", "b", "b"}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == 1);
  // 3 steps is not a duration of the edge: the message lists them.
  r = check(s, robot({"a", "a>b", "a>b", "b", "b", "b", "b", "b"}));
  REQUIRE(ids(r) == Ids{"monitor.travel_time"});
  CHECK(r.violations[0].message ==
        "takes 3 steps along (a, b) of weight 2 (durations 2 4)");
  // A certain edge keeps its weight.
  r = check(s, robot({"a", "a", "a", "a>b", "b", "b>a", "a", "a"}));
  CHECK(ids(r) == Ids{"monitor.travel_time"});
}

TEST_CASE("a robot may still be on an edge at K", "[monitor][travel]") {
  const Scenario s = scenario();
  // Left at 4: after 3 steps on an edge whose longest duration is 4 it is
  // still travelling at K = 7, and counts at no state then.
  MonitorReport r =
      check(s, robot({"a", "a", "a", "a", "a", "a>b", "a>b", "a>b"}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == 0);
  // After 4 steps it would have arrived.
  r = check(s, robot({"a", "a", "a", "a", "a>b", "a>b", "a>b", "a>b"}));
  CHECK(ids(r) == Ids{"monitor.timeline_end"});
  // What it carries along such a move leaves the stock and arrives nowhere.
  Plan p;
  p.horizon = s.horizon;
  p.robots = {robot({"a", "a", "a", "a", "a", "a>b", "a>b", "a>b"},
                    {Carry{4, "a", "b", {{"h", 5}}}})};
  r = monitor_plan(s, p, s.truth);
  CHECK(r.feasible);
  CHECK(r.stocks[7](0, 0) == Approx(1));
  CHECK(r.stocks[7](0, 1) == 0);
}

TEST_CASE("a robot that broke down stays and counts nowhere",
          "[monitor][travel]") {
  const Scenario s = scenario();
  // At the site from 2; broken down at 4 it counts no more: the task's
  // window 5..7 sees no robot.
  RobotPlan broken = robot({"a", "a>b", "b", "b", "b", "b", "b", "b"});
  CHECK(check(s, broken).satisfaction == 1);
  broken.failed = 4;
  MonitorReport r = check(s, broken);
  CHECK(r.feasible);
  CHECK(r.satisfaction == 0);
  broken.failed = 6;  // still there at 5
  CHECK(check(s, broken).satisfaction == 1);
  // A robot that broke down moves no more.
  RobotPlan moving = robot({"a", "a>b", "b", "b>a", "a", "a", "a", "a"});
  moving.timeline[3] = PlanStep::at("a");  // b -> a, weight 1
  moving.failed = 2;
  r = check(s, moving);
  CHECK(ids(r) == Ids{"monitor.failed"});
  // Broken down on an edge: it stays on it to K, and its load is lost.
  Plan p;
  p.horizon = s.horizon;
  p.robots = {robot({"a", "a>b", "a>b", "a>b", "a>b", "a>b", "a>b", "a>b"},
                    {Carry{0, "a", "b", {{"h", 5}}}})};
  p.robots[0].failed = 2;
  r = monitor_plan(s, p, s.truth);
  CHECK(r.feasible);
  CHECK(r.stocks[7](0, 1) == 0);
  CHECK(r.stocks[7](0, 0) == Approx(1));
  // ... but not after it would have arrived.
  p.robots[0].failed = 5;
  CHECK(ids(monitor_plan(s, p, s.truth)).front() == "monitor.failed");
  // No departure at or after the breakdown.
  p.robots = {robot({"a", "a", "a>b", "a>b", "a>b", "a>b", "a>b", "a>b"},
                    {Carry{1, "a", "b", {{"h", 5}}}})};
  p.robots[0].failed = 1;
  r = monitor_plan(s, p, s.truth);
  CHECK_FALSE(r.feasible);
  // A breakdown after K.
  broken.failed = 9;
  CHECK(ids(check(s, broken)) == Ids{"monitor.failed"});
  // The plan file keeps it.
  Plan file;
  file.horizon = s.horizon;
  broken.failed = 3;
  file.robots = {broken};
  const Plan back = plan_from_json(to_json(file), "back.json");
  REQUIRE(back.robots[0].failed);
  CHECK(*back.robots[0].failed == 3);
  file.robots[0].failed.reset();
  CHECK_FALSE(to_json(file)["robots"][0].contains("failed"));
}
