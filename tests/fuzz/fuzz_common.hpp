// Shared checks of the fuzz targets (docs/fuzzing.md): the contract of
// every reader is "success, or an InputError whose every diagnostic is
// located and prints as one line"; anything else aborts the run.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "catlas/error.hpp"
#include "catlas/limits.hpp"

namespace catlas::fuzz {

/// Aborts with a message (libFuzzer then saves the input).
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz contract broken: %s\n", what.c_str());
  std::abort();
}

inline void require(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

/// Every diagnostic has an id and names the file; its first line holds no
/// line break (control characters are escaped).
inline void check_located(const InputError& e) {
  require(!e.diagnostics().empty(), "an InputError without diagnostics");
  for (const Diagnostic& d : e.diagnostics()) {
    require(!d.id.empty(), "a diagnostic without id: " + d.message);
    require(!d.location.file.empty(),
            "a diagnostic without location: " + d.to_string());
    const std::string line =
        Diagnostic{d.id, d.location, d.message, {}}.to_string();
    require(line.find('\n') == std::string::npos,
            "a diagnostic over several lines: " + line);
  }
}

/// Limits small enough that one input stays fast (the targets check that
/// they are enforced, not how far they reach).
inline void set_fuzz_limits() {
  InputLimits limits;
  limits.max_file_bytes = 1 << 20;
  limits.max_horizon = 2000;
  limits.max_states = 20000;
  limits.max_robots = 200;
  limits.max_memory_bytes = 256.0 * (1 << 20);
  set_input_limits(limits);
}

}  // namespace catlas::fuzz
