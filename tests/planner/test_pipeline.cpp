// The stages of a planning round as separate functions: the time budget, the
// proof by the start, the exact solve's options, the acceptance rule of the
// improvers and the candidate generators' contract.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "catlas/loop.hpp"
#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/sweep.hpp"
#include "catlas/tolerance.hpp"
#include "planner/budget.hpp"
#include "planner/candidates.hpp"
#include "planner/decoder.hpp"
#include "planner/encoder.hpp"
#include "planner/exact_solve.hpp"
#include "planner/improve.hpp"
#include "scoped_env.hpp"

using namespace catlas;
using namespace catlas::detail;

namespace {

std::string example(const std::string& name) {
  return std::string(CATLAS_SOURCE_DIR) + "/examples/" + name;
}

/// A solver that records what it was asked and answers "no solution".
class RecordingSolver : public MilpSolver {
 public:
  std::string name() const override { return "recording"; }
  SolveResult solve(const MilpModel& model,
                    const SolverOptions& options) override {
    calls.push_back(options);
    call_columns.push_back(model.num_variables());
    SolveResult r;
    r.status = SolveStatus::kNoSolutionAtLimit;
    return r;
  }
  std::vector<SolverOptions> calls;
  std::vector<int> call_columns;  ///< of each call's model
};

Candidate candidate_with(double objective) {
  Candidate c;
  c.objective = objective;
  c.assignment = {1.0, 0.0, 2.0};
  return c;
}

}  // namespace

TEST_CASE("budget hands out the round's shares", "[planner][pipeline]") {
  const RoundBudget sixty(60);
  CHECK(sixty.limit_s() == 60);
  // A candidate's or the bound's solve stops at its node limit; what is left
  // of the limit is its safety net.
  CHECK(sixty.candidate_solve_s() == Approx(60).margin(0.5));
  CHECK(sixty.improver_solve_s() == Approx(6));
  // The exact solve gets what is left of the limit (the build and the
  // candidates count) less the grace (3 s of 60 s, kept for what follows
  // the solve), at least one second.
  const auto now = std::chrono::steady_clock::now();
  CHECK(RoundBudget(60, now - std::chrono::seconds(10)).exact_solve_s() ==
        Approx(47).margin(0.5));
  CHECK(sixty.exact_solve_s() == Approx(57).margin(0.5));
  const RoundBudget five(5);
  // At least one second each.
  CHECK(RoundBudget(5, now - std::chrono::seconds(10)).candidate_solve_s() ==
        1);
  CHECK(RoundBudget(5, now - std::chrono::milliseconds(4500)).exact_solve_s() ==
        1);
  CHECK(five.elapsed_s() >= 0);
  CHECK_FALSE(five.expired());
  CHECK(five.grace_s() == 2);
  CHECK(RoundBudget(100).grace_s() == Approx(5));
  // Past the limit: no time left but the grace, of which an improver's solve
  // gets half, at least 0.5 s.
  const RoundBudget gone(0.01);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  CHECK(gone.log().worst() == SearchStop::kNone);
  CHECK(gone.expired());
  CHECK(gone.log().worst() == SearchStop::kTime);  // a cut by time noted
  CHECK(gone.improver_solve_s() <= 1.0 + 1e-9);
  CHECK(gone.improver_solve_s() >= 0.5);
}

TEST_CASE("work budgets count units, the deadline is their safety net",
          "[planner][pipeline]") {
  StopLog log;
  WorkBudget work(3, Deadline(), &log);
  CHECK(work.spend());
  CHECK(work.spend(2));
  CHECK(work.left() == 0);
  CHECK(log.worst() == SearchStop::kNone);  // spent, not yet stopped
  CHECK_FALSE(work.spend());
  CHECK(work.stopped() == SearchStop::kWork);
  CHECK(log.worst() == SearchStop::kWork);
  CHECK_FALSE(work.spend(0));  // stays stopped
  // A part of what is left, given back to the whole.
  WorkBudget whole(10, Deadline(), &log);
  WorkBudget part = whole.part(4);
  CHECK(part.units() == 4);
  while (part.spend()) {
  }
  CHECK(part.used() == 4);
  whole.absorb(part);
  CHECK(whole.used() == 4);
  CHECK(whole.left() == 6);
  CHECK(whole.part(100).units() == 6);  // never more than is left
  CHECK(whole.stopped() == SearchStop::kNone);
  // The net: a passed deadline (or a stop request) stops any budget, and
  // the log says it was time, over work.
  WorkBudget cut(
      1000, Deadline(Deadline::Clock::time_point::max(), [] { return true; }),
      &log);
  CHECK_FALSE(cut.spend());
  CHECK(cut.stopped() == SearchStop::kTime);
  CHECK(log.worst() == SearchStop::kTime);
  WorkBudget late(1000, Deadline::in(-1));
  CHECK_FALSE(late.spend());
  CHECK(late.stopped() == SearchStop::kTime);
  whole.absorb(cut);
  CHECK(whole.stopped() == SearchStop::kTime);
  // Unlimited: never stops.
  WorkBudget any;
  for (int i = 0; i < 1000; ++i) REQUIRE(any.spend(1000000));
  CHECK(any.stopped() == SearchStop::kNone);
}

TEST_CASE("the searches' work budgets grow with the robots, tasks and horizon",
          "[planner][pipeline]") {
  const SearchWork w(3, 2, 25);
  CHECK(w.window_moves == SearchWork::kWindowMovesPerRobotStep * 3 * 26);
  CHECK(w.start_search_moves ==
        SearchWork::kStartSearchWindows * w.window_moves * 3);
  CHECK(w.candidate_nodes == SearchWork::kCandidateNodesPerRobotTask * 6);
  CHECK(SearchWork(6, 2, 25).window_moves == 2 * w.window_moves);
  CHECK(SearchWork(3, 5, 25).start_search_moves > w.start_search_moves);
  CHECK(SearchWork(3, 2, 51).window_moves == 2 * w.window_moves);
  // The case study's: the same on every machine.
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/planetary.json");
  const SearchWork c = search_work(sc);
  CHECK(c.window_moves ==
        SearchWork::kWindowMovesPerRobotStep * 9 * (sc.horizon + 1));
  CHECK(c.candidate_nodes == SearchWork::kCandidateNodesPerRobotTask * 9 * 3);
  // A pinned round's nodes: R·T-scaled, capped by the model's columns.
  CHECK(w.repair_nodes == SearchWork::kRepairNodesPerRobotTask * 6);
  CHECK(w.repair_nodes_for(100) == w.repair_nodes);
  const long long big = SearchWork::kRepairColumnNodes / 4;
  CHECK(SearchWork(30, 20, 25).repair_nodes_for(big) == 4);
  CHECK(SearchWork(30, 20, 25)
            .repair_nodes_for(10 * SearchWork::kRepairColumnNodes) == 1);
}

TEST_CASE("a start without time for the exact solve is the incumbent",
          "[planner][pipeline]") {
  const SolveResult r = start_as_incumbent(candidate_with(0.8), 1.0);
  CHECK(r.status == SolveStatus::kFeasible);
  CHECK(r.objective == 0.8);
  CHECK(r.best_bound == 1.0);
  CHECK(r.gap == Approx(0.25));
  CHECK(r.values == std::vector<double>{1.0, 0.0, 2.0});
}

TEST_CASE("proof by the start: within the gap of the ceiling only",
          "[planner][pipeline]") {
  SECTION("at the ceiling") {
    auto r = proof_by_start(candidate_with(1.0), 1.0, 1e-3, 0);
    REQUIRE(r);
    CHECK(r->status == SolveStatus::kOptimal);
    CHECK(r->objective == 1.0);
    CHECK(r->best_bound == 1.0);
    CHECK(r->gap == 0);
    CHECK(r->values == std::vector<double>{1.0, 0.0, 2.0});
  }
  SECTION("within the relative gap") {
    auto r = proof_by_start(candidate_with(0.9995), 1.0, 1e-3, 0);
    REQUIRE(r);
    CHECK(r->best_bound == 1.0);
    CHECK(r->gap == Approx(0.0005 / 0.9995));
  }
  SECTION("outside the gap") {
    CHECK_FALSE(proof_by_start(candidate_with(0.99), 1.0, 1e-3, 0));
  }
  SECTION("a travel penalty voids the ceiling") {
    CHECK_FALSE(proof_by_start(candidate_with(1.0), 1.0, 1e-3, 0.1));
  }
  SECTION("a start above the ceiling bounds itself") {
    auto r = proof_by_start(candidate_with(1.2), 1.0, 1e-3, 0);
    REQUIRE(r);
    CHECK(r->best_bound == 1.2);
    CHECK(r->gap == 0);
  }
}

TEST_CASE("exact solve: the start, the time share and the presolve",
          "[planner][pipeline]") {
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  const Encoding enc =
      encode(sc, sc.truth, uniform_omega(sc), EncoderOptions{});
  // A round 4 s in (the build and the candidates count).
  const auto now = std::chrono::steady_clock::now();
  const RoundBudget budget(30, now - std::chrono::seconds(4));
  RecordingSolver solver;
  SolverOptions options;
  options.time_limit_s = 30;

  solve_exact(enc, std::nullopt, options, budget, 1.0, solver);
  REQUIRE(solver.calls.size() == 1);
  CHECK(solver.calls[0].presolve == Presolve::kOff);
  CHECK(solver.calls[0].mip_start.empty());
  CHECK(solver.calls[0].time_limit_s == Approx(30 - 4 - 2).margin(0.5));

  std::optional<Candidate> start = make_candidate(sc, enc, waiting_plan(sc));
  REQUIRE(start);
  const RoundBudget late(30, now - std::chrono::milliseconds(29500));
  solve_exact(enc, start, options, late, 1.0, solver);
  REQUIRE(solver.calls.size() == 2);
  // The start stays beside the solver: CBC's full machinery, as without it.
  CHECK(solver.calls[1].presolve == Presolve::kOff);
  CHECK(solver.calls[1].mip_start.empty());
  CHECK(solver.calls[1].time_limit_s == 1);
  REQUIRE(!solver.call_columns.empty());
  CHECK(solver.call_columns.back() == enc.model.num_variables());

  // A repair's pinned round hands the start to the solver as its incumbent;
  // a result that is no better (here none) is still the start.
  const SolveResult r = solve_exact(enc, start, options, budget, 1.0, solver,
                                    StartUse::kIncumbent);
  REQUIRE(solver.calls.size() == 3);
  CHECK(solver.calls[2].mip_start == start->assignment);
  CHECK(solver.calls[2].presolve == Presolve::kOff);
  CHECK(r.values == start->assignment);
  CHECK(r.objective == start->objective);
}

TEST_CASE("a round that only needs to beat its start hands it to the solver",
          "[planner][pipeline]") {
  // Every solve finds nothing: the start is the waiting plan, below the
  // ceiling, and the exact solve runs with it.
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  for (const bool incumbent : {false, true}) {
    INFO("start_as_incumbent " << incumbent);
    PlannerOptions o = planner_options(sc);
    o.start_as_incumbent = incumbent;
    o.solver.node_limit = 1000000;
    o.solver.time_limit_s = 10;
    RecordingSolver solver;
    const PlanningResult r =
        plan_round(sc, sc.truth, uniform_omega(sc), o, solver);
    REQUIRE(has_solution(r.solve.status));
    // The calls handed a start: the exact solve's alone, and only then.
    std::vector<size_t> handed;
    for (size_t i = 0; i < solver.calls.size(); ++i)
      if (!solver.calls[i].mip_start.empty()) handed.push_back(i);
    if (!incumbent) {
      CHECK(handed.empty());
      continue;
    }
    REQUIRE(handed.size() == 1);
    const SolverOptions& exact = solver.calls[handed[0]];
    CHECK(exact.presolve == Presolve::kOff);
    // The node limit capped by the model's size.
    const long long columns = solver.call_columns[handed[0]];
    CHECK(exact.node_limit ==
          std::max(1LL, std::min(1000000LL,
                                 SearchWork::kRepairColumnNodes / columns)));
    CHECK(exact.node_limit < 1000000);
  }
}

/// A solver that finds a plan of objective 0.5 and knows no bound (a search
/// cut at its time limit).
class UnboundedSolver : public MilpSolver {
 public:
  std::string name() const override { return "no bound"; }
  SolveResult solve(const MilpModel& model, const SolverOptions&) override {
    SolveResult r;
    r.status = SolveStatus::kFeasible;
    r.values.assign(static_cast<size_t>(model.num_variables()), 0.0);
    r.objective = 0.5;
    r.best_bound = std::numeric_limits<double>::infinity();
    r.gap = std::numeric_limits<double>::infinity();
    return r;
  }
};

TEST_CASE("exact solve: a plan without a bound reports the ceiling",
          "[planner][pipeline]") {
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  const Encoding enc =
      encode(sc, sc.truth, uniform_omega(sc), EncoderOptions{});
  UnboundedSolver solver;
  const SolveResult r = solve_exact(enc, std::nullopt, SolverOptions{},
                                    RoundBudget(10), 0.8, solver);
  CHECK(r.status == SolveStatus::kFeasible);
  CHECK(r.best_bound == 0.8);
  CHECK(r.gap == Approx(0.6));
  // A ceiling below the plan's objective (never valid) still keeps the
  // bound at or above the objective.
  const SolveResult low = solve_exact(enc, std::nullopt, SolverOptions{},
                                      RoundBudget(10), 0.25, solver);
  CHECK(low.best_bound == 0.5);
  CHECK(low.gap == 0);
}

/// A solver that returns a fixed result (objective, bound, status), its
/// values all 0.
class FixedSolver : public MilpSolver {
 public:
  explicit FixedSolver(SolveResult r) : r_(std::move(r)) {}
  std::string name() const override { return "fixed"; }
  SolveResult solve(const MilpModel& model, const SolverOptions&) override {
    SolveResult r = r_;
    if (has_solution(r.status))
      r.values.assign(static_cast<size_t>(model.num_variables()), 0.0);
    return r;
  }

 private:
  SolveResult r_;
};

SolveResult fixed(SolveStatus status, double objective, double bound) {
  SolveResult r;
  r.status = status;
  r.objective = objective;
  r.best_bound = bound;
  r.nodes = 7;
  return r;
}

TEST_CASE("a plan of objective 0 below a bound has no relative gap",
          "[planner][pipeline]") {
  // (bound - 0) / kZeroTol made the gap 1e9 x the bound: a plan file said
  // "gap": 999999999.9999999 for objective 0 under the ceiling 1.
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  const Encoding enc =
      encode(sc, sc.truth, uniform_omega(sc), EncoderOptions{});
  // The waiting plan (objective 0) as the start, CBC stopped without a plan:
  // the start, bounded by the ceiling.
  std::optional<Candidate> start = make_candidate(sc, enc, waiting_plan(sc));
  REQUIRE(start);
  start->objective = 0;
  FixedSolver solver(fixed(SolveStatus::kNoSolutionAtLimit, 0,
                           std::numeric_limits<double>::infinity()));
  const SolveResult r =
      solve_exact(enc, start, SolverOptions{}, RoundBudget(10), 1.0, solver);
  CHECK(r.status == SolveStatus::kFeasible);
  CHECK(r.best_bound == 1);
  CHECK(std::isinf(r.gap));
  // No time left for the exact solve: the start is the incumbent.
  CHECK(std::isinf(start_as_incumbent(*start, 1.0).gap));
  // The one definition, also CBC's backend's (either sense).
  CHECK(relative_gap(1, 0) == std::numeric_limits<double>::infinity());
  CHECK(relative_gap(1, 1e-10) == std::numeric_limits<double>::infinity());
  CHECK(relative_gap(5e-10, 0) == 0);  // within kZeroTol: no gap
  CHECK(relative_gap(0, 0) == 0);
  CHECK(relative_gap(0.8, 0.5) == Approx(0.6));
  CHECK(relative_gap(-0.4, -0.5) == Approx(0.2));
}

TEST_CASE("exact solve: the start replaces a result that is no better",
          "[planner][pipeline]") {
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  const Encoding enc =
      encode(sc, sc.truth, uniform_omega(sc), EncoderOptions{});
  std::optional<Candidate> start = make_candidate(sc, enc, waiting_plan(sc));
  REQUIRE(start);
  start->objective = 0.5;  // as if it were a plan of 0.5
  const double ceiling = 0.9;
  auto run = [&](const SolveResult& r) {
    FixedSolver solver(r);
    return solve_exact(enc, start, SolverOptions{}, RoundBudget(10), ceiling,
                       solver);
  };
  SECTION("a better plan of the solver is kept") {
    const SolveResult r = run(fixed(SolveStatus::kFeasible, 0.6, 0.8));
    CHECK(r.objective == 0.6);
    CHECK(r.status == SolveStatus::kFeasible);
  }
  SECTION("a worse plan at the limit: the start, with the solver's bound") {
    const SolveResult r = run(fixed(SolveStatus::kFeasible, 0.4, 0.8));
    CHECK(r.status == SolveStatus::kFeasible);
    CHECK(r.objective == 0.5);
    CHECK(r.values == start->assignment);
    CHECK(r.best_bound == 0.8);
    CHECK(r.gap == Approx(0.6));
    CHECK(r.nodes == 7);
  }
  SECTION("no plan at the limit: the start, bounded by the ceiling") {
    const SolveResult r = run(fixed(SolveStatus::kNoSolutionAtLimit, 0,
                                    std::numeric_limits<double>::infinity()));
    CHECK(r.status == SolveStatus::kFeasible);
    CHECK(r.objective == 0.5);
    CHECK(r.best_bound == ceiling);
  }
  SECTION("the solver's finished search proves a better start") {
    const SolveResult r = run(fixed(SolveStatus::kOptimal, 0.4998, 0.5003));
    CHECK(r.status == SolveStatus::kOptimal);
    CHECK(r.values == start->assignment);
    CHECK(r.best_bound == 0.5003);
  }
  SECTION("a bound within the gap of the start is a proof") {
    const SolveResult r = run(fixed(SolveStatus::kFeasible, 0.3, 0.5002));
    CHECK(r.status == SolveStatus::kOptimal);
    CHECK(r.objective == 0.5);
  }
  SECTION("a failed solve is the round's to handle (plan_round falls back)") {
    SolveResult failed = fixed(SolveStatus::kSolverFailed, 0, 0);
    failed.message = "the solver crashed";
    const SolveResult r = run(failed);
    CHECK(r.status == SolveStatus::kSolverFailed);
    CHECK(r.message == "the solver crashed");
  }
}

// A MIP start CBC cannot beat before its limit cuts the root LP (about 9 s
// on this grid without the start's proof): the result is the start, feasible,
// and its bound is unknown, never the start's own objective (which read as a
// proof with gap 0).
TEST_CASE("a start CBC stopped on reports no bound of its own",
          "[time-limit]") {
  const Scenario sc =
      parse_scenario(scalability_scenario(12, 10, 0).dump(), "grid.json");
  EncoderOptions eo;
  eo.alpha = 0;
  const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  const std::optional<Candidate> start =
      make_candidate(sc, enc, waiting_plan(sc));
  REQUIRE(start);
  SolverOptions so;
  so.time_limit_s = 1;
  so.threads = 1;
  so.mip_start = start->assignment;
  auto solver = make_cbc_solver();
  const SolveResult r = solver->solve(enc.model, so);
  INFO("status " << to_string(r.status) << ", objective " << r.objective
                 << ", bound " << r.best_bound << ", " << r.seconds << " s");
  REQUIRE(has_solution(r.status));
  CHECK(r.status == SolveStatus::kFeasible);
  CHECK(r.best_bound > r.objective + 1e-6);
  CHECK(r.gap > 0);
}

TEST_CASE("candidates carry their assignment and its objective",
          "[planner][pipeline]") {
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  EncoderOptions eo;
  eo.alpha = 1;
  const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  std::optional<Candidate> waiting = make_candidate(sc, enc, waiting_plan(sc));
  REQUIRE(waiting);
  CHECK(waiting->assignment ==
        assignment_from_schedule(sc, enc, waiting->plan));
  CHECK(waiting->objective ==
        Approx(enc.model.objective_value(waiting->assignment)));
  CHECK(enc.model.max_violation(waiting->assignment) <= 1e-6);
  // Not candidates: no robots, or a move the model does not have.
  CHECK_FALSE(make_candidate(sc, enc, Schedule{}));
  Schedule jump = waiting_plan(sc);
  jump.robots[0].steps[1] = Step::at(sc.env.find_state("q4"));  // no edge
  CHECK_FALSE(make_candidate(sc, enc, jump));

  // The best candidate is at least as good as waiting, and its plan is one
  // the monitor accepts on the planning stocks.
  PlannerOptions po;
  po.encoder = eo;
  auto solver = make_cbc_solver();
  std::optional<Candidate> best = best_candidate(
      sc, sc.truth, uniform_omega(sc), enc, po,
      objective_ceiling(enc, std::nullopt), RoundBudget(10), *solver);
  REQUIRE(best);
  CHECK(best->objective >= waiting->objective - 1e-9);
  CHECK(monitor_schedule(sc, best->plan, sc.truth).feasible);
  CHECK(best->assignment == assignment_from_schedule(sc, enc, best->plan));
}

TEST_CASE("objective ceiling: the bound plus every exploration reward",
          "[planner][pipeline]") {
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  EncoderOptions eo;
  eo.alpha = 0.5;
  eo.exploration_weight = 2;
  const Encoding enc = encode(sc, sc.truth, uniform_omega(sc), eo);
  double rewards = 0;
  enc.for_each_exploration_column(
      [&](int y) { rewards += enc.model.variable(y).obj; });
  CHECK(rewards > 0);
  CHECK(objective_ceiling(enc, std::nullopt) == Approx(1 + rewards));
  CHECK(objective_ceiling(enc, 0.25) == Approx(0.25 + rewards));
}

TEST_CASE("acceptance: feasible on the stocks, J_sat and J_exp no lower",
          "[planner][pipeline]") {
  const Scenario sc = load_scenario(example("tiny-carry.json"));
  const Eigen::VectorXd omega = uniform_omega(sc);
  PlannerOptions po;
  po.encoder.alpha = 0;
  const PlanningResult r = plan_round(sc, sc.truth, omega, po);
  REQUIRE(r.satisfaction == Approx(1));
  const std::optional<Schedule> plan = resolve(sc, r.plan);
  REQUIRE(plan);
  std::optional<Acceptance> rule =
      Acceptance::no_worse_than(sc, sc.truth, omega, *plan);
  REQUIRE(rule);
  CHECK(rule->min_satisfaction() == Approx(1));
  CHECK(rule->min_exploration() == Approx(exploration_value(sc, *plan, omega)));
  CHECK(rule->accepts(*plan));
  // Waiting earns nothing: lower J_sat.
  CHECK_FALSE(rule->accepts(waiting_plan(sc)));
  // On half the stocks the plan overdraws: infeasible, and no rule from it.
  const Eigen::MatrixXd half = sc.truth * 0.5;
  CHECK_FALSE(Acceptance(sc, half, omega, 0, 0).accepts(*plan));
  CHECK_FALSE(Acceptance::no_worse_than(sc, half, omega, *plan));
  // A floor above what the plan explores rejects it.
  rule->raise_exploration(rule->min_exploration() + 0.1);
  CHECK_FALSE(rule->accepts(*plan));
}

TEST_CASE("a round whose solver crashes falls back and says why", "[planner]") {
  // Every solve aborts inside the solver (the fault hook): the bound, the
  // candidates' and the exact solve fail, the round goes on with its start
  // (or, without one, the waiting plan), and the monitor accepts the plan.
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/tiny-carry.json");
  catlas_test::ScopedEnv fault("CATLAS_TEST_SOLVER_FAULT", "abort");
  for (const bool start : {true, false}) {
    PlannerOptions o = planner_options(sc);
    o.heuristic_start = start;
    o.solver.time_limit_s = 10;
    const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), o);
    INFO("start " << start << ": " << r.plan.status << ", " << r.reason);
    CHECK(r.plan.status == "solver_failed");
    CHECK(r.reason.find("the solver crashed (signal 6") == 0);
    REQUIRE(has_solution(r.solve.status));
    CHECK(r.check.feasible);
    CHECK(r.plan.statistics.at("reason") == r.reason);
    CHECK(r.plan.statistics.at("solver_failures").get<int>() >= 1);
    CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
  }
}

TEST_CASE("a round whose build passes its deadline returns the waiting plan",
          "[planner][pipeline]") {
  // The round's deadline has a stop request: asked at once, the build stops
  // at its first look and the round gives the waiting plan, scored by the
  // monitor, feasible, with the reason (whatever the machine's speed).
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/tiny-carry.json");
  PlannerOptions o = planner_options(sc);
  o.solver.stop_requested = [] { return true; };
  const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), o);
  CHECK(r.plan.status == "feasible");
  CHECK(r.reason == "the time limit passed while building the model");
  CHECK(r.plan.statistics.at("reason") == r.reason);
  REQUIRE(has_solution(r.solve.status));
  CHECK(r.variables == 0);  // no model
  CHECK(r.check.feasible);
  const MonitorReport again = monitor_plan(sc, r.plan, sc.truth);
  CHECK(again.feasible);
  CHECK(r.satisfaction == again.satisfaction);
  for (const RobotPlan& robot : r.plan.robots)
    for (const PlanStep& e : robot.timeline)
      CHECK(e.state == robot.timeline.front().state);  // it waits
}

// The time limit covers the whole round: the build, the start search and
// the exact solve of a 5.6·10⁶-column model within L + max(2 s, 5 %).
TEST_CASE("a large round returns within its time limit and grace",
          "[time-limit]") {
  const Scenario sc =
      parse_scenario(scalability_scenario(40, 40, 0).dump(), "grid.json");
  PlannerOptions o = planner_options(sc);
  o.solver.threads = 1;
  for (double limit : {8.0}) {
    o.solver.time_limit_s = limit;
    const auto begin = std::chrono::steady_clock::now();
    const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), o);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin)
            .count();
    INFO("limit " << limit << ": " << wall << " s, " << r.plan.status << " "
                  << r.reason);
    // The promise is limit + max(2 s, 5 %); 2 s more for a loaded machine.
    CHECK(wall <= limit + std::max(2.0, 0.05 * limit) + 2.0);
    REQUIRE(has_solution(r.solve.status));
    CHECK(monitor_plan(sc, r.plan, sc.truth).feasible);
  }
}
