// The table of user settings (include/catlas/settings.hpp, docs/settings.md).
#include "catlas/settings.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "catlas/error.hpp"
#include "catlas/limits.hpp"

#ifndef CATLAS_VERSION
#error "CATLAS_VERSION must be defined (CMakeLists.txt)"
#endif

namespace catlas {
namespace {

using Json = nlohmann::json;

constexpr double kIntMax = INT_MAX;
constexpr double kSeedMax = 18446744073709551615.0;

// The shortest text (at most 17 significant digits) that reads back as x;
// integers without a decimal point.
std::string number_text(double x) {
  if (std::isfinite(x) && x == std::round(x) && std::fabs(x) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", x == 0 ? 0.0 : x);
    return buf;
  }
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::vector<SettingRecord> make_table() {
  // The commands that read input files: all of them take the limits.
  const std::vector<std::string> kReaders = {
      "validate", "check", "plan", "run", "render", "sweep", "sweep merge"};
  // The commands that may build a round's model (or replay a plan) take
  // --max-memory.
  const std::vector<std::string> kPlanners = {"check", "plan", "run", "sweep"};
  std::vector<SettingRecord> t;
  auto add = [&t](Setting id, std::string name, std::string scenario_key,
                  std::string flag, std::string python, std::string metavar,
                  SettingType type, double lo, double hi, Json default_value,
                  std::string help, std::vector<std::string> commands) {
    SettingRecord r;
    r.id = id;
    r.name = std::move(name);
    r.scenario_key = std::move(scenario_key);
    r.flag = std::move(flag);
    r.python = std::move(python);
    r.metavar = std::move(metavar);
    r.type = type;
    r.lo = lo;
    r.hi = hi;
    // Numbers are doubles, so that a default equals a value read back.
    r.default_value = type == SettingType::kNumber && default_value.is_number()
                          ? Json(default_value.get<double>())
                          : std::move(default_value);
    r.help = std::move(help);
    r.commands = std::move(commands);
    CATLAS_CHECK(static_cast<size_t>(id) == t.size(),
                 "the table of settings is in the order of Setting");
    t.push_back(std::move(r));
    return &t.back();
  };
  using T = SettingType;
  SettingRecord* r = nullptr;

  // --- the solver ---
  r = add(Setting::kTimeLimit, "time_limit_s", "solver.time_limit_s",
          "--time-limit", "time_limit", "S", T::kNumber, 0, kMaxMagnitude, 60,
          "Wall-clock limit of a planning round, in seconds (it returns "
          "within the limit plus max(2 s, 5 %))",
          {"plan", "run", "sweep"});
  r->lo_open = true;
  add(Setting::kGap, "mip_gap", "solver.mip_gap", "--gap", "gap", "G",
      T::kNumber, 0, kMaxMagnitude, 0.001,
      "Relative MIP gap within which a round counts as proven optimal",
      {"plan", "run", "sweep"});
  r = add(Setting::kThreads, "threads", "solver.threads", "--threads",
          "threads", "N", T::kInteger, 1, kMaxThreads, 2, "Solver threads",
          {"plan", "run", "sweep"});
  r->changes_results = false;
  r->command_defaults = {{"sweep", nullptr, "max(1, cores / jobs) per worker"}};
  r = add(Setting::kIsolate, "isolate", "solver.isolate", "--isolate", "", "",
          T::kSwitch, 0, 1, true,
          "Solve in a child process, so that a crash inside the solver fails "
          "that solve (status solver_failed), not the run",
          {"plan", "run", "sweep"});
  r->changes_results = false;
  r->command_defaults = {
      {"sweep", false,
       "off: each worker solves in its own process, and one killed by a "
       "signal is resumed once with on"}};

  // --- the search (docs/planner.md) ---
  add(Setting::kHeuristic, "heuristic", "solver.heuristic", "--heuristic",
      "heuristic", "", T::kSwitch, 0, 1, true,
      "Build a constructive plan first and hand it to CBC as a MIP start "
      "(off: CBC alone on the plain model)",
      {"plan", "run", "sweep"});
  add(Setting::kUntilCases, "until_cases", "solver.until_cases",
      "--until-cases", "until_cases", "", T::kSwitch, 0, 1, true,
      "Solve a formula with an until at time 0 one switch time at a time, "
      "the best ceiling first (off: the whole formula in one model)",
      {"plan", "run", "sweep"});
  add(Setting::kUntilSearch, "until_search", "solver.until_search",
      "--until-search", "until_search", "", T::kSwitch, 0, 1, true,
      "With the until cases and the start, when the cases have no LP bounds "
      "(a backend without them): a search of the whole model, branching on "
      "the switch first (200 nodes), before a second case",
      {"plan", "run", "sweep"});

  // --- the loop and the objective ---
  r = add(Setting::kAlpha, "alpha", "loop.alpha", "--alpha", "alpha", "A",
          T::kNumber, 0, kMaxMagnitude, 1.0,
          "Exploration weight alpha of the first round (alpha0; the loop "
          "multiplies it by decay after every iteration)",
          {"plan", "run", "sweep"});
  r->command_defaults = {
      {"plan", 0.0,
       "0, one round without the exploration reward; the loop's first "
       "round takes loop.alpha"}};
  add(Setting::kDecay, "decay", "loop.decay", "--decay", "", "D", T::kNumber, 0,
      1, 0.8, "alpha *= decay after every iteration", {"run", "sweep"});
  add(Setting::kExplorationWeight, "exploration_weight",
      "loop.exploration_weight", "--exploration-weight", "exploration_weight",
      "W", T::kNumber, 0, kMaxMagnitude, 1.0,
      "w in J_sat + w*alpha*J_exp (1 = the paper's equation, 0.001 = the "
      "paper's code)",
      {"plan", "run", "sweep"});
  add(Setting::kTravelPenalty, "travel_penalty", "", "--travel-penalty",
      "travel_penalty", "L", T::kNumber, 0, kMaxMagnitude, 0.0,
      "lambda: subtract lambda * travel time of every move from the "
      "objective",
      {"plan"});
  add(Setting::kMaxIterations, "max_iterations", "loop.max_iterations",
      "--max-iterations", "max_iterations", "N", T::kInteger, 0, kIntMax, 20,
      "Most iterations of the loop (0: none; with --oracle only the oracle "
      "round)",
      {"run", "sweep"});
  add(Setting::kPatience, "patience", "loop.patience", "--patience", "", "N",
      T::kInteger, 1, kIntMax, 2,
      "Converged when the planned satisfaction changed by less than the "
      "tolerance this many times in a row (and executed = planned)",
      {"run", "sweep"});
  add(Setting::kTolerance, "tolerance", "loop.tolerance", "--tolerance", "",
      "EPS", T::kNumber, 0, kMaxMagnitude, 1e-6,
      "The change of the planned satisfaction that counts as none",
      {"run", "sweep"});
  add(Setting::kSeed, "seed", "loop.seed", "--seed", "seed", "N", T::kSeed, 0,
      kSeedMax, 1, "Seed of the simulator's measurement noise", {"run"});
  r = add(Setting::kRisk, "risk", "loop.risk", "--risk", "risk", "EPS",
          T::kNumber, 0, 0.5, 0.0,
          "Risk level: plan on the stock each state holds with probability "
          ">= 1 - risk under the belief (0: the mean)",
          {"plan", "run", "sweep"});
  r->hi_open = true;
  r->noun = "a risk level";
  r->command_defaults = {
      {"plan", 0.0,
       "0, the stocks as given; the loop's rounds take loop.risk"}};
  r = add(Setting::kRepair, "repair", "", "--repair", "repair", "", T::kSwitch,
          0, 1, true,
          "Replan the rest of the horizon when a pickup finds less than the "
          "plan expected",
          {"run", "sweep"});
  r->command_defaults = {
      {"sweep", false, "off, as sweeps ran before repair existed"}};
  add(Setting::kOracle, "oracle", "", "--oracle", "oracle", "", T::kFlag, 0, 1,
      false,
      "Finish with a round planned on the truth (alpha 0) as the reference",
      {"run", "sweep"});

  // --- the input limits (docs/limits.md) ---
  r = add(Setting::kMaxFileSize, "max_file_size", "", "--max-file-size", "",
          "MIB", T::kNumber, 0, 1 << 20, 256, "Largest input file read, in MiB",
          kReaders);
  r->lo_open = true;
  add(Setting::kMaxJsonDepth, "max_json_depth", "", "--max-json-depth", "", "N",
      T::kInteger, 1, 10000, 100,
      "Deepest nesting of arrays and objects in a JSON file", kReaders);
  add(Setting::kMaxHorizon, "max_horizon", "", "--max-horizon", "", "K",
      T::kInteger, 1, kMaxHorizonCeiling, 100000,
      "Largest horizon K of a specification", kReaders);
  add(Setting::kMaxStates, "max_states", "", "--max-states", "", "N",
      T::kInteger, 1, 100000000, 1000000, "Most states of an environment",
      kReaders);
  add(Setting::kMaxRobots, "max_robots", "", "--max-robots", "", "N",
      T::kInteger, 1, 10000000, 10000, "Most robots of a scenario", kReaders);
  r = add(Setting::kMaxMemory, "max_memory", "", "--max-memory", "", "MIB",
          T::kNumber, 0, kMaxMagnitude, nullptr,
          "Most memory the model of a round (or the monitor's replay) may be "
          "estimated to need, in MiB",
          kPlanners);
  r->lo_open = true;
  r->default_text = "half the physical memory";
  for (SettingRecord& s : t)
    if (s.id >= Setting::kMaxFileSize) s.changes_results = false;
  return t;
}

}  // namespace

bool SettingRecord::in(const std::string& command) const {
  for (const std::string& c : commands)
    if (c == command) return true;
  return false;
}

const CommandDefault* SettingRecord::own_default(
    const std::string& command) const {
  for (const CommandDefault& d : command_defaults)
    if (d.command == command) return &d;
  return nullptr;
}

const nlohmann::json& SettingRecord::default_for(
    const std::string& command) const {
  const CommandDefault* own = own_default(command);
  return own ? own->value : default_value;
}

std::string SettingRecord::range_text() const {
  if (type == SettingType::kSwitch || type == SettingType::kFlag)
    return "on or off";
  std::string text = (lo_open ? "> " : ">= ") + number_text(lo);
  const bool bounded = type == SettingType::kNumber    ? hi < kMaxMagnitude
                       : type == SettingType::kInteger ? hi < kIntMax
                                                       : false;
  if (bounded) text += (hi_open ? " and < " : " and <= ") + number_text(hi);
  return text;
}

std::string SettingRecord::value_text(const nlohmann::json& value) const {
  if (value.is_boolean()) return value.get<bool>() ? "on" : "off";
  if (value.is_number_unsigned())
    return std::to_string(value.get<unsigned long long>());
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  if (value.is_number()) return number_text(value.get<double>());
  if (value.is_null()) return default_text.empty() ? "none" : default_text;
  return value.dump();
}

std::string SettingRecord::check(const nlohmann::json& value) const {
  const std::string what = !noun.empty()                  ? noun
                           : type == SettingType::kNumber ? "a number"
                                                          : "an integer";
  switch (type) {
    case SettingType::kSwitch:
    case SettingType::kFlag:
      return value.is_boolean() ? "" : "expected true or false";
    case SettingType::kSeed:
      if (value.is_number_unsigned() ||
          (value.is_number_integer() && value.get<long long>() >= 0))
        return "";
      return "expected an integer >= 0 and < 2^64";
    case SettingType::kInteger: {
      if (!value.is_number_integer()) return "expected an integer";
      const double v = value.is_number_unsigned()
                           ? static_cast<double>(value.get<std::uint64_t>())
                           : static_cast<double>(value.get<long long>());
      if (v < lo || v > hi) return "expected " + what + " " + range_text();
      return "";
    }
    case SettingType::kNumber: {
      if (!value.is_number()) return "expected a number";
      const double v = value.get<double>();
      const bool inside = std::isfinite(v) && (lo_open ? v > lo : v >= lo) &&
                          (hi_open ? v < hi : v <= hi) &&
                          std::fabs(v) <= kMaxMagnitude;
      return inside ? "" : "expected " + what + " " + range_text();
    }
  }
  return "expected a value";
}

const std::vector<SettingRecord>& user_settings() {
  static const std::vector<SettingRecord> table = make_table();
  return table;
}

const SettingRecord& setting_record(Setting id) {
  return user_settings().at(static_cast<size_t>(id));
}

const SettingRecord* find_setting(const std::string& name) {
  for (const SettingRecord& r : user_settings())
    if (r.name == name) return &r;
  return nullptr;
}

double setting_default(Setting id) {
  const Json& v = setting_record(id).default_value;
  CATLAS_CHECK(v.is_number() || v.is_boolean(),
               "setting_default: " + setting_record(id).name +
                   " has no number for a default");
  return v.is_boolean() ? (v.get<bool>() ? 1.0 : 0.0) : v.get<double>();
}

SettingField SettingField::of(double& x) {
  SettingField f;
  f.number = &x;
  return f;
}
SettingField SettingField::of(int& x) {
  SettingField f;
  f.integer = &x;
  return f;
}
SettingField SettingField::of(bool& x) {
  SettingField f;
  f.boolean = &x;
  return f;
}
SettingField SettingField::of(unsigned long long& x) {
  SettingField f;
  f.seed = &x;
  return f;
}

nlohmann::json SettingField::get() const {
  if (number) return *number;
  if (integer) return *integer;
  if (boolean) return *boolean;
  if (seed) return *seed;
  return nullptr;
}

void SettingField::set(const nlohmann::json& value) const {
  if (number) *number = value.get<double>();
  if (integer) *integer = value.get<int>();
  if (boolean) *boolean = value.get<bool>();
  if (seed) *seed = value.get<unsigned long long>();
}

nlohmann::json setting_to_json(const SettingRecord& r) {
  static const char* const kTypes[] = {"number", "integer", "seed", "switch",
                                       "flag"};
  auto text_or_null = [](const std::string& t) {
    return t.empty() ? Json(nullptr) : Json(t);
  };
  Json defaults = Json::object();
  for (const CommandDefault& d : r.command_defaults)
    defaults[d.command] = {{"value", d.value}, {"text", d.text}};
  Json lo = r.lo, hi = r.hi;
  if (r.type == SettingType::kSeed)
    hi = std::numeric_limits<std::uint64_t>::max();
  if (r.type != SettingType::kNumber && r.type != SettingType::kSeed) {
    lo = static_cast<long long>(r.lo);
    hi = static_cast<long long>(r.hi);
  }
  return {{"name", r.name},
          {"scenario", text_or_null(r.scenario_key)},
          {"flag", text_or_null(r.flag)},
          {"python", text_or_null(r.python)},
          {"type", kTypes[static_cast<int>(r.type)]},
          {"minimum", lo},
          {"maximum", hi},
          {"exclusive_minimum", r.lo_open},
          {"exclusive_maximum", r.hi_open},
          {"range", r.range_text()},
          {"default", r.default_value},
          {"default_text", text_or_null(r.default_text)},
          {"help", r.help},
          {"commands", r.commands},
          {"command_defaults", defaults},
          {"changes_results", r.changes_results}};
}

std::string settings_markdown() {
  std::string out =
      "| setting | scenario key | option | Python | range | default | "
      "meaning |\n|---|---|---|---|---|---|---|\n";
  auto code = [](const std::string& t) {
    return t.empty() ? std::string("—") : "`" + t + "`";
  };
  for (const SettingRecord& r : user_settings()) {
    std::string option = code(r.flag);
    if (!r.flag.empty()) {
      std::string commands;
      for (const std::string& c : r.commands)
        commands += (commands.empty() ? "" : ", ") + c;
      option += " (" + commands + ")";
    }
    std::string defaults = r.value_text(r.default_value);
    if (r.type == SettingType::kSwitch || r.type == SettingType::kFlag)
      defaults = r.default_value == true ? "on" : "off";
    for (const CommandDefault& d : r.command_defaults)
      defaults += "; " + d.command + ": " +
                  (d.text.empty() ? r.value_text(d.value) : d.text);
    out += "| `" + r.name + "` | " + code(r.scenario_key) + " | " + option +
           " | " + code(r.python) + " | " + r.range_text() + " | " + defaults +
           " | " + r.help + (r.changes_results ? "" : "; changes no result") +
           " |\n";
  }
  return out;
}

const char* version() { return CATLAS_VERSION; }

const char* to_string(SettingSource source) {
  switch (source) {
    case SettingSource::kDefault:
      return "default";
    case SettingSource::kScenario:
      return "scenario";
    case SettingSource::kOption:
      return "option";
  }
  return "default";
}

nlohmann::json settings_to_json(const SettingValues& values) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [id, v] : values)
    out[setting_record(id).name] = {{"value", v.value},
                                    {"source", to_string(v.source)}};
  return out;
}

nlohmann::json provenance_to_json(const Provenance& p) {
  nlohmann::json scenario = {{"file", p.scenario_file}};
  if (!p.scenario_hash.empty()) scenario["hash"] = p.scenario_hash;
  return {{"catlas", version()},
          {"command", p.command},
          {"scenario", std::move(scenario)},
          {"settings", settings_to_json(p.settings)}};
}

}  // namespace catlas
