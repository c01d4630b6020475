// `catlas check SCENARIO PLAN [--stocks truth|plan]`: replays a plan with the
// independent monitor and reports its feasibility and satisfaction.
#include <Eigen/Core>
#include <iostream>
#include <memory>
#include <string>

#include "catlas/limits.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"
#include "cli.hpp"

namespace catlas::cli {
namespace {

struct CheckOptions {
  std::string scenario;
  std::string plan;
  std::string stocks = "truth";
};

int run_check(const CheckOptions& options) {
  const Scenario scenario = load_scenario(options.scenario);
  check_monitor_size(scenario);
  const Plan plan = load_plan(options.plan);
  const Eigen::MatrixXd initial = options.stocks == "plan"
                                      ? declared_stocks(scenario, plan)
                                      : scenario.truth;
  const MonitorReport report = monitor_plan(scenario, plan, initial);
  std::cout << "plan: " << options.plan << ", horizon " << plan.horizon
            << ", robots " << plan.robots.size() << ", claims "
            << plan.claims.size() << ", stocks " << options.stocks << "\n";
  for (const Violation& v : report.violations)
    std::cout << "violation: " << v.to_string() << "\n";
  std::cout << "feasible: " << (report.feasible ? "yes" : "no") << "\n";
  std::cout << "satisfaction: " << format_number(report.satisfaction, 10)
            << "\n";
  std::cout << "satisfied: " << (report.satisfied ? "yes" : "no") << "\n";
  return report.feasible ? kExitOk : kExitNo;
}

}  // namespace

Command add_check_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "check",
      "Check a plan with the independent monitor: feasibility and "
      "satisfaction (exit 0 feasible, 1 infeasible)");
  auto options = std::make_shared<CheckOptions>();
  app->add_option("SCENARIO", options->scenario, "Scenario JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("PLAN", options->plan, "Plan JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--stocks", options->stocks,
                  "Initial stocks: the scenario's truth, or the stocks the "
                  "plan declares")
      ->check(CLI::IsMember({"truth", "plan"}))
      ->capture_default_str();
  auto limits = add_setting_options(*app, "check");
  return {app, [options, limits] {
            limits->apply_limits();
            return run_check(*options);
          }};
}

}  // namespace catlas::cli
