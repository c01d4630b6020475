// `catlas render SCENARIO [PLAN|RESULT] -o OUT.svg|OUT.html`: draws the map
// (with a plan's trajectories, or its frame at a time step) or a run's curves
// as SVG, or writes the interactive viewer of a plan or a run as HTML.
#include <Eigen/Core>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "catlas/error.hpp"
#include "catlas/io.hpp"
#include "catlas/monitor.hpp"
#include "catlas/plan.hpp"
#include "catlas/planner.hpp"
#include "catlas/render.hpp"
#include "catlas/scenario.hpp"
#include "catlas/stocks.hpp"
#include "cli.hpp"

namespace catlas::cli {
namespace {

struct RenderOptions {
  std::string scenario;
  std::string input;  // plan or result file, may be empty
  std::string output;
  std::string stocks;  // "" = default (truth for a map)
  std::string omega;
  std::string title;
  std::optional<int> time;  // an SVG frame at this step
  std::string plans;        // the --save-plans folder of a result
};

bool html_output(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(c));
  return ext == ".html" || ext == ".htm";
}

InputError option_error(const std::string& message) {
  return InputError("cli.render_option", SourceLocation{}, message);
}

// The viewer of a run: every iteration of the result with the files that
// `catlas run --save-plans DIR` wrote for it (iteration-<i>-plan.json,
// -executed.json, -stocks.json, -omega.json; an iteration without a plan
// file shows no robots).
int render_run_viewer(const Scenario& sc, const RenderOptions& o,
                      const nlohmann::json& result) {
  namespace fs = std::filesystem;
  // Read (and checked) as render_run_svg reads it.
  const std::vector<int> iterations = result_iterations(result, o.input);
  if (!fs::is_directory(o.plans))
    throw InputError("render.plans", SourceLocation{o.plans, 0, 0, {}},
                     "expected the folder of catlas run --save-plans");
  std::vector<IterationRecord> records;
  int plans_found = 0;
  for (const int iteration : iterations) {
    IterationRecord r;
    r.iteration = iteration;
    const std::string stem =
        (fs::path(o.plans) / ("iteration-" + std::to_string(r.iteration)))
            .string();
    auto file = [&](const char* suffix) {
      const std::string path = stem + suffix;
      guard_output(o.output, {path});
      return fs::exists(path) ? path : std::string();
    };
    if (const std::string f = file("-plan.json"); !f.empty()) {
      r.plan = load_plan(f);
      ++plans_found;
    }
    if (const std::string f = file("-executed.json"); !f.empty()) {
      r.executed = load_plan(f);
      ++plans_found;
    }
    if (const std::string f = file("-stocks.json"); !f.empty())
      r.stocks = load_stocks(sc, f);
    if (const std::string f = file("-omega.json"); !f.empty())
      r.omega = load_omega(sc, f);
    records.push_back(std::move(r));
  }
  if (plans_found == 0)
    throw InputError("render.plans", SourceLocation{o.plans, 0, 0, {}},
                     "no plan of the result's iterations here "
                     "(iteration-<i>-plan.json, iteration-<i>-executed.json "
                     "as catlas run --save-plans writes them)");
  write_text_file(
      o.output,
      render_viewer_html(sc, run_viewer_input(sc, result, records, o.title)));
  std::cout << "viewer: " << o.output << "\n";
  return kExitOk;
}

int run_render(const RenderOptions& o) {
  const Scenario sc = load_scenario(o.scenario);
  guard_output(o.output, {o.scenario, sc.lomap_file, o.input, o.stocks, o.omega,
                          o.plans});
  check_output_file(o.output, "-o");
  const bool html = html_output(o.output);
  if (html && o.time)
    throw option_error(
        "--time draws an SVG frame; the viewer (.html) has its time slider");
  if (!o.plans.empty() && !html)
    throw option_error("--plans applies to the viewer of a result (.html)");
  std::optional<Plan> plan;
  if (!o.input.empty()) {
    const nlohmann::json j =
        parse_json_text(read_text_file(o.input), o.input, "render");
    if (j.is_object() && j.contains("iterations")) {
      if (!o.stocks.empty() || !o.omega.empty())
        throw InputError("cli.render_option", SourceLocation{o.input, 0, 0, {}},
                         "--stocks and --omega apply to maps, not to a result "
                         "file");
      if (o.time)
        throw option_error("--time needs a plan file, not a result file");
      if (html) {
        if (o.plans.empty())
          throw option_error(
              "the viewer of a result needs its plans: --plans DIR, the "
              "folder of catlas run --save-plans DIR");
        return render_run_viewer(sc, o, j);
      }
      write_text_file(o.output, render_run_svg(j, o.input));
      std::cout << "curves: " << o.output << "\n";
      return kExitOk;
    }
    if (!j.is_object() || !j.contains("robots") || j.contains("environment"))
      throw InputError(
          "render.input", SourceLocation{o.input, 0, 0, {}},
          std::string(j.is_object() && j.contains("environment")
                          ? "this is a scenario file; "
                          : "") +
              "expected a plan file (with \"robots\") or a result file "
              "(with \"iterations\")");
    plan = plan_from_json(j, o.input);
  }
  if (!o.plans.empty())
    throw option_error("--plans applies to the viewer of a result file");
  if (o.time && !plan) throw option_error("--time needs a plan file");
  if (html && !plan)
    throw option_error("the viewer (.html) needs a plan or a result file");
  const bool replayed = html || o.time;  // the stocks are a replay's start
  if (replayed && o.stocks == "none")
    throw option_error(
        "--stocks none: a plan over time is replayed from stocks (truth, "
        "plan or a file)");
  MapLayers layers;
  layers.title = o.title;
  layers.plan = plan;
  layers.plan_file = o.input;
  layers.time = o.time;
  const std::string stocks = o.stocks.empty() ? "truth" : o.stocks;
  if (stocks == "truth") {
    layers.stocks = sc.truth;
    layers.stocks_caption = "truth";
  } else if (stocks == "plan") {
    if (!plan)
      throw InputError("cli.render_option",
                       SourceLocation{"--stocks", 0, 0, {}},
                       "--stocks plan needs a plan file");
    layers.stocks = declared_stocks(sc, *plan);
    layers.stocks_caption = "the plan's stocks";
  } else if (stocks != "none") {
    layers.stocks = load_stocks(sc, stocks);
  }
  if (!o.omega.empty()) layers.omega = load_omega(sc, o.omega);
  if (html) {
    ViewerInput input;
    input.title = o.title;
    ViewerIteration it;
    it.label = "plan";
    it.planned = ViewerPlan{*plan, *layers.stocks, o.input};
    it.omega = layers.omega;
    input.iterations.push_back(std::move(it));
    write_text_file(o.output, render_viewer_html(sc, input));
    std::cout << "viewer: " << o.output << "\n";
    return kExitOk;
  }
  write_text_file(o.output, render_map_svg(sc, layers));
  std::cout << (o.time ? "frame: " : "map: ") << o.output << "\n";
  return kExitOk;
}

}  // namespace

Command add_render_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "render",
      "Draw SVG pictures: the map (with the truth, given stocks, an "
      "uncertainty map, a plan's trajectories or its frame at a time step) "
      "or a run's curves; or write the interactive viewer of a plan or a "
      "run (-o FILE.html)");
  auto o = std::make_shared<RenderOptions>();
  app->add_option("SCENARIO", o->scenario, "Scenario JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("INPUT", o->input,
                  "A plan file (draws its trajectories on the map) or a "
                  "result file of catlas run (draws the curves)")
      ->check(CLI::ExistingFile);
  app->add_option("-o,--output", o->output,
                  "Write the SVG here, or the viewer when the name ends in "
                  ".html")
      ->required()
      ->check(file_name());
  app->add_option("--stocks", o->stocks,
                  "Stocks drawn on the map: truth (default), plan (the plan's "
                  "declared stocks), none, or a JSON file {resource: {state: "
                  "amount}}")
      ->check(file_name());
  app->add_option("--omega", o->omega,
                  "Shade the map by an uncertainty map: a JSON file "
                  "{state: weight}")
      ->check(file_name());
  app->add_option("--title", o->title,
                  "Title of the map (default: the scenario's name)");
  app->add_option("--time", o->time,
                  "Draw the plan's frame at this time step: the robots where "
                  "they are, their loads, the stocks then and the claims "
                  "running (the plan replayed from --stocks)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--plans", o->plans,
                  "The viewer of a result (-o FILE.html): the folder its "
                  "catlas run --save-plans wrote")
      ->check(CLI::ExistingDirectory);
  auto limits = add_setting_options(*app, "render");
  return {app, [o, limits] {
            limits->apply_limits();
            return run_render(*o);
          }};
}

}  // namespace catlas::cli
