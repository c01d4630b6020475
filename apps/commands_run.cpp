// `catlas run SCENARIO ...`: the iterative loop with the simulator.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "catlas/limits.hpp"
#include "catlas/loop.hpp"
#include "catlas/render.hpp"
#include "catlas/scenario.hpp"
#include "cli.hpp"

namespace catlas::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

struct RunCommandOptions {
  std::string scenario;
  std::string output;
  std::string save_plans;
  std::string report;
  // Unset: the scenario's setting.
  std::optional<long long> seed;
  std::optional<int> max_iterations;
  std::optional<double> time_limit;
  std::optional<int> threads;
  std::optional<double> exploration_weight;
  bool oracle = false;
  bool quiet = false;
  std::optional<double> risk;  // unset: the scenario's loop.risk
  std::string repair = "on";
};

// The files --save-plans writes for iteration k:
// iteration-<k>-{stocks,omega,plan,executed}.json.
constexpr const char* kSavedKinds[] = {"stocks", "omega", "plan", "executed"};

std::string saved_file(int iteration, const std::string& kind) {
  return "iteration-" + std::to_string(iteration) + "-" + kind + ".json";
}

// Whether --save-plans writes a file `name` in a run of at most `iterations`
// iterations.
bool is_saved_file(const std::string& name, int iterations) {
  const std::string prefix = "iteration-";
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  const size_t dash = name.find('-', prefix.size());
  if (dash == std::string::npos) return false;
  const std::string digits = name.substr(prefix.size(), dash - prefix.size());
  if (digits.empty() || digits.size() > 9 ||
      (digits.size() > 1 && digits[0] == '0') ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return false;
  const int k = std::stoi(digits);
  for (const char* kind : kSavedKinds)
    if (k < iterations && name == saved_file(k, kind)) return true;
  return false;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string progress_line(const IterationRecord& r, int max_iterations) {
  std::string line = "iter " + std::to_string(r.iteration + 1) + "/" +
                     std::to_string(max_iterations) + "  alpha " +
                     fixed(r.alpha, 3) + "  planned " +
                     fixed(r.satisfaction_planned, 3) + "  executed " +
                     fixed(r.satisfaction_executed, 3) + "  explored " +
                     fixed(r.exploration, 2) + "  error";
  for (const auto& [h, e] : r.estimation_error)
    line += " " + h + " " + fixed(e, 2);
  if (r.risk > 0)
    line += "  (mean " + fixed(r.satisfaction_planned_mean, 3) + ")";
  line += "  solve " + fixed(r.solve_seconds, 1) + "s";
  for (const RepairRecord& x : r.repairs)
    line += "  repair t=" + std::to_string(x.time) +
            (x.accepted ? " " + fixed(x.satisfaction_before, 3) + "->" +
                              fixed(x.satisfaction_after, 3)
                        : std::string(" declined"));
  if (r.status == "feasible" && std::isfinite(r.gap)) {
    line += "  (feasible, gap " + fixed(100 * r.gap, 1) + "%)";
  } else if (r.status != "optimal") {
    line += "  (" + r.status + ")";
  }
  return line;
}

int run_run(const RunCommandOptions& o) {
  const Scenario sc = load_scenario(o.scenario);
  guard_output(o.output, {o.scenario, sc.lomap_file});
  // The folders' files too: a scenario named iteration-0-plan.json in the
  // --save-plans folder, or index.html in the --report folder, was replaced.
  const int iterations = o.max_iterations.value_or(sc.loop.max_iterations);
  guard_folder_output(
      "--save-plans", o.save_plans,
      [&](const std::string& name) { return is_saved_file(name, iterations); },
      {o.scenario, sc.lomap_file});
  guard_folder_output("--report", o.report,
                      [&](const std::string& name) {
                        return is_run_report_file(name, iterations);
                      },
                      {o.scenario, sc.lomap_file});
  check_model_size(sc);
  namespace fs = std::filesystem;
  if (!o.report.empty() && fs::exists(o.report) && !fs::is_directory(o.report))
    throw InputError("cli.report_dir", SourceLocation{o.report, 0, 0, {}},
                     "expected a folder for the report, found a file");
  if (!o.save_plans.empty()) {
    std::error_code ec;
    fs::create_directories(o.save_plans, ec);
    if (ec || !fs::is_directory(o.save_plans))
      throw InputError("cli.save_plans", SourceLocation{o.save_plans, 0, 0, {}},
                       "cannot create the folder: " + ec.message());
  }
  LoopOptions lo = loop_options(sc);
  if (o.seed) lo.settings.seed = static_cast<unsigned long long>(*o.seed);
  if (o.max_iterations) lo.settings.max_iterations = *o.max_iterations;
  if (o.exploration_weight)
    lo.settings.exploration_weight = *o.exploration_weight;
  if (o.time_limit) lo.planner.solver.time_limit_s = *o.time_limit;
  if (o.threads) lo.planner.solver.threads = *o.threads;
  if (o.risk) lo.settings.risk = *o.risk;
  lo.oracle = o.oracle;
  lo.repair = o.repair == "on";
  if (lo.repair)
    if (const auto why = repair_unsupported(sc))
      std::cerr << "catlas run: no repair during execution for " << o.scenario
                << ": " << *why
                << " (plans run as made; --repair off silences this)\n";
  print_robots_without_walk(sc, "catlas run: warning", std::cerr);
  g_interrupted = 0;
  auto previous = std::signal(SIGINT, on_sigint);
  lo.stop_requested = [] { return g_interrupted != 0; };
  const unsigned long long seed = lo.settings.seed;
  std::mt19937_64 rng(seed);
  const WorldExecutor executor =
      lo.repair ? repairing_simulator(rng, lo) : world_simulator(rng);
  const LoopResult result =
      run_loop(sc, lo, executor, [&](const IterationRecord& r) {
        std::signal(SIGINT, on_sigint);  // the solver may have taken it over
        if (!o.quiet)
          std::cout << progress_line(r, lo.settings.max_iterations)
                    << std::endl;
        if (!o.save_plans.empty()) {
          auto path = [&](const char* kind) {
            return (fs::path(o.save_plans) / saved_file(r.iteration, kind))
                .string();
          };
          write_json_file(path("stocks"), stocks_to_json(sc, r.stocks));
          write_json_file(path("omega"), omega_to_json(sc, r.omega));
          if (!r.plan.robots.empty()) save_plan(r.plan, path("plan"));
          if (!r.executed.robots.empty())
            save_plan(r.executed, path("executed"));
        }
      });
  std::signal(SIGINT, previous);
  if (!o.quiet) {
    std::cout << (result.converged ? "converged" : "not converged") << " after "
              << result.iterations.size() << " iterations";
    if (result.interrupted) std::cout << " (interrupted)";
    if (!sc.dynamics.reset)
      std::cout << " (the truth carries over: the loop runs its iteration "
                   "budget)";
    std::cout << "\n";
    if (result.oracle_satisfaction)
      std::cout << "oracle satisfaction "
                << fixed(*result.oracle_satisfaction, 3) << "\n";
  }
  const nlohmann::json result_json = to_json(sc, seed, result);
  if (!o.output.empty()) {
    write_json_file(o.output, result_json);
    if (!o.quiet) std::cout << "result: " << o.output << "\n";
  }
  if (!o.report.empty()) {
    std::vector<Plan> plans;
    for (const IterationRecord& r : result.iterations) plans.push_back(r.plan);
    write_run_report(o.report, sc, result_json, plans, &result.belief);
    if (!o.quiet)
      std::cout << "report: " << (fs::path(o.report) / "index.html").string()
                << "\n";
  }
  return result.interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace

Command add_run_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "run",
      "Run the iterative loop: plan on the belief, execute against the truth, "
      "observe, update the belief, replan");
  auto o = std::make_shared<RunCommandOptions>();
  app->add_option("SCENARIO", o->scenario, "Scenario JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("-o,--output", o->output, "Write the result JSON here")
      ->check(file_name());
  app->add_option("--seed", o->seed,
                  "Random seed (default: the scenario's loop.seed)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--max-iterations", o->max_iterations,
                  "Stop after this many iterations (default: the scenario's)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--time-limit", o->time_limit,
                  "Solver limit per round in seconds (default: the scenario's)")
      ->check(finite_number(0, kMaxMagnitude, true));
  app->add_option("--threads", o->threads,
                  "Solver threads (default: the scenario's)")
      ->check(CLI::Range(1, kMaxThreads));
  app->add_option("--exploration-weight", o->exploration_weight,
                  "w in J_sat + w*alpha*J_exp (default: the scenario's)")
      ->check(finite_number(0, kMaxMagnitude));
  app->add_option("--risk", o->risk,
                  "Plan on the stock each state holds with probability >= "
                  "1 - EPS under the belief, 0 <= EPS < 0.5 (default: the "
                  "scenario's loop.risk, 0 = the mean)")
      ->check(finite_number(0, 0.5))
      ->check(risk_level())
      ->type_name("EPS");
  app->add_option("--repair", o->repair,
                  "Replan the rest of the horizon when a pickup finds less "
                  "than the plan expected")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app->add_flag(
      "--oracle", o->oracle,
      "Finish with a round planned on the truth (alpha 0) as the reference");
  app->add_flag("--quiet", o->quiet, "No progress lines");
  app->add_option(
         "--save-plans", o->save_plans,
         "Write every round's stocks, uncertainty map, plan and executed plan "
         "into this folder (catlas plan --stocks/--omega replays a round)")
      ->check(file_name());
  app->add_option("--report", o->report,
                  "Write an HTML report (index.html, the run curves, maps "
                  "and every plan as SVG) into this folder")
      ->check(file_name());
  auto limits = add_limit_options(*app, true);
  return {app, [o, limits] {
            limits->apply();
            return run_run(*o);
          }};
}

}  // namespace catlas::cli
