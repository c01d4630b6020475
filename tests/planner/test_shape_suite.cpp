// The shape suite of the benchmark (tests/data/shapes/cases.tsv): the table
// is complete, every optimum kept for a brute-force case is what the brute
// force finds, every witness plan is scored at its kept optimum by the
// monitor, and the planner proves the kept optimum of the cheap cases.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "planner/brute_force.hpp"
#include "planner/shape_cases.hpp"

using namespace catlas;
using namespace catlas::testing;

namespace {

/// The planner as the benchmark runs it: one thread, the scenario's gap
/// (0.001), with its start.
PlanningResult plan_case(const Scenario& sc, double alpha) {
  PlannerOptions o;
  o.encoder.alpha = alpha;
  o.solver.threads = 1;
  o.solver.time_limit_s = 60;
  o.solver.mip_gap = 0.001;
  return plan_round(sc, sc.truth, uniform_omega(sc), o);
}

}  // namespace

TEST_CASE("shape suite: the table", "[planner][shapes-suite]") {
  const std::vector<ShapeCase> cases = read_shape_cases();
  CHECK(cases.size() >= 24);
  int grids = 0, map = 0, witnessed = 0;
  for (const ShapeCase& c : cases) {
    INFO(c.name);
    CHECK((c.check == "brute" || c.check == "hand" || c.check == "witness" ||
           c.check == "bench"));
    if (c.check == "witness") {
      CHECK(std::ifstream(shapes_dir() + c.name + ".witness.json").good());
      ++witnessed;
    }
    CHECK(c.optimum >= 0);
    CHECK(c.optimum <= 1);
    CHECK(c.how.size() > 20);  // a justification, not a blank
    CHECK_NOTHROW(load_scenario(shapes_dir() + c.name + ".json"));
    (c.name.rfind("g-", 0) == 0 ? grids : map)++;
  }
  CHECK(grids > 0);
  CHECK(map > 0);
  CHECK(witnessed >= 12);  // the missions on maps with rooms
}

TEST_CASE("shape suite: the witness plans score the kept optimum",
          "[planner][shapes-suite]") {
  for (const ShapeCase& c : read_shape_cases()) {
    if (c.check != "witness") continue;
    INFO(c.name);
    const Scenario sc = load_scenario(shapes_dir() + c.name + ".json");
    const Plan witness = load_plan(shapes_dir() + c.name + ".witness.json");
    const MonitorReport report = monitor_plan(sc, witness, sc.truth);
    CHECK(report.violations.empty());
    CHECK(report.feasible);
    CHECK(report.satisfaction == Approx(c.optimum).margin(1e-9));
  }
}

TEST_CASE("shape suite: the brute force finds the kept optimum",
          "[planner][shapes-suite]") {
  for (const ShapeCase& c : read_shape_cases()) {
    if (c.check != "brute") continue;
    INFO(c.name);
    const Scenario sc = load_scenario(shapes_dir() + c.name + ".json");
    REQUIRE(alpha_of(c) == 0);
    BruteForceOptions search;
    search.claim_grid = true;
    const Best best = brute_force(sc, 0, Eigen::VectorXd(), search);
    REQUIRE(best.complete);
    CHECK(best.satisfaction == Approx(c.optimum).margin(1e-9));
  }
}

// The missions checked by a witness plan take the planner up to a minute
// each: the benchmark runs them (scripts/bench.sh, SHAPES_ONLY=1).
TEST_CASE("shape suite: the planner proves the kept optimum",
          "[planner][shapes-suite]") {
  for (const ShapeCase& c : read_shape_cases()) {
    if (!c.planned_in_ctest()) continue;
    INFO(c.name);
    const Scenario sc = load_scenario(shapes_dir() + c.name + ".json");
    const PlanningResult r = plan_case(sc, alpha_of(c));
    CHECK(r.solve.status == SolveStatus::kOptimal);
    // Proven within the relative gap 0.001; the monitor's J_sat.
    CHECK(r.satisfaction <= c.optimum + 1e-6);
    CHECK(r.satisfaction >= c.optimum * (1 - 1e-3) - 1e-6);
  }
}
