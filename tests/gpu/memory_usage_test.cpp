#include <gtest/gtest.h>

#include "support/gpu_fixture.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/image.hpp"
#include "vkloco/gpu/memory_usage.hpp"

namespace vkloco::gpu {
namespace {

class MemoryUsage : public test::GpuTest {};

TEST_F(MemoryUsage, CountsABufferAndAnImageWhileTheyLive) {
  const std::uint64_t before = device_memory_usage(context()).engine_bytes;
  {
    const Buffer buffer = Buffer::create(context(), 1 << 20, BufferKind::device);
    const std::uint64_t with_buffer = device_memory_usage(context()).engine_bytes;
    EXPECT_GE(with_buffer, before + (1 << 20));
    const Image image = Image::create(context(), 256, 128, ImageFormat::r32_float);
    EXPECT_GE(device_memory_usage(context()).engine_bytes, with_buffer + 256 * 128 * 4);
  }
  EXPECT_EQ(device_memory_usage(context()).engine_bytes, before);
}

}  // namespace
}  // namespace vkloco::gpu
