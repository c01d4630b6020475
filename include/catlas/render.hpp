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
};

/// The environment map as SVG: states drawn from their polygon `shape`, else
/// as a square cell around `xy`, else (when some state has neither) in an
/// automatic layout by breadth-first layers; edges as thin lines; labelled
/// states coloured by label (legend); states without edges as impassable
/// (brown); then the layers. Throws InputError "render.plan" (with the JSON
/// path in the plan) when the plan names an unknown state. Preconditions
/// (checked): stocks are H×Q and Ω has Q entries.
std::string render_map_svg(const Scenario& sc, const MapLayers& layers);

/// The run curves of a result file (`catlas run -o`, README "Result
/// format"): satisfaction per iteration (planned, executed, the oracle as a
/// dashed line) and estimation error per resource per iteration, as two
/// panels. Throws InputError "render.result" with the JSON path (in `file`)
/// on a missing or ill-typed field.
std::string render_run_svg(const nlohmann::json& result,
                           const std::string& file = "");

/// Writes an HTML report of a run into `dir` (created if needed): index.html
/// with a table of the iterations, and the pictures next to it: run.svg (the
/// curves), map-truth.svg, map-belief.svg (final belief mean and Ω, when
/// `final_belief` is given) and plan-<i>.svg for every plans[i] with robots
/// (plans[i] is the plan of iteration i). No other file is written or
/// removed. Self-contained: no script, no external style sheet. Throws
/// InputError "render.result" on a malformed result, "render.report_dir" if
/// `dir` cannot be created, "io.write" if a file cannot be written.
void write_run_report(const std::string& dir, const Scenario& sc,
                      const nlohmann::json& result,
                      const std::vector<Plan>& plans,
                      const Belief* final_belief);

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
