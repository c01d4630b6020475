// Resource dynamics between iterations (docs/formulation.md section 11,
// "Dynamics"): the truth carried over, production, the predict step.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "catlas/error.hpp"
#include "catlas/loop.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;
using Json = nlohmann::ordered_json;

namespace {

// base <-> pile, and "far", a state no robot can reach. One robot at base
// with an exact sensor of radius 0. The base task needs 3 units of h1.
Json carry_world() {
  return Json::parse(R"json({
  "name": "dynamics-carry",
  "environment": {"states": [{"id": "base", "labels": ["base"]}, {"id": "pile"}, {"id": "far"}],
                  "edges": [{"from": "base", "to": "base", "weight": 1}, {"from": "pile", "to": "pile", "weight": 1},
                            {"from": "far", "to": "far", "weight": 1}, {"from": "base", "to": "pile", "weight": 1},
                            {"from": "pile", "to": "base", "weight": 1}]},
  "resources": [{"name": "h1", "divisible": true}],
  "classes": [{"name": "a", "capabilities": ["a"], "capacity": 10, "sensor": {"radius": 0}}],
  "robots": [{"class": "a", "start": "base"}],
  "truth": {"h1": {"pile": 5}},
  "specification": "F[0,3] T(1, base, {(a,1)}, {(h1,3)})",
  "loop": {"alpha": 1.0, "decay": 1.0, "max_iterations": 3, "patience": 1, "seed": 3,
           "exploration_weight": 1.0}
})json");
}

Scenario scenario_of(const Json& doc) {
  return parse_scenario(doc.dump(), "dynamics.json");
}

LoopResult run(const Scenario& sc, unsigned long long seed,
               double travel_penalty = 0) {
  std::mt19937_64 rng(seed);
  LoopOptions o = loop_options(sc);
  o.planner.solver.threads = 1;
  o.planner.solver.time_limit_s = 10;
  o.planner.encoder.travel_penalty = travel_penalty;
  return run_loop(sc, o, world_simulator(rng));
}

double total(const IterationRecord& rec) { return rec.truth_total.at("h1"); }

}  // namespace

TEST_CASE("the predict step adds the process variance at every state",
          "[loop][dynamics]") {
  Belief b;
  b.mean = Eigen::MatrixXd::Constant(2, 3, 1.5);
  b.variance.resize(2, 3);
  b.variance << 0, 1, 2, 3, 0, 0.5;
  predict(b, {0.25, 0});
  CHECK(b.variance(0, 0) == 0.25);
  CHECK(b.variance(0, 1) == 1.25);
  CHECK(b.variance(0, 2) == 2.25);
  CHECK(b.variance(1, 0) == 3);
  CHECK(b.variance(1, 2) == 0.5);
  CHECK(b.mean == Eigen::MatrixXd::Constant(2, 3, 1.5));  // μ stays
  // After an exact reading (P = 0) the next one with σ = 1 gets the gain
  // K = 0.25 / (0.25 + 1) = 0.2 instead of none.
  kalman_update(b, 0, 0, 4.0, 1.0);
  CHECK(b.mean(0, 0) == Approx(1.5 + 0.2 * 2.5));
  CHECK(b.variance(0, 0) == Approx(0.25 * 0.8));
  const Belief before = b;
  predict(b, {});  // no process noise: today's filter
  CHECK(b.variance == before.variance);
}

TEST_CASE("what a plan consumes stays consumed without reset",
          "[loop][dynamics]") {
  // Iteration 0 plans on the prior (mean 0): no credit; the robot explores
  // the pile and reads 5 there exactly. Iteration 1 carries 3 or more to
  // base and consumes 3 there: 2 units are left in the world. Iteration 2:
  // the task needs 3 at base, 2 exist, so it cannot be fully paid.
  Json doc = carry_world();
  doc["dynamics"] = {{"reset", false}};
  const Scenario sc = scenario_of(doc);
  const LoopResult r = run(sc, 3);
  REQUIRE(r.iterations.size() == 3);  // no convergence rule without reset
  CHECK_FALSE(r.converged);
  CHECK(total(r.iterations[0]) == 5);
  CHECK(total(r.iterations[1]) == 5);
  CHECK(total(r.iterations[2]) == Approx(2));
  CHECK(r.iterations[0].satisfaction_planned == 0);
  CHECK(r.iterations[1].satisfaction_planned == Approx(1));
  CHECK(r.iterations[1].satisfaction_executed == Approx(1));
  // The robots report what they leave: the belief knows only 2 remain.
  CHECK(r.iterations[2].stocks.sum() == Approx(2));
  CHECK(r.iterations[2].satisfaction_planned < 1 - 1e-6);
  CHECK(r.iterations[2].satisfaction_executed < 1 - 1e-6);
  CHECK(r.iterations[2].satisfaction_executed ==
        Approx(r.iterations[2].satisfaction_planned));
  // The result file has the totals.
  const nlohmann::json j = to_json(sc, 3, r, false);
  CHECK(j["iterations"][2]["truth_total"]["h1"].get<double>() == Approx(2));

  // With reset (the default) every iteration has the 5 units again.
  const LoopResult again = run(scenario_of(carry_world()), 3);
  REQUIRE(again.iterations.size() >= 3);
  for (const IterationRecord& it : again.iterations) CHECK(total(it) == 5);
  CHECK(again.iterations[2].satisfaction_executed == Approx(1));
}

TEST_CASE("the loop returns to a producing pile when its variance grows back",
          "[loop][dynamics]") {
  // Nothing lies anywhere at first; the pile produces 2 units per
  // iteration, which the belief does not know. "far" cannot be reached, so
  // its variance keeps Ω away from uniform, and a small travel penalty
  // keeps the robot home unless Ω or the task pays for the trip.
  Json doc = carry_world();
  doc["truth"] = Json::object();
  doc["specification"] = "F[0,3] T(1, base, {(a,1)}, {(h1,2)})";
  doc["loop"]["max_iterations"] = 4;
  doc["dynamics"] = {{"reset", false},
                     {"production", {{"h1", {{"pile", 2}}}}},
                     {"process_variance", {{"h1", 1.0}}}};
  const LoopResult r = run(scenario_of(doc), 3, 1e-3);
  REQUIRE(r.iterations.size() == 4);
  // The truth: 0, then +2 per iteration, less the 2 consumed in iteration 2.
  CHECK(total(r.iterations[0]) == 0);
  CHECK(total(r.iterations[1]) == 2);
  CHECK(total(r.iterations[2]) == 4);
  CHECK(total(r.iterations[3]) == 4);
  // Iteration 0 observes base and pile exactly (P = 0), far keeps P0 = 3;
  // the predict step adds 1 everywhere: Ω = (1, 1, 4) / 6.
  const Eigen::VectorXd& omega = r.iterations[1].omega;
  CHECK(omega(0) == Approx(1.0 / 6));
  CHECK(omega(1) == Approx(1.0 / 6));
  CHECK(omega(2) == Approx(4.0 / 6));
  // So iteration 1 goes back to the pile and reads the 2 produced units;
  // iteration 2 relies on them and is paid in full.
  CHECK(r.iterations[1].satisfaction_planned == 0);
  CHECK(r.iterations[2].stocks(0, 1) == Approx(2));
  CHECK(r.iterations[2].satisfaction_planned == Approx(1));
  CHECK(r.iterations[2].satisfaction_executed == Approx(1));
  CHECK(r.iterations[3].satisfaction_executed == Approx(1));

  // Without process variance the pile's Ω stays 0, the robot stays home,
  // and the produced units are never found.
  doc["dynamics"].erase("process_variance");
  const LoopResult blind = run(scenario_of(doc), 3, 1e-3);
  REQUIRE(blind.iterations.size() == 4);
  CHECK(blind.iterations[1].omega(1) == 0);
  for (const IterationRecord& it : blind.iterations) {
    CHECK(it.satisfaction_planned == 0);
    CHECK(it.stocks.sum() == 0);
  }
  CHECK(total(blind.iterations[3]) == 6);
}

TEST_CASE("dynamic runs are deterministic per seed", "[loop][dynamics]") {
  Json doc = carry_world();
  doc["classes"][0]["sensor"] = {{"sigma", {{"h1", 0.5}}}, {"radius", 0}};
  doc["dynamics"] = {{"reset", false},
                     {"production", {{"h1", {{"pile", 1.5}}}}},
                     {"process_variance", 0.2}};
  const Scenario sc = scenario_of(doc);
  const std::string a = to_json(sc, 3, run(sc, 3), false).dump();
  CHECK(a == to_json(sc, 3, run(sc, 3), false).dump());
  CHECK(a != to_json(sc, 4, run(sc, 4), false).dump());
}

TEST_CASE("reset true is the loop without dynamics", "[loop][dynamics]") {
  const Json plain = carry_world();
  Json with_key = plain;
  with_key["dynamics"] = {{"reset", true}, {"process_variance", 0}};
  const Scenario a = scenario_of(plain);
  const Scenario b = scenario_of(with_key);
  CHECK_FALSE(b.dynamics.given());
  const std::string expected = to_json(a, 3, run(a, 3), false).dump();
  CHECK(to_json(b, 3, run(b, 3), false).dump() == expected);
  // And the world simulator is the old simulator when the truth resets.
  std::mt19937_64 rng(3);
  LoopOptions o = loop_options(a);
  o.planner.solver.threads = 1;
  o.planner.solver.time_limit_s = 10;
  CHECK(
      to_json(a, 3, run_loop(a, o, simulator_executor(a, rng)), false).dump() ==
      expected);
}

TEST_CASE("without reset the executor must report what the plan left",
          "[loop][dynamics]") {
  Json doc = carry_world();
  doc["dynamics"] = {{"reset", false}};
  const Scenario sc = scenario_of(doc);
  LoopOptions o = loop_options(sc);
  o.planner.solver.threads = 1;
  Executor team = [](const Plan& plan, int) {
    ExecutionOutcome out;
    out.executed = plan;
    return out;
  };
  try {
    run_loop(sc, o, team);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.diagnostics()[0].id == "loop.dynamics");
    CHECK(e.diagnostics()[0].location.json_path == "/dynamics/reset");
  }
}

TEST_CASE("without reset a reading of 0 reaches the filter as exact",
          "[loop][dynamics]") {
  Json doc = carry_world();
  doc["classes"][0]["sensor"] = {{"sigma", {{"h1", 0.5}}}, {"radius", 1}};
  for (bool reset : {false, true}) {
    INFO("reset " << reset);
    doc["dynamics"] = {{"reset", reset}};
    const Scenario sc = scenario_of(doc);
    std::mt19937_64 rng(5);
    const WorldExecutor simulator = world_simulator(rng);
    std::vector<ExecutionOutcome> outcomes;
    std::vector<Eigen::MatrixXd> truths;
    const WorldExecutor spy = [&](const Plan& plan, int i, const Belief& b,
                                  const Scenario& world) {
      truths.push_back(world.truth);
      outcomes.push_back(simulator(plan, i, b, world));
      return outcomes.back();
    };
    LoopOptions o = loop_options(sc);
    o.planner.solver.threads = 1;
    run_loop(sc, o, spy);
    REQUIRE(outcomes.size() == 3);
    int zeros = 0;
    for (size_t i = 0; i < outcomes.size(); ++i) {
      const Eigen::MatrixXd& seen = reset ? truths[i] : outcomes[i].left;
      for (const Observation& ob : outcomes[i].observations) {
        // z = 0 exactly where the observed stock is 0 (and only there).
        CHECK((ob.value == 0) == (seen(ob.resource, ob.state) == 0));
        if (ob.value == 0) {
          ++zeros;
          CHECK(ob.sigma == (reset ? 0.5 : 0.0));
        } else {
          CHECK(ob.sigma == 0.5);
        }
      }
    }
    CHECK(zeros > 0);  // base (and far) hold nothing
  }
}
