// The process-wide input limits and the memory default (docs/limits.md).
#include "catlas/limits.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>

namespace catlas {
namespace {

InputLimits& current_limits() {
  static InputLimits limits;
  return limits;
}

// The first number in `path` (e.g. /sys/fs/cgroup/memory.max), 0 if none
// ("max", missing file).
double number_in_file(const char* path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word.empty() || word[0] < '0' || word[0] > '9') return 0;
  return std::strtod(word.c_str(), nullptr);
}

}  // namespace

const InputLimits& input_limits() { return current_limits(); }

void set_input_limits(const InputLimits& limits) { current_limits() = limits; }

double default_memory_limit() {
  double memory = 0;
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page_size > 0)
    memory = static_cast<double>(pages) * static_cast<double>(page_size);
  // A container's memory limit (cgroup v2, then v1) when it is lower.
  for (const char* path : {"/sys/fs/cgroup/memory.max",
                           "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const double cgroup = number_in_file(path);
    if (cgroup > 0 && (memory <= 0 || cgroup < memory)) memory = cgroup;
  }
  if (memory <= 0) return double(std::int64_t{1} << 30);
  return memory / 2;
}

double memory_limit() {
  const double set = input_limits().max_memory_bytes;
  return set > 0 ? set : default_memory_limit();
}

}  // namespace catlas
