// `catlas schema`: prints the JSON Schema of scenario files.
#include <iostream>

#include "catlas/scenario.hpp"
#include "cli.hpp"

namespace catlas::cli {

Command add_schema_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "schema",
      "Print the JSON Schema (draft 2020-12) of scenario files, for editors "
      "and validators (docs/scenario-format.md)");
  return {app, [] {
            std::cout << scenario_schema().dump(2) << "\n";
            return kExitOk;
          }};
}

}  // namespace catlas::cli
