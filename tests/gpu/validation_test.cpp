// The validation layer's findings must reach vkloco, or a clean suite would prove nothing.
#include <gtest/gtest.h>

#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"

namespace vkloco::gpu {
namespace {

TEST(ValidationLayer, ReportsAMissingBarrierAsASynchronizationHazard) {
  // A context of its own, so that the deliberate hazard does not fail the shared fixture.
  const Context context = Context::create({.validation = true});
  Buffer buffer = Buffer::create(context, 1024, BufferKind::device);
  CommandStream stream = CommandStream::create(context);
  stream.begin();
  stream.fill(buffer, 0);
  stream.fill(buffer, 1);  // writes the buffer again with no barrier between
  stream.submit_and_wait();
  context.wait_idle();
  const auto messages = context.validation_messages();
  ASSERT_FALSE(messages.empty());
  EXPECT_TRUE(messages.front().is_error);
  EXPECT_NE(messages.front().text.find("WRITE_AFTER_WRITE"), std::string::npos) << messages.front().text;
}

}  // namespace
}  // namespace vkloco::gpu
