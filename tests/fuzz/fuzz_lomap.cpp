// Fuzz target: the LOMAP (YAML) reader. Contract: an environment whose
// edges join existing states with weights in 1..kMaxEdgeWeight (self-loops
// of weight 1), or a located InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "catlas/lomap.hpp"
#include "fuzz_common.hpp"

using namespace catlas;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::set_fuzz_limits();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Environment env = parse_lomap(text, "fuzz.yaml");
    fuzz::require(env.num_states() <= input_limits().max_states,
                  "more states than the limit");
    for (const Edge& e : env.edges()) {
      fuzz::require(e.from >= 0 && e.from < env.num_states() && e.to >= 0 &&
                        e.to < env.num_states(),
                    "an edge to a state that does not exist");
      fuzz::require(e.weight >= 1 && e.weight <= kMaxEdgeWeight,
                    "an edge weight out of range");
      fuzz::require(e.from != e.to || e.weight == 1,
                    "a self-loop of weight other than 1");
    }
  } catch (const InputError& e) {
    fuzz::check_located(e);
  }
  return 0;
}
