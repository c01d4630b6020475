#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "catlas/error.hpp"
#include "catlas/io.hpp"
#include "catlas/plan.hpp"
#include "temp_dir.hpp"

using namespace catlas;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

Plan sample() {
  Plan p;
  p.horizon = 4;
  p.status = "optimal";
  p.satisfaction = 0.83;
  p.exploration = 0.1 + 0.2;  // 0.30000000000000004 must survive
  p.objective = 1.2;
  RobotPlan r;
  r.id = "a.1";
  r.cls = "a";
  r.start = "q1";
  r.timeline = {PlanStep::at("q1"), PlanStep::edge("q1", "q46"),
                PlanStep::edge("q1", "q46"), PlanStep::at("q46"),
                PlanStep::at("q46")};
  r.carry = {Carry{0, "q1", "q46", {{"h1", 5}, {"h2", 2.5}}}};
  p.robots.push_back(r);
  RobotPlan b;
  b.id = "b.1";
  b.cls = "b";
  b.start = "q2";
  b.timeline.assign(5, PlanStep::at("q2"));
  p.robots.push_back(b);
  p.claims = {Claim{0, 3, 1.0}, Claim{1, 2, 1.0 / 3.0}};
  p.stocks["h1"]["q1"] = 10;
  p.stocks["h2"]["q1"] = 0.7;
  p.statistics = {{"rows", 120}, {"time_s", 0.25}};
  return p;
}

void require_equal(const Plan& a, const Plan& b) {
  CHECK(a.horizon == b.horizon);
  CHECK(a.status == b.status);
  CHECK(a.satisfaction == b.satisfaction);
  CHECK(a.exploration == b.exploration);
  CHECK(a.objective == b.objective);
  REQUIRE(a.robots.size() == b.robots.size());
  for (size_t i = 0; i < a.robots.size(); ++i) {
    const RobotPlan& x = a.robots[i];
    const RobotPlan& y = b.robots[i];
    CHECK(x.id == y.id);
    CHECK(x.cls == y.cls);
    CHECK(x.start == y.start);
    CHECK(x.timeline == y.timeline);
    REQUIRE(x.carry.size() == y.carry.size());
    for (size_t c = 0; c < x.carry.size(); ++c) {
      CHECK(x.carry[c].t == y.carry[c].t);
      CHECK(x.carry[c].from == y.carry[c].from);
      CHECK(x.carry[c].to == y.carry[c].to);
      CHECK(x.carry[c].amounts == y.carry[c].amounts);
    }
  }
  REQUIRE(a.claims.size() == b.claims.size());
  for (size_t c = 0; c < a.claims.size(); ++c) {
    CHECK(a.claims[c].task == b.claims[c].task);
    CHECK(a.claims[c].t == b.claims[c].t);
    CHECK(a.claims[c].credit == b.claims[c].credit);  // exact
  }
  CHECK(a.stocks == b.stocks);
  CHECK(a.statistics == b.statistics);
}

// The diagnostics (id, JSON path) plan_from_json reports for `text`.
std::vector<std::pair<std::string, std::string>> problems(
    const std::string& text) {
  try {
    plan_from_json(json::parse(text), "p.json");
  } catch (const InputError& e) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& d : e.diagnostics()) {
      CHECK(d.location.file == "p.json");
      out.emplace_back(d.id, d.location.json_path);
    }
    return out;
  }
  return {};
}

using Problems = std::vector<std::pair<std::string, std::string>>;

using catlas_test::TempDir;

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace

TEST_CASE("plan JSON round trip keeps every field exactly", "[plan]") {
  const Plan p = sample();
  const json j = to_json(p);
  require_equal(plan_from_json(j, "<memory>"), p);
  CHECK(to_json(plan_from_json(json::parse(j.dump()), "<text>")) == j);
}

TEST_CASE("a plan's gap without a relative gap is null and reads back",
          "[plan]") {
  // An unproven round whose objective is 0 below its bound has no relative
  // gap (docs/plan-format.md): the planner writes null, as result files do.
  Plan p = sample();
  p.statistics = {{"best_bound", 1.0}, {"gap", nullptr}, {"objective", 0.0}};
  TempDir dir;
  const std::string path = dir.file("plan.json");
  save_plan(p, path);
  CHECK_THAT(read_text_file(path), Catch::Contains("\"gap\": null"));
  const Plan back = load_plan(path);
  require_equal(back, p);
  CHECK(back.statistics.at("gap").is_null());
}

TEST_CASE("plan JSON layout follows the plan format", "[plan]") {
  const json j = to_json(sample());
  CHECK(j.at("robots").at(0).at("timeline").at(1) ==
        json::parse(R"({"edge": ["q1", "q46"]})"));
  CHECK(j.at("robots").at(0).at("timeline").at(0) == "q1");
  // Integral amounts are written as integers, others exactly.
  const json& amounts = j.at("robots").at(0).at("carry").at(0).at("amounts");
  CHECK(amounts.at("h1").is_number_integer());
  CHECK(amounts.dump() == R"({"h1":5,"h2":2.5})");
  CHECK(j.at("stocks").dump() == R"({"h1":{"q1":10},"h2":{"q1":0.7}})");
  CHECK(j.at("exploration").dump() == "0.30000000000000004");
  CHECK(j.at("robots").at(1).at("carry") == json::array());

  Plan minimal;
  const json m = to_json(minimal);
  CHECK_FALSE(m.contains("satisfaction"));
  CHECK_FALSE(m.contains("status"));
  const Plan back = plan_from_json(m, "<memory>");
  CHECK_FALSE(back.satisfaction.has_value());
  CHECK(back.robots.empty());
  CHECK(back.statistics == json::object());
}

TEST_CASE("malformed plans report ids and JSON paths", "[plan]") {
  CHECK(problems("[1, 2]") == Problems{{"plan.type", ""}});
  CHECK(problems(R"({"robots": []})") == Problems{{"plan.missing_key", ""}});
  CHECK(problems(R"({"horizon": "4", "robots": [], "colour": 1})") ==
        Problems{{"plan.unknown_key", "/colour"}, {"plan.type", "/horizon"}});
  CHECK(problems(R"({"horizon": 4.5, "robots": {}})") ==
        Problems{{"plan.type", "/horizon"}, {"plan.type", "/robots"}});
  const std::string robot_prefix =
      R"({"horizon": 3, "robots": [{"id": "a.1", "class": "a", "start": "q1", )";
  CHECK(problems(robot_prefix +
                 R"("timeline": ["q1", "q1", {"edge": ["q1"]}, 3, ""]}]})") ==
        Problems{{"plan.type", "/robots/0/timeline/2/edge"},
                 {"plan.type", "/robots/0/timeline/3"},
                 {"plan.value", "/robots/0/timeline/4"}});
  CHECK(problems(robot_prefix +
                 R"("timeline": [{"edge": ["q1", "q2"], "via": 1}, {}]}]})") ==
        Problems{{"plan.unknown_key", "/robots/0/timeline/0/via"},
                 {"plan.missing_key", "/robots/0/timeline/1"}});
  CHECK(problems(R"({"horizon": 3, "robots": [{"id": 1, "class": "a",
                     "timeline": [], "speed": 2}]})") ==
        Problems{{"plan.missing_key", "/robots/0"},
                 {"plan.unknown_key", "/robots/0/speed"},
                 {"plan.type", "/robots/0/id"}});
  CHECK(problems(robot_prefix + R"("timeline": [], "carry": [
                   {"t": 0, "from": "q1", "to": "q2", "amounts": {"h1": "5"}},
                   {"t": 0, "from": "q1", "amounts": []}]}]})") ==
        Problems{{"plan.type", "/robots/0/carry/0/amounts/h1"},
                 {"plan.missing_key", "/robots/0/carry/1"},
                 {"plan.type", "/robots/0/carry/1/amounts"}});
  CHECK(problems(R"({"horizon": 3, "robots": [],
                     "claims": [{"task": 0, "t": 1}, {"task": 0, "t": 1, "credit": true}],
                     "stocks": {"h1": {"q/1": "x"}}, "satisfaction": "high"})") ==
        Problems{{"plan.type", "/satisfaction"},
                 {"plan.missing_key", "/claims/0"},
                 {"plan.type", "/claims/1/credit"},
                 {"plan.type", "/stocks/h1/q~11"}});
  CHECK(problems(R"({"horizon": 3, "robots": [], "stocks": []})") ==
        Problems{{"plan.type", "/stocks"}});
}

TEST_CASE("plan files are saved atomically and read back", "[plan]") {
  TempDir dir;
  const std::string path = dir.file("plan.json");
  const Plan p = sample();
  save_plan(p, path);
  require_equal(load_plan(path), p);
  Plan q = p;
  q.horizon = 7;
  save_plan(q, path);  // overwrites
  CHECK(load_plan(path).horizon == 7);
  // Nothing but the plan is left in the directory.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 1);

  const std::string nowhere = dir.file("missing/plan.json");
  try {
    save_plan(p, nowhere);
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(e.id() == "io.write");
    CHECK(e.diagnostics()[0].location.file == nowhere);
    CHECK(std::string(e.what()).find(nowhere) != std::string::npos);
    // With the system's reason.
    CHECK(e.diagnostics()[0].message ==
          "cannot write the file: No such file or directory");
  }
  CHECK_FALSE(fs::exists(dir.path / "missing"));
}

TEST_CASE("plan files with bad JSON give line and column", "[plan]") {
  TempDir dir;
  const std::string path = dir.file("bad.json");
  write(path, "{\n  \"horizon\": 3,\n  \"robots\": [\n}\n");
  try {
    load_plan(path);
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(e.id() == "plan.json_syntax");
    CHECK(e.diagnostics()[0].location.file == path);
    CHECK(e.diagnostics()[0].location.line == 4);
    CHECK(e.diagnostics()[0].location.column == 1);
  }
  write(path, R"({"horizon": 3, "robots": [{"id": "a.1"}]})");
  try {
    load_plan(path);
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(e.id() == "plan.missing_key");
    CHECK(e.diagnostics()[0].location.json_path == "/robots/0");
    CHECK(e.diagnostics()[0].location.file == path);
  }
  try {
    load_plan(dir.file("absent.json"));
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(e.id() == "io.read");
  }
}
