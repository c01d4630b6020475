// The upper bounds on J_sat (src/planner/bound.cpp): the resource bound of a
// flat formula (satisfaction_bound) and the formula bound of any shape
// (formula_bound), by hand and against the brute force's optimum on tiny
// instances: never below it, and equal to it where the doc's argument is
// tight (the stock totals, not travel, limit the plan).
#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/stocks.hpp"
#include "planner/bound.hpp"
#include "planner/brute_force.hpp"
#include "planner/case_study_tasks.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;

namespace {

const char* kH1H2 = R"([{"name": "h1", "divisible": true},
                        {"name": "h2", "divisible": true}])";

double bound_of(const std::string& spec, const std::string& truth) {
  Setup s;
  s.resources = kH1H2;
  s.truth = truth;
  s.spec = spec;
  auto cbc = make_cbc_solver();
  auto bound = satisfaction_bound(s.build(), s.build().truth, *cbc);
  REQUIRE(bound.has_value());
  return *bound;
}

}  // namespace

TEST_CASE("planner resource bound by hand", "[planner][bound]") {
  // Three tasks want 15, 15 and 10 of both; 31 of h1 pay 1 + 1 + 6/15.
  CHECK(bound_of("F[0,3] T(0, left, {(x,1)}, {(h1,15),(h2,15)}) && "
                 "F[0,3] T(0, mid, {(x,1)}, {(h1,15),(h2,15)}) && "
                 "F[0,3] T(0, right, {(x,1)}, {(h1,10),(h2,10)})",
                 R"({"h1": {"a": 20, "c": 11}, "h2": {"b": 36}})") ==
        Approx(2.4 / 3).margin(1e-6));
  // 8 of 10: the predicate cannot hold (value at most 1/2), 8/10 is paid.
  CHECK(bound_of("F[0,3] T(0, left, {(x,1)}, {(h1,10)})",
                 R"({"h1": {"b": 8}})") == Approx(0.5).margin(1e-6));
  CHECK(bound_of("F[0,3] T(0, left, {(x,1)}, {(h1,10)})",
                 R"({"h1": {"b": 4}})") == Approx(0.4).margin(1e-6));
  // ∨: the best single task.
  CHECK(bound_of("F[0,3] T(0, left, {(x,1)}, {(h1,10)}) || "
                 "F[0,3] T(0, mid, {(x,1)}, {(h1,20)})",
                 R"({"h1": {"b": 8}})") == Approx(0.5).margin(1e-6));
  // ∧ with an operand that is not F T: the formula bound. The robot starts
  // at a and reaches mid (b) at 1 at the earliest, so G[0,1] at mid holds at
  // most half the time: (0.4 + 0.5) / 2 (the resource bound counted the
  // operand 1: 0.7).
  CHECK(bound_of("F[0,3] T(0, left, {(x,1)}, {(h1,10)}) && "
                 "G[0,1] T(0, mid, {(x,1)})",
                 R"({"h1": {"b": 4}})") == Approx(0.45).margin(1e-6));
  // Enough of everything: the bound is 1.
  CHECK(bound_of("F[0,3] T(0, left, {(x,1)}, {(h1,10),(h2,1)})",
                 R"({"h1": {"b": 10}, "h2": {"a": 1}})") ==
        Approx(1).margin(1e-6));
  // Other shapes: the formula bound, here from the earliest arrival alone
  // (right, c, at 2: one instance of three).
  Setup g;
  g.spec = "G[0,2] T(0, right, {(x,1)})";
  auto cbc = make_cbc_solver();
  const auto held = satisfaction_bound(g.build(), g.build().truth, *cbc);
  REQUIRE(held);
  CHECK(*held == Approx(1.0 / 3).margin(1e-6));
  // A flat formula without resource tasks has no resource bound.
  g.spec = "F[0,2] T(0, right, {(x,1)})";
  CHECK_FALSE(satisfaction_bound(g.build(), g.build().truth, *cbc));
}

TEST_CASE("formula bound by hand", "[planner][bound]") {
  auto solver = make_cbc_solver();
  // The red task held for 3 starts: each instance consumes 15 of h1 and h2
  // (one state per region), the stock is 50 of each; yellow and green take
  // 25, the red instances share the other 25: red ≤ (25/15)/3 = 5/9, and
  // J_sat ≤ (5/9 + 1 + 1)/3 = 23/27.
  const Scenario held =
      planetary_with(std::string("F[0,30] G[0,2] ") + kRed + " && F[0,30] " +
                     kYellow + " && F[0,30] " + kGreen);
  const std::optional<double> b = formula_bound(held, held.truth, *solver);
  REQUIRE(b);
  CHECK(*b == Approx(23.0 / 27).margin(1e-6));
  CHECK(satisfaction_bound(held, held.truth, *solver) == b);
  // No robot reaches the red region at time 0: its capability part is 0,
  // its resource predicates hold at most (1 + 1)/3; F[0,0] picks t = 0.
  const Scenario now = planetary_with(std::string("F[0,0] G[0,0] ") + kRed);
  const std::optional<double> b0 = formula_bound(now, now.truth, *solver);
  REQUIRE(b0);
  CHECK(*b0 == Approx(2.0 / 3).margin(1e-6));
  // Stocks of zero: only the capability parts, 1/3 of each task.
  const Eigen::MatrixXd none =
      Eigen::MatrixXd::Zero(held.num_resources(), held.env.num_states());
  const std::optional<double> bz = formula_bound(held, none, *solver);
  REQUIRE(bz);
  CHECK(*bz == Approx(0).margin(1e-6));
}

TEST_CASE("formula bound gives up on windows of long windows",
          "[planner][bound]") {
  auto solver = make_cbc_solver();
  // 3,001 F windows of 3,001 steps under a G: 9·10⁶ lookups of constant
  // values, past the bound's budget of 2·10⁶: no bound rather than a wait.
  const Scenario big = planetary_with("G[0,3000] F[0,3000] T(0, red, {(a,1)})");
  CHECK_FALSE(formula_bound(big, big.truth, *solver));
  // Short windows of the same shape are bounded: a's robots reach red at
  // some time, so F holds at every instance.
  const Scenario small = planetary_with("G[0,30] F[0,30] T(0, red, {(a,1)})");
  const std::optional<double> b = formula_bound(small, small.truth, *solver);
  REQUIRE(b);
  CHECK(*b == Approx(1).margin(1e-6));
}

namespace {

// One tiny instance of the brute-force comparison: the hand-computed optimum
// and the hand-computed value of satisfaction_bound.
struct BoundCase {
  const char* what;
  Setup setup;
  double optimum;
  double bound;
};

Setup tiny(const std::string& resources, const std::string& truth,
           const std::string& spec) {
  Setup s;  // a - b - c (left, mid, right), one robot of class A at a
  s.resources = resources;
  s.truth = truth;
  s.spec = spec;
  return s;
}

// a and b both "pair", c unlabelled; robots of class A (capacity 0) at a and
// at b, each waiting at its state.
Setup pair_region(const std::string& resources, const std::string& truth,
                  const std::string& spec) {
  Setup s = tiny(resources, truth, spec);
  s.states =
      R"([{"id": "a", "labels": ["pair"]}, {"id": "b", "labels": ["pair"]},
                 {"id": "c"}])";
  s.robots = R"([{"class": "A", "start": "a"}, {"class": "A", "start": "b"}])";
  return s;
}

const char* kFuel = R"([{"name": "fuel", "divisible": true}])";
const char* kBoxes = R"([{"name": "box", "divisible": false}])";

std::vector<BoundCase> bound_cases() {
  return {
      // The robot is at b from 1; 1 fuel of the 2 wanted: the predicate
      // fails (value ≤ 1/2) and the stock pays 1/2. Bound: 2z ≤ 1, ζ = 0.
      {"one task, half its stock",
       tiny(kFuel, R"({"fuel": {"b": 1}})",
            "F[0,2] T(0, mid, {(x,1)}, {(fuel,2)})"),
       0.5, 0.5},
      // Two tasks want 2 each of the 3 at b: one is paid in full, the other
      // finds 1 left (predicate false, 1/2 paid): (1 + 1/2)/2. Bound:
      // 2z1 + 2z2 ≤ 3 with both predicates possible.
      {"two tasks share one stock",
       tiny(kFuel, R"({"fuel": {"b": 3}})",
            "F[0,2] T(0, mid, {(x,1)}, {(fuel,2)}) && "
            "F[0,2] T(0, mid, {(x,1)}, {(fuel,2)})"),
       0.75, 0.75},
      // The region {a, b} needs 1 fuel at each state (2 in all) and 1.5
      // exist: ζ = 0 (u = rs·|R| = 2 > 1.5), z ≤ 1/2; the plan pays
      // min(1, 0.5) = 1/2 with the predicate false at b.
      {"a region of two states needs its stock at both",
       pair_region(kFuel, R"({"fuel": {"a": 1, "b": 0.5}})",
                   "F[0,1] T(0, pair, {(x,1)}, {(fuel,1)})"),
       0.5, 0.5},
      // ∨: the best single task. The right task's 4 fuel exist in total
      // (1 at b, 3 at c), so its bound is 1; on the map c holds 3 of 4
      // (predicate false, 3/4 paid, value 1/2), and mid is 1/2 as above.
      {"or: the stock totals ignore where the stock lies",
       tiny(kFuel, R"({"fuel": {"b": 1, "c": 3}})",
            "F[0,2] T(0, mid, {(x,1)}, {(fuel,2)}) || "
            "F[0,2] T(0, right, {(x,1)}, {(fuel,4)})"),
       0.5, 1.0},
      // G[0,2] at mid: b is reached at 1 at the earliest, 2 of 3 instances.
      {"always: the earliest arrival",
       tiny("[]", "{}", "G[0,2] T(0, mid, {(x,1)})"), 2.0 / 3, 2.0 / 3},
      // F[0,1] G[0,1] at right (c at 2 at the earliest): G at 1 holds at 2
      // only, 1/2.
      {"eventually always: the earliest arrival",
       tiny("[]", "{}", "F[0,1] G[0,1] T(0, right, {(x,1)})"), 0.5, 0.5},
      // left U[1,2] right: at the switch s = 2 the robot is at c, so it left
      // a at 0: ½(1 + (1 + 0)/2) = 3/4 (s = 1: ½(0 + 1)). The bound takes
      // left at 0 and 1 and right at 2 at their best independently: 1.
      {"until: each switch time at its best",
       tiny("[]", "{}", "T(0, left, {(x,1)}) U[1,2] T(0, right, {(x,1)})"),
       0.75, 1.0},
      // Two instances (t = 0, 1) of a task on {a, b} wanting 1 box at each:
      // the boxes lie 2 at a and 1 at b. The first claim takes 1 at each; b
      // is then empty (predicate false, nothing to pay): (1 + 0)/2. The
      // bound's whole units (c·1 integer) allow one instance of the 3 boxes
      // (2 per instance): 1/2; without them 2c1 + 2c2 ≤ 3 gives 3/4.
      {"whole units of an indivisible resource",
       pair_region(kBoxes, R"({"box": {"a": 2, "b": 1}})",
                   "G[0,1] T(0, pair, {(x,1)}, {(box,1)})"),
       0.5, 0.5},
      // The same with 1.5 fuel at each state: the second claim finds 0.5 at
      // each (predicate false, value 1/2, 1/2 paid): (1 + 1/2)/2, the bound.
      {"divisible stock shared by two instances",
       pair_region(kFuel, R"({"fuel": {"a": 1.5, "b": 1.5}})",
                   "G[0,1] T(0, pair, {(x,1)}, {(fuel,1)})"),
       0.75, 0.75},
  };
}

}  // namespace

TEST_CASE("bound: never below the brute force's optimum, equal where tight",
          "[planner][bound]") {
  auto solver = make_cbc_solver();
  for (const BoundCase& c : bound_cases()) {
    INFO(c.what << ": " << c.setup.spec);
    const Scenario sc = c.setup.build();
    const Best best = brute_force(sc);
    REQUIRE(best.complete);
    CHECK(best.satisfaction == Approx(c.optimum).margin(1e-6));
    const std::optional<double> bound =
        satisfaction_bound(sc, sc.truth, *solver);
    REQUIRE(bound);
    CHECK(*bound == Approx(c.bound).margin(1e-6));
    CHECK(*bound >= best.satisfaction - 1e-6);
    // The formula bound reads every shape, flat ones too: also valid.
    const std::optional<double> formula = formula_bound(sc, sc.truth, *solver);
    REQUIRE(formula);
    CHECK(*formula >= best.satisfaction - 1e-6);
  }
}

TEST_CASE("bound: a stock moved away from the region does not change it",
          "[planner][bound]") {
  // The bounds read the stock totals S_h = Σ_q B[h,q] only: 3 fuel at b or
  // 1 at a and 2 at c give the same resource and formula bounds (3/4: two
  // tasks of 2 share 3), though no plan on the second map can pay more than
  // the robot brings (capacity 0: nothing moves, b holds nothing).
  auto solver = make_cbc_solver();
  const char* spec =
      "F[0,2] T(0, mid, {(x,1)}, {(fuel,2)}) && "
      "F[0,2] T(0, mid, {(x,1)}, {(fuel,2)})";
  const Scenario at_b = tiny(kFuel, R"({"fuel": {"b": 3}})", spec).build();
  const Scenario away =
      tiny(kFuel, R"({"fuel": {"a": 1, "c": 2}})", spec).build();
  for (const Scenario* sc : {&at_b, &away}) {
    CHECK(satisfaction_bound(*sc, sc->truth, *solver).value_or(-1) ==
          Approx(0.75).margin(1e-6));
    CHECK(formula_bound(*sc, sc->truth, *solver).value_or(-1) ==
          Approx(0.75).margin(1e-6));
  }
  // The brute force on the second map: the capability half of each task
  // only, nothing paid: 0.
  CHECK(brute_force(away).satisfaction == Approx(0).margin(1e-9));
}
