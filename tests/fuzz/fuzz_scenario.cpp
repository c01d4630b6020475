// Fuzz target: the scenario reader (JSON, grids, the formula inside).
// Contract: a scenario within the limits, which make_scenario rebuilds from
// its parts, or a located InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "catlas/scenario.hpp"
#include "fuzz_common.hpp"

using namespace catlas;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::set_fuzz_limits();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A "lomap" reference is read relative to this (absent) folder; inputs that
  // name devices or system folders (which could block) are skipped.
  for (const char* skip : {"/dev", "/proc", "/sys", "\\/", "\\u"})
    if (text.find(skip) != std::string::npos) return 0;
  Scenario s;
  try {
    s = parse_scenario(text, "fuzz-input/scenario.json");
  } catch (const InputError& e) {
    fuzz::check_located(e);
    return 0;
  }
  const InputLimits& limits = input_limits();
  fuzz::require(s.env.num_states() <= limits.max_states, "too many states");
  fuzz::require(static_cast<int>(s.robots.size()) <= limits.max_robots,
                "too many robots");
  fuzz::require(s.horizon <= limits.max_horizon, "horizon above the limit");
  fuzz::require(s.horizon == bound(s.formula), "horizon is not bound(phi)");
  fuzz::require(s.truth.rows() == s.num_resources() &&
                    s.truth.cols() == s.env.num_states(),
                "truth is not H x Q");
  for (const Edge& e : s.env.edges())
    fuzz::require(e.weight >= 1 && e.weight <= kMaxEdgeWeight,
                  "an edge weight out of range");
  for (const Robot& r : s.robots)
    fuzz::require(!s.env.out_edges(r.start).empty(), "a stuck start");
  // The parts build the same scenario again.
  Scenario again;
  try {
    again = make_scenario(s.name, s.env, s.resources, s.classes, s.robots,
                          s.truth, s.specification);
  } catch (const InputError& e) {
    fuzz::fail(std::string("make_scenario rejects a valid scenario: ") +
               e.what());
  }
  fuzz::require(again.env.num_states() == s.env.num_states() &&
                    again.env.num_edges() == s.env.num_edges() &&
                    again.robots.size() == s.robots.size() &&
                    again.horizon == s.horizon && again.truth == s.truth,
                "make_scenario builds a different scenario");
  return 0;
}
