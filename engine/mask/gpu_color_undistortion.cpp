#include "vkloco/mask/gpu_color_undistortion.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "mask_layout.h"
#include "vkloco/error.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/pipeline.hpp"

namespace vkloco::mask {
namespace {

namespace layout = vkloco::shader_layout;
using gpu::BindingType;
using gpu::BufferKind;

constexpr std::size_t kMaxChannels = 4;

// Whole 32-bit words: the kernel reads and writes bytes packed four to a word.
std::size_t word_bytes(std::size_t bytes) { return (bytes + 3) / 4 * 4; }

}  // namespace

struct GpuColorUndistortion::Resources {
  camera::Intrinsics color;
  camera::Intrinsics pinhole;
  std::uint32_t groups;
  gpu::Pipeline undistort;
  gpu::DescriptorSet set;
  gpu::Buffer source_px;
  gpu::Buffer color_upload;
  gpu::Buffer color_bytes;
  gpu::Buffer undistorted;
  gpu::Buffer undistorted_readback;
  gpu::CommandStream stream;
};

GpuColorUndistortion::GpuColorUndistortion(std::unique_ptr<Resources> resources)
    : resources_(std::move(resources)) {}
GpuColorUndistortion::~GpuColorUndistortion() = default;
GpuColorUndistortion::GpuColorUndistortion(GpuColorUndistortion&&) noexcept = default;
GpuColorUndistortion& GpuColorUndistortion::operator=(GpuColorUndistortion&&) noexcept = default;

const camera::Intrinsics& GpuColorUndistortion::pinhole() const { return resources_->pinhole; }

GpuColorUndistortion GpuColorUndistortion::create(const gpu::Context& context, const ColorUndistortion& reference) {
  const camera::Intrinsics& color = reference.color();
  const camera::Intrinsics& pinhole = reference.pinhole();
  const std::size_t color_bytes = word_bytes(std::size_t(color.width) * std::size_t(color.height) * kMaxChannels);
  const std::size_t pinhole_pixels = std::size_t(pinhole.width) * std::size_t(pinhole.height);
  const std::size_t undistorted_bytes = word_bytes(pinhole_pixels * kMaxChannels);
  gpu::Pipeline undistort = gpu::Pipeline::create_compute(
      context, {.shader = "mask/undistort_color.comp",
                .bindings = {BindingType::storage_buffer, BindingType::storage_buffer, BindingType::storage_buffer},
                .push_constant_bytes = sizeof(layout::UndistortPush)});
  gpu::DescriptorSet set = gpu::DescriptorSet::create(context, undistort);
  auto r = std::unique_ptr<Resources>(new Resources{
      .color = color,
      .pinhole = pinhole,
      .groups = context.grid_stride_groups(std::uint32_t(undistorted_bytes / 4)),
      .undistort = std::move(undistort),
      .set = std::move(set),
      .source_px = gpu::Buffer::create(context, pinhole_pixels * sizeof(Eigen::Vector2f), BufferKind::device),
      .color_upload = gpu::Buffer::create(context, color_bytes, BufferKind::upload),
      .color_bytes = gpu::Buffer::create(context, color_bytes, BufferKind::device),
      .undistorted = gpu::Buffer::create(context, undistorted_bytes, BufferKind::device),
      .undistorted_readback = gpu::Buffer::create(context, undistorted_bytes, BufferKind::readback),
      .stream = gpu::CommandStream::create(context)});
  // The kernel marks "no source" with x < 0: source pixels are clamped to >= 0, and a NaN
  // test is one that a driver's fast-math may drop.
  std::vector<Eigen::Vector2f> source(reference.source_pixels().begin(), reference.source_pixels().end());
  for (Eigen::Vector2f& uv : source) {
    if (std::isnan(uv.x())) uv = Eigen::Vector2f::Constant(-1.0f);
  }
  r->source_px.upload_span(std::span<const Eigen::Vector2f>(source));
  r->set.bind(0, r->source_px).bind(1, r->color_bytes).bind(2, r->undistorted);
  return GpuColorUndistortion(std::move(r));
}

io::ColorImage GpuColorUndistortion::apply(const io::ColorImage& rgb) {
  Resources& r = *resources_;
  // The reference's checks and messages: one behaviour for bad input on either path.
  check_color_image(rgb, r.color);
  const auto channels = std::size_t(rgb.channels);
  const std::size_t pinhole_pixels = std::size_t(r.pinhole.width) * std::size_t(r.pinhole.height);
  const std::size_t out_bytes = pinhole_pixels * channels;
  r.color_upload.upload(std::as_bytes(std::span(rgb.pixels)));
  const layout::UndistortPush push{
      .color_size = {std::uint32_t(r.color.width), std::uint32_t(r.color.height), std::uint32_t(channels), 0u},
      .output_size = {std::uint32_t(pinhole_pixels), std::uint32_t(out_bytes), 0u, 0u}};
  gpu::CommandStream& s = r.stream;
  s.begin();
  s.begin_region("undistort colour");
  s.copy(r.color_upload, r.color_bytes, word_bytes(rgb.pixels.size()));
  s.barrier(gpu::Stage::transfer, gpu::Stage::compute);
  s.dispatch(r.undistort, r.set, push, r.groups);
  s.barrier(gpu::Stage::compute, gpu::Stage::transfer);
  s.copy(r.undistorted, r.undistorted_readback, word_bytes(out_bytes));
  s.end_region();
  s.submit_and_wait();
  io::ColorImage out{r.pinhole.width, r.pinhole.height, rgb.channels, std::vector<std::uint8_t>(out_bytes)};
  r.undistorted_readback.download(std::as_writable_bytes(std::span(out.pixels)));
  return out;
}

}  // namespace vkloco::mask
