// vkloco-prof's report, trace and CSV of profiled frames: every region the submissions
// named is in each, the JSON reads back as it was written, and a device timed per
// submission on the CPU gets rows per submission.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "vkloco/error.hpp"
#include "vkloco/prof/report.hpp"
#include "vkloco/prof/trace.hpp"

namespace vkloco::prof {
namespace {

using ::testing::HasSubstr;

// A frame as the tracker makes it: a preparing submission (upload, render with a nested
// region) and `steps` ICP steps of one region each, timed with timestamps when `timed`.
FrameRecord frame(double begin_ms, int steps, double scale, bool timed) {
  const auto region = [&](std::string name, int depth, double start_ms, double ms) {
    gpu::RegionSample r{.name = std::move(name), .depth = depth};
    if (timed) r.start_ms = start_ms, r.gpu_ms = ms * scale, r.invocations = gpu::Invocations{.compute = 1000};
    return r;
  };
  FrameRecord f{.begin_ms = begin_ms, .wall_ms = 10.0 * scale};
  f.profile.timing = timed ? gpu::ProfileTiming::timestamps : gpu::ProfileTiming::submissions;
  f.profile.submissions.push_back({.begin_ms = begin_ms, .record_ms = 0.2, .submit_ms = 0.05, .wait_ms = 3.0 * scale,
                                   .regions = {region("upload", 0, 0.0, 0.5), region("render", 0, 0.5, 2.0),
                                               region("render, download", 1, 2.0, 0.5)}});
  for (int s = 0; s < steps; ++s) {
    f.profile.submissions.push_back({.begin_ms = begin_ms + 4.0 + s, .submit_ms = 0.05, .wait_ms = 0.9 * scale,
                                     .regions = {region("icp bobbin L0", 0, 0.0, 0.8)}});
  }
  f.profile.submissions.push_back({.begin_ms = begin_ms + 9.0, .submit_ms = 0.02, .wait_ms = 0.1});
  return f;
}

std::vector<FrameRecord> frames(bool timed) {
  return {frame(0.0, 3, 1.0, timed), frame(12.0, 5, 1.1, timed), frame(24.0, 4, 0.9, timed)};
}

const RegionReport* find(const Report& report, const std::string& name) {
  for (const RegionReport& r : report.regions) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

TEST(ProfReport, SummarizesEveryRegionPerFrame) {
  const Report report = summarize("llvmpipe", {"a warning"}, 2, frames(true));
  EXPECT_EQ(report.frames, 3);
  EXPECT_EQ(report.timing, "timestamps");
  EXPECT_DOUBLE_EQ(report.submissions_per_frame, (5.0 + 7.0 + 6.0) / 3.0);
  ASSERT_EQ(report.regions.size(), 5u);  // four named, and the submission without one
  const RegionReport* icp = find(report, "icp bobbin L0");
  ASSERT_NE(icp, nullptr);
  EXPECT_EQ(icp->source, kFromTimestamps);
  EXPECT_DOUBLE_EQ(icp->calls_per_frame, 4.0);
  EXPECT_THAT(icp->samples_ms, ::testing::ElementsAre(::testing::DoubleNear(2.4, 1e-12),
                                                      ::testing::DoubleNear(4.4, 1e-12),
                                                      ::testing::DoubleNear(2.88, 1e-12)));
  EXPECT_NEAR(icp->ms.median, 2.88, 1e-12);
  EXPECT_NEAR(icp->ms.max, 4.4, 1e-12);
  ASSERT_TRUE(icp->invocations_per_frame.has_value());
  EXPECT_EQ(icp->invocations_per_frame->compute, 4000u);
  EXPECT_EQ(find(report, "render, download")->depth, 1);
  EXPECT_EQ(find(report, "(submissions without a named region)")->source, kFromSubmissions);
}

TEST(ProfReport, JsonHoldsEveryRegionAndReadsBack) {
  const Report report = summarize("llvmpipe", {}, 2, frames(true));
  const nlohmann::json json = nlohmann::json::parse(to_json(report).dump());
  EXPECT_EQ(json.at("device"), "llvmpipe");
  EXPECT_EQ(json.at("frames"), 3);
  EXPECT_TRUE(json.at("submissions_per_frame").is_number());
  std::set<std::string> names;
  for (const nlohmann::json& r : json.at("regions")) {
    names.insert(r.at("name").get<std::string>());
    for (const char* q : {"min", "median", "p95", "max"}) EXPECT_TRUE(r.at("gpu_ms").at(q).is_number()) << q;
    EXPECT_EQ(r.at("samples_ms").size(), 3u);
    EXPECT_TRUE(r.at("calls_per_frame").is_number());
  }
  EXPECT_EQ(names, (std::set<std::string>{"upload", "render", "render, download", "icp bobbin L0",
                                          "(submissions without a named region)"}));
  const Report back = report_from_json(json, "run.json");
  ASSERT_EQ(back.regions.size(), report.regions.size());
  for (std::size_t i = 0; i < back.regions.size(); ++i) {
    EXPECT_EQ(back.regions[i].name, report.regions[i].name);
    EXPECT_EQ(back.regions[i].samples_ms, report.regions[i].samples_ms);
    EXPECT_EQ(back.regions[i].ms.p95, report.regions[i].ms.p95);
  }
  EXPECT_EQ(back.frame_samples_ms, report.frame_samples_ms);
}

TEST(ProfReport, JsonWithoutAFieldIsAnErrorNamingIt) {
  nlohmann::json json = to_json(summarize("llvmpipe", {}, 0, frames(true)));
  json.at("regions").at(1).erase("samples_ms");
  try {
    report_from_json(json, "base.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("base.json: regions[1]: no field \"samples_ms\""));
  }
}

TEST(ProfReport, TraceHoldsEveryTimedRegionAndEverySubmission) {
  const std::vector<FrameRecord> timed = frames(true);
  const nlohmann::json trace = nlohmann::json::parse(chrome_trace("llvmpipe", timed).dump());
  std::set<std::string> regions;
  int submissions = 0, frame_events = 0;
  for (const nlohmann::json& e : trace.at("traceEvents")) {
    if (e.at("ph") == "M") continue;
    EXPECT_EQ(e.at("ph"), "X");
    EXPECT_GE(e.at("dur").get<double>(), 0.0);
    EXPECT_TRUE(e.at("ts").is_number());
    const std::string category = e.at("cat");
    if (category == "gpu region") regions.insert(e.at("name").get<std::string>());
    submissions += category == "submission";
    frame_events += category == "frame";
  }
  EXPECT_EQ(regions, (std::set<std::string>{"upload", "render", "render, download", "icp bobbin L0"}));
  EXPECT_EQ(submissions, 18);
  EXPECT_EQ(frame_events, 3);
  EXPECT_EQ(trace.at("displayTimeUnit"), "ms");
}

TEST(ProfReport, WithoutTimestampsEachSubmissionIsTimedOnTheCpu) {
  const Report report = summarize("no timestamps", {}, 0, frames(false));
  EXPECT_EQ(report.timing, "submissions");
  const RegionReport* prepare = find(report, "upload + render");
  ASSERT_NE(prepare, nullptr);
  EXPECT_EQ(prepare->source, kFromSubmissions);
  EXPECT_NEAR(prepare->ms.median, 3.05, 1e-12);  // submit + wait of the median frame
  EXPECT_FALSE(prepare->invocations_per_frame.has_value());
  EXPECT_EQ(find(report, "render"), nullptr);
  EXPECT_NEAR(find(report, "icp bobbin L0")->ms.min, 3 * 0.95, 1e-12);
  const nlohmann::json trace = chrome_trace("no timestamps", frames(false));
  for (const nlohmann::json& e : trace.at("traceEvents")) EXPECT_NE(e.value("cat", ""), "gpu region");
}

TEST(ProfReport, CsvHasAHeaderTheFrameAndARowPerRegion) {
  const std::string csv = to_csv(summarize("llvmpipe", {}, 0, frames(true)));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 1 + 5);
  EXPECT_THAT(csv, HasSubstr("region,source,depth,calls_per_frame,min_ms,median_ms,p95_ms,max_ms"));
  EXPECT_THAT(csv, HasSubstr("\"render, download\",gpu timestamps,1,"));
}

TEST(ProfReport, QuantilesAreNearestRank) {
  std::vector<double> values;
  for (int i = 1; i <= 20; ++i) values.push_back(double(21 - i));
  const Quantiles q = quantiles(values);
  EXPECT_EQ(q.min, 1.0);
  EXPECT_EQ(q.median, 10.0);
  EXPECT_EQ(q.p95, 19.0);
  EXPECT_EQ(q.max, 20.0);
  EXPECT_EQ(quantiles({}).max, 0.0);
}

}  // namespace
}  // namespace vkloco::prof
