#include "vkloco/mask/gpu_object_mask.hpp"

#include <algorithm>
#include <cstddef>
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

constexpr std::uint32_t kWorkgroupSize = 256;  // local_size_x of shaders/mask/object_mask_*.comp

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

}  // namespace

struct GpuObjectMask::Resources {
  gpu::Context context;
  int width;
  int height;
  std::uint32_t groups;
  gpu::Pipeline rows;
  gpu::Pipeline disc;
  gpu::DescriptorSet rows_set;
  gpu::DescriptorSet disc_set;
  gpu::Buffer ids_upload;
  gpu::Buffer ids;
  gpu::Buffer only_ids;  // host-written: a handful of ids, read in place
  gpu::Buffer row_distance;
  gpu::Buffer mask;
  gpu::Buffer mask_readback;
  gpu::Buffer depth_upload;
  gpu::Buffer depth;
  gpu::Buffer depth_readback;
  gpu::CommandStream stream;
};

GpuObjectMask::GpuObjectMask(std::unique_ptr<Resources> resources) : resources_(std::move(resources)) {}
GpuObjectMask::~GpuObjectMask() = default;
GpuObjectMask::GpuObjectMask(GpuObjectMask&&) noexcept = default;
GpuObjectMask& GpuObjectMask::operator=(GpuObjectMask&&) noexcept = default;

int GpuObjectMask::width() const { return resources_->width; }
int GpuObjectMask::height() const { return resources_->height; }

GpuObjectMask GpuObjectMask::create(const gpu::Context& context, int width, int height) {
  if (width <= 0 || height <= 0) {
    throw Error("GPU object mask: the image size must be positive, got " + size_text(width, height));
  }
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  const std::size_t words = pixels * sizeof(std::uint32_t);
  const auto push_bytes = std::uint32_t(sizeof(layout::ObjectMaskPush));
  gpu::Pipeline rows = gpu::Pipeline::create_compute(
      context, {.shader = "mask/object_mask_rows.comp",
                .bindings = {BindingType::storage_buffer, BindingType::storage_buffer, BindingType::storage_buffer},
                .push_constant_bytes = push_bytes});
  gpu::Pipeline disc = gpu::Pipeline::create_compute(
      context, {.shader = "mask/object_mask_disc.comp",
                .bindings = {BindingType::storage_buffer, BindingType::storage_buffer, BindingType::storage_buffer},
                .push_constant_bytes = push_bytes});
  gpu::DescriptorSet rows_set = gpu::DescriptorSet::create(context, rows);
  gpu::DescriptorSet disc_set = gpu::DescriptorSet::create(context, disc);
  auto r = std::unique_ptr<Resources>(new Resources{
      .context = context,
      .width = width,
      .height = height,
      .groups = context.grid_stride_groups(std::uint32_t(pixels)),
      .rows = std::move(rows),
      .disc = std::move(disc),
      .rows_set = std::move(rows_set),
      .disc_set = std::move(disc_set),
      .ids_upload = gpu::Buffer::create(context, words, BufferKind::upload),
      .ids = gpu::Buffer::create(context, words, BufferKind::device),
      .only_ids = gpu::Buffer::create(context, 16 * sizeof(std::uint32_t), BufferKind::upload),
      .row_distance = gpu::Buffer::create(context, words, BufferKind::device),
      .mask = gpu::Buffer::create(context, words, BufferKind::device),
      .mask_readback = gpu::Buffer::create(context, words, BufferKind::readback),
      .depth_upload = gpu::Buffer::create(context, pixels * sizeof(float), BufferKind::upload),
      .depth = gpu::Buffer::create(context, pixels * sizeof(float), BufferKind::device),
      .depth_readback = gpu::Buffer::create(context, pixels * sizeof(float), BufferKind::readback),
      .stream = gpu::CommandStream::create(context)});
  r->rows_set.bind(0, r->ids).bind(1, r->only_ids).bind(2, r->row_distance);
  r->disc_set.bind(0, r->row_distance).bind(1, r->mask).bind(2, r->depth);
  return GpuObjectMask(std::move(r));
}

Mask GpuObjectMask::compute(std::span<const std::uint32_t> object_ids, int margin_px,
                            std::span<const std::uint32_t> only_ids) {
  return run(object_ids, margin_px, only_ids, {}, false);
}

Mask GpuObjectMask::apply(std::span<const std::uint32_t> object_ids, int margin_px,
                          std::span<const std::uint32_t> only_ids, std::span<float> depth_m) {
  return run(object_ids, margin_px, only_ids, depth_m, true);
}

Mask GpuObjectMask::run(std::span<const std::uint32_t> object_ids, int margin_px,
                        std::span<const std::uint32_t> only_ids, std::span<float> depth_m, bool zero_depth) {
  Resources& r = *resources_;
  const std::size_t pixels = std::size_t(r.width) * std::size_t(r.height);
  if (object_ids.size() != pixels) {
    throw Error("GPU object mask: the id image must have " + size_text(r.width, r.height) + " = " +
                std::to_string(pixels) + " pixels, got " + std::to_string(object_ids.size()));
  }
  if (margin_px < 0) throw Error("GPU object mask: margin_px must be >= 0, got " + std::to_string(margin_px));
  if (zero_depth && depth_m.size() != pixels) {
    throw Error("GPU object mask: the depth has " + std::to_string(depth_m.size()) + " pixels, the mask " +
                size_text(r.width, r.height) + " = " + std::to_string(pixels));
  }
  // No two pixels are farther apart than width + height, so a larger margin masks what
  // this one does; the bound keeps the kernels' loops and margin^2 small.
  const int margin = std::min(margin_px, r.width + r.height);
  if (only_ids.size() * sizeof(std::uint32_t) > r.only_ids.size_bytes()) {
    r.only_ids = gpu::Buffer::create(r.context, only_ids.size() * sizeof(std::uint32_t), BufferKind::upload);
    r.rows_set.bind(1, r.only_ids);
  }
  r.ids_upload.upload_span(object_ids);
  r.only_ids.upload_span(only_ids);
  if (zero_depth) r.depth_upload.upload_span(std::span<const float>(depth_m));

  const layout::ObjectMaskPush push{
      .size_margin_ids = {std::uint32_t(r.width), std::uint32_t(r.height), std::uint32_t(margin),
                          std::uint32_t(only_ids.size())},
      .flags = {zero_depth ? 1u : 0u, 0u, 0u, 0u}};
  gpu::CommandStream& s = r.stream;
  s.begin();
  s.begin_region(zero_depth ? "mask and apply" : "mask");
  s.copy(r.ids_upload, r.ids, r.ids.size_bytes());
  if (zero_depth) s.copy(r.depth_upload, r.depth, r.depth.size_bytes());
  s.barrier(gpu::Stage::transfer, gpu::Stage::compute);
  s.dispatch(r.rows, r.rows_set, push, (std::uint32_t(r.height) + kWorkgroupSize - 1) / kWorkgroupSize);
  s.barrier(gpu::Stage::compute, gpu::Stage::compute);
  s.dispatch(r.disc, r.disc_set, push, r.groups);
  s.barrier(gpu::Stage::compute, gpu::Stage::transfer);
  s.copy(r.mask, r.mask_readback, r.mask.size_bytes());
  if (zero_depth) s.copy(r.depth, r.depth_readback, r.depth.size_bytes());
  s.end_region();
  s.submit_and_wait();

  std::vector<std::uint32_t> flags(pixels);
  r.mask_readback.download_span(std::span<std::uint32_t>(flags));
  Mask mask{r.width, r.height, std::vector<std::uint8_t>(pixels)};
  std::transform(flags.begin(), flags.end(), mask.pixels.begin(),
                 [](std::uint32_t flag) { return std::uint8_t(flag != 0u ? 1 : 0); });
  if (zero_depth) r.depth_readback.download_span(depth_m);
  return mask;
}

}  // namespace vkloco::mask
