// Pieces shared by the subcommands of the catlas tool. Each subcommand lives
// in its own apps/commands_<name>.cpp and is registered by one add_*_command
// function; main (apps/catlas.cpp) runs the one chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "catlas/scenario.hpp"
#include "catlas/settings.hpp"

namespace catlas::cli {

// Exit codes of the tool.
inline constexpr int kExitOk = 0;  // success (check: the plan is feasible)
inline constexpr int kExitNo = 1;  // ran, answer is no (check: infeasible)
inline constexpr int kExitBadInput = 2;       // bad command line or input file
inline constexpr int kExitNoPlan = 3;         // plan: no plan was found
inline constexpr int kExitInternal = 4;       // a bug inside catlas
inline constexpr int kExitInterrupted = 130;  // run: stopped by Ctrl-C

// A registered subcommand and the action to run when it was chosen. The
// action returns the exit code; it may throw (main reports the exception).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_validate_command(CLI::App& parent);
Command add_check_command(CLI::App& parent);
Command add_plan_command(CLI::App& parent);
Command add_run_command(CLI::App& parent);
Command add_render_command(CLI::App& parent);
Command add_sweep_command(CLI::App& parent);
Command add_schema_command(CLI::App& parent);
Command add_settings_command(CLI::App& parent);

// Writes JSON (2-space indent) through a temporary file and a rename.
void write_json_file(const std::string& path, const nlohmann::json& j);

// Refuses (InputError "cli.overwrite_input") to write `output` when it is one
// of the user's input files: nothing the user gave is overwritten.
// The temporary file of a write (output + ".tmp") counts as written too.
void guard_output(const std::string& output,
                  std::initializer_list<std::string> inputs);

// Checks, before the work starts, that an output file given with `option`
// can be written where `path` says (its folder exists and takes a new file;
// `path` is not a folder): InputError "cli.output" with the OS's reason
// ("No such file or directory") otherwise. Nothing when `path` is empty.
void check_output_file(const std::string& path, const std::string& option);

// Creates the output folder given with `option` (and its parents) and checks
// that it takes a new file: InputError `id` with the OS's reason otherwise,
// "expected a folder for <option>, found a file" when it is a file.
void check_output_folder(const std::string& dir, const std::string& option,
                         const std::string& id);
// The same for the files an option (`option`, e.g. "--report") writes into
// the folder `dir`: refuses when one of `inputs` is in that folder under a
// name for which `writes(name)` is true (or that name + ".tmp"); `writes`
// is asked only about inputs in the folder. Checked before any work starts.
void guard_folder_output(const std::string& option, const std::string& dir,
                         const std::function<bool(const std::string&)>& writes,
                         const std::vector<std::string>& inputs);

// A validator of a real-number option: finite (no nan, no inf), within
// [lo, hi] (lo excluded when `lo_open`), hi at most kMaxMagnitude.
CLI::Validator finite_number(double lo, double hi, bool lo_open = false);
// A validator of a risk level ε: below 0.5 (with finite_number(0, 0.5)).
CLI::Validator risk_level();
// A validator of a travel risk EPS: below 1 (with finite_number(0, 1)).
CLI::Validator travel_risk_level();
// A validator of an option that names a file or a folder: not empty (an
// empty name is no file to read, and no file to write either).
CLI::Validator file_name();

// The options of the user settings a command takes: every record of the
// table (catlas/settings.hpp) whose commands name it, registered from the
// record (flag, value name, range, help with the command's default); the
// input limits in a "Limits" group. Values given are checked against the
// record's range as they are parsed and kept as JSON.
class SettingOptions {
 public:
  SettingOptions(CLI::App& app, std::string command);
  const std::string& command() const { return command_; }
  // The settings given on the command line (source kOption).
  SettingValues given() const;
  bool is_given(Setting id) const;
  // Sets the input limits of the process: the given ones, the table's
  // defaults for the others.
  void apply_limits() const;
  // The input limits given, as arguments to pass on (sweep to its runs).
  std::vector<std::string> limit_arguments() const;
  // These settings with those given to `sub` (a subcommand's own options,
  // e.g. `sweep merge`'s limits) in their place.
  SettingValues with(const SettingOptions& sub) const;

 private:
  struct Entry {
    Setting id;
    CLI::Option* option = nullptr;
    std::shared_ptr<std::string> text;  // the value as given
    std::shared_ptr<bool> flag;         // a flag's value
  };
  std::string command_;
  std::vector<Entry> entries_;
};
std::shared_ptr<SettingOptions> add_setting_options(CLI::App& app,
                                                    const std::string& command);

// The help of a setting's option in `command`: the record's help and the
// default the command uses ("(default: the scenario's solver.threads, else
// 2)", "(default: off: ...)").
std::string setting_help(const SettingRecord& record,
                         const std::string& command);

// Sets the input limits of the process from `values` (the given ones; the
// table's defaults for the others).
void apply_limits(const SettingValues& values);

// One line per robot of robots_without_walk, each "<prefix>: robot ... starts
// at ..., from which no walk is at a state at step K = ...", to `out`.
void print_robots_without_walk(const Scenario& scenario,
                               const std::string& prefix, std::ostream& out);

// The shortest decimal text (at most `max_digits` significant digits) that
// reads back as `x`; integers print without exponent or decimal point.
std::string format_number(double x, int max_digits = 17);

}  // namespace catlas::cli
