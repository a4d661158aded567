// vkloco-prof compare's verdict: a 30 % slower region is a regression, a rerun of the same
// code is not, and a change within a region's own frame-to-frame spread is not either.
#include <gtest/gtest.h>

#include <random>

#include "vkloco/error.hpp"
#include "vkloco/prof/compare.hpp"

namespace vkloco::prof {
namespace {

// A report of 40 frames whose region "icp" takes `median_ms` with lognormal noise of
// `sigma`, drawn with `seed`.
Report run(double median_ms, double sigma, unsigned seed) {
  std::mt19937 random(seed);
  std::lognormal_distribution<double> noise(0.0, sigma);
  Report report{.device = "llvmpipe", .timing = "timestamps", .frames = 40};
  RegionReport icp{.name = "icp", .source = kFromTimestamps, .calls_per_frame = 6.0};
  for (int f = 0; f < report.frames; ++f) {
    icp.samples_ms.push_back(median_ms * noise(random));
    report.frame_samples_ms.push_back(2.0 * icp.samples_ms.back());
  }
  icp.ms = quantiles(icp.samples_ms);
  report.frame_ms = quantiles(report.frame_samples_ms);
  report.regions.push_back(icp);
  return report;
}

const RegionComparison& region(const Comparison& c, const std::string& name) {
  for (const RegionComparison& r : c.regions) {
    if (r.name == name) return r;
  }
  throw Error("no region " + name);
}

TEST(ProfCompare, ThirtyPercentSlowerIsARegression) {
  // Frames varying by about 14 % between median and p95, as lavapipe's larger regions do
  // on a quiet machine.
  for (unsigned seed = 1; seed < 11; ++seed) {
    const Comparison c = compare(run(4.0, 0.08, seed), run(5.2, 0.08, seed + 100), 0.10);
    EXPECT_TRUE(c.regressed()) << "seed " << seed;
    EXPECT_EQ(region(c, "icp [gpu timestamps]").verdict, Verdict::regressed) << "seed " << seed;
    EXPECT_NEAR(region(c, "icp [gpu timestamps]").change, 0.3, 0.1) << "seed " << seed;
    EXPECT_EQ(region(c, "frame").verdict, Verdict::regressed) << "seed " << seed;
  }
}

TEST(ProfCompare, AnUnchangedRunPasses) {
  for (unsigned seed = 10; seed < 20; ++seed) {
    const Comparison c = compare(run(4.0, 0.08, seed), run(4.0, 0.08, seed + 100), 0.10);
    EXPECT_FALSE(c.regressed()) << "seed " << seed;
  }
}

TEST(ProfCompare, SlowerWithinItsOwnSpreadIsNoRegression) {
  // 30 % slower, but its frames vary by more than that.
  const Comparison c = compare(run(4.0, 0.6, 3), run(5.2, 0.6, 4), 0.10);
  EXPECT_GT(region(c, "icp [gpu timestamps]").spread_ms, 5.2 - 4.0);
  EXPECT_EQ(region(c, "icp [gpu timestamps]").verdict, Verdict::unchanged);
}

TEST(ProfCompare, ATinyRegionSlowerByLessThanOnePercentOfTheFrameIsNoRegression) {
  Report base = run(4.0, 0.08, 9), next = run(4.0, 0.08, 10);
  for (Report* r : {&base, &next}) {
    RegionReport copy{.name = "readback", .source = kFromTimestamps, .calls_per_frame = 1.0};
    copy.samples_ms.assign(40, r == &base ? 0.05 : 0.09);  // +80 %, no spread, 0.5 % of the frame
    copy.ms = quantiles(copy.samples_ms);
    r->regions.push_back(copy);
  }
  EXPECT_EQ(region(compare(base, next, 0.10), "readback [gpu timestamps]").verdict, Verdict::unchanged);
  next.regions.back().samples_ms.assign(40, 0.15);  // +0.1 ms: 1.25 % of the frame
  next.regions.back().ms = quantiles(next.regions.back().samples_ms);
  EXPECT_EQ(region(compare(base, next, 0.10), "readback [gpu timestamps]").verdict, Verdict::regressed);
}

TEST(ProfCompare, FasterIsAnImprovementAndRegionsMayComeAndGo) {
  Report faster = run(2.8, 0.1, 5);
  faster.regions.front().name = "icp, renamed";
  Comparison c = compare(run(4.0, 0.1, 6), faster, 0.10);
  EXPECT_EQ(region(c, "frame").verdict, Verdict::improved);
  EXPECT_EQ(region(c, "icp [gpu timestamps]").verdict, Verdict::removed);
  EXPECT_EQ(region(c, "icp, renamed [gpu timestamps]").verdict, Verdict::added);
  EXPECT_FALSE(c.regressed());
}

TEST(ProfCompare, ThresholdOutOfRangeIsAnError) {
  EXPECT_THROW(compare(run(1.0, 0.1, 7), run(1.0, 0.1, 8), -0.1), Error);
}

}  // namespace
}  // namespace vkloco::prof
