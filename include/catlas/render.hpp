// Pictures as SVG, written by catlas itself: line charts (the iteration
// curves and the sweep plots), the environment map with stocks, uncertainty
// and robot trajectories, and an HTML report of a run (docs/render.md).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "catlas/belief.hpp"
#include "catlas/loop.hpp"
#include "catlas/plan.hpp"
#include "catlas/scenario.hpp"

namespace catlas {

/// One line of a chart: points (x[i], y[i]); a point with a non-finite
/// coordinate is left out and breaks the line. Precondition (checked):
/// x.size() == y.size().
struct ChartSeries {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
  /// SVG colour; empty: the palette colour of the series' index
  std::string color = "";
  bool markers = true;  ///< a dot at every point
  double width = 2;     ///< line width in pixels
};

/// One chart: axes, one line per series and a legend. The axes cover every
/// finite point and, when finite, y_min / y_max (e.g. 0 and 1 for a fraction).
struct ChartPanel {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series = {};
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
};

/// Panels side by side in one SVG document: axes with round tick values and
/// labels, one coloured polyline (with markers) per series, a legend. Empty
/// panels and series are drawn as empty axes.
std::string render_charts_svg(const std::vector<ChartPanel>& panels);

/// What to draw on top of the environment map. Every layer is optional.
struct MapLayers {
  std::string title;
  /// Trajectories: one `<path class="robot" data-robot="ID">` per robot.
  std::optional<Plan> plan;
  std::string plan_file;  ///< names the plan in error messages
  /// Stocks H×Q (rows resources, columns states, like Scenario::truth and
  /// Belief::mean): a bar per resource in each cell, with the amounts.
  std::optional<Eigen::MatrixXd> stocks;
  std::string stocks_caption = "stocks";  ///< legend heading of the bars
  /// Uncertainty map Ω (one entry per state): cell shading, darker = larger.
  std::optional<Eigen::VectorXd> omega;
  /// A frame at time step `time` (with `plan`): instead of the trajectories,
  /// the plan replayed from `stocks` (zero without) by the monitor's replay,
  /// as `catlas check` replays it: one `<circle class="robot"
  /// data-robot="ID">` per robot where it is then (part of the way along an
  /// edge while travelling, outlined dark while it carries something), the
  /// stocks after the step's arrivals, claims and pickups (bars scaled to the
  /// largest amount at any step), and the regions of the claims running
  /// then, with their credit.
  std::optional<int> time;
};

/// The environment map as SVG: states drawn from their polygon `shape`, else
/// as a square cell around `xy`, else (when some state has neither) in an
/// automatic layout by breadth-first layers; edges as thin lines; labelled
/// states coloured by label (legend); states without edges as impassable
/// (brown); then the layers. Throws InputError "render.plan" (with the JSON
/// path in the plan) when the plan names an unknown state, "render.time"
/// when `time` is given without a plan or outside [0, K]. Preconditions
/// (checked): stocks are H×Q and Ω has Q entries.
std::string render_map_svg(const Scenario& sc, const MapLayers& layers);

/// The iteration numbers of a result file (`catlas run -o`), in file order,
/// read by the same reader as render_run_svg (InputError "render.result"
/// with the JSON path in `file` on a missing or ill-typed field).
std::vector<int> result_iterations(const nlohmann::json& result,
                                   const std::string& file = "");

/// The run curves of a result file (`catlas run -o`,
/// docs/result-format.md): satisfaction per iteration (planned, executed, the
/// oracle as a dashed line) and estimation error per resource per iteration, as
/// two panels. Throws InputError "render.result" with the JSON path (in `file`)
/// on a missing or ill-typed field.
std::string render_run_svg(const nlohmann::json& result,
                           const std::string& file = "");

/// One plan the viewer shows, replayed from `initial` (H×Q) by the
/// monitor's replay.
struct ViewerPlan {
  Plan plan;
  Eigen::MatrixXd initial;
  std::string file;  ///< names the plan in error messages
};

/// What the viewer shows at one setting of its iteration selector: a plan,
/// an executed plan or both (overlaid, where they part marked), with the
/// belief and the uncertainty map the round planned with.
struct ViewerIteration {
  std::string label;  ///< e.g. "iteration 3"
  std::optional<ViewerPlan> planned;
  std::optional<ViewerPlan> executed;
  std::optional<Eigen::MatrixXd> belief;  ///< H×Q, shown on hover
  std::optional<Eigen::VectorXd> omega;   ///< Q entries, shading
  /// Figures shown as they are (name → number, string or {name: number}),
  /// e.g. a result's iteration record.
  nlohmann::json figures = nlohmann::json::object();
};

/// The viewer's content.
struct ViewerInput {
  std::string title;  ///< default: the scenario's name
  std::vector<ViewerIteration> iterations;
  bool run = false;  ///< a run's: the page has the iteration selector
};

/// The interactive viewer (docs/render.md, "The viewer") as one
/// self-contained HTML page (inline script and style, no network): the map,
/// a time slider with play/pause/step and a speed setting, the robots where
/// they are at each time (moving along edges), with their loads, the stocks
/// of every state, the regions of the claims running, for a run an
/// iteration selector. Every plan is replayed from its `initial` stocks by
/// the monitor's replay and the steps are embedded as JSON; the page's
/// script only interpolates and draws. Throws InputError "render.plan" for a
/// plan naming an unknown state. Precondition (checked): at least one
/// iteration; stocks H×Q, Ω of Q entries.
std::string render_viewer_html(const Scenario& sc, const ViewerInput& input);

/// The viewer's content for a run: one iteration per record, its plan
/// replayed from the stocks it declares (those it planned on) and its
/// executed plan from the stocks it declares (the truth it met), the stocks
/// and Ω it planned with, and the figures of the result's iteration record
/// (`result`, the result file's JSON; may be null).
ViewerInput run_viewer_input(const Scenario& sc, const nlohmann::json& result,
                             const std::vector<IterationRecord>& iterations,
                             const std::string& title = "");

/// Writes an HTML report of a run into `dir` (created if needed): index.html
/// with a table of the iterations, and the pictures next to it: run.svg (the
/// curves), map-truth.svg, map-belief.svg (final belief mean and Ω, when
/// `final_belief` is given), plan-<i>.svg for every plans[i] with robots
/// (plans[i] is the plan of iteration i) and, when `viewer` is given,
/// viewer.html (render_viewer_html), linked from index.html. No other file
/// is written or removed. Self-contained: index.html has no script and no
/// external style sheet (the viewer has its script inline). Throws
/// InputError "render.result" on a malformed result, "render.report_dir" if
/// `dir` cannot be created, "io.write" if a file cannot be written.
void write_run_report(const std::string& dir, const Scenario& sc,
                      const nlohmann::json& result,
                      const std::vector<Plan>& plans,
                      const Belief* final_belief,
                      const ViewerInput* viewer = nullptr);

/// Whether write_run_report may write a file `name` into its folder for a run
/// of at most `iterations` iterations (index.html, run.svg, map-truth.svg,
/// map-belief.svg, plan-<i>.svg with i < iterations), so that a caller can
/// refuse a folder holding an input under one of these names beforehand.
bool is_run_report_file(const std::string& name, int iterations);

/// `text` with & < > " ' replaced by XML entities (for SVG and HTML).
std::string xml_escape(std::string_view text);

/// A number for SVG coordinates: at most two decimals, no trailing zeros,
/// no "-0" (non-finite values print as 0).
std::string svg_number(double x);

/// Colour i (modulo 10) of the fixed palette used for series, classes and
/// resources (Tableau 10), as "#rrggbb".
std::string palette_color(int i);

}  // namespace catlas
