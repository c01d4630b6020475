// Input limits and the defects that the JSON reader, the limits
// and the number checks fix: each test names the defect it guards.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "catlas/environment.hpp"
#include "catlas/error.hpp"
#include "catlas/io.hpp"
#include "catlas/limits.hpp"
#include "catlas/lomap.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/sweep.hpp"
#include "temp_dir.hpp"

using namespace catlas;
using catlas_test::TempDir;
using Json = nlohmann::ordered_json;

namespace {

// Sets limits for one test and restores the defaults afterwards.
struct LimitsScope {
  explicit LimitsScope(const InputLimits& limits) { set_input_limits(limits); }
  ~LimitsScope() { set_input_limits(InputLimits{}); }
  LimitsScope(const LimitsScope&) = delete;
  LimitsScope& operator=(const LimitsScope&) = delete;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t)
      .count();
}

/// How the time of `run(n)` grows from n = `small` to n = 10 · `small`: the
/// large run's seconds over the small run's (the best of three, so that a
/// pause of the machine does not shrink the divisor). About 10 for linear
/// work, 100 for quadratic; a load that slows both runs alike cancels out,
/// so no figure of a fast machine is assumed.
template <class Run>
double growth_of(Run run, int small) {
  double least = 1e300;
  for (int i = 0; i < 3; ++i) {
    const auto begin = std::chrono::steady_clock::now();
    run(small);
    least = std::min(least, seconds_since(begin));
  }
  const auto begin = std::chrono::steady_clock::now();
  run(10 * small);
  return seconds_since(begin) / std::max(least, 1e-6);
}

std::vector<Diagnostic> scenario_errors(const std::string& text) {
  try {
    parse_scenario(text, "s.json");
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  FAIL("expected an InputError");
  return {};
}

std::vector<Diagnostic> plan_errors(const std::string& text) {
  TempDir dir;
  const std::string path = dir.file("plan.json");
  std::ofstream(path) << text;
  try {
    load_plan(path);
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  FAIL("expected an InputError");
  return {};
}

// A line of `n` states q0 - q1 - ... with self-loops, one robot, a task at
// the end.
Json line_scenario(int n) {
  Json states = Json::array(), edges = Json::array();
  for (int i = 0; i < n; ++i) {
    const std::string q = "q" + std::to_string(i);
    Json s = {{"id", q}};
    if (i == n - 1) s["labels"] = {"goal"};
    states.push_back(s);
    edges.push_back({{"from", q}, {"to", q}, {"weight", 1}});
    if (i + 1 < n) {
      const std::string next = "q" + std::to_string(i + 1);
      edges.push_back({{"from", q}, {"to", next}, {"weight", 1}});
      edges.push_back({{"from", next}, {"to", q}, {"weight", 1}});
    }
  }
  return {
      {"environment", {{"states", states}, {"edges", edges}}},
      {"resources", Json::array()},
      {"classes", {{{"name", "a"}, {"capabilities", {"a"}}, {"capacity", 0}}}},
      {"robots", {{{"class", "a"}, {"start", "q0"}}}},
      {"specification", "F[0,4] T(1, goal, {(a,1)})"}};
}

}  // namespace

TEST_CASE("JSON nested 100,000 deep is refused before it is parsed",
          "[limits]") {
  // Was: 11 GB and 68 s for a scenario; a stack overflow for a plan file
  // (1,000,000 deep in its statistics).
  const auto begin = std::chrono::steady_clock::now();
  const std::string deep =
      "{\"name\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  const auto errors = scenario_errors(deep);
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "limit.json_depth");
  CHECK(errors[0].location.to_string() == "s.json:1:109");
  CHECK_THAT(errors[0].message, Catch::Contains("--max-json-depth"));
  const auto plan =
      plan_errors("{\"horizon\": 1, \"robots\": [], \"statistics\": " +
                  std::string(1000000, '[') + std::string(1000000, ']') + "}");
  REQUIRE(plan.size() == 1);
  CHECK(plan[0].id == "limit.json_depth");
  CHECK(plan[0].location.line == 1);
  CHECK(seconds_since(begin) < 5);

  // Brackets inside strings do not count; the limit can be raised.
  Json doc = line_scenario(3);
  doc["name"] = std::string(500, '[');
  CHECK_NOTHROW(parse_scenario(doc.dump(), "s.json"));
  const std::string nested =
      "{\"horizon\": 1, \"robots\": [], \"statistics\": " +
      std::string(150, '[') + std::string(150, ']') + "}";
  CHECK(plan_errors(nested)[0].id == "limit.json_depth");
  InputLimits deeper;
  deeper.max_json_depth = 200;
  const LimitsScope scope(deeper);
  TempDir dir;
  std::ofstream(dir.file("p.json")) << nested;
  CHECK_NOTHROW(load_plan(dir.file("p.json")));
}

TEST_CASE("numbers a double cannot hold are located errors", "[limits]") {
  // Was: an internal error (exit 4) for a plan file, no line:col for a
  // scenario.
  Json doc = line_scenario(3);
  const std::string text = doc.dump(1);
  const size_t at = text.find("\"weight\": 1");
  const std::string bad = text.substr(0, at) + "\"weight\": 1e999" +
                          text.substr(at + std::string("\"weight\": 1").size());
  const auto errors = scenario_errors(bad);
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "limit.number");
  CHECK(errors[0].location.line > 1);
  CHECK(errors[0].location.column > 1);
  CHECK_THAT(errors[0].message, Catch::Contains("1e999"));
  const auto plan = plan_errors("{\"horizon\": 1e999, \"robots\": []}");
  REQUIRE(plan.size() == 1);
  CHECK(plan[0].id == "limit.number");
  CHECK(plan[0].location.column == 13);
  try {
    parse_json_text("[1, -2e400]", "r.json", "render");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.id() == "limit.number");
    CHECK(e.diagnostics()[0].location.to_string() == "r.json:1:5");
  }
  // Underflow is zero, as for the parser; numbers in strings are text.
  CHECK(parse_json_text("[1e-999, \"1e999\"]", "r.json", "render")[0] == 0.0);
}

TEST_CASE("numbers beyond the solver's range are refused where they enter",
          "[limits]") {
  // Was: Clp asserting (SIGABRT) on a truth or stock of 1e308.
  Json doc = line_scenario(3);
  doc["resources"] = {{{
                           "name",
                           "h",
                       },
                       {"divisible", true}}};
  doc["truth"] = {{"h", {{"q1", 1e308}}}};
  doc["classes"][0]["capacity"] = 2e9;
  doc["belief"] = {{"prior_mean", -1.5e9}};
  auto errors = scenario_errors(doc.dump());
  REQUIRE(errors.size() == 3);
  for (const Diagnostic& d : errors) CHECK(d.id == "limit.number");
  CHECK(errors[0].location.json_path == "/classes/0/capacity");
  CHECK(errors[1].location.json_path == "/truth/h/q1");
  CHECK(errors[2].location.json_path == "/belief/prior_mean");
  CHECK_THAT(errors[1].message, Catch::Contains("1e+09"));
  // In the formula too.
  doc = line_scenario(3);
  doc["resources"] = {{{"name", "h"}, {"divisible", true}}};
  doc["specification"] = "F[0,4] T(1, goal, {(a,1)}, {(h,1e308)})";
  errors = scenario_errors(doc.dump());
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "formula.number");
  CHECK_THAT(errors[0].message, Catch::Contains("too large"));
  // Stocks and uncertainty maps.
  const Scenario sc = [] {
    Json d = line_scenario(3);
    d["resources"] = {{{"name", "h"}, {"divisible", true}}};
    return parse_scenario(d.dump(), "s.json");
  }();
  TempDir dir;
  std::ofstream(dir.file("stocks.json")) << R"({"h": {"q0": 1e10, "q1": 5}})";
  std::ofstream(dir.file("omega.json")) << R"({"q0": 1e300, "q1": 1})";
  for (const std::string file : {"stocks.json", "omega.json"}) try {
      if (file == "stocks.json")
        load_stocks(sc, dir.file(file));
      else
        load_omega(sc, dir.file(file));
      FAIL("no error for " + file);
    } catch (const InputError& e) {
      REQUIRE(e.diagnostics().size() == 1);
      CHECK(e.id() == "limit.number");
      CHECK(e.diagnostics()[0].location.json_path ==
            (file == "stocks.json" ? "/h/q0" : "/q0"));
    }
}

TEST_CASE("files larger than the limit are not read to their end", "[limits]") {
  // Was: /dev/zero as a scenario, LOMAP, plan or stocks file read forever.
  InputLimits small;
  small.max_file_bytes = 1 << 20;
  const LimitsScope scope(small);
  try {
    read_text_file("/dev/zero");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.id() == "limit.file_size");
    CHECK(e.diagnostics()[0].location.file == "/dev/zero");
    CHECK_THAT(e.what(),
               Catch::Contains("1 MiB") && Catch::Contains("--max-file-size"));
  }
  TempDir dir;
  std::ofstream(dir.file("big.json")) << std::string((1 << 20) + 1, ' ');
  std::ofstream(dir.file("fits.json")) << std::string(1 << 20, ' ');
  CHECK_THROWS_AS(load_plan(dir.file("big.json")), InputError);
  CHECK(read_text_file(dir.file("fits.json")).size() == (1u << 20));
}

TEST_CASE("states, robots and the horizon have limits", "[limits]") {
  // Was: 1,000 robot entries of count 100,000 grew past 2.6 GB; a horizon of
  // 10^9 was valid, then bad_alloc in plan and check.
  Json doc = line_scenario(5);
  doc["robots"] = Json::array();
  for (int i = 0; i < 1000; ++i)
    doc["robots"].push_back(
        {{"class", "a"}, {"start", "q0"}, {"count", 100000}});
  doc["specification"] = "F[0,1000000000] T(1, goal, {(a,1)})";
  const auto begin = std::chrono::steady_clock::now();
  auto errors = scenario_errors(doc.dump());
  CHECK(seconds_since(begin) < 2);
  REQUIRE(errors.size() == 2);
  CHECK(errors[0].id == "limit.robots");
  CHECK(errors[0].location.json_path == "/robots");
  CHECK_THAT(errors[0].message, Catch::Contains("100000000 robots") &&
                                    Catch::Contains("--max-robots"));
  CHECK(errors[1].id == "limit.horizon");
  CHECK(errors[1].location.json_path == "/specification");
  CHECK_THAT(errors[1].message,
             Catch::Contains("1000000001") && Catch::Contains("--max-horizon"));

  InputLimits few;
  few.max_states = 4;
  few.max_robots = 3;
  few.max_horizon = 10;
  const LimitsScope scope(few);
  doc = line_scenario(5);
  doc["robots"][0]["count"] = 4;
  errors = scenario_errors(doc.dump());
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "limit.states");
  CHECK(errors[0].location.json_path == "/environment/states");
  doc = line_scenario(4);
  doc["robots"][0]["count"] = 4;
  doc["specification"] = "F[0,10] T(1, goal, {(a,1)})";
  errors = scenario_errors(doc.dump());
  REQUIRE(errors.size() == 2);
  CHECK(errors[0].id == "limit.robots");
  CHECK(errors[1].id == "limit.horizon");
  doc["environment"] = {{"grid", {{"rows", 3}, {"cols", 2}}}};
  doc["robots"] = {{{"class", "a"}, {"start", "r0c0"}}};
  doc["specification"] = "true";
  errors = scenario_errors(doc.dump());
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "limit.states");
  doc["environment"]["grid"]["blocked"] = {{2, 0}, {2, 1}};
  CHECK_NOTHROW(parse_scenario(doc.dump(), "s.json"));
}

TEST_CASE("edge weights are at most kMaxEdgeWeight", "[limits]") {
  // Was: an edge of weight 2147483647 accepted by validate crashed plan.
  Json doc = line_scenario(3);
  doc["environment"]["edges"][1]["weight"] = 2147483647;
  auto errors = scenario_errors(doc.dump());
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "scenario.weight");
  CHECK_THAT(errors[0].message, Catch::Contains("at most 1000000"));
  doc["environment"]["edges"][1]["weight"] = kMaxEdgeWeight;
  CHECK_NOTHROW(parse_scenario(doc.dump(), "s.json"));
  // Shortest paths longer than kMaxTravelTime count as unreachable (no int
  // overflow): 1100 edges of weight 1e6.
  std::vector<State> states(1101);
  std::vector<Edge> edges;
  for (int i = 0; i < 1101; ++i) states[i].id = "q" + std::to_string(i);
  for (int i = 0; i < 1100; ++i) edges.push_back({i, i + 1, kMaxEdgeWeight});
  const Environment env(states, edges);
  const std::vector<int> t = shortest_times(env, {0});
  CHECK(t[1000] == 1000 * kMaxEdgeWeight);
  CHECK(t[1100] == -1);
}

TEST_CASE("unknown names in bulk stay fast", "[limits]") {
  // Was: 240 s for 20,000 unknown state names (a did-you-mean against every
  // state for every error).
  const auto with_unknown = [](int n) {
    Json doc = line_scenario(n);
    for (int i = 0; i < n; ++i)
      doc["environment"]["edges"].push_back(
          {{"from", "x" + std::to_string(i)}, {"to", "q1"}, {"weight", 1}});
    return doc.dump();
  };
  const std::string small = with_unknown(2000), large = with_unknown(20000);
  // Linear, not quadratic, in the number of names (timed against itself).
  CHECK(growth_of([&](int n) { scenario_errors(n == 2000 ? small : large); },
                  2000) < 40);
  const auto errors = scenario_errors(large);
  REQUIRE(errors.size() == 20000);
  CHECK(errors[0].id == "scenario.unknown_state");
  CHECK_THAT(errors[0].message, Catch::Contains("did you mean 'q0'?"));
  // Suggestions stop once the document's budget is spent.
  CHECK(errors.back().message == "unknown state 'x19999'");
}

TEST_CASE("growth_of tells quadratic work from linear work", "[limits]") {
  // The linear-time tests beside this one would not catch a quadratic step
  // otherwise.
  volatile unsigned sink = 0;
  const auto linear = [&](int n) {
    for (int i = 0; i < 1000 * n; ++i) sink = sink + static_cast<unsigned>(i);
  };
  const auto quadratic = [&](int n) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) sink = sink + static_cast<unsigned>(i ^ j);
  };
  // Release: about 10 and 100. The sanitizer build measured 9 and 36-46 (not
  // explained), so the bound of 40 of those tests catches a quadratic step
  // in the Release stage; here both builds must tell the two apart.
  const double linear_growth = growth_of(linear, 3000);
  CHECK(linear_growth < 40);
  CHECK(growth_of(quadratic, 3000) > 2 * linear_growth);
}

TEST_CASE("a 100,000-state line validates in linear time", "[limits]") {
  // Was: over 60 s (each edge looked its states up in a list).
  const std::string small = line_scenario(10000).dump();
  const std::string large = line_scenario(100000).dump();
  // Timed against itself: 10 times the states, about 10 times the time
  // (a lookup in a list made it 100 times).
  CHECK(growth_of(
            [&](int n) {
              parse_scenario(n == 10000 ? small : large, "line.json");
            },
            10000) < 40);
  const Scenario sc = parse_scenario(large, "line.json");
  CHECK(sc.env.num_states() == 100000);
  CHECK(sc.env.num_edges() == 299998);
}

TEST_CASE("diagnostics stay on one line", "[limits]") {
  // Was: a key holding a newline broke the one-line diagnostic.
  Json doc = line_scenario(3);
  doc["environment"]["state\ns"] = 1;
  const auto errors = scenario_errors(doc.dump());
  REQUIRE(!errors.empty());
  const std::string line = errors[0].to_string();
  CHECK(line.find('\n') == std::string::npos);
  CHECK_THAT(line, Catch::Contains("/environment/state\\ns") &&
                       Catch::Contains("'state\\ns'"));
  CHECK(errors[0].location.json_path == "/environment/state\ns");
  const Diagnostic d{"x.y", {"f\x1b.json", 0, 0, {}}, "a\tb\rc\x7f", {}};
  CHECK(d.to_string() == "f\\u001b.json: a\\tb\\rc\\u007f [x.y]");
}

TEST_CASE("keys given twice are reported in every file kind", "[limits]") {
  auto plan = plan_errors(R"({"horizon": 1, "robots": [], "horizon": 2})");
  REQUIRE(plan.size() == 1);
  CHECK(plan[0].id == "plan.duplicate_key");
  CHECK(plan[0].location.json_path == "/horizon");
  const Scenario sc = parse_scenario(line_scenario(3).dump(), "s.json");
  TempDir dir;
  std::ofstream(dir.file("omega.json")) << R"({"q0": 1, "q1": 2, "q0": 3})";
  try {
    load_omega(sc, dir.file("omega.json"));
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.id() == "omega.duplicate_key");
    CHECK(e.diagnostics()[0].location.json_path == "/q0");
  }
}

TEST_CASE("stocks and uncertainty maps suggest names", "[limits]") {
  Json doc = line_scenario(3);
  doc["resources"] = {{{"name", "fuel"}, {"divisible", true}}};
  const Scenario sc = parse_scenario(doc.dump(), "s.json");
  TempDir dir;
  std::ofstream(dir.file("stocks.json"))
      << R"({"fuell": {"q1": 1}, "fuel": {"q9": 1}})";
  try {
    load_stocks(sc, dir.file("stocks.json"));
    FAIL("no error");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 2);
    CHECK(e.diagnostics()[0].message ==
          "unknown resource \"fuell\"; did you mean \"fuel\"?");
    CHECK(e.diagnostics()[1].id == "stocks.unknown_state");
    CHECK(e.diagnostics()[1].location.json_path == "/fuel/q9");
  }
}

TEST_CASE("a plan's declared stocks are located in its file", "[limits]") {
  // Was: a bad stocks entry of a plan file reported without the file name.
  Json doc = line_scenario(3);
  doc["resources"] = {{{"name", "h"}, {"divisible", true}}};
  const Scenario sc = parse_scenario(doc.dump(), "s.json");
  TempDir dir;
  std::ofstream(dir.file("plan.json"))
      << R"({"horizon": 5, "robots": [], "stocks": {"h": {"q/1": 1}}})";
  const Plan plan = load_plan(dir.file("plan.json"));
  try {
    declared_stocks(sc, plan);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.id() == "plan.stocks");
    CHECK(e.diagnostics()[0].location.to_string() ==
          dir.file("plan.json") + " /stocks/h/q~11");
  }
}

TEST_CASE("the model-size estimate bounds the model and is checked",
          "[limits]") {
  const Scenario sc =
      parse_scenario(scalability_scenario(6, 2, 0).dump(), "grid.json");
  const ModelSizeEstimate m = estimate_model_size(sc);
  PlannerOptions o;
  o.encoder.alpha = 1;
  o.solver.time_limit_s = 10;
  const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), o);
  CHECK(m.columns >= r.variables);
  CHECK(m.rows >= r.rows);
  CHECK(m.bytes > m.columns * 100);
  CHECK_NOTHROW(check_model_size(sc));
  CHECK_NOTHROW(check_monitor_size(sc));
  InputLimits tight;
  tight.max_memory_bytes = 16 << 20;
  const LimitsScope scope(tight);
  try {
    check_model_size(sc);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.id() == "limit.memory");
    CHECK(e.diagnostics()[0].location.file == "grid.json");
    CHECK_THAT(e.what(), Catch::Contains("--max-memory"));
  }
  CHECK_THROWS_AS(check_monitor_size(sc), InputError);
  // The estimate grows with the horizon, states and robots' classes.
  const Scenario longer =
      parse_scenario(scalability_scenario(8, 2, 0).dump(), "grid.json");
  CHECK(estimate_model_size(longer).bytes > m.bytes);
  CHECK(default_memory_limit() >= double(1 << 30) / 2);
}

TEST_CASE("a claim at the largest int is a violation, not a crash",
          "[limits]") {
  // Was: SIGSEGV in check (t + d overflowed).
  const Scenario sc = parse_scenario(line_scenario(3).dump(), "s.json");
  Plan plan;
  plan.horizon = sc.horizon;
  RobotPlan rp{"a.1", "a", "q0", {}, {}};
  for (int k = 0; k <= sc.horizon; ++k)
    rp.timeline.push_back(PlanStep::at("q0"));
  plan.robots.push_back(rp);
  plan.claims.push_back({0, 2147483647, 1});
  const MonitorReport r = monitor_plan(sc, plan, sc.truth);
  REQUIRE(r.violations.size() == 1);
  CHECK(r.violations[0].id == "monitor.claim_time");
  CHECK_THAT(r.violations[0].message, Catch::Contains("2147483648"));
}

TEST_CASE("LOMAP files cannot make the reader repeat work", "[limits]") {
  // Found while writing the fuzz targets: a node with 50,000 labels took
  // 16 s (each label looked up in a list), and an 85 kB file whose 3,000
  // nodes alias one 3,000-label list ran for minutes.
  const auto many_labels = [](int n) {
    std::string labels;
    for (int i = 0; i < n; ++i)
      labels += (i ? ", l" : "l") + std::to_string(i) + ": null";
    return "graph:\n  nodes:\n    q1: {prop: !!set {" + labels +
           "}}\n  edges: [[q1, q1]]\n";
  };
  const std::string few = many_labels(5000), many = many_labels(50000);
  // Timed against itself: 10 times the labels, about 10 times the time (a
  // lookup in a list made it 100 times).
  CHECK(growth_of(
            [&](int n) { parse_lomap(n == 5000 ? few : many, "many.yaml"); },
            5000) < 40);
  const Environment env = parse_lomap(many, "many.yaml");
  CHECK(env.state(0).labels.size() == 50000);
  CHECK(env.labels().size() == 50000);

  // n nodes aliasing one list of n labels: refused, and the refusal reads
  // the file once (growth from 300 to 3,000 nodes, each alias 10 times
  // longer too, linear in the file's size, not in the n^2 labels the
  // aliases would expand to).
  const auto aliased = [](int n) {
    std::string list, nodes;
    for (int i = 0; i < n; ++i) {
      list += (i ? ", l" : "l") + std::to_string(i);
      nodes += "    q" + std::to_string(i) + ": {prop: *p}\n";
    }
    return "labels: &p [" + list + "]\ngraph:\n  nodes:\n" + nodes +
           "  edges: [[q0, q0]]\n";
  };
  const std::string small_alias = aliased(300), large_alias = aliased(3000);
  const auto refuse = [](const std::string& text) {
    try {
      parse_lomap(text, "alias.yaml");
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK(e.id() == "lomap.aliases");
      CHECK(e.diagnostics()[0].location.line > 0);
    }
  };
  refuse(large_alias);
  CHECK(growth_of([&](int n) { refuse(n == 300 ? small_alias : large_alias); },
                  300) < 40);
  // A few aliases are fine.
  CHECK_NOTHROW(
      parse_lomap("props: &p [red, blue]\ngraph:\n  nodes:\n    a: {prop: *p}\n"
                  "    b: {prop: *p}\n  edges: [[a, b], [b, a]]\n",
                  "ok.yaml"));
}

TEST_CASE("per-resource arrays must fit in memory", "[limits]") {
  // Found while writing the fuzz targets: a short scenario with 1,000
  // resources on a 1000 x 1000 grid asked for an 8 GB truth matrix.
  Json doc = line_scenario(3);
  doc["environment"] = {{"grid", {{"rows", 1000}, {"cols", 1000}}}};
  doc["robots"] = {{{"class", "a"}, {"start", "r0c0"}}};
  doc["specification"] = "true";
  doc["resources"] = Json::array();
  for (int h = 0; h < 1000; ++h)
    doc["resources"].push_back(
        {{"name", "h" + std::to_string(h)}, {"divisible", true}});
  InputLimits small;
  small.max_memory_bytes = 1 << 30;
  const LimitsScope scope(small);
  const auto errors = scenario_errors(doc.dump());
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].id == "limit.memory");
  CHECK(errors[0].location.json_path == "/resources");
  CHECK_THAT(errors[0].message,
             Catch::Contains("7629 MiB") && Catch::Contains("--max-memory"));
}
