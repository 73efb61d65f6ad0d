#pragma once
// A small, dependency-free SVG line-plot writer (flight plots: top/side views, errors over time).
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

}  // namespace torrt
