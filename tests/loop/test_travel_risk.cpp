// Planning with a travel risk: the success probability of a plan
// by hand, the chance-constrained plan against a brute force over routes and
// duration choices, and a scenario without travel uncertainty planned as
// before.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "catlas/loop.hpp"
#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/travel.hpp"
#include "planner/brute_force.hpp"

using namespace catlas;
using namespace catlas::testing;

namespace {

std::string data(const std::string& name) {
  return std::string(CATLAS_SOURCE_DIR) + "/tests/data/travel/" + name;
}

// A robot's timeline as "q" (state) and "u>v" (edge) entries.
RobotPlan robot(const Scenario& sc, int j,
                const std::vector<std::string>& entries) {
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
  return r;
}

// The success probability of a plan, computed here from its timelines and
// the scenario's model law (nothing of the library's but the scenario): per
// move of w steps along e, P(D_e <= w) (1 for an edge without durations);
// per distinct moving edge used, 1 − b_e; per robot, (1 − f_g)^K.
double success_by_hand(const Scenario& sc, const Plan& plan) {
  const Environment& env = sc.env;
  double p = 1;
  std::vector<char> used(env.num_edges(), 0);
  for (const RobotPlan& rp : plan.robots) {
    const auto& tl = rp.timeline;
    for (size_t k = 0; k + 1 < tl.size(); ++k) {
      if (tl[k].on_edge()) continue;
      const int u = env.find_state(tl[k].state);
      size_t a = k + 1;
      while (a < tl.size() && tl[a].on_edge()) ++a;
      if (a == tl.size()) break;  // still on an edge at K
      const int v = env.find_state(tl[a].state);
      if (u == v) continue;  // a wait
      const int e = env.find_edge(u, v);
      REQUIRE(e >= 0);
      used[e] = 1;
      const int w = static_cast<int>(a - k);
      const auto& durations = env.travel(e).durations;
      if (!durations.empty()) {
        double f = 0;
        for (const DurationOutcome& o : durations)
          if (o.steps <= w) f += o.p;
        p *= f;
      }
    }
    const double fail = sc.classes[sc.find_class(rp.cls)].failure;
    p *= std::pow(1 - fail, sc.horizon);
  }
  for (int e = 0; e < env.num_edges(); ++e)
    if (used[e]) p *= 1 - env.travel(e).blocked;
  return p;
}

// The scenario with the edges' weights `steps[e]` (0: left out), built here.
Scenario with_steps(const Scenario& sc, const std::vector<int>& steps) {
  std::vector<Edge> edges;
  std::vector<EdgeTravel> travel;
  for (int e = 0; e < sc.env.num_edges(); ++e) {
    if (steps[e] == 0) continue;
    Edge edge = sc.env.edge(e);
    edge.weight = steps[e];
    edges.push_back(edge);
    travel.push_back(sc.env.travel(e));
  }
  Scenario out = sc;
  out.env = Environment(sc.env.states(), edges);
  out.env.set_travel(travel);
  return out;
}

// The brute force over routes and duration choices: for every choice, per
// edge with travel uncertainty, of a duration of its support (its weight
// without one) or of leaving it out, every plan of the scenario on those
// durations (BruteForce: trajectories, whole carries, claims), of those
// whose success probability (success_by_hand) is at least 1 − eps the best
// J_sat on the truth.
double brute_force_travel(const Scenario& sc, double eps) {
  std::vector<int> uncertain;
  std::vector<std::vector<int>> choices;
  for (int e = 0; e < sc.env.num_edges(); ++e) {
    const EdgeTravel& t = sc.env.travel(e);
    if (!t.given()) continue;
    uncertain.push_back(e);
    std::vector<int> c;
    for (const DurationOutcome& o : t.durations) c.push_back(o.steps);
    if (c.empty()) c.push_back(sc.env.edge(e).weight);
    c.push_back(0);
    choices.push_back(c);
  }
  double best = -1;
  std::vector<size_t> pick(uncertain.size(), 0);
  while (true) {
    std::vector<int> steps;
    for (int e = 0; e < sc.env.num_edges(); ++e)
      steps.push_back(sc.env.edge(e).weight);
    for (size_t i = 0; i < uncertain.size(); ++i)
      steps[uncertain[i]] = choices[i][pick[i]];
    const Scenario s = with_steps(sc, steps);
    BruteForceOptions o;
    o.accept = [&](const Plan& p) {
      return success_by_hand(sc, p) >= 1 - eps - 1e-12;
    };
    const Best b = brute_force(s, 0, Eigen::VectorXd(), o);
    REQUIRE(b.complete);
    if (b.value >= 0) best = std::max(best, b.satisfaction);
    size_t i = 0;
    while (i < pick.size() && ++pick[i] == choices[i].size()) pick[i++] = 0;
    if (i == pick.size()) break;
  }
  return best;
}

TravelPlanning plan_travel(const Scenario& sc, double eps,
                           int exhaustive_limit = 32) {
  const PlannerOptions po = exact_planner(true);
  const std::unique_ptr<MilpSolver> solver = make_solver(po.solver);
  TravelRiskOptions tro;
  tro.eps = eps;
  tro.exhaustive_limit = exhaustive_limit;
  return plan_with_travel_risk(sc, sc.truth, uniform_omega(sc), po, *solver,
                               model_law(sc), tro);
}

}  // namespace

TEST_CASE("the success probability of a plan, by hand", "[travel]") {
  Scenario sc = load_scenario(data("detour.json"));
  REQUIRE(sc.horizon == 5);
  // The fast crossing s -> m (2 steps: P(D <= 2) = 0.8, open 0.9), then g.
  Plan fast;
  fast.horizon = sc.horizon;
  fast.robots = {robot(sc, 0, {"s", "s>m", "m", "g", "g", "g"})};
  CHECK(plan_success_probability(sc, fast, model_law(sc)) == Approx(0.8 * 0.9));
  CHECK(success_by_hand(sc, fast) == Approx(0.72));
  // Planned on 6 steps, the crossing is sure to arrive in time (the plan
  // is still on the edge at K = 5: its arrival does not matter), but may
  // be closed.
  Plan slow = fast;
  slow.robots = {robot(sc, 0, {"s", "s>m", "s>m", "s>m", "s>m", "s>m"})};
  CHECK(plan_success_probability(sc, slow, model_law(sc)) == Approx(0.9));
  // The detour is certain; waiting too.
  Plan detour = fast;
  detour.robots = {robot(sc, 0, {"s", "s>d", "s>d", "d", "d>g", "g"})};
  CHECK(plan_success_probability(sc, detour, model_law(sc)) == 1);
  // Another law: what the robots believe after seeing long crossings.
  TravelLaw law = model_law(sc);
  const int sm =
      sc.env.find_edge(sc.env.find_state("s"), sc.env.find_state("m"));
  law[sm] = {0.5, 0.5};
  CHECK(plan_success_probability(sc, fast, law) == Approx(0.5 * 0.9));
  CHECK(duration_cdf(sc, law, sm, 1) == 0);
  CHECK(duration_cdf(sc, law, sm, 2) == 0.5);
  CHECK(duration_cdf(sc, law, sm, 6) == 1);
  // Breakdowns: (1 − f)^K per robot, wherever it goes.
  sc.classes[0].failure = 0.01;
  CHECK(plan_success_probability(sc, detour, model_law(sc)) ==
        Approx(std::pow(0.99, 5)));
  CHECK(plan_success_probability(sc, fast, model_law(sc)) ==
        Approx(0.72 * std::pow(0.99, 5)));
}

TEST_CASE("travel_scenario plans on the durations chosen", "[travel]") {
  const Scenario sc = load_scenario(data("detour.json"));
  const int sm =
      sc.env.find_edge(sc.env.find_state("s"), sc.env.find_state("m"));
  std::vector<int> steps;
  for (const Edge& e : sc.env.edges()) steps.push_back(e.weight);
  steps[sm] = 6;
  const Scenario six = travel_scenario(sc, steps);
  CHECK(six.env.num_edges() == sc.env.num_edges());
  CHECK(six.env.edge(six.env.find_edge(0, 1)).weight == 6);
  CHECK(six.env.travel(six.env.find_edge(0, 1)).blocked == 0.1);
  steps[sm] = 0;
  const Scenario closed = travel_scenario(sc, steps);
  CHECK(closed.env.num_edges() == sc.env.num_edges() - 1);
  CHECK(closed.env.find_edge(0, 1) < 0);
}

TEST_CASE("the chance-constrained plan of the detour, by hand", "[travel]") {
  const Scenario sc = load_scenario(data("detour.json"));
  // Nominal: the fast crossing pays both tasks, with probability 0.72.
  TravelPlanning nominal = plan_travel(sc, -1);
  CHECK(nominal.round.satisfaction == 1);
  CHECK(nominal.success_probability == Approx(0.72));
  CHECK(nominal.rounds == 1);
  CHECK(nominal.round.plan.statistics["travel"]["success_probability"] ==
        Approx(0.72));
  // EPS >= 0.28 allows it; below, only the detour (the second task: 1/2).
  for (double eps : {0.28, 0.3, 0.5, 0.9}) {
    INFO("EPS " << eps);
    const TravelPlanning t = plan_travel(sc, eps);
    CHECK(t.met);
    CHECK(t.round.satisfaction == 1);
    CHECK(t.success_probability == Approx(0.72));
    CHECK(t.rounds == 3);  // 2, 6 or closed
  }
  for (double eps : {0.0, 0.1, 0.27}) {
    INFO("EPS " << eps);
    const TravelPlanning t = plan_travel(sc, eps);
    CHECK(t.met);
    CHECK(t.round.satisfaction == Approx(0.5));
    CHECK(t.success_probability == 1);
    // Every plan is one of the scenario: the monitor on it agrees.
    const MonitorReport r = monitor_plan(sc, t.round.plan, sc.truth);
    CHECK(r.feasible);
    CHECK(r.satisfaction == Approx(0.5));
    const nlohmann::json& s = t.round.plan.statistics["travel"];
    CHECK(s["risk"] == eps);
    CHECK(s["met"] == true);
    CHECK(s["search"] == "enumerated");
  }
  // The ladder finds the same here (one uncertain edge: its levels are its
  // choices).
  for (double eps : {0.0, 0.1, 0.3, 0.5}) {
    INFO("EPS " << eps);
    const TravelPlanning t = plan_travel(sc, eps, 0);
    CHECK(t.met);
    CHECK(t.round.satisfaction == Approx(eps >= 0.28 ? 1 : 0.5));
    CHECK(t.round.plan.statistics["travel"]["search"] == "ladder");
  }
  // A breakdown probability no plan can beat: the most likely plan, not met.
  Scenario fragile = sc;
  fragile.classes[0].failure = 0.1;  // 0.9^5 = 0.59
  const TravelPlanning t = plan_travel(fragile, 0.2);
  CHECK_FALSE(t.met);
  CHECK(t.success_probability == Approx(std::pow(0.9, 5)));
}

TEST_CASE(
    "the chance-constrained plan equals a brute force over routes and "
    "duration choices",
    "[travel][brute]") {
  for (const char* name : {"detour.json", "diamond.json", "fetch.json"}) {
    const Scenario sc = load_scenario(data(name));
    for (double eps : {0.0, 0.05, 0.1, 0.2, 0.3, 0.5}) {
      INFO(name << " EPS " << eps);
      const TravelPlanning t = plan_travel(sc, eps);
      const double brute = brute_force_travel(sc, eps);
      REQUIRE(brute >= 0);
      CHECK(t.met);
      CHECK(t.round.satisfaction == Approx(brute).margin(1e-9));
      CHECK(success_by_hand(sc, t.round.plan) == Approx(t.success_probability));
      CHECK(t.success_probability >= 1 - eps - 1e-12);
      // The ladder is sound and never better.
      const TravelPlanning ladder = plan_travel(sc, eps, 0);
      if (ladder.met) {
        CHECK(ladder.success_probability >= 1 - eps - 1e-12);
        CHECK(ladder.round.satisfaction <= brute + 1e-9);
      }
    }
  }
}

TEST_CASE("without travel uncertainty the round is plan_round's", "[travel]") {
  Setup setup;
  setup.spec = "F[0,3] T(1, right, {(x,1)})";
  const Scenario sc = setup.build();
  REQUIRE_FALSE(sc.has_travel_uncertainty());
  const PlannerOptions po = exact_planner(true);
  const std::unique_ptr<MilpSolver> solver = make_solver(po.solver);
  TravelRiskOptions tro;
  tro.eps = 0.1;
  const TravelPlanning t = plan_with_travel_risk(
      sc, sc.truth, uniform_omega(sc), po, *solver, model_law(sc), tro);
  const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), po);
  nlohmann::json a = to_json(t.round.plan), b = to_json(r.plan);
  for (nlohmann::json* j : {&a, &b})  // timings differ
    for (const char* key : {"build_seconds", "solve_seconds",
                            "heuristic_seconds", "margin_seconds"})
      (*j)["statistics"].erase(key);
  CHECK(a == b);
  CHECK_FALSE(t.round.plan.statistics.contains("travel"));
  CHECK(t.success_probability == 1);
  CHECK(t.rounds == 1);
}

TEST_CASE(
    "the loop plans with the travel risk and records the success "
    "probability",
    "[travel][loop]") {
  const Scenario sc = load_scenario(data("detour.json"));
  LoopOptions lo = loop_options(sc);
  lo.settings.max_iterations = 1;
  lo.planner.solver.isolate = false;
  std::mt19937_64 rng(1);
  lo.settings.travel_risk = 0.1;
  LoopResult r = run_loop(sc, lo, world_simulator(rng));
  REQUIRE(r.iterations.size() == 1);
  CHECK(r.iterations[0].satisfaction_planned == Approx(0.5));
  CHECK(r.iterations[0].success_probability == 1);
  CHECK(r.iterations[0].travel_rounds == 3);
  nlohmann::json j = to_json(sc, 1, r, false);
  CHECK(j["iterations"][0]["success_probability"] == 1);
  CHECK(j["iterations"][0]["travel_rounds"] == 3);
  // Without a travel risk: the nominal plan, and its success probability.
  lo.settings.travel_risk = -1;
  r = run_loop(sc, lo, world_simulator(rng));
  CHECK(r.iterations[0].satisfaction_planned == 1);
  CHECK(r.iterations[0].success_probability == Approx(0.72));
  // A scenario without travel uncertainty records neither.
  Setup setup;
  setup.spec = "F[0,3] T(1, right, {(x,1)})";
  const Scenario plain = setup.build();
  LoopOptions po = loop_options(plain);
  po.settings.max_iterations = 1;
  po.settings.travel_risk = 0.1;
  r = run_loop(plain, po, world_simulator(rng));
  j = to_json(plain, 1, r, false);
  CHECK_FALSE(j["iterations"][0].contains("success_probability"));
  CHECK_FALSE(j["iterations"][0].contains("travel_rounds"));
}
