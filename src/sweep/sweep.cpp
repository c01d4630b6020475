#include "catlas/sweep.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include "catlas/io.hpp"
#include "catlas/render.hpp"
#include "io/json_reader.hpp"
#include "io/result_file.hpp"

namespace catlas {
namespace {

namespace json_reader = detail::json_reader;

using Json = nlohmann::json;

constexpr int kMinGrid = 2, kMaxGrid = 100;
constexpr int kMinRobots = 1, kMaxRobots = 1000;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------
// Generator.

// A uniform draw from 0..bound-1 by rejection from the raw 64-bit output
// (std::uniform_int_distribution differs between standard libraries): the
// 2^64 mod bound smallest outputs are rejected, the rest split evenly.
std::uint64_t draw_below(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t threshold = (0 - bound) % bound;
  for (;;) {
    const std::uint64_t r = rng();
    if (r >= threshold) return r % bound;
  }
}

// `k` distinct values of 0..size-1 (a partial Fisher-Yates shuffle).
std::vector<int> draw_distinct(std::mt19937_64& rng, int size, int k) {
  std::vector<int> values(size);
  std::iota(values.begin(), values.end(), 0);
  for (int i = 0; i < k; ++i)
    std::swap(values[i], values[i + draw_below(rng, size - i)]);
  values.resize(k);
  return values;
}

std::string grid_state(int row, int col) {
  return "r" + std::to_string(row) + "c" + std::to_string(col);
}

// `total` units in `piles` random positive integer amounts at distinct random
// cells of the n x n grid: the cells first, then piles-1 distinct cut points
// of 1..total-1.
Json random_piles(std::mt19937_64& rng, int n, int total, int piles) {
  const std::vector<int> cells = draw_distinct(rng, n * n, piles);
  std::vector<int> cuts = draw_distinct(rng, total - 1, piles - 1);
  for (int& c : cuts) ++c;
  std::sort(cuts.begin(), cuts.end());
  cuts.push_back(total);
  Json out = Json::object();
  int previous = 0;
  for (int i = 0; i < piles; ++i) {
    out[grid_state(cells[i] / n, cells[i] % n)] = cuts[i] - previous;
    previous = cuts[i];
  }
  return out;
}

Json robot_class(const std::string& name, double sigma) {
  return {
      {"name", name},
      {"capabilities", Json::array({name})},
      {"capacity", 50},
      {"sensor", {{"sigma", {{"h1", sigma}, {"h2", sigma}}}, {"radius", 0}}}};
}

// ---------------------------------------------------------------------------
// Option values.

[[noreturn]] void option_error(const std::string& id, const std::string& option,
                               const std::string& message) {
  throw InputError(id, SourceLocation{option, 0, 0, {}}, message);
}

std::optional<long long> parse_whole(const std::string& text) {
  if (text.empty() || text.size() > 9) return std::nullopt;
  for (char c : text)
    if (c < '0' || c > '9') return std::nullopt;
  return std::stoll(text);
}

// "X=a,b,c-d" or "a,b,c-d" (X = `name`): distinct integers in [min, max].
std::vector<int> parse_value_list(const std::string& text,
                                  const std::string& option, char name, int min,
                                  int max, const std::string& id) {
  const std::string expected =
      std::string("expected ") + name + "=LIST such as " + name + "=" +
      std::to_string(min) + "," + std::to_string(min + 1) + " or " + name +
      "=" + std::to_string(min) + "-" + std::to_string(min + 2) +
      " (whole numbers in " + std::to_string(min) + ".." + std::to_string(max) +
      ")";
  std::string list = text;
  if (list.size() >= 2 && list[1] == '=' &&
      (list[0] == name || list[0] == name + ('a' - 'A')))
    list = list.substr(2);
  std::vector<int> values;
  std::stringstream in(list);
  std::string item;
  auto bad = [&](const std::string& what) {
    option_error(id, option, what + " in '" + text + "': " + expected);
  };
  if (list.empty() || list.back() == ',') bad("an empty item");
  while (std::getline(in, item, ',')) {
    const size_t dash = item.find('-');
    auto low = parse_whole(item.substr(0, dash));
    auto high =
        dash == std::string::npos ? low : parse_whole(item.substr(dash + 1));
    if (!low || !high) bad(item.empty() ? "an empty item" : "'" + item + "'");
    if (*low < min || *high > max || *low > *high)
      bad("'" + item + "' is out of range");
    for (long long v = *low; v <= *high; ++v) {
      if (std::find(values.begin(), values.end(), v) != values.end())
        bad(std::to_string(v) + " is given twice");
      values.push_back(static_cast<int>(v));
    }
  }
  return values;
}

// ---------------------------------------------------------------------------
// Records.

std::string stem_of(const std::string& file) {
  return std::filesystem::path(file).stem().string();
}

[[noreturn]] void result_error(const SweepCell& cell,
                               const std::string& message) {
  throw InputError("sweep.result", SourceLocation{cell.id, 0, 0, {}},
                   "result file: " + message);
}

SweepRecord cell_record(const SweepCell& cell) {
  SweepRecord r;
  r.id = cell.id;
  r.group = cell.group;
  r.n = cell.n;
  r.m = cell.m;
  r.seed = cell.seed;
  r.file = cell.file;
  return r;
}

// ---------------------------------------------------------------------------
// Summary.

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// A gap as a percentage ("1.5%", "inf" without a bound, "-" when unknown).
std::string percent(double gap) {
  if (std::isnan(gap)) return "-";
  if (std::isinf(gap)) return "inf";
  return fixed(100 * gap, 1) + "%";
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

Json scalability_scenario(int n, int m, unsigned long long seed) {
  CATLAS_CHECK(n >= kMinGrid && m >= kMinRobots, "grid >= 2, robots >= 1");
  std::mt19937_64 rng(seed);
  const int piles = std::min(std::max(2, m), n * n);
  Json truth = Json::object();
  for (const char* h : {"h1", "h2"})
    truth[h] = random_piles(rng, n, 15 * m, piles);
  const std::string window = "F[0," + std::to_string(3 * n) + "] ";
  const std::string ms = std::to_string(m);
  const std::string spec =
      window + "T(1, BottomRight, {(a," + ms + "),(c," +
      std::to_string((m + 1) / 2) + ")}, {(h1," + std::to_string(10 * m) +
      ")}) && " + window + "T(1, TopRight, {(b," + ms + "),(c," +
      std::to_string(m / 2) + ")}, {(h2," + std::to_string(10 * m) + ")})";
  return {
      {"name", "scalability-" + std::to_string(n) + "x" + std::to_string(n) +
                   "-m" + ms + "-s" + std::to_string(seed)},
      {"environment",
       {{"grid",
         {{"rows", n},
          {"cols", n},
          {"weight", 1},
          {"wait", true},
          {"labels",
           {{"BottomRight", Json::array({Json::array({0, n - 1})})},
            {"TopRight", Json::array({Json::array({n - 1, n - 1})})}}}}}}},
      {"resources",
       {{{"name", "h1"}, {"divisible", true}},
        {{"name", "h2"}, {"divisible", true}}}},
      {"classes",
       {robot_class("a", 0.5), robot_class("b", 0.8), robot_class("c", 0.5)}},
      {"robots",
       {{{"class", "a"}, {"start", grid_state(0, 0)}, {"count", m}},
        {{"class", "b"}, {"start", grid_state(n - 1, 0)}, {"count", m}},
        {{"class", "c"}, {"start", grid_state((n - 1) / 2, 0)}, {"count", m}}}},
      {"truth", truth},
      {"specification", spec},
      {"belief", {{"prior_mean", 0}, {"prior_variance", 3.0}}},
      {"loop",
       {{"alpha", 1.0},
        {"decay", 0.8},
        {"max_iterations", 20},
        {"patience", 2},
        {"seed", seed},
        {"exploration_weight", 0.001}}},
      {"solver", {{"time_limit_s", 60}, {"mip_gap", 0.001}, {"threads", 2}}}};
}

std::vector<int> parse_grid_sizes(const std::string& text) {
  return parse_value_list(text, "--grid", 'N', kMinGrid, kMaxGrid,
                          "cli.sweep_grid");
}

std::vector<int> parse_robot_counts(const std::string& text) {
  return parse_value_list(text, "--robots", 'M', kMinRobots, kMaxRobots,
                          "cli.sweep_robots");
}

int parse_sweep_count(const std::string& text, const std::string& option,
                      const std::string& id, int min, int max) {
  auto v = parse_whole(text);
  if (!v || *v < min || *v > max)
    option_error(id, option,
                 "expected a whole number in " + std::to_string(min) + ".." +
                     std::to_string(max) + ", got '" + text + "'");
  return static_cast<int>(*v);
}

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  auto index = parse_whole(text.substr(0, slash));
  auto count = slash == std::string::npos ? std::nullopt
                                          : parse_whole(text.substr(slash + 1));
  if (!index || !count || *index < 1 || *index > *count || *count > 1000000)
    option_error("cli.sweep_shard", "--shard",
                 "expected I/N with 1 <= I <= N (this process runs every N-th "
                 "cell, starting at the I-th), got '" +
                     text + "'");
  return Shard{static_cast<int>(*index), static_cast<int>(*count)};
}

void check_sweep_size(size_t grid_sizes, size_t robot_counts, size_t files,
                      std::optional<int> seeds) {
  // In double: 99 x 1000 x 10^6 and more stay exact enough to compare.
  const double per_file = seeds ? *seeds : 1;
  const double grid = static_cast<double>(grid_sizes) *
                      static_cast<double>(robot_counts) * per_file;
  const double total = grid + static_cast<double>(files) * per_file;
  if (total <= static_cast<double>(kMaxSweepCells)) return;
  auto count = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return std::string(buf);
  };
  std::string parts, options;
  auto add = [&](const std::string& part, const std::string& option) {
    parts += (parts.empty() ? "" : " x ") + part;
    options += (options.empty() ? "" : ", ") + option;
  };
  if (grid > 0) {
    add(count(static_cast<double>(grid_sizes)) + " grid sides", "--grid");
    add(count(static_cast<double>(robot_counts)) + " robot counts", "--robots");
  }
  if (files > 0 && grid > 0) parts += " + ";
  if (files > 0) {
    parts += count(static_cast<double>(files)) + " files";
    if (grid == 0) options = "SCENARIO";
  }
  if (seeds) add(count(*seeds) + " seeds", "--seeds");
  throw InputError("limit.sweep_cells", SourceLocation{options, 0, 0, {}},
                   "the sweep would have " + count(total) + " cells (" + parts +
                       "), above the limit of " +
                       count(static_cast<double>(kMaxSweepCells)) +
                       " cells of one sweep");
}

std::vector<SweepCell> scalability_cells(const std::vector<int>& sizes,
                                         const std::vector<int>& robots,
                                         int seeds) {
  check_sweep_size(sizes.size(), robots.size(), 0, seeds);
  std::vector<SweepCell> cells;
  for (int n : sizes)
    for (int m : robots)
      for (int s = 0; s < seeds; ++s) {
        SweepCell c;
        c.group = "n" + std::to_string(n) + "-m" + std::to_string(m);
        c.id = c.group + "-s" + std::to_string(s);
        c.n = n;
        c.m = m;
        c.seed = static_cast<unsigned long long>(s);
        cells.push_back(std::move(c));
      }
  return cells;
}

std::vector<SweepCell> file_cells(const std::vector<std::string>& files,
                                  std::optional<int> seeds) {
  check_sweep_size(0, 0, files.size(), seeds);
  std::vector<Diagnostic> problems;
  std::map<std::string, std::string> first_file;
  std::vector<SweepCell> cells;
  for (const std::string& file : files) {
    const std::string stem = stem_of(file);
    auto [it, fresh] = first_file.emplace(stem, file);
    if (!fresh) {
      problems.push_back(
          {"cli.sweep_duplicate_id",
           SourceLocation{file, 0, 0, {}},
           "has the same name '" + stem + "' as " + it->second +
               "; cells are named by file stem, so rename one of them",
           {}});
      continue;
    }
    SweepCell c;
    c.group = stem;
    c.file = file;
    if (!seeds) {
      c.id = stem;
      cells.push_back(c);
    }
    for (int s = 0; seeds && s < *seeds; ++s) {
      c.id = stem + "-s" + std::to_string(s);
      c.seed = static_cast<unsigned long long>(s);
      cells.push_back(c);
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return cells;
}

std::vector<SweepCell> join_cells(std::vector<SweepCell> generated,
                                  const std::vector<SweepCell>& files) {
  std::set<std::string> ids, groups;
  for (const SweepCell& c : generated) {
    ids.insert(c.id);
    groups.insert(c.group);
  }
  std::vector<Diagnostic> problems;
  std::set<std::string> reported;  // one problem per file
  for (const SweepCell& c : files) {
    const bool id = ids.count(c.id) > 0, group = groups.count(c.group) > 0;
    if ((!id && !group) || !reported.insert(c.file).second) continue;
    problems.push_back(
        {"cli.sweep_duplicate_id",
         SourceLocation{c.file, 0, 0, {}},
         "its " + std::string(id ? "cell '" + c.id : "group '" + c.group) +
             "' has the name of a generated " + (id ? "cell" : "group") +
             " of --grid/--robots; the two would share their files and "
             "summary row, so rename the file",
         {}});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  generated.insert(generated.end(), files.begin(), files.end());
  return generated;
}

std::vector<SweepCell> shard_cells(const std::vector<SweepCell>& cells,
                                   const Shard& shard) {
  std::vector<SweepCell> out;
  for (size_t i = 0; i < cells.size(); ++i)
    if (static_cast<int>(i % shard.count) == shard.index - 1)
      out.push_back(cells[i]);
  return out;
}

std::string cell_scenario_path(const std::string& dir, const SweepCell& cell) {
  if (!cell.generated()) return cell.file;
  return (std::filesystem::path(dir) / "cells" / (cell.id + ".json")).string();
}

std::string cell_result_path(const std::string& dir, const SweepCell& cell) {
  return (std::filesystem::path(dir) / "cells" / (cell.id + ".result.json"))
      .string();
}

std::string cell_log_path(const std::string& dir, const SweepCell& cell) {
  return (std::filesystem::path(dir) / "cells" / (cell.id + ".log")).string();
}

namespace {

// A value as catlas run's option takes it back exactly.
std::string option_text(const SettingRecord& s, const Json& value) {
  if (s.type == SettingType::kNumber) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", value.get<double>());
    return buf;
  }
  return s.value_text(value);
}

// The settings a sweep's runs get by their flags: not the seed (the cell's)
// or the threads (SweepRunSettings::threads).
bool passed_on(const SettingRecord& s) {
  return s.in("run") && s.in("sweep") && s.id != Setting::kSeed &&
         s.id != Setting::kThreads;
}

// The name a sweep folder's sweep.json gives a setting: its option's.
std::string sweep_key(const SettingRecord& s) {
  std::string key = s.flag.substr(2);
  for (char& c : key)
    if (c == '-') c = '_';
  return key;
}

}  // namespace

Json sweep_settings_json(const SettingValues& given) {
  Json j = {{"time_limit", nullptr}, {"max_iterations", nullptr}};
  for (const SettingRecord& s : user_settings()) {
    if (!s.changes_results || !s.in("sweep")) continue;
    const auto it = given.find(s.id);
    const Json value =
        it != given.end() ? it->second.value : s.default_for("sweep");
    if (s.id == Setting::kOracle) {
      j["oracle"] = value.is_boolean() && value.get<bool>();
    } else if (s.id == Setting::kRepair) {
      if (value == true) j["repair"] = true;  // off is the sweep's default
    } else if (it != given.end()) {
      j[sweep_key(s)] = value;
    }
  }
  return j;
}

std::vector<std::string> run_arguments(const std::string& dir,
                                       const SweepCell& cell,
                                       const SweepRunSettings& settings) {
  std::vector<std::string> args = {"run",
                                   cell_scenario_path(dir, cell),
                                   "-o",
                                   cell_result_path(dir, cell),
                                   "--quiet",
                                   "--threads",
                                   std::to_string(settings.threads)};
  if (cell.seed) {
    args.push_back("--seed");
    args.push_back(std::to_string(*cell.seed));
  }
  for (const SettingRecord& s : user_settings()) {
    if (!passed_on(s)) continue;
    const auto it = settings.given.find(s.id);
    const CommandDefault* own = s.own_default("sweep");
    if (it == settings.given.end() && (!own || own->value.is_null())) continue;
    const Json& value =
        it != settings.given.end() ? it->second.value : own->value;
    if (s.type == SettingType::kFlag) {
      if (value == true) args.push_back(s.flag);
      continue;
    }
    args.push_back(s.flag);
    args.push_back(option_text(s, value));
  }
  args.insert(args.end(), settings.extra_args.begin(),
              settings.extra_args.end());
  return args;
}

SweepRecord record_from_result(const SweepCell& cell, const Json& result,
                               double seconds) {
  // The one reader of result files; its problems name the cell.
  const detail::ResultFile file =
      detail::read_result_file(result, cell.id, "sweep.result");
  if (file.interrupted) result_error(cell, "the run was interrupted");
  if (!file.converged)
    result_error(cell, "the required key \"converged\" is missing");
  SweepRecord r = cell_record(cell);
  r.ok = true;
  r.seconds = seconds;
  r.converged = *file.converged;
  if (file.seed) r.seed = *file.seed;
  r.iterations = static_cast<int>(file.iterations.size());
  if (!file.iterations.empty()) {
    r.satisfaction_planned = file.iterations.back().planned;
    r.satisfaction_executed = file.iterations.back().executed;
  }
  bool timed = !file.iterations.empty();
  double total = 0;
  int unproven = 0;
  double max_gap = 0;
  for (const detail::ResultIteration& it : file.iterations) {
    timed = timed && it.solve_seconds.has_value();
    if (timed) total += *it.solve_seconds + it.build_seconds.value_or(0.0);
    if (it.status != "optimal") ++unproven;
    max_gap = std::max(max_gap, it.gap);
    if (it.stopped_by == "time_limit") r.stopped_by = "time_limit";
  }
  if (timed) r.solve_seconds = total;
  r.unproven_rounds = unproven;
  r.max_gap = max_gap;
  r.stop_reason = file.stop_reason;
  if (const Json& p = file.provenance; p.is_object()) {
    try {
      r.catlas = p.value("catlas", "");
      if (p.contains("scenario") && p["scenario"].is_object())
        r.scenario_hash = p["scenario"].value("hash", "");
    } catch (const Json::exception& e) {  // a member of another type
      result_error(cell, std::string("/provenance: ") + e.what());
    }
    if (p.contains("settings") && p["settings"].is_object())
      r.settings = p["settings"];
  }
  r.oracle = file.oracle;
  return r;
}

SweepRecord failed_record(const SweepCell& cell, int exit_code,
                          std::string error, double seconds) {
  SweepRecord r = cell_record(cell);
  r.exit_code = exit_code;
  r.error = std::move(error);
  r.seconds = seconds;
  return r;
}

Json record_to_json(const SweepRecord& r) {
  Json j = {{"id", r.id},
            {"group", r.group},
            {"status", r.ok ? "ok" : "failed"},
            {"exit_code", r.exit_code},
            {"seconds", r.seconds},
            {"iterations", r.iterations},
            {"converged", r.converged},
            {"satisfaction_planned", r.satisfaction_planned},
            {"satisfaction_executed", r.satisfaction_executed}};
  if (r.n > 0) j["n"] = r.n;
  if (r.m > 0) j["m"] = r.m;
  if (r.seed) j["seed"] = *r.seed;
  if (!r.file.empty()) j["file"] = r.file;
  if (!r.error.empty()) j["error"] = r.error;
  if (r.solve_seconds) j["solve_seconds"] = *r.solve_seconds;
  if (r.oracle) j["oracle"] = *r.oracle;
  if (r.unproven_rounds) j["unproven_rounds"] = *r.unproven_rounds;
  if (r.max_gap)
    j["max_gap"] = std::isfinite(*r.max_gap) ? Json(*r.max_gap) : Json(nullptr);
  if (!r.catlas.empty()) j["catlas"] = r.catlas;
  if (!r.scenario_hash.empty()) j["scenario_hash"] = r.scenario_hash;
  if (!r.stop_reason.empty()) j["stop_reason"] = r.stop_reason;
  if (!r.stopped_by.empty()) j["stopped_by"] = r.stopped_by;
  if (!r.settings.is_null()) j["settings"] = r.settings;
  return j;
}

SweepRecord record_from_json(const Json& j, const SourceLocation& where) {
  if (!j.is_object())
    throw InputError("sweep.results_record", where, "expected a JSON object");
  using json_reader::Field;
  using OrderedJson = json_reader::Json;
  json_reader::Reader in(where.file, "sweep", json_reader::Dialect::kRecord);
  in.set_line(where.line);
  in.set_first_problem_only(true);
  auto fail = [&](const std::string& message) {
    in.error("sweep.results_record", "", message);
  };
  SweepRecord r;
  auto text = [&](const char* key, bool required, std::string& target) {
    return Field{key, required,
                 [&in, &target](const OrderedJson& v, const std::string& p) {
                   target = json_reader::read_string(in, v, p).value_or("");
                 }};
  };
  auto number = [&](const char* key, bool required, double& target) {
    return Field{key, required,
                 [&in, &target](const OrderedJson& v, const std::string& p) {
                   target = json_reader::read_number(in, v, p,
                                                     json_reader::Bound::any())
                                .value_or(0);
                 }};
  };
  auto optional_number = [&](const char* key, std::optional<double>& target) {
    return Field{
        key, false, [&in, &target](const OrderedJson& v, const std::string& p) {
          target =
              json_reader::read_number(in, v, p, json_reader::Bound::any());
        }};
  };
  auto integer = [&](const char* key, bool required, int& target) {
    return Field{key, required,
                 [&in, &target](const OrderedJson& v, const std::string& p) {
                   target =
                       json_reader::read_integer(in, v, p, INT_MIN).value_or(0);
                 }};
  };
  std::string status;
  json_reader::read_object(
      in, OrderedJson(j), "",
      {{"id", true,
        [&](const OrderedJson& v, const std::string& p) {
          r.id = json_reader::read_string(in, v, p).value_or("");
          if (r.id.empty()) fail("field 'id' must not be empty");
        }},
       text("group", true, r.group),
       {"status", true,
        [&](const OrderedJson& v, const std::string& p) {
          status = json_reader::read_string(in, v, p).value_or("");
          if (status != "ok" && status != "failed")
            fail("field 'status' must be \"ok\" or \"failed\", got \"" +
                 status + "\"");
        }},
       integer("exit_code", true, r.exit_code),
       number("seconds", true, r.seconds),
       integer("iterations", true, r.iterations),
       {"converged", true,
        [&](const OrderedJson& v, const std::string& p) {
          r.converged = json_reader::read_bool(in, v, p).value_or(false);
        }},
       number("satisfaction_planned", true, r.satisfaction_planned),
       number("satisfaction_executed", true, r.satisfaction_executed),
       integer("n", false, r.n),
       integer("m", false, r.m),
       {"seed", false,
        [&](const OrderedJson& v, const std::string&) {
          if (!v.is_number_unsigned())
            fail("field 'seed' must be a whole number");
          r.seed = v.get<unsigned long long>();
        }},
       text("file", false, r.file),
       text("error", false, r.error),
       optional_number("solve_seconds", r.solve_seconds),
       optional_number("oracle", r.oracle),
       {"unproven_rounds", false,
        [&](const OrderedJson& v, const std::string& p) {
          r.unproven_rounds = json_reader::read_integer(in, v, p, 0);
        }},
       optional_number("max_gap", r.max_gap),
       text("catlas", false, r.catlas),
       text("scenario_hash", false, r.scenario_hash),
       text("stop_reason", false, r.stop_reason),
       text("stopped_by", false, r.stopped_by),
       {"settings", false, [&](const OrderedJson& v, const std::string&) {
          if (!v.is_object()) fail("field 'settings' must be an object");
          r.settings = Json::parse(v.dump());
        }}});
  // Both are written together; max_gap null (read as absent) is a round
  // without a bound, an infinite gap.
  if (r.unproven_rounds && !r.max_gap)
    r.max_gap = std::numeric_limits<double>::infinity();
  r.ok = status == "ok";
  return r;
}

std::vector<SweepRecord> read_results(const std::string& path) {
  if (!std::filesystem::exists(path)) return {};
  const std::string text = read_text_file(path);
  std::vector<SweepRecord> records;
  std::vector<Diagnostic> problems;
  size_t begin = 0;
  for (int line = 1; begin < text.size(); ++line) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // unfinished last write
    const std::string content = text.substr(begin, end - begin);
    begin = end + 1;
    if (content.find_first_not_of(" \t\r") == std::string::npos) continue;
    const SourceLocation where{path, line, 0, {}};
    // The input limits first (nesting, numbers), as for every JSON file:
    // a line nested a million deep overflowed the stack in the parser.
    try {
      json_reader::check_text(content, path);
    } catch (const InputError& e) {
      Diagnostic d = e.diagnostics().front();
      d.location.line = line;
      problems.push_back(std::move(d));
      continue;
    }
    const Json j = Json::parse(content, nullptr, false);
    if (j.is_discarded()) {
      problems.push_back({"sweep.results_syntax",
                          where,
                          "expected one JSON object per line",
                          {}});
      continue;
    }
    try {
      records.push_back(record_from_json(j, where));
    } catch (const InputError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(),
                      e.diagnostics().end());
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return records;
}

void append_result(const std::string& path, const SweepRecord& record) {
  auto fail = [&](const std::string& what) {
    throw InputError("io.write", SourceLocation{path, 0, 0, {}},
                     "cannot " + what + ": " + std::strerror(errno));
  };
  const int fd =
      ::open(path.c_str(), O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) fail("open the file for appending");
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail("read the file's size");
  if (st.st_size > 0) {
    // Drop an unfinished last line (the tail after the last newline).
    std::string text = read_text_file(path);
    const size_t keep =
        text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (keep != text.size() && ::ftruncate(fd, static_cast<off_t>(keep)) != 0)
      fail("drop the unfinished last line");
  }
  const std::string line = record_to_json(record).dump() + "\n";
  const ssize_t written = ::write(fd, line.data(), line.size());
  if (written != static_cast<ssize_t>(line.size())) {
    if (written > 0)  // leave no half line behind
      (void)!::ftruncate(fd, static_cast<off_t>(st.st_size));
    fail("append a line");
  }
  if (::fsync(fd) != 0) fail("flush the file");
}

std::vector<SweepRecord> latest_records(
    const std::vector<SweepRecord>& records) {
  std::vector<SweepRecord> out;
  std::map<std::string, size_t> index;
  for (const SweepRecord& r : records) {
    auto [it, fresh] = index.emplace(r.id, out.size());
    if (fresh)
      out.push_back(r);
    else if (r.ok || !out[it->second].ok)
      out[it->second] = r;
  }
  return out;
}

void check_records_match(const std::vector<SweepCell>& cells,
                         const std::vector<SweepRecord>& records,
                         const std::string& results) {
  std::map<std::string, const SweepCell*> by_id;
  for (const SweepCell& c : cells) by_id.emplace(c.id, &c);
  for (const SweepRecord& r : records) {
    const auto it = by_id.find(r.id);
    if (it == by_id.end() || (r.n > 0) == it->second->generated()) continue;
    const SweepCell& c = *it->second;
    throw InputError(
        "cli.sweep_duplicate_id", SourceLocation{results, 0, 0, {}},
        "the cell '" + r.id + "' of this folder was " +
            (r.n > 0 ? "generated by --grid/--robots"
                     : "run from the scenario file " + r.file) +
            ", now it is " +
            (c.generated() ? "generated by --grid/--robots"
                           : "the scenario file " + c.file) +
            "; use a new folder (or --restart), or rename the file");
  }
}

std::vector<SweepCell> remaining_cells(
    const std::vector<SweepCell>& cells,
    const std::vector<SweepRecord>& records) {
  std::set<std::string> done;
  for (const SweepRecord& r : records)
    if (r.ok) done.insert(r.id);
  std::vector<SweepCell> out;
  for (const SweepCell& c : cells)
    if (!done.count(c.id)) out.push_back(c);
  return out;
}

std::vector<SweepRecord> merge_results(const std::vector<std::string>& dirs) {
  std::vector<SweepRecord> all;
  std::vector<Diagnostic> problems;
  for (const std::string& dir : dirs) {
    const std::string path =
        (std::filesystem::path(dir) / "results.jsonl").string();
    if (!std::filesystem::is_regular_file(path)) {
      problems.push_back({"sweep.no_results",
                          SourceLocation{dir, 0, 0, {}},
                          "expected a sweep folder with a results.jsonl",
                          {}});
      continue;
    }
    try {
      const std::vector<SweepRecord> records = read_results(path);
      all.insert(all.end(), records.begin(), records.end());
    } catch (const InputError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(),
                      e.diagnostics().end());
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return latest_records(all);
}

std::vector<SweepSummaryRow> summarize(
    const std::vector<SweepRecord>& records) {
  std::vector<SweepSummaryRow> rows;
  std::map<std::string, size_t> index;
  std::vector<std::vector<const SweepRecord*>> ok;
  const std::vector<SweepRecord> latest = latest_records(records);
  for (const SweepRecord& r : latest) {
    auto [it, fresh] = index.emplace(r.group, rows.size());
    if (fresh) {
      SweepSummaryRow row;
      row.group = r.group;
      row.n = r.n;
      row.m = r.m;
      rows.push_back(row);
      ok.emplace_back();
    }
    SweepSummaryRow& row = rows[it->second];
    ++row.cells;
    if (r.ok)
      ok[it->second].push_back(&r);
    else
      ++row.failures;
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    SweepSummaryRow& row = rows[i];
    const auto& cells = ok[i];
    auto mean = [&](auto field) {
      if (cells.empty()) return kNaN;
      double sum = 0;
      for (const SweepRecord* r : cells) sum += field(*r);
      return sum / static_cast<double>(cells.size());
    };
    row.mean_seconds = mean([](const SweepRecord& r) { return r.seconds; });
    row.mean_iterations = mean(
        [](const SweepRecord& r) { return static_cast<double>(r.iterations); });
    row.mean_planned =
        mean([](const SweepRecord& r) { return r.satisfaction_planned; });
    row.mean_executed =
        mean([](const SweepRecord& r) { return r.satisfaction_executed; });
    row.unproven_rounds = kNaN;
    row.max_gap = kNaN;
    for (const SweepRecord* r : cells) {
      if (!r->unproven_rounds || !r->max_gap) continue;
      if (std::isnan(row.unproven_rounds))
        row.unproven_rounds = row.max_gap = 0;
      row.unproven_rounds += *r->unproven_rounds;
      row.max_gap = std::max(row.max_gap, *r->max_gap);
    }
    row.max_seconds = cells.empty() ? kNaN : 0;
    for (const SweepRecord* r : cells)
      row.max_seconds = std::max(row.max_seconds, r->seconds);
    row.time_limited = kNaN;
    for (const SweepRecord* r : cells) {
      if (r->stop_reason.empty()) continue;  // a record of an older catlas
      if (std::isnan(row.time_limited)) row.time_limited = 0;
      if (r->stopped_by == "time_limit") ++row.time_limited;
    }
  }
  // Generated groups by (N, M), then user files as they came.
  std::stable_sort(rows.begin(), rows.end(),
                   [](const SweepSummaryRow& a, const SweepSummaryRow& b) {
                     const bool ga = a.n > 0, gb = b.n > 0;
                     if (ga != gb) return ga;
                     return ga && (a.n != b.n ? a.n < b.n : a.m < b.m);
                   });
  return rows;
}

std::string summary_csv(const std::vector<SweepSummaryRow>& rows) {
  std::string out =
      "group,n,m,cells,failures,mean_seconds,max_seconds,mean_iterations,"
      "mean_satisfaction_planned,mean_satisfaction_executed,unproven_rounds,"
      "max_gap,time_limited\n";
  for (const SweepSummaryRow& r : rows) {
    out += csv_text(r.group) + "," + (r.n > 0 ? std::to_string(r.n) : "") +
           "," + (r.m > 0 ? std::to_string(r.m) : "") + "," +
           std::to_string(r.cells) + "," + std::to_string(r.failures) + "," +
           csv_number(r.mean_seconds) + "," + csv_number(r.max_seconds) + "," +
           csv_number(r.mean_iterations) + "," + csv_number(r.mean_planned) +
           "," + csv_number(r.mean_executed) + "," +
           csv_number(r.unproven_rounds) + "," + csv_number(r.max_gap) + "," +
           csv_number(r.time_limited) + "\n";
  }
  return out;
}

std::string summary_provenance(const std::vector<SweepRecord>& records) {
  std::vector<std::string> versions;
  std::map<std::string, Json> common;  // name -> {value, source}; null: differs
  bool any = false;
  for (const SweepRecord& r : latest_records(records)) {
    if (!r.ok) continue;
    if (!r.catlas.empty() &&
        std::find(versions.begin(), versions.end(), r.catlas) == versions.end())
      versions.push_back(r.catlas);
    if (!r.settings.is_object()) continue;
    for (const SettingRecord& s : user_settings()) {
      if (!s.changes_results) continue;
      const auto it = r.settings.find(s.name);
      const Json v = it == r.settings.end() ? Json() : *it;
      if (!any) {
        common[s.name] = v;
      } else if (common[s.name] != v) {
        common[s.name] = Json::array();  // differs between cells
      }
    }
    any = true;
  }
  if (!any) return "";
  std::string out = "catlas";
  for (size_t i = 0; i < versions.size(); ++i)
    out += (i ? ", " : " ") + versions[i];
  out += "\n";
  // By source: what the sweep was given, what the scenarios say, defaults.
  std::map<std::string, std::string> by_source;
  std::string differ;
  for (const SettingRecord& s : user_settings()) {
    if (!s.changes_results) continue;
    const Json& v = common[s.name];
    if (v.is_array()) {
      differ += (differ.empty() ? " " : ", ") + s.name;
    } else if (v.is_object() && v.contains("value")) {
      std::string& line = by_source[v.value("source", "default")];
      line +=
          (line.empty() ? " " : ", ") + s.name + " " + s.value_text(v["value"]);
    }
  }
  for (const auto& [source, heading] :
       {std::pair<std::string, std::string>{"option", "given"},
        {"scenario", "from the scenarios"},
        {"default", "at their defaults"}})
    if (by_source.count(source))
      out += "settings " + heading + ":" + by_source[source] + "\n";
  if (!differ.empty())
    out += "settings that differ between cells:" + differ + "\n";
  return out;
}

std::string summary_table(const std::vector<SweepSummaryRow>& rows,
                          bool with_timings) {
  std::vector<std::vector<std::string>> table = {
      {"group", "N", "M", "cells", "failed"}};
  if (with_timings) table[0].insert(table[0].end(), {"mean s", "max s"});
  table[0].insert(table[0].end(), {"iterations", "planned", "executed",
                                   "unproven", "max gap", "cut by time"});
  for (const SweepSummaryRow& r : rows) {
    std::vector<std::string> line = {
        r.group, r.n > 0 ? std::to_string(r.n) : "-",
        r.m > 0 ? std::to_string(r.m) : "-", std::to_string(r.cells),
        std::to_string(r.failures)};
    if (with_timings)
      line.insert(line.end(),
                  {fixed(r.mean_seconds, 1), fixed(r.max_seconds, 1)});
    line.insert(line.end(),
                {fixed(r.mean_iterations, 2), fixed(r.mean_planned, 3),
                 fixed(r.mean_executed, 3), fixed(r.unproven_rounds, 0),
                 percent(r.max_gap), fixed(r.time_limited, 0)});
    table.push_back(std::move(line));
  }
  std::vector<size_t> width(table[0].size(), 0);
  for (const auto& line : table)
    for (size_t c = 0; c < line.size(); ++c)
      width[c] = std::max(width[c], line[c].size());
  std::string out;
  for (const auto& line : table) {
    std::string text;
    for (size_t c = 0; c < line.size(); ++c) {
      const std::string pad(width[c] - line[c].size(), ' ');
      // The group column is left-aligned, the numbers right-aligned.
      text += c == 0 ? line[c] + pad : "  " + pad + line[c];
    }
    out += text + "\n";
  }
  return out;
}

std::string summary_svg(const std::vector<SweepSummaryRow>& rows) {
  ChartPanel time, iterations;
  time.title = "Run time";
  time.y_label = "mean run time (s)";
  iterations.title = "Iterations";
  iterations.y_label = "mean iterations";
  for (ChartPanel* panel : {&time, &iterations}) {
    panel->x_label = "robots per class M";
    panel->y_min = 0;
  }
  std::map<int, size_t> series;            // N -> series index
  for (const SweepSummaryRow& r : rows) {  // sorted by (N, M)
    if (r.n <= 0) continue;
    auto [it, fresh] = series.emplace(r.n, time.series.size());
    for (auto [panel, y] : {std::pair{&time, r.mean_seconds},
                            std::pair{&iterations, r.mean_iterations}}) {
      if (fresh) {
        panel->series.emplace_back();
        panel->series.back().name = "N = " + std::to_string(r.n);
      }
      panel->series[it->second].x.push_back(r.m);
      panel->series[it->second].y.push_back(y);
    }
  }
  if (series.empty()) return "";
  return render_charts_svg({time, iterations});
}

}  // namespace catlas
