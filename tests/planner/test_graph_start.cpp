// The start on the graph: its loads and claims completed without the model,
// its ceiling, and the round it proves without building the model, checked
// against the full model's round on small cases (the same optimum).
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "catlas/limits.hpp"
#include "catlas/loop.hpp"
#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/stocks.hpp"
#include "catlas/tolerance.hpp"
#include "check/replay.hpp"
#include "check/schedule_monitor.hpp"
#include "planner/candidates.hpp"
#include "planner/decoder.hpp"
#include "planner/encoder.hpp"
#include "planner/exact_solve.hpp"
#include "planner/graph_start.hpp"
#include "planner/shape_cases.hpp"
#include "scoped_limits.hpp"

using namespace catlas;
using namespace catlas::detail;
using catlas::testing::alpha_of;
using catlas::testing::read_shape_cases;
using catlas::testing::ShapeCase;
using catlas::testing::shapes_dir;
using catlas_test::ScopedMemoryLimit;

namespace {

std::string example(const std::string& name) {
  return std::string(CATLAS_SOURCE_DIR) + "/examples/" + name;
}

PlannerOptions options_with(GraphFirst first, double alpha = 0) {
  PlannerOptions o;
  o.encoder.alpha = alpha;
  o.solver.threads = 1;
  o.solver.time_limit_s = 60;
  o.solver.mip_gap = 0.001;
  o.graph_first = first;
  return o;
}

bool model_built(const PlanningResult& r) {
  return r.plan.statistics.value("model_built", true);
}

/// The least memory limit L at which the round on the graph fits, plus
/// 1 MiB: its estimate counts min(64 MiB, L / 16) for the exploration's
/// distances, so L = 16/15 of the rest.
double graph_round_limit(const Scenario& sc) {
  const ScopedMemoryLimit probe(1);
  return estimate_graph_round_bytes(sc) * 16.0 / 15.0 + (1 << 20);
}

}  // namespace

TEST_CASE("graph start: the loads follow the delivery routes' timelines",
          "[planner][graph-start]") {
  for (const char* name : {"tiny-carry.json", "scalability-5x5-m1.json",
                           "scalability-8x8-m5.json"}) {
    INFO(name);
    const Scenario sc = load_scenario(example(name));
    const auto windows = eventually_windows(sc.formula);
    REQUIRE_FALSE(windows.empty());
    std::map<int, int> latest;
    for (const auto& [task, window] : windows) latest[task] = window.b;
    const std::vector<Schedule> plain = delivery_routes(sc, sc.truth, latest);
    const std::vector<Schedule> loaded =
        loaded_delivery_routes(sc, sc.truth, latest);
    REQUIRE(plain.size() == loaded.size());
    REQUIRE_FALSE(loaded.empty());
    bool any_load = false;
    for (size_t v = 0; v < plain.size(); ++v) {
      REQUIRE(plain[v].robots.size() == loaded[v].robots.size());
      for (size_t j = 0; j < plain[v].robots.size(); ++j) {
        CHECK(plain[v].robots[j].steps == loaded[v].robots[j].steps);
        CHECK(plain[v].robots[j].shipments.empty());
        any_load = any_load || !loaded[v].robots[j].shipments.empty();
      }
      // Completed, the plan replays under the monitor's strict rule: no
      // overdraw, no claim above what its predicates and stock give.
      const Schedule done = complete_on_graph(sc, sc.truth, loaded[v], latest);
      const MonitorReport check = monitor_schedule(sc, done, sc.truth);
      CHECK(check.feasible);
      for (const Claim& c : done.claims) {
        CHECK(c.credit > 0);
        CHECK(c.credit <= 1);
      }
    }
    CHECK(any_load);
  }
}

TEST_CASE("graph start: its claims are what the clamped replay pays",
          "[planner][graph-start]") {
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  const auto windows = eventually_windows(sc.formula);
  std::map<int, int> latest;
  for (const auto& [task, window] : windows) latest[task] = window.b;
  // On no stock at all: nothing to carry and nothing to claim.
  const Eigen::MatrixXd none =
      Eigen::MatrixXd::Zero(sc.num_resources(), sc.env.num_states());
  for (const Schedule& routes : loaded_delivery_routes(sc, sc.truth, latest)) {
    const Schedule done = complete_on_graph(sc, none, routes, latest);
    CHECK(done.claims.empty());
    for (const RobotRoute& r : done.robots) CHECK(r.shipments.empty());
    CHECK(monitor_schedule(sc, done, none).feasible);
  }
}

TEST_CASE("graph start: the ceiling is never below the model's",
          "[planner][graph-start]") {
  for (const char* name : {"tiny-carry.json", "scalability-5x5-m1.json"}) {
    INFO(name);
    const Scenario sc = load_scenario(example(name));
    for (double alpha : {0.0, 0.5, 1.0}) {
      EncoderOptions eo;
      eo.alpha = alpha;
      const Eigen::VectorXd omega = uniform_omega(sc);
      const Encoding enc = encode(sc, sc.truth, omega, eo);
      for (std::optional<double> bound :
           {std::optional<double>(), std::optional<double>(0.5)}) {
        CHECK(graph_ceiling(sc, omega, eo, bound) >=
              objective_ceiling(sc, enc, bound) - 1e-12);
      }
    }
  }
}

TEST_CASE("graph start: a round proven on the graph has the model's optimum",
          "[planner][graph-start]") {
  int proven_on_graph = 0;
  for (const char* name : {"tiny-carry.json", "scalability-5x5-m1.json",
                           "scalability-8x8-m5.json"}) {
    INFO(name);
    const Scenario sc = load_scenario(example(name));
    const PlanningResult full = plan_round(sc, sc.truth, uniform_omega(sc),
                                           options_with(GraphFirst::kNever));
    const PlanningResult graph = plan_round(sc, sc.truth, uniform_omega(sc),
                                            options_with(GraphFirst::kAlways));
    CHECK(model_built(full));
    REQUIRE(full.solve.status == SolveStatus::kOptimal);
    CHECK(graph.solve.status == SolveStatus::kOptimal);
    CHECK(graph.check.feasible);
    CHECK(graph.satisfaction == Approx(full.satisfaction).margin(1e-3));
    if (!model_built(graph)) {
      ++proven_on_graph;
      CHECK(graph.variables == 0);
      CHECK(graph.plan.statistics.at("proven_by_start") == true);
      CHECK(graph.plan.statistics.at("variables") == 0);
    }
  }
  CHECK(proven_on_graph >= 2);
}

TEST_CASE("graph start: the shape suite's optima with the start on the graph",
          "[planner][graph-start][shapes-suite]") {
  int proven_on_graph = 0;
  for (const ShapeCase& row : read_shape_cases()) {
    if (!row.planned_in_ctest()) continue;
    INFO(row.name);
    const Scenario sc = load_scenario(shapes_dir() + row.name + ".json");
    const PlanningResult r =
        plan_round(sc, sc.truth, uniform_omega(sc),
                   options_with(GraphFirst::kAlways, alpha_of(row)));
    CHECK(r.solve.status == SolveStatus::kOptimal);
    CHECK(r.satisfaction <= row.optimum + 1e-6);
    CHECK(r.satisfaction >= row.optimum * (1 - 1e-3) - 1e-6);
    if (!model_built(r)) ++proven_on_graph;
  }
  CHECK(proven_on_graph > 0);
}

TEST_CASE("graph start: the memory limit holds for the model, not the proof",
          "[planner][graph-start]") {
  const Scenario sc = load_scenario(example("scalability-5x5-m1.json"));
  // Room for the round on the graph, not for the model.
  const ScopedMemoryLimit tiny(graph_round_limit(sc));
  REQUIRE(graph_first(sc, options_with(GraphFirst::kAlways)));
  REQUIRE_THROWS_AS(check_model_size(sc), InputError);
  // Proven on the graph: no model, no limit to pass.
  const PlanningResult proven = plan_round(sc, sc.truth, uniform_omega(sc),
                                           options_with(GraphFirst::kAlways));
  CHECK(proven.solve.status == SolveStatus::kOptimal);
  CHECK_FALSE(model_built(proven));
  // Not proven (the exploration reward keeps the start below the ceiling):
  // the start, feasible, with the limit as the reason; the model is not
  // built.
  const PlanningResult short_of = plan_round(
      sc, sc.truth, uniform_omega(sc), options_with(GraphFirst::kAlways, 1));
  CHECK(short_of.solve.status == SolveStatus::kFeasible);
  CHECK_FALSE(model_built(short_of));
  CHECK(short_of.reason.find("memory limit") != std::string::npos);
  CHECK(short_of.check.feasible);
  // Short of a proof by the memory limit, which another machine may not
  // have: the round says so.
  CHECK(short_of.plan.statistics.value("stopped_by", "") == "memory_limit");
  CHECK(round_stopped_by(short_of.plan.status, short_of.plan.statistics) ==
        "memory_limit");
  CHECK_FALSE(proven.plan.statistics.contains("stopped_by"));
}

TEST_CASE(
    "graph start: a round whose model does not fit explores its start on the "
    "graph",
    "[planner][graph-start][exploration]") {
  const Scenario sc = load_scenario(example("scalability-5x5-m1.json"));
  const ScopedMemoryLimit tiny(graph_round_limit(sc));
  REQUIRE_THROWS_AS(check_model_size(sc), InputError);
  const PlannerOptions o = options_with(GraphFirst::kAlways, 1);
  const Eigen::VectorXd omega = uniform_omega(sc);
  // The start on the graph alone, then the round: the same satisfaction,
  // more exploration, the monitor's verdict on what it reports.
  const RoundBudget budget(60);
  const std::optional<GraphCandidate> start =
      graph_start(sc, sc.truth, omega, o, 1e9, budget);
  REQUIRE(start);
  const std::optional<GraphCandidate> explored =
      explored_on_graph(sc, sc.truth, omega, o.encoder, *start, budget);
  REQUIRE(explored);
  CHECK(explored->satisfaction == Approx(start->satisfaction));
  CHECK(explored->exploration > start->exploration + 0.05);
  CHECK(explored->exploration ==
        Approx(exploration_value(sc, explored->plan, omega)));
  const MonitorReport check = monitor_schedule(sc, explored->plan, sc.truth);
  CHECK(check.feasible);
  CHECK(check.satisfaction == Approx(explored->satisfaction));
  const PlanningResult r = plan_round(sc, sc.truth, omega, o);
  CHECK(r.solve.status == SolveStatus::kFeasible);
  CHECK_FALSE(model_built(r));
  CHECK(r.check.feasible);
  CHECK(r.satisfaction == Approx(start->satisfaction));
  CHECK(r.exploration >= explored->exploration - 1e-9);
  // On the same searches twice: the same plan (work budgets, not time).
  const PlanningResult again = plan_round(sc, sc.truth, omega, o);
  CHECK(again.exploration == r.exploration);
  CHECK(again.plan.statistics.value("stopped_by", "") == "memory_limit");
  // Without exploration weight there is nothing to explore.
  PlannerOptions flat = o;
  flat.encoder.alpha = 0;
  CHECK_FALSE(
      explored_on_graph(sc, sc.truth, omega, flat.encoder, *start, budget));
}

TEST_CASE("graph start: only large models start on the graph by default",
          "[planner][graph-start]") {
  const Scenario small = load_scenario(example("scalability-8x8-m5.json"));
  PlannerOptions o;
  CHECK_FALSE(graph_first(small, o));
  o.graph_first = GraphFirst::kAlways;
  CHECK(graph_first(small, o));
  o.encoder.travel_penalty = 0.1;  // the start's objective is not the model's
  CHECK_FALSE(graph_first(small, o));
  o.encoder.travel_penalty = 0;
  o.heuristic_start = false;
  CHECK_FALSE(graph_first(small, o));
}

TEST_CASE("graph start: a chain of 999 untils is proven without its model",
          "[planner][graph-start]") {
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/tests/cli/data/until-chain.json");
  const PlannerOptions o = options_with(GraphFirst::kAuto);
  // Its model would be far too large to build (tens of millions of columns).
  CHECK(estimate_model_size(sc).columns >= kGraphFirstColumns);
  REQUIRE(graph_first(sc, o));
  const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), o);
  CHECK(r.solve.status == SolveStatus::kOptimal);
  CHECK_FALSE(model_built(r));
  CHECK(r.check.feasible);
  CHECK(r.satisfaction == Approx(1));
}

TEST_CASE("graph start: the round on the graph fits the memory limit too",
          "[planner][graph-start]") {
  const ScopedMemoryLimit horizon(0, 10000000);
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/tests/cli/data/horizon-large.json");
  const PlannerOptions o = options_with(GraphFirst::kAlways);
  const double bytes = estimate_graph_round_bytes(sc);
  // A step per robot and time step, above the monitor's own estimate.
  CHECK(bytes > estimate_monitor_bytes(sc) +
                    100.0 * (sc.horizon + 1) * sc.robots.size());
  {
    const ScopedMemoryLimit enough(2 * bytes, 10000000);
    CHECK(graph_first(sc, o));
  }
  const ScopedMemoryLimit short_of(bytes / 2, 10000000);
  CHECK_FALSE(graph_first(sc, o));
}

TEST_CASE("a round settled at the satisfaction bound takes its start",
          "[planner][settle]") {
  // A repair round of the case study's loop at weight 1: its start reaches
  // J_sat's bound but not the objective's ceiling (the exploration reward),
  // and CBC does not close the gap within a minute. The round that only
  // needs J_sat (a repair round) takes the start, feasible, and says it
  // stopped by work: the same on every machine.
  const std::string dir =
      std::string(CATLAS_SOURCE_DIR) + "/tests/data/kick-windows/";
  const Scenario sc = load_scenario(dir + "scenario.json");
  const Eigen::MatrixXd stocks = load_stocks(sc, dir + "stocks.json");
  const Eigen::VectorXd omega = load_omega(sc, dir + "omega.json");
  PlannerOptions settle = options_with(GraphFirst::kNever, 0.5);
  settle.settle_at_satisfaction_bound = true;
  const PlanningResult settled = plan_round(sc, stocks, omega, settle);
  REQUIRE(settled.heuristic_satisfaction >=
          settled.satisfaction_bound - kFeasibilityTol);
  CHECK(settled.solve.status == SolveStatus::kFeasible);
  CHECK(settled.solve.nodes == 0);
  CHECK(settled.satisfaction == Approx(settled.satisfaction_bound));
  CHECK(settled.plan.statistics.value("stopped_by", "") == "work");
  CHECK(round_stopped_by(settled.plan.status, settled.plan.statistics) ==
        "work");
  CHECK(settled.check.feasible);
  CHECK(settled.solve.best_bound > settled.solve.objective);
}
