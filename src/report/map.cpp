// The environment map as SVG: cells, edges, labels, stocks, Ω and robot
// trajectories.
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

namespace catlas {
namespace {

constexpr double kMaxMapWidth = 760;
constexpr double kMaxMapHeight = 560;
constexpr double kMaxCellPixels = 70;
constexpr double kPad = 16;
constexpr double kTitleHeight = 34;
constexpr double kLegendWidth = 200;
constexpr double kLegendRow = 18;
constexpr char kImpassable[] = "#b5835a";
constexpr char kExchangeColor[] = "#222222";  // outline of exchange states
constexpr char kOmegaColor[] = "#4b2a8a";
constexpr double kOmegaOpacity = 0.7;

// A state's drawing: polygon and centre in world coordinates (y up).
struct Cell {
  std::vector<Point> polygon;
  Point center;
};

std::vector<Point> square(Point c, double side) {
  const double h = side / 2;
  return {{c.x - h, c.y - h},
          {c.x + h, c.y - h},
          {c.x + h, c.y + h},
          {c.x - h, c.y + h}};
}

// Area centroid of a polygon; the vertex mean when it is degenerate.
Point centroid(const std::vector<Point>& p) {
  double a = 0, cx = 0, cy = 0, mx = 0, my = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Point& u = p[i];
    const Point& v = p[(i + 1) % p.size()];
    const double cross = u.x * v.y - v.x * u.y;
    a += cross;
    cx += (u.x + v.x) * cross;
    cy += (u.y + v.y) * cross;
    mx += u.x;
    my += u.y;
  }
  const double n = static_cast<double>(p.size());
  if (std::fabs(a) < kTieTol) return {mx / n, my / n};
  return {cx / (3 * a), cy / (3 * a)};
}

// Breadth-first layers (edges taken both ways) from the first state of each
// component: x = layer, y = position within the layer; components side by
// side.
std::vector<Point> layered_layout(const Environment& env) {
  const int n = env.num_states();
  std::vector<std::vector<int>> adjacent(n);
  for (const Edge& e : env.edges()) {
    if (e.from == e.to) continue;
    adjacent[e.from].push_back(e.to);
    adjacent[e.to].push_back(e.from);
  }
  std::vector<Point> out(n);
  std::vector<bool> seen(n, false);
  double column = 0;
  for (int s = 0; s < n; ++s) {
    if (seen[s]) continue;
    std::vector<std::vector<int>> layers{{s}};
    seen[s] = true;
    while (true) {
      std::vector<int> next;
      for (int q : layers.back())
        for (int r : adjacent[q])
          if (!seen[r]) {
            seen[r] = true;
            next.push_back(r);
          }
      if (next.empty()) break;
      layers.push_back(std::move(next));
    }
    for (size_t l = 0; l < layers.size(); ++l)
      for (size_t i = 0; i < layers[l].size(); ++i)
        out[layers[l][i]] = {
            column + static_cast<double>(l),
            static_cast<double>(i) - (layers[l].size() - 1) / 2.0};
    column += static_cast<double>(layers.size()) + 1;
  }
  return out;
}

// The side of the square drawn around an `xy`: the shortest distance
// between the positions of two states joined by an edge (1 if none).
double xy_spacing(const Environment& env) {
  double best = INFINITY;
  for (const Edge& e : env.edges()) {
    const State& u = env.state(e.from);
    const State& v = env.state(e.to);
    if (e.from == e.to || !u.xy || !v.xy) continue;
    const double d = std::hypot(u.xy->x - v.xy->x, u.xy->y - v.xy->y);
    if (d > kZeroTol) best = std::min(best, d);
  }
  return std::isfinite(best) ? best : 1.0;
}

std::vector<Cell> layout_cells(const Environment& env) {
  bool placed = true;
  for (const State& s : env.states())
    placed = placed && (!s.shape.empty() || s.xy);
  std::vector<Cell> cells(env.num_states());
  if (!placed) {
    const std::vector<Point> at = layered_layout(env);
    for (int q = 0; q < env.num_states(); ++q)
      cells[q] = {square(at[q], 0.6), at[q]};
    return cells;
  }
  const double side = xy_spacing(env);
  for (int q = 0; q < env.num_states(); ++q) {
    const State& s = env.state(q);
    if (!s.shape.empty())
      cells[q] = {s.shape, centroid(s.shape)};
    else
      cells[q] = {square(*s.xy, side), *s.xy};
  }
  return cells;
}

// World (y up) to pixels (y down).
struct Transform {
  double min_x = 0, max_y = 0, scale = 1, left = 0, top = 0;
  Point operator()(Point p) const {
    return {left + (p.x - min_x) * scale, top + (max_y - p.y) * scale};
  }
};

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

std::string resource_color(int h) { return palette_color(9 - h); }

std::string amount_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v + 0.0);
  return buf;
}

std::string points_attribute(const std::vector<Point>& polygon,
                             const Transform& tf) {
  std::string out;
  for (const Point& p : polygon) {
    const Point s = tf(p);
    out += (out.empty() ? "" : " ") + svg_number(s.x) + "," + svg_number(s.y);
  }
  return out;
}

// Pixel bounding box of a cell.
struct Box {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};
Box pixel_box(const Cell& c, const Transform& tf) {
  Box b;
  for (const Point& p : c.polygon) {
    const Point s = tf(p);
    b.x0 = std::min(b.x0, s.x);
    b.y0 = std::min(b.y0, s.y);
    b.x1 = std::max(b.x1, s.x);
    b.y1 = std::max(b.y1, s.y);
  }
  return b;
}

std::string text(double x, double y, const std::string& content,
                 const std::string& attributes) {
  return "<text x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) + "\"" +
         (attributes.empty() ? "" : " " + attributes) + ">" +
         xml_escape(content) + "</text>\n";
}

std::string rect(double x, double y, double w, double h,
                 const std::string& attributes) {
  return "<rect x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) +
         "\" width=\"" + svg_number(w) + "\" height=\"" + svg_number(h) +
         "\" " + attributes + "/>\n";
}

// The states a robot visits, in order (consecutive repeats merged), as
// indices; unknown names are added to `problems`.
std::vector<int> robot_route(const Environment& env, const RobotPlan& rp,
                             const std::string& path, const std::string& file,
                             std::vector<Diagnostic>& problems) {
  auto resolve = [&](const std::string& id, const std::string& where) {
    const int q = env.find_state(id);
    if (q < 0)
      problems.push_back({"render.plan",
                          SourceLocation{file, 0, 0, path + where},
                          "unknown state \"" + id + "\" in robot " + rp.id,
                          {}});
    return q;
  };
  std::vector<int> route;
  for (size_t k = 0; k < rp.timeline.size(); ++k) {
    const PlanStep& step = rp.timeline[k];
    const std::string where = "/timeline/" + std::to_string(k);
    if (step.on_edge()) {
      resolve(step.from, where);
      resolve(step.to, where);
      continue;
    }
    const int q = resolve(step.state, where);
    if (q >= 0 && (route.empty() || route.back() != q)) route.push_back(q);
  }
  if (rp.timeline.empty()) {
    const int q = resolve(rp.start, "/start");
    if (q >= 0) route.push_back(q);
  }
  return route;
}

struct Legend {
  std::string svg;
  double x = 0, y = 0;
  void heading(const std::string& s) {
    y += 6;
    svg += text(x, y + 12, s, "font-weight=\"bold\"");
    y += kLegendRow;
  }
  void swatch(const std::string& fill, const std::string& s) {
    svg += rect(x, y + 2, 14, 12, "fill=\"" + fill + "\" stroke=\"#555\"");
    svg += text(x + 20, y + 12, s, "");
    y += kLegendRow;
  }
  void stroke(const std::string& color, const std::string& s) {
    svg += "<line x1=\"" + svg_number(x) + "\" y1=\"" + svg_number(y + 8) +
           "\" x2=\"" + svg_number(x + 14) + "\" y2=\"" + svg_number(y + 8) +
           "\" stroke=\"" + color + "\" stroke-width=\"3\"/>\n";
    svg += text(x + 20, y + 12, s, "");
    y += kLegendRow;
  }
};

}  // namespace

std::string render_map_svg(const Scenario& sc, const MapLayers& layers) {
  const Environment& env = sc.env;
  const int nq = env.num_states();
  const int nh = sc.num_resources();
  if (layers.stocks)
    CATLAS_CHECK(layers.stocks->rows() == nh && layers.stocks->cols() == nq,
                 "render_map_svg: stocks must be resources x states");
  if (layers.omega)
    CATLAS_CHECK(layers.omega->size() == nq,
                 "render_map_svg: omega must have one entry per state");

  // Trajectories first: a bad plan throws before anything is drawn.
  std::vector<std::vector<int>> routes;
  if (layers.plan) {
    std::vector<Diagnostic> problems;
    for (size_t j = 0; j < layers.plan->robots.size(); ++j)
      routes.push_back(robot_route(env, layers.plan->robots[j],
                                   "/robots/" + std::to_string(j),
                                   layers.plan_file, problems));
    if (!problems.empty()) throw InputError(std::move(problems));
  }

  // Geometry and scale.
  const std::vector<Cell> cells = layout_cells(env);
  Transform tf;
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY,
         max_y = -INFINITY;
  std::vector<double> sizes;
  for (const Cell& c : cells) {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const Point& p : c.polygon) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
    min_x = std::min(min_x, x0);
    max_x = std::max(max_x, x1);
    min_y = std::min(min_y, y0);
    max_y = std::max(max_y, y1);
    sizes.push_back(std::max(x1 - x0, y1 - y0));
  }
  if (cells.empty()) min_x = min_y = 0, max_x = max_y = 1;
  double cell_size = 1;
  if (!sizes.empty()) {
    std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2,
                     sizes.end());
    cell_size = std::max(sizes[sizes.size() / 2], kZeroTol);
  }
  const double world_w = std::max(max_x - min_x, kZeroTol);
  const double world_h = std::max(max_y - min_y, kZeroTol);
  tf.scale = std::min({kMaxMapWidth / world_w, kMaxMapHeight / world_h,
                       kMaxCellPixels / cell_size});
  tf.min_x = min_x;
  tf.max_y = max_y;
  tf.left = kPad;
  tf.top = kTitleHeight;
  const double map_w = world_w * tf.scale, map_h = world_h * tf.scale;
  const double cell_px = cell_size * tf.scale;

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
    for (int h = 0; h < nh && layers.stocks; ++h)
      if ((*layers.stocks)(h, q) != 0)
        tip += ", " + sc.resources[h].name + " " +
               amount_text((*layers.stocks)(h, q));
    const std::string points = points_attribute(cells[q].polygon, tf);
    body += "<polygon class=\"state\" data-state=\"" + xml_escape(s.id) +
            "\" points=\"" + points + "\" fill=\"" + fill +
            "\" stroke=\"#999\" stroke-width=\"0.8\"><title>" +
            xml_escape(tip) + "</title></polygon>\n";
    if (omega_max > 0 && !impassable && std::isfinite((*layers.omega)(q)) &&
        (*layers.omega)(q) > 0)
      body += "<polygon class=\"omega\" points=\"" + points + "\" fill=\"" +
              kOmegaColor + "\" fill-opacity=\"" +
              svg_number(kOmegaOpacity * (*layers.omega)(q) / omega_max) +
              "\" pointer-events=\"none\"/>\n";
    // Exchange states (issue 13): outlined, only where the rule is in force.
    if (exchange)
      body += "<polygon class=\"exchange\" points=\"" + points +
              "\" fill=\"none\" "
              "stroke=\"" +
              kExchangeColor +
              "\" stroke-width=\"2.5\" "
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
    const Point a = tf(cells[e.from].center), b = tf(cells[e.to].center);
    body += "<line class=\"edge\" x1=\"" + svg_number(a.x) + "\" y1=\"" +
            svg_number(a.y) + "\" x2=\"" + svg_number(b.x) + "\" y2=\"" +
            svg_number(b.y) + "\" stroke=\"#7a8a99\" stroke-width=\"1\"" +
            (two_way ? "" : " marker-end=\"url(#arrow)\"") + "/>\n";
    if (e.weight > 1 && cell_px >= 30)
      body +=
          text((a.x + b.x) / 2, (a.y + b.y) / 2 - 2, std::to_string(e.weight),
               "font-size=\"8\" fill=\"#56677a\" text-anchor=\"middle\"");
  }

  // State dots and ids.
  for (int q = 0; q < nq; ++q) {
    const Point c = tf(cells[q].center);
    if (!env.out_edges(q).empty() || !env.in_edges(q).empty())
      body += "<circle cx=\"" + svg_number(c.x) + "\" cy=\"" + svg_number(c.y) +
              "\" r=\"2\" fill=\"#1f5fbf\"/>\n";
    if (cell_px >= 26) {
      const Box b = pixel_box(cells[q], tf);
      body += text(b.x0 + 2, b.y0 + 9, env.state(q).id,
                   "font-size=\"8\" fill=\"#555\"");
    }
  }

  // Stocks: one bar per resource in the lower half of the cell, the
  // amounts as text when there is room.
  double stock_max = 0;
  if (layers.stocks)
    for (int h = 0; h < nh; ++h)
      for (int q = 0; q < nq; ++q)
        if (std::isfinite((*layers.stocks)(h, q)))
          stock_max = std::max(stock_max, (*layers.stocks)(h, q));
  for (int q = 0; q < nq && stock_max > 0; ++q) {
    const Box b = pixel_box(cells[q], tf);
    const double inset = 0.14 * std::min(b.w(), b.h());
    const double x0 = b.x0 + inset, w = b.w() - 2 * inset;
    const double base = b.y1 - inset, full = (b.h() - 2 * inset) * 0.5;
    int line = 0;
    for (int h = 0; h < nh; ++h) {
      const double v = (*layers.stocks)(h, q);
      if (!std::isfinite(v) || std::fabs(v) < 5e-4) continue;
      const double bar = std::max(v, 0.0) / stock_max * full;
      if (bar > 0)
        body += rect(x0 + w * h / nh, base - bar, w / nh * 0.85, bar,
                     "class=\"stock\" fill=\"" + resource_color(h) +
                         "\" stroke=\"#333\" stroke-width=\"0.4\"");
      if (cell_px >= 40 && nh <= 3)
        body += text(x0, b.y0 + inset + 12 + 9 * line++,
                     sc.resources[h].name + " " + amount_text(v),
                     "font-size=\"8\" fill=\"#222\"");
    }
  }

  // Robot trajectories, offset a little per robot so shared edges show.
  Legend legend;
  legend.x = kPad + map_w + 24;
  legend.y = kTitleHeight;
  if (layers.plan) {
    const auto& robots = layers.plan->robots;
    const double n = static_cast<double>(robots.size());
    const double step = std::min(3.0, 0.4 * cell_px / std::max(n, 1.0));
    std::string paths, marks;
    for (size_t j = 0; j < robots.size(); ++j) {
      const RobotPlan& rp = robots[j];
      const int g = sc.find_class(rp.cls);
      const std::string color = g >= 0 ? palette_color(g) : "#333333";
      const double off = (static_cast<double>(j) - (n - 1) / 2) * step;
      std::string d, tip = rp.id + ":";
      Point first, last;
      for (size_t i = 0; i < routes[j].size(); ++i) {
        const Point p = tf(cells[routes[j][i]].center);
        last = {p.x + off, p.y + off};
        if (i == 0) first = last;
        d += (i == 0 ? "M" : " L") + svg_number(last.x) + " " +
             svg_number(last.y);
        tip += (i == 0 ? " " : " -> ") + env.state(routes[j][i]).id;
      }
      paths += "<path class=\"robot\" data-robot=\"" + xml_escape(rp.id) +
               "\" data-class=\"" + xml_escape(rp.cls) + "\" d=\"" + d +
               "\" fill=\"none\" stroke=\"" + color +
               "\" stroke-width=\"2.2\" stroke-opacity=\"0.85\" "
               "stroke-linejoin=\"round\" stroke-linecap=\"round\"><title>" +
               xml_escape(tip) + "</title></path>\n";
      if (routes[j].empty()) continue;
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
    legend.heading(layers.stocks_caption);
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

  const double width = kPad + map_w + 24 + kLegendWidth;
  const double height = std::max(kTitleHeight + map_h, legend.y) + kPad;
  const std::string title = layers.title.empty() ? sc.name : layers.title;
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

}  // namespace catlas
