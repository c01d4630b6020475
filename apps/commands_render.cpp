// `catlas render SCENARIO [PLAN|RESULT] -o OUT.svg`: draws the map (with a
// plan's trajectories) or a run's curves as SVG.
#include <Eigen/Core>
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
};

int run_render(const RenderOptions& o) {
  const Scenario sc = load_scenario(o.scenario);
  guard_output(o.output,
               {o.scenario, sc.lomap_file, o.input, o.stocks, o.omega});
  std::optional<Plan> plan;
  if (!o.input.empty()) {
    const nlohmann::json j =
        parse_json_text(read_text_file(o.input), o.input, "render");
    if (j.is_object() && j.contains("iterations")) {
      if (!o.stocks.empty() || !o.omega.empty())
        throw InputError("cli.render_option", SourceLocation{o.input, 0, 0, {}},
                         "--stocks and --omega apply to maps, not to a result "
                         "file");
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
  MapLayers layers;
  layers.title = o.title;
  layers.plan = plan;
  layers.plan_file = o.input;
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
  write_text_file(o.output, render_map_svg(sc, layers));
  std::cout << "map: " << o.output << "\n";
  return kExitOk;
}

}  // namespace

Command add_render_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "render",
      "Draw SVG pictures: the map (with the truth, given stocks, an "
      "uncertainty map, a plan's trajectories) or a run's curves");
  auto o = std::make_shared<RenderOptions>();
  app->add_option("SCENARIO", o->scenario, "Scenario JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("INPUT", o->input,
                  "A plan file (draws its trajectories on the map) or a "
                  "result file of catlas run (draws the curves)")
      ->check(CLI::ExistingFile);
  app->add_option("-o,--output", o->output, "Write the SVG here")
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
  auto limits = add_limit_options(*app, false);
  return {app, [o, limits] {
            limits->apply();
            return run_render(*o);
          }};
}

}  // namespace catlas::cli
