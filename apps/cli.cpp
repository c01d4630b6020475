// Helpers shared by the subcommands.
#include "cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "catlas/error.hpp"
#include "catlas/io.hpp"
#include "catlas/limits.hpp"
#include "catlas/scenario.hpp"

namespace catlas::cli {

void print_robots_without_walk(const Scenario& sc, const std::string& prefix,
                               std::ostream& out) {
  for (int j : robots_without_walk(sc))
    out << prefix << ": robot '" << sc.robots[j].id << "' starts at '"
        << sc.env.state(sc.robots[j].start).id
        << "', from which no walk is at a state at step K = " << sc.horizon
        << " (a robot waits only on a self-loop; docs/formulation.md section "
           "3), so no round has a plan\n";
}

std::string format_number(double x, int max_digits) {
  if (std::isfinite(x) && x == std::round(x) && std::fabs(x) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", x == 0 ? 0.0 : x);
    return buf;
  }
  char buf[40];
  for (int digits = 1; digits <= max_digits; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

CLI::Validator finite_number(double lo, double hi, bool lo_open) {
  hi = std::min(hi, kMaxMagnitude);
  const std::string range = (lo_open ? "> " : ">= ") + format_number(lo) +
                            " and <= " + format_number(hi);
  return CLI::Validator(
      [lo, hi, lo_open, range](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const bool number = !text.empty() && end && *end == '\0';
        if (!number || !std::isfinite(v) || (lo_open ? v <= lo : v < lo) ||
            v > hi)
          return "expected a finite number " + range + ", got '" + text + "'";
        return {};
      },
      "NUMBER");
}

CLI::Validator file_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty()) return "expected a file name, got ''";
        return {};
      },
      "");
}

CLI::Validator travel_risk_level() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const double v = std::strtod(text.c_str(), nullptr);
        if (v >= 1)
          return "expected a travel risk >= 0 and < 1, got '" + text + "'";
        return {};
      },
      "");
}

namespace {

// The value of a setting's option text, or why it is none (the message
// CLI11 prints after "--flag: ").
std::optional<nlohmann::json> parse_setting(const SettingRecord& s,
                                            const std::string& text,
                                            std::string& why) {
  const std::string got = ", got '" + text + "'";
  switch (s.type) {
    case SettingType::kSwitch:
      if (text == "on" || text == "off") return nlohmann::json(text == "on");
      why = "expected on or off" + got;
      return std::nullopt;
    case SettingType::kFlag:
      return nlohmann::json(true);
    case SettingType::kSeed: {
      errno = 0;
      const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
      if (text.empty() ||
          text.find_first_not_of("0123456789") != std::string::npos ||
          errno == ERANGE) {
        why = "expected an integer >= 0 and <= 18446744073709551615" + got;
        return std::nullopt;
      }
      return nlohmann::json(v);
    }
    case SettingType::kInteger: {
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(text.c_str(), &end, 10);
      const bool number = !text.empty() && end && *end == '\0' && errno == 0;
      if (!number || v < s.lo || v > s.hi) {
        why = "expected an integer >= " + format_number(s.lo) +
              " and <= " + format_number(s.hi) + got;
        return std::nullopt;
      }
      return nlohmann::json(static_cast<int>(v));
    }
    case SettingType::kNumber: {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      const bool number = !text.empty() && end && *end == '\0';
      const double hi = std::min(s.hi, kMaxMagnitude);
      if (!number || !std::isfinite(v) || (s.lo_open ? v <= s.lo : v < s.lo) ||
          (s.hi_open ? v >= hi : v > hi)) {
        why = "expected " + (s.noun.empty() ? "a finite number" : s.noun) +
              (s.lo_open ? " > " : " >= ") + format_number(s.lo) +
              (s.hi_open ? " and < " : " and <= ") + format_number(hi) + got;
        return std::nullopt;
      }
      return nlohmann::json(v);
    }
  }
  why = "unknown setting type";
  return std::nullopt;
}

bool is_limit(Setting id) { return id >= Setting::kMaxFileSize; }

}  // namespace

std::string setting_help(const SettingRecord& s, const std::string& command) {
  if (s.type == SettingType::kFlag) return s.help;
  std::string text;
  if (const CommandDefault* own = s.own_default(command))
    text = own->text.empty() ? s.value_text(own->value) : own->text;
  else if (!s.scenario_key.empty())
    text = "the scenario's " + s.scenario_key + ", else " +
           s.value_text(s.default_value);
  else
    text = s.value_text(s.default_value);
  return s.help + " (default: " + text + ")";
}

SettingOptions::SettingOptions(CLI::App& app, std::string command)
    : command_(std::move(command)) {
  CLI::Option_group* limits = nullptr;
  for (const SettingRecord& s : user_settings()) {
    if (!s.in(command_) || s.flag.empty()) continue;
    Entry e;
    e.id = s.id;
    if (is_limit(s.id) && !limits)
      limits = app.add_option_group("Limits",
                                    "Input limits, checked before the work "
                                    "starts (docs/limits.md)");
    const std::string help = setting_help(s, command_);
    if (s.type == SettingType::kFlag) {
      e.flag = std::make_shared<bool>(false);
      e.option = is_limit(s.id) ? limits->add_flag(s.flag, *e.flag, help)
                                : app.add_flag(s.flag, *e.flag, help);
    } else {
      e.text = std::make_shared<std::string>();
      const SettingRecord* record = &s;
      e.option = is_limit(s.id) ? limits->add_option(s.flag, *e.text, help)
                                : app.add_option(s.flag, *e.text, help);
      e.option->type_name(s.type == SettingType::kSwitch ? "on|off" : s.metavar)
          ->check(CLI::Validator(
              [record](std::string& text) -> std::string {
                std::string why;
                parse_setting(*record, text, why);
                return why;
              },
              ""));
    }
    entries_.push_back(e);
  }
}

SettingValues SettingOptions::given() const {
  SettingValues out;
  for (const Entry& e : entries_) {
    if (e.option->count() == 0) continue;
    const SettingRecord& s = setting_record(e.id);
    std::string why;
    const std::optional<nlohmann::json> value =
        e.flag ? nlohmann::json(*e.flag) : parse_setting(s, *e.text, why);
    CATLAS_CHECK(value.has_value(), s.flag + ": " + why);
    out[e.id] = {*value, SettingSource::kOption};
  }
  return out;
}

bool SettingOptions::is_given(Setting id) const {
  for (const Entry& e : entries_)
    if (e.id == id) return e.option->count() > 0;
  return false;
}

void apply_limits(const SettingValues& values) {
  auto value = [&](Setting id) {
    const auto it = values.find(id);
    return it != values.end() ? it->second.value
                              : setting_record(id).default_value;
  };
  InputLimits limits;
  limits.max_file_bytes = static_cast<std::int64_t>(
      std::llround(value(Setting::kMaxFileSize).get<double>() * (1 << 20)));
  limits.max_json_depth = value(Setting::kMaxJsonDepth).get<int>();
  limits.max_horizon = value(Setting::kMaxHorizon).get<int>();
  limits.max_states = value(Setting::kMaxStates).get<int>();
  limits.max_robots = value(Setting::kMaxRobots).get<int>();
  const nlohmann::json memory = value(Setting::kMaxMemory);
  limits.max_memory_bytes =
      memory.is_null() ? 0 : memory.get<double>() * (1 << 20);
  set_input_limits(limits);
}

void SettingOptions::apply_limits() const { cli::apply_limits(given()); }

std::vector<std::string> SettingOptions::limit_arguments() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_)
    if (is_limit(e.id) && e.option->count() > 0) {
      out.push_back(setting_record(e.id).flag);
      out.push_back(*e.text);
    }
  return out;
}

SettingValues SettingOptions::with(const SettingOptions& sub) const {
  SettingValues out = given();
  for (const auto& [id, v] : sub.given()) out[id] = v;
  return out;
}

std::shared_ptr<SettingOptions> add_setting_options(
    CLI::App& app, const std::string& command) {
  return std::make_shared<SettingOptions>(app, command);
}

void write_json_file(const std::string& path, const nlohmann::json& j) {
  write_text_file(path, j.dump(2) + "\n");
}

namespace {

// 0 when a new file can be created at `path` (which is created and removed
// again), else the errno of the attempt. A file already there is left alone.
int probe_new_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return 0;
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wbx");
  if (!f) return errno != 0 ? errno : EACCES;
  std::fclose(f);
  std::remove(path.c_str());
  return 0;
}

// Whether `path` names the same existing file as one of `inputs`.
template <typename Inputs>
bool is_input(const std::string& path, const Inputs& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty() || !fs::exists(path, ec)) return false;
  for (const std::string& input : inputs)
    if (!input.empty() && fs::exists(input, ec) &&
        fs::equivalent(path, input, ec))
      return true;
  return false;
}

}  // namespace

void check_output_file(const std::string& path, const std::string& option) {
  if (path.empty()) return;
  std::error_code ec;
  // The file is written as PATH.tmp, then renamed into place.
  const int error = std::filesystem::is_directory(path, ec)
                        ? EISDIR
                        : probe_new_file(path + ".tmp");
  if (error != 0)
    throw InputError("cli.output", SourceLocation{path, 0, 0, {}},
                     "cannot write the file given with " + option + ": " +
                         std::strerror(error));
}

void check_output_folder(const std::string& dir, const std::string& option,
                         const std::string& id) {
  namespace fs = std::filesystem;
  if (dir.empty()) return;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(id, SourceLocation{dir, 0, 0, {}},
                     "expected a folder for " + option + ", found a file");
  fs::create_directories(dir, ec);
  int error = ec ? ec.value() : 0;
  if (error == 0 && !fs::is_directory(dir, ec)) error = ENOTDIR;
  if (error == 0)
    error = probe_new_file((fs::path(dir) / ".catlas-write-test").string());
  if (error != 0)
    throw InputError(id, SourceLocation{dir, 0, 0, {}},
                     "cannot write into the folder given with " + option +
                         ": " + std::strerror(error));
}

void guard_output(const std::string& output,
                  std::initializer_list<std::string> inputs) {
  if (output.empty()) return;
  for (const std::string& path : {output, output + ".tmp"})
    if (is_input(path, inputs))
      throw InputError("cli.overwrite_input", SourceLocation{path, 0, 0, {}},
                       "refusing to overwrite an input file with output");
}

void guard_folder_output(const std::string& option, const std::string& dir,
                         const std::function<bool(const std::string&)>& writes,
                         const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return;  // nothing in it yet
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    std::string name = fs::path(input).filename().string();
    const std::string tmp = ".tmp";
    const bool temporary =
        name.size() > tmp.size() &&
        name.compare(name.size() - tmp.size(), tmp.size(), tmp) == 0;
    const std::string written =
        temporary ? name.substr(0, name.size() - tmp.size()) : name;
    const std::string path = (fs::path(dir) / name).string();
    if (is_input(path, inputs) && writes(written))
      throw InputError("cli.overwrite_input", SourceLocation{path, 0, 0, {}},
                       "refusing to overwrite an input file with output (" +
                           option + " writes " + written + " into " + dir +
                           (temporary ? ", through " + name : std::string()) +
                           ")");
  }
}

}  // namespace catlas::cli
