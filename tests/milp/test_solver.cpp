#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <thread>

#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/sweep.hpp"
#include "scoped_env.hpp"

using namespace catlas;
using catlas_test::ScopedEnv;

namespace {

SolverOptions quick() {
  SolverOptions o;
  o.time_limit_s = 20;
  o.mip_gap = 0;
  return o;
}

// values {10, 13, 7, 8}, weights {5, 6, 3, 4}, capacity 10: the best pack is
// items 1 and 3 (21); the LP takes items 2, 1 and a fifth of item 0 (22).
MilpModel knapsack(VarType type) {
  MilpModel m;
  const double value[] = {10, 13, 7, 8}, weight[] = {5, 6, 3, 4};
  LinExpr cap;
  for (int j = 0; j < 4; ++j) {
    int x = m.add_variable("x" + std::to_string(j), type, 0, 1, value[j]);
    cap.add(x, weight[j]);
  }
  m.add_row("capacity", cap, -kInf, 10);
  m.set_sense(Sense::kMaximize);
  return m;
}

// 3x3 assignment, costs {{4, 1, 3}, {2, 0, 5}, {3, 2, 2}}, offset 10; column
// 3i + j assigns i to j.
MilpModel assignment() {
  const double cost[3][3] = {{4, 1, 3}, {2, 0, 5}, {3, 2, 2}};
  MilpModel m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m.add_variable("x" + std::to_string(i) + std::to_string(j),
                     VarType::kBinary, 0, 1, cost[i][j]);
  for (int i = 0; i < 3; ++i) {
    LinExpr row, col;
    for (int j = 0; j < 3; ++j) {
      row.add(3 * i + j, 1);
      col.add(3 * j + i, 1);
    }
    m.add_row("r" + std::to_string(i), row, 1, 1);
    m.add_row("c" + std::to_string(i), col, 1, 1);
  }
  m.set_sense(Sense::kMinimize);
  m.set_objective_offset(10);
  return m;
}

// A market-split instance (Cornuéjols–Dawande): 4 equality rows over 40
// binaries with coefficients in [0, 99], the right-hand sides those of a
// planted solution `planted`. Feasible points are rare: CBC finds none
// within a fraction of a second, and proving anything takes far longer.
MilpModel market_split(std::vector<double>& planted) {
  std::mt19937_64 rng(7);
  const int m = 4, n = 40;
  MilpModel model;
  planted.assign(n, 0);
  for (int j = 0; j < n; ++j) {
    planted[j] = static_cast<double>(rng() % 2);
    model.add_variable("y" + std::to_string(j), VarType::kBinary, 0, 1,
                       static_cast<double>(rng() % 10 + 1));
  }
  for (int i = 0; i < m; ++i) {
    LinExpr e;
    double b = 0;
    for (int j = 0; j < n; ++j) {
      double a = static_cast<double>(rng() % 100);
      e.add(j, a);
      b += a * planted[j];
    }
    model.add_row("split" + std::to_string(i), e, b, b);
  }
  model.set_sense(Sense::kMaximize);
  return model;
}

// A correlated two-row knapsack over 18 binaries that CBC needs a few
// dozen nodes for (and whose node count varies from run to run in
// non-deterministic parallel mode).
MilpModel multi_knapsack() {
  std::mt19937_64 rng(3);
  const int n = 18, m = 2;
  std::vector<std::vector<double>> w(m, std::vector<double>(n));
  for (auto& row : w)
    for (double& x : row) x = static_cast<double>(rng() % 90 + 10);
  MilpModel model;
  for (int j = 0; j < n; ++j)
    model.add_variable(
        "z" + std::to_string(j), VarType::kBinary, 0, 1,
        (w[0][j] + w[1][j]) / 2 + static_cast<double>(rng() % 10));
  for (int i = 0; i < m; ++i) {
    LinExpr e;
    double total = 0;
    for (int j = 0; j < n; ++j) {
      e.add(j, w[i][j]);
      total += w[i][j];
    }
    model.add_row("c" + std::to_string(i), e, -kInf, std::floor(total / 2));
  }
  model.set_sense(Sense::kMaximize);
  return model;
}

// Rows lo <= Σ terms <= hi, named r0, r1, ...
struct RowData {
  double lo, hi;
  std::vector<std::pair<int, double>> terms;
};
void add_rows(MilpModel& m, const std::vector<RowData>& rows) {
  for (const RowData& row : rows) {
    LinExpr e;
    e.terms = row.terms;
    m.add_row("r" + std::to_string(m.num_rows()), e, row.lo, row.hi);
  }
}

// A model saved as JSON (tests/data/milp): columns [name, C|I|B, lb, ub,
// cost] and rows [name, lo, hi, [[column, coefficient], ...]], null for an
// infinite bound.
MilpModel model_from_file(const std::string& name) {
  std::ifstream in(std::string(CATLAS_SOURCE_DIR) + "/tests/data/milp/" + name);
  REQUIRE(in);
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto bound = [](const nlohmann::json& v, double inf) {
    return v.is_null() ? inf : v.get<double>();
  };
  MilpModel m;
  m.set_sense(j.at("sense") == "max" ? Sense::kMaximize : Sense::kMinimize);
  m.set_objective_offset(j.at("offset").get<double>());
  for (const auto& c : j.at("columns")) {
    const std::string type = c.at(1);
    m.add_variable(c.at(0),
                   type == "C"   ? VarType::kContinuous
                   : type == "B" ? VarType::kBinary
                                 : VarType::kInteger,
                   bound(c.at(2), -kInf), bound(c.at(3), kInf),
                   c.at(4).get<double>());
  }
  for (const auto& r : j.at("rows")) {
    LinExpr e;
    for (const auto& t : r.at(3)) e.add(t.at(0), t.at(1).get<double>());
    m.add_row(r.at(0), e, bound(r.at(1), -kInf), bound(r.at(2), kInf));
  }
  return m;
}

}  // namespace

TEST_CASE("status names", "[solver]") {
  CHECK(std::string(to_string(SolveStatus::kOptimal)) == "optimal");
  CHECK(std::string(to_string(SolveStatus::kFeasible)) == "feasible");
  CHECK(std::string(to_string(SolveStatus::kInfeasible)) == "infeasible");
  CHECK(std::string(to_string(SolveStatus::kUnbounded)) == "unbounded");
  CHECK(std::string(to_string(SolveStatus::kNoSolutionAtLimit)) ==
        "no_solution");
  CHECK(std::string(to_string(SolveStatus::kSolverFailed)) == "solver_failed");
  CHECK(SolveStatus::kError == SolveStatus::kSolverFailed);
  CHECK(make_cbc_solver()->name() == "cbc");
}

TEST_CASE("knapsack: integer optimum and LP relaxation", "[solver][backends]") {
  const std::string id = GENERATE(from_range(available_solvers()));
  INFO("backend " << id);
  auto solver = make_backend(id);
  SolveResult r = solver->solve(knapsack(VarType::kBinary), quick());
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == Approx(21));
  CHECK(r.best_bound == Approx(21).margin(1e-6));
  CHECK(r.values == std::vector<double>{0, 1, 0, 1});  // snapped exactly
  CHECK(r.gap == Approx(0).margin(1e-9));
  CHECK(r.seconds > 0);

  SolveResult lp = solver->solve(knapsack(VarType::kContinuous), quick());
  REQUIRE(lp.status == SolveStatus::kOptimal);
  CHECK(lp.objective == Approx(22));
  // Items 0 and 3 tie (value/weight 2): the last unit of weight is split
  // between them in some way.
  CHECK(lp.values[1] == Approx(1));
  CHECK(lp.values[2] == Approx(1));
  CHECK(5 * lp.values[0] + 4 * lp.values[3] == Approx(1));
}

TEST_CASE("objective offset is added to objective and bound",
          "[solver][backends]") {
  const std::string id = GENERATE(from_range(available_solvers()));
  INFO("backend " << id);
  MilpModel m = knapsack(VarType::kBinary);
  m.set_objective_offset(-4.5);
  SolveResult r = make_backend(id)->solve(m, quick());
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == Approx(16.5));
  CHECK(r.best_bound == Approx(16.5));
}

TEST_CASE("assignment: minimise cost", "[solver][backends]") {
  const std::string id = GENERATE(from_range(available_solvers()));
  INFO("backend " << id);
  MilpModel m = assignment();
  SolveResult r = make_backend(id)->solve(m, quick());
  REQUIRE(r.status == SolveStatus::kOptimal);
  // 0->1, 1->0, 2->2 costs 1 + 2 + 2 = 5; every other permutation >= 6.
  CHECK(r.objective == Approx(15));
  CHECK(r.values == std::vector<double>{0, 1, 0, 1, 0, 0, 0, 0, 1});
  CHECK(m.max_violation(r.values) < 1e-9);
}

TEST_CASE("infeasible models", "[solver][backends]") {
  const std::string id = GENERATE(from_range(available_solvers()));
  INFO("backend " << id);
  auto solver = make_backend(id);
  MilpModel lp;  // x + y >= 3 with x, y <= 1
  int x = lp.add_variable("x", VarType::kContinuous, 0, 1, 1);
  int y = lp.add_variable("y", VarType::kContinuous, 0, 1, 1);
  lp.add_row("r", LinExpr().add(x, 1).add(y, 1), 3, kInf);
  CHECK(solver->solve(lp, quick()).status == SolveStatus::kInfeasible);

  MilpModel ip;  // 2z = 1 has a fractional solution only
  int z = ip.add_variable("z", VarType::kInteger, 0, 10, 1);
  ip.add_row("r", LinExpr().add(z, 2), 1, 1);
  SolveResult r = solver->solve(ip, quick());
  CHECK(r.status == SolveStatus::kInfeasible);
  CHECK(r.values.empty());

  MilpModel empty_row;  // 0 >= 1
  empty_row.add_variable("x", VarType::kContinuous, 0, 1, 1);
  empty_row.add_row("r", LinExpr(), 1, kInf);
  CHECK(solver->solve(empty_row, quick()).status == SolveStatus::kInfeasible);

  MilpModel no_integer;  // integer column in [0.2, 0.8], in no row
  no_integer.add_variable("w", VarType::kInteger, 0.2, 0.8, 1);
  CHECK(solver->solve(no_integer, quick()).status == SolveStatus::kInfeasible);
}

TEST_CASE("unbounded models", "[solver][backends]") {
  const std::string id = GENERATE(from_range(available_solvers()));
  INFO("backend " << id);
  auto solver = make_backend(id);
  for (VarType type : {VarType::kContinuous, VarType::kInteger}) {
    MilpModel m;  // max x + y with x - y <= 1: the ray (1, 1)
    int x = m.add_variable("x", type, 0, kInf, 1);
    int y = m.add_variable("y", type, 0, kInf, 1);
    m.add_row("r", LinExpr().add(x, 1).add(y, -1), -kInf, 1);
    SolveResult r = solver->solve(m, quick());
    CHECK(r.status == SolveStatus::kUnbounded);
    CHECK(r.objective == kInf);
  }
  // A column in no row with an unbounded improving direction.
  MilpModel lone = knapsack(VarType::kBinary);
  lone.add_variable("free", VarType::kContinuous, -kInf, kInf, -1);
  CHECK(solver->solve(lone, quick()).status == SolveStatus::kUnbounded);
  // ... makes the model unbounded only if the rest is feasible.
  lone.add_row("impossible", LinExpr().add(0, 1), 2, 3);
  CHECK(solver->solve(lone, quick()).status == SolveStatus::kInfeasible);
}

TEST_CASE("models without rows or columns are solved directly",
          "[solver][backends]") {
  const std::string id = GENERATE(from_range(available_solvers()));
  INFO("backend " << id);
  auto solver = make_backend(id);
  MilpModel none;
  none.set_objective_offset(3);
  SolveResult r = solver->solve(none, quick());
  CHECK(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == 3);
  CHECK(r.values.empty());

  for (Sense sense : {Sense::kMaximize, Sense::kMinimize}) {
    MilpModel m;  // columns only
    m.add_variable("x", VarType::kInteger, -1.5, 4.5, 2);
    m.add_variable("y", VarType::kContinuous, -1, 3, -1);
    m.add_variable("z", VarType::kContinuous, 2, 5, 0);
    m.add_variable("w", VarType::kContinuous, -kInf, kInf, 0);
    m.add_row("free row", LinExpr().add(0, 1), -kInf, kInf);
    m.set_sense(sense);
    m.set_objective_offset(1);
    r = solver->solve(m, quick());
    REQUIRE(r.status == SolveStatus::kOptimal);
    if (sense == Sense::kMaximize) {
      CHECK(r.values == std::vector<double>{4, -1, 2, 0});
      CHECK(r.objective == 10);  // 8 + 1 + 1
    } else {
      CHECK(r.values == std::vector<double>{-1, 3, 2, 0});
      CHECK(r.objective == -4);  // -2 - 3 + 1
    }
    CHECK(r.best_bound == r.objective);
  }
}

TEST_CASE("a model whose columns are all fixed is solved",
          "[solver][backends]") {
  const std::string id = GENERATE(from_range(available_solvers()));
  INFO("backend " << id);
  // Every column fixed by its bounds: the backend substitutes them all out
  // and must still return the whole assignment (it returned none, and the
  // check of the solution aborted; found by a fixed-flow candidate of an
  // F G formula).
  auto solver = make_backend(id);
  MilpModel m;
  m.set_sense(Sense::kMaximize);
  const int x = m.add_variable("x", VarType::kInteger, 2, 2, 1);
  const int y = m.add_variable("y", VarType::kContinuous, 0.5, 0.5, 3);
  m.add_row("sum", LinExpr().add(x, 1).add(y, 1), -kInf, 4);
  m.add_row("diff", LinExpr().add(x, 1).add(y, -1), 1, kInf);
  SolveResult r;
  REQUIRE_NOTHROW(r = solver->solve(m, quick()));
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.values == std::vector<double>{2, 0.5});
  CHECK(r.objective == Approx(3.5));
  // Fixed at values that break a row: infeasible, not a crash.
  MilpModel bad = m;
  bad.set_bounds(y, 3, 3);
  REQUIRE_NOTHROW(r = solver->solve(bad, quick()));
  CHECK(r.status == SolveStatus::kInfeasible);
}

TEST_CASE("time limit without an incumbent", "[solver][backends]") {
  const std::string id = GENERATE(from_range(available_solvers()));
  INFO("backend " << id);
  std::vector<double> planted;
  MilpModel m = market_split(planted);
  SolverOptions o;
  o.time_limit_s = 0.05;
  SolveResult r = make_backend(id)->solve(m, o);
  CHECK(r.status == SolveStatus::kNoSolutionAtLimit);
  CHECK(r.values.empty());
  CHECK(r.seconds < 1.5);
}

TEST_CASE("MIP start is used and gives an incumbent at the time limit",
          "[solver]") {
  std::vector<double> planted;
  MilpModel m = market_split(planted);
  REQUIRE(m.max_violation(planted) == 0);
  SolverOptions o;
  o.time_limit_s = 0.05;
  o.mip_start = planted;
  SolveResult r = make_cbc_solver()->solve(m, o);
  REQUIRE(r.status == SolveStatus::kFeasible);
  CHECK(r.objective >= m.objective_value(planted) - 1e-9);
  CHECK(m.max_violation(r.values) < 1e-9);
  CHECK(r.best_bound >= r.objective);
  CHECK(r.gap > 0);
  CHECK(r.seconds < 1.5);
}

TEST_CASE("MIP start on an easy model still ends optimal", "[solver]") {
  SolverOptions o = quick();
  o.mip_start = {1, 0, 1, 0};  // 17, feasible but not optimal
  SolveResult r = make_cbc_solver()->solve(knapsack(VarType::kBinary), o);
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == Approx(21));
}

// With an incumbent whose value the LP bound cannot beat, CBC ends with
// status 0 / secondary 1 ("LP relaxation infeasible") and a solution: that
// is optimal, not infeasible.
TEST_CASE("an optimal MIP start ends optimal, not infeasible", "[solver]") {
  MilpModel m = assignment();
  SolverOptions o = quick();
  o.mip_start = {0, 1, 0, 1, 0, 0, 0, 0, 1};  // the optimum
  SolveResult r = make_cbc_solver()->solve(m, o);
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == Approx(15));
}

// A planner model: one robot at b (times 0..2) should reach c by time 1 and
// stay. CBC improves the start (stay at b, value 1/2) to 5/6 before its root
// LP, which the new cutoff then makes infeasible (status 0 / secondary 1).
TEST_CASE("a MIP start CBC improves on is not reported infeasible",
          "[solver]") {
  MilpModel m;
  auto x = [&m](const char* name) {
    return m.add_variable(name, VarType::kInteger, 0, 1);
  };
  int aa1 = x("x[a>a,1]"), bb0 = x("x[b>b,0]"), bb1 = x("x[b>b,1]");
  int cc1 = x("x[c>c,1]"), ab1 = x("x[a>b,1]"), ba0 = x("x[b>a,0]");
  int ba1 = x("x[b>a,1]"), bc0 = x("x[b>c,0]"), bc1 = x("x[b>c,1]");
  int cb1 = x("x[c>b,1]");
  int z1 = m.add_variable("zeta1", VarType::kContinuous, 0, 1);
  int z2 = m.add_variable("zeta2", VarType::kContinuous, 0, 1);
  int g = m.add_variable("G", VarType::kContinuous, 0, 1);
  int a = m.add_variable("and", VarType::kContinuous, 0, 1, 1);
  m.add_row("z1", LinExpr().add(cc1, 1).add(cb1, 1).add(z1, -1), 0, kInf);
  m.add_row("z2", LinExpr().add(cc1, 1).add(bc1, 1).add(z2, -1), 0, kInf);
  m.add_row("G", LinExpr().add(z1, -1.0 / 3).add(z2, -1.0 / 3).add(g, 1), -kInf,
            0);
  m.add_row("and", LinExpr().add(g, -0.5).add(a, 1), -kInf, 0.5);
  m.add_row("a1", LinExpr().add(aa1, 1).add(ab1, 1).add(ba0, -1), 0, 0);
  m.add_row("b0", LinExpr().add(bb0, 1).add(ba0, 1).add(bc0, 1), 1, 1);
  m.add_row("b1", LinExpr().add(bb0, -1).add(bb1, 1).add(ba1, 1).add(bc1, 1), 0,
            0);
  m.add_row("c1", LinExpr().add(cc1, 1).add(cb1, 1).add(bc0, -1), 0, 0);
  m.set_sense(Sense::kMaximize);
  SolverOptions o = quick();
  o.mip_start.assign(m.num_variables(), 0);
  o.mip_start[bb0] = o.mip_start[bb1] = 1;
  o.mip_start[a] = 0.5;
  REQUIRE(m.max_violation(o.mip_start) == 0);
  SolveResult r = make_cbc_solver()->solve(m, o);
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == Approx(5.0 / 6));
  CHECK(r.values[bc0] == 1);
  CHECK(r.values[cc1] == 1);
}

// A planner model (an until over three states a, b, c: 14 robot moves, 11
// continuous values, 2 binaries choosing the until's instant). Its objective
// U sits in one row U <= u0 + u1 with +-1 entries only, which CBC 2.10 takes
// for an integer-valued objective (increment 1): given the start of value 0
// it pruned everything and called 0 optimal, where 5/6 is reachable.
TEST_CASE("a fractional objective CBC mistakes for integral", "[solver]") {
  MilpModel m;
  for (int j = 0; j < 14; ++j)  // robot moves
    m.add_variable("x" + std::to_string(j), VarType::kInteger, 0, 1);
  for (int j = 14; j < 25; ++j) {
    bool beta = j == 21 || j == 23;
    m.add_variable("v" + std::to_string(j),
                   beta ? VarType::kInteger : VarType::kContinuous, 0, 1,
                   j == 20 ? 1 : 0);
  }
  const double kSixth = 1.0 / 6;
  add_rows(m, {{0, kInf, {{5, 1}, {13, 1}, {14, -1}}},
               {0, kInf, {{3, 1}, {9, 1}, {11, 1}, {15, -1}}},
               {-kInf, 0, {{14, -0.5}, {15, -0.25}, {16, 1}}},
               {0, kInf, {{5, 1}, {12, 1}, {17, -1}}},
               {0, kInf, {{4, 1}, {10, 1}, {12, 1}, {18, -1}}},
               {-kInf, 0, {{15, -kSixth}, {17, -0.5}, {18, -kSixth}, {19, 1}}},
               {-kInf, 0, {{16, -1}, {22, 1}}},
               {-kInf, 0, {{21, -1}, {22, 1}}},
               {-kInf, 0, {{19, -1}, {24, 1}}},
               {-kInf, 0, {{23, -1}, {24, 1}}},
               {-kInf, 0, {{20, 1}, {22, -1}, {24, -1}}},  // U <= u0 + u1
               {-kInf, 1, {{21, 1}, {23, 1}}},
               {1, 1, {{0, 1}, {6, 1}}},  // robot flow from here on
               {0, 0, {{0, -1}, {1, 1}, {7, 1}}},
               {0, 0, {{1, -1}, {2, 1}, {8, 1}, {9, -1}}},
               {0, 0, {{3, 1}, {6, -1}, {9, 1}, {11, 1}}},
               {0, 0, {{3, -1}, {4, 1}, {7, -1}, {10, 1}, {12, 1}}},
               {0, 0, {{5, 1}, {11, -1}, {13, 1}}}});
  m.set_sense(Sense::kMaximize);
  SolverOptions o = quick();
  o.mip_start.assign(25, 0);
  o.mip_start[0] = o.mip_start[1] = o.mip_start[2] = o.mip_start[21] = 1;
  REQUIRE(m.max_violation(o.mip_start) == 0);
  for (bool with_start : {false, true}) {
    INFO("with_start = " << with_start);
    SolverOptions run = o;
    if (!with_start) run.mip_start.clear();
    SolveResult r = make_cbc_solver()->solve(m, run);
    REQUIRE(r.status == SolveStatus::kOptimal);
    CHECK(r.objective == Approx(5.0 / 6));
    CHECK(m.max_violation(r.values) < 1e-9);
  }
}

// A planner model (a robot carries fuel and water from a to c; 45 columns).
// Handing CBC a MIP start by column name, with no row names, made Clp's
// presolve dereference a null pointer in CglPreProcess::postProcess.
TEST_CASE("a MIP start on a model CBC post-processes does not crash",
          "[solver]") {
  MilpModel m;
  for (int j = 0; j < 45; ++j) {
    bool integer = j < 14 || j == 32 || j == 33 || j == 36 || j == 37 ||
                   j == 41 || j == 43;
    double ub = j >= 14 && j < 32 ? 2 : 1;
    m.add_variable("c" + std::to_string(j),
                   integer ? VarType::kInteger : VarType::kContinuous, 0, ub,
                   j == 40 ? 1 : 0);
  }
  const double kThird = 1.0 / 3;
  add_rows(m, {
                  {0, kInf, {{20, 1}, {32, -2}}},
                  {0, kInf, {{22, 1}, {33, -1}}},
                  {-kInf, kThird, {{32, -kThird}, {33, -kThird}, {34, 1}}},
                  {-kInf, 0, {{34, -1}, {35, 1}}},
                  {0, kInf, {{21, 1}, {36, -2}}},
                  {0, kInf, {{23, 1}, {37, -1}}},
                  {-kInf, kThird, {{36, -kThird}, {37, -kThird}, {38, 1}}},
                  {-kInf, 0, {{38, -1}, {39, 1}}},
                  {-kInf, 0, {{35, -1}, {42, 1}}},
                  {-kInf, 0, {{41, -1}, {42, 1}}},
                  {-kInf, 0, {{39, -1}, {44, 1}}},
                  {-kInf, 0, {{43, -1}, {44, 1}}},
                  {-kInf, 0, {{40, 1}, {42, -1}, {44, -1}}},
                  {-kInf, 1, {{41, 1}, {43, 1}}},
                  {1, 1, {{0, 1}, {6, 1}}},
                  {0, 0, {{0, -1}, {1, 1}, {7, 1}}},
                  {0, 0, {{1, -1}, {2, 1}, {8, 1}, {9, -1}}},
                  {0, 0, {{3, 1}, {6, -1}, {9, 1}, {11, 1}}},
                  {0, 0, {{3, -1}, {4, 1}, {7, -1}, {10, 1}, {12, 1}}},
                  {0, 0, {{5, 1}, {11, -1}, {13, 1}}},
                  {2, 2, {{14, 1}, {24, 1}}},
                  {-2, kInf, {{24, -1}}},
                  {0, kInf, {{14, 1}, {26, -1}}},
                  {0, 0, {{16, 1}, {24, -1}}},
                  {0, 0, {{16, -1}, {17, 1}, {26, -1}, {28, 1}}},
                  {0, kInf, {{16, 1}, {28, -1}}},
                  {0, kInf, {{17, 1}, {30, -1}}},
                  {0, 0, {{20, 1}, {28, -1}}},
                  {0, 0, {{20, -1}, {21, 1}, {30, -1}, {35, 2}}},
                  {0, kInf, {{20, 1}, {35, -2}}},
                  {0, kInf, {{21, 1}, {39, -2}}},
                  {2, 2, {{15, 1}, {25, 1}}},
                  {-2, kInf, {{25, -1}}},
                  {0, kInf, {{15, 1}, {27, -1}}},
                  {0, 0, {{18, 1}, {25, -1}}},
                  {0, 0, {{18, -1}, {19, 1}, {27, -1}, {29, 1}}},
                  {0, kInf, {{18, 1}, {29, -1}}},
                  {0, kInf, {{19, 1}, {31, -1}}},
                  {0, 0, {{22, 1}, {29, -1}}},
                  {0, 0, {{22, -1}, {23, 1}, {31, -1}, {35, 1}}},
                  {0, kInf, {{22, 1}, {35, -1}}},
                  {0, kInf, {{23, 1}, {39, -1}}},
                  {-kInf, 0, {{6, -2}, {24, 1}, {25, 1}}},
                  {-kInf, 0, {{7, -2}, {26, 1}, {27, 1}}},
                  {-kInf, 0, {{11, -2}, {28, 1}, {29, 1}}},
                  {-kInf, 0, {{12, -2}, {30, 1}, {31, 1}}},
              });
  m.set_sense(Sense::kMaximize);
  SolverOptions o = quick();
  o.mip_start = {0,
                 0,
                 0,
                 0,
                 0,
                 1,
                 1,
                 0,
                 0,
                 0,
                 0,
                 1,
                 0,
                 0,
                 1,
                 1,
                 1,
                 0,
                 1,
                 0,
                 1,
                 1,
                 1,
                 1,
                 1,
                 1,
                 0,
                 0,
                 1,
                 1,
                 0,
                 0,
                 0,
                 1,
                 0.66666666666666663,
                 0,
                 0,
                 1,
                 0.66666666666666663,
                 0.49999999999999989,
                 0.49999999999999989,
                 0,
                 0,
                 1,
                 0.49999999999999989};
  REQUIRE(m.max_violation(o.mip_start) < 1e-9);
  SolveResult r = make_cbc_solver()->solve(m, o);
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == Approx(0.5));
  CHECK(m.max_violation(r.values) < 1e-9);
}

TEST_CASE("stopping on the gap counts as optimal", "[solver]") {
  SolverOptions o = quick();
  o.mip_gap = 0.5;
  MilpModel m = multi_knapsack();
  SolveResult r = make_cbc_solver()->solve(m, o);
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.gap <= 0.5);
  CHECK(m.max_violation(r.values) < 1e-9);
}

TEST_CASE("deterministic parallel solves repeat exactly", "[solver]") {
  SolverOptions o = quick();
  o.threads = 2;
  o.deterministic = true;
  MilpModel m = multi_knapsack();
  auto solver = make_cbc_solver();
  SolveResult a = solver->solve(m, o);
  SolveResult b = solver->solve(m, o);
  REQUIRE(a.status == SolveStatus::kOptimal);
  REQUIRE(b.status == SolveStatus::kOptimal);
  CHECK(a.nodes > 10);
  CHECK(a.values == b.values);
  CHECK(a.nodes == b.nodes);
  CHECK(a.objective == b.objective);
}

TEST_CASE("a node limit stops CBC the same way on every run", "[solver]") {
  // The model needs more than 10 nodes (above); stopped after 2, the stop is
  // the node limit's (not the time's), and it repeats exactly: in the
  // caller's process and in an isolated child, on 1 thread and on 2 in the
  // deterministic mode.
  MilpModel m = multi_knapsack();
  for (int threads : {1, 2}) {
    for (bool isolate : {false, true}) {
      INFO("threads " << threads << ", isolated " << isolate);
      SolverOptions o = quick();
      o.time_limit_s = 600;  // a safety net the solve never reaches
      o.threads = threads;
      o.node_limit = 2;
      o.isolate = isolate;
      auto solver = make_solver(o);
      const SolveResult a = solver->solve(m, o);
      const SolveResult b = solver->solve(m, o);
      REQUIRE((a.status == SolveStatus::kFeasible ||
               a.status == SolveStatus::kNoSolutionAtLimit));
      CHECK_FALSE(a.time_cut);
      CHECK(a.nodes <= 10);
      CHECK(a.status == b.status);
      CHECK(a.values == b.values);
      CHECK(a.nodes == b.nodes);
      CHECK(a.best_bound == b.best_bound);
    }
  }
  // Without the limit the same model is solved to the end.
  const SolveResult full = make_cbc_solver()->solve(m, quick());
  CHECK(full.status == SolveStatus::kOptimal);
  CHECK_FALSE(full.time_cut);
}

TEST_CASE("solves from several threads are serialised", "[solver]") {
  std::vector<SolveResult> results(4);
  std::vector<std::thread> threads;
  for (auto& r : results)
    threads.emplace_back([&r] {
      r = make_cbc_solver()->solve(knapsack(VarType::kBinary), quick());
    });
  for (auto& t : threads) t.join();
  for (const auto& r : results) {
    CHECK(r.status == SolveStatus::kOptimal);
    CHECK(r.objective == Approx(21));
  }
}

TEST_CASE("solver presolve off solves the same models", "[solver]") {
  auto solver = make_cbc_solver();
  SolverOptions o = quick();
  o.presolve = Presolve::kOff;
  SolveResult k = solver->solve(knapsack(VarType::kBinary), o);
  REQUIRE(k.status == SolveStatus::kOptimal);
  CHECK(k.objective == Approx(21));
  SolveResult a = solver->solve(assignment(), o);
  REQUIRE(a.status == SolveStatus::kOptimal);
  CHECK(a.objective == Approx(15));
}

TEST_CASE("solver a model of two rows without presolve", "[solver]") {
  // CBC 2.10 asserts in OsiClpSolverInterface::crunch on models of fewer
  // than 3 rows with preprocessing off; the backend pads them. A claim z of
  // credit at most 1/2 consuming 2·z whole units, 2 units in stock.
  MilpModel m;
  const int z = m.add_variable("z", VarType::kContinuous, 0, 0.5, 1);
  const int u = m.add_variable("u", VarType::kInteger, 0, 2, 0);
  LinExpr rest, units;
  rest.add(z, -2);
  units.add(z, 2).add(u, -1);
  m.add_row("rest", rest, -2, kInf);
  m.add_row("units", units, 0, 0);
  m.set_sense(Sense::kMaximize);
  SolverOptions o = quick();
  o.presolve = Presolve::kOff;
  SolveResult r = make_cbc_solver()->solve(m, o);
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == Approx(0.5));
  CHECK(r.values[u] == Approx(1));
}

TEST_CASE("solver a model CBC preprocesses to two rows", "[solver]") {
  // A repair round's fixed-flow model of examples/tiny-carry.json: CBC's
  // preprocessing leaves 2 rows, and its search on them aborted the process
  // in OsiClpSolverInterface::crunch (catlas run tiny-carry.json --seed 0).
  // In the caller's process, as a crash would kill the test.
  const MilpModel m = model_from_file("crunch-after-preprocessing.json");
  const SolveResult r = make_cbc_solver()->solve(m, quick());
  REQUIRE(r.status == SolveStatus::kOptimal);
  CHECK(r.objective == Approx(0.5));
  CHECK(m.max_violation(r.values) < 1e-9);
}

namespace {
// A backend that keeps the model it is handed and solves it with CBC.
class KeepingBackend : public SolverBackend {
 public:
  std::string name() const override { return "keeping"; }
  MilpModel seen;

 protected:
  SolveResult do_solve(const MilpModel& model, const SolverOptions& options,
                       Clock::time_point) override {
    seen = model;
    return make_cbc_solver()->solve(model, options);
  }
};
}  // namespace

TEST_CASE("branching priorities reach the backend past fixed columns",
          "[solver]") {
  // Column 0 fixed (substituted out before the backend), 2 and 3 with
  // priorities: the backend's model keeps them on the columns left.
  MilpModel m = knapsack(VarType::kBinary);
  m.set_bounds(0, 1, 1);
  m.set_priority(2, 3);
  m.set_priority(3, 1);
  KeepingBackend backend;
  const SolveResult r = backend.solve(m, quick());
  REQUIRE(r.status == SolveStatus::kOptimal);
  REQUIRE(backend.seen.num_variables() == 3);
  for (const Variable& v : backend.seen.variables()) {
    INFO(v.name);
    CHECK(v.priority == (v.name == "x2" ? 3 : v.name == "x3" ? 1 : 0));
  }
}

TEST_CASE("isolated solves give the caller's results", "[solver]") {
  SolverOptions o = quick();
  auto isolated = make_isolated_solver(make_cbc_solver());
  CHECK(isolated->name() == "cbc");
  // (the third with branching priorities, which the child gets too)
  MilpModel prioritised = knapsack(VarType::kBinary);
  prioritised.set_priority(2, 1);
  prioritised.set_priority(0, 5);
  REQUIRE(prioritised.has_priorities());
  CHECK_FALSE(assignment().has_priorities());
  for (const MilpModel& m :
       {knapsack(VarType::kBinary), assignment(), prioritised}) {
    const SolveResult a = make_cbc_solver()->solve(m, o);
    const SolveResult b = isolated->solve(m, o);
    CHECK(b.status == a.status);
    CHECK(b.values == a.values);
    CHECK(b.objective == a.objective);
    CHECK(b.best_bound == a.best_bound);
    CHECK(b.nodes == a.nodes);
  }
  // Statuses without a solution and messages come back too.
  MilpModel infeasible = knapsack(VarType::kBinary);
  LinExpr all;
  for (int j = 0; j < 4; ++j) all.add(j, 1);
  infeasible.add_row("too_many", all, 5, kInf);
  CHECK(isolated->solve(infeasible, o).status == SolveStatus::kInfeasible);
  std::vector<double> planted;
  SolverOptions short_limit = o;
  short_limit.time_limit_s = 0.2;
  const SolveResult cut = isolated->solve(market_split(planted), short_limit);
  CHECK(cut.status == SolveStatus::kNoSolutionAtLimit);
}

TEST_CASE("a fault inside an isolated solver fails the solve, not the caller",
          "[solver]") {
  SolverOptions o = quick();
  for (const char* kind : {"abort", "segv", "throw", "exit"}) {
    ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", kind);
    auto solver = make_solver(o);
    const SolveResult r = solver->solve(knapsack(VarType::kBinary), o);
    INFO(kind << ": " << r.message);
    CHECK(r.status == SolveStatus::kSolverFailed);
    CHECK(r.values.empty());
    CHECK(r.message.find(std::string(kind) == "throw" ? "threw" : "solver") !=
          std::string::npos);
  }
  {
    ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", "abort");
    const SolveResult r = make_solver(o)->solve(knapsack(VarType::kBinary), o);
    // The signal and the solver's last words are the reason.
    CHECK(r.message.find("signal 6") != std::string::npos);
    CHECK(r.message.find("injected solver fault at solve") !=
          std::string::npos);
  }
  {  // Only the second solve (counted across the isolated children).
    ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", "segv@2");
    auto solver = make_solver(o);
    CHECK(solver->solve(knapsack(VarType::kBinary), o).status ==
          SolveStatus::kOptimal);
    CHECK(solver->solve(knapsack(VarType::kBinary), o).status ==
          SolveStatus::kSolverFailed);
    CHECK(solver->solve(knapsack(VarType::kBinary), o).status ==
          SolveStatus::kOptimal);
  }
  {  // In the caller's process an exception is still contained.
    ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", "throw");
    SolverOptions here = o;
    here.isolate = false;
    const SolveResult r =
        make_solver(here)->solve(knapsack(VarType::kBinary), here);
    CHECK(r.status == SolveStatus::kSolverFailed);
  }
  {  // A bad hook is an input error naming the variable.
    ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", "explode@x");
    CHECK_THROWS_WITH(make_solver(o),
                      Catch::Contains("CATLAS_TEST_SOLVER_FAULT") &&
                          Catch::Contains("solver.fault_hook"));
  }
}

TEST_CASE("an isolated solve that hangs is stopped past its limit",
          "[solver]") {
  ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", "hang");
  SolverOptions o = quick();
  o.time_limit_s = 0.5;
  const auto begin = std::chrono::steady_clock::now();
  const SolveResult r = make_solver(o)->solve(knapsack(VarType::kBinary), o);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin)
          .count();
  CHECK(r.status == SolveStatus::kNoSolutionAtLimit);
  CHECK(r.message.find("time limit") != std::string::npos);
  // Killed at the limit + 2 s; allow for a loaded machine's scheduling.
  CHECK(wall >= 2.5);
  CHECK(wall < 30);
}

TEST_CASE("an isolated solve stops on request", "[solver]") {
  ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", "hang");
  SolverOptions o = quick();
  const auto begin = std::chrono::steady_clock::now();
  o.stop_requested = [begin] {
    return std::chrono::steady_clock::now() - begin > std::chrono::seconds(1);
  };
  const SolveResult r = make_solver(o)->solve(knapsack(VarType::kBinary), o);
  CHECK(r.status == SolveStatus::kNoSolutionAtLimit);
  CHECK(r.time_cut);  // a stop by the clock, not by the node limit
  CHECK(r.message.find("stopped on request") != std::string::npos);
}

// CBC checks its time limit between nodes, not inside Clp's simplex nor in
// its root cut loop: on this grid (the scalability study's 12 x 12 cell with
// 10 robots per class, planned by CBC alone) the root LP takes about 9 s and
// the root cuts 240 s more, whatever the limit. The solve must return within
// the limit + max(2 s, 5 %), without claiming a proof.
TEST_CASE("the time limit holds inside CBC's root LP", "[time-limit]") {
  const Scenario sc =
      parse_scenario(scalability_scenario(12, 10, 0).dump(), "grid.json");
  PlannerOptions o;
  o.encoder.alpha = 0;
  o.heuristic_start = false;
  o.solver.threads = 1;
  for (double limit : {1.0, 3.0}) {
    o.solver.time_limit_s = limit;
    const auto begin = std::chrono::steady_clock::now();
    const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), o);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin)
            .count();
    INFO("limit " << limit << " s: solve " << r.solve.seconds << " s, round "
                  << wall << " s, status " << to_string(r.solve.status));
    CHECK(r.solve.seconds <= limit + std::max(2.0, 0.05 * limit));
    CHECK(r.solve.status != SolveStatus::kOptimal);
    CHECK(r.solve.status != SolveStatus::kInfeasible);
  }
}

TEST_CASE("LP bounds under bound changes, one after the other",
          "[solver][relaxation]") {
  // The knapsack's LP is 22; without item 2 it is 21 (items 1 and a third
  // of 0 and 3's weight); with item 3 taken 21.5; items 0 and 1 together do
  // not fit. The model's own bounds come back after each set.
  const std::vector<BoundChanges> changes = {
      {},
      {{2, 0, 0}},
      {{0, 1, 1}, {1, 1, 1}},
      {{3, 1, 1}},
      {{2, 0, 0}, {2, 0, 1}},  // a column changed twice: the last bounds
      {},
  };
  const std::vector<double> expected = {22, 21, -kInf, 21.5, 22, 22};
  auto check = [&](MilpSolver& solver) {
    const auto lp =
        solver.relaxation_bounds(knapsack(VarType::kBinary), changes, quick());
    REQUIRE(lp);
    REQUIRE(lp->size() == expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
      INFO("change set " << i);
      if (std::isinf(expected[i]))
        CHECK((*lp)[i] == expected[i]);
      else
        CHECK((*lp)[i] == Approx(expected[i]).margin(1e-7));
    }
  };
  SECTION("CBC's library") { check(*make_cbc_solver()); }
  SECTION("in a child process") {
    SolverOptions o = quick();
    o.isolate = true;
    check(*make_solver(o));
  }
  SECTION("in the caller's process, as make_solver makes it") {
    SolverOptions o = quick();
    o.isolate = false;
    check(*make_solver(o));
  }
  SECTION("minimising, with an offset") {
    // The assignment (offset 10): 15 at best; with 0 -> 0 taken 16.
    const auto lp = make_cbc_solver()->relaxation_bounds(
        assignment(), {{}, {{0, 1, 1}}}, quick());
    REQUIRE(lp);
    CHECK((*lp)[0] == Approx(15).margin(1e-7));
    CHECK((*lp)[1] == Approx(16).margin(1e-7));
  }
  SECTION("a backend without them says so") {
    CHECK_FALSE(make_cbc_program_solver()->relaxation_bounds(
        knapsack(VarType::kBinary), changes, quick()));
  }
}

namespace {

/// A solver whose LP bounds crash (abort) or overrun their time (hang).
class BrokenLpBounds : public MilpSolver {
 public:
  explicit BrokenLpBounds(bool hang) : hang_(hang) {}
  std::string name() const override { return "broken"; }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    return make_cbc_solver()->solve(model, options);
  }
  std::optional<std::vector<double>> relaxation_bounds(
      const MilpModel&, const std::vector<BoundChanges>& changes,
      const SolverOptions&) override {
    if (hang_) std::this_thread::sleep_for(std::chrono::seconds(30));
    if (!hang_) std::abort();
    return std::vector<double>(changes.size(), 0.0);
  }

 private:
  bool hang_;
};

}  // namespace

TEST_CASE(
    "LP bounds in a child: a crash or an overrun gives none, the caller "
    "goes on",
    "[solver][relaxation]") {
  for (const bool hang : {false, true}) {
    INFO((hang ? "overrun" : "crash"));
    auto solver = make_isolated_solver(std::make_unique<BrokenLpBounds>(hang));
    SolverOptions o = quick();
    o.time_limit_s = 0.2;  // the child is stopped max(2 s, 5 %) past it
    const auto t0 = std::chrono::steady_clock::now();
    CHECK_FALSE(solver->relaxation_bounds(knapsack(VarType::kBinary),
                                          {{}, {{2, 0, 0}}}, o));
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(25));
    // The same solver still solves.
    const SolveResult r = solver->solve(knapsack(VarType::kBinary), quick());
    CHECK(r.status == SolveStatus::kOptimal);
    CHECK(r.objective == Approx(21));
  }
}
