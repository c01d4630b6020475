// Formulas of any shape: the demands of the constructive start (task_demands),
// by hand, and the planner on the case study's map with its tasks nested,
// regrouped and held (the formula bound's own tests: test_bound.cpp).
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "catlas/formula.hpp"
#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "planner/candidates.hpp"
#include "planner/case_study_tasks.hpp"

using namespace catlas;
using namespace catlas::testing;
using namespace catlas::detail;

namespace {

std::map<int, TaskDemand> demands_of(const std::string& spec,
                                     bool late_switch = false) {
  const std::optional<std::map<int, TaskDemand>> d =
      task_demands(parse_formula(spec), late_switch);
  REQUIRE(d);
  return *d;
}

TaskDemand demand(int a, int b, int span) { return {Interval{a, b}, span}; }

PlannerOptions exact(bool start) {
  PlannerOptions o;
  o.encoder.alpha = 0;
  o.solver.threads = 1;
  // A safety net only: the searches and the bound stop on their work
  // budgets, and the rounds at the start's proof.
  o.solver.time_limit_s = 600;
  o.heuristic_start = start;
  return o;
}

/// `sc` is proven optimal, at `optimum`, by its start; the monitor accepts
/// the plan.
void check_proven_by_start(const Scenario& sc, double optimum) {
  const PlanningResult res =
      plan_round(sc, sc.truth, uniform_omega(sc), exact(true));
  CHECK(res.solve.status == SolveStatus::kOptimal);
  CHECK(res.satisfaction == Approx(optimum).margin(1e-6));
  CHECK(res.plan.statistics.at("proven_by_start").get<bool>());
  CHECK(monitor_plan(sc, res.plan, sc.truth).feasible);
}

/// The same for the shape suite's case `name` (tests/data/shapes/).
void check_case_proven_by_start(const std::string& name, double optimum) {
  INFO(name);
  check_proven_by_start(load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                      "/tests/data/shapes/" + name + ".json"),
                        optimum);
}

}  // namespace

TEST_CASE("demands: windows through every operator", "[planner][shapes]") {
  const std::string t0 = "T(0, x, {(a,1)}, {})";
  const std::string t1 = "T(1, y, {(a,1)}, {})";
  // A task at the top: at 0.
  CHECK(demands_of(t0) == std::map<int, TaskDemand>{{0, demand(0, 0, 0)}});
  // F[a,b] T and its equivalent F[a,b] G[0,0] T: one start in [a, b].
  CHECK(demands_of("F[2,5] " + t0) ==
        std::map<int, TaskDemand>{{0, demand(2, 5, 0)}});
  CHECK(demands_of("F[2,5] G[0,0] " + t0) == demands_of("F[2,5] " + t0));
  // Nested F: the windows add up.
  CHECK(demands_of("F[1,2] F[3,4] " + t0) ==
        std::map<int, TaskDemand>{{0, demand(4, 6, 0)}});
  // F G: every start of a block of b − a + 1, the block's first in the
  // shifted window.
  CHECK(demands_of("F[0,30] G[1,3] " + t0) ==
        std::map<int, TaskDemand>{{0, demand(1, 31, 2)}});
  // G F: F under a block of 3 starts with a window of 2 steps: one start
  // at the window's end of every instance covers all of them.
  CHECK(demands_of("G[0,2] F[1,2] " + t0) ==
        std::map<int, TaskDemand>{{0, demand(2, 2, 1)}});
  CHECK(demands_of("G[0,1] F[0,4] " + t0) ==
        std::map<int, TaskDemand>{{0, demand(4, 4, 0)}});
  // ∧ and ∨ (regrouped or not) hand the demand to every operand.
  CHECK(demands_of("(F[0,3] " + t0 + " && F[1,4] " + t1 + ")") ==
        std::map<int, TaskDemand>{{0, demand(0, 3, 0)}, {1, demand(1, 4, 0)}});
  CHECK(demands_of("F[0,9] (" + t0 + " || " + t1 + ")") ==
        std::map<int, TaskDemand>{{0, demand(0, 9, 0)}, {1, demand(0, 9, 0)}});
  // Until: the switch after a steps (or b with late_switch); the left side
  // holds at every step before it.
  CHECK(demands_of(t0 + " U[2,5] " + t1) ==
        std::map<int, TaskDemand>{{0, demand(0, 0, 1)}, {1, demand(2, 2, 0)}});
  CHECK(demands_of(t0 + " U[2,5] " + t1, true) ==
        std::map<int, TaskDemand>{{0, demand(0, 0, 4)}, {1, demand(5, 5, 0)}});
  CHECK(demands_of(t0 + " U[0,5] " + t1) ==
        std::map<int, TaskDemand>{{1, demand(0, 0, 0)}});
  // A formula without tasks asks nothing.
  CHECK(demands_of("true").empty());
}

TEST_CASE("nested and regrouped case-study tasks are proven by the start",
          "[planner][shapes]") {
  // Each was "feasible" at a 60 s limit before the start saw nested shapes
  // (0.79, 0.83, 0.22 and 0.67 of optima 1, 1, 1 and 23/27).
  const std::string r = kRed, y = kYellow, g = kGreen;
  const std::vector<std::pair<std::string, double>> cases = {
      {"(F[0,30] " + r + " && F[0,30] " + y + ") && F[0,30] " + g, 1.0},
      {"F[0,30] G[0,0] " + r + " && F[0,30] " + y + " && F[0,30] " + g, 1.0},
      {"F[0,10] (F[0,20] " + r + " && F[0,20] " + y + ")", 1.0},
      {"F[0,30] G[0,2] " + r + " && F[0,30] " + y + " && F[0,30] " + g,
       23.0 / 27},
  };
  for (const auto& [spec, optimum] : cases) {
    INFO(spec);
    check_proven_by_start(planetary_with(spec), optimum);
  }
}

TEST_CASE("demands: a hold that opens before its robots can arrive",
          "[planner][shapes]") {
  // On the shape suite's map the three c robots (at q15) reach green at 5
  // and yellow at 10 at the earliest, the three a (at q1) yellow at 11
  // (tests/data/shapes/cases.tsv).
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/tests/data/shapes/p-cap-G-or.json");
  const auto task = [](const std::string& text) {
    return std::get<Task>(parse_formula(text)->value);
  };
  CHECK(earliest_presence(sc, task("T(0, green, {(c,1)})")) == 5);
  CHECK(earliest_presence(sc, task("T(0, green, {(c,3)})")) == 5);
  CHECK(earliest_presence(sc, task("T(0, yellow, {(c,1)})")) == 10);
  CHECK(earliest_presence(sc, task("T(0, green, {(c,4)})")) == kUnreachable);
  CHECK(earliest_presence(sc, task("T(0, yellow, {(a,1),(c,1)})")) >= 11);
  // G[3,7] (green || yellow): green's hold keeps its steps 5..7; yellow's
  // robots come after the window (unchanged).
  const auto demands = reachable_demands(sc, demands_of(to_string(sc.formula)));
  REQUIRE(demands.size() == 2);
  CHECK(demands.at(0) == demand(5, 5, 2));
  CHECK(demands.at(1) == demand(3, 3, 4));
  // An F window that opens early starts when the robots can be there.
  const Scenario fg = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/tests/data/shapes/p-cap-F-G.json");
  const auto fg_demands =
      reachable_demands(fg, demands_of(to_string(fg.formula)));
  const int e = earliest_presence(fg, task("T(0, yellow, {(a,1),(c,1)})"));
  CHECK(fg_demands.at(0) == demand(e, 20, 3));
}

TEST_CASE("holds that open before the robots arrive are proven by the start",
          "[planner][shapes]") {
  // Their starts scored 0, 0 and 1/2 before the demands waited for the
  // robots (CBC then proved the optimum).
  check_case_proven_by_start("p-cap-G-or", 3.0 / 5);
  check_case_proven_by_start("p-cap-G-G", 1.0 / 4);
  check_case_proven_by_start("p-cap-U", 0.75);
}

TEST_CASE("an and of three parts is proven by its start", "[planner][shapes]") {
  // The shape suite's p-and3 cases: three of its missions on one map, each
  // proven alone; together they share the robots and the stock. Before the
  // whole formula's start came first and the demands waited for their
  // robots, two of them needed CBC (8 s and 12 s on one thread).
  check_case_proven_by_start("p-and3-F-G-U", 1.0);
  check_case_proven_by_start("p-and3-U-G-F", 5.0 / 6);
  check_case_proven_by_start("p-and3-res-G-or", 73.0 / 90);
  check_case_proven_by_start("p-and3-U-U-G", 41.0 / 60);
  check_case_proven_by_start("p-and3-res-U-G", 281.0 / 324);
}
