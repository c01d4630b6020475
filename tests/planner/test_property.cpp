// Random formulas over the whole grammar on tiny instances where brute force
// is possible: the satisfaction bound is never below the brute-force
// optimum, and the planner's proven optimum equals it, with and without its
// constructive start.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <random>
#include <sstream>
#include <string>

#include "catlas/formula.hpp"
#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "planner/bound.hpp"
#include "planner/brute_force.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;

namespace {

/// Random formulas and scenarios on the line a - b - c (labels left, mid,
/// right), from one seed.
class Generator {
 public:
  explicit Generator(unsigned long long seed) : rng_(seed) {}

  int pick(int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng_);
  }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }

  std::string interval() {
    const int a = pick(0, 1);
    return "[" + std::to_string(a) + "," + std::to_string(a + pick(0, 1)) + "]";
  }

  std::string task() {
    static const char* labels[] = {"left", "mid", "right"};
    std::ostringstream out;
    out << "T(" << pick(0, 1) << ", " << labels[pick(0, 2)] << ", {";
    if (chance(0.8)) out << "(x," << 1 << ")";
    if (chance(0.25)) out << (out.str().back() == '{' ? "" : ",") << "(y,1)";
    out << "}";
    if (chance(0.6)) {
      out << ", {";
      const bool box = chance(0.6), fuel = !box || chance(0.4);
      if (box) out << "(box," << pick(1, 2) << ")";
      if (fuel) out << (box ? "," : "") << "(fuel," << pick(1, 2) << ")";
      out << "}";
    }
    out << ")";
    return out.str();
  }

  std::string formula(int depth) {
    if (depth == 0) return chance(0.1) ? "true" : task();
    switch (pick(0, 5)) {
      case 0:
        return "(" + formula(depth - 1) + " && " + formula(depth - 1) + ")";
      case 1:
        return "(" + formula(depth - 1) + " || " + formula(depth - 1) + ")";
      case 2:
        return "F" + interval() + " " + formula(depth - 1);
      case 3:
        return "G" + interval() + " " + formula(depth - 1);
      case 4:
        return "(" + formula(depth - 1) + " U" + interval() + " " +
               formula(depth - 1) + ")";
      default:
        return task();
    }
  }

  /// A formula of depth 1 or 2 whose horizon is at most `max_bound` (drawn
  /// again until it is).
  std::string formula_within(int max_bound) {
    std::string spec;
    do {
      spec = formula(pick(1, 2));
    } while (bound(parse_formula(spec)) > max_bound);
    return spec;
  }

  /// A scenario for `spec`: a carrier of class A (capability x) at a, and
  /// sometimes a robot of class B (capability y, carrying nothing) at c; an
  /// indivisible box and a divisible fuel at random states.
  Scenario scenario(const std::string& spec, bool indivisible_box,
                    bool exchange = false, const char* edges = kLineEdges) {
    Setup s;
    s.edges = edges;
    if (exchange) {  // a random non-empty set of exchange states
      static const char* names[] = {"a", "b", "c"};
      static const char* labels[] = {"left", "mid", "right"};
      const int mask = pick(1, 6);  // never all three
      std::string states, by_label;
      for (int i = 0; i < 3; ++i) {
        if (!(mask & (1 << i))) continue;
        const bool as_label = chance(0.5);
        std::string& list = as_label ? by_label : states;
        list += std::string(list.empty() ? "" : ", ") + "\"" +
                (as_label ? labels[i] : names[i]) + "\"";
      }
      s.exchange =
          "{\"states\": [" + states + "], \"labels\": [" + by_label + "]}";
    }
    s.spec = spec;
    s.resources = std::string(R"([{"name": "box", "divisible": )") +
                  (indivisible_box ? "false" : "true") +
                  R"(}, {"name": "fuel", "divisible": true}])";
    const bool uniform = chance(0.5);
    s.classes = std::string(R"([{"name": "A", "capabilities": ["x"], )") +
                (uniform ? R"("capacity": 2})"
                         : R"("capacity": {"box": 2, "fuel": 1}})") +
                R"(, {"name": "B", "capabilities": ["y"], "capacity": 0}])";
    s.robots = chance(0.5) ? R"([{"class": "A", "start": "a"},
                                 {"class": "B", "start": "c"}])"
                           : R"([{"class": "A", "start": "a"}])";
    static const char* states[] = {"a", "b", "c"};
    s.truth = std::string(R"({"box": {")") + states[pick(0, 2)] + R"(": )" +
              std::to_string(pick(0, 3)) + R"(}, "fuel": {")" +
              states[pick(0, 2)] + R"(": )" + std::to_string(pick(0, 2)) + "}}";
    return s.build();
  }

 private:
  std::mt19937_64 rng_;
};

/// The line a - b - c with b → c taking 2 steps, c → b and a → c 3, no
/// self-loop at b (a robot cannot wait there).
const char* const kSlowLineEdges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
    {"from": "b", "to": "c", "weight": 2}, {"from": "c", "to": "b", "weight": 3},
    {"from": "a", "to": "c", "weight": 3}])";

/// Runs `cases` random instances; returns how many were checked (brute
/// force complete within its budget).
int check_random_instances(unsigned long long seed, int cases,
                           bool indivisible_box, bool exchange = false) {
  Generator gen(seed);
  auto solver = make_cbc_solver();
  int checked = 0;
  for (int i = 0; i < cases; ++i) {
    // Horizons up to 4 keep the brute force small.
    const std::string spec = gen.formula_within(4);
    const Scenario sc = gen.scenario(spec, indivisible_box, exchange);
    BruteForceOptions search;
    search.claim_grid = true;
    search.max_plans = 60000;
    const Best best = brute_force(sc, 0, Eigen::VectorXd(), search);
    if (!best.complete) continue;
    ++checked;
    INFO("case " << i << ": " << spec << " (horizon " << sc.horizon << ", "
                 << sc.robots.size() << " robots, box "
                 << (indivisible_box ? "indivisible" : "divisible")
                 << (exchange ? ", exchange states " : "") << ")");
    if (auto b = satisfaction_bound(sc, sc.truth, *solver))
      CHECK(*b >= best.satisfaction - 1e-6);
    for (bool start : {false, true}) {
      INFO("constructive start " << start);
      const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc),
                                          exact_planner(start), *solver);
      REQUIRE(r.solve.status == SolveStatus::kOptimal);
      CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
      CHECK(r.satisfaction == Approx(best.satisfaction).margin(1e-6));
    }
  }
  return checked;
}

}  // namespace

TEST_CASE("planner property: random formulas, divisible resources",
          "[planner][property]") {
  CHECK(check_random_instances(11, 80, false) >= 40);
}

TEST_CASE("planner property: random formulas, an indivisible resource",
          "[planner][property]") {
  CHECK(check_random_instances(12, 80, true) >= 40);
}

TEST_CASE("planner property: random formulas, exchange states",
          "[planner][property]") {
  CHECK(check_random_instances(13, 80, false, true) >= 40);
  CHECK(check_random_instances(14, 40, true, true) >= 20);
}

TEST_CASE("planner property: exchange states with several carriers of a class",
          "[planner][property][exchange]") {
  // Two or three carriers of class A through closed states: no round
  // throws, every plan reported keeps the rule (the monitor accepts it) and
  // carries its monitor's value, and no round falls back on its start
  // (these rounds are proven within their limit).
  Generator gen(15);
  auto solver = make_cbc_solver();
  int fallbacks = 0;
  for (int i = 0; i < 200; ++i) {
    const std::string spec = gen.formula_within(6);
    Scenario sc = gen.scenario(spec, gen.chance(0.5), true);
    const int carriers = gen.pick(2, 3);
    const int start = sc.robots[0].start;
    for (int n = 1; n < carriers; ++n)
      sc.robots.push_back(Robot{"A." + std::to_string(n + 1), 0,
                                n == 1 ? start : sc.env.num_states() - 1});
    // (A.1 stays first: the robots of one class in id order.)
    std::stable_sort(
        sc.robots.begin(), sc.robots.end(),
        [](const Robot& a, const Robot& b) { return a.cls < b.cls; });
    INFO("case " << i << ": " << spec << ", " << carriers << " carriers");
    for (bool with_start : {false, true}) {
      INFO("constructive start " << with_start);
      PlanningResult r;
      REQUIRE_NOTHROW(r = plan_round(sc, sc.truth, uniform_omega(sc),
                                     exact_planner(with_start), *solver));
      REQUIRE(has_solution(r.solve.status));
      const MonitorReport check = monitor_plan(sc, r.plan, sc.truth);
      CHECK(check.feasible);
      CHECK(check.satisfaction == Approx(r.satisfaction).margin(1e-9));
      // The carrier slots make the model exact: the decoded plan keeps the
      // rule and has the model's value (no fall-back on the start).
      CHECK(r.milp_satisfaction == Approx(r.satisfaction).margin(1e-6));
      fallbacks += r.solve.status == SolveStatus::kFeasible;
    }
  }
  CHECK(fallbacks == 0);
}

namespace {

/// The fork around b: a, c and d each joined to b, weight 1 both ways,
/// waits everywhere (labels: a left, b mid, c right; d none).
const char* const kForkStates =
    R"([{"id": "a", "labels": ["left"]}, {"id": "b", "labels": ["mid"]},
        {"id": "c", "labels": ["right"]}, {"id": "d"}])";
const char* const kForkEdges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "b", "to": "b", "weight": 1},
    {"from": "c", "to": "c", "weight": 1}, {"from": "d", "to": "d", "weight": 1},
    {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
    {"from": "c", "to": "b", "weight": 1}, {"from": "b", "to": "c", "weight": 1},
    {"from": "d", "to": "b", "weight": 1}, {"from": "b", "to": "d", "weight": 1}])";

/// `spec` on the fork with b never an exchange state (a, c and d each one
/// at random, at least one of them), two or three carriers of class A (at a, d
/// and c) and stocks at a and d: loads of one class meet at b, where the rule
/// forbids them to merge or split.
Scenario fork_scenario(Generator& gen, const std::string& spec) {
  Setup s;
  s.states = kForkStates;
  s.edges = kForkEdges;
  s.spec = spec;
  std::string open;
  for (const char* q : {"a", "c", "d"})
    if (gen.chance(0.7))
      open += std::string(open.empty() ? "" : ", ") + "\"" + q + "\"";
  if (open.empty()) open = "\"a\"";
  s.exchange = "{\"states\": [" + open + "]}";
  // Whole units only, so that the brute force's whole carries and grid of
  // claims cover every plan.
  s.resources = R"([{"name": "box", "divisible": false},
                    {"name": "fuel", "divisible": false}])";
  s.classes = std::string(R"([{"name": "A", "capabilities": ["x"], )") +
              (gen.chance(0.5) ? R"("capacity": 2})"
                               : R"("capacity": {"box": 2, "fuel": 1}})") +
              R"(, {"name": "B", "capabilities": ["y"], "capacity": 0}])";
  s.robots = R"([{"class": "A", "start": "a"}, {"class": "A", "start": "d"})";
  if (gen.chance(0.3)) s.robots += R"(, {"class": "A", "start": "c"})";
  if (gen.chance(0.3)) s.robots += R"(, {"class": "B", "start": "c"})";
  s.robots += "]";
  s.truth = R"({"box": {"a": )" + std::to_string(gen.pick(0, 2)) +
            R"(, "d": )" + std::to_string(gen.pick(0, 2)) + R"(}, "fuel": {")" +
            (gen.chance(0.5) ? "a" : "d") + R"(": )" +
            std::to_string(gen.pick(0, 2)) + "}}";
  return s.build();
}

/// A formula that needs loads across b: a resource task at c (right) late
/// enough for a carrier from a or d, under F or U, joined by ∧ or ∨ with a
/// second one, a robot at a or b (left, mid) at 2 or 3 (then one carrier
/// would have to take both loads on at b, a merge) or a random formula.
std::string fork_formula(Generator& gen) {
  auto carried = [&] {
    const char* what = gen.chance(0.5) ? "box" : "fuel";
    const std::string task = std::string("T(0, right, {") +
                             (gen.chance(0.5) ? "(x,1)" : "") + "}, {(" + what +
                             "," + std::to_string(gen.pick(1, 3)) + ")})";
    if (gen.chance(0.3)) return "(T(0, left, {(x,1)}) U[2,3] " + task + ")";
    return "F[2," + std::to_string(gen.pick(2, 3)) + "] " + task;
  };
  const std::string first = carried();
  const std::string back = "F[2," + std::to_string(gen.pick(2, 3)) + "] T(0, " +
                           (gen.chance(0.5) ? "left" : "mid") + ", {(x,1)})";
  const int partner = gen.pick(0, 3);
  const std::string second = partner == 0   ? carried()
                             : partner == 3 ? gen.formula(1)
                                            : back;
  std::string spec =
      "(" + first + (gen.chance(0.7) ? " && " : " || ") + second + ")";
  return bound(parse_formula(spec)) <= 4 ? spec : first;
}

}  // namespace

TEST_CASE(
    "planner property: carriers of one class through a closed state, "
    "against brute force",
    "[planner][property][exchange]") {
  // Two or three carriers of class A meet at b, which is never an exchange
  // state. The carrier slots make the model exact there: the proven
  // optimum, with and without the constructive start, is the brute force's
  // (over plans that keep the rule), the decoded plan is the one reported
  // (no fall-back on the start) and the monitor accepts it, and the bound
  // is never below the optimum.
  Generator gen(18);
  auto solver = make_cbc_solver();
  int checked = 0, through_b = 0;
  for (int i = 0; i < 80; ++i) {
    const std::string spec =
        gen.chance(0.6) ? fork_formula(gen) : gen.formula_within(4);
    const Scenario sc = fork_scenario(gen, spec);
    BruteForceOptions search;
    search.claim_grid = true;
    search.max_plans = 60000;
    const Best best = brute_force(sc, 0, Eigen::VectorXd(), search);
    if (!best.complete) continue;
    ++checked;
    INFO("case " << i << ": " << spec << " (horizon " << sc.horizon << ", "
                 << sc.robots.size() << " robots)");
    if (auto b = satisfaction_bound(sc, sc.truth, *solver))
      CHECK(*b >= best.satisfaction - 1e-6);
    for (bool start : {false, true}) {
      INFO("constructive start " << start);
      const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc),
                                          exact_planner(start), *solver);
      REQUIRE(r.solve.status == SolveStatus::kOptimal);
      CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
      CHECK(r.satisfaction == Approx(best.satisfaction).margin(1e-6));
      CHECK(r.milp_satisfaction == Approx(r.satisfaction).margin(1e-6));
    }
    for (const RobotPlan& rp : best.plan.robots)
      for (const Carry& c : rp.carry) through_b += c.from == "b";
  }
  CHECK(checked >= 40);
  CHECK(through_b >= 10);  // loads do cross b in the optimal plans
}

TEST_CASE("planner property: random formulas at exploration weight 1",
          "[planner][property][exploration]") {
  // The paper's objective J_sat + α·J_exp with α = 1 and a random Ω, on
  // the line and on the line with slow edges and a state without a
  // self-loop: the planner's proven optimum (with the exploration start:
  // the window search, the beam, the earlier-starts search) equals the brute
  // force's, and its plan is one the monitor accepts.
  Generator gen(16);
  auto solver = make_cbc_solver();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> weight(0.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 80; ++i) {
    const std::string spec = gen.formula_within(4);
    const bool slow = gen.chance(0.5);
    const Scenario sc = gen.scenario(spec, gen.chance(0.5), false,
                                     slow ? kSlowLineEdges : kLineEdges);
    Eigen::VectorXd omega(sc.env.num_states());
    for (int q = 0; q < omega.size(); ++q) omega(q) = weight(rng);
    omega /= omega.sum();
    BruteForceOptions search;
    search.claim_grid = true;
    search.max_plans = 60000;
    const Best best = brute_force(sc, 1.0, omega, search);
    if (!best.complete) continue;
    ++checked;
    INFO("case " << i << ": " << spec << " (horizon " << sc.horizon << ", "
                 << sc.robots.size() << " robots"
                 << (slow ? ", slow edges" : "") << ")");
    PlannerOptions o = exact_planner(true);
    o.encoder.alpha = 1;
    o.encoder.exploration_weight = 1;
    const PlanningResult r = plan_round(sc, sc.truth, omega, o, *solver);
    REQUIRE(r.solve.status == SolveStatus::kOptimal);
    CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
    CHECK(r.solve.objective == Approx(best.value).margin(1e-6));
    CHECK(r.satisfaction + r.exploration == Approx(best.value).margin(1e-6));
  }
  CHECK(checked >= 40);
}

TEST_CASE("planner property: the formula bound of an until beside a task",
          "[planner][property]") {
  // A case the fork property found: with CBC's preprocessing the formula
  // bound's model (optimum 0.5: the claim of 2 fuel at a at t = 0 makes the
  // until 1, the task at c counts 0) was solved to 0.25, and the bound row
  // capped the round there. The brute force and the planner agree on 0.5.
  Setup s;
  s.states = kForkStates;
  s.edges = kForkEdges;
  s.resources = R"([{"name": "fuel", "divisible": false}])";
  s.classes = R"([{"name": "A", "capabilities": ["x"], "capacity": 2}])";
  s.robots = R"([{"class": "A", "start": "a"}, {"class": "A", "start": "d"}])";
  s.truth = R"({"fuel": {"a": 2}})";
  s.spec =
      "T(1, right, {(x,1)}) && (T(1, left, {(x,1)}) U[0,1] T(0, left, "
      "{(x,1)}, {(fuel,2)}))";
  const Scenario sc = s.build();
  const Best best = brute_force(sc);
  REQUIRE(best.satisfaction == Approx(0.5));
  auto solver = make_cbc_solver();
  const auto bound = formula_bound(sc, sc.truth, *solver);
  REQUIRE(bound);
  CHECK(*bound >= best.satisfaction - 1e-6);
  for (bool start : {false, true}) {
    INFO("constructive start " << start);
    const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc),
                                        exact_planner(start), *solver);
    REQUIRE(r.solve.status == SolveStatus::kOptimal);
    CHECK(r.satisfaction == Approx(0.5).margin(1e-6));
  }
}
