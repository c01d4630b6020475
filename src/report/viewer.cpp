// The HTML viewer of plans and runs over time (docs/render.md, "The
// viewer"): one self-contained page, the map drawn by the SVG map code, the
// step-by-step data of every plan computed here (report/frames.hpp) and
// embedded as JSON; the page's script (viewer.js) only interpolates and
// draws.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "catlas/error.hpp"
#include "catlas/monitor.hpp"
#include "catlas/render.hpp"
#include "report/frames.hpp"
#include "report/map_geometry.hpp"
#include "report/viewer_assets.hpp"

namespace catlas {
namespace {

namespace report = detail::report;

using nlohmann::json;
using report::Box;
using report::MapGeometry;
using report::PlanFrames;

constexpr double kAmountLine = 10;  // as the map draws the amounts

double pixel(double x) { return std::round(x * 10) / 10; }

json vector_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v[i] + 0.0);
  return out;
}

// A series of values by time step as its changes: [[k, value], ...].
template <class Value>
json changes_json(const std::vector<Value>& series) {
  json out = json::array();
  for (size_t k = 0; k < series.size(); ++k)
    if (k == 0 || !(series[k].array() == series[k - 1].array()).all())
      out.push_back({k, vector_json(series[k])});
  return out;
}

// A plan's frames as the page's data: its robots (position and drawn point
// per step, load changes), the stocks of `stock_states` (changes), the
// claims and the monitor's verdict.
json layer_json(const Scenario& sc, const MapGeometry& geo,
                const PlanFrames& frames, const std::string& name,
                const std::vector<int>& stock_states) {
  const std::vector<std::vector<Point>> xy = report::robot_pixels(geo, frames);
  json robots = json::array();
  for (size_t f = 0; f < frames.robots.size(); ++f) {
    const report::RobotFrames& rf = frames.robots[f];
    json pos = json::array(), points = json::array();
    for (int k = 0; k <= frames.horizon; ++k) {
      const report::FramePosition& p = rf.at[k];
      if (p.state >= 0)
        pos.push_back(p.state);
      else if (p.from >= 0)
        pos.push_back({p.from, p.to});
      else
        pos.push_back(nullptr);
      points.push_back(pixel(xy[f][k].x));
      points.push_back(pixel(xy[f][k].y));
    }
    robots.push_back({{"id", sc.robots[rf.robot].id},
                      {"cls", sc.robots[rf.robot].cls},
                      {"pos", std::move(pos)},
                      {"xy", std::move(points)},
                      {"load", changes_json(rf.load)}});
  }
  json stocks = json::object();
  for (int q : stock_states) {
    std::vector<Eigen::VectorXd> series;
    for (const Eigen::MatrixXd& s : frames.stocks) series.push_back(s.col(q));
    stocks[std::to_string(q)] = changes_json(series);
  }
  json claims = json::array();
  for (const report::ClaimFrames& c : frames.claims)
    claims.push_back({{"task", c.task},
                      {"t", c.t},
                      {"d", c.duration},
                      {"label", c.label},
                      {"region", c.region},
                      {"claimed", c.claimed},
                      {"counted", c.counted},
                      {"valid", c.valid}});
  json violations = json::array();
  for (size_t i = 0; i < frames.report.violations.size() && i < 20; ++i)
    violations.push_back(frames.report.violations[i].to_string());
  return {{"name", name},
          {"satisfaction", frames.report.satisfaction},
          {"feasible", frames.report.feasible},
          {"violation_count", frames.report.violations.size()},
          {"violations", std::move(violations)},
          {"robots", std::move(robots)},
          {"stocks", std::move(stocks)},
          {"claims", std::move(claims)}};
}

// The stock element of a state: one bar per resource at the bottom of its
// cell and, when they fit, one line per amount above (as the map draws
// them, report/map.cpp).
json stock_cell_json(const Scenario& sc, const MapGeometry& geo, int q) {
  const int nh = sc.num_resources();
  const Box b = geo.box(q);
  const double inset = 0.12 * std::min(b.w(), b.h());
  const double x0 = b.x0 + inset, w = b.w() - 2 * inset;
  const double base = b.y1 - inset;
  const double band_top = b.y0 + 11, band_bottom = band_top + kAmountLine * nh;
  double full = (b.h() - 2 * inset) * 0.5;
  const double room = base - band_bottom - 1;
  bool labels = geo.cell_px >= 40 && nh <= 3 &&
                room >= 0.25 * (b.h() - 2 * inset) &&
                report::text_width("mmm 00.0", 8) <= w;
  if (labels) full = std::min(full, room);
  json bars = json::array();
  for (int h = 0; h < nh; ++h)
    bars.push_back({pixel(x0 + w * h / nh), pixel(w / nh * 0.85)});
  json lines = nullptr;
  if (labels) {
    lines = json::array();
    for (int h = 0; h < nh; ++h)
      lines.push_back({pixel(x0), pixel(band_top + kAmountLine * h + 7.5)});
  }
  return {{"q", q},
          {"bars", std::move(bars)},
          {"base", pixel(base)},
          {"full", pixel(full)},
          {"labels", std::move(lines)}};
}

std::string option(const std::string& value, const std::string& text,
                   bool selected) {
  return "<option value=\"" + xml_escape(value) + "\"" +
         (selected ? " selected" : "") + ">" + xml_escape(text) + "</option>";
}

// The JSON text inside <script>: "</" escaped so no tag can end there.
std::string script_json(const json& j) {
  std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 16);
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += text[i];
    }
  }
  return out;
}

}  // namespace

std::string render_viewer_html(const Scenario& sc, const ViewerInput& input) {
  const Environment& env = sc.env;
  const int nq = env.num_states();
  const int nh = sc.num_resources();
  CATLAS_CHECK(!input.iterations.empty(), "render_viewer_html: no iteration");
  const MapGeometry geo = report::map_geometry(env);

  // Every plan step by step (a bad plan throws before anything is built).
  struct Frames {
    std::optional<PlanFrames> planned, executed;
  };
  std::vector<Frames> frames(input.iterations.size());
  for (size_t i = 0; i < input.iterations.size(); ++i) {
    const ViewerIteration& it = input.iterations[i];
    for (int which = 0; which < 2; ++which) {
      const std::optional<ViewerPlan>& vp = which ? it.executed : it.planned;
      if (!vp) continue;
      CATLAS_CHECK(vp->initial.rows() == nh && vp->initial.cols() == nq,
                   "render_viewer_html: stocks must be resources x states");
      (which ? frames[i].executed : frames[i].planned) =
          report::plan_frames(sc, vp->plan, vp->initial, vp->file);
    }
  }

  // The states that hold stock at some step of some plan, and the largest
  // amount (a full bar).
  std::vector<char> has_stock(nq, 0);
  double stock_max = 0;
  auto scan = [&](const Eigen::MatrixXd& s) {
    for (int q = 0; q < nq; ++q)
      for (int h = 0; h < nh; ++h)
        if (std::fabs(s(h, q)) > 0) {
          has_stock[q] = 1;
          if (std::isfinite(s(h, q))) stock_max = std::max(stock_max, s(h, q));
        }
  };
  for (size_t i = 0; i < frames.size(); ++i)
    for (int which = 0; which < 2; ++which) {
      const std::optional<PlanFrames>& pf =
          which ? frames[i].executed : frames[i].planned;
      if (!pf) continue;
      // The initial stocks too: a pile taken at step 0 has a state.
      scan(which ? input.iterations[i].executed->initial
                 : input.iterations[i].planned->initial);
      for (const Eigen::MatrixXd& s : pf->stocks) scan(s);
    }
  std::vector<int> stock_states;
  for (int q = 0; q < nq; ++q)
    if (has_stock[q]) stock_states.push_back(q);

  json states = json::array();
  for (int q = 0; q < nq; ++q) {
    const Point c = geo.center(q);
    const Box b = geo.box(q);
    states.push_back(
        {{"id", env.state(q).id},
         {"labels", env.state(q).labels},
         {"impassable", env.out_edges(q).empty() && env.in_edges(q).empty()},
         {"c", {pixel(c.x), pixel(c.y)}},
         {"b", {pixel(b.x0), pixel(b.y0), pixel(b.x1), pixel(b.y1)}}});
  }
  json classes = json::array(), resources = json::array(),
       colors = json::array();
  for (int g = 0; g < sc.num_classes(); ++g)
    classes.push_back(
        {{"name", sc.classes[g].name}, {"color", palette_color(g)}});
  for (int h = 0; h < nh; ++h)
    resources.push_back(
        {{"name", sc.resources[h].name}, {"color", report::resource_color(h)}});
  for (int i = 0; i < 10; ++i) colors.push_back(palette_color(i));
  json stock_cells = json::array();
  for (int q : stock_states) stock_cells.push_back(stock_cell_json(sc, geo, q));

  json iterations = json::array();
  bool both = false;
  for (size_t i = 0; i < input.iterations.size(); ++i) {
    const ViewerIteration& it = input.iterations[i];
    const Frames& f = frames[i];
    json layers = json::object();
    layers["planned"] =
        f.planned ? layer_json(sc, geo, *f.planned, "planned", stock_states)
                  : json(nullptr);
    layers["executed"] =
        f.executed ? layer_json(sc, geo, *f.executed, "executed", stock_states)
                   : json(nullptr);
    json partings = json::array();
    if (f.planned && f.executed) {
      both = true;
      const std::vector<std::vector<Point>> xy =
          report::robot_pixels(geo, *f.executed);
      for (const report::Parting& p :
           report::partings(sc, *f.planned, *f.executed)) {
        size_t e = 0;
        while (f.executed->robots[e].robot != p.robot) ++e;
        partings.push_back(
            {{"robot", sc.robots[p.robot].id},
             {"t", p.t},
             {"what", p.what},
             {"xy", {pixel(xy[e][p.t].x), pixel(xy[e][p.t].y)}}});
      }
    }
    json omega = nullptr, belief = nullptr;
    double omega_max = 0;
    if (it.omega) {
      CATLAS_CHECK(it.omega->size() == nq,
                   "render_viewer_html: omega must have one entry per state");
      omega = vector_json(*it.omega);
      for (int q = 0; q < nq; ++q)
        if (std::isfinite((*it.omega)(q)) &&
            !(env.out_edges(q).empty() && env.in_edges(q).empty()))
          omega_max = std::max(omega_max, (*it.omega)(q));
    }
    if (it.belief) {
      CATLAS_CHECK(it.belief->rows() == nh && it.belief->cols() == nq,
                   "render_viewer_html: belief must be resources x states");
      belief = json::object();
      for (int q = 0; q < nq; ++q)
        if (!it.belief->col(q).isZero(0))
          belief[std::to_string(q)] = vector_json(it.belief->col(q));
    }
    iterations.push_back({{"label", it.label},
                          {"figures", it.figures},
                          {"layers", std::move(layers)},
                          {"partings", std::move(partings)},
                          {"omega", std::move(omega)},
                          {"omega_max", omega_max},
                          {"belief", std::move(belief)}});
  }

  // The base map: the SVG map without layers and without tooltips.
  MapLayers base_layers;
  base_layers.title = input.title.empty() ? sc.name : input.title;
  std::string base = report::map_svg(sc, base_layers, true);
  base.erase(0, base.find("<svg"));
  base.insert(4, " id=\"base\"");
  const size_t open_end = base.find('>');
  const std::string svg_open = base.substr(0, open_end + 1);
  // The overlay: the same size and viewBox, on top.
  std::string overlay = svg_open;
  overlay.replace(0, std::string("<svg id=\"base\"").size(),
                  "<svg id=\"overlay\"");
  overlay += "</svg>";

  json page = {{"title", base_layers.title},
               {"horizon", sc.horizon},
               {"cell", pixel(geo.cell_px)},
               {"radius", pixel(report::robot_radius(geo))},
               {"states", std::move(states)},
               {"classes", std::move(classes)},
               {"resources", std::move(resources)},
               {"task_colors", std::move(colors)},
               {"stock_cells", std::move(stock_cells)},
               {"stock_max", stock_max},
               {"run", input.run},
               {"iterations", std::move(iterations)}};

  std::string controls;
  if (input.run) {
    controls += "<label>iteration <select id=\"iteration\">";
    for (size_t i = 0; i < input.iterations.size(); ++i)
      controls += option(std::to_string(i), input.iterations[i].label,
                         i + 1 == input.iterations.size());
    controls += "</select></label>\n";
  }
  if (both)
    controls += "<label>robots of <select id=\"layer\">" +
                option("executed", "the executed plan", true) +
                option("planned", "the planned plan", false) +
                "</select></label>\n"
                "<label><input type=\"checkbox\" id=\"show-other\" checked/> "
                "the other (dashed rings)</label>\n";
  controls +=
      "<label><input type=\"checkbox\" id=\"show-paths\"/> "
      "trajectories</label>\n";
  bool any_omega = false;
  for (const ViewerIteration& it : input.iterations)
    any_omega = any_omega || it.omega.has_value();
  if (any_omega)
    controls +=
        "<label><input type=\"checkbox\" id=\"show-omega\"/> "
        "uncertainty \u03a9</label>\n";
  controls +=
      "<button id=\"step-back\" title=\"one step back\">\u25c0</button>"
      "<button id=\"play\">\u25b6 play</button>"
      "<button id=\"step-forward\" title=\"one step on\">\u25b6|</button>\n"
      "<div id=\"timebox\"><input type=\"range\" id=\"time\" min=\"0\" max=\"" +
      std::to_string(sc.horizon) +
      "\" step=\"1\" value=\"0\"/><div id=\"marks\"></div></div>\n"
      "<span id=\"time-label\">t = 0 / " +
      std::to_string(sc.horizon) +
      "</span>\n<label>speed <select id=\"speed\">" +
      option("0.5", "0.5 steps/s", false) + option("1", "1 step/s", false) +
      option("2", "2 steps/s", false) + option("4", "4 steps/s", true) +
      option("8", "8 steps/s", false) + option("16", "16 steps/s", false) +
      "</select></label>\n";

  std::string legend = "<ul>";
  for (int g = 0; g < sc.num_classes(); ++g)
    legend +=
        "<li><span class=\"swatch\" style=\"background:" + palette_color(g) +
        ";border-radius:6px\"></span>class " + xml_escape(sc.classes[g].name) +
        "</li>";
  for (int h = 0; h < nh; ++h)
    legend += "<li><span class=\"swatch\" style=\"background:" +
              report::resource_color(h) + "\"></span>" +
              xml_escape(sc.resources[h].name) + "</li>";
  legend +=
      "<li class=\"muted\">bars: the stock at a state; the square on a "
      "robot: it carries something (coloured by what it carries most)</li>";
  if (stock_max > 0)
    legend +=
        "<li class=\"muted\">full bar = " + report::amount_text(stock_max) +
        "</li>";
  if (both)
    legend +=
        "<li><span style=\"color:#d62728;font-weight:bold\">\u2715</span> "
        "where a robot parts from the plan</li>";
  legend += "</ul>";

  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta "
         "charset=\"utf-8\"/>\n<title>catlas viewer: " +
         xml_escape(base_layers.title) + "</title>\n<style>\n" +
         std::string(report::kViewerCss) + "</style>\n</head>\n<body>\n" +
         "<header><h1>" + xml_escape(base_layers.title) +
         " <span id=\"iteration-label\" class=\"muted\"></span></h1></header>\n"
         "<div id=\"controls\">\n" +
         controls + "</div>\n<div id=\"main\">\n<div id=\"map-wrap\">\n" +
         base + overlay +
         "\n</div>\n<aside id=\"side\">\n"
         "<section><h2>Figures</h2><div id=\"figures\"></div></section>\n"
         "<section><h2>Claims running</h2><ul id=\"claims-now\"></ul>"
         "</section>\n"
         "<section><h2>Where execution parts from the plan</h2>"
         "<ul id=\"partings\"></ul></section>\n"
         "<section><h2>Legend</h2>" +
         legend +
         "</section>\n</aside>\n</div>\n<div id=\"tooltip\"></div>\n"
         "<script type=\"application/json\" id=\"catlas-data\">" +
         script_json(page) + "</script>\n<script>\n" +
         std::string(report::kViewerScript) + "</script>\n</body>\n</html>\n";
}

ViewerInput run_viewer_input(const Scenario& sc, const nlohmann::json& result,
                             const std::vector<IterationRecord>& iterations,
                             const std::string& title) {
  ViewerInput input;
  input.run = true;
  input.title = title.empty() ? sc.name : title;
  const json* records = nullptr;
  if (result.is_object() && result.contains("iterations") &&
      result["iterations"].is_array())
    records = &result["iterations"];
  for (size_t i = 0; i < iterations.size(); ++i) {
    const IterationRecord& r = iterations[i];
    ViewerIteration it;
    it.label = "iteration " + std::to_string(r.iteration);
    if (!r.plan.robots.empty())
      it.planned = ViewerPlan{r.plan, declared_stocks(sc, r.plan), r.plan.file};
    if (!r.executed.robots.empty())
      it.executed = ViewerPlan{r.executed, declared_stocks(sc, r.executed),
                               r.executed.file};
    if (r.stocks.rows() == sc.num_resources() &&
        r.stocks.cols() == sc.env.num_states())
      it.belief = r.stocks;
    if (r.omega.size() == sc.env.num_states()) it.omega = r.omega;
    if (records && i < records->size() && (*records)[i].is_object()) {
      for (const char* key :
           {"alpha", "status", "satisfaction_planned", "satisfaction_executed",
            "exploration", "estimation_error", "gap", "solve_seconds"})
        if ((*records)[i].contains(key)) it.figures[key] = (*records)[i][key];
    }
    input.iterations.push_back(std::move(it));
  }
  return input;
}

}  // namespace catlas
