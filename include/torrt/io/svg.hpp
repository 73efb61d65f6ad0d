#pragma once
// A small, dependency-free SVG writer: line plots (flight plots: top/side views, errors over time),
// optionally over a height raster with a colour bar or with filled areas, and horizontal bar
// charts on a log scale (benchmark times).
// Output is deterministic: every coordinate is printed with two decimals.
#include <optional>
#include <string>
#include <vector>

namespace torrt {

struct SvgSeries {
  std::string label;
  std::vector<double> x, y;  ///< same length; non-finite points break the line
  std::string color = "#1f77b4";
  double width_px = 1.5;
  bool dashed = false;
  /// Non-empty: the points form a closed polygon filled with this colour (at fill_opacity),
  /// drawn before every line; its outline is drawn only if width_px > 0.
  std::string fill;
  double fill_opacity = 1.0;
};

/// A grid of values drawn under the series, each cell coloured by its value on a light terrain
/// ramp (32 levels from the 1st to the 99th percentile of the finite values; cells beyond take
/// the end colours), with a colour bar at the right. Horizontal runs of cells of one level are drawn as one rectangle.
struct SvgRaster {
  double x0 = 0.0, y0 = 0.0;          ///< lower-left corner of cell (0, 0), data units
  double cell_x = 1.0, cell_y = 1.0;  ///< cell size, data units, > 0
  int nx = 0, ny = 0;
  std::vector<double> values;  ///< nx * ny values, index iy * nx + ix; non-finite: no data (not drawn)
  std::string label;           ///< colour bar title, e.g. "map height [m]"
};

struct SvgPlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width_px = 800;
  int height_px = 600;
  bool equal_aspect = false;        ///< same scale on both axes (maps: top and side views)
  std::optional<SvgRaster> raster;  ///< drawn under the series; its extent widens the axes
};

/// The whole SVG document. Throws InvalidArgument if a series has x and y of different lengths,
/// or if the raster's values do not number nx * ny or its cells are not positive.
std::string svgLinePlot(const std::vector<SvgSeries>& series, const SvgPlotOptions& options);

struct SvgBar {
  std::string label;
  double value = 0.0;  ///< > 0 to draw a bar; anything else is shown as `SvgBarChartOptions::missing_text`
  std::string color = "#1f77b4";
};

struct SvgBarChartOptions {
  std::string title;
  std::string unit;                          ///< printed after every decade on the axis
  std::string missing_text = "no solution";  ///< in place of a bar without a positive value
};

/// One bar per row on a log10 axis spanning whole decades around the values; each bar is labelled
/// with its value ("%.3g").
std::string svgLogBarChart(const std::vector<SvgBar>& bars, const SvgBarChartOptions& options);

}  // namespace torrt
