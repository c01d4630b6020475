#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"
#include "check/replay.hpp"

using namespace catlas;
using namespace catlas::detail;
using check::ClaimStatus;
using check::PickupPolicy;

namespace {

// a (base) <-> b (site), self-loops, weight-1 edges; two robots of class A
// (capability x, capacity 20) at a; h1 divisible, rock as given.
Scenario depot(const std::string& truth, const std::string& spec,
               bool rock_divisible = false) {
  return parse_scenario(
      R"({"name": "replay-test",
          "environment": {
            "states": [{"id": "a", "labels": ["base"]},
                       {"id": "b", "labels": ["site"]}],
            "edges": [{"from": "a", "to": "a", "weight": 1},
                      {"from": "b", "to": "b", "weight": 1},
                      {"from": "a", "to": "b", "weight": 1},
                      {"from": "b", "to": "a", "weight": 1}]},
          "resources": [{"name": "h1", "divisible": true},
                        {"name": "rock", "divisible": )" +
          std::string(rock_divisible ? "true" : "false") + R"(}],
          "classes": [{"name": "A", "capabilities": ["x"], "capacity": 20}],
          "robots": [{"class": "A", "start": "a", "count": 2}],
          "truth": )" +
          truth + R"(, "specification": ")" + spec + R"("})",
      "<replay-test>");
}

RobotPlan robot(const std::string& id, const std::vector<std::string>& states,
                std::vector<Carry> carry = {}) {
  RobotPlan r;
  r.id = id;
  r.cls = "A";
  r.start = states.front();
  for (const auto& q : states) r.timeline.push_back(PlanStep::at(q));
  r.carry = std::move(carry);
  return r;
}

struct Replayed {
  check::ResolvedPlan resolved;
  check::StockReplay replay;
  std::vector<Violation> violations;
};

Replayed replay(const Scenario& s, const Plan& p, PickupPolicy policy) {
  Replayed r;
  r.resolved = check::resolve_plan(s, p, r.violations);
  r.replay = check::replay_stocks(s, r.resolved, s.truth, policy, r.violations);
  return r;
}

std::vector<std::string> ids(const std::vector<Violation>& violations) {
  std::vector<std::string> out;
  for (const Violation& v : violations) out.push_back(v.id);
  return out;
}

}  // namespace

TEST_CASE("strict pickups record overdraws, clamped ones take what is there",
          "[replay]") {
  // 7 of h1 at a; A.1 and A.2 both plan to take 5 to b at t = 0, in
  // scenario robot order whatever the plan's order.
  const Scenario s = depot(R"({"h1": {"a": 7}})", "F[0,2] T(0, site, {(x,1)})");
  Plan p;
  p.horizon = 2;
  p.robots = {robot("A.2", {"a", "b", "b"}, {Carry{0, "a", "b", {{"h1", 5}}}}),
              robot("A.1", {"a", "b", "b"}, {Carry{0, "a", "b", {{"h1", 5}}}})};

  const Replayed strict = replay(s, p, PickupPolicy::kStrict);
  REQUIRE(strict.resolved.shipments.size() == 2);
  CHECK(strict.resolved.plan_robot == std::vector<int>{1, 0});
  CHECK(strict.resolved.shipments[0].robot == 0);  // A.1 picks up first
  CHECK(strict.replay.taken[0][0] == 5);
  CHECK(strict.replay.taken[1][0] == 2);
  CHECK(ids(strict.violations) == std::vector<std::string>{"monitor.overdraw"});
  CHECK(strict.violations[0].robot == "A.2");
  CHECK(strict.replay.signals.stocks[1](0, 1) == 7);  // both arrived at b

  const Replayed clamp = replay(s, p, PickupPolicy::kClamp);
  CHECK(clamp.replay.taken[0][0] == 5);
  CHECK(clamp.replay.taken[1][0] == 2);
  CHECK(clamp.violations.empty());
}

TEST_CASE("clamped pickups of indivisible resources are whole", "[replay]") {
  // 2 rocks at a; the task at a is paid 1/3 of its 3 rocks at t = 0 (half
  // would consume 1.5 rocks, and rocks are indivisible), leaving 1; A.1
  // then plans to take 2 rocks along at t = 1 and gets the one left.
  const char* spec = "F[0,2] T(1, base, {(x,1)}, {(rock,3)})";
  auto run = [&](bool divisible, PickupPolicy policy) {
    const Scenario s = depot(R"({"rock": {"a": 2}})", spec, divisible);
    Plan p;
    p.horizon = 3;
    p.robots = {
        robot("A.1", {"a", "a", "b", "b"}, {Carry{1, "a", "b", {{"rock", 2}}}}),
        robot("A.2", {"a", "a", "a", "a"})};
    p.claims = {Claim{0, 0, 1.0}};
    return replay(s, p, policy);
  };
  const Replayed whole = run(false, PickupPolicy::kClamp);
  CHECK(whole.replay.paid[0] == Approx(1.0 / 3));
  CHECK(whole.replay.taken[0][1] == 1);
  // Only the claim is a problem: it asks for more than it gets.
  CHECK(ids(whole.violations) ==
        std::vector<std::string>{"monitor.claim", "monitor.claim"});
  const Replayed part = run(true, PickupPolicy::kClamp);
  CHECK(part.replay.paid[0] == Approx(0.5));
  CHECK(part.replay.taken[0][1] == Approx(0.5));
  // The monitor pays 0.5 as claimed (and says it is more than the stock and
  // predicates give, and that 1.5 rocks are no whole number), then the
  // pickup of 2 overdraws the 0.5 left.
  const Replayed strict = run(false, PickupPolicy::kStrict);
  CHECK(strict.replay.taken[0][1] == Approx(0.5));
  CHECK(ids(strict.violations) ==
        std::vector<std::string>{"monitor.claim", "monitor.claim",
                                 "monitor.claim_units", "monitor.overdraw"});
}

TEST_CASE("the replay pays a repeated claim nothing", "[replay]") {
  // 10 of h1 at b; the task at b asks for 10 and is claimed at 0.5 twice.
  const Scenario s =
      depot(R"({"h1": {"b": 10}})", "F[0,2] T(0, site, {(x,1)}, {(h1,10)})");
  Plan p;
  p.horizon = 2;
  p.robots = {robot("A.1", {"a", "b", "b"}), robot("A.2", {"a", "a", "a"})};
  p.claims = {Claim{0, 1, 0.5}, Claim{0, 1, 0.5}, Claim{0, 2, 0.5}};
  for (PickupPolicy policy : {PickupPolicy::kStrict, PickupPolicy::kClamp}) {
    const Replayed r = replay(s, p, policy);
    CHECK(r.replay.status == std::vector<ClaimStatus>{ClaimStatus::kCounted,
                                                      ClaimStatus::kDuplicate,
                                                      ClaimStatus::kCounted});
    CHECK(r.replay.paid == std::vector<double>{0.5, 0, 0.5});
    // Consumed once at t = 1 (5 left at t = 2), once more at t = 2.
    CHECK(r.replay.signals.stocks[2](0, 1) == Approx(5));
    CHECK(ids(r.violations) ==
          std::vector<std::string>{"monitor.claim_duplicate"});
  }
}

TEST_CASE("credits outside [0, 1]: strict rejects, clamp clamps", "[replay]") {
  const Scenario s =
      depot(R"({"h1": {"b": 10}})", "F[0,2] T(0, site, {(x,1)}, {(h1,10)})");
  Plan p;
  p.horizon = 2;
  p.robots = {robot("A.1", {"a", "b", "b"}), robot("A.2", {"a", "a", "a"})};
  p.claims = {Claim{0, 1, 1.5}};
  const Replayed strict = replay(s, p, PickupPolicy::kStrict);
  CHECK(strict.replay.status[0] == ClaimStatus::kInvalid);
  CHECK(strict.replay.paid[0] == 0);
  CHECK(ids(strict.violations) ==
        std::vector<std::string>{"monitor.claim_credit"});
  const Replayed clamp = replay(s, p, PickupPolicy::kClamp);
  CHECK(clamp.replay.status[0] == ClaimStatus::kCounted);
  CHECK(clamp.replay.paid[0] == 1);
  CHECK(clamp.violations.empty());
}

TEST_CASE("a task without resources counts its predicates, pays its claim",
          "[replay]") {
  const Scenario s = depot("{}", "F[0,2] T(0, site, {(x,1)})");
  Plan p;
  p.horizon = 2;
  p.robots = {robot("A.1", {"a", "b", "b"}), robot("A.2", {"a", "a", "a"})};
  p.claims = {Claim{0, 1, 0.25}};
  const Replayed r = replay(s, p, PickupPolicy::kStrict);
  CHECK(r.replay.paid[0] == 0.25);
  CHECK(r.replay.counted[0] == 1);
  CHECK(r.violations.empty());
  // The monitor reports what J_sat counts.
  CHECK(monitor_plan(s, p, s.truth).claim_credit == std::vector<double>{1.0});
}

TEST_CASE("carries on the same departure are one shipment, others unplaced",
          "[replay]") {
  const Scenario s = depot(R"({"h1": {"a": 9}})", "F[0,2] T(0, site, {(x,1)})");
  Plan p;
  p.horizon = 2;
  p.robots = {robot("A.1", {"a", "b", "b"},
                    {Carry{0, "a", "b", {{"h1", 4}}},
                     Carry{1, "a", "b", {{"h1", 1}}},  // not a departure
                     Carry{0, "a", "b", {{"h1", 3}}}}),
              robot("A.2", {"a", "a", "a"})};
  const Replayed r = replay(s, p, PickupPolicy::kClamp);
  REQUIRE(r.resolved.shipments.size() == 1);
  CHECK(r.resolved.shipments[0].carries == std::vector<int>{0, 2});
  CHECK(r.resolved.shipments[0].amounts[0] == 7);
  CHECK(r.replay.taken[0][0] == 7);
  REQUIRE(r.resolved.unplaced.size() == 1);
  CHECK(r.resolved.unplaced[0].robot == 0);
  CHECK(r.resolved.unplaced[0].carry == 1);
  CHECK(ids(r.violations) ==
        std::vector<std::string>{"monitor.carry_departure"});
}
