// The catlas command-line tool.
#include <CLI/CLI.hpp>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"catlas: CaTL route planning for heterogeneous robot teams under resource uncertainty"};
  app.set_version_flag("--version", "catlas 0.1.0");
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
