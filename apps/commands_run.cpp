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

#include "catlas/io.hpp"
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
  std::optional<double> risk;         // unset: the scenario's loop.risk
  std::optional<double> travel_risk;  // unset: the scenario's loop setting
  std::string repair = "on";
  std::string isolate;  // empty: the scenario's solver.isolate
  std::string resume;   // a result file of a run to go on with
};

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// One line per iteration. The iteration is numbered as in the result file,
// the saved plans and the report (from 0); the budget is on the line
// before the first.
std::string progress_line(const IterationRecord& r, bool travelling) {
  std::string line = "iter " + std::to_string(r.iteration) + "  alpha " +
                     fixed(r.alpha, 3) + "  planned " +
                     fixed(r.satisfaction_planned, 3) + "  executed " +
                     fixed(r.satisfaction_executed, 3) + "  explored " +
                     fixed(r.exploration, 2);
  if (!r.estimation_error.empty()) {  // none without resources
    line += "  error";
    for (const auto& [h, e] : r.estimation_error)
      line += " " + h + " " + fixed(e, 2);
  }
  if (r.risk > 0)
    line += "  (mean " + fixed(r.satisfaction_planned_mean, 3) + ")";
  if (travelling) {  // travel uncertainty (issue 35)
    line += "  success " + fixed(r.success_probability, 3);
    if (r.travel.is_object() && !r.travel.value("as_planned", true))
      line += " (deviated)";
    line += "  travel error " + fixed(r.travel_error, 3);
  }
  line += "  solve " + fixed(r.solve_seconds, 1) + "s";
  // What the robots expected, on what they knew at t, from going on with the
  // plan and from the repaired one: the decision's figures.
  for (const RepairRecord& x : r.repairs) {
    line += "  repair t=" + std::to_string(x.time);
    if (x.status != "optimal" && x.status != "feasible") {
      line += " no plan (" + x.status + ")";
      continue;
    }
    line += " expected " + fixed(x.expected_before, 3) + "->" +
            fixed(x.expected_after, 3) + (x.accepted ? "" : " declined");
  }
  if (r.status == "feasible" && std::isfinite(r.gap)) {
    line += "  (feasible, gap " + fixed(100 * r.gap, 1) + "%)";
  } else if (r.status != "optimal") {
    line += "  (" + r.status + ")";
  }
  return line;
}

// FNV-1a of a file's bytes, as text: a resumed run checks that the scenario
// is the one the run began with.
std::string content_hash(const std::string& path) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : read_text_file(path)) h = (h ^ c) * 1099511628211ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx",
                static_cast<unsigned long long>(h));
  return buf;
}

// The file to resume: its JSON and its settings (scenario first).
struct Journal {
  nlohmann::json file;
  nlohmann::json settings;
};

Journal read_journal(const std::string& path) {
  Journal j;
  j.file = parse_json_text(read_text_file(path), path, "resume");
  const nlohmann::json* settings = nullptr;
  if (j.file.is_object() && j.file.contains("resume") &&
      j.file["resume"].is_object() && j.file["resume"].contains("settings"))
    settings = &j.file["resume"]["settings"];
  if (!settings) {
    if (j.file.is_object() && j.file.contains("iterations"))
      throw InputError("resume.finished", SourceLocation{path, 0, 0, {}},
                       "nothing to resume: the run of this result file "
                       "ended (it has no \"resume\" object)");
    throw InputError("resume.missing", SourceLocation{path, 0, 0, {}},
                     "expected a result file of catlas run -o, with its "
                     "\"resume\" object");
  }
  j.settings = *settings;
  if (!j.settings.is_object() || !j.settings.contains("scenario") ||
      !j.settings["scenario"].is_string())
    throw InputError("resume.settings",
                     SourceLocation{path, 0, 0, "/resume/settings/scenario"},
                     "expected the scenario file the run began with");
  return j;
}

int run_run(const RunCommandOptions& given) {
  RunCommandOptions o = given;
  std::optional<Journal> journal;
  if (!o.resume.empty()) {
    // The run's own settings: the command line names only outputs.
    if (o.seed || o.max_iterations || o.time_limit || o.threads ||
        o.exploration_weight || o.risk || o.travel_risk || o.oracle ||
        o.repair != "on")
      throw InputError("cli.resume_options", SourceLocation{o.resume, 0, 0, {}},
                       "--resume goes on with the settings of the run it "
                       "continues: give only -o, --save-plans, --report, "
                       "--isolate and --quiet with it");
    journal = read_journal(o.resume);
    const std::string scenario = journal->settings["scenario"];
    if (!o.scenario.empty() && o.scenario != scenario)
      throw InputError("resume.scenario", SourceLocation{o.resume, 0, 0, {}},
                       "the run began with the scenario '" + scenario +
                           "', not '" + o.scenario + "'");
    o.scenario = scenario;
    if (o.output.empty()) o.output = o.resume;
  } else if (o.scenario.empty()) {
    throw InputError("cli.missing_scenario", SourceLocation{},
                     "give a SCENARIO file, or --resume RESULT");
  }
  const Scenario sc = load_scenario(o.scenario);
  guard_output(o.output, {o.scenario, sc.lomap_file});
  check_model_size(sc);
  namespace fs = std::filesystem;
  // Every output before the work, not after a long run.
  check_output_file(o.output, "-o");
  check_output_folder(o.report, "--report", "cli.report_dir");
  check_output_folder(o.save_plans, "--save-plans", "cli.save_plans");
  LoopOptions lo = loop_options(sc);
  std::optional<LoopState> state;
  if (journal) {
    apply_loop_settings(journal->settings, o.resume, lo);
    // Isolation changes no result: a resume may choose it.
    if (!o.isolate.empty()) lo.planner.solver.isolate = o.isolate == "on";
    if (journal->settings.value("scenario_hash", "") !=
        content_hash(o.scenario))
      throw InputError(
          "resume.scenario", SourceLocation{o.resume, 0, 0, {}},
          "the scenario '" + o.scenario + "' changed since the run began");
    state = read_loop_state(sc, journal->file, o.resume);
    lo.resume = &state->result;
  } else {
    if (o.seed) lo.settings.seed = static_cast<unsigned long long>(*o.seed);
    if (o.max_iterations) lo.settings.max_iterations = *o.max_iterations;
    if (o.exploration_weight)
      lo.settings.exploration_weight = *o.exploration_weight;
    if (o.time_limit) lo.planner.solver.time_limit_s = *o.time_limit;
    if (o.threads) lo.planner.solver.threads = *o.threads;
    if (!o.isolate.empty()) lo.planner.solver.isolate = o.isolate == "on";
    if (o.risk) lo.settings.risk = *o.risk;
    if (o.travel_risk) lo.settings.travel_risk = *o.travel_risk;
    lo.oracle = o.oracle;
    lo.repair = o.repair == "on";
  }
  if (lo.repair && !journal)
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
  if (state) rng = state->rng;
  // The journal: after every iteration the result so far, with what the
  // loop needs to go on (catlas run --resume).
  nlohmann::json settings = loop_settings_to_json(lo);
  settings["scenario"] = o.scenario;
  settings["scenario_hash"] = content_hash(o.scenario);
  lo.on_progress = [&](const LoopResult& so_far) {
    if (o.output.empty()) return;
    nlohmann::json j = to_json(sc, seed, so_far);
    j["resume"] = loop_state_to_json(sc, so_far, rng, settings);
    write_json_file(o.output, j);
  };
  const WorldExecutor executor =
      lo.repair ? repairing_simulator(rng, lo) : world_simulator(rng);
  if (state && !o.quiet)
    std::cout << "resuming " << o.resume << " after "
              << state->result.iterations.size() << " iterations\n";
  if (!o.quiet)
    std::cout << "iterations: at most " << lo.settings.max_iterations
              << ", numbered 0 to " << lo.settings.max_iterations - 1
              << " (as in the result file, the saved plans and the report)"
              << std::endl;
  const LoopResult result =
      run_loop(sc, lo, executor, [&](const IterationRecord& r) {
        std::signal(SIGINT, on_sigint);  // the solver may have taken it over
        if (!o.quiet)
          std::cout << progress_line(r, sc.has_travel_uncertainty())
                    << std::endl;
        if (!o.save_plans.empty()) {
          const std::string stem =
              (fs::path(o.save_plans) /
               ("iteration-" + std::to_string(r.iteration)))
                  .string();
          write_json_file(stem + "-stocks.json", stocks_to_json(sc, r.stocks));
          write_json_file(stem + "-omega.json", omega_to_json(sc, r.omega));
          if (!r.plan.robots.empty()) save_plan(r.plan, stem + "-plan.json");
          if (!r.executed.robots.empty())
            save_plan(r.executed, stem + "-executed.json");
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
    // An interrupted run keeps what --resume needs.
    nlohmann::json out = result_json;
    if (result.interrupted)
      out["resume"] = loop_state_to_json(sc, result, rng, settings);
    write_json_file(o.output, out);
    if (!o.quiet) std::cout << "result: " << o.output << "\n";
  }
  if (!o.report.empty()) {
    std::vector<Plan> plans;
    for (const IterationRecord& r : result.iterations) plans.push_back(r.plan);
    const ViewerInput viewer =
        run_viewer_input(sc, result_json, result.iterations);
    write_run_report(o.report, sc, result_json, plans, &result.belief, &viewer);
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
  app->add_option("SCENARIO", o->scenario,
                  "Scenario JSON file (with --resume: the run's, if given)")
      ->check(CLI::ExistingFile);
  app->add_option("-o,--output", o->output,
                  "Write the result JSON here, after every iteration (with "
                  "what --resume needs until the run ends)");
  app->add_option("--resume", o->resume,
                  "Go on with the run whose result file this is (killed or "
                  "interrupted), with its settings, to the result it would "
                  "have had; writes there unless -o is given")
      ->check(CLI::ExistingFile)
      ->type_name("RESULT");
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
  app->add_option("--travel-risk", o->travel_risk,
                  "Plan on edge durations under which each round's plan "
                  "succeeds with probability >= 1 - EPS, 0 <= EPS < 1 "
                  "(default: the scenario's loop.travel_risk, else the "
                  "nominal weights)")
      ->check(finite_number(0, 1))
      ->check(travel_risk_level())
      ->type_name("EPS");
  app->add_option("--repair", o->repair,
                  "Replan the rest of the horizon when a pickup finds less "
                  "than the plan expected")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app->add_option("--isolate", o->isolate,
                  "Solve in a child process, so that a crash inside the "
                  "solver fails that round's solve, not the run (default: "
                  "the scenario's solver.isolate, on)")
      ->check(CLI::IsMember({"on", "off"}));
  app->add_flag(
      "--oracle", o->oracle,
      "Finish with a round planned on the truth (alpha 0) as the reference");
  app->add_flag("--quiet", o->quiet, "No progress lines");
  app->add_option(
      "--save-plans", o->save_plans,
      "Write every round's stocks, uncertainty map, plan and executed plan "
      "into this folder (catlas plan --stocks/--omega replays a round)");
  app->add_option("--report", o->report,
                  "Write an HTML report (index.html, the run curves, maps "
                  "and every plan as SVG, and viewer.html, the plans over "
                  "time) into this folder");
  auto limits = add_limit_options(*app, true);
  return {app, [o, limits] {
            limits->apply();
            return run_run(*o);
          }};
}

}  // namespace catlas::cli
