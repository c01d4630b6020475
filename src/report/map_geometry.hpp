// The map's geometry in pixels, shared by the SVG map (map.cpp), its frames
// at a time step and the HTML viewer (viewer.cpp): where each state is drawn,
// the transform from world coordinates (y up) to pixels (y down), and the
// small SVG helpers. Private to the report stage.
//
// Users (besides map_geometry.cpp, which defines it): report (charts.cpp,
// frames.hpp, map.cpp, viewer.cpp); tests: report/svg_shapes.hpp,
// report/test_viewer.cpp.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "catlas/environment.hpp"
#include "catlas/render.hpp"
#include "catlas/scenario.hpp"

namespace catlas::detail::report {

/// Left and right padding of the map, the height of the title above it.
inline constexpr double kPad = 16;
inline constexpr double kTitleHeight = 34;

/// A state's drawing in world coordinates (y up): polygon and centre.
struct Cell {
  std::vector<Point> polygon;
  Point center;
};

/// World (y up) to pixels (y down).
struct Transform {
  double min_x = 0, max_y = 0, scale = 1, left = 0, top = 0;
  Point operator()(Point p) const {
    return {left + (p.x - min_x) * scale, top + (max_y - p.y) * scale};
  }
};

/// A pixel bounding box.
struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  bool contains(Point p) const {
    return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
  }
};

/// The map's layout: the cells in world coordinates, the transform to
/// pixels, the map area in pixels and the typical cell size in pixels.
struct MapGeometry {
  std::vector<Cell> cells;
  Transform tf;
  Box area;            ///< the map in pixels: every cell lies in it
  double cell_px = 1;  ///< the median cell size in pixels
  /// State q's centre in pixels (always inside `area`).
  Point center(int q) const { return tf(cells[q].center); }
  /// State q's bounding box in pixels (inside `area`; empty for a
  /// degenerate shape).
  Box box(int q) const;
};

/// States drawn from their polygon `shape`, else as a square cell around
/// `xy` (side: the shortest distance between two states joined by an edge),
/// else (when some state has neither) in breadth-first layers; scaled to fit
/// the maximal map size, with the map's top-left corner at (kPad,
/// kTitleHeight). A polygon's centre is its area centroid, or the centre of
/// its bounding box when it is degenerate (fewer than three distinct
/// vertices, no area, or a centroid outside the box).
MapGeometry map_geometry(const Environment& env);

/// A polygon as an SVG `points` attribute, in pixels.
std::string points_attribute(const std::vector<Point>& polygon,
                             const Transform& tf);

/// An upper estimate of the width in pixels of `text` in a sans-serif font
/// of `font_size` pixels (the wider of DejaVu Sans and Helvetica/Arial per
/// character; a character outside ASCII counts one em).
double text_width(std::string_view text, double font_size);

/// `<text>` at (x, y) with extra attributes (may be empty).
std::string svg_text(double x, double y, const std::string& content,
                     const std::string& attributes);
/// `<rect>` with extra attributes.
std::string svg_rect(double x, double y, double w, double h,
                     const std::string& attributes);

/// The colour of resource h (its bars, its amounts).
std::string resource_color(int h);

/// An amount as drawn ("%.3g").
std::string amount_text(double v);

/// render_map_svg; for the viewer's base map (`viewer_base`) without the
/// cells' tooltips (its script shows its own) and, where the cells are
/// smaller than 16 px, without the dots at the states' centres.
std::string map_svg(const Scenario& sc, const MapLayers& layers,
                    bool viewer_base);

}  // namespace catlas::detail::report
