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

// Writes JSON (2-space indent) through a temporary file and a rename.
void write_json_file(const std::string& path, const nlohmann::json& j);

// Refuses (InputError "cli.overwrite_input") to write `output` when it is one
// of the user's input files: nothing the user gave is overwritten.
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

// A validator of a real-number option: finite (no nan, no inf), within
// [lo, hi] (lo excluded when `lo_open`), hi at most kMaxMagnitude.
CLI::Validator finite_number(double lo, double hi, bool lo_open = false);
// A validator of a risk level ε: below 0.5 (with finite_number(0, 0.5)).
CLI::Validator risk_level();
// A validator of a travel risk EPS: below 1 (with finite_number(0, 1)).
CLI::Validator travel_risk_level();

// The options that raise or lower the input limits (catlas/limits.hpp),
// in a "Limits" group; with `memory` also --max-memory. apply() sets them
// for the process; given() lists the ones given, as arguments to pass on.
struct LimitOptions {
  double file_mib = 256;
  int json_depth = 100;
  int horizon = 100000;
  int states = 1000000;
  int robots = 10000;
  double memory_mib = 0;  // 0: default_memory_limit()
  std::vector<std::pair<std::string, const CLI::Option*>> options;
  void apply() const;
  std::vector<std::string> given() const;
};
std::shared_ptr<LimitOptions> add_limit_options(CLI::App& app, bool memory);

// One line per robot of robots_without_walk, each "<prefix>: robot ... starts
// at ..., from which no walk is at a state at step K = ...", to `out`.
void print_robots_without_walk(const Scenario& scenario,
                               const std::string& prefix, std::ostream& out);

// The shortest decimal text (at most `max_digits` significant digits) that
// reads back as `x`; integers print without exponent or decimal point.
std::string format_number(double x, int max_digits = 17);

}  // namespace catlas::cli
