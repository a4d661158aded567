#pragma once
// Time plots for the mission report (the paper's Fig. 12 and 13: the distance and the angle
// to the next waypoint over time, the forward and turn phases shaded, the thresholds drawn),
// as standalone SVG that the report's HTML page embeds: no plotting program, no network.

#include <string>
#include <vector>

namespace vkloco::mission {

struct PlotSeries {
  std::string label;
  std::string color;  // any SVG colour, e.g. "#1f77b4"
  std::vector<double> t_s;
  std::vector<double> value;  // same length as t_s; NaN leaves a gap
};

// A shaded stretch of time, e.g. a StraightObject push.
struct PlotBand {
  double start_s = 0.0;
  double end_s = 0.0;
  std::string label;  // bands of one label share the legend entry
  std::string color;
};

// A horizontal line, e.g. a threshold.
struct PlotLevel {
  double value = 0.0;
  std::string label;
};

struct TimePlot {
  std::string title;
  std::string y_label;  // with its unit, e.g. "distance (m)"
  std::vector<PlotSeries> series;
  std::vector<PlotBand> bands;
  std::vector<PlotLevel> levels;
  int width_px = 900;
  int height_px = 320;
};

// The plot as an SVG document. Axes span the data, bands and levels (time from its first to
// its last sample), with ticks at 1, 2 or 5 times a power of ten. vkloco::Error for a
// series whose lengths differ or a size under 200 x 120 pixels.
std::string svg_time_plot(const TimePlot& plot);

// `text` with &, <, >, " and ' escaped for XML and HTML.
std::string xml_escaped(const std::string& text);

}  // namespace vkloco::mission
