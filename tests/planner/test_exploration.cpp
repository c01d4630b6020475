// Exploration at weight 1: the window search and the shifted detours of the
// start, and the bound on J_exp (the robots' steps observe so many states),
// checked against the brute force and against CBC's proven optima.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "catlas/limits.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/stocks.hpp"
#include "planner/brute_force.hpp"
#include "planner/candidates.hpp"
#include "planner/decoder.hpp"
#include "planner/encoder.hpp"
#include "planner/exact_solve.hpp"
#include "planner/exploration_bound.hpp"
#include "planner/explore/explore.hpp"
#include "scoped_limits.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;
using catlas_test::ScopedMemoryLimit;

namespace {

/// A round's time limit that is only a safety net: the searches stop on
/// their work budgets, and these rounds at their proofs, long before it.
constexpr double kNet = 600;

/// A search's budget without a limit: the searches' own ends stop them
/// (never by the clock).
WorkBudget& unlimited() {
  static WorkBudget work;
  return work;
}

/// Edges both ways of weight 1 for each pair, and a self-loop at each state.
std::string edges_of(
    const std::vector<std::string>& states,
    const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::string out = "[";
  auto edge = [&](const std::string& u, const std::string& v) {
    if (out.size() > 1) out += ", ";
    out += R"({"from": ")" + u + R"(", "to": ")" + v + R"(", "weight": 1})";
  };
  for (const std::string& q : states) edge(q, q);
  for (const auto& [u, v] : pairs) edge(u, v), edge(v, u);
  return out + "]";
}

std::string states_of(const std::vector<std::string>& states,
                      const std::string& home) {
  std::string out = "[";
  for (const std::string& q : states) {
    if (out.size() > 1) out += ", ";
    out += R"({"id": ")" + q + R"(")" +
           (q == home ? R"(, "labels": ["home"]})" : "}");
  }
  return out + "]";
}

/// One robot of class A (capability x, capacity 1) at `start`, on the states
/// `q` ("home" at `home`) joined by `edges` (a JSON array).
Setup one_robot(const std::vector<std::string>& q, const std::string& home,
                const std::string& start, const std::string& edges) {
  Setup s;
  s.states = states_of(q, home);
  s.edges = edges;
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 1}])";
  s.robots = R"([{"class": "A", "start": ")" + start + R"("}])";
  return s;
}

Eigen::VectorXd omega_of(const Scenario& sc,
                         const std::vector<std::pair<std::string, double>>& v) {
  Eigen::VectorXd omega = Eigen::VectorXd::Zero(sc.env.num_states());
  for (const auto& [q, w] : v) omega(sc.env.find_state(q)) = w;
  return omega;
}

PlannerOptions at_weight_one(bool start) {
  PlannerOptions o = exact_planner(start, 20);
  o.encoder.alpha = 1;
  o.encoder.exploration_weight = 1;
  return o;
}

/// `sc`'s round at weight 1 (α = 1, gap 0.001) as the earlier-starts search
/// is handed it: the encoding, its ceiling, a solver, a 20 s budget and the
/// best candidate of the greedy's starts (required to exist).
struct WeightOneRound {
  PlannerOptions options;
  Encoding enc;
  double ceiling = 0;
  std::unique_ptr<MilpSolver> solver;
  RoundBudget budget{20};
  Candidate best;
};

WeightOneRound weight_one_round(const Scenario& sc,
                                const Eigen::VectorXd& omega) {
  WeightOneRound setup;
  setup.options = at_weight_one(true);
  setup.options.solver.mip_gap = 0.001;
  setup.enc = encode(sc, sc.truth, omega, setup.options.encoder);
  setup.ceiling = objective_ceiling(sc, setup.enc, std::nullopt);
  setup.solver = make_cbc_solver();
  std::optional<Candidate> best =
      best_candidate(sc, sc.truth, omega, setup.enc, setup.options,
                     setup.ceiling, setup.budget, *setup.solver);
  REQUIRE(best);
  setup.best = std::move(*best);
  return setup;
}

/// Replays the saved round in tests/data/<dir> (scenario, stocks, Ω) at
/// weight 1 and α `alpha` on one thread, gap 0.001, within `time_limit_s`,
/// and checks that its start proves it at the ceiling 1 + α with J_sat 1.
void check_round_proven_by_start(const std::string& dir, double time_limit_s,
                                 double alpha = 0.8) {
  const PlanningResult r =
      replay_round(dir, "scenario.json", alpha, time_limit_s, 1);
  REQUIRE(r.solve.status == SolveStatus::kOptimal);
  CHECK(r.plan.statistics.at("proven_by_start").get<bool>());
  CHECK(r.solve.objective == Approx(1 + alpha));
  CHECK(r.satisfaction == Approx(1));
}

/// The line s0 - s1 - s2 - s3 - s4 with "home" at `home`.
Setup line_setup(const std::string& home) {
  const std::vector<std::string> q = {"s0", "s1", "s2", "s3", "s4"};
  Setup s;
  s.states = states_of(q, home);
  s.edges =
      edges_of(q, {{"s0", "s1"}, {"s1", "s2"}, {"s2", "s3"}, {"s3", "s4"}});
  return s;
}

/// s0 - s1 - s2 - s3 - s4 and x off s1 (self-loops everywhere): one robot of
/// class A carries the box from s0 to the goal s4, due there at 6.
Scenario carrying_line() {
  const std::vector<std::string> q = {"s0", "s1", "s2", "s3", "s4", "x"};
  Setup s = one_robot(q, "s4", "s0",
                      edges_of(q, {{"s0", "s1"},
                                   {"s1", "s2"},
                                   {"s2", "s3"},
                                   {"s3", "s4"},
                                   {"s1", "x"}}));
  s.resources = R"([{"name": "box", "divisible": false}])";
  s.truth = R"({"box": {"s0": 1}})";
  s.spec = "F[6,6] T(0, home, {(x,1)}, {(box,1)})";
  return s.build();
}

/// On carrying_line(): the robot carries the box s0 s1 s2 s3 s4 (arriving at
/// 4), then moves along `tail` (edges), then waits; the claim at 6.
Schedule carrying_plan(const Scenario& sc, const std::vector<int>& tail) {
  const Environment& env = sc.env;
  const std::vector<std::string> q = {"s0", "s1", "s2", "s3", "s4"};
  Schedule plan;
  plan.horizon = sc.horizon;
  plan.stocks = sc.truth;
  RobotRoute route = start_route(sc, 0);
  std::vector<int> path;
  for (int i = 0; i < 4; ++i) {
    const int e = env.find_edge(env.find_state(q[i]), env.find_state(q[i + 1]));
    path.push_back(e);
    route.shipments.push_back(Shipment{i, e, {1.0}});
  }
  path.insert(path.end(), tail.begin(), tail.end());
  append_path(route, env, path);
  wait_until(route, sc.horizon);
  plan.robots.push_back(route);
  plan.claims.push_back(Claim{0, 6, 1.0});
  return plan;
}

/// Ω on carrying_line(): 0.1 on the line, 0.5 at x.
Eigen::VectorXd carrying_omega(const Scenario& sc) {
  return omega_of(sc, {{"s0", 0.1},
                       {"s1", 0.1},
                       {"s2", 0.1},
                       {"s3", 0.1},
                       {"s4", 0.1},
                       {"x", 0.5}});
}

}  // namespace

TEST_CASE("exploration capacity: the states a robot's steps can observe",
          "[planner][exploration]") {
  Setup s = line_setup("s0");
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0},
                  {"name": "B", "capabilities": ["y"], "capacity": 0,
                   "sensor": {"radius": 1}}])";
  s.robots =
      R"([{"class": "A", "start": "s0"}, {"class": "B", "start": "s2"}])";
  s.spec = "F[0,3] T(0, home, {(x,1)})";
  const Scenario sc = s.build();
  // Radius 0: its start, then one state per step (k = 1, 2 < K = 3).
  CHECK(observation_capacity(sc, 0, 3) == 3);
  // Radius 1 at s2: s1..s3, then one new state per step on a line.
  CHECK(observation_capacity(sc, 1, 3) == 5);
  // Never more than the states there are.
  CHECK(observation_capacity(sc, 1, 40) == 5);
  CHECK(observation_capacity(sc, 0, 0) == 1);
}

TEST_CASE(
    "exploration ceiling: below every reward when the robot cannot see all "
    "it can reach, and above the brute force's optimum",
    "[planner][exploration]") {
  // A star: c at the centre, four arms of two states; one robot of radius 0
  // at c, home at c (satisfied at k = 0), K = 3: it sees c and two more.
  const std::vector<std::string> q = {"c",  "a1", "a2", "b1", "b2",
                                      "c1", "c2", "d1", "d2"};
  Setup s;
  s.states = states_of(q, "c");
  s.edges = edges_of(q, {{"c", "a1"},
                         {"a1", "a2"},
                         {"c", "b1"},
                         {"b1", "b2"},
                         {"c", "c1"},
                         {"c1", "c2"},
                         {"c", "d1"},
                         {"d1", "d2"}});
  s.robots = R"([{"class": "A", "start": "c"}])";
  s.spec = "F[0,3] T(0, home, {(x,1)})";
  const Scenario sc = s.build();
  const Eigen::VectorXd omega = omega_of(sc, {{"c", 0.1},
                                              {"a1", 0.05},
                                              {"a2", 0.05},
                                              {"b1", 0.3},
                                              {"c1", 0.2},
                                              {"c2", 0.1},
                                              {"d1", 0.1},
                                              {"d2", 0.1}});
  EncoderOptions eo;
  eo.alpha = 1;
  eo.exploration_weight = 1;
  const Encoding enc = encode(sc, sc.truth, omega, eo);
  const double every_reward = objective_ceiling(enc, std::nullopt);
  const double ceiling = objective_ceiling(sc, enc, std::nullopt);
  CHECK(every_reward == Approx(2.0));
  CHECK(ceiling == Approx(1.6));  // 1 + the three largest: 0.3, 0.2, 0.1
  const Best best = brute_force(sc, 1.0, omega);
  CHECK(best.value == Approx(1.4));  // c, then c1 and c2 (or b1 and back)
  CHECK(ceiling >= best.value - 1e-9);
  // The planner reaches it.
  const PlanningResult r = plan_round(sc, sc.truth, omega, at_weight_one(true));
  REQUIRE(r.solve.status == SolveStatus::kOptimal);
  CHECK(r.solve.objective == Approx(best.value).margin(1e-6));
  CHECK(r.solve.best_bound <= ceiling + 1e-9);
}

TEST_CASE(
    "exploration ceiling is never below the optimum (brute force and CBC, "
    "random grids)",
    "[planner][exploration]") {
  // 3×3 grid, two robots of radius 0 at random states, home at a random
  // state, K = 3, random Ω: the capacity (3 per robot) is below what they can
  // reach in most cases.
  std::vector<std::string> q;
  std::vector<std::pair<std::string, std::string>> pairs;
  for (int i = 0; i < 9; ++i) q.push_back("g" + std::to_string(i));
  for (int i = 0; i < 9; ++i) {
    if (i % 3 < 2) pairs.emplace_back(q[i], q[i + 1]);
    if (i < 6) pairs.emplace_back(q[i], q[i + 3]);
  }
  int tighter = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> pick(0, 8);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Setup s;
    s.states = states_of(q, q[pick(rng)]);
    s.edges = edges_of(q, pairs);
    s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 0},
                    {"name": "B", "capabilities": ["y"], "capacity": 0}])";
    s.robots = R"([{"class": "A", "start": ")" + q[pick(rng)] +
               R"("}, {"class": "B", "start": ")" + q[pick(rng)] + R"("}])";
    s.spec = "F[1,3] T(0, home, {(x,1),(y,1)})";
    const Scenario sc = s.build();
    Eigen::VectorXd omega(9);
    for (int i = 0; i < 9; ++i) omega(i) = unit(rng);
    omega /= omega.sum();
    INFO("seed " << seed);
    EncoderOptions eo;
    eo.alpha = 1;
    eo.exploration_weight = 1;
    const Encoding enc = encode(sc, sc.truth, omega, eo);
    const double every_reward = objective_ceiling(enc, std::nullopt);
    const double ceiling = objective_ceiling(sc, enc, std::nullopt);
    const Best best = brute_force(sc, 1.0, omega);
    CHECK(ceiling >= best.value - 1e-9);
    CHECK(ceiling <= every_reward + 1e-12);
    if (ceiling < every_reward - 1e-6) ++tighter;
    // CBC without the start, gap 0: its proven optimum is below it too.
    const PlanningResult r =
        plan_round(sc, sc.truth, omega, at_weight_one(false));
    REQUIRE(r.solve.status == SolveStatus::kOptimal);
    CHECK(r.solve.objective == Approx(best.value).margin(1e-6));
    CHECK(ceiling >= r.solve.objective - 1e-9);
    // With the start, the same optimum.
    const PlanningResult h =
        plan_round(sc, sc.truth, omega, at_weight_one(true));
    REQUIRE(h.solve.status == SolveStatus::kOptimal);
    CHECK(h.solve.objective == Approx(best.value).margin(1e-6));
  }
  CHECK(tighter >= 3);
}

TEST_CASE(
    "exploration windows: a robot due home at K walks out and back in the "
    "time before",
    "[planner][exploration]") {
  Setup s = line_setup("s2");
  s.robots = R"([{"class": "A", "start": "s2"}])";
  s.spec = "F[4,4] T(0, home, {(x,1)})";  // at s2 at k = 4 = K
  const Scenario sc = s.build();
  const Eigen::VectorXd omega = omega_of(
      sc, {{"s0", 0.05}, {"s1", 0.05}, {"s2", 0.1}, {"s3", 0.4}, {"s4", 0.4}});
  const Schedule waiting = waiting_plan(sc);
  REQUIRE(monitor_schedule(sc, waiting, sc.truth).satisfaction == Approx(1));
  // The idle-stretch pass ends its walk where it can wait, away from home:
  // the monitor refuses it.
  CHECK(exploration_value(sc, improve_exploration(sc, waiting, sc.truth, omega),
                          omega) == Approx(0.1));
  // The window search walks s2 s3 s4 s3 s2.
  const Schedule walked =
      explore_windows(sc, waiting, sc.truth, omega, unlimited());
  const MonitorReport check = monitor_schedule(sc, walked, sc.truth);
  REQUIRE(check.feasible);
  CHECK(check.satisfaction == Approx(1));
  CHECK(exploration_value(sc, walked, omega) == Approx(0.9));
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.9));
  // Without work it changes nothing.
  WorkBudget none(0);
  CHECK(exploration_value(sc,
                          explore_windows(sc, waiting, sc.truth, omega, none),
                          omega) == Approx(0.1));
  CHECK(none.stopped() == SearchStop::kWork);
  const PlanningResult r = plan_round(sc, sc.truth, omega, at_weight_one(true));
  REQUIRE(r.solve.status == SolveStatus::kOptimal);
  CHECK(r.solve.objective == Approx(1.9).margin(1e-6));
}

TEST_CASE(
    "exploration windows: a detour early in a carrying route, paid for by "
    "its wait at the end",
    "[planner][exploration]") {
  // carrying_line(): the robot carries the box from s0 to the goal s4, due
  // there at 6, arriving at 4: the two spare steps are at the end, the
  // uncertainty at x.
  const Scenario sc = carrying_line();
  const Environment& env = sc.env;
  const Schedule plan = carrying_plan(sc, {});
  const Eigen::VectorXd omega = carrying_omega(sc);
  const MonitorReport before = monitor_schedule(sc, plan, sc.truth);
  REQUIRE(before.feasible);
  REQUIRE(before.satisfaction == Approx(1));
  REQUIRE(exploration_value(sc, plan, omega) == Approx(0.5));
  // Every window before the goal holds a shipment; the wait at s4 reaches
  // nothing new. The detour s1 x s1 takes the wait's two steps.
  const Schedule walked =
      explore_windows(sc, plan, sc.truth, omega, unlimited());
  const MonitorReport after = monitor_schedule(sc, walked, sc.truth);
  REQUIRE(after.feasible);
  CHECK(after.satisfaction == Approx(1));
  CHECK(exploration_value(sc, walked, omega) == Approx(0.9));
  CHECK(walked.robots[0].state_at(2) == env.find_state("x"));
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.9));
}

TEST_CASE(
    "exploration windows: a loop late in a route pays for a detour early in "
    "it",
    "[planner][exploration]") {
  // As above, but the robot spends its two spare steps on a loop s4 s3 s4
  // after arriving, which sees nothing new: no window helps and there is no
  // wait to take the steps from, until the loop counts as one.
  const Scenario sc = carrying_line();
  const Environment& env = sc.env;
  const int s3 = env.find_state("s3"), s4 = env.find_state("s4");
  const Schedule plan =
      carrying_plan(sc, {env.find_edge(s4, s3), env.find_edge(s3, s4)});
  REQUIRE(plan.robots[0].state_at(5) == s3);
  const Eigen::VectorXd omega = carrying_omega(sc);
  const MonitorReport before = monitor_schedule(sc, plan, sc.truth);
  REQUIRE(before.feasible);
  REQUIRE(before.satisfaction == Approx(1));
  REQUIRE(exploration_value(sc, plan, omega) == Approx(0.5));
  const Schedule walked =
      explore_windows(sc, plan, sc.truth, omega, unlimited());
  const MonitorReport after = monitor_schedule(sc, walked, sc.truth);
  REQUIRE(after.feasible);
  CHECK(after.satisfaction == Approx(1));
  CHECK(exploration_value(sc, walked, omega) == Approx(0.9));
  CHECK(walked.robots[0].state_at(2) == env.find_state("x"));
  CHECK(walked.robots[0].state_at(6) == s4);
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.9));
}

TEST_CASE(
    "exploration windows: a detour that rejoins the route a step later, paid "
    "for by the wait at its end",
    "[planner][exploration]") {
  // s0 - s1 - s2 - s3 - s4 and the bypass s0 - x - y - s1; the robot cannot
  // wait at s0, s1, x or y. It walks empty to s1, carries the box from s1
  // to the goal s4, due at 6, arriving at 4. No detour from a state back to
  // it sees x or y in two steps; s0 x y s1 instead of s0 s1 sees both.
  const std::vector<std::string> q = {"s0", "s1", "s2", "s3", "s4", "x", "y"};
  Setup s;
  s.states = states_of(q, "s4");
  std::string edges = "[";
  auto edge = [&](const std::string& u, const std::string& v) {
    if (edges.size() > 1) edges += ", ";
    edges += R"({"from": ")" + u + R"(", "to": ")" + v + R"(", "weight": 1})";
  };
  for (const char* w : {"s2", "s3", "s4"}) edge(w, w);
  for (auto [u, v] :
       std::vector<std::pair<std::string, std::string>>{{"s0", "s1"},
                                                        {"s1", "s2"},
                                                        {"s2", "s3"},
                                                        {"s3", "s4"},
                                                        {"s0", "x"},
                                                        {"x", "y"},
                                                        {"y", "s1"}})
    edge(u, v), edge(v, u);
  s.edges = edges + "]";
  s.resources = R"([{"name": "box", "divisible": false}])";
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 1}])";
  s.robots = R"([{"class": "A", "start": "s0"}])";
  s.truth = R"({"box": {"s1": 1}})";
  s.spec = "F[6,6] T(0, home, {(x,1)}, {(box,1)})";
  const Scenario sc = s.build();
  const Environment& env = sc.env;
  Schedule plan;
  plan.horizon = sc.horizon;
  plan.stocks = sc.truth;
  RobotRoute route = start_route(sc, 0);
  std::vector<int> path;
  for (int i = 0; i < 4; ++i) {
    const int e = env.find_edge(env.find_state(q[i]), env.find_state(q[i + 1]));
    path.push_back(e);
    if (i > 0) route.shipments.push_back(Shipment{i, e, {1.0}});
  }
  append_path(route, env, path);
  wait_until(route, sc.horizon);
  plan.robots.push_back(route);
  plan.claims.push_back(Claim{0, 6, 1.0});
  const Eigen::VectorXd omega = omega_of(sc, {{"s0", 0.08},
                                              {"s1", 0.08},
                                              {"s2", 0.08},
                                              {"s3", 0.08},
                                              {"s4", 0.08},
                                              {"x", 0.3},
                                              {"y", 0.3}});
  const MonitorReport before = monitor_schedule(sc, plan, sc.truth);
  REQUIRE(before.feasible);
  REQUIRE(before.satisfaction == Approx(1));
  REQUIRE(exploration_value(sc, plan, omega) == Approx(0.4));
  const Schedule walked =
      explore_windows(sc, plan, sc.truth, omega, unlimited());
  const MonitorReport after = monitor_schedule(sc, walked, sc.truth);
  REQUIRE(after.feasible);
  CHECK(after.satisfaction == Approx(1));
  // s0 x y s1 s2 s3 at k < K: all but the goal, the optimum.
  CHECK(exploration_value(sc, walked, omega) == Approx(0.92));
  CHECK(walked.robots[0].state_at(1) == env.find_state("x"));
  CHECK(walked.robots[0].state_at(2) == env.find_state("y"));
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.92));
}

TEST_CASE(
    "exploration at weight 1: case-study rounds proven optimal by the start",
    "[planner][exploration]") {
  // Rounds 1 (α = 0.8, the belief pays for 0.751) and 3 (α = 0.512) of the
  // case study's loop at weight 1, seed 1, replayed: before the window
  // search their starts explored 0.319 and 0.173 and the rounds stopped
  // `feasible` at the 10 s limit (gaps 1.5 % and 0.4 %); now the start
  // observes every rewarded state (round 1 with a window back at its state
  // at K) and meets the ceiling.
  auto [dir, alpha, explored] = GENERATE(table<std::string, double, double>(
      {{"weight-one-round1", 0.8, 0.3385},
       {"weight-one-round3", 0.512, 0.1804}}));
  INFO(dir);
  const std::string data =
      std::string(CATLAS_SOURCE_DIR) + "/tests/data/" + dir;
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  PlannerOptions o;
  o.encoder.alpha = alpha;
  o.encoder.exploration_weight = 1;
  o.solver.threads = 1;
  o.solver.time_limit_s = kNet;
  o.solver.mip_gap = 0.001;
  PlanningResult r;
  REQUIRE_NOTHROW(r = plan_round(sc, load_stocks(sc, data + "/stocks.json"),
                                 load_omega(sc, data + "/omega.json"), o));
  REQUIRE(r.solve.status == SolveStatus::kOptimal);
  CHECK(r.plan.statistics.at("proven_by_start").get<bool>());
  CHECK(r.solve.gap <= 1e-3);
  CHECK(r.exploration >= explored);
  CHECK(r.satisfaction >= r.satisfaction_bound - 1e-6);
}

TEST_CASE("earlier starts: every task, or one, δ steps before its latest start",
          "[planner][exploration]") {
  // Flat: the windows themselves.
  const Formula flat = parse_formula(
      "F[2,9] T(1, a, {(x,1)}, {}) && F[4,6] T(1, b, {(x,1)}, {})");
  const std::map<int, TaskDemand> demands = start_demands(flat);
  REQUIRE(demands.size() == 2);
  CHECK(demands.at(0) == TaskDemand{{2, 9}, 0});
  CHECK(demands.at(1) == TaskDemand{{4, 6}, 0});
  CHECK(earlier_starts(demands, 0) == std::map<int, int>{{0, 9}, {1, 6}});
  CHECK(earlier_starts(demands, 3) == std::map<int, int>{{0, 6}, {1, 4}});
  CHECK(earlier_starts(demands, 8) == std::map<int, int>{{0, 2}, {1, 4}});
  // Nested: the demands of task_demands (F[0,4] G[0,2] T: a first start
  // in [0, 4], held 2 steps more).
  const Formula nested = parse_formula("F[0,4] G[0,2] T(1, a, {(x,1)}, {})");
  const std::map<int, TaskDemand> held = start_demands(nested);
  REQUIRE(held.size() == 1);
  CHECK(held.at(0) == TaskDemand{{0, 4}, 2});
  CHECK(earlier_starts(held, 1) == std::map<int, int>{{0, 3}});
  CHECK(earlier_starts(held, 7) == std::map<int, int>{{0, 0}});
  // Mixed: an F operand beside a G one; both tasks are moved.
  const Formula mixed = parse_formula(
      "F[2,6] T(1, a, {(x,1)}, {}) && G[1,3] T(1, b, {(x,1)}, {})");
  const std::map<int, TaskDemand> both = start_demands(mixed);
  REQUIRE(both.size() == 2);
  CHECK(both.at(0) == TaskDemand{{2, 6}, 0});
  CHECK(both.at(1) == TaskDemand{{1, 1}, 2});
}

TEST_CASE("exploration at weight 1: a grid round proven by its start",
          "[planner][exploration]") {
  // Round 1 of the sweep's 7x7 cell with one robot per class (seed 0) at
  // weight 1, replayed: the start observes every state, the ceiling, a
  // proof (before the earlier-starts search and the kicks it stopped at
  // 1.788 of 1.8, and CBC did not close the gap in 10 s).
  // (The searches stop on their work budgets and the round at the proof:
  // the limit is a safety net no machine reaches.)
  check_round_proven_by_start("weight-one-grid7", kNet);
}

TEST_CASE(
    "exploration at weight 1: the earlier-starts search pays a claim early "
    "to free the robot",
    "[planner][exploration]") {
  // h - x - y; the robot at h, the box already at h; F[0,3] T(0, home,
  // {(x,1)}, {(box,1)}) and Ω only at y. At the latest start the claim at 3
  // holds the robot at h then, and no walk from h reaches y and is back by
  // 3: the explored start sees nothing. Paid at 0 the robot walks x, y and
  // sees y at step 2: the ceiling 1 + α.
  const std::vector<std::string> q = {"h", "x", "y"};
  Setup s = one_robot(q, "h", "h", edges_of(q, {{"h", "x"}, {"x", "y"}}));
  s.resources = R"([{"name": "box", "divisible": false}])";
  s.truth = R"({"box": {"h": 1}})";
  s.spec = "F[0,3] T(0, home, {(x,1)}, {(box,1)})";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 3);
  const Eigen::VectorXd omega = omega_of(sc, {{"y", 1.0}});
  WeightOneRound setup = weight_one_round(sc, omega);
  REQUIRE(setup.ceiling == Approx(2));
  const Candidate latest = explored(sc, sc.truth, omega, setup.enc, setup.best,
                                    setup.ceiling, 0.001, unlimited());
  CHECK(latest.objective == Approx(1));
  const Candidate found = search_earlier_starts(
      sc, sc.truth, omega, setup.enc, setup.options, latest, setup.ceiling,
      unlimited(), setup.budget, *setup.solver);
  CHECK(found.objective == Approx(2));
  CHECK(found.assignment ==
        assignment_from_schedule(sc, setup.enc, found.plan));
  const MonitorReport check = monitor_schedule(sc, found.plan, sc.truth);
  CHECK(check.feasible);
  CHECK(check.satisfaction == Approx(1));
  CHECK(found.plan.robots[0].state_at(2) == sc.env.find_state("y"));
  // The brute force agrees that 2 is the optimum.
  CHECK(brute_force(sc, 1.0, omega).value == Approx(2));
}

TEST_CASE("exploration at weight 1: a courier takes the other robot's pickup",
          "[planner][exploration]") {
  // l - m - r - v - w; X (capability x) at l, Y (capability y) at r, the box
  // at m; at 4 X must be at l (left) and Y at r (right) with the box there;
  // Ω 0.5 at v and at w. The greedy routes give the pickup to Y, whose task
  // wants the box: to m and back leaves Y time for v, not w (1.5). X can
  // fetch it on its way, l m r m l, dropping it at r, while Y walks r v w v
  // r: the ceiling 2, which the brute force confirms.
  const std::vector<std::string> q = {"l", "m", "r", "v", "w"};
  Setup s;
  s.states = R"([{"id": "l", "labels": ["left"]}, {"id": "m"},
                 {"id": "r", "labels": ["right"]}, {"id": "v"}, {"id": "w"}])";
  s.edges = edges_of(q, {{"l", "m"}, {"m", "r"}, {"r", "v"}, {"v", "w"}});
  s.resources = R"([{"name": "box", "divisible": false}])";
  s.classes = R"([{"name": "X", "capabilities": ["x"], "capacity": 1},
                  {"name": "Y", "capabilities": ["y"], "capacity": 1}])";
  s.robots = R"([{"class": "X", "start": "l"}, {"class": "Y", "start": "r"}])";
  s.truth = R"({"box": {"m": 1}})";
  s.spec =
      "F[4,4] T(0, left, {(x,1)}) && F[4,4] T(0, right, {(y,1)}, {(box,1)})";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 4);
  const Eigen::VectorXd omega = omega_of(sc, {{"v", 0.5}, {"w", 0.5}});
  const std::map<int, int> starts{{0, 4}, {1, 4}};

  // The greedy's routes: Y fetches the box, X waits at l.
  const std::vector<Schedule> greedy = delivery_routes(sc, sc.truth, starts);
  REQUIRE_FALSE(greedy.empty());
  const int m = sc.env.find_state("m"), r = sc.env.find_state("r"),
            l = sc.env.find_state("l");
  CHECK(greedy[0].robots[1].state_at(1) == m);
  CHECK(greedy[0].robots[0].state_at(1) == l);
  // The courier's: X takes the box through r, due there by 4, and is back at
  // l by 4; Y stays at r.
  const std::vector<Schedule> couriers = courier_routes(sc, sc.truth, starts);
  REQUIRE(couriers.size() == 1);
  const Schedule& c = couriers[0];
  CHECK(c.robots[0].state_at(1) == m);
  CHECK(c.robots[0].state_at(2) == r);
  CHECK(c.robots[0].state_at(4) == l);
  for (int k = 0; k <= 4; ++k) CHECK(c.robots[1].state_at(k) == r);

  WeightOneRound setup = weight_one_round(sc, omega);
  REQUIRE(setup.ceiling == Approx(2));
  // Without the courier the searches keep Y's pickup: 1.5.
  const Candidate latest = explored(sc, sc.truth, omega, setup.enc, setup.best,
                                    setup.ceiling, 0.001, unlimited(), true);
  CHECK(latest.objective == Approx(1.5));
  CHECK(exploration_value(
            sc, explore_routes(sc, latest.plan, sc.truth, omega, unlimited()),
            omega) == Approx(0.5));
  const Candidate found = search_earlier_starts(
      sc, sc.truth, omega, setup.enc, setup.options, latest, setup.ceiling,
      unlimited(), setup.budget, *setup.solver);
  CHECK(found.objective == Approx(2));
  const MonitorReport check = monitor_schedule(sc, found.plan, sc.truth);
  CHECK(check.feasible);
  CHECK(check.satisfaction == Approx(1));
  CHECK(found.plan.robots[1].state_at(2) == sc.env.find_state("w"));
  CHECK(brute_force(sc, 1.0, omega).value == Approx(2));
}

TEST_CASE("exploration windows: a kept kick makes the robot's windows again",
          "[planner][exploration]") {
  // A repair round of the case study's loop at weight 1 (the rest of the
  // mission from the robots' states then), and a courier start that the
  // earlier-starts search handed to the window search there. A kick that is
  // kept moves the kicked robot too (the local search moves every robot);
  // its next window, made for the old route, began where the new route is
  // on an edge, and the kick wrote a path from there (an internal check, or
  // a state read off an edge as an index far out of range). The windows are
  // now made again from the new plan.
  const std::string dir =
      std::string(CATLAS_SOURCE_DIR) + "/tests/data/kick-windows/";
  const Scenario sc = load_scenario(dir + "scenario.json");
  const Eigen::MatrixXd stocks = load_stocks(sc, dir + "stocks.json");
  const Eigen::VectorXd omega = load_omega(sc, dir + "omega.json");
  const std::optional<Schedule> start =
      resolve(sc, load_plan(dir + "plan.json"));
  REQUIRE(start);
  const MonitorReport before = monitor_schedule(sc, *start, stocks);
  REQUIRE(before.feasible);
  Schedule walked;
  REQUIRE_NOTHROW(walked =
                      explore_windows(sc, *start, stocks, omega, unlimited(),
                                      /*kicks=*/true));
  const MonitorReport after = monitor_schedule(sc, walked, stocks);
  CHECK(after.feasible);
  CHECK(after.satisfaction >= before.satisfaction - 1e-9);
  CHECK(exploration_value(sc, walked, omega) >
        exploration_value(sc, *start, omega) + 1e-6);
}

TEST_CASE(
    "exploration context: one context for several searches, the accepted "
    "moves counted by name",
    "[planner][exploration]") {
  // The 15x15 grid below: the robot must be home (r0c0) at 4, Ω only at
  // r0c2. The searches on one context give the plans they give on the
  // scenario, and count the moves their accept step kept.
  const Scenario sc = parse_scenario(
      R"json({"name": "context", "environment": {"grid": {"rows": 15,
          "cols": 15, "labels": {"home": [[0, 0]]}, "wait": true,
          "weight": 1}}, "resources": [], "classes": [{"name": "A",
          "capabilities": ["x"], "capacity": 0}], "robots": [{"class": "A",
          "start": "r0c0"}], "truth": {}, "specification":
          "F[4,4] T(0, home, {(x,1)})"})json",
      "context.json");
  const Eigen::VectorXd omega = omega_of(sc, {{"r0c2", 1.0}});
  const Schedule plan = waiting_plan(sc);
  const ExploreContext context(sc, sc.truth, omega);
  MoveCounts moves;
  const Schedule stretched = improve_exploration(context, plan, &moves);
  CHECK(stretched.robots[0].steps ==
        improve_exploration(sc, plan, sc.truth, omega).robots[0].steps);
  // The idle stretch ends at K where the walk can wait, r0c2, away from
  // home: the rule refuses it and nothing is counted.
  CHECK(exploration_value(sc, stretched, omega) == Approx(0));
  CHECK(moves.empty());
  const Schedule windowed =
      explore_windows(context, plan, unlimited(), /*kicks=*/true, &moves);
  CHECK(windowed.robots[0].steps ==
        explore_windows(sc, plan, sc.truth, omega, unlimited(), true)
            .robots[0]
            .steps);
  CHECK(exploration_value(sc, windowed, omega) == Approx(1));
  // One window walks to r0c2 and back; no kick can gain on it.
  long windows = 0;
  for (const auto& [name, n] : moves)
    if (name.rfind("window/", 0) == 0) windows += n;
  CHECK(windows == 1);
  CHECK(moves.count("kick") == 0);
  moves.clear();
  const Schedule routed = explore_routes(context, plan, unlimited(), &moves);
  CHECK(routed.robots[0].steps ==
        explore_routes(sc, plan, sc.truth, omega, unlimited()).robots[0].steps);
  CHECK(exploration_value(sc, routed, omega) == Approx(1));
  CHECK(moves.count("route") == 1);
}

TEST_CASE(
    "exploration improvers: distances on demand when their table does not "
    "fit the memory limit",
    "[planner][exploration]") {
  // A 15x15 grid (225 states): the distance table takes 8·225² = 405 000
  // bytes. The robot must be home (r0c0) at 4; Ω only at r0c2. Under the
  // default limit the table is made; under a limit of 1 MiB (a quarter of
  // it, 262 144 bytes, is below the table) the rows and columns are made on
  // demand. Either way the window search and the exact route walk the robot
  // to r0c2 and back.
  const Scenario sc = parse_scenario(
      R"json({"name": "fits", "environment": {"grid": {"rows": 15, "cols": 15,
          "labels": {"home": [[0, 0]]}, "wait": true, "weight": 1}},
          "resources": [], "classes": [{"name": "A", "capabilities": ["x"],
          "capacity": 0}], "robots": [{"class": "A", "start": "r0c0"}],
          "truth": {}, "specification": "F[4,4] T(0, home, {(x,1)})"})json",
      "fits.json");
  REQUIRE(sc.env.num_states() == 225);
  const Eigen::VectorXd omega = omega_of(sc, {{"r0c2", 1.0}});
  const Schedule plan = waiting_plan(sc);
  REQUIRE(exploration_value(sc, plan, omega) == Approx(0));
  for (bool small : {false, true}) {
    CAPTURE(small);
    bool tabled = false;
    Schedule windowed, routed;
    {
      const ScopedMemoryLimit limit(small ? 1 << 20
                                          : input_limits().max_memory_bytes);
      const ExploreContext context(sc, sc.truth, omega);
      tabled = context.dist.tabled();
      windowed = explore_windows(context, plan, unlimited());
      routed = explore_routes(context, plan, unlimited());
    }
    CHECK(tabled == !small);
    CHECK(exploration_value(sc, windowed, omega) == Approx(1));
    CHECK(exploration_value(sc, routed, omega) == Approx(1));
    CHECK(monitor_schedule(sc, windowed, sc.truth).feasible);
    CHECK(monitor_schedule(sc, routed, sc.truth).feasible);
  }
}

TEST_CASE(
    "exploration improvers: the same J_exp with distances on demand on the "
    "grid cells",
    "[planner][exploration][distances]") {
  // Random Ω on small grids with a task: the searches on the table and on
  // rows and columns made on demand (a cache of a few rows, so that they
  // are dropped and made again) both keep the monitor's acceptance and gain
  // exploration; their J_exp may differ only where two shortest paths tie.
  std::mt19937 rng(31);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 5 + trial;
    const Scenario sc = parse_scenario(
        R"json({"name": "grid", "environment": {"grid": {"rows": )json" +
            std::to_string(n) + R"json(, "cols": )json" + std::to_string(n) +
            R"json(, "labels": {"home": [[0, 0]]}, "wait": true, "weight": 1}},
          "resources": [], "classes": [{"name": "A", "capabilities": ["x"],
          "capacity": 0}], "robots": [{"class": "A", "start": "r0c0"},
          {"class": "A", "start": "r1c1"}], "truth": {},
          "specification": "F[6,8] T(1, home, {(x,1)})"})json",
        "grid.json");
    Eigen::VectorXd omega(sc.env.num_states());
    std::uniform_real_distribution<double> u(0, 1);
    for (int q = 0; q < omega.size(); ++q) omega(q) = u(rng) < 0.3 ? u(rng) : 0;
    const Schedule plan = waiting_plan(sc);
    const double before = exploration_value(sc, plan, omega);
    double gained[2] = {0, 0};
    for (int small = 0; small < 2; ++small) {
      bool tabled = false;
      Schedule out;
      {
        const ScopedMemoryLimit limit(small ? 1
                                            : input_limits().max_memory_bytes);
        const ExploreContext context(sc, sc.truth, omega);
        tabled = context.dist.tabled();
        out = explore_windows(context, plan, unlimited(), true);
      }
      CHECK(tabled == !small);
      const MonitorReport check = monitor_schedule(sc, out, sc.truth);
      CHECK(check.feasible);
      CHECK(check.satisfaction >=
            monitor_schedule(sc, plan, sc.truth).satisfaction - 1e-9);
      gained[small] = exploration_value(sc, out, omega) - before;
    }
    CAPTURE(n, gained[0], gained[1]);
    CHECK(gained[0] > 0);
    CHECK(gained[1] > 0);
    // Ties aside the searches are the same: within a few percent.
    CHECK(gained[1] >= 0.9 * gained[0]);
  }
}

TEST_CASE(
    "exploration windows: the beam walk finds the loop the greedy walks miss",
    "[planner][exploration]") {
  // home h with the dead end a (Ω 0.45) and the loop h b1 b2 b3 b4 h (Ω
  // 0.05, 0.3, 0.3, 0.05); the robot must be home at 5. Both greedy walks
  // take a first (most Ω per step and per target) and then see only b1 or
  // b4: 0.5. The loop sees 0.7, and only the beam, which keeps partial walks
  // by their gain so far, finds it.
  const std::vector<std::string> q = {"h", "a", "b1", "b2", "b3", "b4"};
  Setup s = one_robot(q, "h", "h",
                      edges_of(q, {{"h", "a"},
                                   {"h", "b1"},
                                   {"b1", "b2"},
                                   {"b2", "b3"},
                                   {"b3", "b4"},
                                   {"b4", "h"}}));
  s.spec = "F[5,5] T(0, home, {(x,1)}, {})";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 5);
  const Eigen::VectorXd omega = omega_of(
      sc, {{"a", 0.45}, {"b1", 0.05}, {"b2", 0.3}, {"b3", 0.3}, {"b4", 0.05}});
  Schedule plan = waiting_plan(sc);
  plan.claims.push_back(Claim{0, 5, 1.0});
  REQUIRE(monitor_schedule(sc, plan, sc.truth).satisfaction == Approx(1));
  const Schedule walked =
      explore_windows(sc, plan, sc.truth, omega, unlimited());
  const MonitorReport after = monitor_schedule(sc, walked, sc.truth);
  REQUIRE(after.feasible);
  CHECK(after.satisfaction == Approx(1));
  CHECK(exploration_value(sc, walked, omega) == Approx(0.7));
  // The loop is the best any plan can do.
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.7));

  // The earlier-starts search first goes on with the window search on the
  // start it is given (here the waiting plan, as if the window search had
  // been cut at once): with a window of one step there is no earlier start,
  // and the loop comes from that alone.
  PlannerOptions o = at_weight_one(true);
  const Encoding enc = encode(sc, sc.truth, omega, o.encoder);
  const std::optional<Candidate> waiting = make_candidate(sc, enc, plan);
  REQUIRE(waiting);
  const double ceiling = objective_ceiling(sc, enc, std::nullopt);
  auto solver = make_cbc_solver();
  const Candidate found =
      search_earlier_starts(sc, sc.truth, omega, enc, o, *waiting, ceiling,
                            unlimited(), RoundBudget(60), *solver);
  CHECK(found.objective == Approx(1.7));
  CHECK(exploration_value(sc, found.plan, omega) == Approx(0.7));
}

TEST_CASE(
    "exploration windows: the reroute moves a pickup earlier to free the "
    "robot",
    "[planner][exploration]") {
  // p - h - d - y; the robot at h, the box at p; F[5,5] T(0, home, {(x,1)},
  // {(box,1)}) at d, Ω only at y. The plan waits at h, fetches the box at 2
  // and is at d at 4: every window between its events has one step of
  // slack, and y (two steps there and back from d) is out of reach. Fetched
  // at once, the box is at d at 3, and the robot sees y at 4 and is back at
  // 5: what the brute force finds best.
  const std::vector<std::string> q = {"p", "h", "d", "y"};
  Setup s =
      one_robot(q, "d", "h", edges_of(q, {{"p", "h"}, {"h", "d"}, {"d", "y"}}));
  s.resources = R"([{"name": "box", "divisible": false}])";
  s.truth = R"({"box": {"p": 1}})";
  s.spec = "F[5,5] T(0, home, {(x,1)}, {(box,1)})";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 5);
  const Eigen::VectorXd omega = omega_of(sc, {{"y", 0.5}});
  auto state = [&](const char* id) { return sc.env.find_state(id); };
  auto edge = [&](const char* u, const char* v) {
    for (int e : sc.env.out_edges(state(u)))
      if (sc.env.edge(e).to == state(v)) return e;
    return -1;
  };
  Schedule plan;
  plan.horizon = 5;
  RobotRoute route = start_route(sc, 0);
  wait_until(route, 1);
  append_path(route, sc.env, {edge("h", "p"), edge("p", "h"), edge("h", "d")});
  wait_until(route, 5);
  route.shipments = {Shipment{2, edge("p", "h"), {1.0}},
                     Shipment{3, edge("h", "d"), {1.0}}};
  plan.robots.push_back(route);
  plan.claims.push_back(Claim{0, 5, 1.0});
  const MonitorReport before = monitor_schedule(sc, plan, sc.truth);
  REQUIRE(before.feasible);
  REQUIRE(before.satisfaction == Approx(1));
  // The passes alone change nothing.
  CHECK(exploration_value(
            sc, explore_windows(sc, plan, sc.truth, omega, unlimited()),
            omega) == Approx(0));
  const Schedule rerouted =
      explore_windows(sc, plan, sc.truth, omega, unlimited(), /*kicks=*/true);
  const MonitorReport after = monitor_schedule(sc, rerouted, sc.truth);
  REQUIRE(after.feasible);
  CHECK(after.satisfaction == Approx(1));
  CHECK(exploration_value(sc, rerouted, omega) == Approx(0.5));
  CHECK(rerouted.robots[0].state_at(1) == state("p"));
  CHECK(rerouted.robots[0].state_at(4) == state("y"));
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.5));
}

TEST_CASE("exploration windows: a drop may wait while its stock is not needed",
          "[planner][exploration]") {
  // y - p - d (p without a self-loop); the robot and the box at p, F[4,4]
  // T(0, home, {(x,1)}, {(box,1)}) at d, Ω only at y. The plan carries the
  // box to d at once and waits there: y is out of reach of every window
  // (two steps there and two back from d in three), and the robot cannot
  // wait at p for a detour. The box is not needed at d before the claim at
  // 4, so the stop that leaves it may be as late as 4: the reroute and the
  // route search walk p y p d with it and see y, the brute force's optimum.
  const std::vector<std::string> q = {"y", "p", "d"};
  Setup s =
      one_robot(q, "d", "p", edges_of({"y", "d"}, {{"y", "p"}, {"p", "d"}}));
  s.resources = R"([{"name": "box", "divisible": false}])";
  s.truth = R"({"box": {"p": 1}})";
  s.spec = "F[4,4] T(0, home, {(x,1)}, {(box,1)})";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 4);
  const Eigen::VectorXd omega = omega_of(sc, {{"y", 0.5}});
  const int p = sc.env.find_state("p"), d = sc.env.find_state("d");
  const int to_d = sc.env.find_edge(p, d);
  Schedule plan;
  plan.horizon = 4;
  RobotRoute route = start_route(sc, 0);
  append_path(route, sc.env, {to_d});
  wait_until(route, 4);
  route.shipments = {Shipment{0, to_d, {1.0}}};
  plan.robots.push_back(route);
  plan.claims.push_back(Claim{0, 4, 1.0});
  REQUIRE(monitor_schedule(sc, plan, sc.truth).satisfaction == Approx(1));
  CHECK(exploration_value(
            sc, explore_windows(sc, plan, sc.truth, omega, unlimited()),
            omega) == Approx(0));
  for (const Schedule& moved :
       {explore_windows(sc, plan, sc.truth, omega, unlimited(), /*kicks=*/true),
        explore_routes(sc, plan, sc.truth, omega, unlimited())}) {
    const MonitorReport after = monitor_schedule(sc, moved, sc.truth);
    REQUIRE(after.feasible);
    CHECK(after.satisfaction == Approx(1));
    CHECK(exploration_value(sc, moved, omega) == Approx(0.5));
    CHECK(moved.robots[0].state_at(1) == sc.env.find_state("y"));
  }
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.5));
}

TEST_CASE(
    "exploration routes: the exact route search plans the stretches together",
    "[planner][exploration]") {
  // b2 - b1 - h - a; the robot at home h at 4 and at 6 (two tasks), Ω 0.3 at
  // a and 0.25 at b2. Taking a in the first stretch (more Ω) leaves the
  // second (two steps) nothing to see; the route search, over both
  // stretches at once from the waiting plan, sees b2 in the first and a in
  // the second: 0.55, the brute force's optimum.
  const std::vector<std::string> q = {"b2", "b1", "h", "a"};
  Setup s = one_robot(q, "h", "h",
                      edges_of(q, {{"b2", "b1"}, {"b1", "h"}, {"h", "a"}}));
  s.spec = "F[4,4] T(0, home, {(x,1)}, {}) && F[6,6] T(0, home, {(x,1)}, {})";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 6);
  const Eigen::VectorXd omega = omega_of(sc, {{"a", 0.3}, {"b2", 0.25}});
  Schedule plan = waiting_plan(sc);
  plan.claims = {Claim{0, 4, 1.0}, Claim{1, 6, 1.0}};
  REQUIRE(monitor_schedule(sc, plan, sc.truth).satisfaction == Approx(1));
  const Schedule routed =
      explore_routes(sc, plan, sc.truth, omega, unlimited());
  const MonitorReport after = monitor_schedule(sc, routed, sc.truth);
  REQUIRE(after.feasible);
  CHECK(after.satisfaction == Approx(1));
  CHECK(exploration_value(sc, routed, omega) == Approx(0.55));
  CHECK(routed.robots[0].state_at(2) == sc.env.find_state("b2"));
  CHECK(routed.robots[0].state_at(5) == sc.env.find_state("a"));
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.55));
}

TEST_CASE(
    "exploration routes: a claim slides to the latest step the plan allows",
    "[planner][exploration]") {
  // h - m - b; the robot waits at home h, F[2,4] T(0, home, {(x,1)}, {})
  // claimed at 2, Ω only at b (two steps away). Held at h at 2, no walk
  // reaches b; claimed at 4 (the robot is home then too), h m b m h does.
  const std::vector<std::string> q = {"h", "m", "b"};
  Setup s = one_robot(q, "h", "h", edges_of(q, {{"h", "m"}, {"m", "b"}}));
  s.spec = "F[2,4] T(0, home, {(x,1)}, {})";
  const Scenario sc = s.build();
  REQUIRE(sc.horizon == 4);
  const Eigen::VectorXd omega = omega_of(sc, {{"b", 0.5}});
  Schedule plan = waiting_plan(sc);
  plan.claims = {Claim{0, 2, 1.0}};
  REQUIRE(monitor_schedule(sc, plan, sc.truth).satisfaction == Approx(1));
  CHECK(exploration_value(
            sc, explore_windows(sc, plan, sc.truth, omega, unlimited()),
            omega) == Approx(0));
  const Schedule routed =
      explore_routes(sc, plan, sc.truth, omega, unlimited());
  const MonitorReport after = monitor_schedule(sc, routed, sc.truth);
  REQUIRE(after.feasible);
  CHECK(after.satisfaction == Approx(1));
  REQUIRE(routed.claims.size() == 1);
  CHECK(routed.claims[0].t == 4);
  CHECK(exploration_value(sc, routed, omega) == Approx(0.5));
  CHECK(brute_force(sc, 1.0, omega).value == Approx(1.5));
}

TEST_CASE("exploration at weight 1: an 8x8 grid round proven by its start",
          "[planner][exploration]") {
  // Round 1 of the sweep's 8x8 cell with one robot per class (seed 0) at
  // weight 1, replayed. The passes and the kicks stop one state short
  // (1.7957 of 1.8) whatever the time, and CBC does not move in 300 s:
  // every robot's pickups are held at their times. The reroute moves them,
  // and the start observes all 64 states.
  // The round stops at the proof, where the search's work budget lets it
  // (on every machine: the limit is a safety net).
  check_round_proven_by_start("weight-one-grid8", kNet);
}

TEST_CASE("exploration at weight 1: an 8x8 grid round proven by a courier",
          "[planner][exploration]") {
  // Round 3 (α = 0.64) of a loop of the sweep's 8x8 cell with one robot per
  // class, seed 2, replayed. b fetched both piles of h2 for its own task in
  // every start the greedy made, and the searches stopped at 63 of 64 states
  // (gap 0.31 %, CBC at the 60 s limit with 0 nodes). With c, bound for the
  // other task, as the courier of the pile at r6c3 (handed to b on the way),
  // the exact route observes all 64: proven by the start within the
  // search's work budget.
  check_round_proven_by_start("weight-one-grid8-s2", kNet, 0.64);
}

TEST_CASE("exploration value: the sight table gives the hop search's value",
          "[planner][exploration]") {
  // The case study (sensors of radius 0 and 1) and a round's plan: every
  // robot's prefix of its route, so that states drop out one by one.
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  const std::string data =
      std::string(CATLAS_SOURCE_DIR) + "/tests/data/weight-one-round1";
  const Eigen::VectorXd omega = load_omega(sc, data + "/omega.json");
  PlannerOptions o;
  o.encoder.alpha = 0.8;
  o.encoder.exploration_weight = 1;
  o.solver.threads = 1;
  o.solver.time_limit_s = 10;
  const PlanningResult r =
      plan_round(sc, load_stocks(sc, data + "/stocks.json"), omega, o);
  REQUIRE(has_solution(r.solve.status));
  const std::optional<Schedule> resolved = resolve(sc, r.plan);
  REQUIRE(resolved);
  const Schedule& full = *resolved;
  const SightTable sight = sight_table(sc);
  REQUIRE(sight.size() == static_cast<size_t>(sc.num_classes()));
  for (int cut : {1, 2, 5, 10, sc.horizon + 1}) {
    Schedule plan = full;
    for (RobotRoute& route : plan.robots)
      if (static_cast<int>(route.steps.size()) > cut) route.steps.resize(cut);
    INFO("steps kept " << cut);
    CHECK(exploration_value(plan, sc, sight, omega) ==
          exploration_value(sc, plan, omega));
  }
  CHECK(exploration_value(full, sc, sight, omega) == Approx(r.exploration));
}

TEST_CASE(
    "exploration windows: the kicks reach the ceiling of a grid round the "
    "passes leave short",
    "[planner][exploration]") {
  // Round 1 of the sweep's 7x7 cell with one robot per class, seed 2, at
  // weight 1, replayed. Without the kicks the start stops at 1.7912 of 1.8
  // whatever the time (one state unseen, every robot's route a local
  // optimum of the passes); undoing one walk and searching the others again
  // observes all 49 states, and the round is proven by its start.
  check_round_proven_by_start("weight-one-grid7-s2", 40);  // 0.1 s
}
