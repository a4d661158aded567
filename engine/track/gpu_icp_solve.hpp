#pragma once
// The GPU's solve of one object's ICP steps (shaders/include/icp_solve.glsl), for a frame
// recorded as one submission: after each step, the 6x6 system of its sums is solved, the
// guess updated and the early stop decided on the GPU, which then sets the workgroups of
// the object's next step (none once it has stopped or failed). The host writes the
// frame's constants before the submission and reads the correction back after it.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "gpu_icp.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/pipeline.hpp"

namespace vkloco::track {

// The solve's arithmetic: double needs the device's shaderFloat64.
enum class SolvePrecision { float32, float64 };

class IcpSolveKernel {
 public:
  // Throws vkloco::Error for float64 on a device without shaderFloat64.
  static IcpSolveKernel create(const gpu::Context& context, SolvePrecision precision);
  const gpu::Pipeline& pipeline() const { return pipeline_; }
  SolvePrecision precision() const { return precision_; }

 private:
  IcpSolveKernel(gpu::Pipeline pipeline, SolvePrecision precision)
      : pipeline_(std::move(pipeline)), precision_(precision) {}
  gpu::Pipeline pipeline_;
  SolvePrecision precision_;
};

// What the GPU's solve needs of a frame: where the early stop lies and how the robust
// scale's lower bound follows the steps (TrackerOptions, tracker.cpp).
struct SolveFrame {
  Eigen::Vector3d centre_c = Eigen::Vector3d::Zero();  // the model's centre at the rendered pose
  double radius_m = 0.0;
  double stop_translation_m = 0.0;  // at level 0; times 2^level at coarser levels
  double stop_rotation_rad = 0.0;
  double robust_min_scale_m = 0.0;
  double scale_per_step_motion = 0.0;
  bool active = false;
};

class GpuIcpSolve {
 public:
  static GpuIcpSolve create(const gpu::Context& context, const IcpSolveKernel& kernel, const GpuIcp& icp);

  // Before the submission: the correction starts at the identity, and every level's
  // steps and the final evaluation run (none for an inactive object) until a solve stops
  // them. The GpuIcp's set_frame() and set_step() must have set the first step.
  void begin_frame(const SolveFrame& frame);
  // Records, after a step at `level` (and a barrier), its solve. The caller's barrier to
  // Stage::compute | Stage::indirect must follow.
  void record(gpu::CommandStream& stream, int level) const;
  // The arguments the GpuIcp's indirect record() takes for a step at `level`, and for
  // the final evaluation.
  const gpu::Buffer& args() const { return args_; }
  std::size_t args_offset(int level) const;
  std::size_t evaluation_args_offset() const { return args_offset(levels_); }

  // After the submission: the frame's correction (rendered camera into captured), the
  // steps solved and whether one failed.
  Eigen::Isometry3d correction() const;
  struct Outcome {
    int solves = 0;
    bool failed = false;
  };
  Outcome outcome() const;

 private:
  GpuIcpSolve(IcpSolveKernel kernel, gpu::Buffer state, gpu::Buffer pose, gpu::Buffer frame, gpu::Buffer args,
              gpu::DescriptorSet set, std::uint32_t result_offset, std::vector<std::uint32_t> level_groups)
      : kernel_(std::move(kernel)), state_(std::move(state)), pose_(std::move(pose)), frame_(std::move(frame)),
        args_(std::move(args)), set_(std::move(set)), result_offset_(result_offset),
        level_groups_(std::move(level_groups)), levels_(int(level_groups_.size())) {}
  IcpSolveKernel kernel_;
  gpu::Buffer state_;  // the GpuIcp's
  gpu::Buffer pose_;   // upload: 12 reals, the rows of [R | t]
  gpu::Buffer frame_;  // upload: IcpSolveFrame
  gpu::Buffer args_;   // upload: ICP_SOLVE_ARGS_UINTS per level and the evaluation's
  gpu::DescriptorSet set_;
  std::uint32_t result_offset_;
  std::vector<std::uint32_t> level_groups_;  // GpuIcp::groups() per level
  int levels_;
};

}  // namespace vkloco::track
