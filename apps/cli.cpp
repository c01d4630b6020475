// Helpers shared by the subcommands.
#include "cli.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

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

}  // namespace catlas::cli
