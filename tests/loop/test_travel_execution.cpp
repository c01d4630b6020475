// Execution that samples: the iteration's draw (durations, closed
// edges, breakdowns), a plan as it happens under it, and the simulator's
// executed plans, which the monitor replays.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "catlas/execution.hpp"
#include "catlas/loop.hpp"
#include "catlas/monitor.hpp"
#include "catlas/scenario.hpp"
#include "catlas/travel.hpp"

using namespace catlas;

namespace {

std::string data(const std::string& name) {
  return std::string(CATLAS_SOURCE_DIR) + "/tests/data/travel/" + name;
}

RobotPlan robot(const Scenario& sc, int j,
                const std::vector<std::string>& entries,
                std::vector<Carry> carry = {}) {
  RobotPlan r;
  r.id = sc.robots[j].id;
  r.cls = sc.classes[sc.robots[j].cls].name;
  r.start = sc.env.state(sc.robots[j].start).id;
  for (const auto& e : entries) {
    auto arrow = e.find('>');
    r.timeline.push_back(
        arrow == std::string::npos
            ? PlanStep::at(e)
            : PlanStep::edge(e.substr(0, arrow), e.substr(arrow + 1)));
  }
  r.carry = std::move(carry);
  return r;
}

std::vector<std::string> entries(const RobotPlan& r) {
  std::vector<std::string> out;
  for (const PlanStep& s : r.timeline)
    out.push_back(s.on_edge() ? s.from + ">" + s.to : s.state);
  return out;
}

using Entries = std::vector<std::string>;

// A draw that closes nothing, breaks nothing down and draws every duration
// of an edge with a distribution from `law`.
TravelDraw quiet_draw(const Scenario& sc, TravelLaw law) {
  TravelDraw d;
  d.closed.assign(sc.env.num_edges(), 0);
  d.breakdown.assign(sc.robots.size(), sc.horizon + 1);
  d.law = std::move(law);
  d.seed = 7;
  return d;
}

// The law with edge (u, v) sure to take its i-th duration.
TravelLaw sure(const Scenario& sc, const std::string& u, const std::string& v,
               size_t i) {
  TravelLaw law = model_law(sc);
  const int e = sc.env.find_edge(sc.env.find_state(u), sc.env.find_state(v));
  for (size_t k = 0; k < law[e].size(); ++k) law[e][k] = k == i ? 1 : 0;
  return law;
}

// a -> b: weight 2, durations 2 or 4; b -> c weight 1; c -> a weight 1;
// waits at a and c, at b only when `wait_at_b`. One robot at a; the task: a
// robot at c at some t in [4, 6] (K = 6).
Scenario line(bool wait_at_b) {
  std::string edges = R"J([{"from": "a", "to": "a", "weight": 1},
      {"from": "c", "to": "c", "weight": 1},
      {"from": "a", "to": "b", "weight": 2,
       "durations": [{"steps": 2, "p": 0.5}, {"steps": 4, "p": 0.5}]},
      {"from": "b", "to": "c", "weight": 1}, {"from": "c", "to": "a", "weight": 1})J";
  if (wait_at_b) edges += R"J(, {"from": "b", "to": "b", "weight": 1})J";
  return parse_scenario(
      R"J({"environment": {"states": [{"id": "a"}, {"id": "b"},
                                     {"id": "c", "labels": ["goal"]}],
          "edges": )J" +
          edges + R"J(]},
          "resources": [], "classes": [{"name": "r", "capabilities": ["r"],
                                        "capacity": 0}],
          "robots": [{"class": "r", "start": "a"}],
          "specification": "F[4,6] T(0, goal, {(r,1)})"})J",
      "line.json");
}

}  // namespace

TEST_CASE("the draw of an iteration", "[travel][execution]") {
  const Scenario sc = load_scenario(data("diamond.json"));
  std::mt19937_64 a(3), b(3);
  const TravelDraw x = draw_travel(sc, true_law(sc), a);
  const TravelDraw y = draw_travel(sc, true_law(sc), b);
  CHECK(x.seed == y.seed);
  CHECK(x.closed == y.closed);
  CHECK(x.breakdown == y.breakdown);
  CHECK(a == b);
  // The same (robot, n) gives the same duration; the edge is the law's.
  const int sa = sc.env.find_edge(0, 1);
  CHECK(x.duration(sc, 0, 5, sa) == y.duration(sc, 0, 5, sa));
  // Durations follow the law: 20 000 draws, within 4 standard errors.
  int three = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) three += x.duration(sc, k % 2, k, sa) == 3;
  const double se = std::sqrt(0.1 * 0.9 / n);
  CHECK(std::abs(three / double(n) - 0.1) < 4 * se);
  // Closures: 5 % of the iterations close s -> b.
  const int sb = sc.env.find_edge(0, 2);
  std::mt19937_64 rng(11);
  int closed = 0;
  for (int k = 0; k < n; ++k)
    closed += draw_travel(sc, true_law(sc), rng).closed[sb];
  CHECK(std::abs(closed / double(n) - 0.05) < 4 * std::sqrt(0.05 * 0.95 / n));
  // Breakdowns: geometric, P(F <= K) = 1 − (1 − f)^K.
  Scenario fragile = sc;
  fragile.classes[0].failure = 0.1;
  int broken = 0, at_one = 0;
  for (int k = 0; k < n; ++k) {
    const TravelDraw d = draw_travel(fragile, true_law(fragile), rng);
    broken += d.breakdown[0] <= fragile.horizon;
    at_one += d.breakdown[0] == 1;
  }
  const double p = 1 - std::pow(0.9, fragile.horizon);
  CHECK(std::abs(broken / double(n) - p) < 4 * std::sqrt(p * (1 - p) / n));
  CHECK(std::abs(at_one / double(n) - 0.1) < 4 * std::sqrt(0.09 / n));
  // Without travel uncertainty nothing is drawn.
  Scenario plain = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                 "/examples/tiny-line.json");
  std::mt19937_64 c(5), d(5);
  draw_travel(plain, true_law(plain), c);
  CHECK(c == d);
}

TEST_CASE("a plan as it happens: late, closed, broken down",
          "[travel][execution]") {
  const Scenario sc = load_scenario(data("detour.json"));
  Plan fast;
  fast.horizon = sc.horizon;
  fast.robots = {robot(sc, 0, {"s", "s>m", "m", "g", "g", "g"})};
  CHECK(monitor_plan(sc, fast, sc.truth).satisfaction == 1);
  // On time.
  Realisation r = realise_plan(sc, fast, quiet_draw(sc, sure(sc, "s", "m", 0)));
  CHECK(entries(r.plan.robots[0]) == entries(fast.robots[0]));
  CHECK(r.events.as_planned());
  REQUIRE(r.events.traversals.size() == 2);
  CHECK(r.events.traversals[0].steps == 2);
  // Late: 6 steps, still on the crossing at K = 5.
  r = realise_plan(sc, fast, quiet_draw(sc, sure(sc, "s", "m", 1)));
  CHECK(entries(r.plan.robots[0]) ==
        Entries{"s", "s>m", "s>m", "s>m", "s>m", "s>m"});
  CHECK(r.events.deviation == 2);
  CHECK(r.events.late == 1);
  MonitorReport m = monitor_plan(sc, r.plan, sc.truth);
  CHECK(m.feasible);
  CHECK(m.satisfaction == 0);
  // Closed: it stays at s.
  TravelDraw closed = quiet_draw(sc, sure(sc, "s", "m", 0));
  closed.closed[sc.env.find_edge(0, 1)] = 1;
  r = realise_plan(sc, fast, closed);
  CHECK(entries(r.plan.robots[0]) == Entries{"s", "s", "s", "s", "s", "s"});
  REQUIRE(r.events.closed.size() == 1);
  CHECK(r.events.closed[0].t == 0);
  CHECK(r.events.deviation == 1);
  CHECK(monitor_plan(sc, r.plan, sc.truth).satisfaction == 0);
  // Broken down at 2, at m: it stays there, counts for nothing.
  TravelDraw broken = quiet_draw(sc, sure(sc, "s", "m", 0));
  broken.breakdown[0] = 2;
  r = realise_plan(sc, fast, broken);
  CHECK(entries(r.plan.robots[0]) == Entries{"s", "s>m", "m", "m", "m", "m"});
  REQUIRE(r.plan.robots[0].failed);
  CHECK(*r.plan.robots[0].failed == 2);
  CHECK(r.events.traversals.size() == 1);
  m = monitor_plan(sc, r.plan, sc.truth);
  CHECK(m.feasible);
  CHECK(m.satisfaction == 0);
  // Broken down on the crossing: it stays on it; that traversal is unseen.
  broken.breakdown[0] = 1;
  r = realise_plan(sc, fast, broken);
  CHECK(entries(r.plan.robots[0]) ==
        Entries{"s", "s>m", "s>m", "s>m", "s>m", "s>m"});
  CHECK(r.events.traversals.empty());
  CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
}

TEST_CASE("early robots wait, or take longer where they cannot",
          "[travel][execution]") {
  for (bool wait_at_b : {true, false}) {
    INFO("wait at b: " << wait_at_b);
    const Scenario sc = line(wait_at_b);
    REQUIRE(sc.horizon == 6);
    // Planned on 4 steps: a at 0, on the edge 1..3, b at 4, c at 5.
    Plan slow;
    slow.horizon = sc.horizon;
    slow.robots = {robot(sc, 0, {"a", "a>b", "a>b", "a>b", "b", "c", "c"})};
    REQUIRE(monitor_plan(sc, slow, sc.truth).feasible);
    const Realisation r =
        realise_plan(sc, slow, quiet_draw(sc, sure(sc, "a", "b", 0)));
    CHECK(r.events.as_planned());
    CHECK(r.events.late == 0);
    if (wait_at_b)  // it arrives at 2 and waits for the plan's departure
      CHECK(entries(r.plan.robots[0]) ==
            Entries{"a", "a>b", "b", "b", "b", "c", "c"});
    else  // it cannot wait at b: 4 steps on the edge, as planned
      CHECK(entries(r.plan.robots[0]) == entries(slow.robots[0]));
    CHECK(monitor_plan(sc, r.plan, sc.truth).satisfaction == 1);
  }
  // A late arrival goes on late unless the plan waits: planned on 2 steps,
  // then b -> c at 2, then a wait at c.
  const Scenario sc = line(true);
  Plan quick;
  quick.horizon = sc.horizon;
  quick.robots = {robot(sc, 0, {"a", "a>b", "b", "c", "c", "c", "c"})};
  Realisation r =
      realise_plan(sc, quick, quiet_draw(sc, sure(sc, "a", "b", 1)));
  CHECK(entries(r.plan.robots[0]) ==
        Entries{"a", "a>b", "a>b", "a>b", "b", "c", "c"});
  CHECK(r.events.deviation == 2);
  // It still makes the task's window [4, 6].
  CHECK(monitor_plan(sc, r.plan, sc.truth).satisfaction == 1);
  // A plan that waits at a first absorbs the delay... not here: departing
  // at 1 on 2 steps and 4 drawn, c is reached at 6.
  quick.robots = {robot(sc, 0, {"a", "a", "a>b", "b", "b", "b", "c"})};
  r = realise_plan(sc, quick, quiet_draw(sc, sure(sc, "a", "b", 1)));
  CHECK(entries(r.plan.robots[0]) ==
        Entries{"a", "a", "a>b", "a>b", "a>b", "b", "c"});
  CHECK(r.events.late == 1);
  CHECK(monitor_plan(sc, r.plan, sc.truth).satisfaction == 1);
}

TEST_CASE(
    "a realised plan realises to itself, and the simulator is "
    "deterministic and its executed plans replay",
    "[travel][execution]") {
  for (const char* name : {"detour.json", "diamond.json", "fetch.json"}) {
    Scenario sc = load_scenario(data(name));
    sc.classes[0].failure = 0.05;
    LoopOptions lo = loop_options(sc);
    lo.planner.solver.isolate = false;
    const PlanningResult round =
        plan_round(sc, sc.truth, uniform_omega(sc), lo.planner);
    REQUIRE(has_solution(round.solve.status));
    std::mt19937_64 rng(17);
    int as_planned = 0;
    for (int k = 0; k < 40; ++k) {
      INFO(name << " draw " << k);
      const TravelDraw draw = draw_travel(sc, true_law(sc), rng);
      const Realisation r = realise_plan(sc, round.plan, draw);
      const Realisation again = realise_plan(sc, r.plan, draw);
      CHECK(to_json(again.plan) == to_json(r.plan));
      // The executed plan (claims paid as they can be) replays.
      const Execution ex = execute_plan(sc, r.plan);
      CHECK(monitor_plan(sc, ex.executed, sc.truth).feasible);
      // Executed as planned: at least the planned J_sat.
      if (r.events.as_planned()) {
        ++as_planned;
        CHECK(ex.report.satisfaction >= round.satisfaction - 1e-9);
      }
    }
    CHECK(as_planned > 0);
    // The simulator: the same seed, the same executed plan and events.
    std::mt19937_64 a(5), b(5);
    const Belief prior = make_prior(sc);
    for (int k = 0; k < 5; ++k) {
      const ExecutionOutcome x = world_simulator(a)(round.plan, 0, prior, sc);
      const ExecutionOutcome y = world_simulator(b)(round.plan, 0, prior, sc);
      CHECK(to_json(x.executed) == to_json(y.executed));
      CHECK(x.executed.statistics.contains("travel"));
      CHECK(monitor_plan(sc, x.executed, sc.truth).feasible);
      CHECK(x.satisfaction ==
            monitor_plan(sc, x.executed, sc.truth).satisfaction);
    }
  }
}

TEST_CASE("the travel belief: Dirichlet counts from the model, by hand",
          "[travel][belief]") {
  Scenario sc = load_scenario(data("detour-learn.json"));
  const int sm =
      sc.env.find_edge(sc.env.find_state("s"), sc.env.find_state("m"));
  Belief b = make_prior(sc);
  REQUIRE(b.travel.size() == static_cast<size_t>(sc.env.num_edges()));
  // n0 = 2 pseudo-counts of the model (0.8, 0.2).
  CHECK(b.travel[sm] == std::vector<double>{1.6, 0.4});
  CHECK(b.travel[0].empty());
  CHECK(travel_mean(sc, b)[sm] == std::vector<double>{0.8, 0.2});
  // TV to the truth (0.3, 0.7): ½(0.5 + 0.5) = 0.5, one edge with a law.
  CHECK(travel_error(sc, b) == Approx(0.5));
  observe_duration(b, sc, sm, 6);
  observe_duration(b, sc, sm, 6);
  observe_duration(b, sc, sm, 3);  // not in the support: nothing
  CHECK(b.travel[sm] == std::vector<double>{1.6, 2.4});
  CHECK(travel_mean(sc, b)[sm][1] == Approx(0.6));
  CHECK(travel_error(sc, b) == Approx(0.1));
  // A scenario without distributions keeps no travel belief.
  Scenario plain = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                 "/examples/tiny-line.json");
  CHECK(make_prior(plain).travel.empty());
  CHECK(travel_error(plain, make_prior(plain)) == 0);
}

TEST_CASE("the loop learns travel times and plans on what it learnt",
          "[travel][belief][loop]") {
  const Scenario sc = load_scenario(data("detour-learn.json"));
  LoopOptions lo = loop_options(sc);
  lo.planner.solver.isolate = false;
  lo.settings.travel_risk = 0.3;
  lo.settings.patience = 100;  // run the budget
  std::mt19937_64 rng(4);
  const LoopResult r = run_loop(sc, lo, world_simulator(rng));
  REQUIRE(r.iterations.size() == 8);
  // It believes the crossing fast (0.8) and takes it, until it has seen it
  // slow often enough; then it takes the safe detour (J_sat 1/2).
  CHECK(r.iterations[0].satisfaction_planned == 1);
  CHECK(r.iterations[0].success_probability == Approx(0.8));
  CHECK(r.iterations.back().satisfaction_planned == Approx(0.5));
  CHECK(r.iterations.back().success_probability == 1);
  CHECK(r.iterations.back().travel_error < r.iterations[0].travel_error);
  // Every iteration's record says what happened on the way.
  for (const IterationRecord& it : r.iterations) {
    REQUIRE(it.travel.is_object());
    CHECK(it.travel.contains("as_planned"));
    if (it.satisfaction_planned == 1 && it.travel["as_planned"].get<bool>())
      CHECK(it.satisfaction_executed == 1);
  }
  // The same seed: the same run.
  std::mt19937_64 again(4);
  const LoopResult s = run_loop(sc, lo, world_simulator(again));
  CHECK(to_json(sc, 4, r, false) == to_json(sc, 4, s, false));
  // The journal keeps the travel belief, and reads it back.
  const nlohmann::json state = loop_state_to_json(sc, r, rng, {});
  CHECK(state["travel"] == nlohmann::json(r.belief.travel));
  nlohmann::json file = to_json(sc, 4, r);
  file["resume"] = state;
  const LoopState back = read_loop_state(sc, file, "journal.json");
  CHECK(back.result.belief.travel == r.belief.travel);
  CHECK(to_json(sc, 4, back.result, false) == to_json(sc, 4, r, false));
}
