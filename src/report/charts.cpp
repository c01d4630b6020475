// Line charts as SVG, and the small SVG helpers the map uses too.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "catlas/error.hpp"
#include "catlas/render.hpp"
#include "catlas/tolerance.hpp"
#include "report/map_geometry.hpp"

namespace catlas {

namespace {
namespace report = detail::report;
}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string svg_number(double x) {
  if (!std::isfinite(x)) return "0";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string palette_color(int i) {
  static const char* const kPalette[] = {
      "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
      "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kPalette[((i % 10) + 10) % 10];
}

namespace {

// Panel geometry in pixels.
constexpr double kPanelWidth = 440;
constexpr double kTitleHeight = 34;
constexpr double kPlotHeight = 240;
constexpr double kLeftMargin = 64;
constexpr double kRightMargin = 18;
constexpr double kAxisHeight = 46;  // tick labels and the x label
constexpr double kLegendRow = 18;
constexpr int kMaxMarkers = 200;

// A linear axis with round tick values.
struct Axis {
  double lo = 0, hi = 1, step = 0.2;
  int decimals = 1;
  std::vector<double> ticks() const {
    std::vector<double> out;
    const int n = static_cast<int>(std::lround((hi - lo) / step));
    for (int i = 0; i <= n; ++i) out.push_back(lo + i * step);
    return out;
  }
  std::string label(double v) const {
    char buf[40];
    if (std::fabs(v) >= 1e6 || decimals > 6)
      std::snprintf(buf, sizeof buf, "%g", v);
    else
      std::snprintf(buf, sizeof buf, "%.*f", decimals, v + 0.0);
    std::string s = buf;
    return s.find_first_not_of("-0.") == std::string::npos ? "0" : s;
  }
};

// 1, 2 or 5 times a power of ten, about range/5.
double nice_step(double range) {
  const double raw = range / 5;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * magnitude;
}

// The axis covering [lo, hi] (finite, possibly equal); whole steps when
// `integers` (every value is an integer).
Axis make_axis(double lo, double hi, bool integers) {
  if (lo == hi) {
    const double pad =
        integers ? 1 : (lo == 0 ? 1 : std::max(std::fabs(lo) * 0.1, kZeroTol));
    if (lo == 0 && !integers) {
      hi = 1;
    } else {
      lo -= pad;
      hi += pad;
    }
  }
  Axis a;
  a.step = nice_step(hi - lo);
  if (integers) a.step = std::max(a.step, 1.0);
  a.lo = std::floor(lo / a.step + kZeroTol) * a.step;
  a.hi = std::ceil(hi / a.step - kZeroTol) * a.step;
  a.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(a.step))));
  return a;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  bool integers = true;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    integers = integers && v == std::round(v);
  }
  // Whole steps only when asked for and every value is an integer.
  Axis axis(bool whole_steps) const {
    return lo <= hi ? make_axis(lo, hi, whole_steps && integers)
                    : make_axis(0, 1, false);
  }
};

// A legend entry: a 24 px line, 5 px, the name (12 px font), then a gap of
// 16 px before the next entry on the row.
constexpr double kLegendGap = 16;
double legend_entry_width(const std::string& name) {
  return 29 + report::text_width(name, 12) + kLegendGap;
}

// Legend rows needed for the panel's series within the plot width.
int legend_rows(const ChartPanel& panel) {
  const double width = kPanelWidth - kLeftMargin - kRightMargin;
  int rows = panel.series.empty() ? 0 : 1;
  double x = 0;
  for (const auto& s : panel.series) {
    const double w = legend_entry_width(s.name);
    if (x > 0 && x + w - kLegendGap > width) {
      ++rows;
      x = 0;
    }
    x += w;
  }
  return rows;
}

std::string line(double x1, double y1, double x2, double y2,
                 const std::string& attributes) {
  return "<line x1=\"" + svg_number(x1) + "\" y1=\"" + svg_number(y1) +
         "\" x2=\"" + svg_number(x2) + "\" y2=\"" + svg_number(y2) + "\" " +
         attributes + "/>\n";
}

std::string text(double x, double y, const std::string& content,
                 const std::string& attributes) {
  return "<text x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) + "\" " +
         attributes + ">" + xml_escape(content) + "</text>\n";
}

std::string stroke_style(const ChartSeries& s, const std::string& color) {
  return "fill=\"none\" stroke=\"" + xml_escape(color) + "\" stroke-width=\"" +
         svg_number(s.width) + "\" stroke-linejoin=\"round\"" +
         (s.dashed ? " stroke-dasharray=\"7 4\"" : "");
}

std::string render_panel(const ChartPanel& panel) {
  Range xr, yr;
  for (const auto& s : panel.series) {
    CATLAS_CHECK(s.x.size() == s.y.size(),
                 "chart series " + s.name + ": x and y differ in length");
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xr.add(s.x[i]);
      yr.add(s.y[i]);
    }
  }
  yr.add(panel.y_min);
  yr.add(panel.y_max);
  const Axis ax = xr.axis(true), ay = yr.axis(false);
  const double left = kLeftMargin, right = kPanelWidth - kRightMargin;
  const double top = kTitleHeight, bottom = kTitleHeight + kPlotHeight;
  auto px = [&](double x) {
    return left + (x - ax.lo) / (ax.hi - ax.lo) * (right - left);
  };
  auto py = [&](double y) {
    return bottom - (y - ay.lo) / (ay.hi - ay.lo) * (bottom - top);
  };

  std::string out;
  out += text(kPanelWidth / 2, 22, panel.title,
              "text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\"");
  // Grid, ticks and tick labels.
  for (double t : ax.ticks()) {
    out += line(px(t), top, px(t), bottom, "stroke=\"#e6e6e6\"");
    out += line(px(t), bottom, px(t), bottom + 5, "stroke=\"#333\"");
    out += text(px(t), bottom + 18, ax.label(t), "text-anchor=\"middle\"");
  }
  for (double t : ay.ticks()) {
    out += line(left, py(t), right, py(t), "stroke=\"#e6e6e6\"");
    out += line(left - 5, py(t), left, py(t), "stroke=\"#333\"");
    out += text(left - 8, py(t) + 4, ay.label(t), "text-anchor=\"end\"");
  }
  out += "<rect x=\"" + svg_number(left) + "\" y=\"" + svg_number(top) +
         "\" width=\"" + svg_number(right - left) + "\" height=\"" +
         svg_number(bottom - top) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  out += text((left + right) / 2, bottom + 38, panel.x_label,
              "text-anchor=\"middle\"");
  const double ylx = 16, yly = (top + bottom) / 2;
  out += text(ylx, yly, panel.y_label,
              "text-anchor=\"middle\" transform=\"rotate(-90 " +
                  svg_number(ylx) + " " + svg_number(yly) + ")\"");

  // Series: one path (broken at non-finite points) and the markers.
  for (size_t k = 0; k < panel.series.size(); ++k) {
    const ChartSeries& s = panel.series[k];
    const std::string color =
        s.color.empty() ? palette_color(static_cast<int>(k)) : s.color;
    std::string d, dots;
    bool pen_down = false;
    int points = 0;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen_down = false;
        continue;
      }
      d += (d.empty() ? "" : " ") + std::string(pen_down ? "L" : "M") +
           svg_number(px(s.x[i])) + " " + svg_number(py(s.y[i]));
      pen_down = true;
      ++points;
      dots += "<circle cx=\"" + svg_number(px(s.x[i])) + "\" cy=\"" +
              svg_number(py(s.y[i])) + "\" r=\"3\" fill=\"" +
              xml_escape(color) + "\"/>\n";
    }
    out += "<g class=\"series\" data-name=\"" + xml_escape(s.name) + "\">\n";
    if (!d.empty())
      out += "<path class=\"series-line\" d=\"" + d + "\" " +
             stroke_style(s, color) + "/>\n";
    if (s.markers && points <= kMaxMarkers) out += dots;
    out += "</g>\n";
  }

  // Legend below the axes.
  double lx = left, ly = bottom + kAxisHeight + 12;
  for (size_t k = 0; k < panel.series.size(); ++k) {
    const ChartSeries& s = panel.series[k];
    const std::string color =
        s.color.empty() ? palette_color(static_cast<int>(k)) : s.color;
    const double w = legend_entry_width(s.name);
    if (lx > left && lx + w - kLegendGap > right) {
      lx = left;
      ly += kLegendRow;
    }
    out += "<g class=\"legend-entry\">\n" +
           line(lx, ly - 4, lx + 24, ly - 4, stroke_style(s, color)) +
           text(lx + 29, ly, s.name, "") + "</g>\n";
    lx += w;
  }
  return out;
}

}  // namespace

std::string render_charts_svg(const std::vector<ChartPanel>& panels) {
  int rows = 0;
  for (const auto& p : panels) rows = std::max(rows, legend_rows(p));
  const double width =
      kPanelWidth * static_cast<double>(std::max<size_t>(panels.size(), 1));
  const double height =
      kTitleHeight + kPlotHeight + kAxisHeight + rows * kLegendRow + 10;
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
      svg_number(width) + "\" height=\"" + svg_number(height) +
      "\" viewBox=\"0 0 " + svg_number(width) + " " + svg_number(height) +
      "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (size_t i = 0; i < panels.size(); ++i) {
    out += "<g class=\"panel\" transform=\"translate(" +
           svg_number(kPanelWidth * static_cast<double>(i)) + " 0)\">\n";
    out += render_panel(panels[i]);
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

}  // namespace catlas
