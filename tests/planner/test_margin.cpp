// The margin (src/planner/margin_lp.cpp: spread_margin, the LP on an
// optimal solution's robot flows; src/planner/margin.cpp: add_margin and
// add_top_ups, the plan-level top-ups and detours), against a belief that
// over-estimates. By hand on tiny maps, and over every plan of a tiny
// instance: the margin never lowers J_sat or J_exp on the planning stocks
// and keeps the plan feasible (the monitor) or the assignment feasible
// (every row of the model).
#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "catlas/execution.hpp"
#include "catlas/milp.hpp"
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
#include "planner/improve.hpp"
#include "planner/margin_lp.hpp"
#include "planner/tiny_setups.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;

namespace {

PlannerOptions pure_satisfaction(bool heuristic) {
  return exact_planner(heuristic, 10);
}

Plan margin_plan(const Scenario& sc, const Plan& plan,
                 const Eigen::MatrixXd& stocks, const Eigen::VectorXd& omega) {
  const std::optional<Schedule> s = resolve(sc, plan);
  REQUIRE(s);
  return to_plan(sc, add_margin(sc, *s, stocks, omega));
}

}  // namespace

TEST_CASE("planner margin tops up a delivery with stock nothing uses",
          "[planner][margin]") {
  // store a - b - depot c; the depot wants 2 fuel; capacity 5.
  const char* spec = "F[2,3] T(0, depot, {(carry,1)}, {(fuel,2)})";
  auto fuel_at = [](const Plan& p, const std::string& to) {
    double sum = 0;
    for (const Carry& c : p.robots.at(0).carry)
      if (c.to == to && c.amounts.count("fuel")) sum += c.amounts.at("fuel");
    return sum;
  };
  // Planned on stocks a 0.4, b 1.6, the plan must use every unit.
  const Scenario tight = carry_setup(R"({"fuel": 5})", kFuelWater,
                                     R"({"fuel": {"a": 0.4, "b": 1.6}})", spec)
                             .build();
  PlanningResult r;
  REQUIRE_NOTHROW(r = plan_round(tight, tight.truth, uniform_omega(tight),
                                 pure_satisfaction(true)));
  REQUIRE(r.satisfaction == Approx(1));
  REQUIRE(fuel_at(r.plan, "c") == Approx(2));
  // No spare stock: nothing to add.
  CHECK(fuel_at(margin_plan(tight, r.plan, tight.truth, uniform_omega(tight)),
                "c") == Approx(2));

  // A belief with 2.6 spare at a: the margin takes it along (the simulator
  // picks up at b only what the load still lacks), and the plan then
  // survives a truth with only 0.5 at b.
  const Scenario sc = carry_setup(R"({"fuel": 5})", kFuelWater,
                                  R"({"fuel": {"a": 3, "b": 0.5}})", spec)
                          .build();
  Eigen::MatrixXd belief = sc.truth;
  belief(sc.find_resource("fuel"), sc.env.find_state("b")) = 1.6;
  const Plan topped = margin_plan(sc, r.plan, belief, uniform_omega(sc));
  CHECK(fuel_at(topped, "b") == Approx(3));
  CHECK(fuel_at(topped, "c") == Approx(4.6));  // b has nothing spare
  const MonitorReport on_belief = monitor_plan(sc, topped, belief);
  CHECK(on_belief.feasible);
  CHECK(on_belief.satisfaction == Approx(1));
  CHECK(execute_plan(sc, r.plan).report.satisfaction < 1 - 1e-6);
  CHECK(execute_plan(sc, topped).report.satisfaction == Approx(1));

  // Within capacity: with capacity 2.5 the top-up stops at 2.5.
  const Scenario small =
      carry_setup(R"({"fuel": 2.5})", kFuelWater, R"({"fuel": {"b": 3}})", spec)
          .build();
  CHECK(fuel_at(margin_plan(small, r.plan, belief, uniform_omega(small)),
                "c") == Approx(2.5));
}

TEST_CASE("planner margin detours through spare stock when there is time",
          "[planner][margin]") {
  // store a - b - depot c, and d off the route at b. The plan fetches 2
  // fuel from a by k = 2 and waits at the depot until 5; the belief has 1
  // spare fuel at d, which a → b → d → b → c (arriving at 4) takes along.
  Setup s;
  s.states = R"([{"id": "a", "labels": ["store"]}, {"id": "b"},
                 {"id": "c", "labels": ["depot"]}, {"id": "d"}])";
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
    {"from": "b", "to": "c", "weight": 1}, {"from": "c", "to": "b", "weight": 1},
    {"from": "b", "to": "d", "weight": 1}, {"from": "d", "to": "b", "weight": 1}])";
  s.resources = kFuelWater;
  s.classes = R"([{"name": "C", "capabilities": ["carry"], "capacity": 5}])";
  s.robots = R"([{"class": "C", "start": "a"}])";
  s.truth = R"({"fuel": {"a": 1.5, "d": 1}})";  // a is over-estimated
  s.spec = "F[4,5] T(0, depot, {(carry,1)}, {(fuel,2)})";
  const Scenario sc = s.build();
  Eigen::MatrixXd belief = sc.truth;
  belief(sc.find_resource("fuel"), sc.env.find_state("a")) = 2;

  Plan hand;
  hand.horizon = sc.horizon;
  RobotPlan rp = robot_at({"a", "b", "c", "c", "c", "c"});
  rp.carry = {Carry{0, "a", "b", {{"fuel", 2}}},
              Carry{1, "b", "c", {{"fuel", 2}}}};
  hand.robots = {rp};
  hand.claims = {Claim{0, 4, 1}};
  hand.stocks = {{"fuel", {{"a", 2}, {"d", 1}}}};
  REQUIRE(monitor_plan(sc, hand, belief).satisfaction == Approx(1));
  REQUIRE(execute_plan(sc, hand).report.satisfaction < 1 - 1e-6);

  const Plan m = margin_plan(sc, hand, belief, uniform_omega(sc));
  std::vector<std::string> at;
  for (const auto& step : m.robots.at(0).timeline) at.push_back(step.state);
  CHECK(at == std::vector<std::string>{"a", "b", "d", "b", "c", "c"});
  REQUIRE(m.robots.at(0).carry.size() == 4);
  CHECK(m.robots.at(0).carry.back().amounts.at("fuel") == Approx(3));
  const MonitorReport on_belief = monitor_plan(sc, m, belief);
  CHECK(on_belief.feasible);
  CHECK(on_belief.satisfaction == Approx(1));
  CHECK(execute_plan(sc, m).report.satisfaction == Approx(1));

  // No time to spare (the robot leaves a at 2 and is at the depot at 4):
  // the plan comes back as it was.
  Plan late = hand;
  late.robots[0].timeline = robot_at({"a", "a", "a", "b", "c", "c"}).timeline;
  late.robots[0].carry = {Carry{2, "a", "b", {{"fuel", 2}}},
                          Carry{3, "b", "c", {{"fuel", 2}}}};
  REQUIRE(monitor_plan(sc, late, belief).feasible);
  const Plan same = margin_plan(sc, late, belief, uniform_omega(sc));
  CHECK(same.robots.at(0).carry.back().amounts.at("fuel") == Approx(2));
  CHECK(same.robots.at(0).timeline.at(2).state == "a");
}

namespace {

// The star of "margin spreads": the store a with b (mid) and c (right) one
// step away each, K = 2; two carriers at a, 10 fuel there; b and c want 4
// each.
Setup star() {
  Setup s = relay_setup();
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "b", "to": "b", "weight": 1},
    {"from": "c", "to": "c", "weight": 1}, {"from": "a", "to": "b", "weight": 1},
    {"from": "b", "to": "a", "weight": 1}, {"from": "a", "to": "c", "weight": 1},
    {"from": "c", "to": "a", "weight": 1}])";
  s.truth = R"({"fuel": {"a": 10}})";
  s.spec =
      "F[0,2] T(0, mid, {(x,1)}, {(fuel,4)}) && "
      "F[0,2] T(0, right, {(x,1)}, {(fuel,4)})";
  return s;
}

SolverOptions exact_options() {
  SolverOptions so;
  so.mip_gap = 0;
  so.threads = 1;
  so.presolve = Presolve::kOff;  // as the planner solves (docs/cbc.md)
  so.time_limit_s = 60;  // a safety net: these models solve in milliseconds
  return so;
}

// The largest breach of a bound, of integrality or of a row by `x`.
double worst_breach(const MilpModel& m, const std::vector<double>& x) {
  double worst = 0;
  for (int j = 0; j < m.num_variables(); ++j) {
    const Variable& v = m.variable(j);
    worst = std::max({worst, v.lb - x[j], x[j] - v.ub});
    if (v.type != VarType::kContinuous)
      worst = std::max(worst, std::abs(x[j] - std::round(x[j])));
  }
  for (const Row& r : m.rows()) {
    double activity = 0;
    for (size_t i = 0; i < r.index.size(); ++i)
      activity += r.coef[i] * x[r.index[i]];
    worst = std::max({worst, r.lo - activity, activity - r.hi});
  }
  return worst;
}

}  // namespace

TEST_CASE("margin LP: spare stock spread evenly, the solution kept feasible",
          "[planner][margin]") {
  // The optimum (J_sat 1) needs 4 at b and 4 at c; 2 units are spare. The
  // LP maximises the least relative surplus m: 4·(1 + m) at both regions
  // from 10 gives m = 1/4, 5 at each when its claim is paid.
  const Scenario sc = star().build();
  EncoderOptions eo;
  eo.alpha = 0;
  const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  auto cbc = make_cbc_solver();
  const SolveResult r = cbc->solve(enc.model, exact_options());
  REQUIRE(r.status == SolveStatus::kOptimal);
  REQUIRE(r.objective == Approx(1).margin(1e-6));
  const std::vector<double> spread =
      spread_margin(sc, enc, r.values, exact_options(), *cbc);
  REQUIRE(spread.size() == r.values.size());
  // Still an assignment of the model, with no less J_sat and objective, and
  // the robot flows unchanged.
  CHECK(worst_breach(enc.model, spread) <= 1e-6);
  CHECK(value_of(enc.satisfaction, spread) >=
        value_of(enc.satisfaction, r.values) - 1e-9);
  CHECK(enc.model.objective_value(spread) >=
        enc.model.objective_value(r.values) - 1e-9);
  enc.for_each_robot_flow([&](int v) { CHECK(spread[v] == r.values[v]); });
  // The decoded plan: feasible, J_sat 1, and 5 fuel at each region state
  // when its claim is paid.
  const Plan plan = to_plan(sc, decode_schedule(sc, enc, spread));
  const MonitorReport replay = monitor_plan(sc, plan, sc.truth);
  REQUIRE(replay.feasible);
  CHECK(replay.satisfaction == Approx(1));
  int paid = 0;
  for (const Claim& c : plan.claims) {
    if (c.credit <= 1e-9) continue;
    ++paid;
    const int q = sc.env.find_state(c.task == 0 ? "b" : "c");
    CHECK(replay.stocks.at(c.t)(0, q) == Approx(5).margin(1e-6));
  }
  CHECK(paid == 2);
}

TEST_CASE("margin LP: nothing to protect gives the solution back",
          "[planner][margin]") {
  // No resource task: no claim relies on a stock; the solution is returned
  // as it is.
  Setup s;
  s.spec = "F[0,2] T(0, right, {(x,1)})";
  const Scenario sc = s.build();
  EncoderOptions eo;
  eo.alpha = 0;
  const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  auto cbc = make_cbc_solver();
  const SolveResult r = cbc->solve(enc.model, exact_options());
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(spread_margin(sc, enc, r.values, exact_options(), *cbc) == r.values);
  // Nor when the stock pays nothing (no claim with credit): 0 fuel.
  const Scenario empty = carry_setup("5", kFuelWater, "{}",
                                     "F[2,2] T(0, depot, {(carry,1)}, "
                                     "{(fuel,2)})")
                             .build();
  const Encoding none = encode(empty, empty.truth, uniform_omega(empty), eo);
  const SolveResult z = cbc->solve(none.model, exact_options());
  REQUIRE(has_solution(z.status));
  CHECK(spread_margin(empty, none, z.values, exact_options(), *cbc) ==
        z.values);
}

TEST_CASE("margin: every plan of a tiny instance keeps J_sat and J_exp",
          "[planner][margin]") {
  // store a - b - depot c, one carrier of capacity 3; 2 fuel at a and 1 at
  // b, the depot wants 2 by 2 or 3. Every plan of the brute force's search
  // (trajectories, whole loads, claims), executed on the stocks: add_margin
  // and add_top_ups return plans the monitor finds feasible on those stocks
  // with no lower J_sat and no lower J_exp (Ω uniform, radius 0).
  const Scenario sc =
      carry_setup("3", kFuelWater, R"({"fuel": {"a": 2, "b": 1}})",
                  "F[2,3] T(0, depot, {(carry,1)}, {(fuel,2)})")
          .build();
  const Eigen::VectorXd omega = uniform_omega(sc);
  long long checked = 0, changed = 0;
  BruteForceOptions search;
  search.max_plans = 5000;
  search.accept = [&](const Plan& raw) {
    const Plan plan = execute_plan(sc, raw).executed;
    const MonitorReport before = monitor_plan(sc, plan, sc.truth);
    REQUIRE(before.feasible);
    const std::optional<Schedule> s = resolve(sc, plan);
    REQUIRE(s);
    const double explored = exploration_value(sc, *s, omega);
    for (bool detours : {true, false}) {
      const Schedule out = detours ? add_margin(sc, *s, sc.truth, omega)
                                   : add_top_ups(sc, *s, sc.truth, omega);
      const Plan p = to_plan(sc, out);
      const MonitorReport after = monitor_plan(sc, p, sc.truth);
      INFO("plan " << checked << (detours ? ", add_margin" : ", add_top_ups"));
      CHECK(after.feasible);
      CHECK(after.satisfaction >= before.satisfaction - 1e-9);
      CHECK(exploration_value(sc, out, omega) >= explored - 1e-9);
      bool same = out.robots.size() == s->robots.size();
      for (size_t j = 0; same && j < out.robots.size(); ++j) {
        const auto& mine = out.robots[j].shipments;
        const auto& theirs = s->robots[j].shipments;
        same = mine.size() == theirs.size();
        for (size_t i = 0; same && i < mine.size(); ++i)
          same = mine[i].amounts == theirs[i].amounts;
      }
      changed += !same;
    }
    ++checked;
    return false;  // nothing to score: the search only enumerates
  };
  const Best best = brute_force(sc, 0, omega, search);
  CHECK(best.complete);
  CHECK(checked > 50);
  // Some plans leave stock on the way that a top-up takes along.
  CHECK(changed > 0);
}

TEST_CASE("margin: detours keep J_sat and J_exp over a tiny instance's plans",
          "[planner][margin]") {
  // The detour map: store a - b - depot c, and d off the route at b (b and
  // d cannot be waited at); capacity 5; 2 fuel at a and 1 at d; the depot
  // wants 2 at 4 or 5. The brute force's plans (the first 3000 of its
  // search), executed on the stocks: add_margin returns plans the monitor
  // finds feasible with no lower J_sat and no lower J_exp, and some take
  // the spare fuel at d along.
  Setup s;
  s.states = R"([{"id": "a", "labels": ["store"]}, {"id": "b"},
                 {"id": "c", "labels": ["depot"]}, {"id": "d"}])";
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
    {"from": "b", "to": "c", "weight": 1}, {"from": "c", "to": "b", "weight": 1},
    {"from": "b", "to": "d", "weight": 1}, {"from": "d", "to": "b", "weight": 1}])";
  s.resources = kFuelWater;
  s.classes = R"([{"name": "C", "capabilities": ["carry"], "capacity": 5}])";
  s.robots = R"([{"class": "C", "start": "a"}])";
  s.truth = R"({"fuel": {"a": 2, "d": 1}})";
  s.spec = "F[4,5] T(0, depot, {(carry,1)}, {(fuel,2)})";
  const Scenario sc = s.build();
  const Eigen::VectorXd omega = uniform_omega(sc);
  const int fuel = sc.find_resource("fuel"), depot = sc.env.find_state("c"),
            spare = sc.env.find_state("d");
  long long checked = 0, detours = 0;
  BruteForceOptions search;
  search.max_plans = 3000;
  search.first_plans = true;
  search.accept = [&](const Plan& raw) {
    const Plan plan = execute_plan(sc, raw).executed;
    const MonitorReport before = monitor_plan(sc, plan, sc.truth);
    REQUIRE(before.feasible);
    const std::optional<Schedule> sched = resolve(sc, plan);
    REQUIRE(sched);
    const Schedule out = add_margin(sc, *sched, sc.truth, omega);
    const MonitorReport after = monitor_plan(sc, to_plan(sc, out), sc.truth);
    INFO("plan " << checked);
    CHECK(after.feasible);
    CHECK(after.satisfaction >= before.satisfaction - 1e-9);
    CHECK(exploration_value(sc, out, omega) >=
          exploration_value(sc, *sched, omega) - 1e-9);
    // A detour: the plan goes through d where the input did not, and
    // more fuel reaches the depot by the end.
    auto visits_d = [&](const Schedule& p) {
      for (const Step& st : p.robots[0].steps)
        if (st.state == spare) return true;
      return false;
    };
    const int K = sc.horizon;
    detours += visits_d(out) && !visits_d(*sched) &&
               after.stocks.at(K)(fuel, depot) >
                   before.stocks.at(K)(fuel, depot) + 1e-9;
    ++checked;
    return false;  // nothing to score: the search only enumerates
  };
  brute_force(sc, 0, omega, search);
  CHECK(checked > 100);
  CHECK(detours > 0);
}
