#include "vkloco/mask/gpu_depth_rectifier.hpp"

#include <array>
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
using gpu::Stage;

// Hole-filling passes per submission. The reference repeats passes until one fills
// nothing; a pass that fills nothing leaves the image as it is (and, its candidate list
// then empty, costs two empty dispatches), so running more than it does gives its result,
// and the host submits another batch only while the batch's last pass still filled a
// pixel. The Azure Kinect's WFOV depth into the 640x360 pinhole needs tens of passes where
// the splat lattice runs at an angle to the pixel grid (88 on the wall of
// vkloco-bench-mask, 51 with noise and missing pixels). Even, so that every batch starts
// from the same candidate list.
constexpr int kPassesPerBatch = 16;
// Enough for any hole pattern of a 4K image, so that a driver bug cannot hang the loop.
constexpr int kMaxBatches = 1024;

layout::dvec4 row_of(const Eigen::Matrix3d& m, int row) { return {m(row, 0), m(row, 1), m(row, 2), 0.0}; }

// Pass l reads candidate list l % 2 and its apply step writes the other; the first pass of
// the first batch looks at every pixel instead.
void record_fill_passes(gpu::CommandStream& s, const gpu::Pipeline& evaluate, const gpu::Pipeline& apply,
                        const std::array<gpu::DescriptorSet, 2>& evaluate_sets,
                        const std::array<gpu::DescriptorSet, 2>& apply_sets, std::uint32_t groups,
                        bool first_looks_at_every_pixel) {
  for (int pass = 0; pass < kPassesPerBatch; ++pass) {
    const auto list = std::uint32_t(pass % 2);
    const layout::FillPush push{
        .pass = {std::uint32_t(pass), list, pass == 0 && first_looks_at_every_pixel ? 1u : 0u, 0u}};
    s.barrier(Stage::compute, Stage::compute);
    s.dispatch(evaluate, evaluate_sets[list], push, groups);
    s.barrier(Stage::compute, Stage::compute);
    s.dispatch(apply, apply_sets[list], push, groups);
  }
}

}  // namespace

struct GpuDepthRectifier::Resources {
  camera::Intrinsics pinhole;
  int depth_width;
  int depth_height;
  std::size_t depth_pixels;
  std::size_t pinhole_pixels;
  gpu::Pipeline splat;
  gpu::Pipeline resolve;
  gpu::Pipeline evaluate;
  gpu::Pipeline apply;
  gpu::DescriptorSet splat_set;
  gpu::DescriptorSet resolve_set;
  std::array<gpu::DescriptorSet, 2> evaluate_sets;  // by the candidate list read
  std::array<gpu::DescriptorSet, 2> apply_sets;
  gpu::Buffer params;
  gpu::Buffer rays;
  gpu::Buffer depth_upload;
  gpu::Buffer depth;
  gpu::Buffer z_bits;
  gpu::Buffer rectified;  // the splat, then filled in place pass by pass
  std::array<gpu::Buffer, 2> candidates;
  gpu::Buffer list_counts;
  gpu::Buffer fills;
  gpu::Buffer listed;
  gpu::Buffer fill_counts;
  gpu::Buffer fill_counts_readback;
  gpu::Buffer result_readback;
  gpu::CommandStream first_batch;  // upload, splat, resolve and the first passes
  gpu::CommandStream next_batch;   // more passes, from the first buffer
  int last_fill_passes = 0;
};

GpuDepthRectifier::GpuDepthRectifier(std::unique_ptr<Resources> resources) : resources_(std::move(resources)) {}
GpuDepthRectifier::~GpuDepthRectifier() = default;
GpuDepthRectifier::GpuDepthRectifier(GpuDepthRectifier&&) noexcept = default;
GpuDepthRectifier& GpuDepthRectifier::operator=(GpuDepthRectifier&&) noexcept = default;

const camera::Intrinsics& GpuDepthRectifier::pinhole() const { return resources_->pinhole; }
int GpuDepthRectifier::last_fill_passes() const { return resources_->last_fill_passes; }

GpuDepthRectifier GpuDepthRectifier::create(const gpu::Context& context, const camera::RayTable& depth_rays,
                                            const camera::Intrinsics& color, const Eigen::Isometry3d& color_T_depth,
                                            int width, int height, const RectifyOptions& options) {
  if (!(options.hole_fill_relative_tolerance >= 0.0)) {
    throw Error("GPU depth rectification: hole_fill_relative_tolerance must be >= 0, got " +
                std::to_string(options.hole_fill_relative_tolerance));
  }
  const camera::Intrinsics pinhole = undistorted_pinhole(color, width, height);
  if (!context.device().shader_float64) {
    throw Error("GPU depth rectification needs 64-bit floats in shaders (Vulkan shaderFloat64) to reproduce "
                "the CPU reference's double arithmetic; the device " + context.device().name + " has none");
  }
  const std::size_t depth_pixels = std::size_t(depth_rays.width()) * std::size_t(depth_rays.height());
  const std::size_t pinhole_pixels = std::size_t(width) * std::size_t(height);
  const Eigen::Matrix3d rotation = color_T_depth.linear();
  const Eigen::Vector3d t = color_T_depth.translation();
  const layout::RectifyParams params{
      .rotation_rows = {row_of(rotation, 0), row_of(rotation, 1), row_of(rotation, 2)},
      .translation = {t.x(), t.y(), t.z(), 0.0},
      .pinhole = {pinhole.fx, pinhole.fy, pinhole.cx, pinhole.cy},
      .options = {options.hole_fill_relative_tolerance, 0.0, 0.0, 0.0},
      .sizes = {std::uint32_t(depth_rays.width()), std::uint32_t(depth_rays.height()), std::uint32_t(width),
                std::uint32_t(height)}};

  const auto buffer = [&](std::size_t bytes, BufferKind kind) { return gpu::Buffer::create(context, bytes, kind); };
  const auto pipeline = [&](const char* shader, std::vector<BindingType> bindings, std::uint32_t push_bytes) {
    return gpu::Pipeline::create_compute(
        context, {.shader = shader, .bindings = std::move(bindings), .push_constant_bytes = push_bytes});
  };
  constexpr auto U = BindingType::uniform_buffer;
  constexpr auto S = BindingType::storage_buffer;
  gpu::Pipeline splat = pipeline("mask/rectify_splat.comp", {U, S, S, S}, 0);
  gpu::Pipeline resolve = pipeline("mask/rectify_resolve.comp", {S, S}, sizeof(layout::uvec4));
  gpu::Pipeline evaluate = pipeline("mask/rectify_fill_evaluate.comp", {U, S, S, S, S, S, S}, sizeof(layout::FillPush));
  gpu::Pipeline apply = pipeline("mask/rectify_fill_apply.comp", {U, S, S, S, S, S, S}, sizeof(layout::FillPush));
  gpu::DescriptorSet splat_set = gpu::DescriptorSet::create(context, splat);
  gpu::DescriptorSet resolve_set = gpu::DescriptorSet::create(context, resolve);
  std::array<gpu::DescriptorSet, 2> evaluate_sets{gpu::DescriptorSet::create(context, evaluate),
                                                  gpu::DescriptorSet::create(context, evaluate)};
  std::array<gpu::DescriptorSet, 2> apply_sets{gpu::DescriptorSet::create(context, apply),
                                               gpu::DescriptorSet::create(context, apply)};
  auto r = std::unique_ptr<Resources>(new Resources{
      .pinhole = pinhole,
      .depth_width = depth_rays.width(),
      .depth_height = depth_rays.height(),
      .depth_pixels = depth_pixels,
      .pinhole_pixels = pinhole_pixels,
      .splat = std::move(splat),
      .resolve = std::move(resolve),
      .evaluate = std::move(evaluate),
      .apply = std::move(apply),
      .splat_set = std::move(splat_set),
      .resolve_set = std::move(resolve_set),
      .evaluate_sets = std::move(evaluate_sets),
      .apply_sets = std::move(apply_sets),
      .params = buffer(sizeof(layout::RectifyParams), BufferKind::device),
      .rays = buffer(depth_pixels * sizeof(Eigen::Vector2f), BufferKind::device),
      .depth_upload = buffer(depth_pixels * sizeof(float), BufferKind::upload),
      .depth = buffer(depth_pixels * sizeof(float), BufferKind::device),
      .z_bits = buffer(pinhole_pixels * sizeof(std::uint32_t), BufferKind::device),
      .rectified = buffer(pinhole_pixels * sizeof(float), BufferKind::device),
      .candidates = {buffer(pinhole_pixels * sizeof(std::uint32_t), BufferKind::device),
                     buffer(pinhole_pixels * sizeof(std::uint32_t), BufferKind::device)},
      .list_counts = buffer(2 * sizeof(std::uint32_t), BufferKind::device),
      .fills = buffer(pinhole_pixels * 2 * sizeof(std::uint32_t), BufferKind::device),
      .listed = buffer(pinhole_pixels * sizeof(std::uint32_t), BufferKind::device),
      .fill_counts = buffer(kPassesPerBatch * sizeof(std::uint32_t), BufferKind::device),
      .fill_counts_readback = buffer(kPassesPerBatch * sizeof(std::uint32_t), BufferKind::readback),
      .result_readback = buffer(pinhole_pixels * sizeof(float), BufferKind::readback),
      .first_batch = gpu::CommandStream::create(context),
      .next_batch = gpu::CommandStream::create(context)});
  r->params.upload_span(std::span<const layout::RectifyParams>(&params, 1));
  const std::vector<Eigen::Vector2f> rays = camera::to_gpu_rays(depth_rays);
  r->rays.upload_span(std::span<const Eigen::Vector2f>(rays));
  r->splat_set.bind(0, r->params).bind(1, r->rays).bind(2, r->depth).bind(3, r->z_bits);
  r->resolve_set.bind(0, r->z_bits).bind(1, r->rectified);
  for (std::size_t list = 0; list < 2; ++list) {
    r->evaluate_sets[list].bind(0, r->params).bind(1, r->rectified).bind(2, r->candidates[list]);
    r->apply_sets[list].bind(0, r->params).bind(1, r->rectified).bind(2, r->candidates[1 - list]);
    for (gpu::DescriptorSet* set : {&r->evaluate_sets[list], &r->apply_sets[list]}) {
      set->bind(3, r->list_counts).bind(4, r->fills).bind(5, r->fill_counts).bind(6, r->listed);
    }
  }

  const std::uint32_t depth_groups = context.grid_stride_groups(std::uint32_t(depth_pixels));
  const std::uint32_t pinhole_groups = context.grid_stride_groups(std::uint32_t(pinhole_pixels));
  const auto record_readback = [&](gpu::CommandStream& s) {
    s.barrier(Stage::compute, Stage::transfer);
    s.copy(r->rectified, r->result_readback, r->result_readback.size_bytes());
    s.copy(r->fill_counts, r->fill_counts_readback, r->fill_counts_readback.size_bytes());
    s.end_region();
    s.end();
  };
  gpu::CommandStream& first = r->first_batch;
  // Recorded once here: a profile holds these regions when it started before create().
  first.begin();
  first.begin_region("rectify depth");
  first.copy(r->depth_upload, r->depth, r->depth.size_bytes());
  first.fill(r->z_bits, RECTIFY_EMPTY_Z);
  first.fill(r->fill_counts, 0u);
  first.fill(r->list_counts, 0u);
  first.fill(r->listed, 0u);
  first.barrier(Stage::transfer, Stage::compute);
  first.dispatch(r->splat, r->splat_set, {}, depth_groups);
  first.barrier(Stage::compute, Stage::compute);
  const layout::uvec4 size{std::uint32_t(width), std::uint32_t(height), 0u, 0u};
  first.dispatch(r->resolve, r->resolve_set, size, pinhole_groups);
  record_fill_passes(first, r->evaluate, r->apply, r->evaluate_sets, r->apply_sets, pinhole_groups, true);
  record_readback(first);
  gpu::CommandStream& next = r->next_batch;
  next.begin();
  next.begin_region("rectify depth, more fill passes");
  next.fill(r->fill_counts, 0u);
  next.barrier(Stage::transfer, Stage::compute);
  record_fill_passes(next, r->evaluate, r->apply, r->evaluate_sets, r->apply_sets, pinhole_groups, false);
  record_readback(next);
  return GpuDepthRectifier(std::move(r));
}

RectifiedDepth GpuDepthRectifier::rectify(std::span<const float> depth_m) {
  Resources& r = *resources_;
  if (depth_m.size() != r.depth_pixels) {
    throw Error("GPU depth rectification: the depth image has " + std::to_string(depth_m.size()) +
                " pixels, the depth camera " + std::to_string(r.depth_width) + "x" +
                std::to_string(r.depth_height) + " = " + std::to_string(r.depth_pixels));
  }
  r.depth_upload.upload_span(depth_m);
  std::array<std::uint32_t, kPassesPerBatch> counts{};
  r.first_batch.submit_and_wait();
  r.fill_counts_readback.download_span(std::span<std::uint32_t>(counts));
  int batches = 1;
  while (counts.back() != 0) {
    if (batches == kMaxBatches) {
      throw Error("GPU depth rectification: the hole fill still filled pixels after " +
                  std::to_string(kMaxBatches * kPassesPerBatch) + " passes");
    }
    r.next_batch.submit_and_wait();
    r.fill_counts_readback.download_span(std::span<std::uint32_t>(counts));
    ++batches;
  }
  int last_batch_passes = 1;
  while (counts[std::size_t(last_batch_passes - 1)] != 0) ++last_batch_passes;
  r.last_fill_passes = (batches - 1) * kPassesPerBatch + last_batch_passes;
  RectifiedDepth out{.pinhole = r.pinhole, .depth_m = std::vector<float>(r.pinhole_pixels)};
  r.result_readback.download_span(std::span<float>(out.depth_m));
  return out;
}

}  // namespace vkloco::mask
