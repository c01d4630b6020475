// Repair for every mission (docs/formulation.md section 11, "Repair"): the
// repaired plan, scored by the monitor, is never below going on with the old
// plan, for the formula shapes of the shape suite and random formulas, with
// late robots (on an edge at the repair time), closed edges, breakdowns and
// shortfalls, with exchange states and with stocks that carry over.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "catlas/belief.hpp"
#include "catlas/execution.hpp"
#include "catlas/formula.hpp"
#include "catlas/loop.hpp"
#include "catlas/scenario.hpp"
#include "catlas/travel.hpp"

using namespace catlas;

namespace {

// The line a - b - c - d - e (labels left at a, mid at c, right at e) with
// self-loops, b <-> c and d <-> e taking 2 steps or 4, and a detour b <-> d
// of 3. Two carriers of class A (capability x) at a and e, one robot of
// class B (capability y) at c; fuel at b and d.
std::string scenario_text(const std::string& spec, bool exchange,
                          bool carry_over) {
  std::ostringstream s;
  s << R"({"name": "repair-shapes",
  "environment": {"states": [{"id": "a", "labels": ["left"]}, {"id": "b"},
      {"id": "c", "labels": ["mid"]}, {"id": "d"}, {"id": "e", "labels": ["right"]}],
    "edges": [{"from": "a", "to": "a", "weight": 1}, {"from": "b", "to": "b", "weight": 1},
      {"from": "c", "to": "c", "weight": 1}, {"from": "d", "to": "d", "weight": 1},
      {"from": "e", "to": "e", "weight": 1},
      {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
      {"from": "c", "to": "d", "weight": 1}, {"from": "d", "to": "c", "weight": 1},
      {"from": "b", "to": "c", "weight": 2, "blocked": 0.1,
       "durations": [{"steps": 2, "p": 0.6}, {"steps": 4, "p": 0.4}]},
      {"from": "c", "to": "b", "weight": 2,
       "durations": [{"steps": 2, "p": 0.6}, {"steps": 4, "p": 0.4}]},
      {"from": "d", "to": "e", "weight": 2, "blocked": 0.1,
       "durations": [{"steps": 2, "p": 0.6}, {"steps": 4, "p": 0.4}]},
      {"from": "e", "to": "d", "weight": 2,
       "durations": [{"steps": 2, "p": 0.6}, {"steps": 4, "p": 0.4}]},
      {"from": "b", "to": "d", "weight": 3}, {"from": "d", "to": "b", "weight": 3}]},
  "resources": [{"name": "fuel", "divisible": true}],
  "classes": [{"name": "A", "capabilities": ["x"], "capacity": 2, "failure": 0.02,
               "sensor": {"sigma": {"fuel": 0.5}, "radius": 0}},
              {"name": "B", "capabilities": ["y"], "capacity": 0,
               "sensor": {"sigma": {"fuel": 0.5}, "radius": 0}}],
  "robots": [{"class": "A", "start": "a"}, {"class": "A", "start": "e"},
             {"class": "B", "start": "c"}],
  "truth": {"fuel": {"b": 1, "d": 2}},)";
  if (exchange)
    s << R"( "exchange": {"states": ["b", "d"], "labels": ["right"]},)";
  if (carry_over) s << R"( "dynamics": {"reset": false},)";
  s << R"( "specification": ")" << spec << R"("})";
  return s.str();
}

// The shapes of the shape suite (tests/data/shapes/), on this map.
const std::vector<std::string> kShapes = {
    "F[0,8] T(0, right, {(x,1)}, {(fuel,1)})",
    "F[0,4] G[0,2] T(0, mid, {(x,1)}) && F[0,8] T(0, right, {(x,1)})",
    "G[0,1] (T(0, mid, {(y,1)}) U[0,6] T(0, right, {(x,1)}))",
    "(G[0,1] T(0, left, {(x,1)})) U[1,6] T(0, mid, {(x,1)}, {(fuel,1)})",
    "T(0, left, {(x,1)}) U[1,7] T(0, right, {(x,1)}, {(fuel,1)})",
    "F[0,6] T(0, mid, {(x,1)}, {(fuel,2)}) && F[1,8] T(0, right, {(x,1)})",
    "(F[0,5] T(0, right, {(x,1)}) || F[0,7] T(0, mid, {(y,1)})) && "
    "F[0,8] T(0, left, {(x,1)}, {(fuel,1)})",
    "F[0,8] F[0,2] T(0, mid, {(x,1)})",
    "F[0,6] G[0,3] T(0, right, {(x,1)})",
    "F[0,8] (T(0, mid, {(x,1)}) U[0,4] T(0, right, {(x,1)}))",
    "F[0,8] (T(0, mid, {(y,1)}) && T(0, right, {(x,1)}))",
    "G[0,2] F[0,7] T(0, mid, {(x,1)})",
    "G[0,4] G[0,1] T(0, mid, {(y,1)})",
    "G[4,8] (T(0, mid, {(x,1)}) && T(0, right, {(x,1)}))",
    "G[3,8] (T(0, mid, {(x,1)}) || T(0, right, {(x,1)}))",
    "(F[0,8] T(0, right, {(x,1)})) U[0,6] T(0, mid, {(x,2)})",
    "T(0, mid, {(y,1)}) U[0,4] (T(0, right, {(x,1)}) U[0,4] T(0, left, "
    "{(x,1)}))",
    "(T(0, mid, {(y,1)}) && T(0, right, {(x,1)})) U[0,6] T(0, left, {(x,1)})",
    "F[0,8] T(0, right, {(x,2)})",
    "F[0,8] T(0, right, {(x,1)}) && F[0,8] T(0, left, {(x,1)}) && F[0,8] "
    "T(0, mid, {(y,1)})",
    "(F[0,8] T(0, right, {(x,1)}) && F[0,8] T(0, mid, {(y,1)})) || F[0,4] "
    "T(0, left, {(x,1)}, {(fuel,1)})",
};

// Random formulas of the grammar of the planner property tests (∧, ∨, F, G,
// U over tasks of the capabilities x and y, some with fuel), with windows
// long enough for travel to matter.
class FormulaGenerator {
 public:
  explicit FormulaGenerator(unsigned long long seed) : rng_(seed) {}
  int pick(int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng_);
  }
  std::string task() {
    static const char* labels[] = {"left", "mid", "right"};
    std::string t = std::string("T(0, ") + labels[pick(0, 2)] + ", {(" +
                    (pick(0, 3) == 0 ? "y" : "x") + ",1)}";
    if (pick(0, 2) == 0) t += ", {(fuel," + std::to_string(pick(1, 2)) + ")}";
    return t + ")";
  }
  std::string interval() {
    const int a = pick(0, 3);
    return "[" + std::to_string(a) + "," + std::to_string(a + pick(1, 4)) + "]";
  }
  std::string formula(int depth) {
    if (depth == 0) return task();
    switch (pick(0, 4)) {
      case 0:
        return "(" + formula(depth - 1) + " && " + formula(depth - 1) + ")";
      case 1:
        return "(" + formula(depth - 1) + " || " + formula(depth - 1) + ")";
      case 2:
        return "F" + interval() + " " + formula(depth - 1);
      case 3:
        return "G" + interval() + " " + formula(depth - 1);
      default:
        return "(" + formula(depth - 1) + " U" + interval() + " " +
               formula(depth - 1) + ")";
    }
  }
  /// Depth 1 or 2, horizon in [4, 10], drawn again until it is.
  std::string mission() {
    for (;;) {
      const std::string spec = formula(pick(1, 2));
      const int K = bound(parse_formula(spec));
      if (K >= 4 && K <= 10) return spec;
    }
  }

 private:
  std::mt19937_64 rng_;
};

// The law that always draws `steps` on every edge with a distribution
// (W(e) when `steps` is 0 or not in its support).
TravelLaw fixed_law(const Scenario& sc, int steps) {
  TravelLaw law(sc.env.num_edges());
  for (int e = 0; e < sc.env.num_edges(); ++e) {
    const auto& d = sc.env.travel(e).durations;
    if (d.empty()) continue;
    law[e].assign(d.size(), 0);
    size_t at = 0;
    for (size_t i = 0; i < d.size(); ++i)
      if (d[i].steps == (steps > 0 ? steps : sc.env.edge(e).weight)) at = i;
    law[e][at] = 1;
  }
  return law;
}

double on_monitor(const Scenario& sc, const Plan& plan,
                  const TravelDraw& draw) {
  const Execution ex = execute_plan(sc, realise_plan(sc, plan, draw).plan);
  REQUIRE(ex.report.feasible);
  return ex.report.satisfaction;
}

struct Tally {
  ~Tally() {
    if (std::getenv("REPAIR_DEBUG"))
      std::cerr << "cases " << cases << " repairs " << repairs << " accepted "
                << accepted << " on_edge " << on_edge << " taken "
                << on_edge_accepted << " improved " << improved << "\n";
  }
  int cases = 0;
  int repairs = 0;
  int accepted = 0;
  int on_edge = 0;  ///< repairs with a robot on an edge at the repair time
  int on_edge_accepted = 0;  ///< of which taken
  int improved = 0;
};

// One case: the plan on the truth (or on a belief wrong at b for a
// shortfall), one departure from it of kind `kind` (0 late, 1 closed edge,
// 2 breakdown, 3 shortfall), the future as the robots then know it.
void check_case(const std::string& spec, int kind, unsigned long long seed,
                bool exchange, bool carry_over, Tally& tally) {
  const Scenario sc = parse_scenario(scenario_text(spec, exchange, carry_over),
                                     "repair-shapes.json");
  const int Q = sc.env.num_states();
  Belief belief{sc.truth, Eigen::MatrixXd::Constant(1, Q, 1e-12)};
  if (kind == 3) belief.mean(0, sc.env.find_state("b")) = 3;  // truth 1
  belief.travel = make_prior(sc).travel;
  PlannerOptions po = planner_options(sc);
  po.solver.threads = 1;
  po.solver.time_limit_s = 20;
  po.encoder.alpha = 0;
  const Eigen::VectorXd omega = Eigen::VectorXd::Constant(Q, 1.0 / Q);
  const PlanningResult planned =
      plan_round(sc, planning_stocks(sc, belief), omega, po);
  if (!has_solution(planned.solve.status)) return;
  std::mt19937_64 pick(seed);
  TravelDraw draw;
  draw.closed.assign(sc.env.num_edges(), 0);
  draw.breakdown.assign(sc.robots.size(), sc.horizon + 1);
  draw.seed = seed;
  draw.law = fixed_law(sc, 0);
  // The edges the plan takes (multi-step moves), once per traversal.
  std::vector<int> used;
  for (const RobotPlan& r : planned.plan.robots)
    for (size_t t = 0; t + 1 < r.timeline.size(); ++t)
      if (!r.timeline[t].on_edge() && r.timeline[t + 1].on_edge())
        used.push_back(
            sc.env.find_edge(sc.env.find_state(r.timeline[t].state),
                             sc.env.find_state(r.timeline[t + 1].to)));
  if (kind == 0) {
    // One traversal late: an uncertain edge the plan takes once takes 4
    // (the robots on it at the repair time then know when they arrive).
    std::vector<int> once;
    for (int e : used)
      if (!sc.env.travel(e).durations.empty() &&
          std::count(used.begin(), used.end(), e) == 1)
        once.push_back(e);
    if (once.empty()) return;
    const int e = once[pick() % once.size()];
    draw.law[e] = fixed_law(sc, 4)[e];
  } else if (kind == 1) {  // close an edge the plan takes
    if (used.empty()) return;
    draw.closed[used[pick() % used.size()]] = 1;
  } else if (kind == 2) {
    draw.breakdown[pick() % sc.robots.size()] =
        1 + static_cast<int>(pick() % sc.horizon);
  }
  RepairOptions ro;
  ro.planner = po;
  const double old = on_monitor(sc, planned.plan, draw);
  const RepairedPlan repaired =
      repair_plan(sc, planned.plan, belief, ro, std::mt19937_64(seed), draw);
  const double now = on_monitor(sc, repaired.plan, draw);
  INFO(spec << " kind " << kind << " seed " << seed
            << (exchange ? " exchange" : "")
            << (carry_over ? " carry-over" : ""));
  CHECK(now >= old - 1e-6);
  if (now < old - 1e-6 && std::getenv("REPAIR_DEBUG")) {
    for (const RepairRecord& r : repaired.repairs)
      std::cerr << "repair t=" << r.time << " cause " << r.cause << " robot "
                << r.robot << " status " << r.status << " acc " << r.accepted
                << " exp " << r.expected_before << "->" << r.expected_after
                << " sat " << r.satisfaction_before << "->"
                << r.satisfaction_after << "\n";
    std::cerr << "OLD " << to_json(planned.plan).dump() << "\nOLDREAL "
              << to_json(realise_plan(sc, planned.plan, draw).plan).dump()
              << "\nNEW " << to_json(repaired.plan).dump() << "\nNEWREAL "
              << to_json(realise_plan(sc, repaired.plan, draw).plan).dump()
              << "\n";
  }
  ++tally.cases;
  tally.improved += now > old + 1e-6 ? 1 : 0;
  const Realisation before = realise_plan(sc, planned.plan, draw);
  for (const RepairRecord& r : repaired.repairs) {
    ++tally.repairs;
    tally.accepted += r.accepted ? 1 : 0;
    for (const RobotPlan& rp : before.plan.robots)
      if (rp.timeline.at(r.time).on_edge()) {
        ++tally.on_edge;
        tally.on_edge_accepted += r.accepted ? 1 : 0;
        break;
      }
  }
}

}  // namespace

TEST_CASE("repair property: the shape suite's shapes, every departure",
          "[repair]") {
  Tally tally;
  unsigned long long seed = 1;
  for (const std::string& spec : kShapes)
    for (int kind = 0; kind < 4; ++kind)
      check_case(spec, kind, seed++, false, false, tally);
  // Repairs were made and taken, some with robots on edges, some better.
  CHECK(tally.cases >= 60);
  CHECK(tally.accepted >= 5);
  CHECK(tally.on_edge >= 5);
  CHECK(tally.on_edge_accepted >= 1);
  CHECK(tally.improved >= 3);
}

TEST_CASE("repair property: random formulas, every departure", "[repair]") {
  Tally tally;
  FormulaGenerator gen(35);
  for (unsigned long long seed = 100; seed < 124; ++seed)
    check_case(gen.mission(), static_cast<int>(seed % 4), seed, false, false,
               tally);
  CHECK(tally.cases >= 18);
  CHECK(tally.accepted >= 1);
}

TEST_CASE("repair property: exchange states and stocks that carry over",
          "[repair]") {
  Tally tally;
  unsigned long long seed = 200;
  for (size_t i = 0; i < kShapes.size(); i += 3)
    for (int kind = 0; kind < 4; ++kind) {
      check_case(kShapes[i], kind, seed, true, false, tally);
      check_case(kShapes[i], kind, seed + 1000, false, true, tally);
      ++seed;
    }
  CHECK(tally.cases >= 40);
  CHECK(tally.accepted >= 1);
}
