// Exchange states (docs/formulation.md section 4, "Exchange
// states"): the monitor's rule and the executor's clamp.
#include <algorithm>
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "catlas/execution.hpp"
#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;

namespace {

// a (base) - b (mid) - c (site), weight-1 edges both ways and self-loops;
// one robot A.1 (capacity 20) at a; h1 divisible, 5 at a and 5 at b; only
// a and c are exchange states.
Scenario line(
    const std::string& truth = R"({"h1": {"a": 5, "b": 5}})",
    const std::string& spec = "F[0,3] T(0, site, {(x,1)}, {(h1,5)})") {
  return parse_scenario(
      R"({"environment": {"states": [{"id": "a", "labels": ["base"]},
          {"id": "b", "labels": ["mid"]}, {"id": "c", "labels": ["site"]}],
          "edges": [{"from": "a", "to": "a", "weight": 1},
                    {"from": "b", "to": "b", "weight": 1},
                    {"from": "c", "to": "c", "weight": 1},
                    {"from": "a", "to": "b", "weight": 1},
                    {"from": "b", "to": "a", "weight": 1},
                    {"from": "b", "to": "c", "weight": 1},
                    {"from": "c", "to": "b", "weight": 1}]},
        "resources": [{"name": "h1", "divisible": true}],
        "classes": [{"name": "A", "capabilities": ["x"], "capacity": 20}],
        "robots": [{"class": "A", "start": "a"}],
        "truth": )" +
          truth + R"(, "specification": ")" + spec + R"(",
        "exchange": {"states": ["a"], "labels": ["site"]}})",
      "<exchange-test>");
}

Plan one_robot(std::vector<std::string> states, std::vector<Carry> carry,
               std::vector<Claim> claims = {}) {
  Plan p;
  p.horizon = static_cast<int>(states.size()) - 1;
  RobotPlan r;
  r.id = "A.1";
  r.cls = "A";
  r.start = states.front();
  for (const auto& q : states) r.timeline.push_back(PlanStep::at(q));
  r.carry = std::move(carry);
  p.robots.push_back(std::move(r));
  p.claims = std::move(claims);
  return p;
}

Carry carry(int t, const std::string& from, const std::string& to,
            double amount) {
  return Carry{t, from, to, {{"h1", amount}}};
}

std::vector<std::string> ids(const MonitorReport& r) {
  std::vector<std::string> out;
  for (const auto& v : r.violations) out.push_back(v.id);
  return out;
}

}  // namespace

TEST_CASE("exchange: a load passes a non-exchange state unchanged",
          "[monitor][exchange]") {
  const Scenario sc = line();
  REQUIRE(sc.exchange_restricted());
  CHECK(sc.exchanges_at(0));
  CHECK_FALSE(sc.exchanges_at(1));
  CHECK(sc.exchanges_at(2));
  // a -> b -> c with the 5 of a; b's own 5 stays where it is.
  const Plan p =
      one_robot({"a", "b", "c", "c"},
                {carry(0, "a", "b", 5), carry(1, "b", "c", 5)}, {{0, 2, 1.0}});
  const MonitorReport r = monitor_plan(sc, p, sc.truth);
  CHECK(r.feasible);
  CHECK(r.satisfaction == Approx(1));
  CHECK(r.stocks[2](0, 1) == Approx(5));  // b keeps its stock
  CHECK(r.stocks[1](0, 1) == Approx(5));  // the load is not stock at b
  CHECK(r.stocks[2](0, 2) == Approx(5));  // and becomes stock at c
}

TEST_CASE("exchange: picking up at a non-exchange state is a violation",
          "[monitor][exchange]") {
  const Scenario sc = line();
  // Takes b's 5 on top of the 5 it brought.
  const Plan p = one_robot({"a", "b", "c", "c"},
                           {carry(0, "a", "b", 5), carry(1, "b", "c", 10)});
  const MonitorReport r = monitor_plan(sc, p, sc.truth);
  REQUIRE(ids(r) == std::vector<std::string>{"monitor.exchange_state"});
  CHECK(r.violations[0].robot == "A.1");
  CHECK(r.violations[0].t == 1);
  CHECK(r.violations[0].message.find("leaves b with 10 h1 but brought 5 h1") !=
        std::string::npos);
  // Only what it brought arrives at c.
  CHECK(r.stocks[2](0, 2) == Approx(5));
  CHECK(r.stocks[2](0, 1) == Approx(5));
  // A pickup from b's stock alone, without a load, too.
  const Plan q = one_robot({"a", "b", "c", "c"}, {carry(1, "b", "c", 5)});
  CHECK(ids(monitor_plan(sc, q, sc.truth)) ==
        std::vector<std::string>{"monitor.exchange_state"});
}

TEST_CASE("exchange: a load cannot stop at a non-exchange state",
          "[monitor][exchange]") {
  const Scenario sc =
      line(R"({"h1": {"a": 5}})", "F[0,3] T(0, mid, {}, {(h1,5)})");
  // Drops its 5 at b and waits there: the load never becomes stock at b.
  const Plan p =
      one_robot({"a", "b", "b", "b"}, {carry(0, "a", "b", 5)}, {{0, 1, 1.0}});
  const MonitorReport r = monitor_plan(sc, p, sc.truth);
  // The claim asks for stock b does not have (monitor.claim), and the load
  // stopped at b.
  const auto found = ids(r);
  CHECK(std::count(found.begin(), found.end(), "monitor.exchange_state") == 1);
  CHECK(std::count(found.begin(), found.end(), "monitor.claim") ==
        static_cast<long>(found.size()) - 1);
  const Violation& v = r.violations.back();
  CHECK(v.id == "monitor.exchange_state");
  CHECK(v.t == 1);
  CHECK(v.message.find("brings 5 h1 to b") != std::string::npos);
  CHECK(r.satisfaction == Approx(0));
  // Arriving at K with a load is the end of the plan, not a drop.
  const Plan end = one_robot({"a", "a", "a", "b"}, {carry(2, "a", "b", 5)});
  CHECK(monitor_plan(sc, end, sc.truth).feasible);
}

TEST_CASE("exchange: the executor picks up nothing at a non-exchange state",
          "[execution][exchange]") {
  const Scenario sc = line(R"({"h1": {"a": 3, "b": 5}})");
  // Planned on 5 at a: the truth has 3, so 3 go on from b (the 5 lying at b
  // are not taken, whatever the plan asks there).
  const Plan p =
      one_robot({"a", "b", "c", "c"},
                {carry(0, "a", "b", 5), carry(1, "b", "c", 5)}, {{0, 2, 1.0}});
  const Execution ex = execute_plan(sc, p);
  CHECK(ex.report.feasible);
  REQUIRE(ex.executed.robots[0].carry.size() == 2);
  CHECK(ex.executed.robots[0].carry[1].amounts.at("h1") == Approx(3));
  CHECK(ex.report.stocks[2](0, 2) == Approx(3));
  CHECK(ex.report.stocks[2](0, 1) == Approx(5));
  // Capability 1, resource predicate 0 (3 < 5): the claim counts 1/2.
  CHECK(ex.report.satisfaction == Approx(0.5));
}

TEST_CASE("exchange: the executor refuses a plan that drops a load",
          "[execution][exchange]") {
  const Scenario sc =
      line(R"({"h1": {"a": 5}})", "F[0,3] T(0, mid, {}, {(h1,5)})");
  // Puts its 5 down at b (not an exchange state): the plan breaks the rule
  // whatever the truth, so there is no executed plan the monitor accepts.
  const Plan p = one_robot({"a", "b", "b", "b"}, {carry(0, "a", "b", 5)});
  CHECK_THROWS_AS(execute_plan(sc, p), InternalError);
}
