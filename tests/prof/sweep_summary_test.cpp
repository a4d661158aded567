// vkloco-prof run --sweep's summary: a stage gathers the regions of every tracked object
// frame by frame, and a stage that ran at some values only is absent (NaN, null) at the
// others.
#include <gtest/gtest.h>

#include <cmath>

#include "vkloco/prof/sweep_summary.hpp"

namespace vkloco::prof {
namespace {

RegionReport region(std::string name, std::vector<double> samples_ms) {
  RegionReport r{.name = std::move(name), .source = kFromTimestamps, .calls_per_frame = 1.0};
  r.samples_ms = std::move(samples_ms);
  r.ms = quantiles(r.samples_ms);
  return r;
}

SweepRun run(double value, std::vector<std::string> objects, std::vector<RegionReport> regions) {
  SweepRun out{.value = value, .object_names = std::move(objects)};
  out.report.frame_ms = {.median = 10.0 * value};
  out.report.submissions_per_frame = 3.0 * value;
  out.report.regions = std::move(regions);
  return out;
}

TEST(ProfSweep, AStageSumsItsObjectsFrameByFrame) {
  const std::vector<SweepRun> runs{
      run(1, {"bobbin"}, {region("render", {2, 3, 4}), region("icp bobbin L0", {1, 5, 2})}),
      run(2, {"bobbin", "bobbin#2"},
          {region("render", {4, 4, 4}), region("icp bobbin L0", {1, 5, 2}), region("icp bobbin#2 L0", {4, 0, 2})}),
  };
  const SweepSummary s = summarize_sweep("objects", runs);
  EXPECT_EQ(s.values, (std::vector<double>{1, 2}));
  EXPECT_EQ(s.frame_median_ms, (std::vector<double>{10, 20}));
  ASSERT_EQ(s.stages.size(), 2u);
  EXPECT_EQ(s.stages[1].name, "icp <object> L0");
  // Per frame 5, 5, 4: the median of the sums, not the sum of the medians (2 + 2).
  EXPECT_EQ(s.stages[1].median_ms, (std::vector<double>{2, 5}));
  EXPECT_EQ(s.stages[0].median_ms, (std::vector<double>{3, 4}));
}

TEST(ProfSweep, AStageAbsentAtAValueIsNullInTheJson) {
  const std::vector<SweepRun> runs{run(1, {"bobbin"}, {region("icp bobbin L0", {1})}),
                                   run(2, {"bobbin"}, {region("icp bobbin L0", {1}), region("icp bobbin L1", {2})})};
  const SweepSummary s = summarize_sweep("levels", runs);
  ASSERT_EQ(s.stages.size(), 2u);
  EXPECT_TRUE(std::isnan(s.stages[1].median_ms[0]));
  const nlohmann::json json = nlohmann::json::parse(to_json(s, runs).dump());
  EXPECT_EQ(json.at("sweep"), "levels");
  EXPECT_TRUE(json.at("stages").at(1).at("median_ms").at(0).is_null());
  EXPECT_EQ(json.at("stages").at(1).at("median_ms").at(1), 2.0);
  EXPECT_EQ(json.at("runs").size(), 2u);
  EXPECT_NE(to_table(s).find("icp <object> L1"), std::string::npos);
}

TEST(ProfSweep, ThePlotHasTheFrameAndEveryStageAgainstTheSweptValueWithAGapWhereAStageDidNotRun) {
  const std::vector<SweepRun> runs{run(1, {"bobbin"}, {region("render", {2, 3, 4})}),
                                   run(4, {"bobbin"}, {region("render", {4, 4, 4}), region("mask", {1, 1, 1})})};
  const plot::LinePlot p = to_plot(summarize_sweep("workgroup", runs), "llvmpipe");
  EXPECT_EQ(p.x_label, "workgroups of a grid-stride kernel");
  ASSERT_EQ(p.series.size(), 3u);
  EXPECT_EQ(p.series[0].label, "frame (wall)");
  EXPECT_EQ(p.series[0].x, (std::vector<double>{1, 4}));
  EXPECT_EQ(p.series[0].value, (std::vector<double>{10, 40}));
  EXPECT_EQ(p.series[2].label, "mask");
  EXPECT_TRUE(std::isnan(p.series[2].value[0]));
  EXPECT_EQ(p.series[2].value[1], 1.0);
  const std::string svg = plot::svg_line_plot(p);
  EXPECT_NE(svg.find("workgroups of a grid-stride kernel"), std::string::npos);
  EXPECT_NE(svg.find("vkloco-prof --sweep workgroup on llvmpipe"), std::string::npos);
}

}  // namespace
}  // namespace vkloco::prof
