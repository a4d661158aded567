// Profiling (Context::start_profiling): every submission's named regions, timed with
// timestamps or, on a device without them (the seam without_timestamps), per submission
// on the CPU; nothing collected and nothing timed when off.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "support/gpu_fixture.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"

namespace vkloco::gpu {
namespace {

class Profiling : public test::GpuTest {
 protected:
  void TearDown() override {
    context().stop_profiling();
    test::GpuTest::TearDown();
  }
};

// Buffers for a recording of two regions, the second holding a third, around copies.
struct Copies {
  explicit Copies(const Context& context)
      : upload(Buffer::create(context, 4096, BufferKind::upload)),
        device(Buffer::create(context, 4096, BufferKind::device)),
        readback(Buffer::create(context, 4096, BufferKind::readback)) {}

  // Records and submits once.
  void record_and_submit(CommandStream& stream) const {
    stream.begin();
    stream.begin_region("upload");
    stream.copy(upload, device, 4096);
    stream.end_region();
    stream.barrier(Stage::transfer, Stage::transfer);
    stream.begin_region("readback");
    stream.begin_region("readback, first half");
    stream.copy(device, readback, 2048);
    stream.end_region();
    stream.copy(device, readback, 2048, 2048, 2048);
    stream.end_region();
    stream.submit_and_wait();
  }

  Buffer upload, device, readback;
};

TEST_F(Profiling, TimestampsTimeEveryRegionOfEverySubmission) {
  ASSERT_EQ(context().start_profiling(ProfileTiming::timestamps), ProfileTiming::timestamps);
  const Copies copies(context());
  CommandStream stream = CommandStream::create(context());
  copies.record_and_submit(stream);
  stream.submit_and_wait();  // the same recording again
  const Profile profile = context().take_profile();
  EXPECT_EQ(profile.timing, ProfileTiming::timestamps);
  ASSERT_EQ(profile.submissions.size(), 2u);
  EXPECT_GT(profile.submissions[0].record_ms, 0.0);
  EXPECT_EQ(profile.submissions[1].record_ms, 0.0);
  EXPECT_GE(profile.submissions[1].begin_ms, profile.submissions[0].begin_ms + profile.submissions[0].wait_ms);
  for (const SubmissionSample& s : profile.submissions) {
    ASSERT_EQ(s.regions.size(), 3u);
    EXPECT_EQ(s.regions[0].name, "upload");
    EXPECT_EQ(s.regions[1].name, "readback");
    EXPECT_EQ(s.regions[2].name, "readback, first half");
    EXPECT_EQ(s.regions[2].depth, 1);
    for (const RegionSample& r : s.regions) {
      ASSERT_TRUE(r.gpu_ms && r.start_ms) << r.name;
      EXPECT_GE(*r.gpu_ms, 0.0);
    }
    EXPECT_EQ(*s.regions[0].start_ms, 0.0);
    EXPECT_LE(*s.regions[1].start_ms, *s.regions[2].start_ms);
    // Copies run no shaders; only outermost regions are counted.
    if (context().device().limits.pipeline_statistics_query) {
      ASSERT_TRUE(s.regions[0].invocations.has_value());
      EXPECT_EQ(s.regions[0].invocations->compute, 0u);
      EXPECT_FALSE(s.regions[2].invocations.has_value());
    }
  }
  EXPECT_TRUE(context().take_profile().submissions.empty());
}

TEST_F(Profiling, OffCollectsNothingAndTimesNothing) {
  const Copies copies(context());
  CommandStream stream = CommandStream::create(context());
  copies.record_and_submit(stream);
  EXPECT_TRUE(stream.region_times().empty());
  EXPECT_EQ(context().profile_timing(), ProfileTiming::off);
  EXPECT_TRUE(context().take_profile().submissions.empty());
}

TEST_F(Profiling, ADeviceWithoutTimestampsIsTimedPerSubmission) {
  const Context no_timestamps = Context::create({.validation = true, .without_timestamps = true});
  EXPECT_EQ(no_timestamps.device().limits.timestamp_valid_bits, 0u);
  EXPECT_EQ(default_profile_timing(no_timestamps.device()), ProfileTiming::submissions);
  EXPECT_FALSE(timing_warnings(no_timestamps.device()).empty());
  EXPECT_EQ(no_timestamps.start_profiling(ProfileTiming::timestamps), ProfileTiming::submissions);
  const Copies copies(no_timestamps);
  CommandStream stream = CommandStream::create(no_timestamps, 64, RegionTiming::always);
  copies.record_and_submit(stream);
  EXPECT_TRUE(stream.region_times().empty());
  const Profile profile = no_timestamps.take_profile();
  EXPECT_EQ(profile.timing, ProfileTiming::submissions);
  ASSERT_EQ(profile.submissions.size(), 1u);
  const SubmissionSample& s = profile.submissions[0];
  EXPECT_GT(s.wait_ms + s.submit_ms, 0.0);
  ASSERT_EQ(s.regions.size(), 3u);
  for (const RegionSample& r : s.regions) {
    EXPECT_FALSE(r.gpu_ms.has_value()) << r.name;
    EXPECT_FALSE(r.invocations.has_value()) << r.name;
  }
  no_timestamps.wait_idle();
  EXPECT_TRUE(no_timestamps.validation_messages().empty());
}

}  // namespace
}  // namespace vkloco::gpu
