// The catlas command-line tool: parses the command line and runs the chosen
// subcommand. Exit codes: see apps/cli.hpp.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "catlas/error.hpp"
#include "cli.hpp"

namespace {

using catlas::cli::Command;

bool is_command(const std::vector<Command>& commands, const std::string& name) {
  for (const auto& command : commands)
    if (command.app->check_name(name)) return true;
  return false;
}

int run(int argc, char** argv) {
  CLI::App app{
      "catlas: CaTL route planning for heterogeneous robot teams under "
      "resource uncertainty",
      "catlas"};
  app.set_version_flag("--version", "catlas " CATLAS_VERSION);
  app.require_subcommand(1);
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("catlas: error: ") + e.what() +
           "\nRun with --help for more information.\n";
  });
  // New subcommands: one add_*_command in apps/commands_<name>.cpp, listed
  // here.
  const std::vector<Command> commands = {
      catlas::cli::add_validate_command(app),
      catlas::cli::add_check_command(app),
      catlas::cli::add_plan_command(app),
      catlas::cli::add_run_command(app),
      catlas::cli::add_render_command(app),
      catlas::cli::add_sweep_command(app),
      catlas::cli::add_schema_command(app),
      catlas::cli::add_settings_command(app),
  };
  // After the subcommands, which would inherit it.
  app.footer(
      "Documentation: README.md and docs/ (in the sources; installed in\n"
      "share/doc/catlas under the install prefix), among them\n"
      "docs/scenario-format.md (scenario files; catlas schema prints their "
      "JSON\nSchema), docs/formula-grammar.md (the CaTL formulas) and "
      "docs/plan-format.md\n(plan files).\n"
      "Examples: examples/ beside them, e.g. the paper's case study:\n"
      "  catlas run examples/planetary.json --report out/report\n"
      "Every command has --help.");

  if (argc > 1 && argv[1][0] != '-' && !is_command(commands, argv[1])) {
    // CLI11 would only say "A subcommand is required".
    std::cerr << "catlas: error: unknown command '" << argv[1]
              << "' (expected one of:";
    for (const auto& command : commands)
      std::cerr << " " << command.app->get_name();
    std::cerr << ")\nRun with --help for more information.\n";
    return catlas::cli::kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other CLI11 error exits 2.
    return app.exit(e) == 0 ? catlas::cli::kExitOk : catlas::cli::kExitBadInput;
  }
  for (const auto& command : commands)
    if (command.app->parsed()) return command.run();
  throw std::logic_error("no subcommand to run");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const catlas::InputError& e) {
    for (const auto& d : e.diagnostics())
      std::cerr << "catlas: error: " << d.to_string() << "\n";
    return catlas::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "catlas: internal error: " << e.what() << "\n";
    return catlas::cli::kExitInternal;
  } catch (...) {
    std::cerr << "catlas: internal error: unknown exception\n";
    return catlas::cli::kExitInternal;
  }
}
