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

CLI::Validator risk_level() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const double v = std::strtod(text.c_str(), nullptr);
        if (v >= 0.5)
          return "expected a risk level >= 0 and < 0.5, got '" + text + "'";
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

void LimitOptions::apply() const {
  InputLimits limits;
  limits.max_file_bytes =
      static_cast<std::int64_t>(std::llround(file_mib * (1 << 20)));
  limits.max_json_depth = json_depth;
  limits.max_horizon = horizon;
  limits.max_states = states;
  limits.max_robots = robots;
  limits.max_memory_bytes = memory_mib * (1 << 20);
  set_input_limits(limits);
}

std::vector<std::string> LimitOptions::given() const {
  std::vector<std::string> out;
  for (const auto& [name, option] : options)
    if (option->count() > 0) {
      out.push_back(name);
      out.push_back(option->as<std::string>());
    }
  return out;
}

std::shared_ptr<LimitOptions> add_limit_options(CLI::App& app, bool memory) {
  auto o = std::make_shared<LimitOptions>();
  const InputLimits defaults;
  o->file_mib = static_cast<double>(defaults.max_file_bytes) / (1 << 20);
  o->json_depth = defaults.max_json_depth;
  o->horizon = defaults.max_horizon;
  o->states = defaults.max_states;
  o->robots = defaults.max_robots;
  CLI::Option_group* group =
      app.add_option_group("Limits",
                           "Input limits, checked before the work starts "
                           "(docs/limits.md)");
  auto add = [&](const char* name, auto& target, const std::string& help,
                 CLI::Validator check) {
    CLI::Option* option = group->add_option(name, target, help)
                              ->check(check)
                              ->capture_default_str();
    o->options.emplace_back(name, option);
    return option;
  };
  add("--max-file-size", o->file_mib, "Largest input file read, in MiB",
      finite_number(0, 1 << 20, true))
      ->type_name("MIB");
  add("--max-json-depth", o->json_depth,
      "Deepest nesting of arrays and objects in a JSON file",
      CLI::Range(1, 10000));
  add("--max-horizon", o->horizon, "Largest horizon K of a specification",
      CLI::Range(1, kMaxHorizonCeiling));
  add("--max-states", o->states, "Most states of an environment",
      CLI::Range(1, 100000000));
  add("--max-robots", o->robots, "Most robots of a scenario",
      CLI::Range(1, 10000000));
  if (memory) {
    CLI::Option* option =
        group
            ->add_option("--max-memory", o->memory_mib,
                         "Most memory the model of a round (or the monitor's "
                         "replay) may be estimated to need, in MiB (default: "
                         "half the physical memory)")
            ->check(finite_number(0, 1e9, true))
            ->type_name("MIB");
    o->options.emplace_back("--max-memory", option);
  }
  return o;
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
  namespace fs = std::filesystem;
  if (output.empty() || !fs::exists(output)) return;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!input.empty() && fs::exists(input) &&
        fs::equivalent(output, input, ec))
      throw InputError("cli.overwrite_input", SourceLocation{output, 0, 0, {}},
                       "refusing to overwrite an input file with output");
  }
}

}  // namespace catlas::cli
