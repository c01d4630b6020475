// The map's geometry in pixels (report/map_geometry.hpp).
#include "report/map_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "catlas/render.hpp"
#include "catlas/tolerance.hpp"

namespace catlas::detail::report {
namespace {

constexpr double kMaxMapWidth = 760;
constexpr double kMaxMapHeight = 560;
constexpr double kMaxCellPixels = 70;

std::vector<Point> square(Point c, double side) {
  const double h = side / 2;
  return {{c.x - h, c.y - h},
          {c.x + h, c.y - h},
          {c.x + h, c.y + h},
          {c.x - h, c.y + h}};
}

struct Extent {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  void add(Point p) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  double size() const { return std::max(x1 - x0, y1 - y0); }
};

Extent extent(const std::vector<Point>& p) {
  Extent e;
  for (const Point& v : p) e.add(v);
  return e;
}

// A polygon's area and centroid. `centroid_ok` is false for fewer than
// three vertices, an area that is rounding noise against the bounding box (a
// line, a point, a bow tie whose halves cancel) and a centroid that the
// shoelace formula puts outside the bounding box (a self-intersecting
// polygon whose lobes nearly cancel).
struct Shape {
  double area = 0;
  Point centroid;
  bool centroid_ok = false;
};

Shape shape_of(const std::vector<Point>& p) {
  Shape out;
  if (p.size() < 3) return out;
  const Extent box = extent(p);
  const double box_area = (box.x1 - box.x0) * (box.y1 - box.y0);
  double a = 0, cx = 0, cy = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Point& u = p[i];
    const Point& v = p[(i + 1) % p.size()];
    const double cross = u.x * v.y - v.x * u.y;
    a += cross;
    cx += (u.x + v.x) * cross;
    cy += (u.y + v.y) * cross;
  }
  out.area = std::fabs(a) / 2;
  if (!(box_area > 0) || std::fabs(a) < 1e-6 * box_area) {
    out.area = 0;
    return out;
  }
  out.centroid = {cx / (3 * a), cy / (3 * a)};
  out.centroid_ok = std::isfinite(out.centroid.x) &&
                    std::isfinite(out.centroid.y) && out.centroid.x >= box.x0 &&
                    out.centroid.x <= box.x1 && out.centroid.y >= box.y0 &&
                    out.centroid.y <= box.y1;
  return out;
}

Point vertex_mean(const std::vector<Point>& p) {
  double mx = 0, my = 0;
  for (const Point& v : p) {
    mx += v.x;
    my += v.y;
  }
  const double n = static_cast<double>(p.size());
  return {mx / n, my / n};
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

double median(std::vector<double> v, double otherwise) {
  if (v.empty()) return otherwise;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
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
  std::vector<Shape> shapes(env.num_states());
  std::vector<double> sizes;
  for (int q = 0; q < env.num_states(); ++q) {
    const State& s = env.state(q);
    if (s.shape.empty()) {
      cells[q] = {square(*s.xy, side), *s.xy};
      sizes.push_back(side);
      continue;
    }
    shapes[q] = shape_of(s.shape);
    cells[q].polygon = s.shape;
    cells[q].center =
        shapes[q].centroid_ok ? shapes[q].centroid : vertex_mean(s.shape);
    if (shapes[q].area > 0) sizes.push_back(extent(s.shape).size());
  }
  // A degenerate shape (a point, a line, a sliver: an area below 1e-4 of
  // the median cell's square) is drawn as a square of half the median cell
  // around its vertices' mean, so that the state shows and what is drawn in
  // it stays inside the map.
  const double typical = median(sizes, 1.0);
  for (int q = 0; q < env.num_states(); ++q) {
    const State& s = env.state(q);
    if (s.shape.empty() || shapes[q].area >= 1e-4 * typical * typical) continue;
    cells[q].center = vertex_mean(s.shape);
    cells[q].polygon = square(cells[q].center, 0.5 * typical);
  }
  return cells;
}

}  // namespace

Box MapGeometry::box(int q) const {
  Box b{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const Point& p : cells[q].polygon) {
    const Point s = tf(p);
    b.x0 = std::min(b.x0, s.x);
    b.y0 = std::min(b.y0, s.y);
    b.x1 = std::max(b.x1, s.x);
    b.y1 = std::max(b.y1, s.y);
  }
  return b;
}

MapGeometry map_geometry(const Environment& env) {
  MapGeometry g;
  g.cells = layout_cells(env);
  Extent world;
  std::vector<double> sizes;
  for (const Cell& c : g.cells) {
    const Extent e = extent(c.polygon);
    world.add({e.x0, e.y0});
    world.add({e.x1, e.y1});
    sizes.push_back(e.size());
  }
  if (g.cells.empty()) world = Extent{0, 0, 1, 1};
  const double cell_size = std::max(median(sizes, 1.0), kZeroTol);
  const double world_w = std::max(world.x1 - world.x0, kZeroTol);
  const double world_h = std::max(world.y1 - world.y0, kZeroTol);
  g.tf.scale = std::min({kMaxMapWidth / world_w, kMaxMapHeight / world_h,
                         kMaxCellPixels / cell_size});
  g.tf.min_x = world.x0;
  g.tf.max_y = world.y1;
  g.tf.left = kPad;
  g.tf.top = kTitleHeight;
  g.area = {kPad, kTitleHeight, kPad + world_w * g.tf.scale,
            kTitleHeight + world_h * g.tf.scale};
  g.cell_px = cell_size * g.tf.scale;
  return g;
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

double text_width(std::string_view text, double font_size) {
  // Advance widths in thousandths of an em of the printable ASCII
  // characters (32 ' ' to 126 '~'), the wider of DejaVu Sans (the usual
  // sans-serif on Linux) and Helvetica/Arial.
  static const short kWidths[95] = {
      318, 397, 460,  838, 636, 950, 780, 275, 390, 390,  // ' ' .. ')'
      500, 838, 318,  361, 318, 337, 636, 636, 636, 636,  // '*' .. '3'
      636, 636, 636,  636, 636, 636, 337, 337, 838, 838,  // '4' .. '='
      838, 556, 1015, 684, 686, 722, 770, 667, 611, 778,  // '>' .. 'G'
      752, 295, 500,  667, 557, 863, 748, 787, 667, 787,  // 'H' .. 'Q'
      722, 667, 611,  732, 684, 989, 685, 667, 685, 390,  // 'R' .. '['
      337, 390, 838,  556, 500, 613, 635, 550, 635, 615,  // '\' .. 'e'
      352, 635, 634,  278, 278, 579, 278, 974, 634, 612,  // 'f' .. 'o'
      635, 635, 411,  521, 392, 634, 592, 818, 592, 592,  // 'p' .. 'y'
      525, 636, 337,  636, 838};                          // 'z' .. '~'
  double em = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 32 && c < 127) {
      em += kWidths[c - 32] / 1000.0;
    } else if ((c & 0xC0) != 0x80) {  // the first byte of a code point
      em += 1.0;
    }
  }
  return em * font_size;
}

std::string svg_text(double x, double y, const std::string& content,
                     const std::string& attributes) {
  return "<text x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) + "\"" +
         (attributes.empty() ? "" : " " + attributes) + ">" +
         xml_escape(content) + "</text>\n";
}

std::string svg_rect(double x, double y, double w, double h,
                     const std::string& attributes) {
  return "<rect x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) +
         "\" width=\"" + svg_number(w) + "\" height=\"" + svg_number(h) +
         "\" " + attributes + "/>\n";
}

std::string resource_color(int h) { return palette_color(9 - h); }

std::string amount_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v + 0.0);
  return buf;
}

}  // namespace catlas::detail::report
