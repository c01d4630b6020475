#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "catlas/io.hpp"
#include "catlas/scenario.hpp"
#include "catlas/sweep.hpp"
#include "temp_dir.hpp"

using namespace catlas;
namespace fs = std::filesystem;

namespace {

using catlas_test::TempDir;

nlohmann::json example(const std::string& name) {
  const std::string path =
      std::string(CATLAS_SOURCE_DIR) + "/examples/" + name + ".json";
  return nlohmann::json::parse(read_text_file(path));
}

std::string error_id(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.id();
  }
  return "no error";
}

SweepRecord record(const std::string& id, bool ok, double seconds = 1,
                   int iterations = 1, double planned = 1,
                   double executed = 1) {
  SweepRecord r;
  r.id = id;
  r.ok = ok;
  r.exit_code = ok ? 0 : 4;
  r.seconds = seconds;
  r.iterations = iterations;
  r.satisfaction_planned = planned;
  r.satisfaction_executed = executed;
  return r;
}

SweepRecord grid_record(int n, int m, int s, bool ok, double seconds = 1,
                        int iterations = 1, double planned = 1,
                        double executed = 1) {
  SweepRecord r = record("n" + std::to_string(n) + "-m" + std::to_string(m) +
                             "-s" + std::to_string(s),
                         ok, seconds, iterations, planned, executed);
  r.group = "n" + std::to_string(n) + "-m" + std::to_string(m);
  r.n = n;
  r.m = m;
  r.seed = static_cast<unsigned long long>(s);
  return r;
}

std::vector<std::string> ids(const std::vector<SweepCell>& cells) {
  std::vector<std::string> out;
  for (const auto& c : cells) out.push_back(c.id);
  return out;
}

std::vector<std::string> ids(const std::vector<SweepRecord>& records) {
  std::vector<std::string> out;
  for (const auto& r : records) out.push_back(r.id);
  return out;
}

}  // namespace

TEST_CASE("scalability scenario has the shape of the paper's example",
          "[sweep]") {
  // Everything but the random parts equals examples/scalability-8x8-m5.json.
  nlohmann::json generated = scalability_scenario(8, 5, 3);
  nlohmann::json expected = example("scalability-8x8-m5");
  CHECK(generated["name"] == "scalability-8x8-m5-s3");
  CHECK(generated["loop"]["seed"] == 3);
  for (nlohmann::json* j : {&generated, &expected}) {
    j->erase("truth");
    j->erase("name");
    (*j)["loop"].erase("seed");
  }
  CHECK(generated == expected);
}

TEST_CASE("scalability formula text for M = 1 and M = 4", "[sweep]") {
  // M = 1 asks for (c,0) at TopRight, as examples/scalability-5x5-m1.json.
  CHECK(scalability_scenario(5, 1, 0)["specification"] ==
        example("scalability-5x5-m1")["specification"]);
  CHECK(scalability_scenario(5, 1, 0)["specification"] ==
        "F[0,15] T(1, BottomRight, {(a,1),(c,1)}, {(h1,10)}) && F[0,15] "
        "T(1, TopRight, {(b,1),(c,0)}, {(h2,10)})");
  CHECK(scalability_scenario(6, 4, 0)["specification"] ==
        "F[0,18] T(1, BottomRight, {(a,4),(c,2)}, {(h1,40)}) && F[0,18] "
        "T(1, TopRight, {(b,4),(c,2)}, {(h2,40)})");
  CHECK(scalability_scenario(7, 3, 0)["specification"] ==
        "F[0,21] T(1, BottomRight, {(a,3),(c,2)}, {(h1,30)}) && F[0,21] "
        "T(1, TopRight, {(b,3),(c,1)}, {(h2,30)})");
}

TEST_CASE("scalability scenario is deterministic per seed", "[sweep]") {
  CHECK(scalability_scenario(6, 3, 11) == scalability_scenario(6, 3, 11));
  CHECK(scalability_scenario(6, 3, 11)["truth"] !=
        scalability_scenario(6, 3, 12)["truth"]);
  // Pinned draws: a resumed sweep must regenerate the same cells, on any
  // platform (docs/sweep.md, "Placement rule").
  CHECK(scalability_scenario(3, 1, 0)["truth"] ==
        nlohmann::json::parse(R"({"h1": {"r1c1": 11, "r2c0": 4},
                                  "h2": {"r1c2": 12, "r2c0": 3}})"));
  CHECK(scalability_scenario(3, 2, 1)["truth"] ==
        nlohmann::json::parse(R"({"h1": {"r1c2": 24, "r2c1": 6},
                                  "h2": {"r0c0": 15, "r0c1": 15}})"));
}

TEST_CASE("scalability scenario places 15 M units in max(2, M) piles",
          "[sweep]") {
  for (int n : {2, 5, 8})
    for (int m : {1, 2, 5})
      for (unsigned long long seed : {0ULL, 1ULL, 99ULL}) {
        const nlohmann::json truth = scalability_scenario(n, m, seed)["truth"];
        REQUIRE(truth.size() == 2);
        for (const char* h : {"h1", "h2"}) {
          const nlohmann::json& piles = truth.at(h);
          CHECK(static_cast<int>(piles.size()) ==
                std::min(std::max(2, m), n * n));
          int total = 0;
          for (const auto& item : piles.items()) {
            REQUIRE(item.value().is_number_integer());
            CHECK(item.value().get<int>() >= 1);
            total += item.value().get<int>();
            int row = -1, col = -1;
            REQUIRE(std::sscanf(item.key().c_str(), "r%dc%d", &row, &col) == 2);
            CHECK(item.key() ==
                  "r" + std::to_string(row) + "c" + std::to_string(col));
            CHECK((row >= 0 && row < n && col >= 0 && col < n));
          }
          CHECK(total == 15 * m);
        }
      }
}

TEST_CASE("generated scenarios load with load_scenario", "[sweep]") {
  TempDir dir;
  for (auto [n, m] : {std::pair{3, 1}, std::pair{5, 2}, std::pair{8, 5}}) {
    const std::string path = dir.file("cell.json");
    write_text_file(path, scalability_scenario(n, m, 42).dump(2));
    const Scenario sc = load_scenario(path);
    CHECK(sc.env.num_states() == n * n);
    CHECK(static_cast<int>(sc.robots.size()) == 3 * m);
    CHECK(sc.num_classes() == 3);
    CHECK(sc.classes[1].sensor.sigma == std::vector<double>{0.8, 0.8});
    REQUIRE(sc.num_resources() == 2);
    CHECK(sc.truth.row(0).sum() == Approx(15 * m));
    CHECK(sc.truth.row(1).sum() == Approx(15 * m));
    // a bottom-left, b top-left, c in the middle of the left column.
    CHECK(sc.env.states()[sc.robots.front().start].id == "r0c0");
    CHECK(sc.env.states()[sc.robots[m].start].id ==
          "r" + std::to_string(n - 1) + "c0");
    CHECK(sc.env.states()[sc.robots.back().start].id ==
          "r" + std::to_string((n - 1) / 2) + "c0");
    CHECK(sc.loop.seed == 42);
  }
}

TEST_CASE("sweep option lists parse and reject bad syntax", "[sweep]") {
  CHECK(parse_grid_sizes("N=5,6,7,8") == std::vector<int>{5, 6, 7, 8});
  CHECK(parse_grid_sizes("5-8") == std::vector<int>{5, 6, 7, 8});
  CHECK(parse_grid_sizes("n=8,3-4") == std::vector<int>{8, 3, 4});
  CHECK(parse_robot_counts("M=1,2,3,4,5") == std::vector<int>{1, 2, 3, 4, 5});
  CHECK(parse_robot_counts("2") == std::vector<int>{2});
  for (const char* bad :
       {"", "N=", "N=5,", ",5", "N=5,,6", "N=1", "N=101", "N=5,5", "N=4-6,5",
        "N=x", "M=5", "N=6-5", "N=-3", "N=5-", "N=5.5"})
    CHECK(error_id([&] { parse_grid_sizes(bad); }) == "cli.sweep_grid");
  for (const char* bad : {"M=0", "M=1001", "N=2", "M=a"})
    CHECK(error_id([&] { parse_robot_counts(bad); }) == "cli.sweep_robots");
  CHECK(parse_sweep_count("5", "--seeds", "cli.sweep_seeds", 1, 1000) == 5);
  for (const char* bad : {"0", "-1", "x", "", "1001", "2.0"})
    CHECK(error_id([&] {
            parse_sweep_count(bad, "--seeds", "cli.sweep_seeds", 1, 1000);
          }) == "cli.sweep_seeds");
  try {
    parse_grid_sizes("N=5,x");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.diagnostics().front().location.file == "--grid");
    CHECK_THAT(e.what(), Catch::Contains("'x'") &&
                             Catch::Contains("N=LIST such as N=2,3"));
  }
}

TEST_CASE("shards parse and partition the cells", "[sweep]") {
  CHECK(parse_shard("2/4").index == 2);
  CHECK(parse_shard("2/4").count == 4);
  for (const char* bad : {"0/4", "5/4", "a/b", "3", "1/", "/2", "1/0", "-1/2"})
    CHECK(error_id([&] { parse_shard(bad); }) == "cli.sweep_shard");

  const std::vector<SweepCell> cells = scalability_cells({5, 6}, {1, 2, 3}, 2);
  REQUIRE(cells.size() == 12);
  CHECK(ids(cells)[0] == "n5-m1-s0");
  CHECK(ids(cells)[1] == "n5-m1-s1");
  CHECK(ids(cells)[2] == "n5-m2-s0");
  CHECK(ids(cells)[11] == "n6-m3-s1");
  CHECK(cells[11].group == "n6-m3");
  CHECK((cells[11].n == 6 && cells[11].m == 3 && cells[11].seed == 1ULL));
  CHECK(ids(shard_cells(cells, {1, 1})) == ids(cells));
  CHECK(ids(shard_cells(cells, {2, 5})) ==
        std::vector<std::string>{"n5-m1-s1", "n6-m1-s0", "n6-m3-s1"});
  for (int count : {2, 3, 5, 13}) {
    std::multiset<std::string> all;
    for (int i = 1; i <= count; ++i)
      for (const auto& id : ids(shard_cells(cells, {i, count}))) all.insert(id);
    const auto expected = ids(cells);
    CHECK(all == std::multiset<std::string>(expected.begin(), expected.end()));
  }
}

TEST_CASE("user scenario files become cells named by stem", "[sweep]") {
  const auto one = file_cells({"examples/tiny-line.json", "x/tiny-carry.json"},
                              std::nullopt);
  CHECK(ids(one) == std::vector<std::string>{"tiny-line", "tiny-carry"});
  CHECK(!one[0].seed);
  CHECK(one[1].group == "tiny-carry");
  CHECK(one[1].file == "x/tiny-carry.json");
  CHECK(!one[1].generated());
  const auto seeded = file_cells({"a/tiny.json"}, 2);
  CHECK(ids(seeded) == std::vector<std::string>{"tiny-s0", "tiny-s1"});
  CHECK(seeded[1].seed == 1ULL);
  CHECK(seeded[1].group == "tiny");
  CHECK(error_id([] {
          file_cells({"a/x.json", "b/x.json"}, std::nullopt);
        }) == "cli.sweep_duplicate_id");
}

TEST_CASE("a cell runs as catlas run with the sweep's settings", "[sweep]") {
  SweepRunSettings settings;
  settings.threads = 3;
  const SweepCell cell = scalability_cells({3}, {1}, 1).front();
  // Nothing given: the sweep's own defaults of the table, --isolate off and
  // --repair off.
  CHECK(run_arguments("out", cell, settings) ==
        std::vector<std::string>{"run", "out/cells/n3-m1-s0.json", "-o",
                                 "out/cells/n3-m1-s0.result.json", "--quiet",
                                 "--threads", "3", "--seed", "0", "--isolate",
                                 "off", "--repair", "off"});
  auto give = [&settings](Setting id, nlohmann::json value) {
    settings.given[id] = {std::move(value), SettingSource::kOption};
  };
  give(Setting::kTimeLimit, 2.5);
  give(Setting::kMaxIterations, 4);
  give(Setting::kExplorationWeight, 0.001);
  give(Setting::kOracle, true);
  give(Setting::kPatience, 3);
  const SweepCell file = file_cells({"ex/tiny-line.json"}, std::nullopt)[0];
  // In the order of the table, each by its flag, values exactly.
  CHECK(run_arguments("out", file, settings) ==
        std::vector<std::string>{"run",     "ex/tiny-line.json",
                                 "-o",      "out/cells/tiny-line.result.json",
                                 "--quiet", "--threads",
                                 "3",       "--time-limit",
                                 "2.5",     "--isolate",
                                 "off",     "--exploration-weight",
                                 "0.001",   "--max-iterations",
                                 "4",       "--patience",
                                 "3",       "--repair",
                                 "off",     "--oracle"});
  give(Setting::kRisk, 0.2);
  give(Setting::kRepair, true);
  give(Setting::kIsolate, true);
  settings.extra_args = {"--max-memory", "512"};
  CHECK(run_arguments("out", file, settings) ==
        std::vector<std::string>{"run",
                                 "ex/tiny-line.json",
                                 "-o",
                                 "out/cells/tiny-line.result.json",
                                 "--quiet",
                                 "--threads",
                                 "3",
                                 "--time-limit",
                                 "2.5",
                                 "--isolate",
                                 "on",
                                 "--exploration-weight",
                                 "0.001",
                                 "--max-iterations",
                                 "4",
                                 "--patience",
                                 "3",
                                 "--risk",
                                 "0.20000000000000001",
                                 "--repair",
                                 "on",
                                 "--oracle",
                                 "--max-memory",
                                 "512"});
  CHECK(cell_log_path("out", file) == "out/cells/tiny-line.log");
}

TEST_CASE("a sweep folder keeps the settings that change results", "[sweep]") {
  // As catlas wrote sweep.json before the table: folders stay comparable.
  CHECK(sweep_settings_json({}) == nlohmann::json{{"time_limit", nullptr},
                                                  {"max_iterations", nullptr},
                                                  {"oracle", false}});
  SettingValues given;
  given[Setting::kTimeLimit] = {5.0, SettingSource::kOption};
  given[Setting::kMaxIterations] = {2, SettingSource::kOption};
  given[Setting::kRepair] = {false, SettingSource::kOption};
  given[Setting::kThreads] = {4, SettingSource::kOption};
  given[Setting::kIsolate] = {true, SettingSource::kOption};
  CHECK(sweep_settings_json(given) == nlohmann::json{{"time_limit", 5.0},
                                                     {"max_iterations", 2},
                                                     {"oracle", false}});
  given[Setting::kRepair] = {true, SettingSource::kOption};
  given[Setting::kGap] = {0.01, SettingSource::kOption};
  CHECK(sweep_settings_json(given) == nlohmann::json{{"time_limit", 5.0},
                                                     {"max_iterations", 2},
                                                     {"oracle", false},
                                                     {"repair", true},
                                                     {"gap", 0.01}});
}

TEST_CASE("a run's result file becomes an ok record", "[sweep]") {
  const SweepCell cell = scalability_cells({4}, {2}, 1).front();
  nlohmann::json result = {{"scenario", "x"},
                           {"seed", 0},
                           {"converged", true},
                           {"interrupted", false},
                           {"iterations",
                            {{{"iteration", 0},
                              {"estimation_error", {{"h2", 0.5}}},
                              {"status", "feasible"},
                              {"gap", 0.125},
                              {"satisfaction_planned", 0.5},
                              {"satisfaction_executed", 0.25},
                              {"solve_seconds", 1.5},
                              {"build_seconds", 0.25}},
                             {{"iteration", 1},
                              {"estimation_error", {{"h2", 0.25}}},
                              {"status", "optimal"},
                              {"gap", 0.0},
                              {"satisfaction_planned", 1.0},
                              {"satisfaction_executed", 0.75},
                              {"solve_seconds", 2.0},
                              {"build_seconds", 0.25}}}},
                           {"oracle", {{"satisfaction", 1.0}}}};
  const SweepRecord r = record_from_result(cell, result, 7.5);
  CHECK(r.ok);
  CHECK(r.id == "n4-m2-s0");
  CHECK(r.group == "n4-m2");
  CHECK((r.n == 4 && r.m == 2));
  CHECK(r.iterations == 2);
  CHECK(r.converged);
  CHECK(r.satisfaction_planned == 1.0);
  CHECK(r.satisfaction_executed == 0.75);
  CHECK(r.seconds == 7.5);
  CHECK(r.solve_seconds == Approx(4.0));
  CHECK(r.oracle == 1.0);
  CHECK(r.unproven_rounds == 1);
  CHECK(r.max_gap == 0.125);
  // A round without a bound: its gap is null in the result file.
  nlohmann::json no_bound = result;
  no_bound["iterations"][1]["status"] = "no_solution";
  no_bound["iterations"][1]["gap"] = nullptr;
  const SweepRecord nb = record_from_result(cell, no_bound, 7.5);
  CHECK(nb.unproven_rounds == 2);
  REQUIRE(nb.max_gap);
  CHECK(std::isinf(*nb.max_gap));
  const SweepRecord back = record_from_json(
      record_to_json(nb), SourceLocation{"results.jsonl", 1, 1, ""});
  CHECK(back.unproven_rounds == 2);
  REQUIRE(back.max_gap);
  CHECK(std::isinf(*back.max_gap));
  CHECK(record_to_json(nb).at("max_gap").is_null());
  const SweepRecord r_back = record_from_json(
      record_to_json(r), SourceLocation{"results.jsonl", 1, 1, ""});
  CHECK(r_back.max_gap == 0.125);
  // A record written before the fields existed has neither.
  nlohmann::json old = record_to_json(r);
  old.erase("unproven_rounds");
  old.erase("max_gap");
  const SweepRecord o =
      record_from_json(old, SourceLocation{"results.jsonl", 1, 1, ""});
  CHECK(!o.unproven_rounds);
  CHECK(!o.max_gap);
  // Without provenance (a result of an older catlas): nothing of it.
  CHECK(r.catlas.empty());
  CHECK(r.settings.is_null());
  CHECK(r.stopped_by.empty());
  CHECK(!record_to_json(r).contains("settings"));
  // What the run says of itself goes into the record, and back.
  nlohmann::json described = result;
  described["stop_reason"] = "converged";
  described["iterations"][0]["stopped_by"] = "time_limit";
  described["provenance"] = {
      {"catlas", "9.9.9"},
      {"command", "run"},
      {"scenario", {{"file", "f.json"}, {"hash", "fnv1a64:00"}}},
      {"settings",
       {{"repair", {{"value", false}, {"source", "option"}}},
        {"mip_gap", {{"value", 0.001}, {"source", "scenario"}}}}}};
  const SweepRecord d = record_from_result(cell, described, 7.5);
  CHECK(d.catlas == "9.9.9");
  CHECK(d.scenario_hash == "fnv1a64:00");
  CHECK(d.stop_reason == "converged");
  CHECK(d.stopped_by == "time_limit");
  CHECK(d.settings == described["provenance"]["settings"]);
  const SweepRecord d_back = record_from_json(
      record_to_json(d), SourceLocation{"results.jsonl", 1, 1, ""});
  CHECK(record_to_json(d_back) == record_to_json(d));
  // The summary's head: what the cells share, by source.
  SweepRecord other = d;
  other.id = "n4-m2-s1";
  other.settings["mip_gap"]["value"] = 0.01;
  CHECK(summary_provenance({d, other}) ==
        "catlas 9.9.9\n"
        "settings given: repair off\n"
        "settings that differ between cells: mip_gap\n");
  CHECK(summary_provenance({r}).empty());
  result["interrupted"] = true;
  CHECK(error_id([&] { record_from_result(cell, result, 1); }) ==
        "sweep.result");
  CHECK(error_id([&] {
          record_from_result(cell, {{"converged", true}}, 1);
        }) == "sweep.result");
  // Read by the one reader of result files: every problem at its JSON path
  // in the cell's result.
  nlohmann::json bad = described;
  bad["interrupted"] = false;
  bad["seed"] = -1;
  bad["iterations"][1]["gap"] = "small";
  bad["iterations"][0].erase("satisfaction_executed");
  try {
    record_from_result(cell, bad, 1);
    FAIL("no InputError");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 3);
    CHECK(e.id() == "sweep.result");
    CHECK(e.diagnostics()[0].location.to_string() == cell.id + " /seed");
    CHECK(e.diagnostics()[1].location.json_path == "/iterations/0");
    CHECK(e.diagnostics()[1].message.find("satisfaction_executed") !=
          std::string::npos);
    CHECK(e.diagnostics()[2].location.json_path == "/iterations/1/gap");
  }
  nlohmann::json odd_provenance = described;
  odd_provenance["interrupted"] = false;
  odd_provenance["provenance"]["catlas"] = 9;
  CHECK(error_id([&] { record_from_result(cell, odd_provenance, 1); }) ==
        "sweep.result");
  nlohmann::json unconverged = described;
  unconverged["interrupted"] = false;
  unconverged.erase("converged");
  CHECK(error_id([&] { record_from_result(cell, unconverged, 1); }) ==
        "sweep.result");
  const SweepRecord failed = failed_record(cell, 137, "killed", 2);
  CHECK(!failed.ok);
  CHECK(failed.exit_code == 137);
  CHECK(failed.seed == 0ULL);
}

TEST_CASE("results.jsonl round trip ignores an unfinished last line",
          "[sweep]") {
  TempDir dir;
  const std::string path = dir.file("results.jsonl");
  CHECK(read_results(path).empty());  // no file yet
  SweepRecord a = grid_record(5, 2, 1, true, 3.25, 4, 0.5, 0.25);
  a.solve_seconds = 2.5;
  a.oracle = 1;
  SweepRecord b = record("tiny-line", false);
  b.group = "tiny-line";
  b.file = "examples/tiny-line.json";
  b.error = "exit 2";
  append_result(path, a);
  append_result(path, b);
  std::vector<SweepRecord> back = read_results(path);
  REQUIRE(back.size() == 2);
  CHECK(record_to_json(back[0]) == record_to_json(a));
  CHECK(record_to_json(back[1]) == record_to_json(b));
  CHECK(back[0].seed == 1ULL);
  CHECK(back[0].solve_seconds == 2.5);
  CHECK(!back[1].seed);
  CHECK(back[1].file == "examples/tiny-line.json");

  // A write cut short: the half line is ignored, then dropped by the next
  // append.
  const std::string line = record_to_json(a).dump();
  {
    std::ofstream out(path, std::ios::app);
    out << line.substr(0, line.size() / 2);
  }
  CHECK(read_results(path).size() == 2);
  append_result(path, b);
  CHECK(read_results(path).size() == 3);
  const std::string text = read_text_file(path);
  CHECK(std::count(text.begin(), text.end(), '\n') == 3);
  CHECK(text.back() == '\n');
}

TEST_CASE("results.jsonl with a bad line in the middle is an error",
          "[sweep]") {
  TempDir dir;
  const std::string path = dir.file("results.jsonl");
  const std::string good = record_to_json(record("x", true)).dump();
  write_text_file(path, good + "\n{\"id\": \n" + good + "\n{\"id\": \"y\"}\n");
  try {
    read_results(path);
    FAIL("no error");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 2);
    CHECK(e.diagnostics()[0].id == "sweep.results_syntax");
    CHECK(e.diagnostics()[0].location.line == 2);
    CHECK(e.diagnostics()[1].id == "sweep.results_record");
    CHECK(e.diagnostics()[1].location.line == 4);
    CHECK_THAT(e.diagnostics()[1].message, Catch::Contains("'group'"));
  }
}

TEST_CASE("resume skips ok cells and retries failed ones", "[sweep]") {
  const std::vector<SweepCell> cells = scalability_cells({5}, {1, 2}, 2);
  const std::vector<SweepRecord> records = {
      grid_record(5, 1, 0, true), grid_record(5, 1, 1, false),
      grid_record(5, 2, 0, false), grid_record(5, 2, 0, true),
      grid_record(9, 9, 0, true)};  // a cell of another sweep: ignored
  CHECK(ids(remaining_cells(cells, records)) ==
        std::vector<std::string>{"n5-m1-s1", "n5-m2-s1"});
  CHECK(ids(remaining_cells(cells, {})) == ids(cells));
}

TEST_CASE("latest records keep the last ok record of each cell", "[sweep]") {
  const std::vector<SweepRecord> latest = latest_records(
      {record("a", true, 1), record("b", false, 2), record("a", false, 3),
       record("b", true, 4), record("c", false, 5), record("c", false, 6),
       record("a", true, 7)});
  REQUIRE(ids(latest) == std::vector<std::string>{"a", "b", "c"});
  CHECK((latest[0].ok && latest[0].seconds == 7));
  CHECK((latest[1].ok && latest[1].seconds == 4));
  CHECK((!latest[2].ok && latest[2].seconds == 6));
}

TEST_CASE("summary aggregates by N and M", "[sweep]") {
  SweepRecord file_cell = record("tiny", true, 0.5, 2, 1, 0.5);
  file_cell.group = "tiny";
  SweepRecord proven = grid_record(5, 2, 0, true, 2, 3, 1, 0.5);
  proven.unproven_rounds = 0;
  proven.max_gap = 0.0005;
  SweepRecord unproven = grid_record(5, 2, 1, true, 4, 5, 0.5, 0.5);
  unproven.unproven_rounds = 2;
  unproven.max_gap = 0.125;
  SweepRecord no_bound = grid_record(6, 1, 0, true, 10, 2, 1, 1);
  no_bound.unproven_rounds = 1;
  no_bound.max_gap = std::numeric_limits<double>::infinity();
  // Runs that say why they stopped: one cut by time, one not.
  no_bound.stop_reason = "max_iterations";
  no_bound.stopped_by = "time_limit";
  proven.stop_reason = "converged";
  const std::vector<SweepSummaryRow> rows = summarize({
      no_bound, file_cell, proven, unproven,
      grid_record(5, 2, 2, false, 100, 0, 0, 0), grid_record(5, 1, 0, false),
      grid_record(5, 2, 0, false, 50),  // superseded by the ok record above
  });
  REQUIRE(rows.size() == 4);
  CHECK(rows[0].group == "n5-m1");
  CHECK((rows[0].cells == 1 && rows[0].failures == 1));
  CHECK(std::isnan(rows[0].mean_seconds));
  CHECK(std::isnan(rows[0].max_seconds));
  const SweepSummaryRow& r = rows[1];
  CHECK(r.group == "n5-m2");
  CHECK((r.n == 5 && r.m == 2));
  CHECK(r.cells == 3);
  CHECK(r.failures == 1);
  CHECK(r.mean_seconds == Approx(3));
  CHECK(r.max_seconds == Approx(4));
  CHECK(r.mean_iterations == Approx(4));
  CHECK(r.mean_planned == Approx(0.75));
  CHECK(r.mean_executed == Approx(0.5));
  CHECK(r.unproven_rounds == 2);
  CHECK(r.max_gap == 0.125);
  CHECK(rows[2].group == "n6-m1");
  CHECK(std::isinf(rows[2].max_gap));
  CHECK(std::isnan(rows[3].unproven_rounds));  // its record has no field
  CHECK(std::isnan(rows[3].max_gap));
  CHECK(rows[3].group == "tiny");
  CHECK(rows[3].n == 0);
  CHECK(r.time_limited == 0);               // one record says why, not cut
  CHECK(rows[2].time_limited == 1);         // cut by time
  CHECK(std::isnan(rows[3].time_limited));  // no record says why

  CHECK(summary_csv(rows) ==
        "group,n,m,cells,failures,mean_seconds,max_seconds,mean_iterations,"
        "mean_satisfaction_planned,mean_satisfaction_executed,unproven_rounds,"
        "max_gap,time_limited\n"
        "n5-m1,5,1,1,1,,,,,,,,\n"
        "n5-m2,5,2,3,1,3,4,4,0.75,0.5,2,0.125,0\n"
        "n6-m1,6,1,1,0,10,10,2,1,1,1,inf,1\n"
        "tiny,,,1,0,0.5,0.5,2,1,0.5,,,\n");
  CHECK(summary_table({rows[1], rows[2], rows[3]}) ==
        "group  N  M  cells  failed  mean s  max s  iterations  planned  "
        "executed  unproven  max gap  cut by time\n"
        "n5-m2  5  2      3       1     3.0    4.0        4.00    0.750     "
        "0.500         2    12.5%            0\n"
        "n6-m1  6  1      1       0    10.0   10.0        2.00    1.000     "
        "1.000         1      inf            1\n"
        "tiny   -  -      1       0     0.5    0.5        2.00    1.000     "
        "0.500         -        -            -\n");
  CHECK(summary_table({rows[0]}, false) ==
        "group  N  M  cells  failed  iterations  planned  executed  unproven  "
        "max gap  cut by time\n"
        "n5-m1  5  1      1       1           -        -         -         -  "
        "      -            -\n");
}

TEST_CASE("merge joins shards and drops duplicate cells", "[sweep]") {
  TempDir a, b, empty;
  append_result(a.file("results.jsonl"), grid_record(5, 1, 0, true, 1));
  append_result(a.file("results.jsonl"), grid_record(5, 1, 1, false, 2));
  append_result(b.file("results.jsonl"), grid_record(5, 1, 1, true, 3));
  append_result(b.file("results.jsonl"), grid_record(5, 1, 0, true, 4));
  append_result(b.file("results.jsonl"), grid_record(6, 1, 0, true, 5));
  const std::vector<SweepRecord> merged =
      merge_results({a.path.string(), b.path.string()});
  REQUIRE(ids(merged) ==
          std::vector<std::string>{"n5-m1-s0", "n5-m1-s1", "n6-m1-s0"});
  CHECK(merged[0].seconds == 4);  // the later folder wins between two ok
  CHECK((merged[1].ok && merged[1].seconds == 3));
  CHECK(error_id([&] {
          merge_results({a.path.string(), empty.path.string()});
        }) == "sweep.no_results");
}

TEST_CASE("summary picture has one line per N, none for files only",
          "[sweep]") {
  SweepRecord file_cell = record("tiny", true);
  file_cell.group = "tiny";
  CHECK(summary_svg(summarize({file_cell})).empty());
  const std::string svg = summary_svg(summarize(
      {grid_record(5, 1, 0, true, 10, 2), grid_record(5, 2, 0, true, 8, 3),
       grid_record(7, 1, 0, true, 20, 4), file_cell}));
  CHECK_THAT(svg, Catch::StartsWith("<?xml") && Catch::Contains("</svg>"));
  CHECK_THAT(svg, Catch::Contains("Run time") && Catch::Contains("Iterations"));
  CHECK_THAT(svg, Catch::Contains("N = 5") && Catch::Contains("N = 7"));
  CHECK_THAT(svg, !Catch::Contains("tiny"));
}

TEST_CASE("results.jsonl lines are read within the JSON depth limit",
          "[sweep]") {
  // A line nested a million deep overflowed the parser's stack (SIGSEGV in
  // sweep merge and on resume).
  TempDir dir;
  const std::string path = dir.file("results.jsonl");
  const std::string good = record_to_json(record("x", true)).dump();
  const std::string deep =
      "{\"id\": " + std::string(1000000, '[') + std::string(1000000, ']') + "}";
  write_text_file(path, good + "\n" + deep + "\n" + good + "\n");
  try {
    read_results(path);
    FAIL("no error");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.id() == "limit.json_depth");
    CHECK(e.diagnostics()[0].location.file == path);
    CHECK(e.diagnostics()[0].location.line == 2);
    CHECK(e.diagnostics()[0].location.column == 8 + 99);  // the 100th [
  }
  CHECK(error_id([&] { merge_results({dir.path.string()}); }) ==
        "limit.json_depth");
}

TEST_CASE("a sweep's cells are counted before they are made", "[sweep]") {
  // 99 grid sides x 1000 robot counts x 10^6 seeds, each option within its
  // range: 9.9e10 cells ended in std::bad_alloc.
  std::vector<int> sizes(99), robots(1000);
  std::iota(sizes.begin(), sizes.end(), 2);
  std::iota(robots.begin(), robots.end(), 1);
  try {
    scalability_cells(sizes, robots, 1000000);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.id() == "limit.sweep_cells");
    CHECK(e.diagnostics()[0].location.file == "--grid, --robots, --seeds");
    CHECK_THAT(e.what(), Catch::Contains("99000000000 cells") &&
                             Catch::Contains("limit of 1000000"));
  }
  CHECK(error_id([] {
          file_cells(std::vector<std::string>(2, "a.json"), 600000);
        }) == "limit.sweep_cells");
  CHECK(error_id([] { check_sweep_size(10, 1000, 1, 100); }) ==
        "limit.sweep_cells");  // 10^6 grid cells + 100 file cells
  CHECK(error_id([] { check_sweep_size(10, 100, 0, 1000); }) == "no error");
  CHECK(error_id([] { check_sweep_size(0, 0, 3, std::nullopt); }) ==
        "no error");
}

TEST_CASE("a scenario file may not take a generated cell's name", "[sweep]") {
  // n5-m1-s0.json next to --grid N=5 --robots M=1: both cells wrote
  // cells/n5-m1-s0.result.json and one vanished from the summary.
  const auto grid = scalability_cells({5}, {1}, 2);
  for (const auto& [file, seeds] :
       std::vector<std::pair<std::string, std::optional<int>>>{
           {"x/n5-m1-s0.json", std::nullopt},  // a generated cell's id
           {"x/n5-m1.json", 1},                // n5-m1-s0 with --seeds
           {"x/n5-m1.json", std::nullopt}}) {  // a generated group
    INFO(file);
    try {
      join_cells(grid, file_cells({file}, seeds));
      FAIL("no error");
    } catch (const InputError& e) {
      REQUIRE(e.diagnostics().size() == 1);
      CHECK(e.id() == "cli.sweep_duplicate_id");
      CHECK(e.diagnostics()[0].location.file == file);
    }
  }
  const auto joined =
      join_cells(grid, file_cells({"x/n5-m2.json", "y/tiny.json"}, 1));
  CHECK(ids(joined) == std::vector<std::string>{"n5-m1-s0", "n5-m1-s1",
                                                "n5-m2-s0", "tiny-s0"});
  // A folder whose results.jsonl has the name for the other kind of cell.
  SweepRecord from_file = record("n5-m1-s0", true);
  from_file.group = "n5-m1-s0";
  from_file.file = "x/n5-m1-s0.json";
  CHECK(error_id([&] { check_records_match(grid, {from_file}, "r.jsonl"); }) ==
        "cli.sweep_duplicate_id");
  const auto files = file_cells({"x/n5-m1-s0.json"}, std::nullopt);
  CHECK(error_id([&] {
          check_records_match(files, {grid_record(5, 1, 0, true)}, "r.jsonl");
        }) == "cli.sweep_duplicate_id");
  CHECK(error_id([&] {
          check_records_match(grid, {grid_record(5, 1, 0, true)}, "r.jsonl");
          check_records_match(files, {from_file}, "r.jsonl");
        }) == "no error");
}
