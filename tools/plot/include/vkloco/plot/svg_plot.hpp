#pragma once
// Line plots as standalone SVG, which an HTML page embeds or a browser opens: no plotting
// program, no network. The mission report's (the paper's Fig. 12 and 13: the distance and
// the angle to the next waypoint over time, the forward and turn phases shaded, the
// thresholds drawn) and vkloco-prof's sweeps (each stage's time against the swept value).

#include <string>
#include <vector>

namespace vkloco::plot {

struct PlotSeries {
  std::string label;
  std::string color;  // any SVG colour, e.g. "#1f77b4"
  std::vector<double> x;
  std::vector<double> value;  // same length as x; NaN leaves a gap
};

// A shaded stretch of x, e.g. a StraightObject push.
struct PlotBand {
  double x0 = 0.0;
  double x1 = 0.0;
  std::string label;  // bands of one label share the legend entry
  std::string color;
};

// A horizontal line, e.g. a threshold.
struct PlotLevel {
  double value = 0.0;
  std::string label;
};

struct LinePlot {
  std::string title;
  std::string x_label = "time (s)";  // with its unit
  std::string y_label;  // with its unit, e.g. "distance (m)"
  std::vector<PlotSeries> series;
  std::vector<PlotBand> bands;
  std::vector<PlotLevel> levels;
  int width_px = 900;
  int height_px = 320;
};

// The plot as an SVG document. Axes span the data, bands and levels (x from its first to
// its last sample), with ticks at 1, 2 or 5 times a power of ten. vkloco::Error for a
// series whose lengths differ or a size under 200 x 120 pixels.
std::string svg_line_plot(const LinePlot& plot);

// `text` with &, <, >, " and ' escaped for XML and HTML.
std::string xml_escaped(const std::string& text);

}  // namespace vkloco::plot
