// Risk-aware stocks and repair during execution.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "catlas/belief.hpp"
#include "catlas/error.hpp"
#include "catlas/execution.hpp"
#include "catlas/loop.hpp"
#include "catlas/scenario.hpp"

using namespace catlas;

namespace {

// s -> p1 -> g, with a side pile p2 between p1 and g (s -> p1 -> p2 -> g
// takes 3 steps, s -> p1 -> g 2). The goal wants 3 units of h by t = 4. The
// truth: 1 unit at p1 and 4 at p2; the belief of the test: 4 at p1, nothing
// at p2. The robot senses one hop around it, exactly.
const char* kPiles = R"json({
  "name": "piles",
  "environment": {"states": [{"id": "s"}, {"id": "p1"}, {"id": "p2"}, {"id": "g", "labels": ["goal"]}],
                  "edges": [{"from": "s", "to": "s", "weight": 1}, {"from": "p1", "to": "p1", "weight": 1},
                            {"from": "p2", "to": "p2", "weight": 1}, {"from": "g", "to": "g", "weight": 1},
                            {"from": "s", "to": "p1", "weight": 1}, {"from": "p1", "to": "g", "weight": 1},
                            {"from": "p1", "to": "p2", "weight": 1}, {"from": "p2", "to": "g", "weight": 1}]},
  "resources": [{"name": "h", "divisible": true}],
  "classes": [{"name": "a", "capabilities": ["a"], "capacity": 10,
               "sensor": {"sigma": {"h": 0}, "radius": 1}}],
  "robots": [{"class": "a", "start": "s"}],
  "truth": {"h": {"p1": 1, "p2": 4}},
  "specification": "F[0,4] T(0, goal, {(a,1)}, {(h,3)})",
  "loop": {"alpha": 0, "decay": 0.8, "max_iterations": 4, "patience": 2, "seed": 3,
           "exploration_weight": 0}
})json";

PlannerOptions quiet_planner(const Scenario& sc) {
  PlannerOptions po = planner_options(sc);
  po.solver.threads = 1;
  po.solver.time_limit_s = 10;
  po.encoder.alpha = 0;
  return po;
}

std::string error_id(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.diagnostics().front().id;
  }
  return "";
}

}  // namespace

TEST_CASE("normal_quantile matches tabulated values", "[risk]") {
  CHECK(normal_quantile(0.5) == Approx(0).margin(1e-15));
  CHECK(normal_quantile(0.95) == Approx(1.6448536269514722).epsilon(1e-13));
  CHECK(normal_quantile(0.8) == Approx(0.8416212335729143).epsilon(1e-13));
  CHECK(normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-13));
  CHECK(normal_quantile(0.01) == Approx(-2.3263478740408408).epsilon(1e-13));
  CHECK(normal_quantile(1e-10) == Approx(-6.361340902404056).epsilon(1e-12));
  for (double p : {1e-6, 0.001, 0.02, 0.3, 0.7, 0.99})
    CHECK(normal_quantile(p) == Approx(-normal_quantile(1 - p)).epsilon(1e-12));
  // Φ(Φ⁻¹(p)) = p.
  for (double p : {0.001, 0.05, 0.2, 0.5, 0.8, 0.95, 0.999})
    CHECK(0.5 * std::erfc(-normal_quantile(p) / std::sqrt(2.0)) ==
          Approx(p).epsilon(1e-13));
}

TEST_CASE("normal_quantile and the risk stocks reach the smallest risk",
          "[risk]") {
  // Reference values by bisection on erfc at 50 digits.
  CHECK(normal_quantile(1e-300) ==
        Approx(-37.047096299361199237).epsilon(1e-14));
  CHECK(normal_quantile(2.2250738585072014e-308) ==
        Approx(-37.51937934714449982).epsilon(1e-14));
  // Subnormal p: the approximation alone (no Halley step).
  CHECK(normal_quantile(1e-310) ==
        Approx(-37.663060331949523651).epsilon(3e-9));
  CHECK(normal_quantile(9.99988671826831e-321) ==
        Approx(-38.269125348134019894).epsilon(3e-9));
  CHECK(normal_quantile(4.9406564584124654e-324) ==
        Approx(-38.467405617144346251).epsilon(3e-9));
  // Every ε that passes valid_risk has its stocks: 1 − ε rounds to 1 below
  // 1.1e-16, where the quantile's own check stopped catlas before.
  Scenario sc = parse_scenario(kPiles, "piles.json");
  const int Q = sc.env.num_states();
  Belief b{Eigen::MatrixXd::Zero(1, Q), Eigen::MatrixXd::Zero(1, Q)};
  b.mean(0, 1) = 100;
  b.variance(0, 1) = 1;
  for (double eps : {1e-17, 1e-300, 1e-320, 4.9406564584124654e-324}) {
    REQUIRE(valid_risk(eps));
    const Eigen::MatrixXd s = risk_stocks(sc, b, eps);
    CHECK(s(0, 1) == Approx(100 + normal_quantile(eps)).epsilon(1e-12));
  }
  CHECK(risk_stocks(sc, b, 4.9406564584124654e-324)(0, 1) ==
        Approx(100 - 38.467405617144346).epsilon(1e-8));
}

TEST_CASE("risk stocks: mean minus z sigma, clamped, floored", "[risk]") {
  Scenario sc = parse_scenario(kPiles, "piles.json");
  sc.resources.push_back(Resource{"box", false});
  const int Q = sc.env.num_states();
  Belief b{Eigen::MatrixXd::Zero(2, Q), Eigen::MatrixXd::Zero(2, Q)};
  b.mean(0, 1) = 10;  // h at p1: N(10, 4)
  b.variance(0, 1) = 4;
  b.mean(0, 2) = 1;  // h at p2: N(1, 9): its 5 % quantile is below 0
  b.variance(0, 2) = 9;
  b.mean(1, 1) = 10;  // box at p1: N(10, 4), indivisible
  b.variance(1, 1) = 4;
  b.mean(1, 3) = 2.5;  // box at g, known exactly
  // By hand: Φ⁻¹(0.95) = 1.6448536..., so 10 − 2·1.6448536 = 6.7102927.
  const Eigen::MatrixXd s5 = risk_stocks(sc, b, 0.05);
  CHECK(s5(0, 1) == Approx(10 - 2 * 1.6448536269514722).epsilon(1e-12));
  CHECK(s5(0, 2) == 0);
  CHECK(s5(1, 1) == 6);  // floored
  CHECK(s5(1, 3) == 2);
  // Φ⁻¹(0.8) = 0.8416212...: 10 − 2·0.8416212 = 8.3167575.
  const Eigen::MatrixXd s20 = risk_stocks(sc, b, 0.2);
  CHECK(s20(0, 1) == Approx(10 - 2 * 0.8416212335729143).epsilon(1e-12));
  CHECK(s20(0, 2) == 0);  // 1 − 3·0.84 < 0
  CHECK(s20(1, 1) == 8);
  // ε = 0 is the mean (planning_stocks).
  CHECK(risk_stocks(sc, b, 0) == planning_stocks(sc, b));
  CHECK(risk_stocks(sc, b, 0)(0, 2) == 1);
  CHECK(valid_risk(0));
  CHECK(valid_risk(0.49));
  CHECK(!valid_risk(0.5));
  CHECK(!valid_risk(-1e-9));
  CHECK(!valid_risk(std::nan("")));
}

TEST_CASE("scenario loop.risk must lie in 0 <= risk < 0.5", "[risk]") {
  auto with_risk = [](const std::string& value) {
    std::string text = kPiles;
    const std::string key = "\"exploration_weight\": 0}";
    text.replace(text.find(key), key.size(),
                 "\"exploration_weight\": 0, \"risk\": " + value + "}");
    return text;
  };
  CHECK(parse_scenario(with_risk("0.2"), "r.json").loop.risk == 0.2);
  CHECK(parse_scenario(kPiles, "r.json").loop.risk == 0);
  for (const char* bad : {"0.5", "0.7", "-0.1", "\"x\""}) {
    try {
      parse_scenario(with_risk(bad), "r.json");
      FAIL("accepted risk " << bad);
    } catch (const InputError& e) {
      CHECK(e.diagnostics().front().location.json_path == "/loop/risk");
      CHECK(e.diagnostics().front().location.file == "r.json");
    }
  }
  CHECK(error_id([&] { parse_scenario(with_risk("0.5"), "r.json"); }) ==
        "scenario.range");
}

TEST_CASE("repair recovers what the over-estimated pile cost", "[repair]") {
  const Scenario sc = parse_scenario(kPiles, "piles.json");
  const int Q = sc.env.num_states();
  Belief b{Eigen::MatrixXd::Zero(1, Q), Eigen::MatrixXd::Constant(1, Q, 1)};
  b.mean(0, sc.env.find_state("p1")) = 4;  // truth 1
  const PlannerOptions po = quiet_planner(sc);
  const PlanningResult planned =
      plan_round(sc, planning_stocks(sc, b), uniform_omega(sc), po);
  REQUIRE(planned.satisfaction == Approx(1));
  // Finishing the plan: the robot takes the 1 unit at p1 and the goal gets
  // 1 of its 3 (credit 1/3).
  const Execution finished = execute_plan(sc, planned.plan);
  CHECK(finished.report.satisfaction == Approx(1.0 / 3));

  // By hand: the robot is at p1 at t = 1 and finds 1 unit; it sees p2
  // (one hop) hold 4; p1 -> p2 -> g takes it to the goal at t = 3 <= 4 with
  // 1 + 2 units: the whole task, J_sat 1.
  RepairOptions ro;
  ro.planner = po;
  std::mt19937_64 rng(1);
  const RepairedPlan repaired = repair_plan(sc, planned.plan, b, ro, rng);
  REQUIRE(repaired.repairs.size() == 1);
  const RepairRecord& r = repaired.repairs.front();
  CHECK(r.time == 1);
  CHECK(r.trigger_time == 1);
  CHECK(r.robot == "a.1");
  CHECK(r.state == "p1");
  CHECK(r.resource == "h");
  CHECK(r.expected >= 3);
  CHECK(r.found == Approx(1));
  CHECK(r.satisfaction_before == Approx(1.0 / 3));
  CHECK(r.satisfaction_after == Approx(1));
  CHECK(r.satisfaction_planned == Approx(1));
  // The repaired plan keeps the prefix and is scored on the whole horizon by
  // the monitor.
  const Plan& p = repaired.plan;
  REQUIRE(p.robots.size() == 1);
  REQUIRE(static_cast<int>(p.robots[0].timeline.size()) == sc.horizon + 1);
  CHECK(p.robots[0].timeline[0].state == "s");
  CHECK(p.robots[0].timeline[1].state == "p1");
  CHECK(p.robots[0].timeline[2].state == "p2");
  const Execution done = execute_plan(sc, p);
  CHECK(done.report.feasible);
  CHECK(done.report.satisfaction == Approx(1));
  CHECK(monitor_plan(sc, done.executed, sc.truth).satisfaction == Approx(1));

  // No shortfall (the belief is the truth): the plan is left as it is.
  const Belief exact{sc.truth, Eigen::MatrixXd::Zero(1, Q)};
  const PlanningResult right =
      plan_round(sc, planning_stocks(sc, exact), uniform_omega(sc), po);
  std::mt19937_64 rng2(1);
  const RepairedPlan untouched = repair_plan(sc, right.plan, exact, ro, rng2);
  CHECK(untouched.repairs.empty());
  CHECK(to_json(untouched.plan) == to_json(right.plan));
  CHECK(rng2() == std::mt19937_64(1)());  // and draws nothing

  // When the truth carries over (dynamics.reset false) the repair is made on
  // the whole horizon with the prefix pinned, at the pickup itself: the
  // same recovery.
  Scenario carried = sc;
  carried.dynamics.reset = false;
  std::mt19937_64 rng3(1);
  const RepairedPlan kept = repair_plan(carried, planned.plan, b, ro, rng3);
  REQUIRE(kept.repairs.size() == 1);
  CHECK(kept.repairs.front().time == 1);
  CHECK(kept.repairs.front().accepted);
  CHECK(kept.repairs.front().satisfaction_before == Approx(1.0 / 3));
  CHECK(kept.repairs.front().satisfaction_after == Approx(1));
  CHECK(kept.plan.robots[0].timeline[1].state == "p1");
  CHECK(execute_plan(carried, kept.plan).report.satisfaction == Approx(1));
}

// s -> p1 -> m -> g, one step each: the robot fetches h at p1 (and, in the
// second case, more at m) and carries it through to the goal.
std::string carried_through(const std::string& truth) {
  return R"json({
  "name": "carried",
  "environment": {"states": [{"id": "s"}, {"id": "p1"}, {"id": "m"}, {"id": "g", "labels": ["goal"]}],
                  "edges": [{"from": "s", "to": "s", "weight": 1}, {"from": "p1", "to": "p1", "weight": 1},
                            {"from": "m", "to": "m", "weight": 1}, {"from": "g", "to": "g", "weight": 1},
                            {"from": "s", "to": "p1", "weight": 1}, {"from": "p1", "to": "m", "weight": 1},
                            {"from": "m", "to": "g", "weight": 1}]},
  "resources": [{"name": "h", "divisible": true}],
  "classes": [{"name": "a", "capabilities": ["a"], "capacity": 10,
               "sensor": {"sigma": {"h": 0}, "radius": 0}}],
  "robots": [{"class": "a", "start": "s"}],
  "truth": )json" +
         truth + R"json(,
  "specification": "F[0,5] T(0, goal, {(a,1)}, {(h,4)})",
  "loop": {"alpha": 0, "max_iterations": 2, "seed": 3, "exploration_weight": 0}
})json";
}

TEST_CASE("a deficit carried on is no new trigger, a new short pile is one",
          "[repair]") {
  for (const bool second_pile : {false, true}) {
    INFO("a second short pile at m: " << second_pile);
    // Believed: 4 at p1 (then 2 at p1 and 2 at m); true: 1 (then 0.5 at m).
    // Stocks that carry over: the repair pinned on the whole horizon, taken
    // only when it satisfies more than going on.
    Scenario sc = parse_scenario(
        carried_through(second_pile ? R"({"h": {"p1": 1, "m": 0.5}})"
                                    : R"({"h": {"p1": 1}})"),
        "carried.json");
    sc.dynamics.reset = false;
    const int Q = sc.env.num_states();
    Belief b{Eigen::MatrixXd::Zero(1, Q), Eigen::MatrixXd::Constant(1, Q, 1)};
    b.mean(0, sc.env.find_state("p1")) = second_pile ? 2 : 4;
    if (second_pile) b.mean(0, sc.env.find_state("m")) = 2;
    const PlannerOptions po = quiet_planner(sc);
    const PlanningResult planned =
        plan_round(sc, planning_stocks(sc, b), uniform_omega(sc), po);
    REQUIRE(planned.satisfaction == Approx(1));
    // The plan carries h out of p1 at t = 1 and out of m at t = 2.
    std::vector<int> departures;
    for (const Carry& c : planned.plan.robots[0].carry)
      departures.push_back(c.t);
    REQUIRE(departures == std::vector<int>{1, 2});
    RepairOptions ro;
    ro.planner = po;
    const RepairedPlan repaired =
        repair_plan(sc, planned.plan, b, ro, std::mt19937_64(1));
    // Nothing else to fetch: every repair is declined. At m the robot leaves
    // short by what it lacked at p1 (nothing new learned: no trigger) or by
    // more (m's pile is short too: a trigger there).
    std::vector<int> triggers;
    for (const RepairRecord& r : repaired.repairs) {
      CHECK_FALSE(r.accepted);
      CHECK(r.state == (r.trigger_time == 1 ? "p1" : "m"));
      triggers.push_back(r.trigger_time);
    }
    CHECK(triggers ==
          (second_pile ? std::vector<int>{1, 2} : std::vector<int>{1}));
    CHECK(to_json(repaired.plan) == to_json(planned.plan));
  }
}

TEST_CASE("the loop with repair: recorded, deterministic, off unchanged",
          "[repair]") {
  // A prior that believes 2 units everywhere: the first plans pick up where
  // there is less.
  std::string text = kPiles;
  const std::string key = "\"loop\":";
  text.replace(
      text.find(key), key.size(),
      "\"belief\": {\"prior_mean\": 2, \"prior_variance\": 1}, " + key);
  const Scenario sc = parse_scenario(text, "piles.json");
  auto run = [&](bool repair, unsigned long long seed, double risk = 0) {
    LoopOptions lo = loop_options(sc);
    lo.planner.solver.threads = 1;
    lo.planner.solver.time_limit_s = 10;
    lo.settings.risk = risk;
    lo.repair = repair;
    std::mt19937_64 rng(seed);
    const WorldExecutor ex =
        repair ? repairing_simulator(rng, lo) : world_simulator(rng);
    return to_json(sc, seed, run_loop(sc, lo, ex), false);
  };
  const nlohmann::json off = run(false, 3);
  const nlohmann::json on = run(true, 3);
  CHECK(on == run(true, 3));  // determinism per seed
  CHECK(off == run(false, 3));
  for (const auto& it : off["iterations"]) CHECK(!it.contains("repairs"));
  REQUIRE(on["iterations"].is_array());
  for (const auto& it : on["iterations"]) {
    REQUIRE(it.contains("repairs"));
    CHECK(it["satisfaction_executed"].get<double>() >=
          it["satisfaction_planned"].get<double>() - 1e-6);
    for (const auto& r : it["repairs"]) {
      CHECK(r["trigger"]["state"].is_string());
      CHECK(r["satisfaction_after"].get<double>() >= 0);
    }
  }
  // The run without repair through the plain simulator is the loop as it
  // always was: the same records as repair on with the repairs left out,
  // as long as no repair was made.
  bool any = false;
  for (const auto& it : on["iterations"]) any = any || !it["repairs"].empty();
  if (!any) {
    nlohmann::json stripped = on;
    for (auto& it : stripped["iterations"]) it.erase("repairs");
    CHECK(stripped == off);
  }
  // The journal reads the repair records back whole, what stopped their
  // rounds among them (a resumed run writes what the run would have).
  {
    LoopOptions lo = loop_options(sc);
    lo.planner.solver.threads = 1;
    lo.planner.solver.time_limit_s = 10;
    lo.repair = true;
    std::mt19937_64 rng(3);
    LoopResult r = run_loop(sc, lo, repairing_simulator(rng, lo));
    int records = 0;
    for (IterationRecord& it : r.iterations)
      for (RepairRecord& x : it.repairs) {
        x.stopped_by = records++ % 2 ? "work" : "time_limit";
      }
    REQUIRE(records > 0);
    nlohmann::json file = to_json(sc, 3, r);
    file["resume"] = loop_state_to_json(sc, r, rng, {});
    LoopState back = read_loop_state(sc, file, "journal.json");
    back.result.repair = true;  // the resumed run's options say so
    CHECK(to_json(sc, 3, back.result, false) == to_json(sc, 3, r, false));
    for (size_t i = 0; i < r.iterations.size(); ++i)
      for (size_t k = 0; k < r.iterations[i].repairs.size(); ++k)
        CHECK(back.result.iterations[i].repairs[k].stopped_by ==
              r.iterations[i].repairs[k].stopped_by);
  }
  // With risk, the records carry ε and the satisfaction on the mean.
  const nlohmann::json risky = run(false, 3, 0.2);
  for (const auto& it : risky["iterations"]) {
    CHECK(it["risk"] == 0.2);
    CHECK(it["satisfaction_planned_mean"].get<double>() >=
          it["satisfaction_planned"].get<double>() - 1e-6);
  }
}

TEST_CASE("repair handles other shapes and stocks that carry over",
          "[repair]") {
  Scenario sc = parse_scenario(kPiles, "piles.json");
  CHECK_FALSE(repair_unsupported(sc).has_value());
  // G[3,4]: the goal holds 3 units at t = 3 and at t = 4 (two claims). The
  // plan relies on 4 units at p1 (truth 1); the repair at the pickup sees
  // p2 and fetches from there.
  std::string g = kPiles;
  const std::string f = "F[0,4] T(0, goal, {(a,1)}, {(h,3)})";
  g.replace(g.find(f), f.size(), "G[3,4] T(0, goal, {(a,1)}, {(h,2)})");
  const Scenario held = parse_scenario(g, "held.json");
  CHECK_FALSE(repair_unsupported(held).has_value());
  const int Q = held.env.num_states();
  Belief b{Eigen::MatrixXd::Zero(1, Q), Eigen::MatrixXd::Constant(1, Q, 1)};
  b.mean(0, held.env.find_state("p1")) = 4;
  const PlannerOptions po = quiet_planner(held);
  const PlanningResult planned =
      plan_round(held, planning_stocks(held, b), uniform_omega(held), po);
  REQUIRE(planned.satisfaction == Approx(1));
  const double before = execute_plan(held, planned.plan).report.satisfaction;
  CHECK(before < 1);
  RepairOptions ro;
  ro.planner = po;
  const RepairedPlan repaired =
      repair_plan(held, planned.plan, b, ro, std::mt19937_64(1));
  REQUIRE(!repaired.repairs.empty());
  const RepairRecord& r = repaired.repairs.front();
  CHECK(r.cause == "shortfall");
  CHECK(r.state == "p1");
  CHECK(r.accepted);
  CHECK(r.satisfaction_before == Approx(before));
  const Execution done = execute_plan(held, repaired.plan);
  CHECK(done.report.feasible);
  CHECK(done.report.satisfaction > before + 1e-6);
  CHECK(done.report.satisfaction == Approx(r.satisfaction_after));
  // The prefix up to the repair stays as executed.
  for (int t = 0; t <= r.time; ++t)
    CHECK(repaired.plan.robots[0].timeline[t] ==
          planned.plan.robots[0].timeline[t]);
  sc.dynamics.reset = false;
  CHECK_FALSE(repair_unsupported(sc).has_value());
}
