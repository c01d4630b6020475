// The shapes of an SVG document as boxes, for geometry checks of the
// pictures: every <polygon>, <rect>, <circle>, <line> and <text> with its
// attributes and its bounding box in pixels (a text's from an upper estimate
// of its width, report::text_width, and its font size). Transforms are not
// applied: the map and the legend draw in absolute pixels.
#pragma once

#include <cstdlib>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "report/map_geometry.hpp"

namespace catlas_test {

struct SvgShape {
  std::string tag;
  std::map<std::string, std::string> attributes;
  std::string text;  // a <text>'s content (entities left as they are)
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool has(const std::string& a) const { return attributes.count(a) > 0; }
  std::string get(const std::string& a) const {
    auto it = attributes.find(a);
    return it == attributes.end() ? "" : it->second;
  }
  double number(const std::string& a, double otherwise = 0) const {
    return has(a) ? std::atof(get(a).c_str()) : otherwise;
  }
  bool overlaps(const SvgShape& o, double margin = 0) const {
    return x0 < o.x1 - margin && o.x0 < x1 - margin && y0 < o.y1 - margin &&
           o.y0 < y1 - margin;
  }
};

inline std::vector<SvgShape> svg_shapes(const std::string& svg) {
  std::vector<SvgShape> out;
  static const std::regex kTag(
      R"(<(polygon|rect|circle|line|text)\b([^>]*?)/?>)");
  static const std::regex kAttribute(R"re(([-\w:]+)="([^"]*)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), kTag);
       it != std::sregex_iterator(); ++it) {
    SvgShape s;
    s.tag = (*it)[1];
    const std::string attrs = (*it)[2];
    for (auto a = std::sregex_iterator(attrs.begin(), attrs.end(), kAttribute);
         a != std::sregex_iterator(); ++a)
      s.attributes[(*a)[1]] = (*a)[2];
    if (s.tag == "polygon") {
      std::string points = s.get("points");
      for (char& c : points)
        if (c == ',') c = ' ';
      std::istringstream in(points);
      double x, y;
      s.x0 = s.y0 = 1e300;
      s.x1 = s.y1 = -1e300;
      while (in >> x >> y) {
        s.x0 = std::min(s.x0, x);
        s.x1 = std::max(s.x1, x);
        s.y0 = std::min(s.y0, y);
        s.y1 = std::max(s.y1, y);
      }
    } else if (s.tag == "rect") {
      if (!s.has("x")) continue;  // the background (width="100%")
      s.x0 = s.number("x");
      s.y0 = s.number("y");
      s.x1 = s.x0 + s.number("width");
      s.y1 = s.y0 + s.number("height");
    } else if (s.tag == "circle") {
      const double r = s.number("r");
      s.x0 = s.number("cx") - r;
      s.x1 = s.number("cx") + r;
      s.y0 = s.number("cy") - r;
      s.y1 = s.number("cy") + r;
    } else if (s.tag == "line") {
      s.x0 = std::min(s.number("x1"), s.number("x2"));
      s.x1 = std::max(s.number("x1"), s.number("x2"));
      s.y0 = std::min(s.number("y1"), s.number("y2"));
      s.y1 = std::max(s.number("y1"), s.number("y2"));
    } else {  // text: up to </text>
      const size_t begin = it->position(0) + it->length(0);
      s.text = svg.substr(begin, svg.find("</text>", begin) - begin);
      const double size = s.number("font-size", 12);
      const double w = catlas::detail::report::text_width(s.text, size);
      const std::string anchor = s.get("text-anchor");
      const double x = s.number("x");
      s.x0 = anchor == "middle" ? x - w / 2 : anchor == "end" ? x - w : x;
      s.x1 = s.x0 + w;
      // Ascent and descent of a sans-serif font.
      s.y0 = s.number("y") - 0.93 * size;
      s.y1 = s.number("y") + 0.24 * size;
    }
    out.push_back(std::move(s));
  }
  return out;
}

/// The part of `svg` between `open` (e.g. `<g class="map">`) and the next
/// `</g>` closing it at the same depth.
inline std::string svg_group(const std::string& svg, const std::string& open) {
  const size_t begin = svg.find(open);
  if (begin == std::string::npos) return "";
  size_t at = begin + open.size();
  int depth = 1;
  while (depth > 0 && at < svg.size()) {
    const size_t next_open = svg.find("<g", at),
                 next_close = svg.find("</g>", at);
    if (next_close == std::string::npos) return svg.substr(begin);
    if (next_open < next_close) {
      ++depth;
      at = next_open + 2;
    } else {
      --depth;
      at = next_close + 4;
    }
  }
  return svg.substr(begin, at - begin);
}

}  // namespace catlas_test
