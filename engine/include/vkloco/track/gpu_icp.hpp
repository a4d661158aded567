#pragma once
// The GPU side of one object's ICP: per pyramid level a parameter block the host rewrites
// before each step, the association + first reduction pass, and the final pass that
// writes the object's 29 sums into a results buffer shared by all objects.

#include <vector>

#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/pipeline.hpp"
#include "vkloco/track/camera_levels.hpp"
#include "vkloco/track/icp.hpp"
#include "vkloco/track/pyramid.hpp"

namespace vkloco::track {

class IcpKernels {
 public:
  static IcpKernels create(const gpu::Context& context);
  const gpu::Pipeline& associate() const { return associate_; }
  const gpu::Pipeline& reduce() const { return reduce_; }

 private:
  IcpKernels(gpu::Pipeline associate, gpu::Pipeline reduce)
      : associate_(std::move(associate)), reduce_(std::move(reduce)) {}
  gpu::Pipeline associate_;
  gpu::Pipeline reduce_;
};

class GpuIcp {
 public:
  // `results` (readback, 29 floats per object) receives this object's sums at float
  // offset `result_offset`.
  static GpuIcp create(const gpu::Context& context, const IcpKernels& kernels,
                       const CameraLevels& cameras, const GpuPyramid& model,
                       const GpuPyramid& captured, const gpu::Buffer& results,
                       std::uint32_t result_offset);

  // Sets what the next step at `level` computes: model pixels in `rect`, matched to
  // captured pixels in `captured_rect` (both at that level); an inactive object's step
  // adds nothing.
  void set_step(int level, const Eigen::Isometry3d& model_to_captured, const PixelRect& rect,
                const PixelRect& captured_rect, const IcpOptions& options, bool active);

  // Records the step at `level`: association and the final reduction into the results.
  void record(gpu::CommandStream& stream, int level) const;

  // This object's sums after the submission of a recorded step has finished.
  IcpSums sums() const;

 private:
  struct Level {
    gpu::Buffer params;    // upload: IcpParams, written by the host per step
    gpu::Buffer partials;  // per-workgroup sums
    gpu::DescriptorSet associate_set;
    gpu::DescriptorSet reduce_set;
    std::uint32_t groups;
    camera::Intrinsics camera;
  };
  GpuIcp(IcpKernels kernels, std::vector<Level> levels, gpu::Buffer results, std::uint32_t offset)
      : kernels_(std::move(kernels)), levels_(std::move(levels)), results_(std::move(results)),
        result_offset_(offset) {}
  IcpKernels kernels_;
  std::vector<Level> levels_;
  gpu::Buffer results_;
  std::uint32_t result_offset_;
};

}  // namespace vkloco::track
