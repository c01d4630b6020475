// Fuzz target: the stocks and uncertainty-map readers, against
// examples/planetary.json (the same input is read as both). Contract: values
// within range that round-trip through stocks_to_json / omega_to_json, or a
// located InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "catlas/io.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "fuzz_common.hpp"
#include "fuzz_file.hpp"

using namespace catlas;

namespace {
Scenario* scenario = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::set_fuzz_limits();
  scenario =
      new Scenario(load_scenario(CATLAS_SOURCE_DIR "/examples/planetary.json"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string& path = fuzz::temp_file(text);
  try {
    const Eigen::MatrixXd stocks = load_stocks(*scenario, path);
    fuzz::require(stocks.allFinite() && stocks.minCoeff() >= 0 &&
                      stocks.maxCoeff() <= kMaxMagnitude,
                  "stocks outside [0, kMaxMagnitude]");
    const Eigen::MatrixXd back =
        stocks_from_json(*scenario, stocks_to_json(*scenario, stocks), "again");
    fuzz::require(back == stocks, "stocks round trip changed the stocks");
  } catch (const InputError& e) {
    fuzz::check_located(e);
  }
  try {
    const Eigen::VectorXd omega = load_omega(*scenario, path);
    fuzz::require(omega.allFinite() && omega.minCoeff() >= 0 &&
                      std::abs(omega.sum() - 1) < 1e-9,
                  "omega is not a distribution");
    const std::string& again =
        fuzz::temp_file(omega_to_json(*scenario, omega).dump());
    const Eigen::VectorXd back = load_omega(*scenario, again);
    fuzz::require((back - omega).cwiseAbs().maxCoeff() < 1e-12,
                  "omega round trip changed the map");
  } catch (const InputError& e) {
    fuzz::check_located(e);
  }
  return 0;
}
