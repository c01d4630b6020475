// The case study's three tasks and the case study with another
// specification, shared by the shape tests (test_shapes.cpp) and the bound's
// unit tests (test_bound.cpp).
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "catlas/scenario.hpp"

namespace catlas::testing {

inline const char* const kRed = "T(2, red, {(a,1),(b,1)}, {(h1,15),(h2,15)})";
inline const char* const kYellow =
    "T(1, yellow, {(c,2),(a,1),(b,1)}, {(h1,15),(h2,15)})";
inline const char* const kGreen =
    "T(1, green, {(c,1),(a,1),(b,1)}, {(h1,10),(h2,10)})";

/// The case study (examples/planetary.json) with another specification.
inline Scenario planetary_with(const std::string& spec) {
  const std::string file =
      std::string(CATLAS_SOURCE_DIR) + "/examples/planetary.json";
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(text.str());
  j["specification"] = spec;
  return parse_scenario(j.dump(), file);
}

}  // namespace catlas::testing
