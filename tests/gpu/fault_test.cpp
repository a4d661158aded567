// The GPU faults a test can inject (Context::inject_fault): a submission that fails with
// the device still usable, and a lost device, whose every later submission fails at once
// with an error naming it instead of hanging or touching the device.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>

#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"

namespace vkloco::gpu {
namespace {

using ::testing::HasSubstr;

// A stream that fills a device buffer with `value` and copies it back.
struct FillAndRead {
  Buffer device, readback;
  CommandStream stream;

  FillAndRead(const Context& context, std::uint32_t value)
      : device(Buffer::create(context, 16, BufferKind::device)),
        readback(Buffer::create(context, 16, BufferKind::readback)),
        stream(CommandStream::create(context)) {
    stream.begin();
    stream.fill(device, value);
    stream.barrier(Stage::transfer, Stage::transfer);
    stream.copy(device, readback, 16);
    stream.end();
  }
  std::array<std::uint32_t, 4> read() const {
    std::array<std::uint32_t, 4> out{};
    readback.download_span(std::span<std::uint32_t>(out));
    return out;
  }
};

void expect_no_validation_messages(const Context& context) {
  for (const ValidationMessage& m : context.validation_messages()) ADD_FAILURE() << m.text;
}

TEST(GpuFault, AFailedSubmissionFailsThatOneAndTheNextRuns) {
  const Context context = Context::create({.validation = true});
  FillAndRead work(context, 7u);
  context.inject_fault(InjectedFault::submission_fails, 1);
  EXPECT_NO_THROW(work.stream.submit_and_wait());
  try {
    work.stream.submit_and_wait();
    ADD_FAILURE() << "the injected failure did not happen";
  } catch (const SubmissionFailed& e) {
    EXPECT_THAT(e.what(), HasSubstr(context.device().name));
  }
  EXPECT_FALSE(context.device_lost());
  work.stream.submit_and_wait();
  EXPECT_EQ(work.read(), (std::array<std::uint32_t, 4>{7u, 7u, 7u, 7u}));
  expect_no_validation_messages(context);
}

TEST(GpuFault, ALostDeviceFailsEveryLaterSubmissionAtOnceAndANewContextWorks) {
  const Context context = Context::create({.validation = true});
  FillAndRead work(context, 3u);
  context.inject_fault(InjectedFault::device_lost);
  EXPECT_THROW(work.stream.submit_and_wait(), DeviceLost);
  EXPECT_TRUE(context.device_lost());
  // Command streams and set-up copies alike.
  EXPECT_THROW(work.stream.submit_and_wait(), DeviceLost);
  const std::array<std::uint32_t, 4> values{1, 2, 3, 4};
  EXPECT_THROW(work.device.upload_span(std::span<const std::uint32_t>(values)), DeviceLost);
  expect_no_validation_messages(context);

  const Context fresh = Context::create({.validation = true});
  FillAndRead again(fresh, 5u);
  again.stream.submit_and_wait();
  EXPECT_EQ(again.read(), (std::array<std::uint32_t, 4>{5u, 5u, 5u, 5u}));
  expect_no_validation_messages(fresh);
}

TEST(GpuFault, ANegativeCountIsAnError) {
  const Context context = Context::create({.validation = true});
  EXPECT_THROW(context.inject_fault(InjectedFault::device_lost, -1), Error);
}

}  // namespace
}  // namespace vkloco::gpu
