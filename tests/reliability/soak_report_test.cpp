#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vkloco/error.hpp"
#include "vkloco/reliability/soak_report.hpp"

namespace vkloco::reliability {
namespace {

SoakSample sample(int frame, std::uint64_t rss_kib, std::optional<std::uint64_t> driver_bytes, double track_ms) {
  return {.frame = frame, .rss_kib = rss_kib, .hwm_kib = rss_kib + 100, .gpu_engine_bytes = 2 * rss_kib,
          .gpu_driver_bytes = driver_bytes, .track_ms_median = track_ms, .slam_ms_median = 2.0 * track_ms, .track_lost_frames = 0, .slam_lost_frames = 1};
}

TEST(SoakReport, GrowthIsFromTheFirstSampleAfterTheWarmUp) {
  // The warm-up's growth (1000 -> 2000 KiB) is left out; after it 2000 -> 2010 KiB is 0.5 %.
  const std::vector<SoakSample> samples{sample(0, 1000, 4000, 10.0), sample(100, 2000, 8000, 20.0),
                                        sample(200, 2030, 8000, 21.0), sample(300, 2010, 8200, 30.0)};
  const SoakSummary s = summarize_soak(samples, 100);
  EXPECT_EQ(s.baseline.frame, 100);
  EXPECT_EQ(s.last.frame, 300);
  EXPECT_DOUBLE_EQ(s.rss_growth_percent, 0.5);
  EXPECT_DOUBLE_EQ(s.rss_peak_growth_percent, 1.5);
  EXPECT_DOUBLE_EQ(s.hwm_growth_percent, 100.0 * 10.0 / 2100.0);
  EXPECT_DOUBLE_EQ(s.gpu_engine_growth_percent, 0.5);
  ASSERT_TRUE(s.gpu_driver_growth_percent.has_value());
  EXPECT_DOUBLE_EQ(*s.gpu_driver_growth_percent, 2.5);
  EXPECT_DOUBLE_EQ(s.track_ms_ratio, 1.5);
  EXPECT_DOUBLE_EQ(s.slam_ms_ratio, 1.5);
}

TEST(SoakReport, NoDriverGrowthWhereASampleHasNoDriverFigure) {
  const std::vector<SoakSample> samples{sample(0, 1000, 4000, 10.0), sample(10, 1000, std::nullopt, 10.0)};
  EXPECT_FALSE(summarize_soak(samples, 0).gpu_driver_growth_percent.has_value());
}

TEST(SoakReport, NeedsTwoSamplesAfterTheWarmUp) {
  const std::vector<SoakSample> samples{sample(0, 1000, 4000, 10.0), sample(100, 1000, 4000, 10.0)};
  EXPECT_THROW(summarize_soak(samples, 100), Error);
  EXPECT_THROW(summarize_soak(samples, 101), Error);
}

TEST(SoakReport, CsvHasALinePerSampleAndLeavesAMissingDriverFigureEmpty) {
  const std::string csv = soak_samples_csv({sample(500, 2048, std::nullopt, 12.5)});
  EXPECT_EQ(csv,
            "frame,rss_kib,hwm_kib,gpu_engine_bytes,gpu_driver_bytes,track_ms_median,slam_ms_median,"
            "track_lost_frames,slam_lost_frames\n"
            "500,2048,2148,4096,,12.500,25.000,0,1\n");
}

}  // namespace
}  // namespace vkloco::reliability
