#pragma once
// One depth camera at every pyramid level: intrinsics and ray tables, on the CPU and as
// GPU buffers. Computed once per calibration (the ray tables are the expensive part) and
// shared by the captured pyramid, every model pyramid and the association.

#include <vector>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/context.hpp"

namespace vkloco::track {

class CameraLevels {
 public:
  // Throws vkloco::Error for invalid intrinsics, levels outside 1..4, or an image size
  // that does not halve `levels - 1` times.
  static CameraLevels create(const gpu::Context& context, const camera::Intrinsics& intrinsics,
                             int levels);

  int levels() const { return static_cast<int>(intrinsics_.size()); }
  const camera::Intrinsics& intrinsics(int level) const { return intrinsics_.at(level); }
  const camera::RayTable& rays(int level) const { return rays_.at(level); }
  const gpu::Buffer& gpu_rays(int level) const { return gpu_rays_.at(level); }

 private:
  CameraLevels() = default;
  std::vector<camera::Intrinsics> intrinsics_;
  std::vector<camera::RayTable> rays_;
  std::vector<gpu::Buffer> gpu_rays_;
};

}  // namespace vkloco::track
