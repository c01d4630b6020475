// The robots the objective cannot see (src/planner/idle_robots): which ones
// they are, and the round without them in its model against the round with
// every robot and the brute force.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <iterator>
#include <string>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "planner/brute_force.hpp"
#include "planner/idle_robots.hpp"
#include "temp_dir.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;

namespace {

/// The line a - b - c; class A (capability x) carries 2 of box and fuel, B
/// (y) nothing, C (z) 1 of fuel only, D (x and w) nothing; one robot of each
/// (A at a, B at c, C at b, D at c) and a second B at b.
Setup four_classes(const std::string& spec) {
  Setup s;
  s.spec = spec;
  s.resources =
      R"([{"name": "box", "divisible": false}, {"name": "fuel", "divisible": true}])";
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 2},
                  {"name": "B", "capabilities": ["y"], "capacity": 0},
                  {"name": "C", "capabilities": ["z"],
                   "capacity": {"box": 0, "fuel": 1}},
                  {"name": "D", "capabilities": ["x", "w"], "capacity": 0}])";
  s.robots = R"([{"class": "A", "start": "a"}, {"class": "B", "start": "c"},
                 {"class": "C", "start": "b"}, {"class": "D", "start": "c"},
                 {"class": "B", "start": "b"}])";
  s.truth = R"({"box": {"c": 2}, "fuel": {"c": 2}})";
  return s;
}

std::vector<std::string> ids(const Scenario& sc, const std::vector<int>& js) {
  std::vector<std::string> out;
  for (int j : js) out.push_back(sc.robots[j].id);
  return out;
}

using Ids = std::vector<std::string>;

}  // namespace

TEST_CASE("idle robots: the classes no task and no exploration can use",
          "[planner][idle]") {
  EncoderOptions o;
  o.alpha = 0;
  // x names A and D; no resource: B and C idle.
  Scenario sc = four_classes("F[0,3] T(0, right, {(x,1)})").build();
  CHECK(ids(sc, idle_robots(sc, o)) == Ids{"B.1", "C.1", "B.2"});
  // A count of 0 still names the capability.
  sc = four_classes("F[0,3] T(0, right, {(x,1),(y,0)})").build();
  CHECK(ids(sc, idle_robots(sc, o)) == Ids{"C.1"});
  // Fuel named: C carries fuel, so it counts; box alone: C carries none.
  sc = four_classes("F[0,3] T(0, mid, {(x,1)}, {(fuel,1)})").build();
  CHECK(ids(sc, idle_robots(sc, o)) == Ids{"B.1", "B.2"});
  sc = four_classes("F[0,3] T(0, mid, {(x,1)}, {(box,1)})").build();
  CHECK(ids(sc, idle_robots(sc, o)) == Ids{"B.1", "C.1", "B.2"});
  // A task of resources alone: the carriers count, nobody else.
  sc = four_classes("F[0,3] T(0, mid, {}, {(fuel,1)})").build();
  CHECK(ids(sc, idle_robots(sc, o)) == Ids{"B.1", "D.1", "B.2"});
  // Every operator's tasks count (here the until's right side).
  sc = four_classes(
           "T(0, left, {(x,1)}) U[0,2] (F[0,1] T(0, right, {(w,1),(z,1)}))")
           .build();
  CHECK(ids(sc, idle_robots(sc, o)) == Ids{"B.1", "B.2"});
  // With the exploration term every robot's sight counts.
  sc = four_classes("F[0,3] T(0, right, {(x,1)})").build();
  o.alpha = 0.5;
  CHECK(idle_robots(sc, o).empty());
  o.exploration_weight = 0;
  CHECK(ids(sc, idle_robots(sc, o)) == Ids{"B.1", "C.1", "B.2"});
}

TEST_CASE("idle robots: one that cannot wait at its start stays in the model",
          "[planner][idle]") {
  Setup s = four_classes("F[0,3] T(0, right, {(x,1)})");
  // No self-loop at b: C.1 and B.2 must move, so they are not left out.
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
    {"from": "b", "to": "c", "weight": 1}, {"from": "c", "to": "b", "weight": 1}])";
  const Scenario sc = s.build();
  EncoderOptions o;
  o.alpha = 0;
  CHECK(ids(sc, idle_robots(sc, o)) == Ids{"B.1"});
  const PlanningResult r =
      plan_round(sc, sc.truth, uniform_omega(sc), exact_planner(true));
  REQUIRE(r.solve.status == SolveStatus::kOptimal);
  CHECK(r.satisfaction == Approx(1.0));
  CHECK(r.plan.statistics["idle_robots"] == nlohmann::json::array({"B.1"}));
  CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
}

TEST_CASE("idle robots: the scenario without them and the plan with them back",
          "[planner][idle]") {
  const Scenario sc = four_classes("F[0,3] T(0, right, {(x,1)})").build();
  const Scenario sub = without_robots(sc, {1, 2, 4});
  REQUIRE(sub.robots.size() == 2);
  CHECK(sub.robots[0].id == "A.1");
  CHECK(sub.robots[1].id == "D.1");
  CHECK(sub.robots[1].start == sc.robots[3].start);
  CHECK(sub.classes.size() == sc.classes.size());
  Plan plan;
  plan.horizon = sc.horizon;
  for (const char* id : {"D.1", "A.1"}) {  // any order
    RobotPlan rp;
    rp.id = id;
    rp.cls = id[0] == 'A' ? "A" : "D";
    rp.start = id[0] == 'A' ? "a" : "c";
    rp.timeline.assign(sc.horizon + 1, PlanStep::at(rp.start));
    plan.robots.push_back(rp);
  }
  const Plan whole = with_waiting_robots(sc, plan, {1, 2, 4});
  REQUIRE(whole.robots.size() == 5);
  for (size_t j = 0; j < 5; ++j) CHECK(whole.robots[j].id == sc.robots[j].id);
  CHECK(whole.robots[2].cls == "C");
  CHECK(whole.robots[2].start == "b");
  CHECK(whole.robots[2].timeline ==
        std::vector<PlanStep>(sc.horizon + 1, PlanStep::at("b")));
  CHECK(whole.robots[2].carry.empty());
  CHECK(monitor_plan(sc, whole, sc.truth).feasible);
  // A plan without robots stays as it is.
  CHECK(with_waiting_robots(sc, Plan{}, {1, 2, 4}).robots.empty());
}

TEST_CASE(
    "idle robots: the round without them against every robot and the "
    "brute force",
    "[planner][idle][brute]") {
  const char* specs[] = {
      "F[0,2] T(0, right, {(x,1)}, {(box,1)})",
      "F[0,2] T(1, mid, {(x,1),(z,1)}, {(fuel,3)})",
      "(F[0,2] T(0, right, {(x,1)})) && (G[1,2] T(0, left, {(x,1)}))",
      "T(0, left, {(x,1)}) U[0,2] T(0, right, {(x,1)}, {(fuel,2)})",
      "(F[0,2] T(0, mid, {}, {(fuel,3)})) || (G[0,1] T(0, right, {(x,2)}))",
      "F[1,2] (T(0, right, {(z,1)}) && T(0, mid, {(x,1)}))",
  };
  auto solver = make_cbc_solver();
  int brute = 0;  // specs the brute force finished
  for (const char* spec : specs) {
    INFO(spec);
    // Three robots (A at a, B at c, C at b), so that the brute force ends.
    Setup setup = four_classes(spec);
    setup.robots =
        R"([{"class": "A", "start": "a"}, {"class": "B", "start": "c"},
                       {"class": "C", "start": "b"}])";
    const Scenario sc = setup.build();
    EncoderOptions eo;
    eo.alpha = 0;
    const std::vector<int> idle = idle_robots(sc, eo);
    REQUIRE(!idle.empty());
    BruteForceOptions search;
    search.claim_grid = true;
    search.max_plans = 2000000;
    const Best best = brute_force(sc, 0, Eigen::VectorXd(), search);
    brute += best.complete ? 1 : 0;
    for (bool start : {false, true}) {
      INFO("constructive start " << start);
      PlannerOptions all = exact_planner(start);
      all.leave_out_idle_robots = false;
      const PlanningResult with_all =
          plan_round(sc, sc.truth, uniform_omega(sc), all, *solver);
      const PlanningResult without = plan_round(sc, sc.truth, uniform_omega(sc),
                                                exact_planner(start), *solver);
      REQUIRE(with_all.solve.status == SolveStatus::kOptimal);
      REQUIRE(without.solve.status == SolveStatus::kOptimal);
      CHECK(without.satisfaction == Approx(with_all.satisfaction).margin(1e-6));
      if (best.complete)
        CHECK(without.satisfaction == Approx(best.satisfaction).margin(1e-6));
      // (a round split into until cases reports its last model's size)
      if (!without.plan.statistics.contains("until_cases"))
        CHECK(without.variables < with_all.variables);
      CHECK(!with_all.plan.statistics.contains("idle_robots"));
      CHECK(without.plan.statistics["idle_robots"].size() == idle.size());
      // Every robot in the plan, in order; the idle ones wait.
      const MonitorReport check = monitor_plan(sc, without.plan, sc.truth);
      CHECK(check.feasible);
      CHECK(check.satisfaction == Approx(without.satisfaction));
      REQUIRE(without.plan.robots.size() == sc.robots.size());
      for (size_t j = 0; j < sc.robots.size(); ++j)
        CHECK(without.plan.robots[j].id == sc.robots[j].id);
      for (int j : idle) {
        const RobotPlan& rp = without.plan.robots[j];
        for (const PlanStep& step : rp.timeline) CHECK(step.state == rp.start);
        CHECK(rp.carry.empty());
      }
    }
  }
  CHECK(brute == static_cast<int>(std::size(specs)));
}

TEST_CASE(
    "idle robots: none left out with the exploration term or a written "
    "model",
    "[planner][idle]") {
  const Scenario sc = four_classes("F[0,3] T(0, right, {(x,1)})").build();
  PlannerOptions o = exact_planner(true);
  o.encoder.alpha = 1;
  o.encoder.exploration_weight = 1;
  const PlanningResult explore = plan_round(sc, sc.truth, uniform_omega(sc), o);
  CHECK(!explore.plan.statistics.contains("idle_robots"));
  PlannerOptions all = exact_planner(true);
  all.leave_out_idle_robots = false;
  const PlanningResult full = plan_round(sc, sc.truth, uniform_omega(sc), all);
  catlas_test::TempDir dir;
  PlannerOptions written = exact_planner(true);
  written.write_lp = dir.file("round.lp");
  const PlanningResult w = plan_round(sc, sc.truth, uniform_omega(sc), written);
  CHECK(!w.plan.statistics.contains("idle_robots"));
  CHECK(w.variables == full.variables);
}
