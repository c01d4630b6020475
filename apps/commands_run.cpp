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
  bool quiet = false;
  std::optional<double> travel_risk;  // unset: the scenario's loop setting
  std::string solver;                 // empty: the scenario's solver.backend
  std::string resume;                 // a result file of a run to go on with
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

// The file to resume: its JSON and its settings (scenario first).
struct Journal {
  nlohmann::json file;
  nlohmann::json settings;
  nlohmann::json provenance;  // null in a journal written before it existed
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
  if (j.file.contains("provenance")) j.provenance = j.file["provenance"];
  if (!j.settings.is_object() || !j.settings.contains("scenario") ||
      !j.settings["scenario"].is_string())
    throw InputError("resume.settings",
                     SourceLocation{path, 0, 0, "/resume/settings/scenario"},
                     "expected the scenario file the run began with");
  return j;
}

int run_run(const RunCommandOptions& given_options,
            const SettingOptions& options) {
  RunCommandOptions o = given_options;
  const SettingValues given = options.given();
  std::optional<Journal> journal;
  if (!o.resume.empty()) {
    // The run's own settings: the command line names only outputs (and
    // isolation and the input limits, which change no result).
    for (const auto& entry : given)
      if (entry.first != Setting::kIsolate &&
          entry.first < Setting::kMaxFileSize)
        throw InputError(
            "cli.resume_options", SourceLocation{o.resume, 0, 0, {}},
            "--resume goes on with the settings of the run it continues (" +
                setting_record(entry.first).flag +
                " was given): give only -o, --save-plans, --report, "
                "--isolate, --quiet and the input limits with it");
    if (!o.solver.empty() || o.travel_risk)
      throw InputError(
          "cli.resume_options", SourceLocation{o.resume, 0, 0, {}},
          "--resume goes on with the settings of the run it continues "
          "(--solver or --travel-risk was given): give only -o, --save-plans, "
          "--report, "
          "--isolate, --quiet and the input limits with it");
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
  // The folders' files too: a scenario named iteration-0-plan.json in the
  // --save-plans folder, or index.html in the --report folder, was replaced.
  const int iterations =
      journal && journal->settings.contains("max_iterations") &&
              journal->settings["max_iterations"].is_number_integer()
          ? journal->settings["max_iterations"].get<int>()
      : given.count(Setting::kMaxIterations)
          ? given.at(Setting::kMaxIterations).value.get<int>()
          : sc.loop.max_iterations;
  guard_folder_output(
      "--save-plans", o.save_plans,
      [&](const std::string& name) { return is_saved_file(name, iterations); },
      {o.scenario, sc.lomap_file});
  guard_folder_output("--report", o.report,
                      [&](const std::string& name) {
                        return is_run_report_file(name, iterations);
                      },
                      {o.scenario, sc.lomap_file});
  namespace fs = std::filesystem;
  // Every output before the work, not after a long run.
  check_output_file(o.output, "-o");
  check_output_folder(o.report, "--report", "cli.report_dir");
  check_output_folder(o.save_plans, "--save-plans", "cli.save_plans");
  // The settings in force and where each came from: the options given
  // over the scenario's, the table's defaults where it has none.
  SettingValues in_force;
  LoopOptions lo = loop_options(sc, "run", given, &in_force);
  // A round that starts on the graph checks the model's size itself, when
  // it has to build the model (as catlas plan).
  if (!graph_first(sc, lo.planner)) check_model_size(sc);
  std::optional<LoopState> state;
  nlohmann::json provenance;
  if (journal) {
    apply_loop_settings(journal->settings, o.resume, lo);
    if (journal->settings.value("scenario_hash", "") !=
        content_hash(o.scenario))
      throw InputError(
          "resume.scenario", SourceLocation{o.resume, 0, 0, {}},
          "the scenario '" + o.scenario + "' changed since the run began");
    state = read_loop_state(sc, journal->file, o.resume);
    lo.resume = &state->result;
    // The run keeps the provenance it began with; isolation and the input
    // limits change no result, and a resume may choose them.
    provenance = journal->provenance;
    for (const auto& [id, v] : given) {
      loop_field(lo, id).set(v.value);
      if (provenance.is_object() && provenance.contains("settings"))
        provenance["settings"][setting_record(id).name] = {
            {"value", v.value}, {"source", to_string(v.source)}};
    }
  } else {
    provenance =
        provenance_to_json(make_provenance("run", o.scenario, in_force));
    if (!o.solver.empty()) lo.planner.solver.backend = o.solver;
    if (o.travel_risk) lo.settings.travel_risk = *o.travel_risk;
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
  // The result file says what made it (docs/result-format.md).
  const auto result_json = [&](const LoopResult& so_far) {
    nlohmann::json j = to_json(sc, seed, so_far);
    if (!provenance.is_null()) j["provenance"] = provenance;
    return j;
  };
  lo.on_progress = [&](const LoopResult& so_far) {
    if (o.output.empty()) return;
    nlohmann::json j = result_json(so_far);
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
        if (!o.quiet) std::cout << progress_line(r) << std::endl;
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
  const nlohmann::json result_file = result_json(result);
  if (!o.output.empty()) {
    // An interrupted run keeps what --resume needs.
    nlohmann::json out = result_file;
    if (result.interrupted)
      out["resume"] = loop_state_to_json(sc, result, rng, settings);
    write_json_file(o.output, out);
    if (!o.quiet) std::cout << "result: " << o.output << "\n";
  }
  if (!o.report.empty()) {
    std::vector<Plan> plans;
    for (const IterationRecord& r : result.iterations) plans.push_back(r.plan);
    const ViewerInput viewer =
        run_viewer_input(sc, result_file, result.iterations);
    write_run_report(o.report, sc, result_file, plans, &result.belief, &viewer);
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
                  "what --resume needs until the run ends)")
      ->check(file_name());
  app->add_option("--resume", o->resume,
                  "Go on with the run whose result file this is (killed or "
                  "interrupted), with its settings, to the result it would "
                  "have had; writes there unless -o is given")
      ->check(CLI::ExistingFile)
      ->type_name("RESULT");
  // The settings (the table, catlas/settings.hpp) and the input limits.
  auto settings = add_setting_options(*app, "run");
  app->add_option("--solver", o->solver,
                  "The solver backend: cbc (CBC's library) or cbc-program "
                  "(CBC's program through MPS files) (default: the "
                  "scenario's solver.backend, cbc)")
      ->check(CLI::IsMember({"cbc", "cbc-program"}));
  app->add_option("--travel-risk", o->travel_risk,
                  "Plan on edge durations under which each round's plan "
                  "succeeds with probability >= 1 - EPS, 0 <= EPS < 1 "
                  "(default: the scenario's loop.travel_risk, else the "
                  "nominal weights)")
      ->check(finite_number(0, 1))
      ->check(travel_risk_level())
      ->type_name("EPS");
  app->add_flag("--quiet", o->quiet, "No progress lines");
  app->add_option(
         "--save-plans", o->save_plans,
         "Write every round's stocks, uncertainty map, plan and executed plan "
         "into this folder (catlas plan --stocks/--omega replays a round)")
      ->check(file_name());
  app->add_option("--report", o->report,
                  "Write an HTML report (index.html, the run curves, maps "
                  "and every plan as SVG, and viewer.html, the plans over "
                  "time) into this folder")
      ->check(file_name());
  return {app, [o, settings] {
            settings->apply_limits();
            return run_run(*o, *settings);
          }};
}

}  // namespace catlas::cli
