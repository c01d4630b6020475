// The monitor on schedules agrees with the monitor on the plan files made
// from them: the same verdict, the same violations, the same J_sat.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "catlas/monitor.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "check/schedule_monitor.hpp"
#include "plan/schedule.hpp"

using namespace catlas;
using namespace catlas::detail;

namespace {

std::vector<std::string> ids(const MonitorReport& r) {
  std::vector<std::string> out;
  for (const Violation& v : r.violations) out.push_back(v.to_string());
  return out;
}

void same_verdict(const Scenario& sc, const Schedule& s,
                  const Eigen::MatrixXd& stocks) {
  const MonitorReport on_indices = monitor_schedule(sc, s, stocks);
  const MonitorReport on_names = monitor_plan(sc, to_plan(sc, s), stocks);
  CHECK(on_indices.feasible == on_names.feasible);
  CHECK(ids(on_indices) == ids(on_names));
  CHECK(on_indices.satisfaction == on_names.satisfaction);
  CHECK(on_indices.claim_credit == on_names.claim_credit);
  // The stocks by step only when asked for, then those of the plan file's.
  CHECK(on_indices.stocks.empty());
  const MonitorReport with_stocks =
      monitor_schedule(sc, s, stocks, /*stock_history=*/true);
  CHECK(with_stocks.satisfaction == on_names.satisfaction);
  REQUIRE(with_stocks.stocks.size() == on_names.stocks.size());
  REQUIRE(on_names.stocks.size() == static_cast<size_t>(sc.horizon + 1));
  for (size_t k = 0; k < on_names.stocks.size(); ++k)
    CHECK(with_stocks.stocks[k] == on_names.stocks[k]);
}

}  // namespace

TEST_CASE("monitor on schedules: the same referee as on plan files",
          "[monitor][schedule]") {
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/examples/tiny-carry.json");
  PlannerOptions po;
  po.encoder.alpha = 0;
  const PlanningResult r = plan_round(sc, sc.truth, uniform_omega(sc), po);
  REQUIRE(r.satisfaction == 1);
  const std::optional<Schedule> planned = resolve(sc, r.plan);
  REQUIRE(planned);
  SECTION("a feasible plan") {
    same_verdict(sc, *planned, sc.truth);
    CHECK(monitor_schedule(sc, *planned, sc.truth).feasible);
  }
  SECTION("half the stock: overdraws and short claims") {
    same_verdict(sc, *planned, sc.truth * 0.5);
    CHECK_FALSE(monitor_schedule(sc, *planned, sc.truth * 0.5).feasible);
  }
  SECTION("a jump between states that share no edge") {
    Schedule s = *planned;
    s.robots[0].steps[1] = Step::at(sc.env.find_state("q4"));
    same_verdict(sc, s, sc.truth);
    CHECK_FALSE(monitor_schedule(sc, s, sc.truth).feasible);
  }
  SECTION("more than the capacity, half a box") {
    Schedule s = *planned;
    REQUIRE_FALSE(s.robots[0].shipments.empty());
    s.robots[0].shipments[0].amounts[0] += 1.5;  // box: indivisible
    same_verdict(sc, s, sc.truth);
    CHECK_FALSE(monitor_schedule(sc, s, sc.truth).feasible);
  }
  SECTION("a shipment off the robot's departures, a short timeline") {
    Schedule s = *planned;
    s.robots[1].shipments.push_back(Shipment{
        0, sc.env.find_edge(sc.env.find_state("q3"), sc.env.find_state("q4")),
        std::vector<double>(sc.num_resources(), 0.5)});
    s.robots[1].steps.pop_back();
    same_verdict(sc, s, sc.truth);
  }
}
