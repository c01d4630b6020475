#include <catch2/catch.hpp>
#include <random>
#include <string>

#include "catlas/loop.hpp"
#include "catlas/scenario.hpp"
#include "scoped_env.hpp"

using namespace catlas;

namespace {

// A line q0 - q1 - q2 with waiting everywhere; 6 units of h1 lie at q2, the
// goal, which asks for 3 of them while the robot stands there.
const char* kLine = R"json({
  "name": "loop-line",
  "environment": {"states": [{"id": "q0"}, {"id": "q1"}, {"id": "q2", "labels": ["goal"]}],
                  "edges": [{"from": "q0", "to": "q0", "weight": 1}, {"from": "q1", "to": "q1", "weight": 1},
                            {"from": "q2", "to": "q2", "weight": 1}, {"from": "q0", "to": "q1", "weight": 1},
                            {"from": "q1", "to": "q0", "weight": 1}, {"from": "q1", "to": "q2", "weight": 1},
                            {"from": "q2", "to": "q1", "weight": 1}]},
  "resources": [{"name": "h1", "divisible": true}],
  "classes": [{"name": "a", "capabilities": ["a"], "capacity": 10,
               "sensor": {"sigma": {"h1": 0.5}, "radius": 0}}],
  "robots": [{"class": "a", "start": "q0"}],
  "truth": {"h1": {"q2": 6}},
  "specification": "F[0,3] T(1, goal, {(a,1)}, {(h1,3)})",
  "loop": {"alpha": 1.0, "decay": 0.8, "max_iterations": 6, "patience": 2, "seed": 7}
})json";

LoopResult run(const Scenario& sc, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  LoopOptions o = loop_options(sc);
  o.planner.solver.threads = 1;
  o.planner.solver.time_limit_s = 10;
  return run_loop(sc, o, simulator_executor(sc, rng));
}

}  // namespace

TEST_CASE("loop explores first then satisfies the task", "[loop]") {
  const Scenario sc = parse_scenario(kLine, "loop.json");
  const LoopResult r = run(sc, 7);
  REQUIRE(r.iterations.size() >= 2);
  // Iteration 0 plans on an all-zero belief: no credit, but exploration.
  CHECK(r.iterations[0].satisfaction_planned == Approx(0));
  CHECK(r.iterations[0].exploration > 0);
  CHECK(r.iterations[0].alpha == Approx(1.0));
  if (r.iterations.size() > 1) CHECK(r.iterations[1].alpha == Approx(0.8));
  // The goal state was observed, so the belief now supports the task.
  CHECK(r.iterations.back().satisfaction_planned == Approx(1));
  CHECK(r.iterations.back().satisfaction_executed == Approx(1));
  CHECK(r.converged);
  // The prior (mean 0) misses the 6 units by 6.
  CHECK(r.iterations.back().estimation_error.at("h1") < 6.0);
  CHECK(r.belief.variance(0, 2) < 3.0);  // q2 observed: variance fell
}

TEST_CASE("loop with a sensor sigma whose square underflows", "[loop]") {
  // σ = 1e-200: σ² is 0, the second observation of q2 (P = 0 by then) made
  // the belief NaN and the monitor refused the plan (internal error).
  std::string text = kLine;
  const std::string key = "{\"h1\": 0.5}";
  text.replace(text.find(key), key.size(), "{\"h1\": 1e-200}");
  const Scenario sc = parse_scenario(text, "loop.json");
  const LoopResult r = run(sc, 7);
  REQUIRE(r.iterations.size() >= 2);
  CHECK(r.belief.mean.allFinite());
  CHECK(r.belief.mean(0, 2) == Approx(6));  // observed exactly
  CHECK(r.belief.variance(0, 2) == 0);
  CHECK(r.iterations.back().satisfaction_executed == Approx(1));
}

TEST_CASE("loop records each round's bound and gap", "[loop]") {
  const Scenario sc = parse_scenario(kLine, "loop.json");
  const LoopResult r = run(sc, 7);
  const nlohmann::json j = to_json(sc, 7, r, false);
  REQUIRE(j.at("iterations").size() == r.iterations.size());
  for (size_t i = 0; i < r.iterations.size(); ++i) {
    const IterationRecord& rec = r.iterations[i];
    INFO("iteration " << i);
    REQUIRE(rec.status == "optimal");
    // Proven: the bound is within the MIP gap of the objective, which is at
    // least the planned J_sat (exploration adds to it).
    CHECK(rec.gap <= 1e-3 + 1e-12);
    CHECK(rec.best_bound >= rec.satisfaction_planned - 1e-6);
    CHECK(j["iterations"][i].at("best_bound").get<double>() == rec.best_bound);
    CHECK(j["iterations"][i].at("gap").get<double>() == rec.gap);
  }
}

TEST_CASE("loop is deterministic for a seed and differs across seeds",
          "[loop]") {
  const Scenario sc = parse_scenario(kLine, "loop.json");
  auto a = to_json(sc, 7, run(sc, 7), false).dump();
  auto b = to_json(sc, 7, run(sc, 7), false).dump();
  CHECK(a == b);
  auto c = to_json(sc, 7, run(sc, 8), false).dump();
  CHECK(a != c);  // other noise, other estimation errors
}

TEST_CASE("loop stops when asked between iterations", "[loop]") {
  const Scenario sc = parse_scenario(kLine, "loop.json");
  std::mt19937_64 rng(1);
  LoopOptions o = loop_options(sc);
  o.planner.solver.threads = 1;
  int calls = 0;
  o.stop_requested = [&] { return ++calls > 1; };
  const LoopResult r = run_loop(sc, o, simulator_executor(sc, rng));
  CHECK(r.interrupted);
  CHECK(r.iterations.size() == 1);
  CHECK_FALSE(r.converged);
}

TEST_CASE("loop with a custom executor and the oracle round", "[loop]") {
  const Scenario sc = parse_scenario(kLine, "loop.json");
  LoopOptions o = loop_options(sc);
  o.planner.solver.threads = 1;
  o.settings.max_iterations = 2;
  o.oracle = true;
  int executed = 0;
  // A "real team" that reports nothing observed: the belief never moves.
  Executor team = [&](const Plan& plan, int) {
    ++executed;
    ExecutionOutcome out;
    out.executed = plan;
    return out;
  };
  std::vector<int> seen;
  const LoopResult r = run_loop(sc, o, team, [&](const IterationRecord& rec) {
    seen.push_back(rec.iteration);
  });
  CHECK(executed == 2);
  CHECK(seen == std::vector<int>{0, 1});
  CHECK(r.iterations.back().satisfaction_planned == Approx(0));
  REQUIRE(r.oracle_satisfaction);
  CHECK(*r.oracle_satisfaction == Approx(1));
}

TEST_CASE("loop hands the executor the belief each round planned on",
          "[loop]") {
  const Scenario sc = parse_scenario(kLine, "loop.json");
  LoopOptions o = loop_options(sc);
  o.planner.solver.threads = 1;
  o.settings.max_iterations = 3;
  o.settings.patience = 10;
  std::vector<Belief> seen;
  // An exact reading of h1 at q1 of 4 + iteration: the next round's belief
  // holds it (mean = reading, variance 0); the first round sees the prior.
  BeliefExecutor team = [&](const Plan& plan, int iteration,
                            const Belief& belief) {
    seen.push_back(belief);
    ExecutionOutcome out;
    out.executed = plan;
    out.observations.push_back(Observation{0, 1, 0, 4.0 + iteration, 0});
    return out;
  };
  const LoopResult r = run_loop(sc, o, team);
  REQUIRE(seen.size() == 3);
  CHECK(seen[0].mean(0, 1) == 0);
  CHECK(seen[0].variance(0, 1) == sc.belief.prior_variance);
  CHECK(seen[1].mean(0, 1) == 4);
  CHECK(seen[1].variance(0, 1) == 0);
  CHECK(seen[2].mean(0, 1) == 5);
  CHECK(r.belief.mean(0, 1) == 6);
  // Only q1 was observed: q2 keeps the prior.
  CHECK(seen[2].variance(0, 2) == sc.belief.prior_variance);
}

// The paper's case study (about 40 s in a Release build; the ctest entry
// loop.case-study runs it, labelled slow, and the sanitizer run leaves it
// out). The scenario allows 20 iterations; measured here: planned 1 from
// iteration 4, converged after iteration 9 with executed 1.
TEST_CASE("loop on the paper's case study", "[loop][case-study]") {
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  std::mt19937_64 rng(sc.loop.seed);
  LoopOptions o = loop_options(sc);
  o.planner.solver.time_limit_s = 10;
  const LoopResult r = run_loop(sc, o, simulator_executor(sc, rng));
  REQUIRE(r.iterations.size() >= 2);
  // Nothing is known at first: no plan can claim resources.
  CHECK(r.iterations.front().satisfaction_planned == Approx(0).margin(1e-9));
  // The planned satisfaction reaches 1 within 10 iterations.
  int first_full = -1;
  for (const IterationRecord& it : r.iterations)
    if (first_full < 0 && it.satisfaction_planned > 1 - 1e-6)
      first_full = it.iteration;
  CHECK(first_full >= 1);
  CHECK(first_full <= 9);
  // What is executed never beats the plan.
  for (const IterationRecord& it : r.iterations)
    CHECK(it.satisfaction_executed <= it.satisfaction_planned + 1e-6);
  // The loop converges, and the executed satisfaction ends at 1.
  CHECK(r.converged);
  CHECK(r.iterations.back().satisfaction_executed == Approx(1).margin(1e-6));
  // The estimation error of every resource falls.
  for (const auto& [h, e0] : r.iterations.front().estimation_error)
    CHECK(r.iterations.back().estimation_error.at(h) < e0);
}

TEST_CASE("loop options hold the scenario's settings", "[loop]") {
  Scenario sc = parse_scenario(kLine, "loop.json");
  sc.loop.exploration_weight = 0.5;
  sc.solver.time_limit_s = 12;
  sc.solver.mip_gap = 0.02;
  sc.solver.threads = 3;
  const LoopOptions o = loop_options(sc);
  CHECK(o.settings.alpha == 1.0);
  CHECK(o.settings.decay == 0.8);
  CHECK(o.settings.max_iterations == 6);
  CHECK(o.settings.patience == 2);
  CHECK(o.settings.seed == 7);
  CHECK(o.settings.exploration_weight == 0.5);
  CHECK(o.planner.encoder.exploration_weight == 0.5);
  CHECK(o.planner.solver.time_limit_s == 12);
  CHECK(o.planner.solver.mip_gap == 0.02);
  CHECK(o.planner.solver.threads == 3);
  CHECK_FALSE(o.oracle);
  const PlannerOptions p = planner_options(sc);
  CHECK(p.encoder.alpha == 1.0);
  CHECK(p.solver.threads == 3);
  CHECK(p.heuristic_start);
}

TEST_CASE("each round plans with the α schedule and the settings' weight",
          "[loop]") {
  const Scenario sc = parse_scenario(kLine, "loop.json");
  LoopOptions o = loop_options(sc);
  o.planner.solver.threads = 1;
  o.settings.max_iterations = 2;
  o.settings.alpha = 0.5;
  o.settings.decay = 0.5;
  o.settings.exploration_weight = 0.25;
  o.planner.encoder.exploration_weight = 9;  // set by the loop every round
  o.planner.encoder.alpha = 9;
  std::mt19937_64 rng(1);
  const LoopResult r = run_loop(sc, o, simulator_executor(sc, rng));
  REQUIRE(r.iterations.size() == 2);
  CHECK(r.iterations[0].alpha == 0.5);
  CHECK(r.iterations[1].alpha == 0.25);
  for (const IterationRecord& it : r.iterations) {
    CHECK(it.plan.statistics.at("alpha") == it.alpha);
    CHECK(it.plan.statistics.at("exploration_weight") == 0.25);
  }
}

TEST_CASE("the loop goes on through rounds whose solver crashes", "[loop]") {
  const Scenario sc = parse_scenario(kLine, "loop.json");
  const LoopResult clean = run(sc, 7);
  catlas_test::ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", "abort");
  const LoopResult r = run(sc, 7);
  // Every round fell back on a plan the monitor accepted and was executed;
  // a failed round is no sign of convergence, so the budget runs out.
  REQUIRE(r.iterations.size() == 6);
  CHECK_FALSE(r.converged);
  int failed = 0;
  for (const IterationRecord& it : r.iterations) {
    failed += it.status == "solver_failed";
    CHECK(it.satisfaction_executed <= it.satisfaction_planned + 1e-9);
  }
  CHECK(failed >= 1);
  CHECK(clean.converged);
}
