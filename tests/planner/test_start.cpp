// The round (planner/round.hpp) and its start (planner/start.hpp): the
// context made once, the generators and improvers as lists, and the plan
// statistics that say what made the start and where the plan comes from.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "catlas/loop.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/solver.hpp"
#include "catlas/stocks.hpp"
#include "catlas/tolerance.hpp"
#include "planner/candidates.hpp"
#include "planner/encoder.hpp"
#include "planner/round.hpp"
#include "planner/start.hpp"

using namespace catlas;
using namespace catlas::detail;

namespace {

std::string example(const std::string& name) {
  return std::string(CATLAS_SOURCE_DIR) + "/examples/" + name;
}

/// A solver that counts its calls and answers "no solution".
class CountingSolver : public MilpSolver {
 public:
  std::string name() const override { return "counting"; }
  SolveResult solve(const MilpModel&, const SolverOptions&) override {
    ++calls;
    SolveResult r;
    r.status = SolveStatus::kNoSolutionAtLimit;
    return r;
  }
  int calls = 0;
};

// The fake generators below read these (function pointers capture nothing).
std::vector<std::string> g_made;     // the generators that made, in turn
std::vector<std::string> g_applied;  // the improvers that ran, in turn
double g_second = 0;                 // the objective the second one makes

Candidate fake(const char* generator, double objective) {
  Candidate c;
  c.generator = generator;
  c.objective = objective;
  return c;
}

std::optional<Candidate> make_first(Round&) {
  g_made.push_back("first");
  return fake("first", 1.0);
}
std::optional<Candidate> make_second(Round&) {
  g_made.push_back("second");
  return fake("second", g_second);
}
std::optional<Candidate> make_none(Round&) {
  g_made.push_back("none");
  return std::nullopt;
}
Candidate raise(Round&, Candidate c) {
  g_applied.push_back("raise");
  Candidate next = c;
  next.objective += 0.5;
  MoveCounts moves{{"window", 2}};
  return improved_from(c, std::move(next), "raise", moves);
}
Candidate never_run(Round&, Candidate c) {
  g_applied.push_back("never");
  return c;
}

bool always(Round&, const Candidate*) { return true; }
bool if_none(Round&, const Candidate* kept) { return kept == nullptr; }

struct TinyRound {
  Scenario sc = load_scenario(example("tiny-carry.json"));
  Eigen::VectorXd omega = uniform_omega(sc);
  PlannerOptions options = planner_options(sc);
  CountingSolver solver;
};

}  // namespace

TEST_CASE("the round's start: the generators in order, each with its improvers",
          "[planner][start]") {
  TinyRound t;
  Round r(t.sc, t.sc.truth, t.omega, t.options, t.solver, nullptr);
  const std::vector<StartGenerator> generators = {
      {"first",
       always,
       make_first,
       {{"raise", [](Round&, const Candidate& c) { return c.objective < 2; },
         raise},
        {"raise", [](Round&, const Candidate& c) { return c.objective < 1.2; },
         never_run}}},
      {"empty", always, make_none, {}},
      {"second", always, make_second, {}},
      {"skipped", if_none, make_first, {}},
  };
  // The start when the second generator makes `second`.
  auto start_with = [&](double second) {
    g_made.clear();
    g_applied.clear();
    g_second = second;
    return round_start(r, generators);
  };
  SECTION("a later candidate within kZeroTol below replaces the kept one") {
    const std::optional<Candidate> start = start_with(1.5 - 0.5 * kZeroTol);
    REQUIRE(start);
    CHECK(start->generator == "second");
    CHECK(start->improvers.empty());
    // The fourth applies only without a start; the first's second improver
    // only below 1.2, after the first raised it to 1.5.
    CHECK(g_made == std::vector<std::string>{"first", "none", "second"});
    CHECK(g_applied == std::vector<std::string>{"raise"});
  }
  SECTION("a lower one does not") {
    const std::optional<Candidate> start = start_with(1.5 - 2 * kZeroTol);
    REQUIRE(start);
    CHECK(start->generator == "first");
    CHECK(start->objective == Approx(1.5));
    CHECK(start->improvers == std::vector<std::string>{"raise"});
    CHECK(start->moves == MoveCounts{{"window", 2}});
  }
  SECTION("none made: no start") {
    const std::vector<StartGenerator> empty = {
        {"empty", always, make_none, {}}};
    CHECK_FALSE(round_start(r, empty));
  }
}

TEST_CASE("improved_from keeps the generator and adds the improver's moves",
          "[planner][start]") {
  Candidate from = fake("delivery_routes", 1);
  from.improvers = {"improve_exploration"};
  from.moves = {{"stretch", 1}, {"window", 3}};
  const Candidate next = improved_from(from, fake("", 2), "explore_windows",
                                       {{"window", 2}, {"beam", 1}});
  CHECK(next.generator == "delivery_routes");
  CHECK(next.objective == 2);
  CHECK(next.improvers ==
        std::vector<std::string>{"improve_exploration", "explore_windows"});
  CHECK(next.moves == MoveCounts{{"beam", 1}, {"stretch", 1}, {"window", 5}});
}

TEST_CASE("a round makes its exploration context and its bound once",
          "[planner][start]") {
  TinyRound t;
  {
    Round r(t.sc, t.sc.truth, t.omega, t.options, t.solver, nullptr);
    CHECK(r.explore_if_made() == nullptr);
    const ExploreContext& first = r.explore();
    CHECK(&r.explore() == &first);
    CHECK(r.explore_if_made() == &first);
    // The bound solves once (tiny-carry's bound is a solve), then is kept.
    (void)r.satisfaction_bound();
    const int calls = t.solver.calls;
    CHECK(calls > 0);
    (void)r.satisfaction_bound();
    CHECK(t.solver.calls == calls);
  }
  // Handed over: no solve at all.
  t.solver.calls = 0;
  const std::optional<double> known = 0.75;
  Round r(t.sc, t.sc.truth, t.omega, t.options, t.solver, &known);
  CHECK(r.satisfaction_bound() == known);
  CHECK(t.solver.calls == 0);
}

TEST_CASE("the default generators: the graph's start, then the routes",
          "[planner][start]") {
  std::vector<std::string> names;
  for (const StartGenerator& g : start_generators()) {
    std::string line = g.name;
    for (const StartImprover& i : g.improvers)
      line += std::string(" ") + i.name;
    names.push_back(line);
  }
  CHECK(names ==
        std::vector<std::string>{"graph explore",
                                 "delivery_routes explore earlier_starts"});
  // Without a start on the graph the graph's generator does not apply.
  TinyRound t;
  Round r(t.sc, t.sc.truth, t.omega, t.options, t.solver, nullptr);
  CHECK_FALSE(start_generators()[0].applies(r, nullptr));
}

TEST_CASE("the plan statistics say what made the start and the plan",
          "[planner][start]") {
  const std::set<std::string> generators = {"graph",
                                            "delivery_routes",
                                            "courier_routes",
                                            "waiting",
                                            "earlier_starts/delivery_routes",
                                            "earlier_starts/courier_routes"};
  const std::set<std::string> improvers = {"improve_exploration",
                                           "explore_windows", "explore_routes"};
  const Scenario sc = load_scenario(example("planetary.json"));
  for (const double weight : {0.0, 1.0}) {
    PlannerOptions o = planner_options(sc);
    o.encoder.alpha = 1;
    o.encoder.exploration_weight = weight;
    o.solver.threads = 1;
    const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), o);
    INFO("w = " << weight << ": " << r.plan.statistics.dump());
    const nlohmann::json& st = r.plan.statistics;
    REQUIRE(st.contains("start"));
    const nlohmann::json& start = st.at("start");
    REQUIRE(start.is_object());
    CHECK(generators.count(start.at("generator").get<std::string>()) == 1);
    long moves = 0;
    for (const auto& [name, n] : start.at("moves").items()) {
      CHECK(n.get<long>() > 0);
      moves += n.get<long>();
    }
    for (const auto& name : start.at("improvers"))
      CHECK(improvers.count(name.get<std::string>()) == 1);
    // An improver kept only what raised the objective: some move did.
    CHECK((start.at("improvers").empty() == (moves == 0)));
    if (weight == 0) CHECK(start.at("improvers").empty());
    if (weight == 1) CHECK_FALSE(start.at("improvers").empty());
    const std::string from = st.at("plan_from").get<std::string>();
    CHECK((from == "start" || from == "solver"));
    if (st.at("proven_by_start").get<bool>()) CHECK(from == "start");
  }
  // Without the constructive start the plan is the solver's.
  const Scenario tiny = load_scenario(example("tiny-carry.json"));
  PlannerOptions o = planner_options(tiny);
  o.heuristic_start = false;
  o.solver.threads = 1;
  const PlanningResult r = plan_round(tiny, tiny.truth, uniform_omega(tiny), o);
  REQUIRE(r.check.feasible);
  CHECK(r.plan.statistics.at("start").is_null());
  CHECK(r.plan.statistics.at("plan_from") == "solver");
}
