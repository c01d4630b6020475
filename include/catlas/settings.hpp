// The user settings (docs/settings.md): one record per setting, with its
// name in result files, its key in scenario files, its command-line flag,
// its Python keyword, its range, its default and its help. The scenario
// reader (and so `catlas schema`), the commands plan, run and sweep, the
// sweep's arguments to its runs and the journal of a run read this table;
// the typed structs (LoopSettings, SolverSettings, InputLimits, ...) take
// their defaults from it.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace catlas {

/// The user settings, in the order of the table (user_settings()).
enum class Setting {
  kTimeLimit,
  kGap,
  kThreads,
  kIsolate,
  kHeuristic,
  kUntilCases,
  kUntilSearch,
  kAlpha,
  kDecay,
  kExplorationWeight,
  kTravelPenalty,
  kMaxIterations,
  kPatience,
  kTolerance,
  kSeed,
  kRisk,
  kRepair,
  kOracle,
  kMaxFileSize,
  kMaxJsonDepth,
  kMaxHorizon,
  kMaxStates,
  kMaxRobots,
  kMaxMemory,
};

/// What a setting's value is.
enum class SettingType {
  kNumber,   ///< a finite real number (JSON number)
  kInteger,  ///< a whole number that fits an int
  kSeed,     ///< a whole number 0 .. 2^64 - 1
  kSwitch,   ///< `on|off` on the command line, a boolean elsewhere
  kFlag,     ///< a flag without a value on the command line, a boolean
};

/// A command whose default differs from the record's on purpose; --help
/// shows it.
struct CommandDefault {
  std::string command;   ///< "plan", "run", "sweep"
  nlohmann::json value;  ///< its default; null when `text` says it
  std::string text;      ///< how --help states it, with the reason
};

/// One user setting.
struct SettingRecord {
  Setting id = Setting::kTimeLimit;
  /// Its name in result files, journals and sweep records: the scenario
  /// key's last part where scenarios hold it ("time_limit_s").
  std::string name;
  /// Its key in scenario files ("solver.time_limit_s"); empty when
  /// scenarios do not hold it.
  std::string scenario_key;
  /// Its command-line option ("--time-limit"); empty when none.
  std::string flag;
  /// Its keyword in catlas.plan or catlas.run; empty when they take none.
  std::string python;
  std::string metavar;  ///< the value's name in --help ("S")
  SettingType type = SettingType::kNumber;
  /// The range: lo ≤ value ≤ hi, lo excluded with lo_open, hi excluded with
  /// hi_open. Numbers stay within ±kMaxMagnitude.
  double lo = 0;
  double hi = 0;
  bool lo_open = false;
  bool hi_open = false;
  /// The default; null when there is none to state (`default_text` says
  /// what is used).
  nlohmann::json default_value;
  std::string default_text;
  /// What messages call a value ("a risk level"); empty: "a number",
  /// "an integer".
  std::string noun;
  std::string help;
  /// The commands that take `flag`, and those among them whose default
  /// differs from `default_value`.
  std::vector<std::string> commands;
  std::vector<CommandDefault> command_defaults;
  /// Whether the setting can change a run's results (not: threads,
  /// isolation, input limits); `catlas sweep` refuses to mix results of
  /// different values of these.
  bool changes_results = true;

  /// Whether `command` takes the flag.
  bool in(const std::string& command) const;
  /// The command's default (its CommandDefault, else default_value) and
  /// whether the command has its own.
  const nlohmann::json& default_for(const std::string& command) const;
  const CommandDefault* own_default(const std::string& command) const;
  /// The range as text: ">= 0", "> 0 and <= 1000000000", ">= 0 and < 0.5".
  std::string range_text() const;
  /// A value as the command line writes it: "60", "0.001", "on", "off";
  /// null as `default_text`.
  std::string value_text(const nlohmann::json& value) const;
  /// Why `value` is not a value of this setting ("" when it is one): its
  /// type, then its range.
  std::string check(const nlohmann::json& value) const;
};

/// The table: every user setting, once.
const std::vector<SettingRecord>& user_settings();
/// The record of `id`.
const SettingRecord& setting_record(Setting id);
/// The record whose name is `name`, or null.
const SettingRecord* find_setting(const std::string& name);
/// The default of a setting whose default is a number, an integer or a
/// boolean (1 / 0): what the typed structs are initialised with.
double setting_default(Setting id);

/// Where a setting's value lives in a typed struct (LoopSettings,
/// SolverSettings, LoopOptions, ...): one of the pointers is set, or none
/// when the struct does not hold the setting.
struct SettingField {
  double* number = nullptr;
  int* integer = nullptr;
  bool* boolean = nullptr;
  unsigned long long* seed = nullptr;
  static SettingField of(double& x);
  static SettingField of(int& x);
  static SettingField of(bool& x);
  static SettingField of(unsigned long long& x);
  bool empty() const { return !number && !integer && !boolean && !seed; }
  /// The field's value as JSON (null when empty).
  nlohmann::json get() const;
  /// Sets the field from a value of its setting (SettingRecord::check
  /// accepts it); nothing when empty.
  void set(const nlohmann::json& value) const;
};

/// A record as JSON (`catlas settings --json`, Python's catlas._settings()):
/// {"name", "scenario", "flag", "python" (null when none), "type",
///  "minimum", "maximum", "exclusive_minimum", "exclusive_maximum", "range",
///  "default", "default_text", "help", "commands", "command_defaults":
///  {command: {"value", "text"}}, "changes_results"}.
nlohmann::json setting_to_json(const SettingRecord& record);

/// The table as a Markdown table (`catlas settings`, docs/settings.md).
std::string settings_markdown();

/// The catlas version ("0.1.0"), as `catlas --version` prints it.
const char* version();

/// Where the value of a setting in force came from.
enum class SettingSource {
  kDefault,   ///< the table's default (or the command's own, on purpose)
  kScenario,  ///< the scenario file gives it
  kOption,    ///< a command-line option (or a Python keyword)
};
/// "default", "scenario", "option".
const char* to_string(SettingSource source);

/// A setting's value in force and where it came from.
struct SettingValue {
  nlohmann::json value;
  SettingSource source = SettingSource::kDefault;
};

/// Values of settings, in the order of the table.
using SettingValues = std::map<Setting, SettingValue>;

/// {"name": {"value": v, "source": "scenario"}, ...}.
nlohmann::json settings_to_json(const SettingValues& values);

/// What a run, a round or a sweep cell ran with (docs/result-format.md):
/// the catlas version, the command, the scenario file and the hash of its
/// bytes, and every setting in force with its source.
struct Provenance {
  std::string command;
  std::string scenario_file;
  std::string scenario_hash;  ///< content_hash of the file ("" if none)
  SettingValues settings;
};

/// {"catlas": version, "command", "scenario": {"file", "hash"},
///  "settings": settings_to_json(...)}.
nlohmann::json provenance_to_json(const Provenance& provenance);

}  // namespace catlas
