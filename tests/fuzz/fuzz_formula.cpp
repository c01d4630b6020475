// Fuzz target: the CaTL parser. Contract: a formula, or a located
// InputError; a parsed formula prints to text that parses to an equal
// formula with the same horizon and tasks.
#include <cstddef>
#include <cstdint>
#include <string>

#include "catlas/formula.hpp"
#include "fuzz_common.hpp"

using namespace catlas;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Formula f;
  try {
    f = parse_formula(text, "spec");
  } catch (const InputError& e) {
    fuzz::check_located(e);
    for (const Diagnostic& d : e.diagnostics())
      fuzz::require(
          d.location.line >= 1 && d.location.column >= 1,
          "a formula error without line and column: " + d.to_string());
    return 0;
  }
  const std::string printed = to_string(f);
  Formula again;
  try {
    again = parse_formula(printed, "printed");
  } catch (const InputError& e) {
    fuzz::fail("the printed formula does not parse: " + printed + "\n" +
               e.what());
  }
  fuzz::require(equal(f, again), "round trip changed the formula: " + printed);
  fuzz::require(bound(f) == bound(again), "round trip changed the horizon");
  fuzz::require(tasks(f).size() == tasks(again).size(),
                "round trip changed the tasks");
  fuzz::require(to_string(again) == printed, "printing is not stable");
  return 0;
}
