// A round split by the switch times of an until (src/planner/until_cases):
// which untils are split, the cases' formulas, and the split round against
// the whole one and the brute force.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "catlas/formula.hpp"
#include "catlas/milp.hpp"
#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "planner/brute_force.hpp"
#include "planner/encoder.hpp"
#include "planner/until_cases.hpp"
#include "temp_dir.hpp"

using namespace catlas;
using namespace catlas::detail;
using namespace catlas::testing;
using catlas_test::TempDir;

namespace {

const char* const kA = "T(0, mid, {(x,1)})";
const char* const kB = "T(0, right, {(x,1)})";

std::string until(int a, int b) {
  return std::string(kA) + " U[" + std::to_string(a) + "," + std::to_string(b) +
         "] " + kB;
}

// The plan of `sc` with the until cases on or off, with or without the
// cases' LP bounds, and with or without the whole formula's search before a
// second case (made only without the LP bounds).
PlanningResult round_of(const Scenario& sc, bool cases, bool whole = true,
                        bool lp = true) {
  PlannerOptions o = exact_planner(true, 10);
  o.until_cases = cases;
  o.until_whole_search = whole;
  o.until_lp_bounds = lp;
  return plan_round(sc, sc.truth, uniform_omega(sc), o);
}

}  // namespace

TEST_CASE("until cases: the untils evaluated at time 0 only are split",
          "[planner][until_cases]") {
  SECTION("a top-level until: one formula per switch time") {
    const auto cases = until_cases(parse_formula(until(2, 5)));
    REQUIRE(cases);
    CHECK(cases->interval == Interval{2, 5});
    REQUIRE(cases->formulas.size() == 4);
    for (int i = 0; i < 4; ++i)
      CHECK(equal(cases->formulas[i], parse_formula(until(2 + i, 2 + i))));
  }
  SECTION("under ∧ and ∨, the first in text order; the rest kept") {
    const std::string text = "F[0,2] " + std::string(kB) + " && (" +
                             until(1, 2) + " || " + until(0, 3) + ")";
    const auto cases = until_cases(parse_formula(text));
    REQUIRE(cases);
    CHECK(cases->interval == Interval{1, 2});
    REQUIRE(cases->formulas.size() == 2);
    CHECK(equal(cases->formulas[1],
                parse_formula("F[0,2] " + std::string(kB) + " && (" +
                              until(2, 2) + " || " + until(0, 3) + ")")));
  }
  SECTION("not below F, G or another until, nor of one switch time") {
    CHECK_FALSE(until_cases(parse_formula("F[0,3] (" + until(1, 2) + ")")));
    CHECK_FALSE(until_cases(parse_formula("G[0,3] (" + until(1, 2) + ")")));
    CHECK_FALSE(until_cases(
        parse_formula("(" + until(1, 2) + ") U[0,0] " + std::string(kB))));
    CHECK_FALSE(until_cases(parse_formula(until(3, 3))));
    CHECK_FALSE(until_cases(parse_formula("F[0,4] " + std::string(kA))));
  }
  SECTION("at most kMaxUntilCases switch times") {
    CHECK(until_cases(parse_formula(until(0, kMaxUntilCases - 1))));
    CHECK_FALSE(until_cases(parse_formula(until(0, kMaxUntilCases))));
  }
}

TEST_CASE(
    "until cases: the split round equals the whole one and the brute "
    "force",
    "[planner][until_cases]") {
  // Every state of the line has a self-loop, so the cases are planned on
  // their own formula's horizon and waited out to K; without the one at b
  // (the last two) they are planned on K.
  const char* const kNoWaitAtB = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
    {"from": "b", "to": "c", "weight": 1}, {"from": "c", "to": "b", "weight": 1}])";
  struct Case {
    std::string spec;
    std::string robots;
    std::string edges = kLineEdges;
  };
  const std::vector<Case> shapes = {
      {until(1, 3), R"([{"class": "A", "start": "a"}])"},
      {until(0, 4), R"([{"class": "A", "start": "a"}])"},
      {until(1, 3) + " && F[0,4] T(0, left, {(x,1)})",
       R"([{"class": "A", "start": "b", "count": 2}])"},
      {"(" + until(2, 4) + ") || G[0,2] T(0, left, {(x,1)})",
       R"([{"class": "A", "start": "c"}])"},
      {"T(1, left, {(x,1)}) U[1,4] T(0, right, {(x,2)})",
       R"([{"class": "A", "start": "a", "count": 2}])"},
      {until(1, 4) + " && G[4,5] T(0, left, {(x,1)})",
       R"([{"class": "A", "start": "a", "count": 2}])", kNoWaitAtB},
      {until(0, 3), R"([{"class": "A", "start": "a"}])", kNoWaitAtB},
  };
  for (const Case& c : shapes) {
    Setup s;
    s.spec = c.spec;
    s.robots = c.robots;
    s.edges = c.edges;
    const Scenario sc = s.build();
    INFO(c.spec << " with " << c.robots);
    REQUIRE(until_cases(sc.formula));
    const Best best = brute_force(sc, 0, Eigen::VectorXd(), {});
    const PlanningResult whole = round_of(sc, false);
    REQUIRE(whole.plan.status == "optimal");
    CHECK(whole.satisfaction == Approx(best.satisfaction).margin(1e-6));
    CHECK_FALSE(whole.plan.statistics.contains("until_cases"));
    // With the cases' LP bounds; without them, with the whole formula's
    // search (which may settle the round) and without it (the cases decide
    // unless the start does).
    for (const auto& [search, lp] :
         {std::pair{true, true}, std::pair{true, false},
          std::pair{false, false}}) {
      INFO((search ? "with" : "without")
           << " the whole formula's search, " << (lp ? "with" : "without")
           << " the LP bounds");
      const PlanningResult split = round_of(sc, true, search, lp);
      REQUIRE(split.plan.status == "optimal");
      CHECK(split.satisfaction == Approx(best.satisfaction).margin(1e-6));
      // A plan on the scenario's horizon, checked by the referee on its own
      // formula.
      CHECK(split.plan.horizon == sc.horizon);
      for (const RobotPlan& rp : split.plan.robots)
        CHECK(static_cast<int>(rp.timeline.size()) == sc.horizon + 1);
      const MonitorReport check = monitor_plan(sc, split.plan, sc.truth);
      CHECK(check.feasible);
      CHECK(check.satisfaction == Approx(split.satisfaction).margin(1e-9));
      // Every case is solved or pruned; the bound covers the optimum.
      const auto& st = split.plan.statistics;
      REQUIRE(st.contains("until_cases"));
      const auto& uc = st["until_cases"];
      const Interval w = until_cases(sc.formula)->interval;
      CHECK(uc["solved"].get<int>() + uc["pruned"].get<int>() == w.b - w.a + 1);
      CHECK(uc["cut"] == 0);
      // The whole search runs only when asked for and without the LP
      // bounds, before a second case or, with the top ceiling shared, before
      // the first; run before any case, it settled the round (every case
      // pruned) or the cases went on.
      if (uc.contains("whole_search")) CHECK((search && !lp));
      CHECK(uc.contains("lp_bounds") == lp);
      CHECK((uc["solved"].get<int>() >= 1 || uc.contains("by_whole_start") ||
             (uc.contains("whole_search") &&
              uc["pruned"].get<int>() == w.b - w.a + 1)));
      CHECK(uc["switch"].get<int>() >= w.a);
      CHECK(uc["switch"].get<int>() <= w.b);
      CHECK(st["best_bound"].get<double>() >= best.satisfaction - 1e-6);
    }
  }
}

TEST_CASE("until cases: the whole formula's start proven by its ceiling",
          "[planner][until_cases]") {
  // The robot starts at right: the until holds at its switch 0 (the mean
  // over no r is 1), so the waiting plan scores 1, the whole formula's
  // ceiling, and no case is solved. The switch reported is the case the
  // plan scores best on.
  Setup s;
  s.spec = until(0, 3) + " && F[0,4] " + kB;
  s.robots = R"([{"class": "A", "start": "c"}])";
  const Scenario sc = s.build();
  const Best best = brute_force(sc, 0, Eigen::VectorXd(), {});
  REQUIRE(best.satisfaction == Approx(1));
  const PlanningResult r = round_of(sc, true);
  REQUIRE(r.plan.status == "optimal");
  CHECK(r.satisfaction == Approx(1));
  const auto& uc = r.plan.statistics["until_cases"];
  CHECK(uc["by_whole_start"] == true);
  CHECK(uc["solved"] == 0);
  CHECK(uc["pruned"] == 4);
  CHECK(uc["cut"] == 0);
  CHECK(uc["switch"] == 0);
  CHECK(r.plan.statistics["proven_by_start"] == true);
  CHECK(monitor_plan(sc, r.plan, sc.truth).satisfaction == Approx(1));
}

TEST_CASE("until cases: the whole formula's start unproven, the cases run",
          "[planner][until_cases]") {
  // One robot at a: the best switch is 6 (11/12, the test below); the whole
  // formula's ceiling is above it, so the start proves nothing and, without
  // the whole search, the cases decide, the whole start's plan the one to beat.
  Setup s;
  s.spec = until(2, 6);
  const Scenario sc = s.build();
  const Best best = brute_force(sc, 0, Eigen::VectorXd(), {});
  const PlanningResult r = round_of(sc, true, /*whole=*/false);
  REQUIRE(r.plan.status == "optimal");
  CHECK(r.satisfaction == Approx(best.satisfaction).margin(1e-6));
  const auto& uc = r.plan.statistics["until_cases"];
  CHECK_FALSE(uc.contains("by_whole_start"));
  CHECK(uc["solved"].get<int>() >= 1);
}

TEST_CASE("until cases: the whole search branches on the switch first",
          "[planner][until_cases]") {
  // until_switch_first gives branching priority 1 to the binaries that pick
  // the window of each until evaluated at time 0, and to nothing else; the
  // model is the same column for column.
  Setup s;
  s.spec = until(1, 3) + " && F[1,2] (" + until(0, 2) + ")";
  const Scenario sc = s.build();
  auto priorities = [&](bool first) {
    EncoderOptions o;
    o.alpha = 0;
    o.until_switch_first = first;
    const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), o);
    std::vector<std::string> marked;
    for (const Variable& v : enc.model.variables())
      if (v.priority > 0) {
        CHECK(v.priority == 1);
        CHECK(v.type == VarType::kBinary);
        marked.push_back(v.name);
      }
    CHECK(enc.model.has_priorities() == !marked.empty());
    return std::make_pair(marked, enc.model.num_variables());
  };
  const auto [on, columns_on] = priorities(true);
  const auto [off, columns_off] = priorities(false);
  CHECK(off.empty());
  CHECK(columns_on == columns_off);
  // The top until's windows s = 1..3 (and a constant operand's, if any),
  // none of the untils below F, evaluated at 1 and 2.
  REQUIRE(on.size() >= 2);
  REQUIRE(on.size() <= 4);
  const std::string prefix = on.front().substr(0, on.front().find('#'));
  for (const std::string& name : on) {
    INFO(name);
    CHECK(name.rfind("betaU", 0) == 0);
    CHECK(name.substr(0, name.find('#')) == prefix);  // one until's β_s
  }
}

TEST_CASE("until cases: the whole formula's search prunes a case",
          "[planner][until_cases]") {
  // One robot at a on the line without a self-loop at b, U[0,3]: the cases
  // are planned on K. Without the whole search the first case solved leaves
  // a second one whose own ceiling is above the optimum, so it is solved
  // too; with it, the whole model's search runs before that second case and
  // its bound, which holds for every case, prunes it.
  Setup s;
  s.spec = until(0, 3);
  s.edges = R"([
    {"from": "a", "to": "a", "weight": 1}, {"from": "c", "to": "c", "weight": 1},
    {"from": "a", "to": "b", "weight": 1}, {"from": "b", "to": "a", "weight": 1},
    {"from": "b", "to": "c", "weight": 1}, {"from": "c", "to": "b", "weight": 1}])";
  const Scenario sc = s.build();
  const Best best = brute_force(sc, 0, Eigen::VectorXd(), {});
  const PlanningResult with = round_of(sc, true, true, /*lp=*/false);
  const PlanningResult without = round_of(sc, true, false, /*lp=*/false);
  for (const PlanningResult* r : {&with, &without}) {
    REQUIRE(r->plan.status == "optimal");
    CHECK(r->satisfaction == Approx(best.satisfaction).margin(1e-6));
    CHECK(r->plan.statistics["best_bound"].get<double>() >=
          best.satisfaction - 1e-6);
    CHECK(monitor_plan(sc, r->plan, sc.truth).satisfaction ==
          Approx(best.satisfaction).margin(1e-6));
  }
  const auto& on = with.plan.statistics["until_cases"];
  const auto& off = without.plan.statistics["until_cases"];
  CHECK(on["whole_search"] == true);
  CHECK_FALSE(off.contains("whole_search"));
  CHECK(off["solved"] == 2);
  CHECK(on["solved"] == 1);
  CHECK(on["pruned"] == 3);
  CHECK(on["switch"] == off["switch"]);
  // The whole search is no start: the round is not proven by starts alone.
  CHECK(with.plan.statistics["proven_by_start"] == false);
}

TEST_CASE("until cases: a shared top ceiling runs the whole search first",
          "[planner][until_cases]") {
  // One robot at a wanted at left (a) before the switch and at right (c) at
  // it, U[2,4]: every case's formula bound is 1 (each side alone can hold),
  // so the top ceiling is shared and a first case could prune the others
  // only at 1, above the optimum 7/8 (left until 2, right at 4). The whole
  // search runs before any case and proves the round; without it all three
  // cases are solved.
  Setup s;
  s.spec = "T(0, left, {(x,1)}) U[2,4] " + std::string(kB);
  const Scenario sc = s.build();
  const Best best = brute_force(sc, 0, Eigen::VectorXd(), {});
  REQUIRE(best.satisfaction == Approx(7.0 / 8).margin(1e-9));
  const PlanningResult with = round_of(sc, true, true, /*lp=*/false);
  const PlanningResult without = round_of(sc, true, false, /*lp=*/false);
  for (const PlanningResult* r : {&with, &without}) {
    REQUIRE(r->plan.status == "optimal");
    CHECK(r->satisfaction == Approx(best.satisfaction).margin(1e-6));
    CHECK(monitor_plan(sc, r->plan, sc.truth).satisfaction ==
          Approx(best.satisfaction).margin(1e-6));
  }
  const auto& on = with.plan.statistics["until_cases"];
  const auto& off = without.plan.statistics["until_cases"];
  CHECK(on["whole_search"] == true);
  CHECK(on["solved"] == 0);
  CHECK(on["pruned"] == 3);
  CHECK(off["solved"] == 3);
  CHECK(on["switch"] == 4);
  CHECK(off["switch"] == 4);
}

TEST_CASE("until cases: a case whose ceiling cannot beat the best is pruned",
          "[planner][until_cases]") {
  // One robot at a: mid (b) from 0 to c − 1, then right (c) at c. The switch
  // at 2 (a, b, c) is worth (1 + mean(0, 1)) / 2 = 3/4, at 3 (a, b, b, c)
  // 5/6, ... at 6: (1 + 5/6) / 2 = 11/12, the best. Each case's formula
  // bound counts that the robot reaches b at 1 at the earliest:
  // (1 + (c − 1)/c) / 2, exact here, so the case c = 6 is solved first and
  // every other one is pruned by its ceiling.
  Setup s;
  s.spec = until(2, 6);
  const Scenario sc = s.build();
  const PlanningResult r = round_of(sc, true, /*whole=*/false);
  REQUIRE(r.plan.status == "optimal");
  CHECK(r.satisfaction == Approx(11.0 / 12).margin(1e-6));
  const auto& uc = r.plan.statistics["until_cases"];
  CHECK(uc["switch"] == 6);
  CHECK(uc["solved"] == 1);
  CHECK(uc["pruned"] == 4);
  CHECK(r.plan.statistics["best_bound"].get<double>() ==
        Approx(11.0 / 12).margin(1e-6));
}

TEST_CASE("until cases: off with a model to write", "[planner][until_cases]") {
  Setup s;
  s.spec = until(1, 3);
  const Scenario sc = s.build();
  PlannerOptions o = exact_planner(true, 10);
  const TempDir dir("catlas-until-cases");
  o.write_lp = (dir.path / "whole.lp").string();
  const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), o);
  CHECK(r.plan.status == "optimal");
  CHECK_FALSE(r.plan.statistics.contains("until_cases"));
  // The whole model is written, not a case of it.
  CHECK(std::filesystem::file_size(dir.path / "whole.lp") > 0);
}

namespace {

/// CBC, counting the solves of the satisfaction bound's models (rows named
/// consumed[...]) that it was handed before, row for row.
class BoundCountingSolver : public MilpSolver {
 public:
  BoundCountingSolver() : inner_(make_solver(SolverOptions{})) {}
  std::string name() const override { return inner_->name(); }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    bool bound = false;
    std::string key = std::to_string(model.num_variables());
    for (const Row& r : model.rows()) {
      bound = bound || r.name.rfind("consumed[", 0) == 0;
      key += "|" + r.name + ":" + std::to_string(r.lo) + ":" +
             std::to_string(r.hi);
    }
    if (bound) {
      ++bound_solves;
      if (!seen_.insert(key).second) ++repeated;
    }
    return inner_->solve(model, options);
  }
  int bound_solves = 0;
  int repeated = 0;

 private:
  std::unique_ptr<MilpSolver> inner_;
  std::set<std::string> seen_;
};

}  // namespace

TEST_CASE("until cases: each case's satisfaction bound is solved once",
          "[planner][until_cases]") {
  // The cases' ceilings need their bounds first; the round of a case is
  // handed its bound instead of solving the same models again.
  const Scenario sc =
      load_scenario(std::string(CATLAS_SOURCE_DIR) +
                    "/tests/data/until/until-yellow-green.json");
  PlannerOptions o = exact_planner(true, 60);
  o.solver.threads = 1;
  BoundCountingSolver solver;
  const PlanningResult r =
      plan_round(sc, sc.truth, uniform_omega(sc), o, solver);
  REQUIRE(r.plan.statistics.contains("until_cases"));
  CHECK(r.plan.status == "optimal");
  CHECK(solver.bound_solves > 0);
  CHECK(solver.repeated == 0);
}

TEST_CASE("until cases: each case's LP bound, and the model its bounds keep",
          "[planner][until_cases][brute]") {
  // For every switch s: the whole model with the until kept to window s
  // (Encoding::switch_bounds) has the case's optimum (the brute force of φ
  // with U[s,s]), and its LP relaxation is at least that.
  struct Case {
    std::string spec;
    std::string robots;
  };
  const std::vector<Case> shapes = {
      {until(0, 3), R"([{"class": "A", "start": "a"}])"},
      {until(1, 3) + " && F[0,4] T(0, left, {(x,1)})",
       R"([{"class": "A", "start": "b", "count": 2}])"},
      {"(" + until(2, 4) + ") || G[0,2] T(0, left, {(x,1)})",
       R"([{"class": "A", "start": "c"}])"},
      // windows 0 and 1 cannot hold the right side (constants of the max)
      {"T(0, left, {(x,1)}) U[0,3] " + std::string(kB),
       R"([{"class": "A", "start": "a"}])"},
  };
  auto solver = make_cbc_solver();
  for (const Case& c : shapes) {
    Setup s;
    s.spec = c.spec;
    s.robots = c.robots;
    const Scenario sc = s.build();
    INFO(c.spec);
    const auto cases = until_cases(sc.formula);
    REQUIRE(cases);
    EncoderOptions eo;
    eo.alpha = 0;
    const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
    const std::vector<BoundChanges> changes = enc.switch_bounds(cases->node);
    REQUIRE(changes.size() == cases->formulas.size());
    SolverOptions so;
    so.mip_gap = 0;
    so.time_limit_s = 20;
    const auto lp = solver->relaxation_bounds(enc.model, changes, so);
    REQUIRE(lp);
    for (size_t i = 0; i < changes.size(); ++i) {
      INFO("switch " << cases->interval.a + static_cast<int>(i));
      Scenario sub = sc;
      sub.formula = cases->formulas[i];
      const Best best = brute_force(sub, 0, Eigen::VectorXd(), {});
      REQUIRE(best.complete);
      CHECK((*lp)[i] >= best.satisfaction - 1e-6);
      MilpModel kept = enc.model;
      for (const BoundChange& b : changes[i])
        kept.set_bounds(b.column, b.lb, b.ub);
      const SolveResult r = solver->solve(kept, so);
      REQUIRE(r.status == SolveStatus::kOptimal);
      CHECK(r.objective == Approx(best.satisfaction).margin(1e-6));
    }
  }
}

TEST_CASE("until cases: the LP bounds prune the cases before any is solved",
          "[planner][until_cases]") {
  // The shared top ceiling of the test above (every case's formula bound 1,
  // the optimum 7/8 at switch 4): the cases' LP bounds are 3/4, 5/6 and 7/8,
  // so the case at 4 is solved first and prunes the other two, with no
  // whole search; without them (and without the search) all three are
  // solved.
  Setup s;
  s.spec = "T(0, left, {(x,1)}) U[2,4] " + std::string(kB);
  const Scenario sc = s.build();
  const PlanningResult with = round_of(sc, true);
  const PlanningResult without = round_of(sc, true, false, /*lp=*/false);
  for (const PlanningResult* r : {&with, &without}) {
    REQUIRE(r->plan.status == "optimal");
    CHECK(r->satisfaction == Approx(7.0 / 8).margin(1e-6));
  }
  const auto& on = with.plan.statistics["until_cases"];
  CHECK(on["lp_bounds"] == true);
  CHECK(on["lp_seconds"].get<double>() >= 0);
  CHECK_FALSE(on.contains("whole_search"));
  CHECK(on["solved"] == 1);
  CHECK(on["pruned"] == 2);
  CHECK(on["switch"] == 4);
  CHECK(without.plan.statistics["until_cases"]["solved"] == 3);
  CHECK_FALSE(without.plan.statistics["until_cases"].contains("lp_bounds"));
  // The same in the caller's process (--isolate off).
  PlannerOptions here = exact_planner(true, 10);
  here.solver.isolate = false;
  const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), here);
  CHECK(r.satisfaction == Approx(7.0 / 8).margin(1e-6));
  CHECK(r.plan.statistics["until_cases"]["lp_bounds"] == true);
  CHECK(r.plan.statistics["until_cases"]["solved"] == 1);
}

namespace {

/// CBC for the solves; LP bounds that fail at once, or only once their
/// time is up (`slow`).
class NoLpBounds : public MilpSolver {
 public:
  explicit NoLpBounds(bool slow) : slow_(slow) {}
  std::string name() const override { return inner_->name(); }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    return inner_->solve(model, options);
  }
  std::optional<std::vector<double>> relaxation_bounds(
      const MilpModel&, const std::vector<BoundChanges>&,
      const SolverOptions& options) override {
    ++calls;
    if (slow_)
      std::this_thread::sleep_for(
          std::chrono::duration<double>(options.time_limit_s));
    return std::nullopt;
  }
  int calls = 0;

 private:
  bool slow_;
  std::unique_ptr<MilpSolver> inner_ = make_cbc_solver();
};

}  // namespace

TEST_CASE(
    "until cases: without LP bounds the whole search runs, and cut by time "
    "the round says so",
    "[planner][until_cases]") {
  Setup s;
  s.spec = "T(0, left, {(x,1)}) U[2,4] " + std::string(kB);
  const Scenario sc = s.build();
  PlannerOptions o = exact_planner(true, 4);
  for (const bool slow : {false, true}) {
    INFO((slow ? "slow" : "failing") << " LP bounds");
    NoLpBounds solver(slow);
    const PlanningResult r =
        plan_round(sc, sc.truth, uniform_omega(sc), o, solver);
    CHECK(solver.calls == 1);
    REQUIRE(r.plan.status == "optimal");
    CHECK(r.satisfaction == Approx(7.0 / 8).margin(1e-6));
    const auto& uc = r.plan.statistics["until_cases"];
    CHECK_FALSE(uc.contains("lp_bounds"));
    CHECK(uc["whole_search"] == true);  // the round's fallback
    CHECK(r.plan.statistics.value("stopped_by", "") ==
          (slow ? "time_limit" : ""));
  }
}
