#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;

namespace {

// A tiny scenario; every part is JSON text. By default: a (base) and
// b (site) with self-loops and weight-1 edges both ways, one robot A.1 of
// class A (capability x, capacity 20) at a, resource h1 (divisible).
struct Setup {
  std::string states =
      R"([{"id": "a", "labels": ["base"]}, {"id": "b", "labels": ["site"]}])";
  std::string edges = R"([{"from": "a", "to": "a", "weight": 1},
                          {"from": "b", "to": "b", "weight": 1},
                          {"from": "a", "to": "b", "weight": 1},
                          {"from": "b", "to": "a", "weight": 1}])";
  std::string resources = R"([{"name": "h1", "divisible": true}])";
  std::string classes =
      R"([{"name": "A", "capabilities": ["x"], "capacity": 20}])";
  std::string robots = R"([{"class": "A", "start": "a", "count": 1}])";
  std::string truth = "{}";
  std::string spec;

  Scenario build() const {
    return parse_scenario(
        R"({"name": "monitor-test", "environment": {"states": )" + states +
            R"(, "edges": )" + edges + R"(}, "resources": )" + resources +
            R"(, "classes": )" + classes + R"(, "robots": )" + robots +
            R"(, "truth": )" + truth + R"(, "specification": ")" + spec +
            R"("})",
        "<monitor-test>");
  }
};

// Timeline entries: "q" is the state q, "u>v" the edge (u, v).
RobotPlan robot(const std::string& id, const std::vector<std::string>& entries,
                std::vector<Carry> carry = {}) {
  RobotPlan r;
  r.id = id;
  r.cls = id.substr(0, id.find('.'));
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

Plan plan(int horizon, std::vector<RobotPlan> robots,
          std::vector<Claim> claims = {}) {
  Plan p;
  p.horizon = horizon;
  p.robots = std::move(robots);
  p.claims = std::move(claims);
  return p;
}

MonitorReport check(const Scenario& s, const Plan& p) {
  return monitor_plan(s, p, s.truth);
}

std::vector<std::string> ids(const MonitorReport& r) {
  std::vector<std::string> out;
  for (const auto& v : r.violations) out.push_back(v.id);
  return out;
}

using Ids = std::vector<std::string>;

}  // namespace

TEST_CASE("F window takes the best partial task instance", "[monitor]") {
  Setup setup;
  setup.spec = "F[0,2] T(1, site, {(x,1)})";  // K = 3
  Scenario s = setup.build();
  REQUIRE(s.horizon == 3);
  // At b from t=3 only: the instance at t=2 sees [a, b] -> 1/2; t=0,1 -> 0.
  MonitorReport r = check(s, plan(3, {robot("A.1", {"a", "a", "a", "b"})}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == Approx(0.5));
  CHECK_FALSE(r.satisfied);
  // At b from t=2: the instance at t=2 holds throughout.
  r = check(s, plan(3, {robot("A.1", {"a", "a", "b", "b"})}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == Approx(1.0));
  CHECK(r.satisfied);
}

TEST_CASE("G window averages its samples", "[monitor]") {
  Setup setup;
  setup.robots = R"([{"class": "A", "start": "b", "count": 1}])";
  setup.spec = "G[0,2] T(0, site, {(x,1)})";
  Scenario s = setup.build();
  // b, a, b: the samples at t = 0, 1, 2 are 1, 0, 1.
  MonitorReport r = check(s, plan(2, {robot("A.1", {"b", "a", "b"})}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == Approx(2.0 / 3.0));
}

TEST_CASE("conjunction is the mean and disjunction the max", "[monitor]") {
  Setup setup;
  setup.spec = "T(0, site, {(x,1)}) && T(0, base, {(x,1)})";
  Scenario s = setup.build();
  CHECK(check(s, plan(0, {robot("A.1", {"a"})})).satisfaction == Approx(0.5));

  setup.robots = R"([{"class": "A", "start": "b", "count": 1}])";
  setup.spec = "G[0,2] T(0, site, {(x,1)}) || G[0,2] T(0, base, {(x,1)})";
  s = setup.build();
  // b, a, b: site 2/3, base 1/3.
  MonitorReport r = check(s, plan(2, {robot("A.1", {"b", "a", "b"})}));
  CHECK(r.satisfaction == Approx(2.0 / 3.0));

  // Grouping matters with means: (P && Q) && R != P && Q && R.
  setup.robots = R"([{"class": "A", "start": "a", "count": 1}])";
  setup.spec =
      "(T(0, site, {(x,1)}) && T(0, base, {(x,1)})) && T(0, base, {(x,1)})";
  CHECK(check(setup.build(), plan(0, {robot("A.1", {"a"})})).satisfaction ==
        Approx(0.75));
  setup.spec =
      "T(0, site, {(x,1)}) && T(0, base, {(x,1)}) && T(0, base, {(x,1)})";
  CHECK(check(setup.build(), plan(0, {robot("A.1", {"a"})})).satisfaction ==
        Approx(2.0 / 3.0));
}

TEST_CASE("until combines the right value and the mean of the left",
          "[monitor]") {
  Setup setup;
  setup.states = R"([{"id": "a", "labels": ["base"]}, {"id": "m", "labels": []},
                     {"id": "b", "labels": ["site"]}])";
  setup.edges = R"([{"from": "a", "to": "m", "weight": 1},
                    {"from": "m", "to": "m", "weight": 1},
                    {"from": "m", "to": "b", "weight": 1}])";
  setup.spec = "T(0, base, {(x,1)}) U[1,3] T(0, site, {(x,1)})";  // K = 3
  Scenario s = setup.build();
  // a, m, m, b: z1 = 1, 0, 0, 0 and z2 = 0, 0, 0, 1. Over t' = 1, 2, 3:
  // ½(0 + 1) = 0.5, ½(0 + 1/2) = 0.25, ½(1 + 1/3) = 2/3.
  MonitorReport r = check(s, plan(3, {robot("A.1", {"a", "m", "m", "b"})}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == Approx(2.0 / 3.0));
  // With a = 0 the instant t' = t has an empty left mean, which counts 1:
  // at m throughout, z1 = z2 = 0, and t' = 0 gives ½(0 + 1).
  setup.robots = R"([{"class": "A", "start": "m", "count": 1}])";
  setup.spec = "T(0, base, {(x,1)}) U[0,1] T(0, site, {(x,1)})";
  r = check(setup.build(), plan(1, {robot("A.1", {"m", "m"})}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == Approx(0.5));
}

TEST_CASE("a region needs the robots at every one of its states", "[monitor]") {
  Setup setup;
  setup.states =
      R"([{"id": "a", "labels": ["site"]}, {"id": "b", "labels": ["site"]},
                     {"id": "c", "labels": []}])";
  setup.edges = R"([{"from": "a", "to": "a", "weight": 1},
                    {"from": "b", "to": "b", "weight": 1},
                    {"from": "c", "to": "b", "weight": 1}])";
  setup.robots = R"([{"class": "A", "start": "a", "count": 1},
                     {"class": "A", "start": "c", "count": 1}])";
  setup.spec = "G[0,1] T(0, site, {(x,1)})";
  Scenario s = setup.build();
  // t=0: b lacks a robot -> 0; t=1: both states covered -> 1.
  MonitorReport r =
      check(s, plan(1, {robot("A.1", {"a", "a"}), robot("A.2", {"c", "b"})}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == Approx(0.5));
}

TEST_CASE("resources carried to the region and claimed give credit",
          "[monitor]") {
  Setup setup;
  setup.edges = R"([{"from": "a", "to": "a", "weight": 1},
                    {"from": "b", "to": "b", "weight": 1},
                    {"from": "a", "to": "b", "weight": 2}])";
  setup.truth = R"({"h1": {"a": 10}})";
  setup.spec = "F[0,3] T(0, site, {(x,1)}, {(h1,10)})";  // K = 3
  Scenario s = setup.build();
  const std::vector<std::string> route{"a", "a>b", "b", "b"};
  const Carry all{0, "a", "b", {{"h1", 10}}};

  SECTION("claimed at arrival") {
    MonitorReport r =
        check(s, plan(3, {robot("A.1", route, {all})}, {Claim{0, 2, 1.0}}));
    CHECK(r.feasible);
    CHECK(r.satisfaction == Approx(1.0));
    REQUIRE(r.claim_credit.size() == 1);
    CHECK(r.claim_credit[0] == Approx(1.0));
    REQUIRE(r.stocks.size() == 4);
    CHECK(r.stocks[0](0, 0) == 10);  // at a before the pickup
    CHECK(r.stocks[1](0, 0) == 0);   // on the edge at t=1
    CHECK(r.stocks[1](0, 1) == 0);
    CHECK(r.stocks[2](0, 1) == 10);  // arrived at t = 0 + W = 2
    CHECK(r.stocks[3](0, 1) == 0);   // consumed by the claim
  }
  SECTION("without a claim a resource task counts 0") {
    MonitorReport r = check(s, plan(3, {robot("A.1", route, {all})}));
    CHECK(r.feasible);
    CHECK(r.satisfaction == 0);
    CHECK(r.stocks[3](0, 1) == 10);
  }
  SECTION("claimed before the robot arrives") {
    MonitorReport r =
        check(s, plan(3, {robot("A.1", route, {all})}, {Claim{0, 1, 1.0}}));
    CHECK_FALSE(r.feasible);
    CHECK(ids(r) == Ids{"monitor.claim", "monitor.claim"});
    CHECK(r.claim_credit[0] == 0);
    CHECK(r.satisfaction == 0);
  }
  SECTION("half the amount pays half the credit") {
    const Carry half{0, "a", "b", {{"h1", 5}}};
    MonitorReport r =
        check(s, plan(3, {robot("A.1", route, {half})}, {Claim{0, 2, 0.5}}));
    CHECK(r.feasible);
    // predicates: capability 1, h1 0 -> 1/2; the stock pays 5/10.
    CHECK(r.satisfaction == Approx(0.5));
    CHECK(r.stocks[3](0, 1) == Approx(0.0));
    // Claiming all of it is above both the predicates and the stock.
    r = check(s, plan(3, {robot("A.1", route, {half})}, {Claim{0, 2, 1.0}}));
    CHECK(ids(r) == Ids{"monitor.claim", "monitor.claim"});
    CHECK(r.claim_credit[0] == Approx(0.5));
    CHECK(r.satisfaction == Approx(0.5));
  }
}

TEST_CASE("claims are paid in task-id order and may exceed the stock",
          "[monitor]") {
  Setup setup;
  setup.truth = R"({"h1": {"b": 10}})";
  setup.spec =
      "F[0,1] T(0, site, {(x,1)}, {(h1,10)}) && F[0,1] T(0, site, {}, "
      "{(h1,10)})";
  Scenario s = setup.build();
  // Both predicates see 10 at b at t=1; task 0 is paid first and empties b.
  Plan p =
      plan(1, {robot("A.1", {"a", "b"})}, {Claim{1, 1, 1.0}, Claim{0, 1, 1.0}});
  MonitorReport r = check(s, p);
  CHECK_FALSE(r.feasible);
  REQUIRE(r.violations.size() == 1);
  CHECK(r.violations[0].id == "monitor.claim");
  CHECK(r.violations[0].t == 1);
  CHECK(r.claim_credit == std::vector<double>{0.0, 1.0});
  CHECK(r.satisfaction == Approx(0.5));
}

TEST_CASE("claims must name a task instance with a credit in [0,1]",
          "[monitor]") {
  Setup setup;
  setup.spec = "F[0,2] T(1, site, {(x,1)})";  // K = 3
  Scenario s = setup.build();
  Plan p = plan(3, {robot("A.1", {"a", "b", "b", "b"})},
                {Claim{3, 1, 1.0}, Claim{0, 3, 1.0}, Claim{0, -1, 1.0},
                 Claim{0, 1, 1.5}, Claim{0, 1, 1.0}, Claim{0, 1, 1.0}});
  MonitorReport r = check(s, p);
  CHECK(ids(r) == Ids{"monitor.claim_task", "monitor.claim_time",
                      "monitor.claim_time", "monitor.claim_credit",
                      "monitor.claim_duplicate"});
  // A task without resources counts its predicates, claim or not.
  CHECK(r.satisfaction == Approx(1.0));
  CHECK(r.claim_credit[4] == Approx(1.0));
  // Claiming more than the predicates give is a violation even so.
  r = check(s,
            plan(3, {robot("A.1", {"a", "a", "a", "a"})}, {Claim{0, 1, 1.0}}));
  CHECK(ids(r) == Ids{"monitor.claim"});
  CHECK(r.satisfaction == 0);
}

TEST_CASE("infeasible timelines are reported with robot and time",
          "[monitor]") {
  Setup setup;
  setup.states = R"([{"id": "a", "labels": []}, {"id": "b", "labels": []},
                     {"id": "c", "labels": []}])";
  setup.edges = R"([{"from": "a", "to": "a", "weight": 1},
                    {"from": "a", "to": "b", "weight": 2},
                    {"from": "b", "to": "c", "weight": 1}])";
  setup.spec = "F[0,2] true";  // K = 2
  Scenario s = setup.build();
  REQUIRE(s.horizon == 2);
  auto only = [&](const std::vector<std::string>& tl) {
    MonitorReport r = check(s, plan(2, {robot("A.1", tl)}));
    CHECK_FALSE(r.feasible);
    REQUIRE(r.violations.size() == 1);
    CHECK(r.violations[0].robot == "A.1");
    return r.violations[0];
  };

  CHECK(check(s, plan(2, {robot("A.1", {"a", "a>b", "b"})})).feasible);
  Violation v = only({"a", "a", "c"});  // no edge (a, c)
  CHECK(v.id == "monitor.no_edge");
  CHECK(v.t == 1);
  v = only({"a", "a", "b"});  // weight 2 taken in one step
  CHECK(v.id == "monitor.travel_time");
  CHECK(v.t == 1);
  v = only({"a", "b>c", "c"});  // on an edge that starts elsewhere
  CHECK(v.id == "monitor.edge_mismatch");
  CHECK(v.t == 1);
  v = only({"a", "a>b", "c"});  // leaves (a, b) for c
  CHECK(v.id == "monitor.edge_mismatch");
  CHECK(v.t == 2);
  v = only({"a", "a>b", "a>b"});
  CHECK(v.id == "monitor.timeline_end");
  CHECK(v.t == 2);

  MonitorReport r =
      check(s, plan(2, {robot("A.1", {"a", "a>b", "b"}), robot("A.2", {"a"})}));
  CHECK(ids(r) == Ids{"monitor.unknown_robot"});

  setup.robots = R"([{"class": "A", "start": "b", "count": 1}])";
  s = setup.build();
  v = only({"b", "b", "c"});
  CHECK(v.id == "monitor.no_self_loop");
  CHECK(v.t == 0);
  v = only({"b", "b>c", "c"});  // weight-1 move shown as an edge entry
  CHECK(v.id == "monitor.travel_time");
  CHECK(v.t == 0);
  v = only({"b", "c", "x"});
  CHECK(v.id == "monitor.unknown_state");
  CHECK(v.t == 2);
}

TEST_CASE("robots must match the scenario one to one", "[monitor]") {
  Setup setup;
  setup.robots = R"([{"class": "A", "start": "a", "count": 2}])";
  setup.spec = "F[0,1] true";
  Scenario s = setup.build();
  Plan p = plan(2, {robot("A.1", {"b", "b"}), robot("A.1", {"a", "a"})});
  p.robots[0].cls = "B";
  MonitorReport r = check(s, p);
  CHECK(ids(r) == Ids{"monitor.horizon", "monitor.duplicate_robot",
                      "monitor.robot_class", "monitor.robot_start",
                      "monitor.timeline_start", "monitor.missing_robot"});
  r = check(s, plan(1, {robot("A.1", {"a", "a", "a"}), robot("A.2", {"a"})}));
  CHECK(ids(r) == Ids{"monitor.timeline_length", "monitor.timeline_length"});
}

TEST_CASE("carries must follow a departure of the robot", "[monitor]") {
  Setup setup;
  setup.truth = R"({"h1": {"a": 10}})";
  setup.spec = "F[0,2] true";
  Scenario s = setup.build();
  const std::vector<std::string> tl{"a", "a", "b"};
  auto carry_ids = [&](Carry c) {
    return ids(check(s, plan(2, {robot("A.1", tl, {std::move(c)})})));
  };
  CHECK(carry_ids(Carry{1, "a", "b", {{"h1", 1}}}).empty());
  CHECK(carry_ids(Carry{0, "a", "b", {{"h1", 1}}}) ==
        Ids{"monitor.carry_departure"});
  CHECK(carry_ids(Carry{0, "a", "a", {{"h1", 1}}}) ==
        Ids{"monitor.carry_self_loop"});
  CHECK(carry_ids(Carry{1, "a", "z", {{"h1", 1}}}) ==
        Ids{"monitor.unknown_state"});
  CHECK(carry_ids(Carry{1, "a", "b", {{"h9", 1}}}) ==
        Ids{"monitor.unknown_resource"});
  CHECK(carry_ids(Carry{1, "a", "b", {{"h1", -1}}}) ==
        Ids{"monitor.carry_amount"});
}

TEST_CASE("capacity is checked uniformly or per resource", "[monitor]") {
  Setup setup;
  setup.resources =
      R"([{"name": "h1", "divisible": true}, {"name": "h2", "divisible": true}])";
  setup.truth = R"({"h1": {"a": 10}, "h2": {"a": 10}})";
  setup.spec = "F[0,1] true";
  const std::vector<std::string> tl{"a", "b"};
  const Carry load{0, "a", "b", {{"h1", 3}, {"h2", 3}}};

  setup.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 6}])";
  CHECK(check(setup.build(), plan(1, {robot("A.1", tl, {load})})).feasible);
  setup.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 5}])";
  MonitorReport r = check(setup.build(), plan(1, {robot("A.1", tl, {load})}));
  REQUIRE(ids(r) == Ids{"monitor.capacity"});
  CHECK(r.violations[0].robot == "A.1");
  CHECK(r.violations[0].t == 0);

  setup.classes = R"([{"name": "A", "capabilities": ["x"],
                       "capacity": {"h1": 3, "h2": 2}}])";
  r = check(setup.build(), plan(1, {robot("A.1", tl, {load})}));
  REQUIRE(ids(r) == Ids{"monitor.capacity"});
  CHECK(r.violations[0].message.find("h2") != std::string::npos);
  setup.classes = R"([{"name": "A", "capabilities": ["x"],
                       "capacity": {"h1": 3, "h2": 3}}])";
  CHECK(check(setup.build(), plan(1, {robot("A.1", tl, {load})})).feasible);
}

TEST_CASE("nothing is picked up that is not there", "[monitor]") {
  Setup setup;
  setup.robots = R"([{"class": "A", "start": "a", "count": 2}])";
  setup.truth = R"({"h1": {"a": 5}})";
  setup.spec = "F[0,1] true";
  Scenario s = setup.build();
  // A.1 takes 4, then A.2 asks for 4 of the 1 left.
  MonitorReport r = check(
      s,
      plan(1, {robot("A.1", {"a", "b"}, {Carry{0, "a", "b", {{"h1", 4}}}}),
               robot("A.2", {"a", "b"}, {Carry{0, "a", "b", {{"h1", 4}}}})}));
  REQUIRE(ids(r) == Ids{"monitor.overdraw"});
  CHECK(r.violations[0].robot == "A.2");
  CHECK(r.violations[0].t == 0);
  CHECK(r.stocks[1](0, 1) == Approx(5.0));  // only what was there arrives
  CHECK(r.stocks[1](0, 0) == Approx(0.0));
}

TEST_CASE("indivisible resources move in whole units", "[monitor]") {
  Setup setup;
  setup.resources = R"([{"name": "rock", "divisible": false}])";
  setup.truth = R"({"rock": {"a": 5}})";
  setup.spec = "F[0,1] true";
  Scenario s = setup.build();
  auto with = [&](double amount) {
    return check(s, plan(1, {robot("A.1", {"a", "b"},
                                   {Carry{0, "a", "b", {{"rock", amount}}}})}));
  };
  CHECK(with(2).feasible);
  MonitorReport r = with(2.5);
  CHECK(ids(r) == Ids{"monitor.indivisible"});
  CHECK(r.violations[0].t == 0);
}

TEST_CASE("declared stocks and the truth can disagree", "[monitor]") {
  Setup setup;
  setup.truth = R"({"h1": {"a": 4}})";
  setup.spec = "F[0,2] T(0, site, {(x,1)}, {(h1,10)})";
  Scenario s = setup.build();
  Plan p = plan(
      2, {robot("A.1", {"a", "b", "b"}, {Carry{0, "a", "b", {{"h1", 10}}}})},
      {Claim{0, 1, 1.0}});
  p.stocks["h1"]["a"] = 10;
  Eigen::MatrixXd declared = declared_stocks(s, p);
  CHECK(declared(0, 0) == 10);
  CHECK(declared(0, 1) == 0);

  MonitorReport believed = monitor_plan(s, p, declared);
  CHECK(believed.feasible);
  CHECK(believed.satisfaction == Approx(1.0));

  // On the truth only 4 arrive: predicates 1/2 (h1 fails), the stock pays
  // 4/10, so the claim counts 0.4.
  MonitorReport real = monitor_plan(s, p, s.truth);
  CHECK(ids(real) == Ids{"monitor.overdraw", "monitor.claim", "monitor.claim"});
  CHECK(real.claim_credit[0] == Approx(0.4));
  CHECK(real.satisfaction == Approx(0.4));
}

TEST_CASE("declared stocks must name known resources and states", "[monitor]") {
  Setup setup;
  setup.spec = "true";
  Scenario s = setup.build();
  Plan p = plan(0, {robot("A.1", {"a"})});
  p.stocks["h1"]["zz"] = 1;
  p.stocks["h7"]["a"] = 1;
  try {
    declared_stocks(s, p);
    FAIL("expected InputError");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 2);
    CHECK(e.id() == "plan.stocks");
    CHECK(e.diagnostics()[0].location.json_path == "/stocks/h1/zz");
    CHECK(e.diagnostics()[1].location.json_path == "/stocks/h7");
  }
  MonitorReport r = check(s, p);
  CHECK(ids(r) == Ids{"monitor.stocks", "monitor.stocks"});
  CHECK(r.satisfaction == 1);
}

TEST_CASE("long horizons with nested windows evaluate quickly", "[monitor]") {
  Setup setup;
  setup.spec = "F[0,40] G[0,30] F[0,30] T(1, site, {(x,1)})";  // K = 101
  Scenario s = setup.build();
  REQUIRE(s.horizon == 101);
  // At a until t = 89, at b from t = 90. f(s) = F[0,30] T at s is 1 for
  // s >= 60, 1/2 for s = 59 (the instance at 89 sees a, b) and 0 below; the
  // best G window starts at 40: (1/2 + 11) / 31.
  std::vector<std::string> tl(102, "b");
  for (int k = 0; k < 90; ++k) tl[k] = "a";
  MonitorReport r = check(s, plan(101, {robot("A.1", tl)}));
  CHECK(r.feasible);
  CHECK(r.satisfaction == Approx(11.5 / 31));
}

TEST_CASE("violations print robot, time and id", "[monitor]") {
  Violation v{"monitor.no_edge", "A.1", 3, "moves from a to c"};
  CHECK(v.to_string() == "robot A.1, t=3: moves from a to c [monitor.no_edge]");
  CHECK(Violation{"monitor.horizon", "", -1, "differs"}.to_string() ==
        "differs [monitor.horizon]");
}
