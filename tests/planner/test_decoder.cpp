// The decoder (src/planner/decoder.hpp): class-level flows of a MILP
// assignment to one timeline per robot, loads split within capacity, claims
// and J_exp. By hand on tiny maps, and on the CBC optimum of tiny models:
// the decoded plan conserves the robots and the loads of the flows, and the
// monitor scores it as the MILP does.
#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "catlas/error.hpp"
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

using Timeline = std::vector<std::string>;

Encoding encode_round(const Scenario& sc, double alpha = 0) {
  EncoderOptions eo;
  eo.alpha = alpha;
  return encode(sc, sc.truth, uniform_omega(sc), eo);
}

// The CBC optimum of the model (gap 0, one thread), without CBC's
// preprocessing, as the planner solves (docs/cbc.md: with it CBC called the
// relay's 3/4 optimal where 7/8 is feasible).
SolveResult solve_exactly(const Encoding& enc) {
  auto cbc = make_cbc_solver();
  SolverOptions so;
  so.mip_gap = 0;
  so.threads = 1;
  so.presolve = Presolve::kOff;
  so.time_limit_s = 60;  // a safety net: these models solve in milliseconds
  SolveResult r = cbc->solve(enc.model, so);
  REQUIRE(r.status == SolveStatus::kOptimal);
  return r;
}

// What the decoded schedule must keep of the assignment `x`:
// - robots: at every (q, g, k < K), the class-g robots the plan has at q
//   are the robots the flows send out of q, Σ_e x[e,g,k];
// - loads: on every (e, k), the robots' shipments of h add up to the
//   resource flows r[e,h,k] of all carrier groups, each robot within its
//   class's capacity;
// - claims: one per resource task instance whose value is above 1e-7,
//   credit min(1, value);
// - the monitor, on the encoding's stocks, finds the plan feasible and its
//   J_sat at least z_φ(0) (equal at the optimum of a model whose objective
//   is J_sat).
void check_decoded(const Scenario& sc, const Encoding& enc,
                   const std::vector<double>& x, const Schedule& plan) {
  const Environment& env = sc.env;
  const int K = enc.horizon();
  REQUIRE(plan.robots.size() == sc.robots.size());
  for (size_t j = 0; j < plan.robots.size(); ++j) {
    REQUIRE(plan.robots[j].robot == static_cast<int>(j));
    REQUIRE(plan.robots[j].steps.size() == static_cast<size_t>(K + 1));
    CHECK(plan.robots[j].steps[0].state == sc.robots[j].start);
  }
  for (int k = 0; k < K; ++k)
    for (int q = 0; q < env.num_states(); ++q)
      for (int g = 0; g < sc.num_classes(); ++g) {
        double sent = 0;
        for (int e : env.out_edges(q))
          if (enc.robot_flow(e, g, k) != kNoColumn)
            sent += x[enc.robot_flow(e, g, k)];
        int there = 0;
        for (const RobotRoute& rp : plan.robots)
          there += sc.robots[rp.robot].cls == g && rp.state_at(k) == q;
        INFO("class " << g << " at " << env.state(q).id << " at " << k);
        CHECK(there == std::lround(sent));
      }
  std::map<std::pair<int, int>, std::vector<double>> flow, shipped;
  const int H = sc.num_resources();
  for (const ResourceFlow& f : enc.resource_flows()) {
    auto& v = flow[{f.edge, f.k}];
    v.resize(H, 0.0);
    v[f.resource] += x[f.var];
  }
  for (const RobotRoute& rp : plan.robots)
    for (const Shipment& s : rp.shipments) {
      // The robot is on that move.
      CHECK(rp.state_at(s.t) == env.edge(s.edge).from);
      auto& v = shipped[{s.edge, s.t}];
      v.resize(H, 0.0);
      for (int h = 0; h < H; ++h) v[h] += s.amounts.at(h);
      const Capacity& cap = sc.classes[sc.robots[rp.robot].cls].capacity;
      double total = 0;
      for (int h = 0; h < H; ++h) {
        total += s.amounts[h];
        if (!cap.uniform) CHECK(s.amounts[h] <= cap.of(h) + 1e-9);
      }
      if (cap.uniform) CHECK(total <= cap.total + 1e-9);
    }
  for (const auto& [key, v] : flow)
    for (int h = 0; h < H; ++h) {
      const double got = shipped.count(key) ? shipped[key][h] : 0.0;
      CHECK(got == Approx(v[h]).margin(1e-6));
    }
  for (const auto& [key, v] : shipped) CHECK(flow.count(key));
  const auto all_tasks = tasks(sc.formula);
  size_t claims = 0;
  for (const TaskInstance& inst : enc.instances) {
    if (all_tasks.at(inst.task)->resources.empty()) continue;
    const double z = value_of(inst.value, x);
    if (z <= 1e-7) continue;
    ++claims;
    bool found = false;
    for (const Claim& c : plan.claims)
      if (c.task == inst.task && c.t == inst.t) {
        found = true;
        CHECK(c.credit == Approx(std::min(1.0, z)).margin(1e-6));
      }
    CHECK(found);
  }
  CHECK(plan.claims.size() == claims);
  const MonitorReport report = monitor_plan(sc, to_plan(sc, plan), enc.stocks);
  INFO(report.violations.size() << " violations");
  REQUIRE(report.feasible);
  CHECK(report.satisfaction >= value_of(enc.satisfaction, x) - 1e-6);
}

}  // namespace

TEST_CASE("decoder: robots in id order take the flows in edge order",
          "[planner][decoder]") {
  // Two robots of class A at a; at k = 0 one waits and one goes to b. The
  // flows are one class's: the decoder gives the first robot (A.1) the
  // first edge out of a in the map's order (a → a), A.2 a → b, whichever
  // robot the assignment came from.
  Setup s;
  s.robots = R"([{"class": "A", "start": "a", "count": 2}])";
  s.spec = "F[0,2] T(0, right, {(x,1)})";
  const Scenario sc = s.build();
  const Encoding enc = encode_round(sc);
  Plan hand;
  hand.horizon = sc.horizon;
  hand.robots = {robot_at({"a", "b", "c"}), robot_at({"a", "a", "a"})};
  for (size_t j = 0; j < 2; ++j) {
    hand.robots[j].id = sc.robots[j].id;
    hand.robots[j].cls = "A";
  }
  const std::vector<double> x = assignment_from_plan(sc, enc, hand);
  REQUIRE(x.size() == static_cast<size_t>(enc.model.num_variables()));
  REQUIRE(enc.model.max_violation(x) <= 1e-9);
  const Schedule decoded = decode_schedule(sc, enc, x);
  const Plan plan = to_plan(sc, decoded);
  CHECK(states_of(plan.robots[0]) == Timeline{"a", "a", "a"});
  CHECK(states_of(plan.robots[1]) == Timeline{"a", "b", "c"});
  check_decoded(sc, enc, x, decoded);
  CHECK(monitor_plan(sc, plan, sc.truth).satisfaction == Approx(1));
}

TEST_CASE("decoder: an edge of weight w shows for w - 1 steps",
          "[planner][decoder]") {
  // a → c of weight 3, K = 3: the robot is on the edge at 1 and 2, at c at 3.
  Setup s;
  s.edges = R"([{"from": "a", "to": "a", "weight": 1},
                {"from": "c", "to": "c", "weight": 1},
                {"from": "a", "to": "c", "weight": 3}])";
  s.spec = "F[0,3] T(0, right, {(x,1)})";
  const Scenario sc = s.build();
  const Encoding enc = encode_round(sc);
  const int e = sc.env.find_edge(0, 2);
  REQUIRE(enc.robot_flow(e, 0, 0) != kNoColumn);
  std::vector<double> x(enc.model.num_variables(), 0.0);
  x[enc.robot_flow(e, 0, 0)] = 1;
  const Plan plan = to_plan(sc, decode_schedule(sc, enc, x));
  REQUIRE(plan.robots[0].timeline.size() == 4);
  CHECK(plan.robots[0].timeline[1] == PlanStep::edge("a", "c"));
  CHECK(plan.robots[0].timeline[2] == PlanStep::edge("a", "c"));
  CHECK(plan.robots[0].timeline[3] == PlanStep::at("c"));
}

TEST_CASE("decoder: loads split whole units first, within each capacity",
          "[planner][decoder]") {
  // Two carriers of uniform capacity 1.5 at the store a, a box (whole
  // units) and a fuel; the depot wants 1 of each at 2. The assignment comes
  // from a plan where C.1 carries the fuel and C.2 the box; the flows hold
  // 1 box and 1 fuel on each move. Split in robot order, boxes first (the
  // scenario lists the fuel first: the order is the decoder's): C.1
  // takes the box (⌊1.5⌋ = 1) and 0.5 fuel (what its budget has left), C.2
  // the other 0.5 fuel.
  Setup s = carry_setup("1.5", R"([{"name": "fuel", "divisible": true},
                                   {"name": "box", "divisible": false}])",
                        R"({"box": {"a": 1}, "fuel": {"a": 1}})",
                        "F[2,2] T(0, depot, {(carry,1)}, {(box,1),(fuel,1)})");
  s.robots = R"([{"class": "C", "start": "a", "count": 2}])";
  const Scenario sc = s.build();
  const Encoding enc = encode_round(sc);
  Plan hand;
  hand.horizon = sc.horizon;
  hand.robots = {robot_at({"a", "b", "c"}), robot_at({"a", "b", "c"})};
  hand.robots[1].id = sc.robots[1].id;
  hand.robots[0].carry = {Carry{0, "a", "b", {{"fuel", 1}}},
                          Carry{1, "b", "c", {{"fuel", 1}}}};
  hand.robots[1].carry = {Carry{0, "a", "b", {{"box", 1}}},
                          Carry{1, "b", "c", {{"box", 1}}}};
  hand.claims = {Claim{0, 2, 1}};
  REQUIRE(monitor_plan(sc, hand, sc.truth).satisfaction == Approx(1));
  const std::vector<double> x = assignment_from_plan(sc, enc, hand);
  REQUIRE_FALSE(x.empty());
  REQUIRE(enc.model.max_violation(x) <= 1e-9);
  const Schedule decoded = decode_schedule(sc, enc, x);
  const Plan plan = to_plan(sc, decoded);
  for (int k = 0; k < 2; ++k) {
    INFO("move at " << k);
    REQUIRE(plan.robots[0].carry.size() == 2);
    REQUIRE(plan.robots[1].carry.size() == 2);
    const auto& first = plan.robots[0].carry[k].amounts;
    const auto& second = plan.robots[1].carry[k].amounts;
    CHECK(first.at("box") == Approx(1));
    CHECK(first.at("fuel") == Approx(0.5));
    CHECK(second.count("box") == 0);
    CHECK(second.at("fuel") == Approx(0.5));
  }
  REQUIRE(plan.claims.size() == 1);
  CHECK(plan.claims[0].credit == Approx(1));
  check_decoded(sc, enc, x, decoded);
  CHECK(monitor_plan(sc, plan, sc.truth).satisfaction == Approx(1));
}

TEST_CASE("decoder: flows that do not decompose are an internal error",
          "[planner][decoder]") {
  Setup s;
  s.spec = "F[0,2] T(0, right, {(x,1)})";
  const Scenario sc = s.build();
  const Encoding enc = encode_round(sc);
  // No flow at all: the robot at a at 0 has no departing flow.
  std::vector<double> x(enc.model.num_variables(), 0.0);
  CHECK_THROWS_AS(decode_schedule(sc, enc, x), InternalError);
  // Two robots sent from a where there is one.
  const int ab = sc.env.find_edge(0, 1);
  x[enc.robot_flow(ab, 0, 0)] = 2;
  CHECK_THROWS_AS(decode_schedule(sc, enc, x), InternalError);
}

TEST_CASE("decoder: the optimum of tiny models, scored by the monitor",
          "[planner][decoder]") {
  // Tiny instances with two robots of a class, loads, an edge of weight 2
  // and claims: the CBC optimum decodes to a plan that keeps the flows'
  // robots and loads and that the monitor scores to the optimum's z_φ(0).
  struct Case {
    const char* what;
    Setup setup;
    double optimum;
  };
  std::vector<Case> cases;
  // The relay: (3/4 + 1)/2 (tiny_setups.hpp).
  cases.push_back({"relay: two carriers share 7 fuel", relay_setup(), 0.875});
  {
    // Each carrier takes ⌊1.5⌋ = 1 box and 0.5 fuel: 2 boxes and 1 fuel.
    Setup s =
        carry_setup("1.5", R"([{"name": "fuel", "divisible": true},
                                     {"name": "box", "divisible": false}])",
                    R"({"box": {"a": 2}, "fuel": {"a": 1}})",
                    "F[2,3] T(0, depot, {(carry,1)}, {(box,2),(fuel,1)})");
    s.robots = R"([{"class": "C", "start": "a", "count": 2}])";
    cases.push_back({"two carriers split boxes and fuel", s, 1.0});
  }
  {
    // B.1 is at b from 1 (G[1,3] holds); A.1 reaches b at 2 over the edge of
    // weight 2, so T(1, mid) at t ≤ 1 has its robot at τ = 2 of {1, 2}:
    // (1 + 1/2)/2.
    Setup s;
    s.edges = R"([
      {"from": "a", "to": "a", "weight": 1}, {"from": "b", "to": "b", "weight": 1},
      {"from": "c", "to": "c", "weight": 1}, {"from": "a", "to": "b", "weight": 2},
      {"from": "b", "to": "c", "weight": 1}, {"from": "c", "to": "b", "weight": 1}])";
    s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0},
                    {"name": "B", "capabilities": ["y"], "capacity": 0}])";
    s.robots =
        R"([{"class": "A", "start": "a"}, {"class": "B", "start": "c"}])";
    s.spec = "G[1,3] T(0, mid, {(y,1)}) && F[0,1] T(1, mid, {(x,1)})";
    cases.push_back({"two classes and an edge of weight 2", s, 0.75});
  }
  {
    // Exchange states a and c only (b closed): each carrier takes one box
    // through b (carrier slots), both at the depot by 2.
    Setup s = carry_setup("1", kBox, R"({"box": {"a": 2}})",
                          "F[2,2] T(0, depot, {(carry,1)}, {(box,2)})");
    s.robots = R"([{"class": "C", "start": "a", "count": 2}])";
    s.exchange = R"({"states": ["a", "c"]})";
    cases.push_back({"two carriers through a closed state", s, 1.0});
  }
  for (const Case& c : cases) {
    INFO(c.what);
    const Scenario sc = c.setup.build();
    const Encoding enc = encode_round(sc);
    const SolveResult r = solve_exactly(enc);
    CHECK(r.objective == Approx(c.optimum).margin(1e-6));
    const Schedule decoded = decode_schedule(sc, enc, r.values);
    check_decoded(sc, enc, r.values, decoded);
    // The objective is J_sat: the monitor's value equals the optimum (it
    // cannot be higher, or the model would have a better solution).
    const MonitorReport report =
        monitor_plan(sc, to_plan(sc, decoded), enc.stocks);
    CHECK(report.satisfaction == Approx(c.optimum).margin(1e-6));
  }
}

TEST_CASE("decoder: the optimum with exploration keeps its objective",
          "[planner][decoder]") {
  // A at a (radius 1) must be at c by 3; B at c (radius 0) must be at a at
  // 2 or 3; Ω uniform, α = 1/2: the decoded plan's J_sat + α·J_exp (the
  // monitor's and exploration_value's) is the optimum's objective, no
  // more (the model is exact) and no less (the decoder loses nothing).
  Setup s;
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0,
                   "sensor": {"radius": 1}},
                  {"name": "B", "capabilities": ["y"], "capacity": 0}])";
  s.robots = R"([{"class": "A", "start": "a"}, {"class": "B", "start": "c"}])";
  s.spec = "F[0,3] T(0, right, {(x,1)}) && F[2,3] T(0, left, {(y,1)})";
  const Scenario sc = s.build();
  const Encoding enc = encode_round(sc, 0.5);
  const SolveResult r = solve_exactly(enc);
  const Schedule decoded = decode_schedule(sc, enc, r.values);
  check_decoded(sc, enc, r.values, decoded);
  const MonitorReport report =
      monitor_plan(sc, to_plan(sc, decoded), enc.stocks);
  CHECK(report.satisfaction == Approx(1));
  const double explored = exploration_value(sc, decoded, uniform_omega(sc));
  CHECK(report.satisfaction + 0.5 * explored ==
        Approx(r.objective).margin(1e-6));
  // Both tasks hold and every state is seen (A sees a, b from a and all
  // from b): 1 + 1/2.
  CHECK(r.objective == Approx(1.5).margin(1e-6));
}

TEST_CASE("decoder: J_exp counts the states in sight before K",
          "[planner][decoder]") {
  // The line a - b - c with Ω = (0.5, 0.3, 0.2); K = 2.
  Setup s;
  s.spec = "F[0,2] T(0, right, {(x,1)})";
  Eigen::VectorXd omega(3);
  omega << 0.5, 0.3, 0.2;
  auto value = [&](const Scenario& sc, const std::vector<std::string>& at) {
    Plan p;
    p.horizon = sc.horizon;
    p.robots = {robot_at(at)};
    p.robots[0].id = sc.robots[0].id;
    p.robots[0].cls = "A";
    const std::optional<Schedule> schedule = resolve(sc, p);
    REQUIRE(schedule);
    const double v = exploration_value(sc, *schedule, omega);
    // The sight table gives the same value.
    CHECK(exploration_value(*schedule, sc, sight_table(sc), omega) == v);
    return v;
  };
  // Radius 0: a at 0 and b at 1; c, reached at K, is not counted.
  const Scenario blind = s.build();
  CHECK(value(blind, {"a", "b", "c"}) == Approx(0.8));
  CHECK(value(blind, {"a", "a", "a"}) == Approx(0.5));
  // Radius 1: from a, a and b; from b, every state.
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0,
                   "sensor": {"radius": 1}}])";
  const Scenario seeing = s.build();
  CHECK(value(seeing, {"a", "a", "a"}) == Approx(0.8));
  CHECK(value(seeing, {"a", "b", "c"}) == Approx(1.0));
  s.robots = R"([{"class": "A", "start": "b"}])";
  CHECK(value(s.build(), {"b", "b", "b"}) == Approx(1.0));
}
