#include "vkloco/plot/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::plot {
namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

LinePlot distance_plot() {
  LinePlot plot;
  plot.title = "distance to the waypoint <approach>";
  plot.y_label = "distance (m)";
  plot.series.push_back({.label = "estimate", .color = "#1f77b4", .x = {0.0, 5.0, 10.0}, .value = {2.0, 1.0, 0.0}});
  plot.series.push_back({.label = "truth", .color = "#d62728", .x = {0.0, 5.0, 10.0},
                         .value = {2.0, std::numeric_limits<double>::quiet_NaN(), 0.1}});
  plot.bands = {{.x0 = 1.0, .x1 = 3.0, .label = "StraightObject", .color = "red"},
                {.x0 = 4.0, .x1 = 6.0, .label = "TurnObjectFacing", .color = "blue"},
                {.x0 = 7.0, .x1 = 9.0, .label = "StraightObject", .color = "red"}};
  plot.levels = {{.value = 0.12, .label = "0.12 m"}, {.value = 0.08, .label = "0.08 m"}};
  return plot;
}

TEST(SvgPlot, DrawsEverySeriesBandAndLevelOnce) {
  const std::string svg = svg_line_plot(distance_plot());
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count_of(svg, "<path "), 2u);
  // The NaN splits the second line into two pieces.
  EXPECT_EQ(count_of(svg, " M"), 1u);
  EXPECT_EQ(count_of(svg, "stroke-dasharray"), 2u);
  // Three bands and two legend swatches, one per band label.
  EXPECT_EQ(count_of(svg, "fill-opacity=\"0.25\""), 5u);
  EXPECT_NE(svg.find("distance to the waypoint &lt;approach&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("<approach>"), std::string::npos);
}

TEST(SvgPlot, PlacesTheFirstSampleAtTheAxesCorner) {
  // Time from 0 to 10 s, values from 0 to 2 (ticks of 0.5): the first sample of the first
  // series (0 s, 2.0) is the plot area's top-left corner.
  const std::string svg = svg_line_plot(distance_plot());
  EXPECT_NE(svg.find("<path d=\"M70.0 30.0 L"), std::string::npos) << svg;
  const std::regex tick(">1\\.5</text>");
  EXPECT_TRUE(std::regex_search(svg, tick));
}

TEST(SvgPlot, RefusesMismatchedSeriesAndTinySizes) {
  LinePlot plot = distance_plot();
  plot.series[0].value.pop_back();
  try {
    svg_line_plot(plot);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "plot \"distance to the waypoint <approach>\": series \"estimate\" has 3 times but 2 values");
  }
  plot = distance_plot();
  plot.width_px = 100;
  EXPECT_THROW(svg_line_plot(plot), Error);
}

TEST(SvgPlot, AnEmptyPlotStillHasAxes) {
  LinePlot plot;
  plot.title = "nothing yet";
  const std::string svg = svg_line_plot(plot);
  EXPECT_NE(svg.find("time (s)"), std::string::npos);
  EXPECT_EQ(count_of(svg, "<path "), 0u);
}

}  // namespace
}  // namespace vkloco::plot
