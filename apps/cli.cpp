// Helpers shared by the subcommands.
#include "cli.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "catlas/error.hpp"
#include "catlas/io.hpp"

namespace catlas::cli {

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

void write_json_file(const std::string& path, const nlohmann::json& j) {
  write_text_file(path, j.dump(2) + "\n");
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
