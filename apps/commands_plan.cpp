// `catlas plan SCENARIO ...`: plans one round and writes the plan file.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "catlas/limits.hpp"
#include "catlas/loop.hpp"
#include "catlas/planner.hpp"
#include "catlas/scenario.hpp"
#include "catlas/travel.hpp"
#include "cli.hpp"

namespace catlas::cli {
namespace {

struct PlanCommandOptions {
  std::string scenario;
  std::string output;
  std::string stocks = "truth";
  std::string omega = "uniform";
  std::string write_lp, write_mps;
  bool no_heuristic = false;
  bool no_until_cases = false;
  bool no_until_search = false;
  bool verbose = false;
  std::string variance = "prior";     // with --risk: prior or FILE
  std::string solver;                 // empty: the scenario's solver.backend
  std::optional<double> travel_risk;  // unset: the scenario's loop setting
};

int run_plan(const PlanCommandOptions& o, const SettingOptions& options) {
  const Scenario sc = load_scenario(o.scenario);
  // The settings in force: the options given over the scenario's (the
  // table's defaults where it has none; plan's own α and ε).
  SettingValues given = options.given();
  // The older spellings of the search switches (--no-heuristic is
  // --heuristic off), given as those settings.
  for (const auto& [off, id] : {std::pair{o.no_heuristic, Setting::kHeuristic},
                                {o.no_until_cases, Setting::kUntilCases},
                                {o.no_until_search, Setting::kUntilSearch}}) {
    if (!off) continue;
    const std::string& flag = setting_record(id).flag;
    if (given.count(id))
      throw InputError(
          "cli.plan_option", SourceLocation{},
          "--no-" + flag.substr(2) + " is " + flag + " off: give one of them");
    given[id] = {false, SettingSource::kOption};
  }
  const SettingValues settings = settings_in_force(sc, "plan", given);
  const double risk = settings.at(Setting::kRisk).value.get<double>();
  for (const std::string& out : {o.output, o.write_lp, o.write_mps})
    guard_output(out,
                 {o.scenario, sc.lomap_file, o.stocks, o.omega, o.variance});
  check_output_file(o.output, "-o");
  check_output_file(o.write_lp, "--write-lp");
  check_output_file(o.write_mps, "--write-mps");
  if (o.verbose) {
    const ModelSizeEstimate m = estimate_model_size(sc);
    std::cerr << "model estimate: " << format_number(m.columns, 3)
              << " columns, " << format_number(m.rows, 3) << " rows, "
              << format_number(m.nonzeros, 3) << " nonzeros, "
              << format_number(m.bytes / (1 << 20), 4) << " MiB (limit "
              << format_number(memory_limit() / (1 << 20), 4) << " MiB)\n";
  }
  Eigen::MatrixXd stocks;
  if (o.stocks == "truth") {
    stocks = sc.truth;
  } else if (o.stocks == "zero") {
    stocks = Eigen::MatrixXd::Zero(sc.num_resources(), sc.env.num_states());
  } else {
    stocks = load_stocks(sc, o.stocks);
  }
  // Risk-aware stocks: the stocks are the belief's mean, its
  // variance the scenario's prior or a file in the stocks format.
  const Eigen::MatrixXd mean_stocks = stocks;
  if (risk > 0) {
    Belief belief{stocks,
                  o.variance == "prior"
                      ? Eigen::MatrixXd::Constant(stocks.rows(), stocks.cols(),
                                                  sc.belief.prior_variance)
                      : load_stocks(sc, o.variance)};
    stocks = risk_stocks(sc, belief, risk);
  }
  Eigen::VectorXd omega =
      o.omega == "uniform" ? uniform_omega(sc) : load_omega(sc, o.omega);
  PlannerOptions po = planner_options(sc);
  apply_settings(settings, po);
  if (!o.solver.empty()) po.solver.backend = o.solver;
  po.solver.log = o.verbose;
  po.write_lp = o.write_lp;
  po.write_mps = o.write_mps;
  // A round that starts on the graph checks the model's size itself, when it
  // has to build the model.
  if (!graph_first(sc, po)) check_model_size(sc);
  // Travel uncertainty: the nominal plan, or the plan with a
  // travel risk, and its success probability; without any, plan_round.
  std::optional<TravelPlanning> travel;
  const double travel_risk = o.travel_risk.value_or(sc.loop.travel_risk);
  const PlanningResult r =
      plan_one_round(sc, stocks, omega, po, travel_risk, travel);
  std::cout << "status: " << r.plan.status << "\n";
  if (!r.reason.empty()) std::cout << "reason: " << r.reason << "\n";
  if (r.solve.status == SolveStatus::kInfeasible)
    print_robots_without_walk(sc, "reason", std::cout);
  if (has_solution(r.solve.status)) {
    std::cout << "satisfaction: " << format_number(r.satisfaction, 6) << "\n";
    if (risk > 0)
      std::cout << "satisfaction_mean: "
                << format_number(
                       monitor_plan(sc, r.plan, mean_stocks).satisfaction, 6)
                << "\n";
    if (travel) {
      std::cout << "success_probability: "
                << format_number(travel->success_probability, 6) << "\n";
      if (travel_risk >= 0)
        std::cout << "travel_risk: " << format_number(travel_risk) << " ("
                  << (travel->met ? "met" : "not met: the most likely plan")
                  << ", " << travel->rounds << " rounds, "
                  << format_number(travel->seconds, 3) << " s)\n";
    }
    std::cout << "exploration: " << format_number(r.exploration, 6) << "\n"
              << "objective: " << format_number(r.solve.objective, 6) << "\n"
              << "best_bound: " << format_number(r.solve.best_bound, 6) << "\n";
  }
  std::cout << "variables: " << r.variables << "\n"
            << "constraints: " << r.rows << "\n"
            << "integer_variables: " << r.integers << "\n"
            << "nodes: " << r.solve.nodes << "\n"
            << "build_seconds: " << format_number(r.build_seconds, 3) << "\n"
            << "solve_seconds: " << format_number(r.solve_seconds, 3) << "\n";
  if (!has_solution(r.solve.status)) return kExitNoPlan;
  if (!o.output.empty()) {
    // The plan file says what made it (docs/result-format.md).
    Plan plan = r.plan;
    plan.statistics["provenance"] =
        provenance_to_json(make_provenance("plan", o.scenario, settings));
    const std::string stopped_by =
        round_stopped_by(plan.status, plan.statistics);
    if (!stopped_by.empty()) plan.statistics["stopped_by"] = stopped_by;
    save_plan(plan, o.output);
    std::cout << "plan: " << o.output << "\n";
  } else {
    std::cout << "plan: not written (use -o FILE)\n";
  }
  return kExitOk;
}

}  // namespace

Command add_plan_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "plan",
      "Plan one round: build the MILP, solve it with CBC, decode one "
      "trajectory per robot, re-check it with the monitor (exit 0 plan found, "
      "3 none)");
  auto o = std::make_shared<PlanCommandOptions>();
  app->add_option("SCENARIO", o->scenario, "Scenario JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("-o,--output", o->output, "Write the plan file here")
      ->check(file_name());
  app->add_option("--stocks", o->stocks,
                  "Stocks the plan may rely on: truth (the oracle), zero, or a "
                  "JSON file {resource: {state: amount}}")
      ->check(file_name())
      ->capture_default_str();
  app->add_option("--travel-risk", o->travel_risk,
                  "Plan on edge durations under which the plan succeeds "
                  "with probability >= 1 - EPS (0 <= EPS < 1; default: the "
                  "scenario's loop.travel_risk, else the nominal weights)")
      ->check(finite_number(0, 1))
      ->check(travel_risk_level())
      ->type_name("EPS");
  app->add_option("--variance", o->variance,
                  "With --risk: the belief's variance, prior (the scenario's "
                  "prior_variance everywhere) or a JSON file {resource: "
                  "{state: variance}}")
      ->check(file_name())
      ->capture_default_str();
  app->add_option("--omega", o->omega,
                  "Uncertainty map: uniform, or a JSON file {state: weight} "
                  "(normalised)")
      ->check(file_name())
      ->capture_default_str();
  // The settings (the table, catlas/settings.hpp) and the input limits.
  auto settings = add_setting_options(*app, "plan");
  app->add_option("--solver", o->solver,
                  "The solver backend: cbc (CBC's library) or cbc-program "
                  "(CBC's program through MPS files) (default: the "
                  "scenario's solver.backend, cbc)")
      ->check(CLI::IsMember({"cbc", "cbc-program"}));
  app->add_option("--write-lp", o->write_lp,
                  "Also write the model as an LP file")
      ->check(file_name());
  app->add_option("--write-mps", o->write_mps,
                  "Also write the model as an MPS file")
      ->check(file_name());
  // The older spellings of --heuristic off, --until-cases off and
  // --until-search off.
  app->add_flag("--no-heuristic", o->no_heuristic, "--heuristic off");
  app->add_flag("--no-until-cases", o->no_until_cases, "--until-cases off");
  app->add_flag("--no-until-search", o->no_until_search, "--until-search off");
  app->add_flag("--verbose", o->verbose, "Show the solver log");
  return {app, [o, settings] {
            settings->apply_limits();
            return run_plan(*o, *settings);
          }};
}

}  // namespace catlas::cli
