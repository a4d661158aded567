#pragma once
// The GPU side of one object's ICP: per pyramid level the list of the model's pixels
// (gathered once per frame) and a parameter block the host writes, the step's state (the
// current guess, written by the host before each step or by the GPU's solve), and
// per step the histogram of the residuals and the robust scale taken from it, the
// association + first reduction pass, and the final pass that writes the object's 29 sums
// and the step's scale into a results buffer shared by all objects.

#include <vector>

#include "camera_levels.hpp"
#include "icp.hpp"
#include "pyramid.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/pipeline.hpp"

namespace vkloco::track {

class IcpKernels {
 public:
  static IcpKernels create(const gpu::Context& context);
  const gpu::Pipeline& compact() const { return compact_; }
  const gpu::Pipeline& count() const { return count_; }
  const gpu::Pipeline& residuals() const { return residuals_; }
  const gpu::Pipeline& scale() const { return scale_; }
  const gpu::Pipeline& associate() const { return associate_; }
  const gpu::Pipeline& reduce() const { return reduce_; }

 private:
  IcpKernels(gpu::Pipeline compact, gpu::Pipeline count, gpu::Pipeline residuals, gpu::Pipeline scale,
             gpu::Pipeline associate, gpu::Pipeline reduce)
      : compact_(std::move(compact)), count_(std::move(count)), residuals_(std::move(residuals)),
        scale_(std::move(scale)), associate_(std::move(associate)), reduce_(std::move(reduce)) {}
  gpu::Pipeline compact_;
  gpu::Pipeline count_;
  gpu::Pipeline residuals_;
  gpu::Pipeline scale_;
  gpu::Pipeline associate_;
  gpu::Pipeline reduce_;
};

class GpuIcp {
 public:
  // `results` (readback, ICP_RESULT_FLOATS per object) receives this object's sums and
  // robust scale at float offset `result_offset`.
  static GpuIcp create(const gpu::Context& context, const IcpKernels& kernels,
                       const CameraLevels& cameras, const GpuPyramid& model,
                       const GpuPyramid& captured, const gpu::Buffer& results,
                       std::uint32_t result_offset);

  // Records, after the model pyramid, the gathering of its pixels with a vertex and a
  // normal inside level_rect(rect, level) at every level into the lists that the steps
  // visit, and their count at level 0 (model_pixels()). Starts with a barrier after the
  // pyramid's compute work.
  void record_model_points(gpu::CommandStream& stream, const PixelRect& rect) const;

  // Sets what every step at `level` in this frame computes: the gathered model pixels,
  // matched to captured pixels in `captured_rect` (at that level) with `options`' gates,
  // robust kernel and noise model. Once a frame, before its first step.
  void set_frame(int level, const PixelRect& captured_rect, const IcpOptions& options);
  // Sets the state of the next step, at whichever level: the guess, the robust scale's
  // lower bound, and `active` (an inactive object's step adds nothing). The GPU's solve
  // (GpuIcpSolve) updates it between the steps of a frame in one submission.
  void set_step(const Eigen::Isometry3d& model_to_captured, double robust_min_scale_m, bool active);

  // Records the step at `level`: the residuals' histogram and the robust scale, the
  // association and the final reduction into the results. With `args`, the dispatches
  // take their workgroups from it at `args_offset_bytes`, as the GPU's solve sets them
  // (GpuIcpSolve::args).
  void record(gpu::CommandStream& stream, int level, const gpu::Buffer* args = nullptr,
              std::size_t args_offset_bytes = 0) const;

  // The workgroups of a step's wide kernels at `level`.
  std::uint32_t groups(int level) const;
  int levels() const { return int(levels_.size()); }
  // The step's state (IcpState, upload), which the GPU's solve updates.
  const gpu::Buffer& state() const { return step_buffers_.state; }
  // The results buffer and this object's offset in it, in floats.
  const gpu::Buffer& results() const { return results_; }
  std::uint32_t result_offset() const { return result_offset_; }

  // This object's sums and robust scale after the submission of a recorded step has
  // finished.
  IcpStep step() const;

  // The model's pixels with a vertex and a normal at level 0, after the submission of
  // record_model_points() has finished.
  int model_pixels() const;

 private:
  struct Level {
    gpu::Buffer points;          // the model pixels' (vertex, normal) pairs, one column per invocation
    gpu::Buffer point_counts;    // entries per column
    gpu::Buffer count_partials;  // per-workgroup entries
    gpu::Buffer params;          // upload: IcpParams, written by the host (set_frame)
    gpu::Buffer partials;        // per-workgroup sums
    gpu::DescriptorSet compact_set;
    gpu::DescriptorSet residuals_set;
    gpu::DescriptorSet scale_set;
    gpu::DescriptorSet associate_set;
    gpu::DescriptorSet reduce_set;
    std::uint32_t groups;        // of both the gathering and the steps: they share the columns
    camera::Intrinsics camera;
  };
  struct StepBuffers {
    gpu::Buffer histogram;  // the residuals' counts, cleared by the scale kernel
    gpu::Buffer scale;      // the step's robust scale (icp_scale.comp)
    gpu::Buffer state;      // upload: IcpState
  };
  GpuIcp(IcpKernels kernels, StepBuffers step_buffers, std::vector<Level> levels, gpu::Buffer results,
         std::uint32_t offset, gpu::Buffer model_pixels, gpu::DescriptorSet count_set)
      : kernels_(std::move(kernels)), step_buffers_(std::move(step_buffers)), levels_(std::move(levels)),
        results_(std::move(results)), result_offset_(offset), model_pixels_(std::move(model_pixels)),
        count_set_(std::move(count_set)) {}
  IcpKernels kernels_;
  StepBuffers step_buffers_;  // shared by the levels, whose steps never overlap
  std::vector<Level> levels_;
  gpu::Buffer results_;
  std::uint32_t result_offset_;
  gpu::Buffer model_pixels_;  // readback: one float, level 0
  gpu::DescriptorSet count_set_;
};

}  // namespace vkloco::track
