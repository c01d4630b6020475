// The table of user settings (catlas/settings.hpp): one record per setting,
// and the readers, structs, journal and provenance built on it.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "catlas/limits.hpp"
#include "catlas/loop.hpp"
#include "catlas/scenario.hpp"
#include "catlas/settings.hpp"

using namespace catlas;
using Json = nlohmann::json;

namespace {

// A small valid scenario without loop or solver settings.
Json bare() {
  return Json::parse(R"J({
    "environment": {
      "states": [{"id": "q1"}, {"id": "q2", "labels": ["goal"]}],
      "edges": [{"from": "q1", "to": "q1", "weight": 1},
                {"from": "q1", "to": "q2", "weight": 1},
                {"from": "q2", "to": "q2", "weight": 1}]
    },
    "resources": [],
    "classes": [{"name": "a", "capabilities": ["a"], "capacity": 1}],
    "robots": [{"class": "a", "start": "q1"}],
    "specification": "F[0,2] T(1, goal, {(a,1)})"
  })J");
}

// The problems of a scenario that must be refused.
std::vector<Diagnostic> problems(const Json& doc) {
  try {
    parse_scenario(doc.dump(), "s.json");
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

// A scenario document with one setting given (its scenario key).
Json with_setting(const SettingRecord& s, const Json& value) {
  Json doc = bare();
  const size_t dot = s.scenario_key.find('.');
  doc[s.scenario_key.substr(0, dot)][s.scenario_key.substr(dot + 1)] = value;
  return doc;
}

}  // namespace

TEST_CASE("the table holds every setting once", "[settings]") {
  const auto& table = user_settings();
  REQUIRE(table.size() == static_cast<size_t>(Setting::kMaxMemory) + 1);
  std::set<std::string> names, keys, flags, keywords;
  for (size_t i = 0; i < table.size(); ++i) {
    const SettingRecord& s = table[i];
    INFO(s.name);
    CHECK(static_cast<size_t>(s.id) == i);
    CHECK(&setting_record(s.id) == &s);
    CHECK(find_setting(s.name) == &s);
    CHECK(names.insert(s.name).second);
    if (!s.scenario_key.empty()) CHECK(keys.insert(s.scenario_key).second);
    if (!s.flag.empty()) CHECK(flags.insert(s.flag).second);
    if (!s.python.empty()) CHECK(keywords.insert(s.python).second);
    CHECK(!s.help.empty());
    CHECK(!s.commands.empty());
    // Every default is a value of its setting (or none, said in words).
    if (s.default_value.is_null())
      CHECK(!s.default_text.empty());
    else
      CHECK(s.check(s.default_value) == "");
    for (const CommandDefault& d : s.command_defaults) {
      CHECK(s.in(d.command));
      CHECK(!d.text.empty());  // --help says why it differs
      if (!d.value.is_null()) CHECK(s.check(d.value) == "");
    }
  }
  CHECK(find_setting("no_such_setting") == nullptr);
  // Where front ends differ on purpose, the table says so.
  CHECK(setting_record(Setting::kRepair).default_for("run") == true);
  CHECK(setting_record(Setting::kRepair).default_for("sweep") == false);
  CHECK(setting_record(Setting::kIsolate).default_for("sweep") == false);
  CHECK(setting_record(Setting::kAlpha).default_for("plan") == 0.0);
  CHECK(setting_record(Setting::kAlpha).default_for("run") == 1.0);
}

TEST_CASE("a setting's check refuses values outside its range", "[settings]") {
  const SettingRecord& risk = setting_record(Setting::kRisk);
  CHECK(risk.check(0.0) == "");
  CHECK(risk.check(0.49) == "");
  CHECK(risk.check(0.5) == "expected a risk level >= 0 and < 0.5");
  CHECK(risk.check(-1e-9) != "");
  CHECK(risk.check("0.1") == "expected a number");
  const SettingRecord& time = setting_record(Setting::kTimeLimit);
  CHECK(time.check(0.0) == "expected a number > 0");
  CHECK(time.check(2e9) != "");
  CHECK(time.check(std::numeric_limits<double>::infinity()) != "");
  const SettingRecord& threads = setting_record(Setting::kThreads);
  CHECK(threads.check(1024) == "");
  CHECK(threads.check(1025) == "expected an integer >= 1 and <= 1024");
  CHECK(threads.check(2.5) == "expected an integer");
  const SettingRecord& seed = setting_record(Setting::kSeed);
  CHECK(seed.check(18446744073709551615ull) == "");
  CHECK(seed.check(-1) != "");
  CHECK(setting_record(Setting::kRepair).check(1) == "expected true or false");
}

TEST_CASE("the typed structs take their defaults from the table",
          "[settings]") {
  auto number = [](Setting id) { return setting_default(id); };
  const LoopSettings loop;
  CHECK(loop.alpha == number(Setting::kAlpha));
  CHECK(loop.decay == number(Setting::kDecay));
  CHECK(loop.max_iterations == number(Setting::kMaxIterations));
  CHECK(loop.patience == number(Setting::kPatience));
  CHECK(loop.tolerance == number(Setting::kTolerance));
  CHECK(loop.seed == number(Setting::kSeed));
  CHECK(loop.exploration_weight == number(Setting::kExplorationWeight));
  CHECK(loop.risk == number(Setting::kRisk));
  const SolverSettings solver;
  CHECK(solver.time_limit_s == number(Setting::kTimeLimit));
  CHECK(solver.mip_gap == number(Setting::kGap));
  CHECK(solver.threads == number(Setting::kThreads));
  CHECK(solver.isolate == (number(Setting::kIsolate) != 0));
  const InputLimits limits;
  CHECK(limits.max_file_bytes == number(Setting::kMaxFileSize) * (1 << 20));
  CHECK(limits.max_json_depth == number(Setting::kMaxJsonDepth));
  CHECK(limits.max_horizon == number(Setting::kMaxHorizon));
  CHECK(limits.max_states == number(Setting::kMaxStates));
  CHECK(limits.max_robots == number(Setting::kMaxRobots));
  CHECK(limits.max_memory_bytes == 0);  // half the physical memory
}

TEST_CASE("the scenario reader reads the table's settings", "[settings]") {
  // A scenario without settings has the table's defaults, each a default.
  const Scenario sc = parse_scenario(bare().dump(), "s.json");
  CHECK(sc.given_settings.empty());
  const SettingValues run = settings_in_force(sc, "run", {});
  for (const SettingRecord& s : user_settings()) {
    INFO(s.name);
    CHECK(run.count(s.id) == (s.in("run") ? 1u : 0u));
    if (!s.in("run")) continue;
    CHECK(run.at(s.id).value == s.default_for("run"));
    CHECK(run.at(s.id).source == SettingSource::kDefault);
    if (!s.scenario_key.empty())
      CHECK(scenario_setting(sc, s.id) == s.default_value);
  }
  // Every setting a scenario holds is read, within the table's range, and
  // said to come from the scenario.
  for (const SettingRecord& s : user_settings()) {
    if (s.scenario_key.empty()) continue;
    INFO(s.scenario_key);
    Json value;
    switch (s.type) {
      case SettingType::kSwitch:
      case SettingType::kFlag:
        value = !s.default_value.get<bool>();
        break;
      case SettingType::kInteger:
      case SettingType::kSeed:
        value = static_cast<long long>(s.lo) + 3;
        break;
      case SettingType::kNumber:
        value = s.lo + 0.125;
        break;
    }
    const Scenario given = parse_scenario(with_setting(s, value).dump(), "s");
    CHECK(scenario_setting(given, s.id) == value);
    const SettingValues in_force = settings_in_force(given, "run", {});
    CHECK(in_force.at(s.id).value == value);
    CHECK(in_force.at(s.id).source == SettingSource::kScenario);
    // An option overrides it.
    SettingValues option;
    option[s.id] = {s.default_value, SettingSource::kOption};
    CHECK(settings_in_force(given, "run", option).at(s.id).source ==
          SettingSource::kOption);
    // Just outside the range: refused at its key.
    if (s.type == SettingType::kNumber || s.type == SettingType::kInteger) {
      const Json below =
          s.type == SettingType::kInteger ? Json(s.lo - 1) : Json(s.lo - 1e-3);
      const std::vector<Diagnostic> found = problems(with_setting(s, below));
      REQUIRE(found.size() == 1);
      CHECK(found[0].id == "scenario.range");
      CHECK(found[0].location.json_path ==
            "/" + s.scenario_key.substr(0, s.scenario_key.find('.')) + "/" +
                s.scenario_key.substr(s.scenario_key.find('.') + 1));
    }
  }
  // The upper bounds too: a risk of 0.5, 1025 threads, a decay above 1.
  CHECK(problems(with_setting(setting_record(Setting::kRisk), 0.5)).size() ==
        1);
  CHECK(
      problems(with_setting(setting_record(Setting::kThreads), 1025)).size() ==
      1);
  CHECK(problems(with_setting(setting_record(Setting::kDecay), 1.5)).size() ==
        1);
}

TEST_CASE("the scenario schema states the table's ranges", "[settings]") {
  const nlohmann::ordered_json schema = scenario_schema();
  for (const SettingRecord& s : user_settings()) {
    if (s.scenario_key.empty()) continue;
    INFO(s.scenario_key);
    const size_t dot = s.scenario_key.find('.');
    const auto& section =
        schema["properties"][s.scenario_key.substr(0, dot)]["properties"];
    const std::string key = s.scenario_key.substr(dot + 1);
    REQUIRE(section.contains(key));
    const auto& member = section[key];
    if (s.type == SettingType::kNumber || s.type == SettingType::kInteger) {
      CHECK(member[s.lo_open ? "exclusiveMinimum" : "minimum"] == s.lo);
      if (s.hi_open) CHECK(member["exclusiveMaximum"] == s.hi);
    }
    CHECK(member["description"].get<std::string>().find(s.help) == 0);
  }
}

TEST_CASE("loop options and a round's options are fed by the table",
          "[settings]") {
  const Scenario sc = parse_scenario(bare().dump(), "s.json");
  SettingValues given;
  given[Setting::kTimeLimit] = {7.5, SettingSource::kOption};
  given[Setting::kDecay] = {0.5, SettingSource::kOption};
  given[Setting::kRepair] = {false, SettingSource::kOption};
  given[Setting::kSeed] = {42ull, SettingSource::kOption};
  given[Setting::kMaxStates] = {99, SettingSource::kOption};  // not a loop's
  SettingValues in_force;
  const LoopOptions lo = loop_options(sc, "run", given, &in_force);
  CHECK(lo.planner.solver.time_limit_s == 7.5);
  CHECK(lo.settings.decay == 0.5);
  CHECK(!lo.repair);
  CHECK(lo.settings.seed == 42);
  CHECK(in_force.at(Setting::kDecay).source == SettingSource::kOption);
  CHECK(in_force.at(Setting::kPatience).source == SettingSource::kDefault);
  CHECK(in_force.at(Setting::kMaxStates).value == 99);
  // plan's own defaults: α 0 and ε 0, whatever the scenario's loop says.
  Json doc = bare();
  doc["loop"] = {{"alpha", 0.7}, {"risk", 0.2}, {"exploration_weight", 0.01}};
  const Scenario with_loop = parse_scenario(doc.dump(), "s.json");
  const SettingValues plan = settings_in_force(with_loop, "plan", {});
  CHECK(plan.at(Setting::kAlpha).value == 0.0);
  CHECK(plan.at(Setting::kRisk).value == 0.0);
  CHECK(plan.at(Setting::kExplorationWeight).value == 0.01);
  CHECK(plan.at(Setting::kExplorationWeight).source ==
        SettingSource::kScenario);
  CHECK(plan.count(Setting::kDecay) == 0);  // not a setting of plan
  PlannerOptions po = planner_options(with_loop);
  apply_settings(plan, po);
  CHECK(po.encoder.alpha == 0.0);
  CHECK(po.encoder.exploration_weight == 0.01);
}

TEST_CASE("the search switches reach the planner of every front end",
          "[settings]") {
  // At their defaults: on, as the planner's own defaults.
  const Scenario plain = parse_scenario(bare().dump(), "s.json");
  PlannerOptions po = planner_options(plain);
  CHECK(po.heuristic_start);
  CHECK(po.until_cases);
  CHECK(po.until_whole_search);
  // The scenario's solver section turns them off, for plan and run alike.
  Json doc = bare();
  doc["solver"] = {
      {"heuristic", false}, {"until_cases", false}, {"until_search", false}};
  const Scenario off = parse_scenario(doc.dump(), "s.json");
  for (const char* command : {"plan", "run", "sweep"}) {
    INFO(command);
    const SettingValues values = settings_in_force(off, command, {});
    CHECK(values.at(Setting::kUntilCases).source == SettingSource::kScenario);
    CHECK(values.at(Setting::kHeuristic).value == false);
    if (std::string(command) == "sweep") continue;  // its workers apply them
    po = planner_options(off);
    apply_settings(values, po);
    CHECK(!po.heuristic_start);
    CHECK(!po.until_cases);
    CHECK(!po.until_whole_search);
  }
  // An option overrides the scenario's value, for one switch only.
  SettingValues given;
  given[Setting::kUntilCases] = {true, SettingSource::kOption};
  const LoopOptions lo = loop_options(off, "run", given, nullptr);
  CHECK(lo.planner.until_cases);
  CHECK(!lo.planner.heuristic_start);
  CHECK(!lo.planner.until_whole_search);
  // Not a boolean: a located error of the scenario reader.
  doc["solver"] = {{"until_search", "no"}};
  const auto d = problems(doc);
  REQUIRE(!d.empty());
  CHECK(d[0].location.json_path == "/solver/until_search");
}

TEST_CASE("the journal keeps the run's settings and refuses bad ones",
          "[settings]") {
  const Scenario sc = parse_scenario(bare().dump(), "s.json");
  LoopOptions lo = loop_options(sc);
  lo.settings.patience = 5;
  lo.planner.solver.mip_gap = 0.01;
  lo.repair = false;
  lo.oracle = true;
  lo.planner.until_cases = false;
  const Json saved = loop_settings_to_json(lo);
  // The names the journal had before the table, one per setting of run
  // that the loop options hold, the search switches and the solver backend.
  CHECK(saved.size() == 18);
  for (const char* name :
       {"seed", "max_iterations", "alpha", "decay", "patience", "tolerance",
        "exploration_weight", "risk", "time_limit_s", "mip_gap", "threads",
        "isolate", "heuristic", "until_cases", "until_search", "repair",
        "oracle", "backend"})
    CHECK(saved.contains(name));
  CHECK(saved["until_cases"] == false);
  LoopOptions back = loop_options(sc);
  apply_loop_settings(saved, "r.json", back);
  CHECK(loop_settings_to_json(back) == saved);
  Json bad = saved;
  bad["patience"] = 0;
  try {
    apply_loop_settings(bad, "r.json", back);
    FAIL("expected resume.settings");
  } catch (const InputError& e) {
    CHECK(e.diagnostics()[0].id == "resume.settings");
    CHECK(e.diagnostics()[0].location.json_path == "/resume/settings/patience");
  }
  bad = saved;
  bad.erase("risk");
  CHECK_THROWS_AS(apply_loop_settings(bad, "r.json", back), InputError);
  bad = saved;
  bad["backend"] = "glpk";
  try {
    apply_loop_settings(bad, "r.json", back);
    FAIL("expected resume.settings");
  } catch (const InputError& e) {
    CHECK(e.diagnostics()[0].location.json_path == "/resume/settings/backend");
  }
  // A journal written before the backend was a setting runs on CBC.
  bad = saved;
  bad.erase("backend");
  back.planner.solver.backend = "cbc-program";
  apply_loop_settings(bad, "r.json", back);
  CHECK(back.planner.solver.backend == "cbc");
  // One written before the search switches ran with them on.
  bad = saved;
  for (const char* name : {"heuristic", "until_cases", "until_search"})
    bad.erase(name);
  back.planner.heuristic_start = false;
  back.planner.until_cases = false;
  back.planner.until_whole_search = false;
  apply_loop_settings(bad, "r.json", back);
  CHECK(back.planner.heuristic_start);
  CHECK(back.planner.until_cases);
  CHECK(back.planner.until_whole_search);
  // Not a switch: refused with its path.
  bad = saved;
  bad["heuristic"] = 1;
  try {
    apply_loop_settings(bad, "r.json", back);
    FAIL("expected resume.settings");
  } catch (const InputError& e) {
    CHECK(e.diagnostics()[0].location.json_path ==
          "/resume/settings/heuristic");
  }
}

TEST_CASE("provenance: version, scenario and the settings with sources",
          "[settings]") {
  SettingValues values;
  values[Setting::kRepair] = {false, SettingSource::kOption};
  values[Setting::kTimeLimit] = {60.0, SettingSource::kScenario};
  Provenance p;
  p.command = "run";
  p.scenario_file = "x.json";
  p.scenario_hash = "fnv1a64:0";
  p.settings = values;
  const Json j = provenance_to_json(p);
  CHECK(j["catlas"] == version());
  CHECK(std::string(version()).find('.') != std::string::npos);
  CHECK(j["command"] == "run");
  CHECK(j["scenario"] == Json{{"file", "x.json"}, {"hash", "fnv1a64:0"}});
  CHECK(j["settings"] ==
        Json{{"repair", {{"value", false}, {"source", "option"}}},
             {"time_limit_s", {{"value", 60.0}, {"source", "scenario"}}}});
}

TEST_CASE("a round cut by time says so", "[settings]") {
  CHECK(round_stopped_by("optimal", Json::object()) == "");
  CHECK(round_stopped_by("infeasible", Json::object()) == "");
  CHECK(round_stopped_by("solver_failed", Json::object()) == "");
  CHECK(round_stopped_by("feasible", Json::object()) == "time_limit");
  CHECK(round_stopped_by("no_solution", Json::object()) == "time_limit");
  CHECK(round_stopped_by("optimal", Json{{"margin_skipped", true}}) ==
        "time_limit");
  // The planner's word on its searches: at a work budget (the same on every
  // machine), or cut by the time limit's safety net.
  CHECK(round_stopped_by("optimal", Json{{"stopped_by", "work"}}) == "work");
  CHECK(round_stopped_by("optimal", Json{{"stopped_by", "time_limit"}}) ==
        "time_limit");
  // Short of a proof at the node budget of a repair round's exact solve,
  // its searches' word is kept; without a word, short of a proof is by time.
  CHECK(round_stopped_by("feasible", Json{{"stopped_by", "work"}}) == "work");
  CHECK(round_stopped_by("no_solution", Json{{"stopped_by", "work"}}) ==
        "work");
  CHECK(round_stopped_by("feasible", Json{{"stopped_by", "time_limit"}}) ==
        "time_limit");
  CHECK(round_stopped_by("feasible", Json{{"stopped_by", "memory_limit"}}) ==
        "memory_limit");
  CHECK(round_stopped_by("feasible", Json{{"margin_skipped", true},
                                          {"stopped_by", "work"}}) ==
        "time_limit");
}
