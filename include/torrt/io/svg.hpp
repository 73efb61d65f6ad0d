#pragma once
// A small, dependency-free SVG writer: line plots (flight plots: top/side views, errors over time)
// and horizontal bar charts on a log scale (benchmark times).
// Output is deterministic: every coordinate is printed with two decimals.
#include <string>
#include <vector>

namespace torrt {

struct SvgSeries {
  std::string label;
  std::vector<double> x, y;    ///< same length; non-finite points break the line
  std::string color = "#1f77b4";
  double width_px = 1.5;
  bool dashed = false;
};

struct SvgPlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width_px = 800;
  int height_px = 600;
  bool equal_aspect = false;  ///< same scale on both axes (maps: top and side views)
};

/// The whole SVG document. Throws InvalidArgument if a series has x and y of different lengths.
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
