#include "torrt/io/svg.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace torrt {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks over `span`.
double niceStep(double span, int target) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / p;
  return (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0) * p;
}

std::string tickLabel(double v, double step) {
  char buf[64];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, std::abs(v) < step * 1e-9 ? 0.0 : v);
  return buf;
}

/// The raster ramp: light to dark, green-grey to brown, so that the red, blue and grey lines drawn
/// over it stay readable.
constexpr int kRasterLevels = 32;
std::string rasterColor(int level) {
  static const double stops[][3] = {{236, 240, 228}, {196, 214, 182}, {160, 182, 150}, {168, 148, 112}, {112, 88, 64}};
  const double u = static_cast<double>(level) / (kRasterLevels - 1) * 4.0;
  const int i = std::min(static_cast<int>(u), 3);
  const double f = u - i;
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x",
                static_cast<int>(std::lround(stops[i][0] + (stops[i + 1][0] - stops[i][0]) * f)),
                static_cast<int>(std::lround(stops[i][1] + (stops[i + 1][1] - stops[i][1]) * f)),
                static_cast<int>(std::lround(stops[i][2] + (stops[i + 1][2] - stops[i][2]) * f)));
  return buf;
}

void validateRaster(const SvgRaster& r) {
  if (r.nx < 0 || r.ny < 0 || r.values.size() != static_cast<std::size_t>(r.nx) * static_cast<std::size_t>(r.ny))
    throw InvalidArgument("svgLinePlot: raster has " + std::to_string(r.values.size()) + " values for " +
                          std::to_string(r.nx) + " x " + std::to_string(r.ny) + " cells");
  if (!(r.cell_x > 0.0) || !(r.cell_y > 0.0) || !std::isfinite(r.x0) || !std::isfinite(r.y0) ||
      !std::isfinite(r.cell_x) || !std::isfinite(r.cell_y))
    throw InvalidArgument("svgLinePlot: raster cells must be positive and finite, got " + num(r.cell_x) + " x " +
                          num(r.cell_y) + " at " + num(r.x0) + ", " + num(r.y0));
}

}  // namespace

std::string svgLinePlot(const std::vector<SvgSeries>& series, const SvgPlotOptions& o) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size())
      throw InvalidArgument("svgLinePlot: series '" + s.label + "' has " + std::to_string(s.x.size()) + " x and " +
                            std::to_string(s.y.size()) + " y values");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  double r_lo = std::numeric_limits<double>::infinity(), r_hi = -r_lo;
  if (o.raster) {
    const SvgRaster& r = *o.raster;
    validateRaster(r);
    // The colours span the 1st to the 99th percentile of the cells, so that a few outliers do
    // not flatten the ramp; cells beyond take the end colours.
    std::vector<double> finite;
    for (double v : r.values)
      if (std::isfinite(v)) finite.push_back(v);
    if (!finite.empty()) {
      std::sort(finite.begin(), finite.end());
      r_lo = finite[finite.size() / 100];
      r_hi = finite[finite.size() - 1 - finite.size() / 100];
      if (r_hi - r_lo < 1e-6 * std::max(1.0, std::abs(r_lo))) r_lo -= 0.5, r_hi += 0.5;  // one value: a 1-unit bar
    }
    if (r.nx > 0 && r.ny > 0) {
      x0 = std::min(x0, r.x0), x1 = std::max(x1, r.x0 + r.nx * r.cell_x);
      y0 = std::min(y0, r.y0), y1 = std::max(y1, r.y0 + r.ny * r.cell_y);
    }
  }
  const bool color_bar = r_hi >= r_lo;
  if (!(x1 >= x0)) x0 = 0.0, x1 = 1.0;
  if (!(y1 >= y0)) y0 = 0.0, y1 = 1.0;
  if (x1 - x0 < 1e-9) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-9) y0 -= 0.5, y1 += 0.5;
  // 5 % margin.
  const double mx = 0.05 * (x1 - x0), my = 0.05 * (y1 - y0);
  x0 -= mx, x1 += mx, y0 -= my, y1 += my;

  // The left margin fits the longest y tick label (about 7 px a character), e.g. UTM northings.
  const double y_step = niceStep(y1 - y0, 6);
  const std::size_t y_chars = std::max(tickLabel(y0, y_step).size(), tickLabel(y1, y_step).size());
  const double left = std::max(70.0, 7.0 * static_cast<double>(y_chars) + 34.0), right = color_bar ? 100 : 20;
  const double top = 40, bottom = 55;
  const double pw = o.width_px - left - right, ph = o.height_px - top - bottom;
  double sx = pw / (x1 - x0), sy = ph / (y1 - y0);
  if (o.equal_aspect) {
    const double s = std::min(sx, sy);
    // Grow the smaller span so the data stay centred.
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * pw / s, x1 = cx + 0.5 * pw / s;
    y0 = cy - 0.5 * ph / s, y1 = cy + 0.5 * ph / s;
    sx = sy = s;
  }
  const auto X = [&](double x) { return left + (x - x0) * sx; };
  const auto Y = [&](double y) { return top + ph - (y - y0) * sy; };

  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(o.width_px) + "\" height=\"" +
         std::to_string(o.height_px) + "\" viewBox=\"0 0 " + std::to_string(o.width_px) + " " +
         std::to_string(o.height_px) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out += "<text x=\"" + num(o.width_px / 2.0) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" +
         escape(o.title) + "</text>\n";
  // The raster, under the grid: one rectangle per run of equal levels in a row.
  if (color_bar) {
    const SvgRaster& r = *o.raster;
    const double span = std::max(r_hi - r_lo, 1e-12);
    const auto level = [&](double v) {
      return static_cast<int>(std::clamp(std::floor((v - r_lo) / span * kRasterLevels), 0.0, kRasterLevels - 1.0));
    };
    out += "<g shape-rendering=\"crispEdges\">\n";
    for (int iy = 0; iy < r.ny; ++iy)
      for (int ix = 0; ix < r.nx;) {
        const double v = r.values[static_cast<std::size_t>(iy) * r.nx + ix];
        if (!std::isfinite(v)) {
          ++ix;
          continue;
        }
        const int lv = level(v);
        int end = ix + 1;
        while (end < r.nx) {
          const double w = r.values[static_cast<std::size_t>(iy) * r.nx + end];
          if (!std::isfinite(w) || level(w) != lv) break;
          ++end;
        }
        const double xa = X(r.x0 + ix * r.cell_x), xb = X(r.x0 + end * r.cell_x);
        const double ya = Y(r.y0 + (iy + 1) * r.cell_y), yb = Y(r.y0 + iy * r.cell_y);
        out += "<rect x=\"" + num(xa) + "\" y=\"" + num(ya) + "\" width=\"" + num(xb - xa) + "\" height=\"" +
               num(yb - ya) + "\" fill=\"" + rasterColor(lv) + "\"/>\n";
        ix = end;
      }
    out += "</g>\n";
    // Colour bar: the levels bottom (low) to top (high), with ticks in the raster's unit.
    const double bx = left + pw + 14, bw = 14, bh = ph;
    out += "<g shape-rendering=\"crispEdges\">\n";
    for (int lv = 0; lv < kRasterLevels; ++lv) {
      const double ya = top + bh * (1.0 - (lv + 1.0) / kRasterLevels),
                   yb = top + bh * (1.0 - lv / double(kRasterLevels));
      out += "<rect x=\"" + num(bx) + "\" y=\"" + num(ya) + "\" width=\"" + num(bw) + "\" height=\"" + num(yb - ya) +
             "\" fill=\"" + rasterColor(lv) + "\"/>\n";
    }
    out += "</g>\n<rect x=\"" + num(bx) + "\" y=\"" + num(top) + "\" width=\"" + num(bw) + "\" height=\"" + num(bh) +
           "\" fill=\"none\" stroke=\"black\"/>\n";
    const double ts = niceStep(span, 5);
    for (double v = std::ceil(r_lo / ts) * ts; v <= r_hi + 1e-9 * ts; v += ts) {
      const double y = top + bh * (1.0 - (v - r_lo) / span);
      out += "<line x1=\"" + num(bx + bw) + "\" y1=\"" + num(y) + "\" x2=\"" + num(bx + bw + 4) + "\" y2=\"" + num(y) +
             "\" stroke=\"black\"/>\n<text x=\"" + num(bx + bw + 6) + "\" y=\"" + num(y + 4) + "\">" +
             tickLabel(v, ts) + "</text>\n";
    }
    const double lx = bx + bw + 44, ly = top + bh / 2;
    out += "<text x=\"" + num(lx) + "\" y=\"" + num(ly) + "\" text-anchor=\"middle\" transform=\"rotate(-90 " +
           num(lx) + " " + num(ly) + ")\">" + escape(r.label) + "</text>\n";
  }
  // Grid and ticks.
  const double xs = niceStep(x1 - x0, 8), ys = niceStep(y1 - y0, 6);
  out += "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  std::string labels;
  for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-9 * xs; v += xs) {
    out += "<line x1=\"" + num(X(v)) + "\" y1=\"" + num(top) + "\" x2=\"" + num(X(v)) + "\" y2=\"" + num(top + ph) +
           "\"/>\n";
    labels += "<text x=\"" + num(X(v)) + "\" y=\"" + num(top + ph + 16) + "\" text-anchor=\"middle\">" +
              tickLabel(v, xs) + "</text>\n";
  }
  for (double v = std::ceil(y0 / ys) * ys; v <= y1 + 1e-9 * ys; v += ys) {
    out += "<line x1=\"" + num(left) + "\" y1=\"" + num(Y(v)) + "\" x2=\"" + num(left + pw) + "\" y2=\"" + num(Y(v)) +
           "\"/>\n";
    labels += "<text x=\"" + num(left - 6) + "\" y=\"" + num(Y(v) + 4) + "\" text-anchor=\"end\">" + tickLabel(v, ys) +
              "</text>\n";
  }
  out += "</g>\n" + labels;
  out += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(pw) + "\" height=\"" + num(ph) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  out += "<text x=\"" + num(left + pw / 2) + "\" y=\"" + num(o.height_px - 12.0) + "\" text-anchor=\"middle\">" +
         escape(o.x_label) + "</text>\n";
  out += "<text x=\"16\" y=\"" + num(top + ph / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " +
         num(top + ph / 2) + ")\">" + escape(o.y_label) + "</text>\n";
  // Series, clipped to the plot area.
  out += "<clipPath id=\"plot\"><rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(pw) +
         "\" height=\"" + num(ph) + "\"/></clipPath>\n<g clip-path=\"url(#plot)\">\n";
  for (const auto& s : series) {
    if (s.fill.empty()) continue;
    std::string pts;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (!pts.empty()) pts += ' ';
      pts += num(X(s.x[i])) + "," + num(Y(s.y[i]));
    }
    if (pts.empty()) continue;
    out += "<polygon fill=\"" + escape(s.fill) + "\" fill-opacity=\"" + num(s.fill_opacity) + "\"" +
           (s.width_px > 0.0 ? " stroke=\"" + escape(s.color) + "\" stroke-width=\"" + num(s.width_px) + "\""
                             : std::string(" stroke=\"none\"")) +
           " points=\"" + pts + "\"/>\n";
  }
  for (const auto& s : series) {
    if (!s.fill.empty()) continue;
    std::string pts;
    bool have_last = false;
    double last_x = 0.0, last_y = 0.0;
    const auto flush = [&]() {
      have_last = false;
      if (pts.empty()) return;
      out += "<polyline fill=\"none\" stroke=\"" + escape(s.color) + "\" stroke-width=\"" + num(s.width_px) + "\"" +
             (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + " points=\"" + pts + "\"/>\n";
      pts.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      // Points within 0.5 px of the last one drawn are dropped (invisible; keeps files small).
      const double px = X(s.x[i]), py = Y(s.y[i]);
      if (have_last && std::hypot(px - last_x, py - last_y) < 0.5 && i + 1 < s.x.size()) continue;
      have_last = true;
      last_x = px;
      last_y = py;
      if (!pts.empty()) pts += ' ';
      pts += num(px) + "," + num(py);
    }
    flush();
  }
  out += "</g>\n";
  // Legend, on a white box so it reads over a raster.
  double ly = top + 14;
  int entries = 0;
  std::size_t longest = 0;
  for (const auto& s : series)
    if (!s.label.empty()) ++entries, longest = std::max(longest, s.label.size());
  // About 7 px per character at font-size 12; the box grows to the left for long labels.
  const double legend_x = left + pw - 150 - std::max(0.0, 7.0 * static_cast<double>(longest) - 110.0);
  if (entries > 0)
    out += "<rect x=\"" + num(legend_x - 6) + "\" y=\"" + num(top + 2) + "\" width=\"" +
           num(left + pw - 2 - (legend_x - 6)) + "\" height=\"" + num(16.0 * entries + 4) +
           "\" fill=\"white\" fill-opacity=\"0.85\"/>\n";
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    if (!s.fill.empty()) {
      out += "<rect x=\"" + num(legend_x) + "\" y=\"" + num(ly - 9) + "\" width=\"30\" height=\"10\" fill=\"" +
             escape(s.fill) + "\" fill-opacity=\"" + num(s.fill_opacity) + "\"/>\n";
      out += "<text x=\"" + num(legend_x + 36) + "\" y=\"" + num(ly) + "\">" + escape(s.label) + "</text>\n";
      ly += 16;
      continue;
    }
    out += "<line x1=\"" + num(legend_x) + "\" y1=\"" + num(ly - 4) + "\" x2=\"" + num(legend_x + 30) + "\" y2=\"" +
           num(ly - 4) + "\" stroke=\"" + escape(s.color) + "\" stroke-width=\"2\"" +
           (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
    out += "<text x=\"" + num(legend_x + 36) + "\" y=\"" + num(ly) + "\">" + escape(s.label) + "</text>\n";
    ly += 16;
  }
  out += "</svg>\n";
  return out;
}

std::string svgLogBarChart(const std::vector<SvgBar>& bars, const SvgBarChartOptions& options) {
  const int label_w = 260, plot_w = 520, row_h = 22, top = 50;
  const int h = top + row_h * static_cast<int>(bars.size()) + 50;
  auto drawn = [](const SvgBar& b) { return std::isfinite(b.value) && b.value > 0; };
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto& b : bars)
    if (drawn(b)) {
      lo = std::min(lo, b.value);
      hi = std::max(hi, b.value);
    }
  if (!std::isfinite(lo)) lo = hi = 1;
  const double d0 = std::floor(std::log10(lo)), d1 = std::max(d0 + 1, std::ceil(std::log10(hi)));
  auto xOf = [&](double v) { return label_w + plot_w * (std::log10(v) - d0) / (d1 - d0); };
  std::string o;
  char buf[512];
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(label_w + plot_w + 80) + "\" height=\"" +
       std::to_string(h) +
       "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o += "<text x=\"10\" y=\"24\" font-size=\"15\">" + escape(options.title) + "</text>\n";
  for (double d = d0; d <= d1 + 1e-9; d += 1) {
    const double x = xOf(std::pow(10.0, d));
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.2f\" y1=\"%d\" x2=\"%.2f\" y2=\"%d\" stroke=\"#ccc\"/>\n"
                  "<text x=\"%.2f\" y=\"%d\" text-anchor=\"middle\">%g %s</text>\n",
                  x, top - 5, x, h - 40, x, h - 25, std::pow(10.0, d), escape(options.unit).c_str());
    o += buf;
  }
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const int y = top + row_h * static_cast<int>(i);
    std::snprintf(buf, sizeof buf, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\">%s</text>\n", label_w - 8, y + 15,
                  escape(bars[i].label).c_str());
    o += buf;
    if (drawn(bars[i])) {
      const double x = xOf(bars[i].value);
      std::snprintf(buf, sizeof buf,
                    "<rect x=\"%d\" y=\"%d\" width=\"%.2f\" height=\"%d\" fill=\"%s\"/>\n"
                    "<text x=\"%.2f\" y=\"%d\">%.3g</text>\n",
                    label_w, y + 3, std::max(1.0, x - label_w), row_h - 6, escape(bars[i].color).c_str(), x + 4, y + 15,
                    bars[i].value);
    } else {
      std::snprintf(buf, sizeof buf, "<text x=\"%d\" y=\"%d\" fill=\"#a00\">%s</text>\n", label_w + 4, y + 15,
                    escape(options.missing_text).c_str());
    }
    o += buf;
  }
  o += "</svg>\n";
  return o;
}

}  // namespace torrt
