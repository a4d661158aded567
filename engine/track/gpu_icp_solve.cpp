#include "gpu_icp_solve.hpp"

#include <array>
#include <vector>

#include "track_layout.h"
#include "vkloco/error.hpp"

namespace vkloco::track {
namespace {

namespace layout = vkloco::shader_layout;

template <class Real>
void upload_identity(const gpu::Buffer& pose) {
  const std::array<Real, 12> identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  pose.upload_span(std::span<const Real>(identity));
}

template <class Real>
Eigen::Isometry3d download_pose(const gpu::Buffer& pose) {
  std::array<Real, 12> rows{};
  pose.download_span(std::span<Real>(rows));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) T.matrix()(i, j) = double(rows[std::size_t(4 * i + j)]);
  }
  return T;
}

std::size_t real_bytes(SolvePrecision precision) {
  return precision == SolvePrecision::float64 ? sizeof(double) : sizeof(float);
}

}  // namespace

IcpSolveKernel IcpSolveKernel::create(const gpu::Context& context, SolvePrecision precision) {
  if (precision == SolvePrecision::float64 && !context.device().shader_float64) {
    throw Error("the ICP solve in double needs shaderFloat64, which the device " + context.device().name +
                " does not have");
  }
  using gpu::BindingType;
  gpu::Pipeline pipeline = gpu::Pipeline::create_compute(
      context, {.shader = precision == SolvePrecision::float64 ? "track/icp_solve_f64.comp" : "track/icp_solve_f32.comp",
                .bindings = {BindingType::storage_buffer, BindingType::storage_buffer, BindingType::storage_buffer,
                             BindingType::storage_buffer, BindingType::storage_buffer},
                .push_constant_bytes = sizeof(layout::IcpSolvePush)});
  return IcpSolveKernel(std::move(pipeline), precision);
}

GpuIcpSolve GpuIcpSolve::create(const gpu::Context& context, const IcpSolveKernel& kernel, const GpuIcp& icp) {
  gpu::Buffer pose = gpu::Buffer::create(context, 12 * real_bytes(kernel.precision()), gpu::BufferKind::upload);
  gpu::Buffer frame = gpu::Buffer::create(context, sizeof(layout::IcpSolveFrame), gpu::BufferKind::upload);
  const std::size_t sets = std::size_t(icp.levels()) + 1;
  gpu::Buffer args = gpu::Buffer::create(context, sets * ICP_SOLVE_ARGS_UINTS * sizeof(std::uint32_t),
                                         gpu::BufferKind::upload);
  std::vector<std::uint32_t> level_groups;
  for (int l = 0; l < icp.levels(); ++l) level_groups.push_back(icp.groups(l));
  gpu::DescriptorSet set = gpu::DescriptorSet::create(context, kernel.pipeline());
  set.bind(0, icp.results()).bind(1, icp.state()).bind(2, pose).bind(3, frame).bind(4, args);
  return GpuIcpSolve(kernel, icp.state(), std::move(pose), std::move(frame), std::move(args), std::move(set),
                     icp.result_offset(), std::move(level_groups));
}

void GpuIcpSolve::begin_frame(const SolveFrame& f) {
  if (kernel_.precision() == SolvePrecision::float64) {
    upload_identity<double>(pose_);
  } else {
    upload_identity<float>(pose_);
  }
  const layout::IcpSolveFrame frame{
      .centre_radius = {float(f.centre_c.x()), float(f.centre_c.y()), float(f.centre_c.z()), float(f.radius_m)},
      .stop_scale = {float(f.stop_translation_m), float(f.stop_rotation_rad), float(f.robust_min_scale_m),
                     float(f.scale_per_step_motion)},
      .flags = {f.active ? 1u : 0u, 0u, 0u, 0u}};
  frame_.upload(std::as_bytes(std::span(&frame, 1)));
  // Per level: its wide kernels, its single-workgroup kernels, its solve; then the final
  // evaluation's, which has no solve.
  const std::uint32_t on = f.active ? 1u : 0u;
  std::vector<std::uint32_t> args;
  for (int l = 0; l <= levels_; ++l) {
    const bool evaluation = l == levels_;
    const std::uint32_t groups = level_groups_[evaluation ? 0 : std::size_t(l)];
    args.insert(args.end(), {on * groups, 1u, 1u, on, 1u, 1u, evaluation ? 0u : on, 1u, 1u});
  }
  args_.upload_span(std::span<const std::uint32_t>(args));
}

std::size_t GpuIcpSolve::args_offset(int level) const {
  return std::size_t(level) * ICP_SOLVE_ARGS_UINTS * sizeof(std::uint32_t);
}

void GpuIcpSolve::record(gpu::CommandStream& stream, int level) const {
  const layout::IcpSolvePush push{
      .step = {std::uint32_t(level), std::uint32_t(levels_ + 1), result_offset_, 0u}};
  // The third command of the level's arguments: whether this solve runs.
  stream.dispatch_indirect(kernel_.pipeline(), set_, push, args_, args_offset(level) + 6 * sizeof(std::uint32_t));
}

Eigen::Isometry3d GpuIcpSolve::correction() const {
  return kernel_.precision() == SolvePrecision::float64 ? download_pose<double>(pose_) : download_pose<float>(pose_);
}

GpuIcpSolve::Outcome GpuIcpSolve::outcome() const {
  layout::IcpState state{};
  state_.download(std::as_writable_bytes(std::span(&state, 1)));
  return {.solves = int(state.solves.x), .failed = state.solves.y != 0u};
}

}  // namespace vkloco::track
