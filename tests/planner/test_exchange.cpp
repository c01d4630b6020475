// Exchange states (docs/formulation.md sections 4 and 12) in the
// planner: hand-computed rounds, the relay moved to an exchange state, and
// the case study with every state named giving the same plan as without the
// key.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "catlas/execution.hpp"
#include "catlas/limits.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "planner/bound.hpp"
#include "planner/brute_force.hpp"
#include "planner/encoder.hpp"

using namespace catlas;
using namespace catlas::detail;
using catlas::testing::exact_planner;
using catlas::testing::Setup;

namespace {

PlanningResult plan_on_truth(const Scenario& sc, bool start) {
  PlanningResult r;
  REQUIRE_NOTHROW(
      r = plan_round(sc, sc.truth, uniform_omega(sc), exact_planner(start)));
  REQUIRE(has_solution(r.solve.status));
  const MonitorReport check = monitor_plan(sc, r.plan, sc.truth);
  REQUIRE(check.feasible);
  CHECK(check.satisfaction == Approx(r.satisfaction).margin(1e-9));
  return r;
}

// The line a - b - c (labels left, mid, right), one carrier A.1 (capacity
// 5) at a, 5 of h1 at b only.
Setup stock_at_b(const std::string& spec, const std::string& exchange) {
  Setup s;
  s.resources = R"([{"name": "h1", "divisible": true}])";
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 5}])";
  s.truth = R"({"h1": {"b": 5}})";
  s.spec = spec;
  s.exchange = exchange;
  return s;
}

}  // namespace

TEST_CASE("exchange planner: stock at a non-exchange state stays there",
          "[planner][exchange]") {
  const std::string right = "F[0,3] T(0, right, {(x,1)}, {(h1,5)})";
  for (bool start : {false, true}) {
    INFO("constructive start " << start);
    // Without the key the carrier fetches b's 5 for c: J_sat = 1.
    CHECK(plan_on_truth(stock_at_b(right, "").build(), start).satisfaction ==
          Approx(1));
    // With only a and c exchange states nothing can be taken at b: c gets
    // nothing, the task counts 0 (a resource task counts its paid claim).
    const Scenario sc =
        stock_at_b(right, R"({"states": ["a"], "labels": ["right"]})").build();
    const PlanningResult r = plan_on_truth(sc, start);
    CHECK(r.satisfaction == Approx(0).margin(1e-9));
    for (const RobotPlan& rp : r.plan.robots) CHECK(rp.carry.empty());
    // The brute force over every plan that keeps the rule agrees.
    CHECK(testing::brute_force(sc).satisfaction == Approx(0).margin(1e-9));
    // The resource bound stays an upper bound (it ignores where the stock
    // lies, so it is not tight here).
    auto solver = make_cbc_solver();
    if (auto b = satisfaction_bound(sc, sc.truth, *solver))
      CHECK(*b >= r.satisfaction - 1e-9);
  }
  // b itself is the region: its own stock still counts there, key or not.
  const std::string mid = "F[0,3] T(0, mid, {}, {(h1,5)})";
  CHECK(
      plan_on_truth(stock_at_b(mid, R"({"states": ["a", "c"]})").build(), true)
          .satisfaction == Approx(1));
  // And b as an exchange state gives back the full value.
  const Scenario open =
      stock_at_b(right, R"({"states": ["b"], "labels": ["right"]})").build();
  CHECK(plan_on_truth(open, false).satisfaction == Approx(1));
  CHECK(testing::brute_force(open).satisfaction == Approx(1));
}

namespace {

// a - b - c - d, weight 1 both ways, waits everywhere; A.1 (capability x,
// capacity 1) at a with the one unit of h1 there, B.1 (capability y,
// capacity 1) at d. The unit must reach d (right) while A.1 is back at a at
// t = 4: A.1 hands it over at b or c, and B.1 takes it on.
Scenario relay(const std::string& exchange) {
  Setup s;
  s.states = R"([{"id": "a", "labels": ["left"]}, {"id": "b"}, {"id": "c"},
                 {"id": "d", "labels": ["right"]}])";
  s.edges = R"([{"from": "a", "to": "a", "weight": 1},
    {"from": "b", "to": "b", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "d", "to": "d", "weight": 1}, {"from": "a", "to": "b", "weight": 1},
    {"from": "b", "to": "a", "weight": 1}, {"from": "b", "to": "c", "weight": 1},
    {"from": "c", "to": "b", "weight": 1}, {"from": "c", "to": "d", "weight": 1},
    {"from": "d", "to": "c", "weight": 1}])";
  s.resources = R"([{"name": "h1", "divisible": false}])";
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 1},
                  {"name": "B", "capabilities": ["y"], "capacity": 1}])";
  s.robots = R"([{"class": "A", "start": "a"}, {"class": "B", "start": "d"}])";
  s.truth = R"({"h1": {"a": 1}})";
  s.spec = "F[0,4] T(0, right, {}, {(h1,1)}) && F[4,4] T(0, left, {(x,1)})";
  s.exchange = exchange;
  return s.build();
}

// The state where B.1 takes the unit on (the source of its first carry).
std::string handover(const Plan& plan) {
  for (const RobotPlan& rp : plan.robots)
    if (rp.id == "B.1" && !rp.carry.empty()) return rp.carry.front().from;
  return "";
}

}  // namespace

TEST_CASE("exchange planner: a relay happens at an exchange state",
          "[planner][exchange]") {
  for (bool start : {false, true}) {
    INFO("constructive start " << start);
    // Handover only possible at b.
    PlanningResult r =
        plan_on_truth(relay(R"({"states": ["a", "b", "d"]})"), start);
    CHECK(r.satisfaction == Approx(1));
    CHECK(handover(r.plan) == "b");
    // Only at c.
    r = plan_on_truth(relay(R"({"states": ["a", "c", "d"]})"), start);
    CHECK(r.satisfaction == Approx(1));
    CHECK(handover(r.plan) == "c");
    // Nowhere between: the unit cannot reach d, the right task counts 0.
    r = plan_on_truth(relay(R"({"labels": ["left", "right"]})"), start);
    CHECK(r.satisfaction == Approx(0.5));
    for (const RobotPlan& rp : r.plan.robots)
      if (rp.id == "B.1") CHECK(rp.carry.empty());
  }
}

TEST_CASE("exchange planner: the case study with every state named",
          "[planner][exchange][slow]") {
  const std::string path =
      std::string(CATLAS_SOURCE_DIR) + "/examples/planetary.json";
  const Scenario plain = load_scenario(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::ordered_json doc = nlohmann::ordered_json::parse(text.str());
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (int q = 0; q < plain.env.num_states(); ++q)
    states.push_back(plain.env.state(q).id);
  doc["exchange"] = {{"states", states}};
  const Scenario named = parse_scenario(doc.dump(), path);
  REQUIRE(named.exchange_states.size() == plain.exchange_states.size() + 97);
  REQUIRE_FALSE(named.exchange_restricted());  // every state named
  PlannerOptions o = exact_planner(true);
  o.solver.time_limit_s = 60;
  o.solver.mip_gap = 1e-3;
  const PlanningResult a =
      plan_round(plain, plain.truth, uniform_omega(plain), o);
  const PlanningResult b =
      plan_round(named, named.truth, uniform_omega(named), o);
  CHECK(a.satisfaction == Approx(1).margin(1e-6));
  CHECK(b.satisfaction == a.satisfaction);
  CHECK(b.variables == a.variables);
  CHECK(b.rows == a.rows);
  CHECK(b.solve.status == a.solve.status);
  CHECK(to_json(b.plan)["robots"] == to_json(a.plan)["robots"]);
  CHECK(to_json(b.plan)["claims"] == to_json(a.plan)["claims"]);
  CHECK(monitor_plan(named, b.plan, named.truth).feasible);

  // Every state but those no robot can enter (the craters without edges):
  // the rule is in force (per-class flows, pass rows), the value the same.
  nlohmann::ordered_json reachable = nlohmann::ordered_json::array();
  for (int q = 0; q < plain.env.num_states(); ++q)
    if (!plain.env.out_edges(q).empty())
      reachable.push_back(plain.env.state(q).id);
  REQUIRE(reachable.size() < states.size());
  doc["exchange"] = {{"states", reachable}};
  const Scenario most = parse_scenario(doc.dump(), path);
  REQUIRE(most.exchange_restricted());
  const PlanningResult c = plan_round(most, most.truth, uniform_omega(most), o);
  CHECK(c.satisfaction == Approx(a.satisfaction).margin(1e-6));
  // The model-size estimate of the limits counts the per-class flows and
  // the pass rows.
  CHECK(c.variables > a.variables);
  const ModelSizeEstimate size = estimate_model_size(most);
  CHECK(size.columns >= c.variables);
  CHECK(size.rows >= c.rows);
  CHECK(monitor_plan(most, c.plan, most.truth).feasible);
  CHECK(execute_plan(most, c.plan).report.satisfaction ==
        Approx(a.satisfaction).margin(1e-6));
}

TEST_CASE("exchange planner: the greedy routes pick up at exchange states only",
          "[planner][exchange]") {
  // d - a - b - c: 5 of h1 at b (not an exchange state) and 5 at d; the
  // carrier at a must bring 5 to c by t = 4. Only the detour through d can:
  // the constructive start finds it, so the bound proves it optimal without
  // a search.
  Setup s = stock_at_b("F[0,4] T(0, right, {(x,1)}, {(h1,5)})",
                       R"({"states": ["a", "d"], "labels": ["right"]})");
  s.states =
      R"([{"id": "a", "labels": ["left"]}, {"id": "b", "labels": ["mid"]},
                 {"id": "c", "labels": ["right"]}, {"id": "d"}])";
  s.edges = std::string(testing::kLineEdges)
                .substr(0, std::string(testing::kLineEdges).rfind(']')) +
            R"(, {"from": "a", "to": "d", "weight": 1},
                 {"from": "d", "to": "a", "weight": 1},
                 {"from": "d", "to": "d", "weight": 1}])";
  s.truth = R"({"h1": {"b": 5, "d": 5}})";
  const Scenario sc = s.build();
  const PlanningResult r = plan_on_truth(sc, true);
  CHECK(r.satisfaction == Approx(1));
  CHECK(r.plan.statistics.at("proven_by_start") == true);
  REQUIRE_FALSE(r.plan.robots[0].carry.empty());
  CHECK(r.plan.robots[0].carry.front().from == "d");
}

namespace {

// A star around b (not an exchange state): a, d, c, e each joined to b,
// weight 1 both ways, waits everywhere. Two carriers of one class, A.1 at a
// with the 3 of h1 there and A.2 at d with the 2 there, both through b at
// t = 1. `spec` decides where they must be at t = 2.
Scenario star(const std::string& spec) {
  Setup s;
  s.states = R"([{"id": "a"}, {"id": "b"}, {"id": "c", "labels": ["right"]},
                 {"id": "d"}, {"id": "e", "labels": ["other"]}])";
  s.edges = "[";
  for (const char* q : {"a", "b", "c", "d", "e"})
    s.edges += std::string(R"({"from": ")") + q + R"(", "to": ")" + q +
               R"(", "weight": 1}, )";
  for (const char* q : {"a", "c", "d", "e"})
    s.edges += std::string(R"({"from": "b", "to": ")") + q +
               R"(", "weight": 1}, {"from": ")" + q +
               R"(", "to": "b", "weight": 1}, )";
  s.edges = s.edges.substr(0, s.edges.size() - 2) + "]";
  s.resources = R"([{"name": "h1", "divisible": true}])";
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 5}])";
  s.robots = R"([{"class": "A", "start": "a"}, {"class": "A", "start": "d"}])";
  s.truth = R"({"h1": {"a": 3, "d": 2}})";
  s.spec = spec;
  s.exchange = R"({"states": ["a", "d"], "labels": ["right", "other"]})";
  return s.build();
}

}  // namespace

TEST_CASE("exchange planner: two robots of one class cross a closed state",
          "[planner][exchange]") {
  // Each load goes its own way: the decoder matches the robots to the
  // class's flows (3 to c, 2 to e).
  const Scenario apart = star(
      "F[2,2] T(0, right, {}, {(h1,3)}) && F[2,2] T(0, other, {}, {(h1,2)})");
  for (bool start : {false, true}) {
    INFO("constructive start " << start);
    const PlanningResult r = plan_on_truth(apart, start);
    CHECK(r.satisfaction == Approx(1));
    CHECK(r.solve.status == SolveStatus::kOptimal);
  }
  // Both loads would have to go to c on one robot while the other is at e:
  // merging loads at b is a handover, which the carrier slots rule out (the
  // class-level pass rows alone allowed it and promised J_sat 1). The model
  // is exact: its optimum is the brute force's 0.75, proven, with and
  // without a start, and the decoded plan keeps the rule.
  const Scenario merge =
      star("F[2,2] T(0, right, {}, {(h1,5)}) && F[2,2] T(0, other, {(x,1)})");
  const double best = testing::brute_force(merge).satisfaction;
  CHECK(best == Approx(0.75));
  for (bool start : {false, true}) {
    INFO("merge, constructive start " << start);
    const PlanningResult r = plan_on_truth(merge, start);
    CHECK(r.solve.status == SolveStatus::kOptimal);
    CHECK(r.satisfaction == Approx(best));
    CHECK(r.milp_satisfaction == Approx(r.satisfaction).margin(1e-6));
    CHECK(r.solve.best_bound <= best + 1e-6);
  }
  // The model alone (no start, no planner): its optimum is 0.75.
  const Encoding enc = encode(merge, merge.truth, uniform_omega(merge),
                              exact_planner(false).encoder);
  SolverOptions so;
  so.threads = 1;
  so.mip_gap = 0;
  const SolveResult raw = make_cbc_solver()->solve(enc.model, so);
  REQUIRE(raw.status == SolveStatus::kOptimal);
  CHECK(value_of(enc.satisfaction, raw.values) == Approx(best).margin(1e-6));
  // A split is ruled out the same way: the 5 at a on A.1 cannot be shared
  // at b between c (3) and e (2); A.2 brings nothing from d (no stock
  // there), so at most one region gets its load.
  const Scenario split = [&] {
    Scenario sc = star(
        "F[2,2] T(0, right, {}, {(h1,3)}) && F[2,2] T(0, other, {}, "
        "{(h1,2)})");
    sc.truth.setZero();
    sc.truth(0, sc.env.find_state("a")) = 5;
    return sc;
  }();
  const double split_best = testing::brute_force(split).satisfaction;
  CHECK(split_best == Approx(0.5));
  for (bool start : {false, true}) {
    INFO("split, constructive start " << start);
    const PlanningResult r = plan_on_truth(split, start);
    CHECK(r.solve.status == SolveStatus::kOptimal);
    CHECK(r.satisfaction == Approx(split_best));
  }
}
