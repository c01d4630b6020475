// Fuzz target: the plan reader and the monitor, against examples/tiny-carry.
// Contract: a plan (which round-trips through to_json/plan_from_json) that
// the monitor judges without breaking its report's invariants, or a located
// InputError (from the reader, or from declared_stocks for unknown names).
#include <cstddef>
#include <cstdint>
#include <string>

#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "fuzz_common.hpp"
#include "fuzz_file.hpp"

using namespace catlas;

namespace {
Scenario* scenario = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::set_fuzz_limits();
  scenario = new Scenario(
      load_scenario(CATLAS_SOURCE_DIR "/examples/tiny-carry.json"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string& path = fuzz::temp_file(text);
  Plan plan;
  try {
    plan = load_plan(path);
  } catch (const InputError& e) {
    fuzz::check_located(e);
    return 0;
  }
  const nlohmann::json j = to_json(plan);
  fuzz::require(to_json(plan_from_json(j, "again")) == j,
                "plan round trip changed the plan: " + j.dump());
  for (bool declared : {false, true}) {
    Eigen::MatrixXd initial = scenario->truth;
    if (declared) try {
        initial = declared_stocks(*scenario, plan);
      } catch (const InputError& e) {
        fuzz::check_located(e);
        continue;
      }
    const MonitorReport report = monitor_plan(*scenario, plan, initial);
    fuzz::require(report.satisfaction >= 0 && report.satisfaction <= 1,
                  "satisfaction outside [0, 1]");
    fuzz::require(report.feasible == report.violations.empty(),
                  "feasible does not match the violations");
    fuzz::require(report.claim_credit.size() == plan.claims.size(),
                  "one credit per claim");
    fuzz::require(
        report.stocks.size() == static_cast<size_t>(scenario->horizon + 1),
        "one stock matrix per time step");
  }
  return 0;
}
