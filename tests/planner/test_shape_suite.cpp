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

using namespace catlas;
using namespace catlas::testing;

namespace {

std::string shapes_dir() {
  return std::string(CATLAS_SOURCE_DIR) + "/tests/data/shapes/";
}

/// One row of cases.tsv.
struct ShapeCase {
  std::string name;
  std::string shape;
  /// "brute", "hand" (both in the ctest), "witness" (the witness plan in the
  /// ctest, the planner in the benchmark) or "bench"
  std::string check;
  std::string args;  ///< the `catlas plan` options of the case
  double optimum = -1;
  std::string how;
};

/// "a/b" or a decimal number.
double fraction(const std::string& text) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return std::stod(text);
  return std::stod(text.substr(0, slash)) / std::stod(text.substr(slash + 1));
}

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, '\t')) out.push_back(field);
  return out;
}

std::vector<ShapeCase> read_cases() {
  std::ifstream in(shapes_dir() + "cases.tsv");
  REQUIRE(in);
  std::vector<ShapeCase> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = split_tabs(line);
    INFO(line);
    REQUIRE(f.size() == 6);
    out.push_back({f[0], f[1], f[2], f[3], fraction(f[4]), f[5]});
  }
  return out;
}

/// The options a case gives: `--stocks truth` and `--alpha A` only.
double alpha_of(const ShapeCase& c) {
  std::istringstream in(c.args);
  std::string word;
  double alpha = -1;
  bool truth = false;
  while (in >> word) {
    if (word == "--alpha") {
      in >> word;
      alpha = std::stod(word);
    } else if (word == "--stocks") {
      in >> word;
      truth = word == "truth";
    }
  }
  REQUIRE(truth);
  REQUIRE(alpha >= 0);
  return alpha;
}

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
  const std::vector<ShapeCase> cases = read_cases();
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
  for (const ShapeCase& c : read_cases()) {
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
  for (const ShapeCase& c : read_cases()) {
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
  for (const ShapeCase& c : read_cases()) {
    if (c.check == "bench" || c.check == "witness") continue;
    INFO(c.name);
    const Scenario sc = load_scenario(shapes_dir() + c.name + ".json");
    const PlanningResult r = plan_case(sc, alpha_of(c));
    CHECK(r.solve.status == SolveStatus::kOptimal);
    // Proven within the relative gap 0.001; the monitor's J_sat.
    CHECK(r.satisfaction <= c.optimum + 1e-6);
    CHECK(r.satisfaction >= c.optimum * (1 - 1e-3) - 1e-6);
  }
}
