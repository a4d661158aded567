#include "gpu_icp.hpp"

#include <algorithm>
#include <cmath>

#include "track_layout.h"
#include "vkloco/render/gpu_layout.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"

namespace vkloco::track {
namespace {

namespace layout = vkloco::shader_layout;

// The kernels' workgroup size (REDUCTION_WORKGROUP_SIZE), which Context::grid_stride_groups
// counts in.
constexpr std::uint32_t kWorkgroupSize = 256;

float robust_code(RobustKernel kernel) {
  switch (kernel) {
    case RobustKernel::none: return ICP_ROBUST_NONE;
    case RobustKernel::huber: return ICP_ROBUST_HUBER;
    case RobustKernel::tukey: return ICP_ROBUST_TUKEY;
  }
  return ICP_ROBUST_NONE;
}

}  // namespace

IcpKernels IcpKernels::create(const gpu::Context& context) {
  using gpu::BindingType;
  // Bindings 0-6 of the step's first and third kernels (icp_association.glsl).
  const std::vector<BindingType> association = {BindingType::storage_buffer, BindingType::storage_buffer,
                                                BindingType::storage_buffer, BindingType::storage_buffer,
                                                BindingType::storage_buffer, BindingType::storage_buffer,
                                                BindingType::storage_buffer};
  std::vector<BindingType> residuals = association, associate = association;
  residuals.push_back(BindingType::storage_buffer);
  associate.insert(associate.end(), {BindingType::storage_buffer, BindingType::storage_buffer});
  return IcpKernels(
      gpu::Pipeline::create_compute(
          context, {.shader = "track/compact_model_points.comp",
                    .bindings = {BindingType::storage_buffer, BindingType::storage_buffer,
                                 BindingType::storage_buffer, BindingType::storage_buffer,
                                 BindingType::storage_buffer, BindingType::storage_buffer},
                    .push_constant_bytes = sizeof(layout::CompactPush)}),
      gpu::Pipeline::create_compute(
          context, {.shader = "gpu/reduce_sum_final.comp",
                    .bindings = {BindingType::storage_buffer, BindingType::storage_buffer},
                    .push_constant_bytes = sizeof(std::uint32_t)}),
      gpu::Pipeline::create_compute(context, {.shader = "track/icp_residuals.comp", .bindings = residuals}),
      gpu::Pipeline::create_compute(
          context, {.shader = "track/icp_scale.comp",
                    .bindings = {BindingType::storage_buffer, BindingType::storage_buffer, BindingType::storage_buffer,
                                 BindingType::storage_buffer}}),
      gpu::Pipeline::create_compute(context, {.shader = "track/icp_associate.comp", .bindings = associate}),
      gpu::Pipeline::create_compute(
          context, {.shader = "track/icp_reduce.comp",
                    .bindings = {BindingType::storage_buffer, BindingType::storage_buffer, BindingType::storage_buffer},
                    .push_constant_bytes = sizeof(layout::ReducePush)}));
}

GpuIcp GpuIcp::create(const gpu::Context& context, const IcpKernels& kernels,
                      const CameraLevels& cameras, const GpuPyramid& model,
                      const GpuPyramid& captured, const gpu::Buffer& results,
                      std::uint32_t result_offset) {
  if ((result_offset + ICP_RESULT_FLOATS) * sizeof(float) > results.size_bytes()) {
    throw Error("ICP results buffer too small for offset " + std::to_string(result_offset));
  }
  StepBuffers step_buffers{
      .histogram = gpu::Buffer::create(context, ICP_HISTOGRAM_BINS * sizeof(std::uint32_t), gpu::BufferKind::device),
      .scale = gpu::Buffer::create(context, sizeof(layout::vec4), gpu::BufferKind::device),
      .state = gpu::Buffer::create(context, sizeof(layout::IcpState), gpu::BufferKind::upload)};
  // The scale kernel clears the histogram after each step; the first step needs it clear.
  const std::vector<std::uint32_t> zeros(ICP_HISTOGRAM_BINS, 0u);
  step_buffers.histogram.upload_span(std::span<const std::uint32_t>(zeros));
  std::vector<Level> levels;
  for (int l = 0; l < cameras.levels(); ++l) {
    const camera::Intrinsics& in = cameras.intrinsics(l);
    const auto pixels = std::uint32_t(in.width * in.height);
    const std::uint32_t groups = context.grid_stride_groups(pixels);
    // Every column holds at most its share of the level's pixels, rounded up.
    const std::uint32_t columns = groups * kWorkgroupSize;
    const std::size_t entries = std::size_t(columns) * ((pixels + columns - 1) / columns);
    Level level{
        .points = gpu::Buffer::create(context, entries * 2 * sizeof(layout::vec4), gpu::BufferKind::device),
        .point_counts = gpu::Buffer::create(context, columns * sizeof(std::uint32_t), gpu::BufferKind::device),
        .count_partials = gpu::Buffer::create(context, groups * sizeof(float), gpu::BufferKind::device),
        .params = gpu::Buffer::create(context, sizeof(layout::IcpParams), gpu::BufferKind::upload),
        .partials = gpu::Buffer::create(context, groups * ICP_SUMS * sizeof(float), gpu::BufferKind::device),
        .compact_set = gpu::DescriptorSet::create(context, kernels.compact()),
        .residuals_set = gpu::DescriptorSet::create(context, kernels.residuals()),
        .scale_set = gpu::DescriptorSet::create(context, kernels.scale()),
        .associate_set = gpu::DescriptorSet::create(context, kernels.associate()),
        .reduce_set = gpu::DescriptorSet::create(context, kernels.reduce()),
        .groups = groups,
        .camera = in};
    level.compact_set.bind(0, model.depth(l))
        .bind(1, cameras.gpu_rays(l))
        .bind(2, model.normals(l))
        .bind(3, level.points)
        .bind(4, level.point_counts)
        .bind(5, level.count_partials);
    for (gpu::DescriptorSet* set : {&level.residuals_set, &level.associate_set}) {
      set->bind(0, level.params)
          .bind(1, level.points)
          .bind(2, level.point_counts)
          .bind(3, captured.depth(l))
          .bind(4, cameras.gpu_rays(l))
          .bind(5, captured.normals(l))
          .bind(6, step_buffers.state);
    }
    level.residuals_set.bind(7, step_buffers.histogram);
    level.scale_set.bind(0, level.params).bind(1, step_buffers.histogram).bind(2, step_buffers.scale)
        .bind(3, step_buffers.state);
    level.associate_set.bind(7, level.partials).bind(8, step_buffers.scale);
    level.reduce_set.bind(0, level.partials).bind(1, results).bind(2, step_buffers.scale);
    levels.push_back(std::move(level));
  }
  gpu::Buffer model_pixels = gpu::Buffer::create(context, sizeof(float), gpu::BufferKind::readback);
  gpu::DescriptorSet count_set = gpu::DescriptorSet::create(context, kernels.count());
  count_set.bind(0, levels[0].count_partials).bind(1, model_pixels);
  GpuIcp icp(kernels, std::move(step_buffers), std::move(levels), results, result_offset, std::move(model_pixels),
             std::move(count_set));
  for (int l = 0; l < cameras.levels(); ++l) icp.set_frame(l, {}, {});
  icp.set_step(Eigen::Isometry3d::Identity(), 0.0, false);
  return icp;
}

void GpuIcp::record_model_points(gpu::CommandStream& stream, const PixelRect& rect) const {
  stream.barrier(gpu::Stage::compute, gpu::Stage::compute);
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const Level& level = levels_[l];
    const PixelRect r = level_rect(rect, int(l), level.camera.width, level.camera.height);
    const layout::CompactPush push{.size = {std::uint32_t(level.camera.width), std::uint32_t(level.camera.height), 0, 0},
                                   .rect = {r.x0, r.y0, std::max(r.x0, r.x1), std::max(r.y0, r.y1)}};
    stream.dispatch(kernels_.compact(), level.compact_set, push, level.groups);
  }
  stream.barrier(gpu::Stage::compute, gpu::Stage::compute);
  stream.dispatch(kernels_.count(), count_set_, levels_[0].groups, 1);
}

void GpuIcp::set_frame(int level, const PixelRect& captured_rect, const IcpOptions& options) {
  Level& l = levels_.at(std::size_t(level));
  const layout::IcpParams params{
      .camera = camera::to_gpu_params(l.camera),
      .gates = {float(options.delta_d_m), float(std::cos(options.delta_theta_rad)),
                float(options.robust_scale_m.value_or(0.0)), robust_code(options.robust)},
      .robust = {float(robust_kernel_factor(options.robust)), options.robust_scale_m ? 0.0f : 1.0f,
                 float(options.robust_min_kept), 0.0f},
      .noise = {float(noise_floor_factor(options)), float(options.depth_sigma_exponent),
                float(options.depth_sigma_at_1m_m / std::sqrt(2.0)), 0.0f},
      .captured_rect = {captured_rect.x0, captured_rect.y0, captured_rect.x1, captured_rect.y1},
      .size = {std::uint32_t(l.camera.width), std::uint32_t(l.camera.height), 0u, 0u}};
  l.params.upload(std::as_bytes(std::span(&params, 1)));
}

void GpuIcp::set_step(const Eigen::Isometry3d& model_to_captured, double robust_min_scale_m, bool active) {
  const layout::IcpState state{.model_to_captured = render::to_gpu_mat4(model_to_captured),
                               .step = {float(robust_min_scale_m), active ? 1.0f : 0.0f, 0.0f, 0.0f},
                               .solves = {0u, 0u, 0u, 0u}};
  step_buffers_.state.upload(std::as_bytes(std::span(&state, 1)));
}

void GpuIcp::record(gpu::CommandStream& stream, int level, const gpu::Buffer* args, std::size_t args_offset_bytes) const {
  const Level& l = levels_.at(std::size_t(level));
  const std::span<const std::byte> no_push;
  const layout::ReducePush push{.groups_offset = {l.groups, result_offset_, 0, 0}};
  const auto push_bytes = std::as_bytes(std::span(&push, 1));
  // The wide kernels' arguments, then the single-workgroup kernels' (icp_solve.glsl).
  const std::size_t wide_args = args_offset_bytes, single_args = args_offset_bytes + 3 * sizeof(std::uint32_t);
  const auto run = [&](const gpu::Pipeline& kernel, const gpu::DescriptorSet& set, std::span<const std::byte> bytes,
                       std::uint32_t groups, std::size_t args_offset) {
    if (args) {
      stream.dispatch_indirect(kernel, set, bytes, *args, args_offset);
    } else {
      stream.dispatch(kernel, set, bytes, groups);
    }
  };
  run(kernels_.residuals(), l.residuals_set, no_push, l.groups, wide_args);
  stream.barrier(gpu::Stage::compute, gpu::Stage::compute);
  run(kernels_.scale(), l.scale_set, no_push, 1, single_args);
  stream.barrier(gpu::Stage::compute, gpu::Stage::compute);
  run(kernels_.associate(), l.associate_set, no_push, l.groups, wide_args);
  stream.barrier(gpu::Stage::compute, gpu::Stage::compute);
  run(kernels_.reduce(), l.reduce_set, push_bytes, 1, single_args);
}

std::uint32_t GpuIcp::groups(int level) const { return levels_.at(std::size_t(level)).groups; }

int GpuIcp::model_pixels() const {
  float count = 0.0f;
  model_pixels_.download_span(std::span(&count, 1));
  return int(count);
}

IcpStep GpuIcp::step() const {
  std::array<float, ICP_RESULT_FLOATS> results{};
  results_.download_span(std::span<float>(results), result_offset_ * sizeof(float));
  IcpStep out;
  std::copy_n(results.begin(), ICP_SUMS, out.sums.begin());
  out.robust_scale_m = results[ICP_SUMS];
  return out;
}

}  // namespace vkloco::track
