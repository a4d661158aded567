#include "vkloco/plot/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "vkloco/error.hpp"
#include "vkloco/number_text.hpp"

namespace vkloco::plot {
namespace {

constexpr double kLeftPx = 70.0;
constexpr double kRightPx = 170.0;  // the legend
constexpr double kTopPx = 30.0;
constexpr double kBottomPx = 45.0;

// Coordinates to a tenth of a pixel; tick labels as short as they can be.
std::string px(double value) { return fixed_text(value, 1); }

struct Range {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  // A range of zero width (or none) widened so that the axis has a span.
  void settle() {
    if (low > high) low = 0.0, high = 1.0;
    if (high - low < 1e-12) low -= 0.5, high += 0.5;
  }
};

// The largest of 1, 2, 5 times a power of ten that splits `span` into at most `count` steps.
double tick_step(double span, int count) {
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

int tick_decimals(double step) { return std::max(0, int(std::ceil(-std::log10(step) - 1e-9))); }

}  // namespace

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string svg_line_plot(const LinePlot& plot) {
  if (plot.width_px < 200 || plot.height_px < 120) {
    throw Error("plot \"" + plot.title + "\": the size must be at least 200 x 120 pixels, got " +
                std::to_string(plot.width_px) + " x " + std::to_string(plot.height_px));
  }
  Range t, y;
  for (const PlotSeries& s : plot.series) {
    if (s.x.size() != s.value.size()) {
      throw Error("plot \"" + plot.title + "\": series \"" + s.label + "\" has " + std::to_string(s.x.size()) +
                  " times but " + std::to_string(s.value.size()) + " values");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      t.add(s.x[i]);
      if (std::isfinite(s.x[i])) y.add(s.value[i]);
    }
  }
  for (const PlotBand& b : plot.bands) t.add(b.x0), t.add(b.x1);
  for (const PlotLevel& l : plot.levels) y.add(l.value);
  t.settle();
  y.settle();
  const double y_step = tick_step(y.high - y.low, 5);
  y.low = std::floor(y.low / y_step) * y_step;
  y.high = std::ceil(y.high / y_step) * y_step;
  const double t_step = tick_step(t.high - t.low, 8);

  const double plot_w = plot.width_px - kLeftPx - kRightPx;
  const double plot_h = plot.height_px - kTopPx - kBottomPx;
  const auto x_of = [&](double time) { return kLeftPx + (time - t.low) / (t.high - t.low) * plot_w; };
  const auto y_of = [&](double v) { return kTopPx + (y.high - v) / (y.high - y.low) * plot_h; };

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width_px << "\" height=\"" << plot.height_px
      << "\" viewBox=\"0 0 " << plot.width_px << ' ' << plot.height_px
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << px(kLeftPx) << "\" y=\"18\" font-size=\"14\">" << xml_escaped(plot.title) << "</text>\n";
  for (const PlotBand& b : plot.bands) {
    const double x0 = x_of(std::max(b.x0, t.low)), x1 = x_of(std::min(b.x1, t.high));
    if (x1 <= x0) continue;
    svg << "<rect x=\"" << px(x0) << "\" y=\"" << px(kTopPx) << "\" width=\"" << px(x1 - x0) << "\" height=\""
        << px(plot_h) << "\" fill=\"" << xml_escaped(b.color) << "\" fill-opacity=\"0.25\"/>\n";
  }
  for (double v = y.low; v <= y.high + 1e-9 * y_step; v += y_step) {
    svg << "<line x1=\"" << px(kLeftPx) << "\" x2=\"" << px(kLeftPx + plot_w) << "\" y1=\"" << px(y_of(v))
        << "\" y2=\"" << px(y_of(v)) << "\" stroke=\"#ddd\"/>\n";
    svg << "<text x=\"" << px(kLeftPx - 6) << "\" y=\"" << px(y_of(v) + 4) << "\" text-anchor=\"end\">"
        << fixed_text(v, tick_decimals(y_step)) << "</text>\n";
  }
  for (double v = std::ceil(t.low / t_step) * t_step; v <= t.high + 1e-9 * t_step; v += t_step) {
    svg << "<text x=\"" << px(x_of(v)) << "\" y=\"" << px(kTopPx + plot_h + 16) << "\" text-anchor=\"middle\">"
        << fixed_text(v, tick_decimals(t_step)) << "</text>\n";
  }
  svg << "<rect x=\"" << px(kLeftPx) << "\" y=\"" << px(kTopPx) << "\" width=\"" << px(plot_w) << "\" height=\""
      << px(plot_h) << "\" fill=\"none\" stroke=\"black\"/>\n";
  svg << "<text x=\"" << px(kLeftPx + plot_w / 2) << "\" y=\"" << px(plot.height_px - 8.0)
      << "\" text-anchor=\"middle\">" << xml_escaped(plot.x_label) << "</text>\n";
  svg << "<text transform=\"translate(16 " << px(kTopPx + plot_h / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
      << xml_escaped(plot.y_label) << "</text>\n";
  for (const PlotLevel& l : plot.levels) {
    svg << "<line x1=\"" << px(kLeftPx) << "\" x2=\"" << px(kLeftPx + plot_w) << "\" y1=\"" << px(y_of(l.value))
        << "\" y2=\"" << px(y_of(l.value)) << "\" stroke=\"#555\" stroke-dasharray=\"6 4\"/>\n";
    svg << "<text x=\"" << px(kLeftPx + plot_w - 4) << "\" y=\"" << px(y_of(l.value) - 4)
        << "\" text-anchor=\"end\" fill=\"#555\">" << xml_escaped(l.label) << "</text>\n";
  }
  for (const PlotSeries& s : plot.series) {
    std::string path;
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.value[i])) {
        pen_down = false;
        continue;
      }
      path += (pen_down ? " L" : " M") + px(x_of(s.x[i])) + ' ' + px(y_of(s.value[i]));
      pen_down = true;
    }
    if (path.empty()) continue;
    svg << "<path d=\"" << path.substr(1) << "\" fill=\"none\" stroke=\"" << xml_escaped(s.color)
        << "\" stroke-width=\"1.5\"/>\n";
  }
  // The legend: each series, then each band label once.
  double legend_y = kTopPx + 10.0;
  const double legend_x = kLeftPx + plot_w + 12.0;
  for (const PlotSeries& s : plot.series) {
    svg << "<line x1=\"" << px(legend_x) << "\" x2=\"" << px(legend_x + 20) << "\" y1=\"" << px(legend_y)
        << "\" y2=\"" << px(legend_y) << "\" stroke=\"" << xml_escaped(s.color) << "\" stroke-width=\"2\"/>\n";
    svg << "<text x=\"" << px(legend_x + 26) << "\" y=\"" << px(legend_y + 4) << "\">" << xml_escaped(s.label)
        << "</text>\n";
    legend_y += 18.0;
  }
  std::set<std::string> shown;
  for (const PlotBand& b : plot.bands) {
    if (!shown.insert(b.label).second) continue;
    svg << "<rect x=\"" << px(legend_x) << "\" y=\"" << px(legend_y - 6) << "\" width=\"20\" height=\"12\" fill=\""
        << xml_escaped(b.color) << "\" fill-opacity=\"0.25\"/>\n";
    svg << "<text x=\"" << px(legend_x + 26) << "\" y=\"" << px(legend_y + 4) << "\">" << xml_escaped(b.label)
        << "</text>\n";
    legend_y += 18.0;
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace vkloco::plot
