// The shape suite's table (tests/data/shapes/cases.tsv), read for the tests
// that check its cases: test_shape_suite.cpp and test_graph_start.cpp.
#pragma once

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace catlas::testing {

inline std::string shapes_dir() {
  return std::string(CATLAS_SOURCE_DIR) + "/tests/data/shapes/";
}

/// One row of cases.tsv.
struct ShapeCase {
  std::string name;
  std::string shape;
  /// "brute", "hand" (both in the ctest), "witness" (the witness plan in the
  /// ctest, the planner in the benchmark) or "bench"
  std::string check;
  std::string args;  ///< the `catlas plan` options of the case
  double optimum = -1;
  std::string how;

  /// The ctest runs the planner on the case (brute and hand; witness and
  /// bench cases take it up to a minute: the benchmark runs them).
  bool planned_in_ctest() const { return check == "brute" || check == "hand"; }
};

/// "a/b" or a decimal number.
inline double fraction(const std::string& text) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return std::stod(text);
  return std::stod(text.substr(0, slash)) / std::stod(text.substr(slash + 1));
}

/// Every case of cases.tsv, in its order.
inline std::vector<ShapeCase> read_shape_cases() {
  std::ifstream in(shapes_dir() + "cases.tsv");
  REQUIRE(in);
  std::vector<ShapeCase> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::string field;
    std::istringstream fields(line);
    while (std::getline(fields, field, '\t')) f.push_back(field);
    INFO(line);
    REQUIRE(f.size() == 6);
    out.push_back({f[0], f[1], f[2], f[3], fraction(f[4]), f[5]});
  }
  return out;
}

/// The options a case gives: `--stocks truth` and `--alpha A` only.
inline double alpha_of(const ShapeCase& c) {
  std::istringstream in(c.args);
  std::string word;
  double alpha = -1;
  bool truth = false;
  while (in >> word) {
    if (word == "--alpha") {
      in >> word;
      alpha = std::stod(word);
    } else if (word == "--stocks") {
      in >> word;
      truth = word == "truth";
    }
  }
  REQUIRE(truth);
  REQUIRE(alpha >= 0);
  return alpha;
}

}  // namespace catlas::testing
