// The environment map as SVG: cells, edges, labels, stocks, Ω and robot
// trajectories, or the robots, stocks and claims at one time step.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "catlas/error.hpp"
#include "catlas/render.hpp"
#include "catlas/tolerance.hpp"
#include "report/frames.hpp"
#include "report/map_geometry.hpp"

namespace catlas {
namespace {

namespace report = detail::report;

using report::amount_text;
using report::Box;
using report::kPad;
using report::kTitleHeight;
using report::MapGeometry;
using report::points_attribute;
using report::resource_color;
using report::text_width;
using report::Transform;
constexpr auto& text = report::svg_text;
constexpr auto& rect = report::svg_rect;

constexpr double kLegendWidth = 200;
constexpr double kLegendRow = 18;
constexpr char kImpassable[] = "#b5835a";
constexpr char kExchangeColor[] = "#222222";  // outline of exchange states
constexpr char kOmegaColor[] = "#4b2a8a";
constexpr double kOmegaOpacity = 0.7;
constexpr double kIdFont = 8;       // state ids
constexpr double kAmountFont = 8;   // amounts in the cells
constexpr double kAmountLine = 10;  // their line height

// Light tint of a label's colour: the colour itself when the label is a
// colour name (the LOMAP maps use red, yellow, green, white), else a
// palette colour.
std::string label_color(const std::string& label, int index) {
  static const std::map<std::string, std::string> kNamed = {
      {"white", "#ffffff"},   {"red", "#f4a3a3"},   {"yellow", "#f7e68a"},
      {"green", "#a8dba8"},   {"blue", "#a9c8ef"},  {"orange", "#f9c98f"},
      {"purple", "#cdb4e6"},  {"brown", "#d2b48c"}, {"gray", "#d0d0d0"},
      {"grey", "#d0d0d0"},    {"black", "#808080"}, {"cyan", "#aee8ef"},
      {"magenta", "#efb0e8"}, {"pink", "#f8c8dc"}};
  auto it = kNamed.find(label);
  if (it != kNamed.end()) return it->second;
  static const char* const kTints[] = {
      "#c6dbef", "#fdd0a2", "#c7e9c0", "#fcbba1", "#dadaeb",
      "#d9c3b0", "#f6c8e6", "#e0e0e0", "#e5e5a8", "#bfe8ee"};
  return kTints[index % 10];
}

// The states a robot visits, in order (consecutive repeats merged), as
// indices (the plan's states are known: report::check_plan_states).
std::vector<int> robot_route(const Environment& env, const RobotPlan& rp) {
  std::vector<int> route;
  for (const PlanStep& step : rp.timeline) {
    if (step.on_edge()) continue;
    const int q = env.find_state(step.state);
    if (q >= 0 && (route.empty() || route.back() != q)) route.push_back(q);
  }
  if (rp.timeline.empty()) {
    const int q = env.find_state(rp.start);
    if (q >= 0) route.push_back(q);
  }
  return route;
}

struct Legend {
  std::string svg;
  double x = 0, y = 0;
  std::vector<std::string> lines;  // every text, for the legend's width
  void heading(const std::string& s) {
    lines.push_back(s);
    y += 6;
    svg += text(x, y + 12, s, "font-weight=\"bold\"");
    y += kLegendRow;
  }
  void swatch(const std::string& fill, const std::string& s) {
    lines.push_back(s);
    svg += rect(x, y + 2, 14, 12, "fill=\"" + fill + "\" stroke=\"#555\"");
    svg += text(x + 20, y + 12, s, "");
    y += kLegendRow;
  }
  void stroke(const std::string& color, const std::string& s) {
    lines.push_back(s);
    svg += "<line x1=\"" + svg_number(x) + "\" y1=\"" + svg_number(y + 8) +
           "\" x2=\"" + svg_number(x + 14) + "\" y2=\"" + svg_number(y + 8) +
           "\" stroke=\"" + color + "\" stroke-width=\"3\"/>\n";
    svg += text(x + 20, y + 12, s, "");
    y += kLegendRow;
  }
};

}  // namespace

namespace detail::report {

std::string map_svg(const Scenario& sc, const MapLayers& layers,
                    bool viewer_base) {
  const bool tooltips = !viewer_base;
  const Environment& env = sc.env;
  const int nq = env.num_states();
  const int nh = sc.num_resources();
  if (layers.stocks)
    CATLAS_CHECK(layers.stocks->rows() == nh && layers.stocks->cols() == nq,
                 "render_map_svg: stocks must be resources x states");
  if (layers.omega)
    CATLAS_CHECK(layers.omega->size() == nq,
                 "render_map_svg: omega must have one entry per state");

  // The plan first: a bad plan throws before anything is drawn.
  if (layers.plan) check_plan_states(env, *layers.plan, layers.plan_file);
  std::optional<PlanFrames> frames;
  int now = 0;
  if (layers.time) {
    now = *layers.time;
    if (!layers.plan)
      throw InputError("render.time", SourceLocation{},
                       "a picture at a time step needs a plan");
    if (now < 0 || now > sc.horizon)
      throw InputError("render.time", SourceLocation{},
                       "time " + std::to_string(now) +
                           " is outside the plan's horizon [0, " +
                           std::to_string(sc.horizon) + "]");
    frames = plan_frames(
        sc, *layers.plan,
        layers.stocks ? *layers.stocks : Eigen::MatrixXd::Zero(nh, nq),
        layers.plan_file);
  }
  // The stocks drawn: the layer's, or the replay's at the time step (its
  // bars scaled to the largest amount at any step, so frames compare).
  const Eigen::MatrixXd* stocks = layers.stocks ? &*layers.stocks : nullptr;
  double stock_max = 0;
  if (frames) {
    stocks = &frames->stocks[now];
    for (const Eigen::MatrixXd& s : frames->stocks)
      for (int h = 0; h < nh; ++h)
        for (int q = 0; q < nq; ++q)
          if (std::isfinite(s(h, q))) stock_max = std::max(stock_max, s(h, q));
  } else if (stocks) {
    for (int h = 0; h < nh; ++h)
      for (int q = 0; q < nq; ++q)
        if (std::isfinite((*stocks)(h, q)))
          stock_max = std::max(stock_max, (*stocks)(h, q));
  }

  const MapGeometry geo = map_geometry(env);
  const Transform& tf = geo.tf;
  const double map_w = geo.area.w(), map_h = geo.area.h();
  const double cell_px = geo.cell_px;

  std::string body;
  // Cells: label colour (or impassable), then Ω shading.
  const std::vector<std::string> labels = env.labels();
  auto label_index = [&](const std::string& l) {
    return static_cast<int>(std::find(labels.begin(), labels.end(), l) -
                            labels.begin());
  };
  // States without edges can never be observed: their Ω stays at the prior
  // and would outshine every other cell, so they are not shaded (the value
  // is in their tooltip).
  auto no_edges = [&](int q) {
    return env.out_edges(q).empty() && env.in_edges(q).empty();
  };
  double omega_max = 0;
  if (layers.omega)
    for (int q = 0; q < nq; ++q)
      if (!no_edges(q) && std::isfinite((*layers.omega)(q)))
        omega_max = std::max(omega_max, (*layers.omega)(q));
  bool any_impassable = false;
  for (int q = 0; q < nq; ++q) {
    const State& s = env.state(q);
    const bool impassable = no_edges(q);
    any_impassable = any_impassable || impassable;
    const std::string fill =
        impassable         ? kImpassable
        : s.labels.empty() ? "#ffffff"
                           : label_color(s.labels[0], label_index(s.labels[0]));
    std::string tip = s.id;
    for (const auto& l : s.labels) tip += " " + l;
    if (impassable) tip += " (no edges)";
    const bool exchange = sc.exchange_restricted() && sc.exchanges_at(q);
    if (exchange) tip += " (exchange state)";
    if (layers.omega) tip += ", omega " + amount_text((*layers.omega)(q));
    for (int h = 0; h < nh && stocks; ++h)
      if ((*stocks)(h, q) != 0)
        tip += ", " + sc.resources[h].name + " " + amount_text((*stocks)(h, q));
    const std::string points = points_attribute(geo.cells[q].polygon, tf);
    body += "<polygon class=\"state\" data-state=\"" + xml_escape(s.id) +
            "\" points=\"" + points + "\" fill=\"" + fill +
            "\" stroke=\"#999\" stroke-width=\"0.8\"" +
            (tooltips ? "><title>" + xml_escape(tip) + "</title></polygon>\n"
                      : "/>\n");
    if (omega_max > 0 && !impassable && std::isfinite((*layers.omega)(q)) &&
        (*layers.omega)(q) > 0)
      body += "<polygon class=\"omega\" points=\"" + points + "\" fill=\"" +
              kOmegaColor + "\" fill-opacity=\"" +
              svg_number(kOmegaOpacity * (*layers.omega)(q) / omega_max) +
              "\" pointer-events=\"none\"/>\n";
    // Exchange states: outlined, only where the rule is in force.
    if (exchange)
      body += "<polygon class=\"exchange\" points=\"" + points +
              "\" fill=\"none\" "
              "stroke=\"" +
              kExchangeColor +
              "\" stroke-width=\"2.5\" "
              "pointer-events=\"none\"/>\n";
  }

  // The regions of the claims running at the time step, with their credit.
  std::vector<const ClaimFrames*> running;
  if (frames)
    for (const ClaimFrames& c : frames->claims)
      if (c.valid && c.t <= now && now <= c.t + c.duration)
        running.push_back(&c);
  for (const ClaimFrames* c : running) {
    const std::string color = palette_color(c->task);
    for (int q : c->region)
      body += "<polygon class=\"claim\" data-task=\"" +
              std::to_string(c->task) + "\" points=\"" +
              points_attribute(geo.cells[q].polygon, tf) + "\" fill=\"" +
              color + "\" fill-opacity=\"0.18\" stroke=\"" + color +
              "\" stroke-width=\"2.5\" stroke-dasharray=\"5 3\" "
              "pointer-events=\"none\"/>\n";
  }

  // Edges: one line per pair of states (an arrow when one-way), the weight
  // when above 1 and there is room.
  body +=
      "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"10\" "
      "refY=\"5\" markerWidth=\"6\" markerHeight=\"6\" orient=\"auto\">"
      "<path d=\"M0 0 L10 5 L0 10 z\" fill=\"#7a8a99\"/></marker></defs>\n";
  std::set<std::pair<int, int>> drawn;
  for (const Edge& e : env.edges()) {
    if (e.from == e.to) continue;
    const std::pair<int, int> key{std::min(e.from, e.to),
                                  std::max(e.from, e.to)};
    if (!drawn.insert(key).second) continue;
    const bool two_way = env.find_edge(e.to, e.from) >= 0;
    const Point a = geo.center(e.from), b = geo.center(e.to);
    body += "<line class=\"edge\" x1=\"" + svg_number(a.x) + "\" y1=\"" +
            svg_number(a.y) + "\" x2=\"" + svg_number(b.x) + "\" y2=\"" +
            svg_number(b.y) + "\" stroke=\"#7a8a99\" stroke-width=\"1\"" +
            (two_way ? "" : " marker-end=\"url(#arrow)\"") + "/>\n";
    if (e.weight > 1 && cell_px >= 30)
      body +=
          text((a.x + b.x) / 2, (a.y + b.y) / 2 - 2, std::to_string(e.weight),
               "font-size=\"8\" fill=\"#56677a\" text-anchor=\"middle\"");
  }

  // State dots and ids (an id only where it fits its cell).
  for (int q = 0; q < nq; ++q) {
    const Point c = geo.center(q);
    if ((!env.out_edges(q).empty() || !env.in_edges(q).empty()) &&
        (!viewer_base || cell_px >= 16))
      body += "<circle cx=\"" + svg_number(c.x) + "\" cy=\"" + svg_number(c.y) +
              "\" r=\"2\" fill=\"#1f5fbf\"/>\n";
    const Box b = geo.box(q);
    if (cell_px >= 26 && b.h() >= 12 &&
        text_width(env.state(q).id, kIdFont) <= b.w() - 3)
      body += text(b.x0 + 2, b.y0 + 9, env.state(q).id,
                   "font-size=\"8\" fill=\"#555\"");
  }

  // Stocks: one bar per resource at the bottom of the cell and, when they
  // fit, the amounts one per line between the id and the bars. Every cell
  // keeps room for as many lines as the fullest cell needs, so that a full
  // bar has the same height in cells of one size.
  int lines = 0;
  for (int q = 0; q < nq && stocks; ++q) {
    int n = 0;
    for (int h = 0; h < nh; ++h)
      n += std::isfinite((*stocks)(h, q)) && std::fabs((*stocks)(h, q)) >= 5e-4;
    lines = std::max(lines, n);
  }
  for (int q = 0; q < nq && stock_max > 0; ++q) {
    const Box b = geo.box(q);
    const double inset = 0.12 * std::min(b.w(), b.h());
    const double x0 = b.x0 + inset, w = b.w() - 2 * inset;
    const double base = b.y1 - inset;
    // The amounts' band: below the id (top 11 px), `lines` lines.
    const double band_top = b.y0 + 11;
    const double band_bottom = band_top + kAmountLine * lines;
    double full = (b.h() - 2 * inset) * 0.5;
    bool amounts = cell_px >= 40 && nh <= 3 && lines > 0;
    if (amounts) {
      const double room = base - band_bottom - 1;
      amounts = room >= 0.25 * (b.h() - 2 * inset);
      if (amounts) full = std::min(full, room);
    }
    int line = 0;
    std::string labels_svg;
    for (int h = 0; h < nh; ++h) {
      const double v = (*stocks)(h, q);
      if (!std::isfinite(v) || std::fabs(v) < 5e-4) continue;
      const double bar = std::max(v, 0.0) / stock_max * full;
      if (bar > 0)
        body += rect(x0 + w * h / nh, base - bar, w / nh * 0.85, bar,
                     "class=\"stock\" fill=\"" + resource_color(h) +
                         "\" stroke=\"#333\" stroke-width=\"0.4\"");
      const std::string label = sc.resources[h].name + " " + amount_text(v);
      if (!amounts || text_width(label, kAmountFont) > b.w() - 2 * inset) {
        amounts = false;  // all of a cell's amounts, or none
        continue;
      }
      labels_svg += text(x0, band_top + kAmountLine * line++ + 7.5, label,
                         "class=\"amount\" font-size=\"8\" fill=\"#222\"");
    }
    if (amounts) body += labels_svg;
  }

  Legend legend;
  legend.x = kPad + map_w + 24;
  legend.y = kTitleHeight;
  if (frames) {
    // The robots where they are at the time step, with what they carry.
    const std::vector<std::vector<Point>> at = robot_pixels(geo, *frames);
    const double r = robot_radius(geo);
    for (size_t f = 0; f < frames->robots.size(); ++f) {
      const RobotFrames& rf = frames->robots[f];
      const Robot& robot = sc.robots[rf.robot];
      const FramePosition& p = rf.at[now];
      if (!p.known()) continue;
      const Point c = at[f][now];
      const bool loaded = rf.load[now].sum() > kZeroTol;
      std::string where = p.state >= 0 ? "at " + env.state(p.state).id
                                       : "on " + env.state(p.from).id + "->" +
                                             env.state(p.to).id;
      body +=
          "<circle class=\"robot\" data-robot=\"" + xml_escape(robot.id) +
          "\" cx=\"" + svg_number(c.x) + "\" cy=\"" + svg_number(c.y) +
          "\" r=\"" + svg_number(r) + "\" fill=\"" + palette_color(robot.cls) +
          "\" stroke=\"" + (loaded ? "#111" : "white") + "\" stroke-width=\"" +
          (loaded ? "1.6" : "1") + "\"><title>" +
          xml_escape(robot.id + " (" + sc.classes[robot.cls].name + ") " +
                     where + ", carries " + amounts_text(sc, rf.load[now])) +
          "</title></circle>\n";
    }
    legend.heading("Robots at t = " + std::to_string(now));
    for (int g = 0; g < sc.num_classes(); ++g)
      legend.swatch(palette_color(g), "class " + sc.classes[g].name);
    legend.stroke("#111", "outlined: carrying");
    if (!running.empty()) {
      legend.heading("Claims running");
      for (const ClaimFrames* c : running)
        legend.swatch(palette_color(c->task),
                      "task " + std::to_string(c->task) + " " + c->label +
                          " (t=" + std::to_string(c->t) +
                          "): " + amount_text(c->counted));
    }
  } else if (layers.plan) {
    // Robot trajectories, offset a little per robot so shared edges show.
    const auto& robots = layers.plan->robots;
    const double n = static_cast<double>(robots.size());
    const double step = std::min(3.0, 0.4 * cell_px / std::max(n, 1.0));
    std::string paths, marks;
    for (size_t j = 0; j < robots.size(); ++j) {
      const RobotPlan& rp = robots[j];
      const std::vector<int> route = robot_route(env, rp);
      const int g = sc.find_class(rp.cls);
      const std::string color = g >= 0 ? palette_color(g) : "#333333";
      const double off = (static_cast<double>(j) - (n - 1) / 2) * step;
      std::string d, tip = rp.id + ":";
      Point first, last;
      for (size_t i = 0; i < route.size(); ++i) {
        const Point p = geo.center(route[i]);
        last = {p.x + off, p.y + off};
        if (i == 0) first = last;
        d += (i == 0 ? "M" : " L") + svg_number(last.x) + " " +
             svg_number(last.y);
        tip += (i == 0 ? " " : " -> ") + env.state(route[i]).id;
      }
      paths += "<path class=\"robot\" data-robot=\"" + xml_escape(rp.id) +
               "\" data-class=\"" + xml_escape(rp.cls) + "\" d=\"" + d +
               "\" fill=\"none\" stroke=\"" + color +
               "\" stroke-width=\"2.2\" stroke-opacity=\"0.85\" "
               "stroke-linejoin=\"round\" stroke-linecap=\"round\"><title>" +
               xml_escape(tip) + "</title></path>\n";
      if (route.empty()) continue;
      marks += "<circle class=\"robot-start\" cx=\"" + svg_number(first.x) +
               "\" cy=\"" + svg_number(first.y) + "\" r=\"4\" fill=\"" + color +
               "\" stroke=\"white\" stroke-width=\"1\"/>\n";
      marks += rect(last.x - 3.5, last.y - 3.5, 7, 7,
                    "class=\"robot-end\" fill=\"" + color +
                        "\" stroke=\"#222\" stroke-width=\"1\"");
    }
    body += paths + marks;
    legend.heading("Robots (start \u25cf, end \u25a0)");
    for (int g = 0; g < sc.num_classes(); ++g) {
      int count = 0;
      for (const auto& rp : robots) count += rp.cls == sc.classes[g].name;
      legend.stroke(palette_color(g), "class " + sc.classes[g].name + " (" +
                                          std::to_string(count) + ")");
    }
  }

  // Legend.
  if (!labels.empty() || any_impassable) {
    legend.heading("Labels");
    for (size_t i = 0; i < labels.size(); ++i)
      legend.swatch(label_color(labels[i], static_cast<int>(i)), labels[i]);
    if (any_impassable) legend.swatch(kImpassable, "no edges (impassable)");
  }
  if (sc.exchange_restricted()) legend.stroke(kExchangeColor, "exchange state");
  if (stock_max > 0) {
    legend.heading(frames ? layers.stocks_caption +
                                " at t = " + std::to_string(now)
                          : layers.stocks_caption);
    for (int h = 0; h < nh; ++h)
      legend.swatch(resource_color(h), sc.resources[h].name);
    legend.svg +=
        text(legend.x, legend.y + 12, "full bar = " + amount_text(stock_max),
             "font-size=\"10\" fill=\"#444\"");
    legend.y += kLegendRow;
  }
  if (omega_max > 0) {
    legend.heading("Uncertainty \u03a9");
    legend.svg +=
        "<defs><linearGradient id=\"omega-scale\"><stop offset=\"0\" "
        "stop-color=\"" +
        std::string(kOmegaColor) +
        "\" stop-opacity=\"0\"/><stop offset=\"1\" stop-color=\"" +
        kOmegaColor + "\" stop-opacity=\"" + svg_number(kOmegaOpacity) +
        "\"/></linearGradient></defs>\n";
    legend.svg += rect(legend.x, legend.y + 2, 120, 12,
                       "fill=\"url(#omega-scale)\" stroke=\"#555\"");
    legend.y += kLegendRow;
    legend.svg += text(legend.x, legend.y + 10, "0", "font-size=\"10\"");
    legend.svg += text(legend.x + 120, legend.y + 10, amount_text(omega_max),
                       "font-size=\"10\" text-anchor=\"end\"");
    legend.y += kLegendRow;
  }

  double legend_w = kLegendWidth;
  for (const std::string& line : legend.lines)
    legend_w = std::max(legend_w, text_width(line, 12) + 24);
  const double width = kPad + map_w + 24 + legend_w;
  const double height = std::max(kTitleHeight + map_h, legend.y) + kPad;
  std::string title = layers.title.empty() ? sc.name : layers.title;
  if (frames && layers.title.empty()) title += " at t = " + std::to_string(now);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         svg_number(width) + "\" height=\"" + svg_number(height) +
         "\" viewBox=\"0 0 " + svg_number(width) + " " + svg_number(height) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n"
         "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" +
         text(kPad, 22, title, "font-size=\"15\" font-weight=\"bold\"") +
         "<g class=\"map\">\n" + body + "</g>\n<g class=\"legend\">\n" +
         legend.svg + "</g>\n</svg>\n";
}

}  // namespace detail::report

std::string render_map_svg(const Scenario& sc, const MapLayers& layers) {
  return report::map_svg(sc, layers, false);
}

}  // namespace catlas
