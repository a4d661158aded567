// engine/gpu on the test device: memory, images, pipelines, command streams, timestamps,
// and that the validation layer's findings reach the fixture.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>

#include "support/gpu_fixture.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/image.hpp"
#include "vkloco/gpu/pipeline.hpp"

namespace vkloco::gpu {
namespace {

using ::testing::HasSubstr;
using GpuRuntime = test::GpuTest;

TEST_F(GpuRuntime, ContextReportsTheDeviceAndValidation) {
  const DeviceInfo& d = context().device();
  EXPECT_FALSE(d.name.empty());
  EXPECT_GE(d.api_version, (1u << 22) | (3u << 12));
  EXPECT_GE(d.subgroup_size, 4u);
  EXPECT_FALSE(d.heaps.empty());
  EXPECT_TRUE(context().validation_enabled());
}

TEST_F(GpuRuntime, BuffersOfEveryKindRoundTrip) {
  std::vector<std::uint32_t> values(1000);
  std::iota(values.begin(), values.end(), 7u);
  for (BufferKind kind : {BufferKind::device, BufferKind::upload, BufferKind::readback}) {
    Buffer buffer = Buffer::create(context(), values.size() * 4, kind);
    buffer.upload_span(std::span<const std::uint32_t>(values));
    std::vector<std::uint32_t> back(values.size());
    buffer.download_span(std::span(back));
    EXPECT_EQ(back, values);
  }
}

TEST_F(GpuRuntime, BufferAccessOutOfRangeIsAnError) {
  Buffer buffer = Buffer::create(context(), 16, BufferKind::device);
  std::vector<std::byte> data(12);
  EXPECT_THROW(buffer.upload(data, 8), Error);
  EXPECT_THROW(Buffer::create(context(), 0, BufferKind::device), Error);
}

// A size computed from a bad input reaches the user as an error naming the allocation
// and the device's limit, before Vulkan sees it (no validation message, no crash).
TEST_F(GpuRuntime, ABufferLargerThanTheGpusMemoryIsAnErrorNamingBoth) {
  const std::size_t one_pebibyte = std::size_t(1) << 50;
  try {
    Buffer::create(context(), one_pebibyte, BufferKind::device);
    FAIL() << "a 1 PiB buffer was created";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot allocate a GPU buffer of 1073741824.0 MiB on the GPU '"));
    EXPECT_THAT(e.what(), HasSubstr("': its largest memory heap holds "));
  }
}

TEST_F(GpuRuntime, AnImageWiderThanTheGpuAllowsIsAnErrorNamingTheLimit) {
  try {
    Image::create(context(), 1u << 30, 4, ImageFormat::r32_float);
    FAIL() << "a 2^30-pixel-wide image was created";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot create a 1073741824x4 r32_float image on the GPU '"));
    EXPECT_THAT(e.what(), HasSubstr("': its images are at most "));
  }
}

TEST_F(GpuRuntime, ImagesOfEveryFormatRoundTrip) {
  for (ImageFormat format : {ImageFormat::r32_float, ImageFormat::r32_uint, ImageFormat::rg32_float,
                             ImageFormat::rgba32_float, ImageFormat::rgba8_unorm,
                             ImageFormat::depth32_float}) {
    Image image = Image::create(context(), 17, 9, format);
    std::vector<std::byte> pixels(image.size_bytes());
    // Depth attachments hold [0, 1] floats; everything else takes any bit pattern.
    for (std::size_t i = 0; i < pixels.size(); i += 4) {
      const float v = float(i) / float(pixels.size());
      std::memcpy(&pixels[i], &v, 4);
    }
    image.upload(pixels);
    std::vector<std::byte> back(pixels.size());
    image.download(back);
    EXPECT_EQ(back, pixels) << "format " << int(format);
  }
}

TEST_F(GpuRuntime, UnknownShaderIsAnErrorNamingIt) {
  try {
    Pipeline::create_compute(context(), {.shader = "no/such.comp"});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no/such.comp"));
  }
}

TEST_F(GpuRuntime, BindingTheWrongResourceTypeIsAnError) {
  const Pipeline p = Pipeline::create_compute(
      context(), {.shader = "gpu/reduce_sum_partials.comp",
                  .bindings = {BindingType::storage_buffer, BindingType::storage_buffer},
                  .push_constant_bytes = 4});
  DescriptorSet set = DescriptorSet::create(context(), p);
  Image image = Image::create(context(), 4, 4, ImageFormat::r32_float);
  EXPECT_THROW(set.bind(0, image), Error);
  Buffer buffer = Buffer::create(context(), 16, BufferKind::device);
  EXPECT_THROW(set.bind(5, buffer), Error);
}

TEST_F(GpuRuntime, CopiesThroughStagingBuffersInOneRecording) {
  constexpr std::uint32_t kWidth = 32, kHeight = 8;
  std::vector<float> pixels(kWidth * kHeight);
  std::iota(pixels.begin(), pixels.end(), 0.5f);
  Buffer upload = Buffer::create(context(), pixels.size() * 4, BufferKind::upload);
  Buffer readback = Buffer::create(context(), pixels.size() * 4, BufferKind::readback);
  Image image = Image::create(context(), kWidth, kHeight, ImageFormat::r32_float);
  upload.upload_span(std::span<const float>(pixels));
  CommandStream stream = CommandStream::create(context(), 2, RegionTiming::always);
  stream.begin();
  stream.begin_region("upload");
  stream.copy(upload, image);
  stream.end_region();
  stream.barrier(Stage::transfer, Stage::transfer);
  stream.begin_region("readback");
  stream.copy(image, readback);
  stream.end_region();
  stream.submit_and_wait();
  std::vector<float> back(pixels.size());
  readback.download_span(std::span(back));
  EXPECT_EQ(back, pixels);
  ASSERT_EQ(stream.region_times().size(), 2u);
  EXPECT_EQ(stream.region_times()[0].name, "upload");
  EXPECT_EQ(stream.region_times()[1].name, "readback");
  for (const RegionTime& r : stream.region_times()) EXPECT_GE(r.ms, 0.0);
}

TEST_F(GpuRuntime, ARecordingRunsAgainWithNewHostInputs) {
  Buffer upload = Buffer::create(context(), 4, BufferKind::upload);
  Buffer readback = Buffer::create(context(), 4, BufferKind::readback);
  CommandStream stream = CommandStream::create(context());
  stream.begin();
  stream.copy(upload, readback, 4);
  stream.end();
  for (std::uint32_t value : {3u, 5u, 8u}) {
    upload.upload_span(std::span<const std::uint32_t>(&value, 1));
    stream.submit_and_wait();
    std::uint32_t back = 0;
    readback.download_span(std::span(&back, 1));
    EXPECT_EQ(back, value);
  }
}

TEST_F(GpuRuntime, CommandStreamMisuseIsAnError) {
  CommandStream stream = CommandStream::create(context());
  EXPECT_THROW(stream.submit_and_wait(), Error);
  stream.begin();
  EXPECT_THROW(stream.begin(), Error);
  EXPECT_THROW(stream.end_region(), Error);
  EXPECT_THROW(stream.end_rendering(), Error);
  stream.submit_and_wait();
}

}  // namespace
}  // namespace vkloco::gpu
