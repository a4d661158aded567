#include "camera_levels.hpp"

#include "vkloco/error.hpp"

namespace vkloco::track {

CameraLevels CameraLevels::create(const gpu::Context& context, const camera::Intrinsics& intrinsics,
                                  int levels) {
  if (levels < 1 || levels > 4) {
    throw Error("pyramid levels must be 1 to 4, got " + std::to_string(levels));
  }
  CameraLevels out;
  for (int level = 0; level < levels; ++level) {
    const camera::Intrinsics& at = out.intrinsics_.emplace_back(camera::intrinsics_at_level(intrinsics, level));
    const camera::RayTable& rays = out.rays_.emplace_back(at);
    const std::vector<Eigen::Vector2f> encoded = camera::to_gpu_rays(rays);
    gpu::Buffer& buffer = out.gpu_rays_.emplace_back(
        gpu::Buffer::create(context, encoded.size() * sizeof(Eigen::Vector2f), gpu::BufferKind::device));
    buffer.upload_span(std::span<const Eigen::Vector2f>(encoded));
  }
  return out;
}

}  // namespace vkloco::track
